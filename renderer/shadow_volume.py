"""Shadow volumes from a point light, in pure numpy (the thesis' steps 2-5).

A volume is an indexed triangle list over ``2V`` homogeneous vertices: vertex ``i < V``
is mesh vertex ``i`` nudged away from the light, vertex ``V + i`` is the same vertex
projected to infinity (``w = 0``, the direction from the light through it).
"""
from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from .connectivity import Connectivity, half_edges
from .mesh import face_planes

# The near cap lies on the lit surface itself; nudging the volume this far (metres)
# away from the light puts it just behind that surface, so z-fail's depth test on it
# fails reliably instead of speckling the lit faces with shadow.
NEAR_CAP_OFFSET = 0.002


def facing_light(planes: np.ndarray, light: np.ndarray) -> np.ndarray:
    """The thesis' test ``a*Lx + b*Ly + c*Lz + d > 0``, shape (F,) bool."""
    return planes[:, :3] @ light + planes[:, 3] > 0


def silhouette_half_edges(facing: np.ndarray, connectivity: Connectivity) -> np.ndarray:
    """Half-edges of lit triangles whose neighbour is unlit or missing, shape (S,).

    Each edge between a lit and an unlit triangle appears once, from the lit side, so
    extruding these half-edges gives consistently wound side quads.
    """
    twin = connectivity.twin
    lit = np.repeat(facing, 3)
    twin_lit = np.where(twin >= 0, lit[np.maximum(twin, 0)], False)
    return np.flatnonzero(lit & ~twin_lit)


def silhouette_edges(facing: np.ndarray, connectivity: Connectivity) -> np.ndarray:
    """All half-edges shown as silhouette edges, shape (E,).

    As in the thesis: an edge between a lit and an unlit triangle, or an edge with no
    neighbour (whichever way its one triangle faces).
    """
    dangling_unlit = np.flatnonzero((connectivity.twin < 0) & ~np.repeat(facing, 3))
    return np.concatenate([silhouette_half_edges(facing, connectivity), dangling_unlit])


@dataclass(frozen=True)
class ShadowVolume:
    """The volume one occluder casts.

    vertices : ndarray of shape (2V, 4), float64, homogeneous world coordinates
    triangles : ndarray of shape (T, 3), int64, sides first, then near cap, then far cap
    side_triangles, near_cap_triangles, far_cap_triangles : int
        How many of ``triangles`` belong to each part (caps are 0 when not built).
    silhouette : ndarray of shape (E, 2), int64, mesh vertex pairs of the silhouette edges
    """

    vertices: np.ndarray
    triangles: np.ndarray
    side_triangles: int
    near_cap_triangles: int
    far_cap_triangles: int
    silhouette: np.ndarray

    def moved(self, model: np.ndarray) -> ShadowVolume:
        """The volume of a mesh moved by the 4x4 ``model`` (its infinite vertices turn with it)."""
        return replace(self, vertices=self.vertices @ model.T)


def build_shadow_volume(
    positions: np.ndarray,
    triangles: np.ndarray,
    connectivity: Connectivity,
    light: np.ndarray,
    caps: bool = True,
    offset: float = NEAR_CAP_OFFSET,
    planes: np.ndarray | None = None,
) -> ShadowVolume:
    """Extrude the silhouette of a mesh away from ``light`` (in the mesh's frame) to infinity.

    positions : ndarray of shape (V, 3)
    triangles : ndarray of shape (F, 3), counter-clockwise seen from outside
    light : ndarray of shape (3,)
    planes : the triangles' planes (``Mesh.planes``), if they are made already

    Sides: a quad per silhouette edge ``a -> b`` of a lit triangle, wound ``b, a, a_inf,
    b_inf`` so it runs the edge opposite to the lit triangle. Caps (optional): the lit
    triangles as the near cap, the unlit ones projected to infinity as the far cap.
    With a closed mesh and caps the volume is closed and wound outwards.
    """
    light = np.asarray(light, dtype=np.float64)
    count = len(positions)
    away = positions - light
    away /= np.maximum(np.linalg.norm(away, axis=1, keepdims=True), 1e-12)
    near = positions + offset * away
    vertices = np.concatenate([np.column_stack([near, np.ones(count)]), np.column_stack([near - light, np.zeros(count)])])

    facing = facing_light(face_planes(positions, triangles) if planes is None else planes, light)
    start, end = half_edges(triangles)
    edges = silhouette_half_edges(facing, connectivity)
    a, b = start[edges], end[edges]
    sides = np.concatenate([np.stack([b, a, a + count], 1), np.stack([b, a + count, b + count], 1)])
    parts = [sides]
    if caps:
        parts += [triangles[facing], triangles[~facing] + count]
    shown = silhouette_edges(facing, connectivity)
    return ShadowVolume(
        vertices=vertices,
        triangles=np.concatenate(parts).astype(np.int64),
        side_triangles=len(sides),
        near_cap_triangles=int(np.count_nonzero(facing)) if caps else 0,
        far_cap_triangles=int(np.count_nonzero(~facing)) if caps else 0,
        silhouette=np.stack([start[shown], end[shown]], 1),
    )


def adjacency_indices(triangles: np.ndarray, connectivity: Connectivity) -> np.ndarray:
    """Each triangle with its neighbours' far vertices, for ``GL_TRIANGLES_ADJACENCY``.

    Returns (F, 6) int64: ``v0, n01, v1, n12, v2, n20`` where ``nij`` is the vertex of
    the triangle across edge ``vi -> vj`` that is not on that edge. Across an edge with
    no single neighbour (open, non-manifold or misoriented) it is the triangle's own
    third vertex: the "neighbour" is then the triangle itself turned over, which faces
    the other way, so the edge is a silhouette edge whenever its triangle is lit,
    exactly as :func:`silhouette_half_edges` treats it.
    """
    triangles = np.asarray(triangles, np.int64)
    twin = connectivity.twin.reshape(-1, 3)
    faces = np.maximum(twin, 0) // 3
    # The vertex of the twin's triangle not on the edge: the one before the twin's start.
    opposite = triangles[faces, (np.maximum(twin, 0) % 3 + 2) % 3]
    own_third = np.roll(triangles, -2, axis=1)  # for edge k (vk -> vk+1): vertex k + 2
    neighbour = np.where(twin >= 0, opposite, own_third)
    out = np.empty((len(triangles), 6), np.int64)
    out[:, 0::2] = triangles
    out[:, 1::2] = neighbour
    return out
