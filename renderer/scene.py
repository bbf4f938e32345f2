"""The thesis' demo scene: four tori rotating around a point light inside a room.

Everything here is plain numpy; a frame's geometry is a pure function of the time
``t`` (seconds), so any frame can be reproduced.
"""
from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np

from .connectivity import Connectivity, build_connectivity, close_two_sided
from .mesh import Mesh, box, torus, transformed
from .shadow_volume import NEAR_CAP_OFFSET, ShadowVolume, build_shadow_volume
from .transforms import rotation, transform_points, translation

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
    """A shadow caster placed in the world for one frame: its shape and where it is.

    The shape stays in object space, shared by every frame (and by the four copies of
    a loaded mesh), so the GPU keeps it and a frame sends only ``model``; the world-space
    ``mesh`` is made when something on the CPU asks for it.
    """

    name: str
    shape: Mesh  # object space
    model: np.ndarray  # (4, 4) object -> world: a turn, a move and a uniform scale
    connectivity: Connectivity
    color: tuple[float, float, float]
    centre: np.ndarray  # (3,)
    bounding_radius: float
    shell: bool = False  # a zero-thickness two-sided shell (an open mesh closed by close_two_sided)

    @functools.cached_property
    def mesh(self) -> Mesh:
        """The shape in world space (made on first use: 0.1 s for a million triangles)."""
        return transformed(self.shape, self.model)

    def to_world(self, points: np.ndarray) -> np.ndarray:
        """Object-space ``points`` (N, 3) in the world."""
        return transform_points(self.model, points)

    def shadow_volume(self, light: np.ndarray, caps: bool = True) -> ShadowVolume:
        """The volume the caster casts from ``light``, in world space.

        Built in the caster's own frame, where its face planes are made once for every
        frame (``Mesh.planes``), and then moved: a million triangles in a third of the time."""
        local_light = transform_points(np.linalg.inv(self.model), light)
        scale = np.cbrt(np.linalg.det(self.model[:3, :3]))  # the offset is in world metres
        volume = build_shadow_volume(self.shape.positions, self.shape.triangles, self.connectivity, local_light,
                                     caps=caps, offset=NEAR_CAP_OFFSET / scale, planes=self.shape.planes)
        return volume.moved(self.model)

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """The caster's world box (its vertices moved, without the rest of the world mesh)."""
        world = self.to_world(self.shape.positions)
        return world.min(axis=0), world.max(axis=0)


@dataclass(frozen=True)
class SceneState:
    """The scene at one instant."""

    time: float
    light: np.ndarray  # (3,)
    occluders: tuple[Occluder, ...]
    room: Mesh
    mesh_health: str = ""  # one line on the casters' mesh, for the info text

    def occluder_triangles(self) -> np.ndarray:
        """World-space triangles of every caster, shape (M, 3, 3)."""
        return np.concatenate([o.mesh.positions[o.mesh.triangles] for o in self.occluders])

    @property
    def triangle_count(self) -> int:
        return sum(o.shape.triangle_count for o in self.occluders) + self.room.triangle_count


@dataclass(frozen=True)
class MeshHealth:
    """What connectivity says about a caster mesh as loaded."""

    name: str
    triangles: int
    open_edges: int
    nonmanifold_edges: int
    misoriented_edges: int
    two_sided: bool  # made a closed two-sided shell for its shadows

    @property
    def closed(self) -> bool:
        return self.open_edges == self.nonmanifold_edges == self.misoriented_edges == 0

    def line(self) -> str:
        state = "closed" if self.closed else ("made two-sided for its shadows" if self.two_sided
                                               else "single-sided: its volumes are open, z-fail miscounts")
        return (f"mesh: {self.name}, {self.triangles} triangles, {self.open_edges} open edges, "
                f"{self.nonmanifold_edges} non-manifold edges ({state})")


def normalised(mesh: Mesh) -> Mesh:
    """``mesh`` centred on its bounding box and scaled so it fits the unit sphere."""
    lower, upper = mesh.positions.min(axis=0), mesh.positions.max(axis=0)
    centred = mesh.positions - (lower + upper) / 2
    scale = 1.0 / max(np.linalg.norm(centred, axis=1).max(), 1e-12)
    return Mesh(centred * scale, mesh.normals, mesh.triangles)


class Scene:
    """The demo's meshes, built once for a tessellation ``precision``.

    With ``mesh`` (a :class:`Mesh`, e.g. from ``visilab.renderer.obj.load_obj``) four copies of
    it replace the tori, each scaled to its torus' bounding sphere and moving as that
    torus does; the copies share one shape, scaled by their model matrices. An open mesh
    is made a closed two-sided shell for its shadows (``close_two_sided``) unless
    ``single_sided``, which keeps it as it is to show why z-fail needs closed volumes.
    """

    def __init__(self, precision: int = DEFAULT_PRECISION, mesh: Mesh | None = None, mesh_name: str = "mesh",
                 single_sided: bool = False):
        if precision < 3:
            raise ValueError(f"torus precision must be at least 3, got {precision}")
        self.precision = precision
        self.room = box(ROOM_LOWER, ROOM_UPPER, inward=True)
        self.mesh = mesh
        self.health = None
        if mesh is None:
            self._shapes = [torus(spec.ring_radius, spec.tube_radius, precision) for spec in TORI]
            self._scales = [1.0] * len(TORI)
            # All tori share one grid topology, so one connectivity serves them all.
            self._connectivity = build_connectivity(self._shapes[0].triangles)
            return
        connectivity = build_connectivity(mesh.triangles)
        self.health = MeshHealth(mesh_name, mesh.triangle_count, connectivity.open_edges, connectivity.nonmanifold_edges,
                                 connectivity.misoriented_edges, two_sided=not connectivity.closed and not single_sided)
        if self.health.two_sided:
            mesh, connectivity = close_two_sided(mesh, connectivity)
        self._shapes = [normalised(mesh)] * len(TORI)
        self._scales = [spec.ring_radius + spec.tube_radius for spec in TORI]
        self._connectivity = connectivity

    def model_matrix(self, index: int, t: float) -> np.ndarray:
        """Caster ``index``'s object -> world matrix at time ``t``."""
        spec = TORI[index]
        angle = spec.orbit_phase + spec.orbit_speed * t
        centre = [spec.orbit_radius * np.cos(angle), spec.height, spec.orbit_radius * np.sin(angle)]
        scale = self._scales[index]
        return translation(centre) @ rotation(spec.spin_axis, spec.spin_speed * t) @ np.diag([scale, scale, scale, 1.0])

    def at(self, t: float, light=None) -> SceneState:
        light = DEFAULT_LIGHT if light is None else np.asarray(light, dtype=np.float64)
        occluders = []
        for index, (spec, shape) in enumerate(zip(TORI, self._shapes)):
            model = self.model_matrix(index, t)
            occluders.append(
                Occluder(spec.name, shape, model, self._connectivity, spec.color, model[:3, 3].copy(),
                         spec.ring_radius + spec.tube_radius, shell=bool(self.health and self.health.two_sided))
            )
        return SceneState(float(t), light.copy(), tuple(occluders), self.room,
                          self.health.line() if self.health else "")

    def tube_centre_point(self, index: int, t: float, parameter: float) -> np.ndarray:
        """World position of the point at angle ``parameter`` on torus ``index``'s tube centre circle."""
        spec = TORI[index]
        local = [spec.ring_radius * np.cos(parameter), 0.0, spec.ring_radius * np.sin(parameter), 1.0]
        return (self.model_matrix(index, t) @ local)[:3]

    def inner_points(self, index: int, t: float, count: int = 16) -> np.ndarray:
        """World points just inside caster ``index``'s surface, shape (count, 3).

        For the tori, points of the tube's centre circle; for a mesh, vertices moved a
        little against their normals (inside a closed mesh, behind an open one).
        """
        if self.mesh is None:
            return np.array([self.tube_centre_point(index, t, a) for a in np.linspace(0, 2 * np.pi, count, endpoint=False)])
        shape = self._shapes[index]
        picks = np.linspace(0, len(shape.positions) // (2 if self.health.two_sided else 1) - 1, count).astype(int)
        local = shape.positions[picks] - 0.02 * shape.normals[picks]  # the shape fits the unit sphere
        return transform_points(self.model_matrix(index, t), local)


def inside_room(point, margin: float = 0.0) -> bool:
    point = np.asarray(point)
    return bool(np.all(point > ROOM_LOWER + margin) and np.all(point < ROOM_UPPER - margin))
