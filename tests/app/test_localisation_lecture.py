"""The localisation lecture's claims, checked on the study it is given on: the built-in library
(rendered and trained once, as the study app's first start does)."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from visilab.app.lesson_state import apply_localize
from visilab.app.lessons import load_lecture
from visilab.app.localize_lab import LocalizeLab

LECTURE = load_lecture("appearance-based-localisation")


@pytest.fixture(scope="module")
def lab(gl_context):
    lab = LocalizeLab()
    lab.load(None)
    lab.wait()  # a worker that finds no library leaves its rendering to the GL thread, as in the app
    lab.run_main_thread_work(lambda: None)
    lab.wait()
    assert lab.ready, lab.error
    return lab


def at_step(lab: LocalizeLab, name: str, **changes):
    """The lab as the lecture's step ``name`` leaves it (``changes``: what the teacher then does)."""
    lesson = next(lesson for lesson in LECTURE.lessons if lesson.name == name)
    apply_localize(lab, lesson.localize.replace(**changes))
    assert not lab.busy
    return lab


def test_the_map_run_has_a_route_and_each_query_an_answer(lab):
    at_step(lab, "the-map-run")
    assert lab.route()["route"].shape[0] == len(lab.study.map.names) > 100
    assert lab.current().best_name


def test_the_distinct_frames_drop_the_robots_stops(lab):
    at_step(lab, "gist-and-distinct-frames")
    kept = lab.kept_frames()
    assert len(kept) < 0.9 * len(lab.study.map.names)
    dropped = np.setdiff1d(np.arange(len(lab.study.map.names)), kept)
    runs = np.split(dropped, np.flatnonzero(np.diff(dropped) != 1) + 1)
    assert max(len(run) for run in runs) >= 3  # a stop: frames in a row that look alike


def test_the_query_and_its_place_share_words_of_the_vocabulary(lab):
    at_step(lab, "visual-words")
    localizer = lab.view.results.localizer
    assert localizer.vocabulary_.centers_.shape[0] >= 100
    explanation, picture = lab.explain()
    assert explanation.best_name == lab.current().best_name and picture.ndim == 3


def test_the_chow_liu_tree_spans_the_vocabulary(lab):
    at_step(lab, "the-chow-liu-tree")
    tree = lab.view.results.localizer.tree_
    words = len(tree.parents_)
    assert words == lab.view.results.localizer.vocabulary_.centers_.shape[0]
    assert np.count_nonzero(tree.parents_ < 0) == 1 and len(tree.order_) == words  # one root, every word reached


def test_the_stepped_query_puts_most_of_p_on_one_right_place(lab):
    answer = at_step(lab, "one-query-stepped").current()
    assert answer.verdict == "TP" and answer.top[0].correct and answer.probability >= 0.5


def test_at_the_robots_stop_fabmap_splits_p_and_fabmap_star_does_not(lab):
    fabmap = at_step(lab, "the-robots-stop").current()
    assert lab.method == "fabmap"
    assert not fabmap.accepted and sum(c.correct for c in fabmap.top) >= 2  # p spread over the stop's copies
    star = at_step(lab, "the-robots-stop", method="fabmap-star").current()
    assert star.verdict == "TP" and star.probability > fabmap.probability


def test_the_papers_table_2_shape_on_the_papers_posterior_at_every_theta(lab):
    at_step(lab, "the-papers-table-2")
    for _, (fabmap_recall, fabmap_precision), (star_recall, star_precision) in lab.table():
        # FAB-MAP* finds more at equal or better precision
        assert star_recall > fabmap_recall and star_precision >= fabmap_precision - 1e-9, lab.table()


def test_p_here_is_not_split_by_the_stops_copies(lab):
    answer = at_step(lab, "p-here").current()
    assert lab.method == "fabmap" and answer.p_here > answer.probability
    assert answer.p_here >= lab.theta_fabmap and answer.correct


def test_the_reliability_diagrams_show_the_papers_p_over_confident_and_p_here_nearer(lab):
    from visilab.localization.choices import Posterior

    at_step(lab, "reliability")
    evaluations = lab.view.evaluations
    assert lab.evaluation_tab == "reliability"
    assert evaluations[Posterior.HERE].ece < evaluations[Posterior.PAPER].ece
    confident = [r for r in evaluations[Posterior.PAPER].calibration["bins"] if r["count"] and r["lo"] >= 0.5]
    assert any(r["accuracy"] < r["confidence"] for r in confident)  # a bar below the diagonal


def test_the_fabmap_lesson_says_what_the_built_in_study_answers(lab):
    """``fabmap-vs-fabmap-star``: at its query the robot stood still; FAB-MAP splits p between
    that stop's identical map frames, below the lesson's theta, and FAB-MAP* answers right, accepted."""
    from visilab.app.lessons import load_lesson

    lesson = load_lesson("fabmap-vs-fabmap-star")
    apply_localize(lab, lesson.localize)
    fabmap = lab.current()
    copies = [c for c in fabmap.top if c.correct and abs(c.probability - fabmap.probability) < 0.01]
    assert lab.method == "fabmap" and len(copies) >= 5 and fabmap.probability < lab.theta_fabmap == 0.4
    assert f"p {fabmap.probability:.2f} each" in lesson.look_at
    apply_localize(lab, lesson.localize.replace(method="fabmap-star"))
    star = lab.current()
    assert star.verdict == "TP" and f"frame {int(Path(star.best_name).stem)}, p {star.probability:.2f}" in lesson.look_at


def test_the_built_in_models_fall_back_lines_are_shown_in_vietnamese(lab):
    """Both fits of the built-in library fall back (the held-out ECE would rise): the reliability
    tab says so, in the class's language."""
    from visilab.app import i18n
    from visilab.app.calibration_text import translated_warning

    before = i18n._state["language"]
    i18n.set_language("vi")
    try:
        for method in ("fabmap", "fabmap-star"):
            warning = at_step(lab, "reliability", method=method).view.results.localizer.calibration_warning_
            assert "would raise the held-out ECE" in warning
            assert "ECE trên phần để riêng" in translated_warning(warning) and "held-out" not in translated_warning(warning)
    finally:
        i18n._state["language"] = before
