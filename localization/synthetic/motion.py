"""A robot's timing along the route: stops, slow and fast stretches, turns on the spot.

A camera sampled at an even step along the route never sees the same view twice in a
row, so FAB-MAP*'s distinct-frame selection would have nothing to remove. A robot does:
it stops at shelves and before each corner, creeps near a stop, drives faster along
the corridors and turns on the spot at the corners. Frames are taken at a fixed rate,
so each of those slows the route down and repeats a view.

:func:`timed_route` turns a route and a frame count into one arc length and one
heading per frame, plus what the robot was doing (:data:`KINDS`) at each frame.
"""
from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np

from .layout import _check, _known

KINDS = ("drive", "slow", "stop", "turn")  # what the robot does at a frame; indices into it are stored


@dataclass(frozen=True)
class MotionParams:
    """How the robot drives the route. :data:`EVEN` (no stops, creeping, speed-up or turns):
    frames evenly spaced along rounded corners.

    Parameters
    ----------
    stop_share : float in [0, 0.6]
        Share of all frames taken standing still, split at random among the stops:
        one before every corner and ``shelf_stops`` at random shelves in the aisles.
    shelf_stops : int
        Stops at shelves (each inside a slow stretch).
    slow_share : float in [0, 0.6]
        Share of the route's length driven at ``slow_speed``, around the shelf stops.
    slow_speed : float in (0, 1]
        Creeping speed, as a fraction of the aisle speed.
    corridor_speed : float >= 1
        Speed along the corridors, as a fraction of the aisle speed.
    turn_deg_per_frame : float
        Turning speed on the spot at the corners; 0 drives round the corners instead.
    """

    stop_share: float = 0.25
    shelf_stops: int = 6
    slow_share: float = 0.1
    slow_speed: float = 0.15
    corridor_speed: float = 1.5
    turn_deg_per_frame: float = 15.0

    def __post_init__(self):
        _check(0.0 <= self.stop_share <= 0.6, f"stop share must be in 0..0.6, got {self.stop_share}")
        _check(isinstance(self.shelf_stops, int) and self.shelf_stops >= 0,
               f"shelf stops must be a whole number >= 0, got {self.shelf_stops!r}")
        _check(0.0 <= self.slow_share <= 0.6, f"slow share must be in 0..0.6, got {self.slow_share}")
        _check(0.0 < self.slow_speed <= 1.0, f"slow speed must be in (0, 1], got {self.slow_speed}")
        _check(self.corridor_speed >= 1.0, f"corridor speed must be >= 1, got {self.corridor_speed}")
        _check(0.0 <= self.turn_deg_per_frame <= 90.0,
               f"turning speed must be in 0..90 degrees a frame, got {self.turn_deg_per_frame}")

    @property
    def turns_on_the_spot(self) -> bool:
        return self.turn_deg_per_frame > 0

    def to_dict(self) -> dict:
        return asdict(self)

    @classmethod
    def from_dict(cls, data: dict) -> MotionParams:
        return cls(**_known(cls, data))


EVEN = MotionParams(0.0, 0, 0.0, 1.0, 1.0, 0.0)  # the camera of generator version 1: an even step


@dataclass(frozen=True)
class TimedRoute:
    """One frame each: arc length ``s`` (m), ``heading`` (degrees; NaN where it is the
    route's tangent) and ``kind`` (index into :data:`KINDS`)."""

    s: np.ndarray
    heading: np.ndarray
    kind: np.ndarray


def timed_route(polyline: np.ndarray, frames: int, motion: MotionParams, rng: np.random.Generator,
                phase: float = 0.0) -> TimedRoute:
    """When the robot is where along ``polyline`` (sharp corners when it turns on the spot).

    The moving frames are evenly spaced in time, ``phase`` of a time step late; the stop
    and turn frames are inserted where they happen.
    """
    if frames < 2:
        raise ValueError(f"a traversal needs at least 2 frames, got {frames}")
    seg = np.diff(polyline, axis=0)
    seg_len = np.hypot(seg[:, 0], seg[:, 1])
    cum = np.concatenate([[0.0], np.cumsum(seg_len)])
    total = cum[-1]
    corners = _corners(polyline, cum) if motion.turns_on_the_spot else []
    turn_frames = [max(1, int(np.ceil(abs(angle) / motion.turn_deg_per_frame))) for _, angle, _ in corners]
    shelf_s = _shelf_stops(polyline, cum, motion.shelf_stops, rng)
    stop_s = sorted([s for s, _, _ in corners] + shelf_s)
    stopped = round(motion.stop_share * frames)
    budget = min(frames // 2, frames - 2)
    if stopped + sum(turn_frames) > budget:
        # Few frames: stops and turns shrink to half of them, so the route is still covered.
        scale = budget / (stopped + sum(turn_frames))
        stopped = int(stopped * scale)
        turn_frames = [int(n * scale) for n in turn_frames]  # 0: the heading jumps at that corner
    stop_frames = _split(stopped, len(stop_s), rng)
    moving = frames - sum(stop_frames) - sum(turn_frames)

    # Time to reach each arc length: slow around the shelf stops, fast along the corridors.
    speed = np.where(np.abs(seg[:, 0]) > np.abs(seg[:, 1]), motion.corridor_speed, 1.0)
    fine_s = np.linspace(0.0, total, max(2000, int(total / 0.005)))
    fine_v = speed[np.clip(np.searchsorted(cum, fine_s, side="right") - 1, 0, len(seg) - 1)]
    half = motion.slow_share * total / max(1, len(shelf_s)) / 2
    for s in shelf_s:
        fine_v = np.where(np.abs(fine_s - s) < half, np.minimum(fine_v, motion.slow_speed), fine_v)
    fine_t = np.concatenate([[0.0], np.cumsum(np.diff(fine_s) / fine_v[1:])])
    step = fine_t[-1] / (moving - 1 + phase)
    t = np.minimum((np.arange(moving) + phase) * step, fine_t[-1])
    move_s = np.interp(t, fine_t, fine_s)
    move_kind = np.where(np.interp(move_s, fine_s, fine_v) < 1.0, KINDS.index("slow"), KINDS.index("drive"))

    s_out, heading_out, kind_out = [], [], []
    # (arc length, frames, kind, heading at the start, turn): a corner's stop faces the way
    # the robot came, then it turns.
    corner_heading = {s: h0 for s, _, h0 in corners}
    events = sorted([(s, n, "stop", corner_heading.get(s, np.nan), 0.0) for s, n in zip(stop_s, stop_frames)]
                    + [(s + 1e-9, n, "turn", h0, angle) for (s, angle, h0), n in zip(corners, turn_frames)])
    e = 0
    for s, kind in zip(move_s, move_kind):
        while e < len(events) and events[e][0] <= s:
            _emit(events[e], s_out, heading_out, kind_out)
            e += 1
        s_out.append(s)
        heading_out.append(np.nan)
        kind_out.append(kind)
    for event in events[e:]:
        _emit(event, s_out, heading_out, kind_out)
    return TimedRoute(np.array(s_out), np.array(heading_out), np.array(kind_out, dtype=np.int8))


def _emit(event, s_out, heading_out, kind_out):
    s, n, kind, h0, angle = event
    for k in range(n):
        s_out.append(s)
        heading_out.append(h0 + angle * (k + 1) / n)
        kind_out.append(KINDS.index(kind))


def _corners(polyline, cum):
    """(arc length, turn in degrees, heading before it) of each interior vertex that turns."""
    out = []
    for i in range(1, len(polyline) - 1):
        u, v = polyline[i] - polyline[i - 1], polyline[i + 1] - polyline[i]
        angle = np.degrees(np.arctan2(u[0] * v[1] - u[1] * v[0], u @ v))
        if abs(angle) > 1e-6:
            out.append((float(cum[i]), float(angle), float(np.degrees(np.arctan2(u[1], u[0])))))
    return out


def _shelf_stops(polyline, cum, count, rng):
    """``count`` arc lengths in the aisles (legs along y), at least 1 m from their ends."""
    legs = [i for i in range(len(polyline) - 1)
            if abs(polyline[i + 1, 1] - polyline[i, 1]) > abs(polyline[i + 1, 0] - polyline[i, 0])
            and cum[i + 1] - cum[i] > 2.0]
    if not legs or count == 0:
        return []
    picks = rng.choice(len(legs), count, replace=count > len(legs))
    return sorted(float(rng.uniform(cum[legs[k]] + 1.0, cum[legs[k] + 1] - 1.0)) for k in picks)


def _split(total, parts, rng):
    """``total`` frames split into ``parts`` random shares of similar size (largest remainder)."""
    if parts == 0:
        return []
    weights = rng.uniform(0.5, 1.5, parts)
    exact = total * weights / weights.sum()
    counts = np.floor(exact).astype(int)
    counts[np.argsort(counts - exact)[: total - counts.sum()]] += 1
    return counts.tolist()
