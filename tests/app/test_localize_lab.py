"""The localisation lab's state, without a window, on a tiny synthetic dataset."""
import numpy as np
import pytest

from visilab.app import localize_lab
from visilab.app.localize_lab import LocalizeLab


@pytest.fixture(scope="module")
def tiny_dataset(small_library):
    return small_library(3, 40)


@pytest.fixture(scope="module")
def lab(tiny_dataset):
    lab = LocalizeLab()
    lab.load(tiny_dataset)
    lab.wait(600)
    assert lab.error is None and lab.ready
    return lab


def test_training_on_a_folder_runs_in_the_background_and_scores_both_methods(lab):
    assert set(lab._views) == {"fabmap", "fabmap-star"}
    assert lab.progress.stage == "done"
    rows = lab.table()
    assert [row[0] for row in rows] == [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9]
    assert all(len(row) == 3 for row in rows)


def test_stepping_stays_inside_the_query_run(lab):
    lab.index = 0
    lab.step(-1)
    assert lab.index == 0
    lab.step(1000)
    assert lab.index == len(lab.study.queries) - 1
    lab.playing = True
    lab.advance(1.0)
    assert lab.playing is False


def test_play_moves_at_its_rate_and_stops_at_the_end(lab):
    lab.index, lab.playing, lab.play_rate = 0, True, 4.0
    for _ in range(30):  # one second of 30 frames
        lab.advance(1 / 30)
    assert lab.index == 4
    lab.play_rate = 30.0
    lab.advance(1 / 30)
    assert lab.index == 5  # one query a frame at 30 a second
    lab.advance(1000.0)
    assert lab.index == len(lab.study.queries) - 1 and lab.playing is False
    lab.index = 2
    lab.advance(5.0)  # paused: stays
    assert lab.index == 2


def test_the_current_answer_is_judged_with_the_papers_rules(lab):
    lab.index = 5
    for theta in (0.0, 1.01):
        lab.theta_fabmap = theta
        answer = lab.current()
        assert answer.accepted is (theta == 0.0)
        assert answer.verdict in (("TP", "FP") if theta == 0.0 else ("FN", "TN"))
        assert answer.query_image.exists() and answer.place_image.exists()
        assert len(answer.top) == 5 and answer.top[0].probability == pytest.approx(answer.probability)
        assert answer.top[0].name == answer.best_name
    route = lab.route()
    assert route["route"].shape == (40, 2) and route["query"].shape == (2,)
    # The context of the verdict: the distance to the truth against the tolerance, as correctness uses it.
    distance = float(np.linalg.norm(route["chosen"] - route["query"]))
    assert answer.distance == pytest.approx(distance, abs=0.5) and answer.tolerance == 0.4
    assert answer.correct == (answer.distance <= 0.4)
    assert ("within" in answer.context()) == answer.correct


def test_the_match_view_counts_what_the_table_counts_at_the_current_theta(lab):
    for method in ("fabmap", "fabmap-star"):
        lab.method = method
        for theta in (0.0, 0.4, 0.9):
            lab.theta_fabmap = theta
            panel, point = lab.matches(), lab.view.operating_point(theta)
            groups = panel.groups()
            assert (groups["accepted, right"].sum(), groups["accepted, wrong"].sum()) == (point["tp"], point["fp"])
            assert sum(g.sum() for g in groups.values()) == len(lab.study.queries)
            assert panel.query_frames.tolist() == list(range(len(lab.study.queries)))
            # The chosen map frame is the frame of the place shown beside the query.
            lab.index = 7
            assert lab.study.map.paths[panel.chosen_frames[7]] == lab.current().place_image
    lab.method, lab.theta_fabmap = "fabmap-star", 0.4


def test_theta_gist_moves_the_kept_frames(lab):
    lab.theta_gist = 0.0
    assert len(lab.kept_frames()) == 40
    lab.theta_gist = float(np.max(lab.gist_distances)) + 1
    assert list(lab.kept_frames()) == [0]


def test_the_built_in_library_renders_busy_with_its_progress_shown(tmp_path, monkeypatch, gl_context):
    # The window's bar follows the lab's progress only while the lab is busy: rendering too.
    from visilab.localization.synthetic import SynthConfig
    from visilab.localization.synthetic import cache as cache_module

    monkeypatch.setenv("VISILAB_CACHE_DIR", str(tmp_path / "cache"))
    monkeypatch.setattr(cache_module, "DEFAULT_CONFIG", SynthConfig(seed=5, frames=12, size=(160, 120)))
    monkeypatch.setattr(localize_lab, "PUMP_EVERY_S", 0.0)  # a window frame after every library frame, however fast
    lab = LocalizeLab()
    lab.load(None)
    lab.wait()  # the worker finds no library and hands its rendering to the GL thread
    seen = []
    lab.run_main_thread_work(lambda: seen.append((lab.busy, lab.progress.stage, lab.progress.fraction)))
    assert seen and all(busy and stage == "rendering the built-in library" for busy, stage, _ in seen)
    assert [fraction for _, _, fraction in seen] == sorted(fraction for _, _, fraction in seen)
    lab.wait(600)
    assert lab.ready, lab.error


def test_a_folder_without_images_is_an_error_message_not_a_crash(tmp_path):
    (tmp_path / "map").mkdir()
    (tmp_path / "query").mkdir()
    lab = LocalizeLab()
    lab.load(tmp_path)
    lab.wait(30)
    assert not lab.ready and "no images" in lab.error
