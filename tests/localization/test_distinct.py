"""Distinct-frame selection on a hand-made sequence of descriptors."""
from __future__ import annotations

import numpy as np
import pytest

from visilab.localization import auto_threshold, consecutive_distances, select_distinct

# 1-D "descriptors" (exact binary fractions): a robot that stands still (0, 0.125, 0.125),
# moves (3), creeps (3.5, 4, 4.5, 5: each step 0.5), jumps (10) and stands still (10.0625).
SEQUENCE = np.array([[0.0], [0.125], [0.125], [3.0], [3.5], [4.0], [4.5], [5.0], [10.0], [10.0625]])


def test_consecutive_distances():
    np.testing.assert_allclose(consecutive_distances(SEQUENCE),
                               [0.125, 0.0, 2.875, 0.5, 0.5, 0.5, 0.5, 5.0, 0.0625], atol=1e-12)


def test_paper_rule_compares_with_previous_frame():
    # D_i > 0.25: frames 3 (2.875), 4..7 (0.5 each) and 8 (5); frame 0 always.
    assert select_distinct(SEQUENCE, 0.25).tolist() == [0, 3, 4, 5, 6, 7, 8]
    assert select_distinct(SEQUENCE, 0.75).tolist() == [0, 3, 8]
    assert select_distinct(SEQUENCE, 0.5).tolist() == [0, 3, 8]  # strictly greater


def test_last_kept_rule_also_thins_a_slow_creep():
    # Against the last kept frame: 3 (3 from 0), 5 (1 from 3), 7 (1 from 4), 8.
    assert select_distinct(SEQUENCE, 0.75, reference="last-kept").tolist() == [0, 3, 5, 7, 8]


def test_auto_threshold_is_half_the_median_distance():
    # Median step 0.5: the standing-still frames (0.125, 0, 0.0625) are the repeats.
    theta = auto_threshold(SEQUENCE)
    assert theta == 0.25
    assert select_distinct(SEQUENCE, theta).tolist() == [0, 3, 4, 5, 6, 7, 8]
    assert select_distinct(SEQUENCE, auto_threshold(SEQUENCE, factor=1.0)).tolist() == [0, 3, 8]


def test_auto_threshold_ignores_a_robot_standing_still():
    # Six identical frames (GIST off only by float rounding), then steps of 1 and creeping of 0.25.
    still = np.zeros((6, 1)) + np.array([0, 1e-7, 0, 2e-7, 1e-7, 0])[:, None]
    moving = np.array([[1.0], [2.0], [2.25], [3.25], [4.25]])
    sequence = np.concatenate([still, moving])
    # The median of all steps (mostly zeros) would be 1e-7 and keep every frame.
    theta = auto_threshold(sequence)
    assert theta == 0.5
    assert select_distinct(sequence, theta).tolist() == [0, 6, 7, 9, 10]
    assert auto_threshold(np.zeros((5, 3))) == 0.0


def test_edge_cases_and_errors():
    assert select_distinct(np.zeros((0, 4)), 1.0).tolist() == []
    assert select_distinct(np.zeros((1, 4)), 1.0).tolist() == [0]
    with pytest.raises(ValueError, match="threshold"):
        select_distinct(SEQUENCE, -1.0)
    with pytest.raises(ValueError, match="reference"):
        select_distinct(SEQUENCE, 1.0, reference="next")
    with pytest.raises(ValueError, match="at least 2"):
        auto_threshold(SEQUENCE[:1])
