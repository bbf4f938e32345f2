"""Mesh connectivity: for every triangle edge, the neighbouring triangle across it.

The thesis finds neighbours by comparing every triangle with every other one,
O(n^2). Here each edge is hashed to one integer key and the keys are sorted, so
the edges that meet are adjacent in the sorted order: O(n log n).
"""
from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Connectivity:
    """Half-edge adjacency of a triangle mesh.

    Half-edge ``3 * f + k`` runs from ``triangles[f, k]`` to ``triangles[f, (k + 1) % 3]``.

    twin : ndarray of shape (3F,), int64
        The opposite half-edge in the neighbouring triangle, or -1 where the edge is
        open (one triangle) or non-manifold (three or more).
    open_edges : int
        Edges used by exactly one triangle.
    nonmanifold_edges : int
        Edges used by three or more triangles.
    misoriented_edges : int
        Edges shared by two triangles that run them the same way (inconsistent winding).
    """

    twin: np.ndarray
    open_edges: int
    nonmanifold_edges: int
    misoriented_edges: int

    @property
    def closed(self) -> bool:
        return self.open_edges == 0 and self.nonmanifold_edges == 0 and self.misoriented_edges == 0


def half_edges(triangles: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Start and end vertex of each half-edge, both of shape (3F,)."""
    start = triangles.reshape(-1)
    end = np.roll(triangles, -1, axis=1).reshape(-1)
    return start, end


def build_connectivity(triangles: np.ndarray) -> Connectivity:
    """Find each half-edge's twin by sorting undirected edge keys.

    triangles : ndarray of shape (F, 3), integer vertex indices
    """
    triangles = np.asarray(triangles, dtype=np.int64)
    start, end = half_edges(triangles)
    low, high = np.minimum(start, end), np.maximum(start, end)
    key = low * (int(high.max(initial=0)) + 1) + high
    order = np.argsort(key, kind="stable")
    sorted_key = key[order]

    # Runs of equal keys are the half-edges that share one undirected edge.
    run_start = np.flatnonzero(np.r_[True, sorted_key[1:] != sorted_key[:-1]])
    run_length = np.diff(np.r_[run_start, len(sorted_key)])

    twin = np.full(len(key), -1, dtype=np.int64)
    pairs = run_start[run_length == 2]
    first, second = order[pairs], order[pairs + 1]
    misoriented = start[first] == start[second]
    good_first, good_second = first[~misoriented], second[~misoriented]
    twin[good_first] = good_second
    twin[good_second] = good_first
    return Connectivity(
        twin=twin,
        open_edges=int(np.count_nonzero(run_length == 1)),
        nonmanifold_edges=int(np.count_nonzero(run_length >= 3)),
        misoriented_edges=int(np.count_nonzero(misoriented)),
    )


class PairwiseTimeout(Exception):
    """The pairwise method ran past its deadline; ``done`` is the share of edges it did."""

    def __init__(self, done: float):
        super().__init__(f"stopped after {done:.1%} of the edges")
        self.done = done


def build_connectivity_pairwise(triangles: np.ndarray, deadline: float | None = None) -> np.ndarray:
    """The thesis' method, kept for the benchmark: compare each edge with all others.

    Returns the same ``twin`` array as :func:`build_connectivity` for a manifold mesh.
    Each half-edge is tested against every half-edge at once (numpy), so this is the
    O(n^2) algorithm without Python's per-pair overhead. Past ``deadline`` (a
    ``time.perf_counter()`` value) it raises :class:`PairwiseTimeout`.
    """
    triangles = np.asarray(triangles, dtype=np.int64)
    start, end = half_edges(triangles)
    twin = np.full(len(start), -1, dtype=np.int64)
    for h in range(len(start)):
        if deadline is not None and h % 64 == 0 and time.perf_counter() > deadline:
            raise PairwiseTimeout(h / len(start))
        if twin[h] >= 0:
            continue
        match = np.flatnonzero((start == end[h]) & (end == start[h]))
        if len(match) == 1:
            twin[h], twin[match[0]] = match[0], h
    return twin


def close_two_sided(mesh, connectivity: Connectivity):
    """An open mesh made a closed, two-sided shell: each triangle and its turned-over copy.

    The copy of triangle ``(a, b, c)`` is ``(a', c', b')`` on duplicated vertices with
    opposite normals. Each edge keeps its twin on both sides; an edge with no single
    neighbour (open, non-manifold or misoriented) is joined to the same edge of the
    triangle's own copy. The result is closed, so its shadow volumes are closed and
    z-fail counts right; and since one of each triangle pair always faces the light,
    every dangling edge is a silhouette edge, as the thesis treats them, and an open
    surface shadows from either side. Returns ``(Mesh, Connectivity)``.
    """
    from .mesh import Mesh

    count, faces = len(mesh.positions), len(mesh.triangles)
    triangles = np.concatenate([mesh.triangles, mesh.triangles[:, [0, 2, 1]] + count])
    positions = np.concatenate([mesh.positions, mesh.positions])
    normals = np.concatenate([mesh.normals, -mesh.normals])
    # Half-edge k of the copy of face f runs the reverse of the original's half-edge 2 - k.
    original = np.arange(3 * faces)
    reverse = 3 * (faces + original // 3) + (2 - original % 3)
    twin = np.empty(6 * faces, np.int64)
    old = connectivity.twin
    has = old >= 0
    twin[original] = np.where(has, old, reverse)
    twin[reverse] = np.where(has, reverse[np.maximum(old, 0)], original)
    return Mesh(positions, normals, triangles), Connectivity(twin, 0, 0, 0)
