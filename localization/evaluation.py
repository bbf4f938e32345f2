"""Precision/recall of localisation results, with the paper's definitions.

For a threshold theta and each query with best place probability ``p``:

- ``p < theta``: **FN** (the query is declared "not in the map"), except that a query
  whose ground truth has no correct place among the model's places is then a correct
  rejection (**TN**, not part of recall);
- ``p >= theta`` and the best place is correct: **TP**;
- ``p >= theta`` otherwise: **FP**.

``precision = TP / (TP + FP)`` (undefined, ``None``, when nothing is accepted) and
``recall = TP / (TP + FN)``.

Calibration: the queries are put in 10 equal-width bins of their best place's
probability; a bin's *accuracy* is the fraction of its queries whose best place is
correct, its *confidence* their mean probability, and the expected calibration error is
``ECE = sum over bins |confidence - accuracy| * count / Q``. A calibrated localiser's
"p = 0.8" is right 8 times in 10, whatever the data. A place is correct when (poses) its map position lies
within ``tolerance`` metres (Euclidean, x, y, z) of the query's position, or (matches)
its image is one of the query's listed map images.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .dataset import Traversal

__all__ = ["DEFAULT_THRESHOLDS", "CALIBRATION_BINS", "reliability", "expected_calibration_error",
           "correct_places", "correctness", "unknown_map_images", "format_rows", "pr_table", "pr_curve",
           "summarize", "Evaluation",
           "format_table", "format_side_by_side", "format_metric"]

DEFAULT_THRESHOLDS = tuple(round(0.1 * i, 1) for i in range(1, 10))
CALIBRATION_BINS = 10


def correct_places(localizer, queries: Traversal, results, tolerance: float = 0.4) -> list[np.ndarray]:
    """For each result, the indices of the model's places that are correct for its query.

    Parameters
    ----------
    localizer : FabMapLocalizer
        Fitted; its ``place_names_`` and ``place_positions_`` are used.
    queries : Traversal
        With ``positions`` or ``matches``.
    results : sequence of Localization
        ``result.query`` names an image of ``queries``.
    tolerance : float
        Metres, for poses.

    Returns
    -------
    places : list of ndarray of int, one per result (empty: its place is not in the map)
    """
    if not queries.has_truth:
        raise ValueError(
            f"{queries.folder}: no ground truth (poses.csv or matches.csv) to evaluate against"
        )
    index = {n: i for i, n in enumerate(queries.names)}
    if queries.positions is not None:
        if localizer.place_positions_ is None:
            raise ValueError(
                f"{queries.folder} has poses.csv but the model's map had no poses; "
                "train on a map folder with poses.csv (or give the queries a matches.csv)"
            )
        if not (np.isfinite(tolerance) and tolerance >= 0):
            raise ValueError(f"tolerance must be a number >= 0, got {tolerance}")
        places = localizer.place_positions_
        return [np.flatnonzero(np.linalg.norm(places - queries.positions[index[res.query]], axis=1) <= tolerance)
                for res in results]
    place_of = {n: i for i, n in enumerate(localizer.place_names_)}
    return [np.array(sorted(place_of[n] for n in queries.matches[res.query] if n in place_of), dtype=np.int64)
            for res in results]


def correctness(localizer, queries: Traversal, results, tolerance: float = 0.4):
    """Which best places are correct, and which queries have a correct place at all
    (parameters as :func:`correct_places`).

    Returns
    -------
    correct : ndarray of shape (Q,), bool
    in_map : ndarray of shape (Q,), bool
    """
    places = correct_places(localizer, queries, results, tolerance)
    correct = np.array([res.best_place in p for res, p in zip(results, places)], dtype=bool)
    in_map = np.array([len(p) > 0 for p in places], dtype=bool)
    return correct, in_map


def unknown_map_images(map_names, queries: Traversal) -> list[tuple[str, str]]:
    """The ``(query, map image)`` rows of ``matches.csv`` whose map image is not among
    ``map_names`` (a typo, an image of another map, or one skipped as unreadable).

    Such a row can never be a correct answer, so a query with only such rows counts as
    having no place in the map. Empty for poses.
    """
    if queries.matches is None:
        return []
    known = set(map_names)
    return [(q, m) for q in queries.names for m in sorted(queries.matches.get(q, ())) if m not in known]


def format_rows(rows: list[tuple[str, str]], shown: int = 3) -> str:
    """``(query, map image)`` rows as a message lists them: the first few, then a count."""
    text = ", ".join(f"{q} -> {m}" for q, m in rows[:shown])
    return text + (f", ... ({len(rows) - shown} more)" if len(rows) > shown else "")


def _counts(prob, correct, in_map, theta):
    accepted = prob >= theta
    tp = int(np.count_nonzero(accepted & correct))
    fp = int(np.count_nonzero(accepted & ~correct))
    fn = int(np.count_nonzero(~accepted & in_map))
    tn = int(np.count_nonzero(~accepted & ~in_map))
    return tp, fp, fn, tn


def pr_table(probabilities, correct, in_map=None, thresholds=DEFAULT_THRESHOLDS) -> list[dict]:
    """One row per threshold: threshold, recall, precision, tp, fp, fn, tn.

    Parameters
    ----------
    probabilities : ndarray of shape (Q,)
        Best place probability of each query.
    correct : ndarray of shape (Q,), bool
    in_map : ndarray of shape (Q,), bool, optional
        Default: every query has a correct place.
    """
    prob, correct, in_map = _arrays(probabilities, correct, in_map)
    rows = []
    for theta in thresholds:
        tp, fp, fn, tn = _counts(prob, correct, in_map, float(theta))
        rows.append({
            "threshold": float(theta),
            "recall": tp / (tp + fn) if tp + fn else None,
            "precision": tp / (tp + fp) if tp + fp else None,
            "tp": tp, "fp": fp, "fn": fn, "tn": tn,
        })
    return rows


def table2_shape(fabmap: list[dict], star: list[dict]) -> int:
    """At how many rows of two :func:`pr_table` tables (FAB-MAP's, FAB-MAP*'s) FAB-MAP* has the
    higher recall at equal or better precision: the paper's Table 2 shows it at all 9 of
    experiment E2's thresholds and at 6 of E1's (below 0.4, FAB-MAP's precision is higher)."""
    count = 0
    for f, s in zip(fabmap, star, strict=True):
        if s["recall"] is None or s["precision"] is None:
            continue
        if s["recall"] > (f["recall"] or 0) and (f["precision"] is None or s["precision"] >= f["precision"]):
            count += 1
    return count


def pr_curve(probabilities, correct, in_map=None):
    """Recall and precision at every distinct threshold, highest first.

    Returns
    -------
    thresholds, recall, precision : ndarrays of shape (T,)
        Operating points where at least one query is accepted.
    """
    prob, correct, in_map = _arrays(probabilities, correct, in_map)
    thresholds = np.unique(prob)[::-1]
    recall, precision = [], []
    for theta in thresholds:
        tp, fp, fn, _ = _counts(prob, correct, in_map, theta)
        recall.append(tp / (tp + fn) if tp + fn else 0.0)
        precision.append(tp / (tp + fp))
    return thresholds, np.array(recall), np.array(precision)


def _arrays(probabilities, correct, in_map):
    prob = np.asarray(probabilities, dtype=np.float64)
    correct = np.asarray(correct, dtype=bool)
    in_map = np.ones_like(correct) if in_map is None else np.asarray(in_map, dtype=bool)
    if prob.ndim != 1 or correct.shape != prob.shape or in_map.shape != prob.shape:
        raise ValueError(f"probabilities, correct and in_map must have one shape (Q,), got "
                         f"{prob.shape}, {correct.shape}, {in_map.shape}")
    if not np.isfinite(prob).all():
        raise ValueError("probabilities contain non-finite values")
    if (correct & ~in_map).any():
        raise ValueError("a query cannot be correct without a correct place in the map")
    return prob, correct, in_map


def reliability(probabilities, correct, bins: int = CALIBRATION_BINS) -> list[dict]:
    """The reliability diagram's bins: equal-width bins of the best place's probability.

    Parameters
    ----------
    probabilities : ndarray of shape (Q,)
        Best place probability of each query, in [0, 1].
    correct : ndarray of shape (Q,), bool
        Whether that best place is correct.
    bins : int

    Returns
    -------
    bins : list of dict, one per bin, lowest first
        ``lo``, ``hi`` (bin edges; a probability on an edge belongs to the bin above it,
        1.0 to the last bin), ``count``, ``confidence`` (mean probability) and
        ``accuracy`` (fraction correct); both None for an empty bin.
    """
    prob, correct, _ = _arrays(probabilities, correct, None)
    if int(bins) < 1:
        raise ValueError(f"bins must be >= 1, got {bins}")
    if ((prob < 0) | (prob > 1)).any():
        raise ValueError("probabilities must lie in [0, 1]")
    bins = int(bins)
    which = np.minimum((prob * bins).astype(np.int64), bins - 1)
    rows = []
    for b in range(bins):
        inside = which == b
        count = int(np.count_nonzero(inside))
        rows.append({"lo": b / bins, "hi": (b + 1) / bins, "count": count,
                     "confidence": float(prob[inside].mean()) if count else None,
                     "accuracy": float(correct[inside].mean()) if count else None})
    return rows


def expected_calibration_error(probabilities, correct, bins: int = CALIBRATION_BINS) -> float:
    """``sum over bins |confidence - accuracy| * count / Q`` (see :func:`reliability`)."""
    rows = reliability(probabilities, correct, bins)
    total = sum(r["count"] for r in rows)
    if not total:
        raise ValueError("no queries to compute a calibration error of")
    return float(sum(abs(r["confidence"] - r["accuracy"]) * r["count"] for r in rows if r["count"]) / total)


@dataclass
class Evaluation:
    """Everything ``visilab evaluate`` reports."""

    table: list[dict]
    recall_at_100_precision: float | None
    auc: float | None
    top1: float
    queries: int
    curve: tuple[np.ndarray, np.ndarray, np.ndarray]
    calibration: dict  # {"ece": float, "bins": reliability(...)}

    @property
    def ece(self) -> float:
        return self.calibration["ece"]

    def as_dict(self, **extra) -> dict:
        return dict(extra, thresholds=self.table, recall_at_100_precision=self.recall_at_100_precision,
                    auc=self.auc, top1=self.top1, queries=self.queries, calibration=self.calibration)


def summarize(probabilities, correct, in_map=None, thresholds=DEFAULT_THRESHOLDS) -> Evaluation:
    """The table, recall at 100% precision, area under the PR curve and top-1 accuracy.

    ``recall_at_100_precision`` is the highest recall of any operating point without a
    false positive (0 when none has a true positive). ``auc`` is the area under the
    step-wise PR curve (average precision: ``sum (R_k - R_{k-1}) P_k`` over the distinct
    thresholds, highest first). Both are None when no query has a correct place in the
    map (recall is undefined). ``top1`` is the fraction of queries whose best place is
    correct, whatever its probability. ``calibration`` holds the expected calibration
    error and the reliability bins (:func:`reliability`).
    """
    prob, correct, in_map = _arrays(probabilities, correct, in_map)
    if len(prob) == 0:
        raise ValueError("no queries to evaluate")
    curve = pr_curve(prob, correct, in_map)
    _, recall, precision = curve
    perfect = recall[precision >= 1.0]
    r100 = float(perfect.max()) if len(perfect) else 0.0
    auc = float(np.sum(np.diff(np.concatenate([[0.0], recall])) * precision))
    if not in_map.any():
        r100 = auc = None
    calibration = {"ece": expected_calibration_error(prob, correct), "bins": reliability(prob, correct)}
    return Evaluation(pr_table(prob, correct, in_map, thresholds), r100, auc,
                      float(np.mean(correct)), int(len(prob)), curve, calibration)


def format_metric(value) -> str:
    """A summary number as printed: 4 decimals, "-" when undefined."""
    return "-" if value is None else f"{value:.4f}"


def format_table(table: list[dict]) -> str:
    """The rows as text, like the paper's Table 2; a TN column (correct rejections of
    queries whose place is not in the map) when there are any."""
    with_tn = any(row["tn"] for row in table)
    header = f"{'theta':>6} {'recall':>8} {'precision':>9} {'TP':>5} {'FP':>5} {'FN':>5}"
    lines = [header + (f" {'TN':>5}" if with_tn else "")]
    for row in table:
        r = "-" if row["recall"] is None else f"{100 * row['recall']:.2f}%"
        p = "-" if row["precision"] is None else f"{100 * row['precision']:.2f}%"
        lines.append(f"{row['threshold']:>6g} {r:>8} {p:>9} {row['tp']:>5} {row['fp']:>5} {row['fn']:>5}"
                     + (f" {row['tn']:>5}" if with_tn else ""))
    return "\n".join(lines)


def format_side_by_side(evaluations: dict) -> str:
    """Several methods' tables in one, recall / precision per method as in the paper's Table 2,
    then each method's recall at 100% precision, area under the curve and top-1."""
    labels = list(evaluations)
    lines = [f"{'theta':>6}" + "".join(f" {label + ' recall / precision':>30}" for label in labels)]
    tables = [evaluations[label].table for label in labels]
    for rows in zip(*tables):
        cells = ["-" if r["recall"] is None or r["precision"] is None
                 else f"{100 * r['recall']:.2f}% / {100 * r['precision']:.2f}%" for r in rows]
        lines.append(f"{rows[0]['threshold']:>6g}" + "".join(f" {cell:>30}" for cell in cells))
    for name, key in (("recall at 100% precision", "recall_at_100_precision"), ("area under the PR curve", "auc"),
                      ("top-1 correct", "top1"), ("calibration error (ECE)", "ece")):
        lines.append(f"{name:<26}" + "".join(f" {label} {format_metric(getattr(evaluations[label], key))}"
                                             for label in labels))
    return "\n".join(lines)
