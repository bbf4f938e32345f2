"""Triangle meshes as plain numpy arrays, and the shapes of the demo scene."""
from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np

from .transforms import transform_points


@dataclass(frozen=True)
class Mesh:
    """An indexed triangle mesh.

    positions : ndarray of shape (V, 3), float64
    normals : ndarray of shape (V, 3), float64, unit length
    triangles : ndarray of shape (F, 3), int64, counter-clockwise seen from outside
    """

    positions: np.ndarray
    normals: np.ndarray
    triangles: np.ndarray

    def __post_init__(self):
        if self.positions.ndim != 2 or self.positions.shape[1] != 3:
            raise ValueError(f"positions must have shape (V, 3), got {self.positions.shape}")
        if self.normals.shape != self.positions.shape:
            raise ValueError(f"normals must match positions {self.positions.shape}, got {self.normals.shape}")
        if self.triangles.ndim != 2 or self.triangles.shape[1] != 3:
            raise ValueError(f"triangles must have shape (F, 3), got {self.triangles.shape}")
        if self.triangles.size and (self.triangles.min() < 0 or self.triangles.max() >= len(self.positions)):
            raise ValueError("triangles index vertices that do not exist")

    @property
    def triangle_count(self) -> int:
        return len(self.triangles)

    @functools.cached_property
    def planes(self) -> np.ndarray:
        """The triangles' planes (:func:`face_planes`), made once: a moving caster tests them
        against the light brought into its own frame (a third of a volume's cost otherwise)."""
        return face_planes(self.positions, self.triangles)


def face_planes(positions: np.ndarray, triangles: np.ndarray) -> np.ndarray:
    """Plane equations ``(a, b, c, d)`` of the triangles, shape (F, 4); the normal is not unit."""
    p0, p1, p2 = (positions[triangles[:, k]] for k in range(3))
    normal = np.cross(p1 - p0, p2 - p0)
    d = -np.einsum("ij,ij->i", normal, p0)
    return np.column_stack([normal, d])


def torus(ring_radius: float, tube_radius: float, precision: int = 24) -> Mesh:
    """A closed torus around the y axis with ``2 * precision**2`` triangles.

    ``precision`` segments go around the ring and as many around the tube; the grid
    wraps in both directions, so every edge is shared by exactly two triangles.
    """
    if precision < 3:
        raise ValueError(f"torus precision must be at least 3, got {precision}")
    if not 0 < tube_radius < ring_radius:
        raise ValueError(f"need 0 < tube radius < ring radius, got {tube_radius} and {ring_radius}")
    angles = np.arange(precision) * (2 * np.pi / precision)
    ring, tube = np.meshgrid(angles, angles, indexing="ij")  # (ring index, tube index)
    tube_normal = np.stack(
        [np.cos(ring) * np.cos(tube), np.sin(tube), np.sin(ring) * np.cos(tube)], axis=-1
    )
    centre = np.stack([np.cos(ring), np.zeros_like(ring), np.sin(ring)], axis=-1) * ring_radius
    positions = (centre + tube_radius * tube_normal).reshape(-1, 3)

    i, j = np.meshgrid(np.arange(precision), np.arange(precision), indexing="ij")
    i1, j1 = (i + 1) % precision, (j + 1) % precision
    a, b = i * precision + j, i1 * precision + j
    c, d = i1 * precision + j1, i * precision + j1
    # Winding chosen so the triangles face outwards (checked by a test against the normals).
    triangles = np.concatenate(
        [np.stack([a, d, b], axis=-1).reshape(-1, 3), np.stack([b, d, c], axis=-1).reshape(-1, 3)]
    )
    return Mesh(positions, tube_normal.reshape(-1, 3), triangles.astype(np.int64))


def box(lower, upper, inward: bool = False) -> Mesh:
    """An axis-aligned box with flat-shaded faces (24 vertices, 12 triangles).

    With ``inward=True`` the faces point into the box, as the walls of a room.
    """
    lower, upper = np.asarray(lower, float), np.asarray(upper, float)
    corners = np.array([[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)], float)
    corners = lower + corners * (upper - lower)
    # Each face: four corner indices counter-clockwise seen from outside, and its normal.
    faces = [
        ([0, 1, 3, 2], [-1, 0, 0]), ([4, 6, 7, 5], [1, 0, 0]),
        ([0, 4, 5, 1], [0, -1, 0]), ([2, 3, 7, 6], [0, 1, 0]),
        ([0, 2, 6, 4], [0, 0, -1]), ([1, 5, 7, 3], [0, 0, 1]),
    ]
    positions, normals, triangles = [], [], []
    for quad, normal in faces:
        base = len(positions)
        positions.extend(corners[quad])
        normals.extend([normal] * 4)
        tris = [[0, 1, 2], [0, 2, 3]]
        triangles.extend([[base + t for t in (tri[::-1] if inward else tri)] for tri in tris])
    normals = np.array(normals, float) * (-1 if inward else 1)
    return Mesh(np.array(positions), normals, np.array(triangles, np.int64))


def uv_sphere(radius: float, segments: int = 12) -> Mesh:
    """A small sphere, used as the light's marker."""
    theta = np.linspace(0, np.pi, segments + 1)
    phi = np.linspace(0, 2 * np.pi, 2 * segments + 1)
    t, p = np.meshgrid(theta, phi, indexing="ij")
    normals = np.stack([np.sin(t) * np.cos(p), np.cos(t), np.sin(t) * np.sin(p)], axis=-1).reshape(-1, 3)
    columns = 2 * segments + 1
    i, j = np.meshgrid(np.arange(segments), np.arange(2 * segments), indexing="ij")
    a, b = i * columns + j, (i + 1) * columns + j
    triangles = np.concatenate(
        [np.stack([a, a + 1, b], -1).reshape(-1, 3), np.stack([a + 1, b + 1, b], -1).reshape(-1, 3)]
    )
    return Mesh(normals * radius, normals, triangles.astype(np.int64))


def transformed(mesh: Mesh, model: np.ndarray) -> Mesh:
    """``mesh`` moved by the 4x4 ``model`` matrix (column vectors: p' = M @ p)."""
    positions = transform_points(model, mesh.positions)
    normals = mesh.normals @ np.linalg.inv(model[:3, :3])  # inverse transpose, applied to row vectors
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    return Mesh(positions, normals, mesh.triangles)


def welded_triangles(mesh: Mesh, decimals: int = 6) -> tuple[np.ndarray, np.ndarray]:
    """Triangles re-indexed so vertices at the same position become one vertex.

    Flat-shaded meshes duplicate a corner per face for its normal; connectivity must
    see through that. Returns ``(positions (U, 3), triangles (F, 3))``.
    """
    unique, inverse = np.unique(np.round(mesh.positions, decimals), axis=0, return_inverse=True)
    return unique, inverse.reshape(-1)[mesh.triangles]


def torus_knot(p: int = 2, q: int = 3, radius: float = 1.0, tube: float = 0.18, segments: int = 96,
               sides: int = 10) -> Mesh:
    """A closed (p, q) torus knot tube: ``2 * segments * sides`` triangles.

    The centre line winds p times around the y axis and q times through the hole; the
    tube is swept along it with a rotation-minimising frame, closed up at the end.
    """
    if np.gcd(p, q) != 1:
        raise ValueError(f"a torus knot needs coprime p and q, got {p} and {q}")
    s = np.arange(segments) * (2 * np.pi / segments)
    r = radius * (0.6 + 0.4 * np.cos(q * s))
    centre = np.stack([r * np.cos(p * s), radius * 0.4 * np.sin(q * s), r * np.sin(p * s)], axis=-1)
    tangent = np.roll(centre, -1, axis=0) - np.roll(centre, 1, axis=0)
    tangent /= np.linalg.norm(tangent, axis=1, keepdims=True)
    # Frenet frames twist badly on a knot; a frame from a fixed up vector is enough at
    # this scale because the knot's tangent is never vertical.
    normal = np.cross(tangent, [0.0, 1.0, 0.0])
    normal /= np.linalg.norm(normal, axis=1, keepdims=True)
    binormal = np.cross(tangent, normal)
    angle = np.arange(sides) * (2 * np.pi / sides)
    ring = np.cos(angle)[None, :, None] * normal[:, None] + np.sin(angle)[None, :, None] * binormal[:, None]
    positions = (centre[:, None] + tube * ring).reshape(-1, 3)
    i, j = np.meshgrid(np.arange(segments), np.arange(sides), indexing="ij")
    i1, j1 = (i + 1) % segments, (j + 1) % sides
    a, b, c, d = i * sides + j, i1 * sides + j, i1 * sides + j1, i * sides + j1
    triangles = np.concatenate([np.stack([a, b, c], -1).reshape(-1, 3), np.stack([a, c, d], -1).reshape(-1, 3)])
    mesh = Mesh(positions, ring.reshape(-1, 3), triangles.astype(np.int64))
    return _outwards(mesh)


def house(width: float = 2.0, depth: float = 1.6, wall: float = 1.2, roof: float = 0.9) -> Mesh:
    """The thesis' little house: a box with a gable roof, closed, shared vertices (10, 16 triangles)."""
    x, z = width / 2, depth / 2
    positions = np.array([
        [-x, 0, -z], [x, 0, -z], [x, 0, z], [-x, 0, z],  # floor 0-3
        [-x, wall, -z], [x, wall, -z], [x, wall, z], [-x, wall, z],  # eaves 4-7
        [-x, wall + roof, 0], [x, wall + roof, 0],  # ridge 8-9
    ], float)
    quads = [[0, 1, 2, 3], [0, 4, 5, 1], [1, 5, 9, 6, 2], [2, 6, 7, 3], [3, 7, 8, 4, 0], [4, 8, 9, 5], [6, 9, 8, 7]]
    triangles = np.array([[q[0], q[i], q[i + 1]] for q in quads for i in range(1, len(q) - 1)], np.int64)
    return _outwards(Mesh(positions - [0, (wall + roof) / 2, 0], np.zeros_like(positions) + [0, 1, 0], triangles))


def open_box(size: float = 1.6) -> Mesh:
    """A box without its lid: open along the four top edges (10 triangles)."""
    positions, triangles = welded_triangles(box([-size / 2] * 3, [size / 2] * 3))
    lid = np.all(np.isclose(positions[triangles][:, :, 1], size / 2), axis=1)
    return _outwards(Mesh(positions, np.zeros_like(positions) + [0, 1, 0], triangles[~lid]))


def _outwards(mesh: Mesh) -> Mesh:
    """Flip the winding if the mesh's triangles face inwards, and give it smooth normals."""
    centre = mesh.positions.mean(axis=0)
    p0, p1, p2 = (mesh.positions[mesh.triangles[:, k]] - centre for k in range(3))
    face = np.cross(p1 - p0, p2 - p0)
    triangles = mesh.triangles
    if np.einsum("ij,ij->", p0, np.cross(p1, p2)) < 0:  # negative signed volume: wound inwards
        triangles = triangles[:, ::-1].copy()
        face = -face
    normals = np.zeros_like(mesh.positions)
    for k in range(3):
        np.add.at(normals, triangles[:, k], face)
    normals /= np.maximum(np.linalg.norm(normals, axis=1, keepdims=True), 1e-12)
    return Mesh(mesh.positions, normals, triangles)
