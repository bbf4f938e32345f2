"""Model file round trip and refusal; the train/localize/evaluate commands, errors included."""
from __future__ import annotations

import csv
import json

import numpy as np
import pytest
from helpers import write_traversal

from visilab.app.cli import main
from visilab.localization import FabMapLocalizer, available_features, load_model, load_traversal, save_model
from visilab.localization.calibration import Calibration

MAP_SEEDS = list(range(8))


@pytest.fixture(scope="module")
def folders(tmp_path_factory):
    root = tmp_path_factory.mktemp("traversals")
    positions = [(float(i), 0.0) for i in range(len(MAP_SEEDS))]
    map_dir = write_traversal(root / "map", MAP_SEEDS, truth="poses", positions=positions)
    # Queries revisit map places 2, 5, 6 (same scenes) and one unseen place.
    query_seeds = [2, 5, 6, 100]
    query_pos = [(2.1, 0.0), (5.0, 0.2), (6.0, 0.0), (50.0, 0.0)]
    query_dir = write_traversal(root / "query", query_seeds, names=[f"q{i}.png" for i in range(4)],
                                truth="poses", positions=query_pos)
    return map_dir, query_dir


@pytest.fixture(scope="module")
def model(folders, tmp_path_factory):
    map_dir, _ = folders
    path = tmp_path_factory.mktemp("model") / "model.npz"
    assert main(["train", str(map_dir), "--out", str(path), "--method", "fabmap", "--words", "40", "--no-progress"]) == 0
    return path


def test_model_round_trip_keeps_every_learned_attribute(folders, tmp_path):
    map_dir, query_dir = folders
    loc = FabMapLocalizer(method="fabmap-star", n_words=30, gist_threshold=0.0).fit(load_traversal(map_dir))
    loc.calibration_ = Calibration(4.0, -1.5)  # 8 far-apart frames give nothing to fit: set one
    loc._build()
    save_model(loc, tmp_path / "m.npz")
    back = load_model(tmp_path / "m.npz")
    np.testing.assert_array_equal(back.vocabulary_.centers_, loc.vocabulary_.centers_)
    np.testing.assert_array_equal(back.tree_.parents_, loc.tree_.parents_)
    np.testing.assert_array_equal(back.places_, loc.places_)
    assert back.place_names_ == loc.place_names_ and back.gist_threshold_ == loc.gist_threshold_
    assert back.calibration_ == loc.calibration_ == Calibration(4.0, -1.5)
    assert back.frame_names_ == loc.frame_names_ == [f"{i}.png" for i in range(len(MAP_SEEDS))]
    np.testing.assert_array_equal(back.place_positions_, loc.place_positions_)
    q = load_traversal(query_dir).paths[0]
    np.testing.assert_allclose(back.localize(q).posterior, loc.localize(q).posterior)
    assert not list(tmp_path.glob(".*tmp"))  # the atomic write left no temporary file


def test_corrupt_and_foreign_model_files_are_refused(model, tmp_path):
    bad = tmp_path / "bad.npz"
    bad.write_bytes(model.read_bytes()[:200])
    with pytest.raises(ValueError, match="not a readable visilab model"):
        load_model(bad)
    (tmp_path / "text.npz").write_text("not a model")
    with pytest.raises(ValueError, match="not an .npz archive"):
        load_model(tmp_path / "text.npz")
    with np.load(model) as data:
        arrays = {k: data[k] for k in data.files}
    arrays["version"] = np.array(99)
    np.savez(tmp_path / "v99.npz", **arrays)
    with pytest.raises(ValueError, match="version 99"):
        load_model(tmp_path / "v99.npz")
    arrays["version"] = np.array(1)
    arrays["frame_names"] = arrays["frame_names"][1:]
    np.savez(tmp_path / "names.npz", **arrays)
    with pytest.raises(ValueError, match="corrupt.*frame names"):
        load_model(tmp_path / "names.npz")
    del arrays["frame_names"]  # as written before frame names were stored: still readable
    np.savez(tmp_path / "old.npz", **arrays)
    assert load_model(tmp_path / "old.npz").frame_names_ is None
    arrays["tree_parents"] = arrays["tree_parents"][:-1]
    np.savez(tmp_path / "shape.npz", **arrays)
    with pytest.raises(ValueError, match="corrupt"):
        load_model(tmp_path / "shape.npz")


def test_localize_writes_best_place_probabilities_and_top5(model, folders, tmp_path, capsys):
    _, query_dir = folders
    out = tmp_path / "results.csv"
    assert main(["localize", str(model), str(query_dir), "--out", str(out), "--no-progress"]) == 0
    rows = list(csv.DictReader(out.read_text().splitlines()))
    assert [r["query_image"] for r in rows] == ["q0.png", "q1.png", "q2.png", "q3.png"]
    assert [r["best_image"] for r in rows[:3]] == ["2.png", "5.png", "6.png"]
    for r in rows:
        top = r["top5"].split(";")
        assert len(top) == 5 and top[0].split(":")[0] == r["best_image"]
        assert 0 <= float(r["probability"]) <= 1 and 0 <= float(r["new_place_probability"]) <= 1
        # The paper's posterior by default; p(here) sums the places within the tolerance, itself included.
        assert r["probability"] == r["p_paper"] and float(r["p_here"]) >= float(r["p_paper"])
    here = tmp_path / "here.csv"
    assert main(["localize", str(model), str(query_dir), "--out", str(here), "--posterior", "here", "--no-progress"]) == 0
    assert [r["probability"] for r in csv.DictReader(here.read_text().splitlines())] == [r["p_here"] for r in rows]


def test_evaluate_prints_the_table_and_writes_json_and_plot(model, folders, tmp_path, capsys):
    _, query_dir = folders
    js, png, svg = tmp_path / "m.json", tmp_path / "pr.png", tmp_path / "matches.svg"
    reliability = tmp_path / "reliability.svg"
    assert main(["evaluate", str(model), str(query_dir), "--tolerance", "0.4", "--json", str(js),
                 "--plot", str(png), "--match-plot", str(svg), "--reliability-plot", str(reliability),
                 "--thresholds", "0.2,0.5,0.9", "--no-progress"]) == 0
    text = capsys.readouterr().out
    assert "recall" in text and "precision" in text and "recall at 100% precision" in text
    data = json.loads(js.read_text())
    assert f"calibration error (ECE):  {data['calibration']['ece']:.4f}" in text
    assert sum(b["count"] for b in data["calibration"]["bins"]) == 4
    drawn = reliability.read_bytes()
    assert drawn[:5] == b"<?xml" and all(title in drawn for title in (b"paper", b"calibrated", b"p(here)"))
    data = json.loads(js.read_text())
    assert data["method"] == "fabmap" and data["queries"] == 4 and data["posterior"] == "paper"
    assert data["ece_by_posterior"]["paper"] == data["calibration"]["ece"]
    assert main(["evaluate", str(model), str(query_dir), "--posterior", "here", "--json", str(js), "--no-progress"]) == 0
    here = json.loads(js.read_text())
    assert here["posterior"] == "here" and here["calibration"]["ece"] == here["ece_by_posterior"]["here"]
    assert [r["threshold"] for r in data["thresholds"]] == [0.2, 0.5, 0.9]
    assert data["top1"] == pytest.approx(0.75)  # the unseen place cannot be right
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert svg.read_bytes()[:5] == b"<?xml" and b"query frame" in svg.read_bytes()


def run_error(argv, capsys):
    try:
        code = main(argv)
    except SystemExit as exc:  # argparse's usage errors
        code = exc.code
    err = capsys.readouterr().err.strip().splitlines()
    return code, err


def test_error_cases_are_one_line_and_status_2(model, folders, tmp_path, capsys):
    map_dir, query_dir = folders
    empty = tmp_path / "empty"
    empty.mkdir()
    code, err = run_error(["train", str(empty), "--out", str(tmp_path / "x.npz")], capsys)
    assert code == 2 and len(err) == 1 and "no images" in err[0] and err[0].startswith("visilab train: error:")

    foreign = tmp_path / "foreign.npz"
    np.savez(foreign, a=np.zeros(3))
    code, err = run_error(["localize", str(foreign), str(query_dir), "--out", str(tmp_path / "r.csv")], capsys)
    assert code == 2 and len(err) == 1 and "not a visilab localisation model" in err[0]

    notruth = write_traversal(tmp_path / "notruth", [1, 2])
    code, err = run_error(["evaluate", str(model), str(notruth), "--no-progress"], capsys)
    assert code == 2 and len(err) == 1 and "nothing to evaluate against" in err[0]

    if "surf" not in available_features():
        code, err = run_error(["train", str(map_dir), "--out", str(tmp_path / "s.npz"), "--features", "surf"], capsys)
        assert code == 2 and len(err) == 1 and "SURF is not available" in err[0]

    code, err = run_error(["evaluate", str(model), str(query_dir), "--thresholds", "0.5,2"], capsys)
    assert code == 2 and len(err) == 1 and "thresholds must be numbers in [0, 1]" in err[0]


def test_option_mistakes_are_caught_before_any_work(model, folders, tmp_path, capsys):
    map_dir, query_dir = folders
    for option, value, message in (("--words", "1", "needs at least 2 words"), ("--seed", "-1", "seed must be in"),
                                   ("--gist-threshold", "abc", "'auto' or a number")):
        code, err = run_error(["train", str(map_dir), "--out", str(tmp_path / "x.npz"), option, value], capsys)
        assert code == 2 and len(err) == 1 and f"argument {option}: " in err[0] and message in err[0]
    for value, message in (("0.1,,0.2", "expected numbers"), ("0.5,0.5", "must differ")):
        code, err = run_error(["evaluate", str(model), str(query_dir), "--thresholds", value], capsys)
        assert code == 2 and len(err) == 1 and message in err[0]
    code, err = run_error(["train", str(map_dir), "--out", str(tmp_path / "x.npz"), "--bogus"], capsys)
    assert code == 2 and err == ["visilab train: error: unrecognized arguments: --bogus"]
    assert not (tmp_path / "x.npz").exists()


def test_outputs_never_replace_inputs_or_each_other(model, folders, tmp_path, capsys):
    map_dir, query_dir = folders
    before = {p: p.read_bytes() for p in [model, query_dir / "poses.csv", map_dir / "0.png"]}
    cases = [
        (["train", str(map_dir), "--out", str(map_dir / "0.png")], "would replace 0.png of"),
        (["localize", str(model), str(query_dir), "--out", str(model)], "would replace the model"),
        (["evaluate", str(model), str(query_dir), "--json", str(query_dir / "poses.csv")], "would replace poses.csv of"),
        (["evaluate", str(model), str(query_dir), "--json", str(tmp_path / "m.png"), "--plot", str(tmp_path / "m.png")],
         "name the same file"),
        (["evaluate", str(model), str(query_dir), "--plot", str(tmp_path / "pr.txt")], ".png, .pdf or .svg"),
        (["evaluate", str(model), str(query_dir), "--match-plot", str(tmp_path / "m.jpg")], ".png, .pdf or .svg"),
        (["evaluate", str(model), str(query_dir), "--plot", str(tmp_path / "m.png"), "--match-plot", str(tmp_path / "m.png")],
         "name the same file"),
    ]
    for argv, message in cases:
        code, err = run_error(argv + ["--no-progress"], capsys)
        assert code == 2 and len(err) == 1 and message in err[0], err
    assert {p: p.read_bytes() for p in before} == before
    assert not (tmp_path / "m.png").exists() and not (tmp_path / "pr.txt").exists()


def test_evaluate_warns_when_the_truth_does_not_fit_the_model(model, tmp_path, capsys):
    elsewhere = write_traversal(tmp_path / "elsewhere", [2, 5], truth="poses", positions=[(100.0, 0.0), (101.0, 0.0)])
    js = tmp_path / "m.json"
    code, err = run_error(["evaluate", str(model), str(elsewhere), "--json", str(js), "--no-progress"], capsys)
    assert code == 0 and any("no query has a place of" in line for line in err)
    data = json.loads(js.read_text())
    assert data["recall_at_100_precision"] is None and data["auc"] is None
    assert all(r["tn"] + r["fp"] == 2 for r in data["thresholds"])


def test_evaluate_names_matches_rows_whose_map_image_the_model_never_saw(model, tmp_path, capsys):
    rows = [("q0.png", "2.png"), ("q1.png", "5.PNG"), ("q1.png", "5.png")]
    folder = write_traversal(tmp_path / "q", [2, 5], names=["q0.png", "q1.png"], truth="matches", matches=rows)
    code, err = run_error(["evaluate", str(model), str(folder), "--no-progress"], capsys)
    assert code == 0 and len(err) == 1
    assert "matches.csv: 1 row(s) name a map image" in err[0] and "q1.png -> 5.PNG" in err[0]


def test_truth_that_is_not_utf8_is_named(model, tmp_path, capsys):
    folder = write_traversal(tmp_path / "q", [2])
    (folder / "matches.csv").write_bytes(b"\xff\xd8\xff\xe0 binary")
    code, err = run_error(["evaluate", str(model), str(folder), "--no-progress"], capsys)
    assert code == 2 and len(err) == 1 and "matches.csv: not UTF-8 text" in err[0]


def test_bad_image_is_named_or_skipped_with_skip_bad(model, folders, tmp_path, capsys):
    _, query_dir = folders
    bad_dir = tmp_path / "bad"
    bad_dir.mkdir()
    for p in query_dir.glob("*.png"):
        (bad_dir / p.name).write_bytes(p.read_bytes())
    (bad_dir / "q1.png").write_bytes(b"not a png")
    out = tmp_path / "r.csv"
    code, err = run_error(["localize", str(model), str(bad_dir), "--out", str(out), "--no-progress"], capsys)
    assert code == 2 and len(err) == 1 and "q1.png" in err[0] and "not a readable image" in err[0]
    assert not out.exists()
    code, err = run_error(["localize", str(model), str(bad_dir), "--out", str(out), "--no-progress", "--skip-bad"], capsys)
    assert code == 0 and "skipped 1 unreadable image" in err[0] and "q1.png" in err[1]
    assert [r["query_image"] for r in csv.DictReader(out.read_text().splitlines())] == ["q0.png", "q2.png", "q3.png"]


def test_without_words_a_small_map_gets_one_word_per_five_descriptors(folders, tmp_path, capsys):
    from visilab.localization import extract_frames
    from visilab.localization.pipeline import DEFAULT_WORDS, auto_words

    assert auto_words(10**6) == DEFAULT_WORDS and auto_words(1000) == 200 and auto_words(3) == 2
    map_dir, _ = folders
    assert main(["train", str(map_dir), "--out", str(tmp_path / "m.npz"), "--method", "fabmap", "--no-progress"]) == 0
    loaded = load_model(tmp_path / "m.npz")
    frames = extract_frames(load_traversal(map_dir).paths, loaded.extractor, False)
    assert loaded.n_words is None
    assert loaded.vocabulary_.n_words == auto_words(sum(len(d) for d in frames.descriptors)) < DEFAULT_WORDS
    assert f"{loaded.vocabulary_.n_words} words" in capsys.readouterr().out


def test_a_query_without_features_is_a_new_place(model, tmp_path, capsys):
    import cv2

    loc = load_model(model)
    for image in (np.zeros((120, 160, 3), np.uint8), np.full((120, 160), 128, np.uint8), np.zeros((1, 1), np.uint8)):
        res = loc.localize(image)
        assert res.featureless and res.new_place_probability == 1.0 and res.probability == 0.0
    query_dir = tmp_path / "blank"
    query_dir.mkdir()
    cv2.imwrite(str(query_dir / "black.png"), np.zeros((120, 160, 3), np.uint8))
    cv2.imwrite(str(query_dir / "grey.png"), np.full((120, 160), 128, np.uint8))
    cv2.imwrite(str(query_dir / "dot.png"), np.zeros((1, 1), np.uint8))
    out = tmp_path / "blank.csv"
    assert main(["localize", str(model), str(query_dir), "--out", str(out), "--no-progress"]) == 0
    rows = list(csv.DictReader(out.read_text().splitlines()))
    assert [(r["best_image"], r["probability"], r["new_place_probability"]) for r in rows] == [("", "0", "1")] * 3
    printed = capsys.readouterr().out
    assert "0 localised" in printed and "3 query image(s) without local features, reported as a new place" in printed


def test_the_tolerance_is_the_model_s_and_a_fit_that_cannot_be_trusted_says_why(folders, tmp_path, capsys):
    map_dir, query_dir = folders
    model = tmp_path / "m.npz"
    # 8 places 1 m apart: at 0.4 m no held-out place has another within the tolerance.
    assert main(["train", str(map_dir), "--out", str(model), "--method", "fabmap", "--words", "40", "--no-progress"]) == 0
    out, err = capsys.readouterr()
    assert "tolerance 0.4 m" in out
    assert err.strip().splitlines() == ["visilab train: warning: calibration falls back to the paper's posterior: "
                                        "0 of 8 held-out map places have another place within the tolerance: "
                                        "too few to trust a fit (at least 100 needed)"]
    loaded = load_model(model)
    assert loaded.calibration_ == loaded.here_calibration_ == Calibration()
    assert main(["train", str(map_dir), "--out", str(model), "--method", "fabmap", "--words", "40",
                 "--tolerance", "1.5", "--no-progress"]) == 0
    assert load_model(model).tolerance == 1.5 and "tolerance 1.5 m" in capsys.readouterr().out
    js = tmp_path / "m.json"
    assert main(["evaluate", str(model), str(query_dir), "--json", str(js), "--no-progress"]) == 0
    assert json.loads(js.read_text())["tolerance"] == 1.5  # the model's, without --tolerance


def test_p_here_is_not_split_by_the_duplicates_of_a_stop(tmp_path):
    # A stop: three identical frames 0.1 m apart, then distinct places 5 m apart.
    seeds = [0, 0, 0, 1, 2, 3, 4]
    positions = [(0.0, 0.0), (0.1, 0.0), (0.2, 0.0), (5.0, 0.0), (10.0, 0.0), (15.0, 0.0), (20.0, 0.0)]
    map_dir = write_traversal(tmp_path / "map", seeds, truth="poses", positions=positions)
    loc = FabMapLocalizer(method="fabmap", n_words=40, calibration="none").fit(load_traversal(map_dir))
    answer = loc.localize(write_traversal(tmp_path / "q", [0]) / "0.png")
    assert answer.best_place in (0, 1, 2)
    assert answer.p_paper == pytest.approx(answer.posterior[:3].sum() / 3, rel=1e-6)  # split three ways
    assert answer.p_here == pytest.approx(answer.posterior[:3].sum()) and answer.p_here > 0.9
    assert answer.probability == answer.p_paper == answer.p_calibrated  # nothing fitted: the paper's


def test_a_version_1_model_still_loads_with_the_paper_s_tolerance(model, tmp_path):
    with np.load(model) as data:
        arrays = {k: data[k] for k in data.files}
    params = json.loads(str(arrays["params"]))
    for key in ("tolerance", "tolerance_frames", "posterior", "here_temperature_", "here_new_place_offset_",
                "calibration_warning_"):
        params.pop(key)
    params["temperature_"] = 3.0
    arrays.update(version=np.array(1), params=np.array(json.dumps(params)))
    old = tmp_path / "old.npz"
    np.savez(old, **arrays)
    loaded = load_model(old)
    assert (loaded.tolerance, loaded.tolerance_frames, loaded.posterior) == (0.4, 3, "paper")
    assert loaded.here_calibration_ == loaded.calibration_ == Calibration(3.0)  # p_here on its calibrated posterior
    arrays["version"] = np.array(3)
    np.savez(old, **arrays)
    with pytest.raises(ValueError, match="version 3, this visilab reads versions 1, 2"):
        load_model(old)


def test_file_names_not_in_capture_order_fall_back_to_the_paper_s_posterior(tmp_path, capsys):
    import cv2
    from helpers import scene

    # Four places seen three times each, a few pixels apart; named A B C D A B C D ...: every
    # frame's look-alikes lie 4 frames away, outside the +-3 frames counted as the same place.
    views = [np.roll(scene(place), 4 * view, axis=1) for view in range(3) for place in range(4)]
    shuffled = tmp_path / "shuffled"
    shuffled.mkdir()
    for i, image in enumerate(views):
        cv2.imwrite(str(shuffled / f"{i:02d}.png"), image)
    model = tmp_path / "m.npz"
    assert main(["train", str(shuffled), "--out", str(model), "--method", "fabmap", "--words", "40",
                 "--no-progress"]) == 0
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "neighbouring map frames look no more alike than any others" in err[0]
    assert err[0].endswith("are the file names in capture order?")
    loaded = load_model(model)
    assert loaded.calibration_ == loaded.here_calibration_ == Calibration()
    assert loaded.calibration_warning_ in err[0]
    # The same frames in capture order: the places within +-3 frames are the look-alikes.
    ordered = tmp_path / "ordered"
    ordered.mkdir()
    for i, image in enumerate(views[k] for k in sorted(range(12), key=lambda k: (k % 4, k // 4))):
        cv2.imwrite(str(ordered / f"{i:02d}.png"), image)
    assert main(["train", str(ordered), "--out", str(model), "--method", "fabmap", "--words", "40",
                 "--no-progress"]) == 0
    assert "capture order" not in capsys.readouterr().err
