"""Evaluation counts on hand-made cases (the paper's TP/FP/FN)."""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from visilab.localization import pr_table, summarize
from visilab.localization.dataset import Traversal
from visilab.localization.evaluation import (
    correctness,
    expected_calibration_error,
    format_rows,
    reliability,
    table2_shape,
    unknown_map_images,
)
from visilab.localization.pipeline import Localization

PROB = np.array([0.95, 0.85, 0.6, 0.45, 0.3, 0.05])
CORRECT = np.array([True, False, True, True, False, True])


def test_counts_per_threshold():
    rows = {r["threshold"]: r for r in pr_table(PROB, CORRECT, thresholds=[0.1, 0.5, 0.9, 0.99])}
    assert (rows[0.1]["tp"], rows[0.1]["fp"], rows[0.1]["fn"]) == (3, 2, 1)
    assert rows[0.1]["recall"] == pytest.approx(3 / 4) and rows[0.1]["precision"] == pytest.approx(3 / 5)
    assert (rows[0.5]["tp"], rows[0.5]["fp"], rows[0.5]["fn"]) == (2, 1, 3)
    assert (rows[0.9]["tp"], rows[0.9]["fp"], rows[0.9]["fn"]) == (1, 0, 5)
    assert rows[0.9]["precision"] == 1.0
    assert rows[0.99]["precision"] is None and rows[0.99]["recall"] == 0.0


def test_threshold_equal_to_probability_accepts():
    rows = pr_table([0.4], [True], thresholds=[0.4])
    assert rows[0]["tp"] == 1


def test_rejected_query_without_a_place_in_the_map_is_a_true_negative():
    rows = pr_table([0.9, 0.2, 0.8], [True, False, False], [True, False, False], thresholds=[0.5])
    assert (rows[0]["tp"], rows[0]["fp"], rows[0]["fn"], rows[0]["tn"]) == (1, 1, 0, 1)


def test_summary_metrics():
    ev = summarize(PROB, CORRECT)
    # Recall = TP / (TP + FN) with FN = every rejected query, so its denominator shrinks
    # by the FPs. Sweep (TP, FP, FN): 0.95 (1,0,5) R 1/6 P 1; 0.85 (1,1,4) R 1/5 P 1/2;
    # 0.6 (2,1,3) R 2/5 P 2/3; 0.45 (3,1,2) R 3/5 P 3/4; 0.3 (3,2,1) R 3/4 P 3/5; 0.05 (4,2,0).
    assert ev.recall_at_100_precision == pytest.approx(1 / 6)
    recall = [1 / 6, 1 / 5, 2 / 5, 3 / 5, 3 / 4, 1]
    precision = [1, 1 / 2, 2 / 3, 3 / 4, 3 / 5, 4 / 6]
    expected_auc = sum((r - r0) * p for r, r0, p in zip(recall, [0] + recall[:-1], precision))
    assert ev.auc == pytest.approx(expected_auc)
    assert ev.top1 == pytest.approx(4 / 6) and ev.queries == 6
    data = json.loads(json.dumps(ev.as_dict(method="fabmap")))
    assert {"thresholds", "recall_at_100_precision", "auc", "top1", "method", "queries"} <= set(data)
    assert {"threshold", "recall", "precision", "tp", "fp", "fn"} <= set(data["thresholds"][0])


def test_no_perfect_operating_point_gives_zero():
    assert summarize([0.9, 0.5], [False, True]).recall_at_100_precision == 0.0


class _Model:
    place_names_ = ["a.png", "b.png", "c.png"]
    place_positions_ = np.array([[0.0, 0, 0], [1.0, 0, 0], [5.0, 0, 0]])


def _result(query, best):
    return Localization(query, best, _Model.place_names_[best], 0.9, 0.0, np.zeros(4))


def test_correctness_by_distance_and_by_matches():
    q = Traversal(Path("q"), ["1.png", "2.png", "3.png"], positions=np.array([[0.9, 0.3, 0], [4.0, 0, 0], [20.0, 0, 0]]))
    correct, in_map = correctness(_Model(), q, [_result("1.png", 1), _result("2.png", 1), _result("3.png", 2)], 0.4)
    assert correct.tolist() == [True, False, False] and in_map.tolist() == [True, False, False]
    q = Traversal(Path("q"), ["1.png", "2.png"], matches={"1.png": frozenset({"b.png", "c.png"}), "2.png": frozenset()})
    correct, in_map = correctness(_Model(), q, [_result("1.png", 2), _result("2.png", 0)])
    assert correct.tolist() == [True, False] and in_map.tolist() == [True, False]
    with pytest.raises(ValueError, match="ground truth"):
        correctness(_Model(), Traversal(Path("q"), ["1.png"]), [_result("1.png", 0)])


def test_unknown_map_images_are_rows_naming_no_map_frame():
    q = Traversal(Path("q"), ["1.png", "2.png", "3.png"],
                  matches={"1.png": frozenset({"b.png", "B.png"}), "2.png": frozenset({"a2.png"}), "3.png": frozenset({"zz.png"})})
    assert unknown_map_images(["a.png", "a2.png", "b.png"], q) == [("1.png", "B.png"), ("3.png", "zz.png")]
    assert unknown_map_images(["a.png"], Traversal(Path("q"), ["1.png"], positions=np.zeros((1, 3)))) == []


def test_rows_are_listed_first_few_then_counted():
    rows = [(f"q{i}.png", f"m{i}.png") for i in range(5)]
    assert format_rows(rows[:2]) == "q0.png -> m0.png, q1.png -> m1.png"
    assert format_rows(rows) == "q0.png -> m0.png, q1.png -> m1.png, q2.png -> m2.png, ... (2 more)"


def test_reliability_bins_on_a_hand_made_case():
    # Bin [0.9, 1]: 0.95 (right), 0.92 (wrong), 1.0 (right); bin [0.3, 0.4): 0.3 (wrong, on
    # the edge: the bin above); bin [0, 0.1): 0.05 (right).
    prob = [0.95, 0.92, 1.0, 0.3, 0.05]
    correct = [True, False, True, False, True]
    bins = reliability(prob, correct)
    assert len(bins) == 10 and bins[0]["lo"] == 0.0 and bins[-1]["hi"] == 1.0
    assert [b["count"] for b in bins] == [1, 0, 0, 1, 0, 0, 0, 0, 0, 3]
    assert bins[9]["confidence"] == pytest.approx((0.95 + 0.92 + 1.0) / 3)
    assert bins[9]["accuracy"] == pytest.approx(2 / 3)
    assert bins[3]["accuracy"] == 0.0 and bins[0]["accuracy"] == 1.0
    assert bins[1]["confidence"] is None and bins[1]["accuracy"] is None
    gaps = abs((0.95 + 0.92 + 1.0) / 3 - 2 / 3) * 3 + abs(0.3 - 0) + abs(0.05 - 1)
    assert expected_calibration_error(prob, correct) == pytest.approx(gaps / 5)


def test_a_calibrated_localiser_has_no_calibration_error_and_an_overconfident_one_has():
    # p = 0.8 right 8 times in 10 and p = 0.25 right once in 4: calibrated.
    prob = [0.8] * 10 + [0.25] * 4
    assert expected_calibration_error(prob, [True] * 8 + [False] * 2 + [True] + [False] * 3) == pytest.approx(0)
    # Always sure, right half the time: ECE 0.5.
    assert expected_calibration_error([1.0] * 4, [True, False, True, False]) == pytest.approx(0.5)


def test_summary_reports_calibration():
    ev = summarize(PROB, CORRECT)
    data = json.loads(json.dumps(ev.as_dict()))
    assert data["calibration"]["ece"] == pytest.approx(expected_calibration_error(PROB, CORRECT))
    assert [set(b) for b in data["calibration"]["bins"]] == [{"lo", "hi", "count", "confidence", "accuracy"}] * 10
    assert sum(b["count"] for b in data["calibration"]["bins"]) == len(PROB)


def test_reliability_refuses_a_probability_outside_0_1():
    with pytest.raises(ValueError, match=r"\[0, 1\]"):
        reliability([1.2], [True])


# The paper's Table 2 (recall %, precision %), theta 0.9 down to 0.1: FAB-MAP, FAB-MAP*.
PAPER_E1 = ([(1.79, 100), (5.52, 97.56), (9.10, 95.65), (12.69, 93.88), (17.93, 92.86), (26.07, 93.56), (37.24, 93.10),
             (51.72, 89.29), (69.93, 86.51)],
            [(9.94, 100), (21.55, 100), (31.49, 96.61), (43.65, 96.94), (49.17, 96.84), (60.22, 96.08), (76.01, 87.41),
             (82.68, 84.76), (88.45, 83.04)])
PAPER_E2 = ([(4.13, 98.24), (6.90, 97.41), (8.31, 96.85), (10.46, 95.11), (12.42, 94.07), (20.81, 90.34), (37.25, 88.22),
             (42.55, 86.96), (56.97, 85.71)],
            [(8.29, 100), (15.47, 100), (24.86, 100), (33.15, 98.24), (40.88, 98.37), (53.59, 95.98), (74.03, 94.03),
             (81.22, 93.04), (89.50, 92.98)])


@pytest.mark.parametrize(("experiment", "shape"), [(PAPER_E1, 6), (PAPER_E2, 9)])
def test_table2_shape_of_the_papers_own_table(experiment, shape):
    # Higher recall at equal or better precision: all of E2; E1 only from theta 0.4 up.
    fabmap, star = ([{"recall": r, "precision": p} for r, p in rows] for rows in experiment)
    assert table2_shape(fabmap, star) == shape
    assert table2_shape(star, fabmap) == 0
