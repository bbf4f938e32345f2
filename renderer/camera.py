"""Cameras and the presets of the rendering lab."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .scene import Scene, SceneState, inside_room
from .transforms import look_at, perspective

PRESETS = ("overview", "inside")


@dataclass(frozen=True)
class Camera:
    """A pinhole eye at ``eye`` looking at ``target`` (world metres, +y up), ``fov_y``
    degrees high, its near plane ``near`` metres ahead (the far plane: see ``projection``)."""

    eye: tuple[float, float, float]
    target: tuple[float, float, float]
    fov_y: float = 60.0
    near: float = 0.05

    def view(self) -> np.ndarray:
        return look_at(self.eye, self.target)

    def projection(self, aspect: float, depth_clamp: bool = False) -> np.ndarray:
        # With depth clamp the volumes' far ends are clamped, not clipped, so a finite
        # far plane works too; without it, the far plane must be at infinity.
        return perspective(self.fov_y, aspect, self.near, far=200.0 if depth_clamp else None)


def preset_camera(name: str, scene: Scene, state: SceneState) -> Camera:
    """``overview``: the whole room from a high corner. ``inside``: the eye in a shadow.

    For ``inside`` the eye sits on the ray from the light through a point of the green
    torus' tube centre circle, beyond the tube: the segment from the eye to the light
    crosses the solid tube, so the eye is inside that torus' shadow volume. With a
    mesh instead of the tori, the points are just inside the green copy's surface,
    and an eye is taken only where a ray cast confirms it is in that copy's shadow.
    """
    if name == "overview":
        return Camera(eye=(6.2, 6.0, 6.8), target=(0.0, 2.0, 0.0))
    if name == "inside":
        from .raycast import shadowed

        light = state.light
        green = state.occluders[1]
        triangles = green.mesh.positions[green.mesh.triangles]
        for tube_point in scene.inner_points(1, state.time, 16 if scene.mesh is None else 64):
            away = (tube_point - light) / np.linalg.norm(tube_point - light)
            eye = tube_point + 2.0 * away
            if not inside_room(eye, margin=0.3):
                continue
            if scene.mesh is None or shadowed(eye[None], light, triangles)[0]:
                return Camera(eye=tuple(eye), target=tuple(light))
        raise ValueError("no point of the room lies in the green caster's shadow at this time and light")
    raise ValueError(f"unknown camera preset {name!r}: use {', '.join(PRESETS)}")
