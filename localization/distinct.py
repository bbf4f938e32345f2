"""Distinct-frame selection by GIST distance (the FAB-MAP* pre-processing step)."""
from __future__ import annotations

import numpy as np

__all__ = ["consecutive_distances", "auto_threshold", "select_distinct"]

# Identical images differ in GIST only by float rounding (about 1e-7 of the largest step).
SAME_IMAGE = 1e-4
DISTANCE_BLOCK = 4096


def consecutive_distances(descriptors: np.ndarray) -> np.ndarray:
    """Euclidean distances between consecutive rows.

    Parameters
    ----------
    descriptors : ndarray of shape (N, D)

    Returns
    -------
    distances : ndarray of shape (N - 1,)
        ``distances[i - 1] = ||descriptors[i] - descriptors[i - 1]||``.
    """
    d = _check(descriptors)
    out = np.empty(max(len(d) - 1, 0))
    for start in range(0, len(out), DISTANCE_BLOCK):  # float64 a block at a time, not a copy of all
        block = d[start:start + DISTANCE_BLOCK + 1].astype(np.float64)
        out[start:start + DISTANCE_BLOCK] = np.linalg.norm(np.diff(block, axis=0), axis=1)
    return out


def auto_threshold(descriptors: np.ndarray, factor: float = 0.5) -> float:
    """The automatic theta_GIST: half the median distance between consecutive frames
    that are not the same image.

    The paper picks theta_GIST "by experiment" to drop repeated observations (a robot
    standing still or creeping gives runs of near-identical frames). Without an
    experiment, the median consecutive distance is the sequence's typical step, and a
    frame that changed less than half a typical step is taken as a repeat. On a
    sequence without repeats this drops few frames (6 of 200 on Gardens Point day_left);
    ``factor=1`` would drop half of any sequence.

    Parameters
    ----------
    descriptors : ndarray of shape (N, D), N >= 2

    Returns
    -------
    theta : float
    """
    d = _check(descriptors)
    if len(d) < 2:
        raise ValueError("an automatic GIST threshold needs at least 2 frames")
    if not factor > 0:
        raise ValueError(f"factor must be > 0, got {factor}")
    dist = consecutive_distances(d)
    # The typical step is the robot's while it moves: a robot standing still for a third
    # of the run would otherwise pull the median to zero and keep every creeping frame.
    moving = dist[dist > SAME_IMAGE * dist.max()]
    return float(factor * np.median(moving)) if len(moving) else 0.0


def select_distinct(descriptors: np.ndarray, threshold: float, reference: str = "previous") -> np.ndarray:
    """Indices of the distinct frames.

    Frame 0 is always kept. Frame i (i >= 1) is kept when its distance exceeds
    ``threshold`` (strictly), measured against frame i - 1 (``reference="previous"``, the
    paper's rule) or against the last kept frame (``reference="last-kept"``, which also
    thins out slow drifts that never change much from one frame to the next).

    Parameters
    ----------
    descriptors : ndarray of shape (N, D)
    threshold : float
        theta_GIST, >= 0.
    reference : {"previous", "last-kept"}

    Returns
    -------
    kept : ndarray of shape (M,), int64
        Increasing frame indices, ``kept[0] == 0`` when N > 0.
    """
    d = _check(descriptors)
    if not (np.isfinite(threshold) and threshold >= 0):
        raise ValueError(f"GIST threshold must be a finite number >= 0, got {threshold}")
    if len(d) == 0:
        return np.zeros(0, dtype=np.int64)
    if reference == "previous":
        dist = consecutive_distances(d)
        return np.concatenate([[0], 1 + np.flatnonzero(dist > threshold)]).astype(np.int64)
    if reference == "last-kept":
        kept = [0]
        for i in range(1, len(d)):
            if np.linalg.norm(d[i].astype(np.float64) - d[kept[-1]]) > threshold:
                kept.append(i)
        return np.asarray(kept, dtype=np.int64)
    raise ValueError(f"reference must be 'previous' or 'last-kept', got {reference!r}")


def _check(descriptors) -> np.ndarray:
    d = np.asarray(descriptors)
    if d.ndim != 2:
        raise ValueError(f"descriptors must have shape (N, D), got {d.shape}")
    if not np.isfinite(d).all():
        raise ValueError("descriptors contain non-finite values")
    return d
