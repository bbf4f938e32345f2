"""The rendering lab's live state, without any window: what the panel and the GLFW
window drive, and what the tests check.

Time advances by the caller's ``dt`` (or a fixed step in screenshot runs), so a
frame is reproducible from the state alone.
"""
from __future__ import annotations

from collections import deque
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..renderer.annotate import compose, depth_image, draw_info, stencil_image
from ..renderer.camera import Camera, preset_camera
from ..renderer.compare import compose_comparison, split, technique_label
from ..renderer.obj import SHIPPED_MESHES, load_obj, shipped_mesh_path
from ..renderer.options import Overlay, PassBuffer, Readback, Technique, VolumeBuilder
from ..renderer.passes import Pass
from ..renderer.scene import DEFAULT_LIGHT, Scene
from ..renderer.shadow_renderer import Frame, RenderOptions, ShadowRenderer
from .i18n import N_

FRAME_HISTORY = 240
PASS_BUFFERS = tuple(PassBuffer)


@dataclass
class Orbit:
    """A camera orbiting a target: the drag turns it, the wheel moves it closer."""

    target: np.ndarray
    distance: float
    yaw: float  # radians about +y
    pitch: float  # radians above the horizon
    exact: Camera | None = None  # the camera it was made from, shown until a drag or the wheel moves it

    @classmethod
    def from_camera(cls, camera: Camera) -> Orbit:
        offset = np.asarray(camera.eye, float) - np.asarray(camera.target, float)
        distance = float(np.linalg.norm(offset))
        return cls(np.asarray(camera.target, float), distance, float(np.arctan2(offset[0], offset[2])),
                   float(np.arcsin(np.clip(offset[1] / distance, -1, 1))), camera)

    def camera(self) -> Camera:
        if self.exact is not None:  # a lesson's camera to the last digit, not through the angles' rounding
            return self.exact
        direction = np.array([np.cos(self.pitch) * np.sin(self.yaw), np.sin(self.pitch),
                              np.cos(self.pitch) * np.cos(self.yaw)])
        return Camera(eye=tuple(self.target + self.distance * direction), target=tuple(self.target))


@dataclass
class Flight:
    """The camera between two views: eye and target eased from ``start`` to the goal in ``seconds``."""

    start: Camera
    seconds: float
    elapsed: float = 0.0

    def between(self, goal: Camera) -> Camera:
        t = min(1.0, self.elapsed / self.seconds)
        ease = t * t * (3 - 2 * t)  # smoothstep: no jolt at either end
        eye, target = ((1 - ease) * np.asarray(a, float) + ease * np.asarray(b, float)
                       for a, b in ((self.start.eye, goal.eye), (self.start.target, goal.target)))
        if np.allclose(eye, target):  # eye passing through the target: keep looking where it was going
            return goal
        return Camera(eye=tuple(eye), target=tuple(target))


@dataclass
class RenderLab:
    """Everything the rendering-lab panel shows and changes."""

    size: tuple[int, int] = (640, 480)
    technique: Technique = Technique.ZFAIL
    caps: bool = True
    overlays: set = field(default_factory=set)
    precision: int = 24
    time: float = 0.0
    speed: float = 1.0
    paused: bool = False
    light: np.ndarray = field(default_factory=lambda: DEFAULT_LIGHT.copy())
    shadowmap_size: int = RenderOptions.shadowmap_size
    bias: float = RenderOptions.bias
    slope_bias: float = RenderOptions.slope_bias
    pcf: int = RenderOptions.pcf
    volumes: VolumeBuilder = VolumeBuilder.CPU  # who builds the volumes: numpy on the CPU or a geometry shader
    scissor: bool = RenderOptions.scissor  # each volume drawn in its scissor rectangle only
    mesh: str = "tori"  # or one of renderer.obj.SHIPPED_MESHES, or an OBJ file's path
    map_room: bool = RenderOptions.map_room  # the shadow map holds the room too, not only the casters
    depth_clamp: bool = RenderOptions.depth_clamp  # far plane at 200 m with depth clamp, not at infinity
    compare: Technique | None = None  # a second technique rendered beside the first (None: one picture)
    pass_view: bool = False  # show the frame as it stood after one of its passes
    pass_index: int = 0  # which pass (0 = the first), clamped to the frame's passes
    pass_buffer: PassBuffer = PassBuffer.COLOR
    preset: str | None = "overview"  # None once the user has moved the camera
    orbit: Orbit | None = None
    frame_ms: deque = field(default_factory=lambda: deque(maxlen=FRAME_HISTORY))

    def __post_init__(self):
        self.technique = Technique.check(self.technique, "technique")
        self.volumes = VolumeBuilder.check(self.volumes, "volume builder")
        self.pass_buffer = PassBuffer.check(self.pass_buffer, "buffer")
        self._scene = self._make_scene()
        self._renderer: ShadowRenderer | None = None
        self.last_frame: Frame | None = None
        self.disagreement: float | None = None  # in compare mode: share of pixels the techniques disagree on
        self.flight: Flight | None = None  # the camera on its way to a lesson's view

    def _make_scene(self) -> Scene:
        if self.mesh == "tori":
            return Scene(self.precision)
        path = shipped_mesh_path(self.mesh) if self.mesh in SHIPPED_MESHES else Path(self.mesh)
        return Scene(self.precision, mesh=load_obj(path), mesh_name=path.stem)

    # -- what the controls do ------------------------------------------------------------
    def advance(self, dt: float) -> None:
        if not self.paused:
            self.time += dt * self.speed
        if self.flight is not None:
            self.flight.elapsed += dt
            if self.flight.elapsed >= self.flight.seconds:
                self.flight = None

    def step(self, dt: float = 1 / 30) -> None:
        """One frame forward, also while paused."""
        self.time += dt * max(self.speed, 0.05)

    def set_technique(self, technique: str) -> None:
        self.technique = Technique.check(technique, "technique")

    def toggle_overlay(self, name: str, on: bool) -> None:
        name = Overlay.check(name, "overlay")
        (self.overlays.add if on else self.overlays.discard)(name)

    def set_precision(self, precision: int) -> None:
        if precision != self.precision:
            self.precision = precision
            self._scene = self._make_scene()

    def set_mesh(self, name: str) -> None:
        """``tori``, a shipped mesh's name, or an OBJ file's path."""
        if name != "tori" and name not in SHIPPED_MESHES and not str(name).lower().endswith(".obj"):
            raise ValueError(f"unknown mesh {name!r}: use tori, {', '.join(SHIPPED_MESHES)} or an .obj file")
        if name == self.mesh:
            return
        previous, self.mesh = self.mesh, str(name)
        try:
            self._scene = self._make_scene()
        except Exception:
            self.mesh = previous  # the lab keeps the mesh it could draw
            raise

    def set_preset(self, name: str) -> None:
        preset_camera(name, self._scene, self._scene.at(self.time, self.light))  # refuse an unknown name now
        self.preset, self.orbit = name, None

    def set_camera(self, camera: dict) -> None:
        """``{"preset": NAME}`` or ``{"eye": (x, y, z), "target": (x, y, z)}`` (a lesson's camera)."""
        self.flight = None
        if "preset" in camera:
            self.set_preset(camera["preset"])
        else:
            self.preset, self.orbit = None, Orbit.from_camera(Camera(eye=tuple(camera["eye"]), target=tuple(camera["target"])))

    def fly_to(self, camera: dict, seconds: float) -> None:
        """Go to ``camera`` (as :meth:`set_camera`) along a smooth path of ``seconds``."""
        start = self.camera()
        self.set_camera(camera)
        self.flight = Flight(start, seconds)

    def move_light(self, dy: float = 0.0, position=None) -> None:
        light = np.asarray(position, float) if position is not None else self.light + [0.0, dy, 0.0]
        self.light = np.clip(light, [-8.5, 0.3, -8.5], [8.5, 8.7, 8.5])

    def drag(self, dx_pixels: float, dy_pixels: float) -> None:
        """Orbit the camera: a full drag across the image turns it half a circle."""
        orbit = self._free_orbit()
        orbit.exact = None
        orbit.yaw -= np.pi * dx_pixels / self.size[0]
        orbit.pitch = float(np.clip(orbit.pitch + np.pi / 2 * dy_pixels / self.size[1], -1.45, 1.45))

    def zoom(self, steps: float) -> None:
        orbit = self._free_orbit()
        orbit.exact = None
        orbit.distance = float(np.clip(orbit.distance * 0.9 ** steps, 0.5, 30.0))

    def _free_orbit(self) -> Orbit:
        if self.orbit is None or self.flight is not None:  # a drag during a flight takes the camera where it is
            self.orbit = Orbit.from_camera(self.camera())
            self.preset, self.flight = None, None
        return self.orbit

    # -- what is shown -------------------------------------------------------------------
    def camera(self) -> Camera:
        if self.orbit is not None:
            goal = self.orbit.camera()
        else:
            goal = preset_camera(self.preset, self._scene, self._scene.at(self.time, self.light))
        return goal if self.flight is None else self.flight.between(goal)

    def options(self) -> RenderOptions:
        return RenderOptions(self.technique, self.caps, frozenset(self.overlays), shadowmap_size=self.shadowmap_size,
                             bias=self.bias, slope_bias=self.slope_bias, pcf=self.pcf, volumes=self.volumes, scissor=self.scissor,
                             map_room=self.map_room, depth_clamp=self.depth_clamp)

    def render(self, ctx) -> np.ndarray:
        """Render the current state; returns the (H, W, 3) uint8 picture, top row first."""
        if self.pass_view:
            return self._render_pass(ctx)
        if self.compare:
            return self._render_comparison(ctx)
        self.disagreement = None
        frame = self.render_frame(ctx, read=Readback.STENCIL if Overlay.STENCIL in self.overlays else Readback.COLOR)
        return compose(frame, self.overlays, info=False)

    def _render_pass(self, ctx) -> np.ndarray:
        """The frame as it stood after pass ``pass_index``: its colour, depth or stencil (the heat map)."""
        from ..renderer.steps import render_steps

        self.disagreement = None
        renderer = self._renderer_of(self.size, ctx)
        frame, steps = render_steps(renderer, self._scene.at(self.time, self.light), self.camera(), self.options())
        self.last_frame, self.last_frame_size, self.steps = frame, tuple(self.size), steps
        self.frame_ms.append(frame.stats.frame_ms)
        self.pass_index = int(np.clip(self.pass_index, 0, len(steps) - 1))
        step = steps[self.pass_index]
        if self.pass_buffer == PassBuffer.DEPTH:
            return depth_image(step.depth)
        if self.pass_buffer == PassBuffer.STENCIL:
            return stencil_image(step.stencil)
        return step.color

    def set_pass_buffer(self, name: str) -> None:
        self.pass_buffer = PassBuffer.check(name, "buffer")

    def set_compare(self, technique: str | None) -> None:
        """Render ``technique`` beside the lab's own (None: one picture)."""
        self.compare = None if technique is None else Technique.check(technique, "technique")

    def _render_comparison(self, ctx) -> np.ndarray:
        """The lab's technique | the compared one, each half as wide, their disagreement in magenta."""
        renderer = self._renderer_of((self.size[0] // 2 - 1, self.size[1]), ctx)
        comparison = split(renderer, self._scene.at(self.time, self.light), self.camera(), self.options(),
                           (self.technique, self.compare))
        self.last_frame, self.disagreement = comparison.volumes, comparison.disagreement
        self.last_frame_size = renderer.size  # the left half: its pixels are the volumes' frame
        self.frame_ms.append(comparison.volumes.stats.frame_ms + comparison.shadow_map.stats.frame_ms)
        picture = compose_comparison(comparison, self.overlays, info=False)
        half = renderer.size[0] + 2  # each half is labelled with its technique, in its top-left corner
        picture[:, :half - 2] = draw_info(picture[:, :half - 2], [technique_label(self.technique)])
        picture[:, half:] = draw_info(picture[:, half:], [technique_label(self.compare)])
        return picture

    def _renderer_of(self, size, ctx) -> ShadowRenderer:
        if self._renderer is None or self._renderer.size != size:
            if self._renderer is not None:
                self._renderer.release()
            self._renderer = ShadowRenderer(ctx, size)
        return self._renderer

    def render_frame(self, ctx, read: Readback) -> Frame:
        """Render the current state into the lab's framebuffer (see ``show_on``)."""
        renderer = self._renderer_of(self.size, ctx)
        frame = renderer.render(self._scene.at(self.time, self.light), self.camera(), self.options(), read=read)
        self.last_frame, self.last_frame_size = frame, tuple(self.size)
        self.frame_ms.append(frame.stats.frame_ms)
        return frame

    def show_on(self, screen) -> None:
        """Copy the last frame to ``screen`` on the GPU."""
        self._renderer.target.blit_color(screen)

    def probe(self, x: int, y: int) -> str:
        """What the eye ray through pixel (x, y) of the last frame crosses, counted on the CPU (``visilab probe``)."""
        from ..renderer.probe import VolumeProbe, describe

        if self.last_frame is None:
            raise ValueError("no frame yet to probe")
        width, height = self.last_frame_size
        if not (0 <= x < width and 0 <= y < height):
            raise ValueError(f"pixel ({x}, {y}) is outside the {width}x{height} picture")
        options = self.options()
        probe = VolumeProbe(self._scene.at(self.time, self.light), self.camera(), (width, height), caps=options.caps,
                            depth_clamp=options.depth_clamp)
        technique = str(self.technique) if self.technique in ("zpass", "zfail", "auto") else "zfail"
        return describe(probe.at(x, y, technique=technique, methods=self.last_frame.stats.methods), technique, options.caps)

    def notes(self) -> list[str]:
        """What the current settings mean on screen: controls that do nothing here, and what breaks
        (in English: msgids, translated where shown)."""
        notes = []
        if self.technique == "zpass":
            notes.append(N_("z-pass counts from the eye: it never needs caps."))
            if self.preset == "inside":
                notes.append(N_("The eye is inside a shadow volume: z-pass starts counting at 0, not 1, so lit and "
                                "shadowed swap inside it (z-fail counts from infinity and is right)."))
        elif self.technique == "zfail" and not self.caps:
            notes.append(N_("z-fail without caps: the volumes are open at the caster and at infinity, so a pixel behind a "
                            "volume misses the faces that would close the count: shadow goes missing or appears where "
                            "there is none (the stencil counts show the miscount).") if "stencil" in self.overlays else
                         N_("z-fail without caps: the volumes are open at the caster and at infinity, so a pixel behind a "
                            "volume misses the faces that would close the count: shadow goes missing or appears where "
                            "there is none. Show the stencil counts to see the miscount."))
        elif self.technique == "none":
            notes.append(N_("none: no shadows, the reference for speed; caps, volumes and stencil counts do not apply."))
        elif self.technique == "shadowmap" and not self.compare:
            notes.append(N_("shadow map: no volumes, so caps and stencil counts do not apply; its settings are under "
                            "'Shadow map'."))
        return notes

    def passes_table(self, translate=lambda text: text) -> list[tuple[str, str, str, str, str]]:
        """(pass, draws, writes, depth test, stencil) rows for the last frame."""
        if self.last_frame is None:
            return []
        return [pass_row(p, translate) for p in self.last_frame.passes]

    def release(self) -> None:
        if self._renderer is not None:
            self._renderer.release()
            self._renderer = None


STENCIL_CHANGE = {"incr_wrap": "+1", "decr_wrap": "-1", "incr": "+1", "decr": "-1", "zero": "=0", "replace": "=ref",
                  "invert": "~"}
WHEN = (("stencil_fail", "s-fail"), ("depth_fail", "z-fail"), ("depth_pass", "z-pass"))
CULLED = {"none": "both faces", "back": "front faces", "front": "back faces"}  # what a pass draws of each triangle


def pass_row(state: Pass, translate=lambda text: text) -> tuple[str, str, str, str, str]:
    """(pass, draws, writes, depth, stencil) in short words, each put through ``translate``; the panel
    shows the pass's purpose on hover."""
    t = translate
    writes = ", ".join(t(w) for w, on in (("colour", state.color_write), ("depth", state.depth_write)) if on) or t("none")
    face = "" if state.face is None else f" {state.face}"
    name = t("shadow map") + state.name[len("shadow map"):] if state.draws == "shadowmap_face" else t(state.name)
    draws = t(str(state.draws)) + face
    return name, draws, writes, f"{t(str(state.depth_func))}, {t(CULLED[state.cull])}", stencil_cell(state, t)


def stencil_cell(state: Pass, translate=lambda text: text) -> str:
    """``equal 0``, or ``always; F -1 on z-fail, B +1 on z-fail``: the test, then each face's count."""
    t = translate
    if state.stencil_func is None:
        return t("off")
    test = t("always") if state.stencil_func == "always" else f"{t(str(state.stencil_func))} {state.stencil_ref}"
    changes = [t("{face} {change} on {when}").format(face=face, change=STENCIL_CHANGE[str(getattr(ops, when))], when=name)
               for face, ops in (("F", state.front), ("B", state.back))
               for when, name in WHEN if str(getattr(ops, when)) != "keep"]
    return "; ".join([test, ", ".join(changes)]) if changes else test
