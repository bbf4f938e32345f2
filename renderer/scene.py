"""The thesis' demo scene: four tori rotating around a point light inside a room.

Everything here is plain numpy; a frame's geometry is a pure function of the time
``t`` (seconds), so any frame can be reproduced.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from renderer.connectivity import Connectivity, build_connectivity
from renderer.mesh import Mesh, box, torus, transformed
from renderer.transforms import rotation, translation

ROOM_LOWER = np.array([-9.0, 0.0, -9.0])
ROOM_UPPER = np.array([9.0, 9.0, 9.0])
DEFAULT_LIGHT = np.array([0.0, 3.2, 0.0])
DEFAULT_PRECISION = 24


@dataclass(frozen=True)
class TorusSpec:
    """One torus of the demo and how it moves."""

    name: str
    ring_radius: float
    tube_radius: float
    orbit_radius: float
    height: float
    orbit_phase: float  # radians at t = 0
    orbit_speed: float  # radians per second around the light
    spin_axis: tuple[float, float, float]
    spin_speed: float  # radians per second about its own axis
    color: tuple[float, float, float]


# Two sizes, as in the classic demo: ring/tube radius 0.7/0.35 on an inner orbit and
# 1.0/0.3 on an outer one, lower than the light, so inner tori shadow outer ones,
# and all of them the floor and the walls.
TORI = (
    TorusSpec("red", 0.7, 0.35, 2.2, 2.6, 0.0, 0.31, (1, 0.2, 0), 0.9, (0.85, 0.22, 0.18)),
    TorusSpec("green", 1.0, 0.3, 4.0, 2.0, 0.5 * np.pi, -0.21, (0, 0.3, 1), 0.6, (0.25, 0.75, 0.3)),
    TorusSpec("blue", 0.7, 0.35, 2.2, 2.6, np.pi, 0.31, (0.3, 0, 1), -0.8, (0.25, 0.4, 0.9)),
    TorusSpec("gold", 1.0, 0.3, 4.0, 2.0, 1.5 * np.pi, -0.21, (1, 0, 0.4), -0.7, (0.9, 0.72, 0.25)),
)


@dataclass(frozen=True)
class Occluder:
    """A shadow caster placed in the world for one frame."""

    name: str
    mesh: Mesh  # world space
    connectivity: Connectivity
    color: tuple[float, float, float]
    centre: np.ndarray  # (3,)
    bounding_radius: float


@dataclass(frozen=True)
class SceneState:
    """The scene at one instant."""

    time: float
    light: np.ndarray  # (3,)
    occluders: tuple[Occluder, ...]
    room: Mesh

    def occluder_triangles(self) -> np.ndarray:
        """World-space triangles of every caster, shape (M, 3, 3)."""
        return np.concatenate([o.mesh.positions[o.mesh.triangles] for o in self.occluders])

    @property
    def triangle_count(self) -> int:
        return sum(o.mesh.triangle_count for o in self.occluders) + self.room.triangle_count


class Scene:
    """The demo's meshes, built once for a tessellation ``precision``."""

    def __init__(self, precision: int = DEFAULT_PRECISION):
        if precision < 3:
            raise ValueError(f"torus precision must be at least 3, got {precision}")
        self.precision = precision
        self.room = box(ROOM_LOWER, ROOM_UPPER, inward=True)
        self._tori = [torus(spec.ring_radius, spec.tube_radius, precision) for spec in TORI]
        # All tori share one grid topology, so one connectivity serves them all.
        self._connectivity = build_connectivity(self._tori[0].triangles)

    def model_matrix(self, spec: TorusSpec, t: float) -> np.ndarray:
        angle = spec.orbit_phase + spec.orbit_speed * t
        centre = [spec.orbit_radius * np.cos(angle), spec.height, spec.orbit_radius * np.sin(angle)]
        return translation(centre) @ rotation(spec.spin_axis, spec.spin_speed * t)

    def at(self, t: float, light=None) -> SceneState:
        light = DEFAULT_LIGHT if light is None else np.asarray(light, dtype=np.float64)
        occluders = []
        for spec, mesh in zip(TORI, self._tori):
            model = self.model_matrix(spec, t)
            occluders.append(
                Occluder(spec.name, transformed(mesh, model), self._connectivity, spec.color,
                         model[:3, 3].copy(), spec.ring_radius + spec.tube_radius)
            )
        return SceneState(float(t), light.copy(), tuple(occluders), self.room)

    def tube_centre_point(self, index: int, t: float, parameter: float) -> np.ndarray:
        """World position of the point at angle ``parameter`` on torus ``index``'s tube centre circle."""
        spec = TORI[index]
        local = [spec.ring_radius * np.cos(parameter), 0.0, spec.ring_radius * np.sin(parameter), 1.0]
        return (self.model_matrix(spec, t) @ local)[:3]


def inside_room(point, margin: float = 0.0) -> bool:
    point = np.asarray(point)
    return bool(np.all(point > ROOM_LOWER + margin) and np.all(point < ROOM_UPPER - margin))
