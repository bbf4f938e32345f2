"""One traversal's world, ready to upload: layout, lit mesh, texture layers, poses. No GL."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .config import SynthConfig, _traversal
from .layout import Layout, build_layout, move_props
from .lighting import bake, lights_switched_off
from .mesh import library_mesh
from .route import traversal_poses
from .textures import texture_layers, texture_set


@dataclass
class Scene:
    """What one traversal renders.

    vertices : ndarray of shape (V, 9) float32: position (3), uv (2), layer (1), colour (3)
    layers : ndarray of shape (L, H, W, 3) uint8, top row first
    stretched : ndarray of shape (L,) bool: layers drawn with anisotropic filtering
    poses : ndarray of shape (N, 4): x, y, z (metres), heading (degrees)
    motion : ndarray of shape (N,) int8: what the robot does at each frame (``motion.KINDS``)
    """

    traversal: str
    layout: Layout
    vertices: np.ndarray
    layers: np.ndarray
    stretched: np.ndarray
    poses: np.ndarray
    motion: np.ndarray
    hfov_deg: float
    lights_off: list[int]
    moved: list[str]


def build_scenes(config: SynthConfig, traversals=("map", "query")) -> dict[str, Scene]:
    """The scenes of the given traversals, sharing one library and its textures."""
    streams = config.streams()
    base = build_layout(config.library, streams["layout"])
    layers, index, stretched = texture_layers(texture_set(base, streams["textures"]))
    moved_layout, moved = move_props(base, config.query.moved_objects, streams["moves"])
    scenes = {}
    for name in traversals:
        _traversal(name)
        layout = base if name == "map" else moved_layout
        lighting = config.lighting(name)
        off = lights_switched_off(layout, lighting, streams[f"{name}_lights"])
        mesh = library_mesh(layout, index)
        colour = bake(mesh, layout, lighting, off)
        vertices = np.column_stack([mesh.positions, mesh.uv, mesh.layer, colour]).astype(np.float32)
        q = config.query
        offsets = {} if name == "map" else dict(lateral_offset=q.lateral_offset, heading_offset_deg=q.heading_offset_deg,
                                                heading_period_m=q.heading_period_m, phase=q.phase)
        poses, motion = traversal_poses(base, config.frames, config.camera, config.motion,
                                        streams[f"{name}_motion"], **offsets)
        scenes[name] = Scene(name, layout, vertices, layers, stretched, poses, motion, config.camera.hfov_deg, off,
                             moved if name == "query" else [])
    return scenes


def build_scene(config: SynthConfig, traversal: str) -> Scene:
    return build_scenes(config, (traversal,))[traversal]
