"""The frame pass by pass: the colour, depth and stencil buffers as each pass left them.

``visilab render --passes DIR`` writes them as pictures (the stencil as the heat map
with its legend, the depth as grey) and ``DIR/passes.json``, ``{"passes": [{"name",
"images": [file names in DIR]}]}`` in frame order. A pass drawing into the shadow map
leaves the frame's buffers as they were; it adds a picture of the map.
"""
from __future__ import annotations

import json
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from visilab.files import encode_image

from . import cube_faces
from .annotate import depth_image, shadow_map_image, stencil_image
from .camera import Camera
from .options import RenderOptions
from .passes import Pass, Target
from .scene import SceneState
from .shadow_renderer import Frame, ShadowRenderer

MANIFEST = "passes.json"


@dataclass(frozen=True)
class PassStep:
    """One pass of a frame and the buffers as it left them, top row first.

    color : ndarray of shape (H, W, 3), uint8
    depth : ndarray of shape (H, W), float32 window depth
    stencil : ndarray of shape (H, W), uint8
    shadow_map : ndarray of shape (3n, 4n), float32 unfolded cube of distances, after a
        pass that drew into the map (None after the others)
    """

    state: Pass
    color: np.ndarray
    depth: np.ndarray
    stencil: np.ndarray
    shadow_map: np.ndarray | None = None


def render_steps(renderer: ShadowRenderer, state: SceneState, camera: Camera,
                 options: RenderOptions) -> tuple[Frame, list[PassStep]]:
    """Render one frame, reading the buffers back after every pass."""
    technique = renderer.technique_for(options)
    steps = []

    def read(state_pass: Pass) -> None:
        color, _ = technique.read_color(renderer.target)
        depth, stencil = renderer.read_depth_stencil()
        shadow_map = None
        if state_pass.target == Target.SHADOW_MAP:
            shadow_map = cube_faces.unfold_cross(renderer.shadow_map.read(), renderer.shadow_map.size)
        steps.append(PassStep(state_pass, color, depth, stencil, shadow_map))

    frame = renderer.render(state, camera, options, after_pass=read)
    return frame, steps


def step_images(step: PassStep) -> dict[str, np.ndarray]:
    """The pictures of one step by kind: color, depth, stencil (and shadow_map)."""
    images = {"color": step.color, "depth": depth_image(step.depth), "stencil": stencil_image(step.stencil)}
    if step.shadow_map is not None:
        images["shadow_map"] = shadow_map_image(step.shadow_map)
    return images


def steps_files(folder, steps: list[PassStep]) -> dict:
    """The ``{path: bytes}`` of every step's pictures and of the manifest, in ``folder``."""
    folder = Path(folder)
    manifest, files = {"passes": []}, {}
    for index, step in enumerate(steps, 1):
        stem = f"{index:02d}_{re.sub(r'[^a-z0-9]+', '-', step.state.name.lower()).strip('-')}"
        names = []
        for kind, image in step_images(step).items():
            names.append(f"{stem}_{kind}.png")
            files[folder / names[-1]] = encode_image(folder / names[-1], image)
        manifest["passes"].append({"name": step.state.name, "images": names})
    files[folder / MANIFEST] = (json.dumps(manifest, indent=2) + "\n").encode()
    return files
