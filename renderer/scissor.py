"""Where on screen an occluder's shadow volume can change a stencil count: a scissor rectangle.

Shadow volumes are fill-bound: their sides run to infinity and are rasterised wherever
they project. But a count can only change where the volume holds a visible surface, and
every surface lies in the scene's box (the room). So only the part of the volume inside
the box matters: the convex region swept from the light through the occluder's bounding
box, beyond it, clipped to the scene box (Doom 3's and Everitt & Kilgard's scissor). Its
screen rectangle is the bound of its vertices' projections; outside it the volume counts
0 at every visible surface, so the counts are unchanged. Where the region reaches behind
the eye, it is cut at the near plane (what the rasteriser keeps of it).
"""
from __future__ import annotations

import itertools

import numpy as np

EPS = 1e-6


def box_corners(lower, upper) -> np.ndarray:
    """(8, 3) corners of the axis-aligned box."""
    lower, upper = np.asarray(lower, float), np.asarray(upper, float)
    return np.array([[(lower, upper)[i][0], (lower, upper)[j][1], (lower, upper)[k][2]]
                     for i, j, k in itertools.product((0, 1), repeat=3)])


_BOX_EDGES = [(a, b) for a, b in itertools.combinations(range(8), 2) if bin(a ^ b).count("1") == 1]


def _segment_hits_box(origin, points, lower, upper) -> np.ndarray:
    """Per point: does the segment from ``origin`` to it cross the box (slab test)?"""
    d = points - origin
    with np.errstate(divide="ignore", invalid="ignore"):
        t0, t1 = (lower - origin) / d, (upper - origin) / d
    near = np.where(np.abs(d) < EPS, np.where((origin >= lower - EPS) & (origin <= upper + EPS), -np.inf, np.inf),
                    np.minimum(t0, t1))
    far = np.where(np.abs(d) < EPS, np.where((origin >= lower - EPS) & (origin <= upper + EPS), np.inf, -np.inf),
                   np.maximum(t0, t1))
    enter, leave = near.max(axis=1), far.min(axis=1)
    return (enter <= leave + EPS) & (leave >= -EPS) & (enter <= 1 + EPS)


def _exit_points(origin, points, lower, upper) -> np.ndarray:
    """Where the rays from ``origin`` through ``points`` leave the box (origin inside it)."""
    d = points - origin
    with np.errstate(divide="ignore", invalid="ignore"):
        s = np.where(d > EPS, (upper - origin) / d, np.where(d < -EPS, (lower - origin) / d, np.inf)).min(axis=1)
    return origin + s[:, None] * d


def swept_region_points(light, lower, upper, room_lower, room_upper) -> np.ndarray:
    """The vertices (a superset) of the region swept from ``light`` through the box
    ``lower``-``upper``, beyond it, inside the room box: what a volume can shadow."""
    light = np.asarray(light, float)
    room_lower, room_upper = np.asarray(room_lower, float), np.asarray(room_upper, float)
    corners = box_corners(lower, upper)
    candidates = [corners, _exit_points(light, corners, room_lower, room_upper)]
    room = box_corners(room_lower, room_upper)
    candidates.append(room[_segment_hits_box(light, room, np.asarray(lower, float), np.asarray(upper, float))])
    # Room edges crossing the region's sides: the planes through the light and two corners,
    # all 28 planes against all 12 edges at once.
    a, b = room[[e[0] for e in _BOX_EDGES]], room[[e[1] for e in _BOX_EDGES]]
    i, j = np.array(list(itertools.combinations(range(8), 2))).T
    normals = np.cross(corners[i] - light, corners[j] - light)  # (28, 3)
    da, db = (a - light) @ normals.T, (b - light) @ normals.T  # (12, 28)
    crossing = da * db < 0
    t = da[crossing] / (da[crossing] - db[crossing])
    edge = np.nonzero(crossing)[0]
    points = a[edge] + t[:, None] * (b[edge] - a[edge])
    grown = np.asarray(lower, float) - 1e-4, np.asarray(upper, float) + 1e-4
    candidates.append(points[_segment_hits_box(light, points, *grown)])
    return np.concatenate(candidates)


def scissor_rect(points: np.ndarray, view_proj: np.ndarray, size: tuple[int, int],
                 near: float = 0.05) -> tuple[int, int, int, int]:
    """The window rectangle (x, y, width, height; GL's bottom-left origin) covering the convex
    hull of ``points`` where it lies beyond the near plane (clip w >= ``near``): what can be
    rasterised of it."""
    width, height = size
    if len(points) == 0:
        return 0, 0, 0, 0
    clip = np.c_[points, np.ones(len(points))] @ np.asarray(view_proj, float).T
    front, behind = clip[clip[:, 3] >= near], clip[clip[:, 3] < near]
    if len(behind) and len(front):
        # The hull meets the near plane in the hull of where the chords from the points
        # in front to those behind cross it.
        wf, wb = front[:, None, 3], behind[None, :, 3]
        t = (wf - near) / (wf - wb)
        front = np.concatenate([front, (front[:, None] + t[..., None] * (behind[None] - front[:, None])).reshape(-1, 4)])
    if len(front) == 0:
        return 0, 0, 0, 0
    ndc = front[:, :2] / front[:, 3:4]
    (x0, y0), (x1, y1) = np.clip(ndc.min(axis=0), -1, 1), np.clip(ndc.max(axis=0), -1, 1)
    left, bottom = int(np.floor((x0 + 1) / 2 * width)) - 1, int(np.floor((y0 + 1) / 2 * height)) - 1
    right, top = int(np.ceil((x1 + 1) / 2 * width)) + 1, int(np.ceil((y1 + 1) / 2 * height)) + 1  # a pixel of margin
    left, bottom, right, top = max(0, left), max(0, bottom), min(width, right), min(height, top)
    return left, bottom, max(0, right - left), max(0, top - bottom)
