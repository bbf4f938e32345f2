"""The pixel probe: what the eye ray to one pixel crosses, worked out on the CPU.

The volumes are the ones the renderer extrudes (:func:`build_shadow_volume` over the
same meshes and light), intersected with the ray the way the rasteriser does it: in
clip space with homogeneous barycentrics, so the far ends at infinity (``w = 0``) and
faces behind the eye come out right, and front or back facing from the sign of the
triangle's area on screen. From the crossings follow the counts z-pass and z-fail
leave in the stencil (z-pass: faces before the visible surface, +1 front, -1 back,
sides only; z-fail: faces behind it, +1 back, -1 front, sides and caps). The ray's
backward half is probed too: a volume face behind the eye is one the eye is already
past, which z-pass can never count.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .camera import Camera
from .raycast import shadowed as ray_cast_shadowed
from .scene import SceneState

STENCIL_VALUES = 256  # an 8-bit stencil counts with INCR_WRAP / DECR_WRAP


@dataclass(frozen=True)
class Crossing:
    """One volume face the eye ray (or its extension behind the eye) passes through.

    depth : metres from the eye along the ray, negative behind the eye; None at infinity
        (a far cap, or a side's far end)
    before_surface : the depth test ``less`` against the visible surface passes
    behind_eye : on the ray's backward half; the rasteriser never draws it
    clipped : in front of the eye but before the near plane (without depth clamp): not drawn
    """

    occluder: str
    face: str  # "front": the ray, running from behind the eye to the pixel, enters the volume there
    # (in front of the eye exactly the rasteriser's front faces); "back": it leaves the volume
    part: str  # "side", "near cap", "far cap"
    depth: float | None
    before_surface: bool
    behind_eye: bool
    clipped: bool

    @property
    def drawn(self) -> bool:
        return not (self.behind_eye or self.clipped)

    def as_dict(self) -> dict:
        return {"occluder": self.occluder, "face": self.face, "part": self.part, "depth": self.depth,
                "before_surface": self.before_surface, "behind_eye": self.behind_eye, "clipped": self.clipped}


@dataclass(frozen=True)
class PixelProbe:
    """The probe's answer for one pixel (``x``, ``y`` from the top-left of the frame).

    surface : what the pixel shows ("room" or a caster's name), None for the background
    surface_depth : metres from the eye to it
    crossings : every volume face on the line through the eye and the pixel, in order
        from behind the eye to the far end
    zpass, zfail : the signed counts each method leaves (the stencil holds them mod 256)
    eye_inside : the casters whose volume contains the eye (from the faces behind it)
    shadowed : what the frame calls the pixel (None: no frame and no stencil technique)
    truth : the CPU ray cast from the surface point to the light
    """

    x: int
    y: int
    surface: str | None
    surface_depth: float | None
    crossings: tuple[Crossing, ...]
    zpass: int
    zfail: int
    eye_inside: tuple[str, ...]
    shadowed: bool | None
    truth: bool

    @property
    def stencil(self) -> dict:
        """The 8-bit stencil value each method would leave at the pixel."""
        return {"zpass": self.zpass % STENCIL_VALUES, "zfail": self.zfail % STENCIL_VALUES}

    def as_dict(self) -> dict:
        return {"x": self.x, "y": self.y, "shadowed": self.shadowed, "truth": self.truth, "stencil": self.stencil,
                "counts": {"zpass": self.zpass, "zfail": self.zfail}, "surface": self.surface,
                "surface_depth": self.surface_depth, "eye_inside": list(self.eye_inside),
                "volumes": [c.as_dict() for c in self.crossings]}


def _first_hit(origin: np.ndarray, direction: np.ndarray, triangles: np.ndarray) -> tuple[float, int]:
    """Nearest Moller-Trumbore hit of a ray on ``triangles`` (M, 3, 3): (distance, index), or (inf, -1)."""
    v0 = triangles[:, 0]
    edge1, edge2 = triangles[:, 1] - v0, triangles[:, 2] - v0
    p = np.cross(direction, edge2)
    det = np.einsum("mk,mk->m", p, edge1)
    with np.errstate(divide="ignore", invalid="ignore"):
        inverse = 1.0 / det
        s = origin - v0
        u = np.einsum("mk,mk->m", s, p) * inverse
        q = np.cross(s, edge1)
        v = q @ direction * inverse
        t = np.einsum("mk,mk->m", q, edge2) * inverse
    hit = (np.abs(det) > 1e-15) & (u >= 0) & (v >= 0) & (u + v <= 1) & (t > 0)
    if not hit.any():
        return float("inf"), -1
    index = int(np.flatnonzero(hit)[np.argmin(t[hit])])
    return float(t[index]), index


class VolumeProbe:
    """Probes pixels of one frame's setup: the volumes are built once, on the CPU.

    state, camera : the frame's scene and camera
    size : (width, height) of the frame in pixels
    caps : whether z-fail's volumes are capped (``RenderOptions.caps``)
    depth_clamp : ``RenderOptions.depth_clamp`` (no near-plane clipping, depths clamped)
    """

    def __init__(self, state: SceneState, camera: Camera, size: tuple[int, int], caps: bool = True,
                 depth_clamp: bool = False):
        self.state, self.camera, self.size = state, camera, size
        self.caps, self.depth_clamp = caps, depth_clamp
        width, height = size
        self.view, self.proj = camera.view(), camera.projection(width / height, depth_clamp)
        self.view_proj = self.proj @ self.view
        self.eye = np.asarray(camera.eye, np.float64)
        self._volumes = []  # (name, world (T, 3, 4), clip (T, 3, 4), parts (T,))
        for occluder in state.occluders:
            volume = occluder.shadow_volume(state.light, caps=True)
            world = volume.vertices[volume.triangles]
            parts = np.array(["side"] * volume.side_triangles + ["near cap"] * volume.near_cap_triangles
                             + ["far cap"] * volume.far_cap_triangles)
            self._volumes.append((occluder.name, world, world @ self.view_proj.T, parts))
        self._surfaces = [("room", state.room.positions[state.room.triangles])]
        self._surfaces += [(o.name, o.mesh.positions[o.mesh.triangles]) for o in state.occluders]
        self._occluder_triangles = state.occluder_triangles()

    def ndc(self, x: int, y: int) -> tuple[float, float]:
        """Normalised device coordinates of the centre of pixel (x, y), y counted downwards."""
        width, height = self.size
        if not (0 <= x < width and 0 <= y < height):
            raise ValueError(f"pixel ({x}, {y}) is outside the {width}x{height} frame")
        return 2 * (x + 0.5) / width - 1, 1 - 2 * (y + 0.5) / height

    def _window_depth(self, clip: np.ndarray) -> np.ndarray:
        depth = (clip[..., 2] / clip[..., 3] + 1) / 2
        return np.clip(depth, 0.0, 1.0) if self.depth_clamp else depth

    def at(self, x: int, y: int, frame_shadow: bool | None = None, technique: str | None = None,
           methods: dict | None = None) -> PixelProbe:
        """Probe pixel (x, y).

        frame_shadow : what the rendered frame says about the pixel (``Frame.shadow[y, x]``);
            without it the verdict is the stencil count of ``technique`` (zpass, zfail, or
            auto with ``methods``, per caster: ``Frame.stats.methods``), None for other techniques.
        """
        px, py = self.ndc(x, y)
        inverse = np.linalg.inv(self.view_proj)
        near_point = inverse @ np.array([px, py, -1.0, 1.0])
        direction = near_point[:3] / near_point[3] - self.eye
        direction /= np.linalg.norm(direction)

        surface, surface_depth, surface_window = None, None, 1.0  # the depth buffer is cleared to 1
        hits = [(*_first_hit(self.eye, direction, triangles), name) for name, triangles in self._surfaces]
        distance, _, name = min(hits, key=lambda hit: hit[0])
        if np.isfinite(distance):
            surface, surface_depth = name, distance
            point = self.eye + distance * direction
            surface_window = float(self._window_depth(self.view_proj @ np.r_[point, 1.0]))

        crossings = []
        for name, world, clip, parts in self._volumes:
            crossings += self._cross(name, world, clip, parts, px, py, direction, surface_window)
        crossings.sort(key=_line_order)
        names = [name for name, *_ in self._volumes]
        zpass = self._frame_count(crossings, dict.fromkeys(names, "zpass"))
        zfail = self._frame_count(crossings, dict.fromkeys(names, "zfail"))
        inside = tuple(name for name in names if sum(_sign(c) for c in crossings if c.behind_eye and c.occluder == name) > 0)

        truth = False
        if surface is not None:
            truth = bool(ray_cast_shadowed((self.eye + surface_depth * direction)[None], self.state.light,
                                           self._occluder_triangles)[0])
        if frame_shadow is None and technique in ("zpass", "zfail"):
            methods = dict.fromkeys(names, technique)
        if frame_shadow is None and technique in ("zpass", "zfail", "auto"):
            frame_shadow = surface is not None and self._frame_count(crossings, methods or {}) % STENCIL_VALUES != 0
        return PixelProbe(x, y, surface, surface_depth, tuple(crossings), zpass, zfail, inside,
                          None if frame_shadow is None else bool(frame_shadow), truth)

    def _frame_count(self, crossings: list[Crossing], methods: dict) -> int:
        """The signed stencil count of a frame that counts each caster by ``methods[name]``:
        z-pass the drawn sides before the surface, z-fail the drawn faces (caps if built) behind it."""
        zfail_parts = ("side", "near cap", "far cap") if self.caps else ("side",)
        count = 0
        for c in crossings:
            method = methods.get(c.occluder)
            if not c.drawn or method is None:
                continue
            if method == "zpass" and c.part == "side" and c.before_surface:
                count += _sign(c)
            elif method == "zfail" and c.part in zfail_parts and not c.before_surface:
                count -= _sign(c)
        return count

    def _cross(self, name, world, clip, parts, px, py, direction, surface_window) -> list[Crossing]:
        # The ray's points have x = px w and y = py w; a triangle's points are
        # sum(l_i c_i) with every l_i >= 0, so l is the cross product of the two conditions.
        a = clip[..., 0] - px * clip[..., 3]
        b = clip[..., 1] - py * clip[..., 3]
        weights = np.cross(a, b)
        positive, negative = (weights >= 0).all(axis=1), (weights <= 0).all(axis=1)
        hit = (positive | negative) & (np.abs(weights).sum(axis=1) > 0)
        if not hit.any():
            return []
        weights = np.where(negative[:, None], -weights, weights)[hit]
        point_clip = np.einsum("ti,tik->tk", weights, clip[hit])
        point_world = np.einsum("ti,tik->tk", weights, world[hit])
        # Front facing: counter-clockwise on screen, the sign of det[x y w] of the corners,
        # which says on which side of the face's plane the eye is. Behind the eye that
        # side is the one the ray leaves: there a face turned to the eye is one it exits.
        toward_eye = np.linalg.det(clip[hit][..., [0, 1, 3]]) > 0
        window = self._window_depth(point_clip)
        result = []
        for k in range(len(weights)):
            behind = bool(point_clip[k, 3] <= 0)
            at_infinity = point_world[k, 3] <= 0
            depth = None
            if not at_infinity:
                depth = float((point_world[k, :3] / point_world[k, 3] - self.eye) @ direction)
            clipped = not behind and not self.depth_clamp and bool(point_clip[k, 2] < -point_clip[k, 3])
            entering = bool(toward_eye[k]) != behind
            result.append(Crossing(name, "front" if entering else "back", str(parts[hit][k]), depth,
                                   before_surface=not behind and bool(window[k] < surface_window),
                                   behind_eye=behind, clipped=clipped))
        return result


def _sign(crossing: Crossing) -> int:
    return 1 if crossing.face == "front" else -1


def _line_order(crossing: Crossing) -> float:
    if crossing.depth is None:
        return -np.inf if crossing.behind_eye else np.inf
    return crossing.depth


def describe(probe: PixelProbe, technique: str, caps: bool = True) -> str:
    """The probe as text for a reader: the crossings in order, the counts, the verdicts."""
    surface = (f"{probe.surface} at {probe.surface_depth:.3f} m" if probe.surface else "the background (no surface)")
    lines = [f"pixel ({probe.x}, {probe.y}) shows {surface}"]
    if not probe.crossings:
        lines.append("  the line through the eye and this pixel crosses no shadow volume")
    for c in probe.crossings:
        depth = "at infinity" if c.depth is None else f"{c.depth:8.3f} m"
        if c.behind_eye:
            where = "behind the eye: the eye is already past it, z-pass never counts it"
        elif c.clipped:
            where = "before the near plane: clipped, neither method counts it"
        elif c.before_surface:
            where = "before the surface: z-pass counts it" if c.part == "side" else "before the surface; a cap: z-pass draws none"
        else:
            where = "behind the surface: z-fail counts it" + ("" if c.part == "side" or caps else " when capped")
        lines.append(f"  {depth:>12}  {c.occluder:<8} {c.face:<5} {c.part:<8}  {where}")
    lines.append(f"stencil: z-pass {probe.zpass:+d} (stored {probe.stencil['zpass']}), "
                 f"z-fail {probe.zfail:+d} (stored {probe.stencil['zfail']})")
    if probe.eye_inside:
        names = ", ".join(probe.eye_inside)
        lines.append(f"the eye is inside the volume of {names}: z-pass starts counting at 0 where it should start at "
                     f"{len(probe.eye_inside)}, so every count it leaves is {len(probe.eye_inside)} short; z-fail "
                     "counts from infinity, which every capped volume leaves at 0")
    truth = "shadowed" if probe.truth else "lit"
    if probe.shadowed is None:
        lines.append(f"no {technique} frame to ask; the ray cast to the light says {truth}")
    else:
        lines.append(f"the {technique} frame calls it {'shadowed' if probe.shadowed else 'lit'}; "
                     f"the ray cast to the light says {truth}")
    return "\n".join(lines)
