"""The robot's route through the library, and the two traversals sampled along it.

The route is a serpentine up and down every aisle, linked through the corridors,
then back along the corridor to aisle 0 and up it again: a loop that revisits the
first places. Corners are rounded so the heading turns smoothly. Poses are rows
``(x, y, z, heading)``: metres, heading in degrees counter-clockwise from +x.
"""
from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np

from .layout import Layout, _check, _known
from .motion import EVEN, MotionParams, timed_route

POSE_DECIMALS = (4, 4, 4, 3)  # what poses.csv stores; poses are rounded to it before rendering


@dataclass(frozen=True)
class CameraParams:
    """The robot's camera: ``height`` above the floor (m), horizontal field of view (degrees)."""

    height: float = 1.2
    hfov_deg: float = 60.0

    def __post_init__(self):
        _check(0.2 <= self.height <= 1.9, f"camera height must be in 0.2..1.9 m, got {self.height}")
        _check(10.0 <= self.hfov_deg <= 120.0, f"camera field of view must be in 10..120 degrees, got {self.hfov_deg}")

    def to_dict(self) -> dict:
        return asdict(self)

    @classmethod
    def from_dict(cls, data: dict) -> CameraParams:
        return cls(**_known(cls, data))


def route_polyline(layout: Layout, corner_radius: float = 0.6) -> np.ndarray:
    """The route's centre line as a polyline of shape (M, 2), corners rounded to
    ``corner_radius`` (0: sharp corners, where a robot turns on the spot).

    The route keeps ``corridor_width / 3`` away from the shelf ends in the corridors.
    """
    p = layout.params
    south_y = layout.corridors[0].y1 - p.corridor_width / 3
    north_y = layout.corridors[1].y0 + p.corridor_width / 3
    xs = [layout.aisle_centre_x(a) for a in range(p.aisles)]
    points = [(xs[0], south_y)]
    at_north = False
    for a, x in enumerate(xs):
        if a > 0:
            points.append((x, north_y if at_north else south_y))
        at_north = not at_north
        points.append((x, north_y if at_north else south_y))
    # Back along the corridor where we are to aisle 0, and drive it again (the loop).
    end_y = north_y if at_north else south_y
    points.append((xs[0], end_y))
    points.append((xs[0], south_y if at_north else north_y))
    points = np.array(points, dtype=float)
    keep = np.concatenate([[True], np.hypot(*np.diff(points, axis=0).T) > 1e-9])
    return _round_corners(points[keep], corner_radius) if corner_radius > 0 else points[keep]


def points_along(polyline: np.ndarray, s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Points (N, 2) and unit tangents (N, 2) of ``polyline`` at arc lengths ``s`` (N,)."""
    seg = np.diff(polyline, axis=0)
    seg_len = np.hypot(seg[:, 0], seg[:, 1])
    keep = seg_len > 1e-9
    seg, seg_len = seg[keep], seg_len[keep]
    start = polyline[:-1][keep]
    cum = np.concatenate([[0.0], np.cumsum(seg_len)])
    s = np.clip(np.asarray(s, float), 0.0, cum[-1])
    k = np.clip(np.searchsorted(cum, s, side="right") - 1, 0, len(seg) - 1)
    t = ((s - cum[k]) / seg_len[k])[:, None]
    return start[k] + t * seg[k], seg[k] / seg_len[k][:, None]


def traversal_poses(layout: Layout, frames: int, camera: CameraParams, motion: MotionParams = EVEN,
                    rng: np.random.Generator | None = None, *, lateral_offset: float = 0.0,
                    heading_offset_deg: float = 0.0, heading_period_m: float = 6.0,
                    phase: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """Poses of one traversal, shape (frames, 4): ``x, y, z, heading`` rounded to what
    poses.csv stores, and what the robot does at each frame (indices into ``KINDS``).

    ``motion`` times the robot along the route, with ``rng`` choosing its stops. The
    heading is the route's tangent (or the turn on the spot) plus
    ``heading_offset_deg * sin(2 pi s / heading_period_m)`` at arc length ``s``, and
    ``lateral_offset`` moves the camera that far to the left of the route (negative:
    right), so the query camera looks a few degrees to either side of the map camera.
    """
    line = route_polyline(layout, 0.0 if motion.turns_on_the_spot else 0.6)
    timed = timed_route(line, frames, motion, rng if rng is not None else np.random.default_rng(0), phase)
    points, tangents = points_along(line, timed.s)
    normals = np.stack([-tangents[:, 1], tangents[:, 0]], axis=1)
    heading = np.where(np.isnan(timed.heading), np.degrees(np.arctan2(tangents[:, 1], tangents[:, 0])), timed.heading)
    if motion.turns_on_the_spot:
        # The sideways offset follows the heading, so the camera does not jump at a corner.
        rad = np.radians(heading)
        normals = np.stack([-np.sin(rad), np.cos(rad)], axis=1)
    xy = points + lateral_offset * normals
    heading = heading + heading_offset_deg * np.sin(2 * np.pi * timed.s / heading_period_m)
    heading = (heading + 180.0) % 360.0 - 180.0
    poses = np.column_stack([xy, np.full(frames, camera.height), heading])
    return quantise_poses(poses), timed.kind


def quantise_poses(poses: np.ndarray) -> np.ndarray:
    """Round poses to the decimals poses.csv keeps, so a stored pose re-renders the stored image."""
    out = np.array(poses, dtype=float)
    for c, d in enumerate(POSE_DECIMALS):
        out[:, c] = [float(f"{v:.{d}f}") for v in out[:, c]]
    return out


def route_length(layout: Layout) -> float:
    line = route_polyline(layout)
    return float(np.hypot(*np.diff(line, axis=0).T).sum())


def _round_corners(points: np.ndarray, radius: float, per_arc: int = 16) -> np.ndarray:
    """Replace each interior corner of a polyline by a circular arc of ``radius``
    (smaller where the legs are short)."""
    out = [points[0]]
    for i in range(1, len(points) - 1):
        a, b, c = points[i - 1], points[i], points[i + 1]
        u, v = b - a, c - b
        lu, lv = np.hypot(*u), np.hypot(*v)
        if lu < 1e-9 or lv < 1e-9:
            continue
        u, v = u / lu, v / lv
        turn = np.arctan2(u[0] * v[1] - u[1] * v[0], u @ v)
        if abs(turn) < 1e-6:
            out.append(b)
            continue
        r = min(radius, 0.45 * min(lu, lv) / max(np.tan(abs(turn) / 2), 1e-9))
        cut = r * np.tan(abs(turn) / 2)
        p0 = b - u * cut
        left = np.array([-u[1], u[0]]) * np.sign(turn)
        centre = p0 + left * r
        start = np.arctan2(*(p0 - centre)[::-1])
        angles = start + np.linspace(0.0, turn, per_arc)
        out.extend(centre + r * np.stack([np.cos(angles), np.sin(angles)], axis=1))
    out.append(points[-1])
    return np.array(out)
