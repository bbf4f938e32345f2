"""The match plot: each query's chosen map frame against the truth, drawn as counted."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from visilab.localization.dataset import Traversal
from visilab.localization.match_plot import match_figure, match_panel
from visilab.localization.pipeline import Localization


class _Model:
    """Three places kept from five map frames (as FAB-MAP* keeps distinct frames)."""
    place_names_ = ["m0.png", "m2.png", "m4.png"]
    place_frames_ = np.array([0, 2, 4])
    place_positions_ = None
    n_training_frames_ = 5
    accept_threshold = 0.5


def _answer(query, best, probability):
    return Localization(query, best, _Model.place_names_[best], probability, 1 - probability, np.zeros(4))


QUERIES = Traversal(Path("q"), ["q0.png", "q1.png", "q2.png", "q3.png"], matches={
    "q0.png": frozenset({"m0.png", "m1.png"}),  # m1.png is a map frame but not a place
    "q1.png": frozenset({"m2.png"}),
    "q2.png": frozenset({"m4.png", "m2.png"}),
    "q3.png": frozenset(),  # not in the map
})
# q1.png was skipped (unreadable): the panel keeps each answer's own query frame.
ANSWERS = [_answer("q0.png", 0, 0.9), _answer("q2.png", 0, 0.8), _answer("q3.png", 1, 0.2)]


def test_the_panel_holds_frames_answers_and_every_correct_place():
    panel = match_panel("FAB-MAP*", _Model(), QUERIES, ANSWERS)
    assert panel.query_frames.tolist() == [0, 2, 3]
    assert panel.chosen_frames.tolist() == [0, 0, 2]
    assert panel.accepted.tolist() == [True, True, False] and panel.theta == 0.5
    assert panel.correct.tolist() == [True, False, False]
    assert panel.in_map.tolist() == [True, True, False]  # q3.png lists no map image
    assert sorted(map(tuple, panel.truth.tolist())) == [(0, 0), (2, 2), (2, 4)]
    assert (panel.n_queries, panel.n_map_frames) == (4, 5)


def test_each_answer_is_drawn_once_in_its_group_and_counted_in_the_title():
    fig = match_figure([match_panel("FAB-MAP*", _Model(), QUERIES, ANSWERS, theta=0.85)])
    ax = fig.axes[0]
    drawn = {c.get_label(): c.get_offsets().tolist() for c in ax.collections}
    assert drawn == {"correct places": [[0, 0], [2, 2], [2, 4]], "accepted, right": [[0, 0]],
                     "accepted, wrong": [], "rejected, was right": [], "rejected, was wrong": [[2, 0], [3, 2]]}
    assert ax.get_title() == "FAB-MAP*: 1 right, 0 wrong, 2 rejected (p < 0.85)"
    assert ax.get_xlim() == (-0.5, 3.5) and ax.get_ylim() == (-0.5, 4.5)
