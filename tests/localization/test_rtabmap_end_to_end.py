"""End to end on the RTAB-Map samples: map = frames 1-40, queries = 41-84 (skips without the data)."""
from __future__ import annotations

import csv
import json

import numpy as np
import pytest

from visilab.app.cli import main


@pytest.fixture
def rtabmap(shared_data, tmp_path_factory):
    source = shared_data / "rtabmap_samples"
    images = source / "images"
    root = tmp_path_factory.mktemp("rtabmap")
    map_dir, query_dir = root / "map", root / "query"
    map_dir.mkdir()
    query_dir.mkdir()
    for k in range(1, 85):
        (map_dir if k <= 40 else query_dir).joinpath(f"{k}.jpg").symlink_to(images / f"{k}.jpg")
    # The dataset's loop closures, restricted to the map frames, as a matches.csv.
    with open(source / "gt_loop_closures.csv", newline="") as fh:
        pairs = [(r["query_image"], r["matching_earlier_image"]) for r in csv.DictReader(fh)]
    rows = [(q, m) for q, m in pairs if int(q[:-4]) > 40 and int(m[:-4]) <= 40]
    assert {q for q, _ in rows} == {f"{k}.jpg" for k in range(41, 85)}  # every query revisits the map
    (query_dir / "matches.csv").write_text("query_image,map_image\n" + "".join(f"{q},{m}\n" for q, m in rows))
    truth = {}
    for q, m in rows:
        truth.setdefault(q, set()).add(m)
    return map_dir, query_dir, truth


@pytest.mark.parametrize("method", ["fabmap", "fabmap-star"])
def test_localises_far_better_than_chance(rtabmap, tmp_path, method, capsys):
    map_dir, query_dir, truth = rtabmap
    model, metrics, results = tmp_path / "m.npz", tmp_path / "m.json", tmp_path / "r.csv"
    assert main(["train", str(map_dir), "--out", str(model), "--method", method, "--words", "500",
                 "--no-progress"]) == 0
    assert main(["evaluate", str(model), str(query_dir), "--json", str(metrics), "--no-progress"]) == 0
    data = json.loads(metrics.read_text())
    assert data["queries"] == 44 and data["method"] == method
    assert main(["localize", str(model), str(query_dir), "--out", str(results), "--no-progress"]) == 0
    rows = list(csv.DictReader(results.read_text().splitlines()))
    # 46.jpg (a bare wall) has no SIFT keypoint: a new place, with no best image to name.
    blank = [r for r in rows if not r["best_image"]]
    assert [(r["query_image"], r["new_place_probability"]) for r in blank] == [("46.jpg", "1")]
    rows = [r for r in rows if r["best_image"]]
    places = {row.split(":")[0] for r in rows for row in r["top5"].split(";")} | {r["best_image"] for r in rows}
    n_places = 40 if method == "fabmap" else None
    # Chance: a uniformly random place among the map's places is correct this often.
    from visilab.localization import load_model

    names = set(load_model(model).place_names_)
    if n_places:
        assert len(names) == n_places
    chance = np.mean([len(truth[q] & names) / len(names) for q in truth])
    assert chance < 0.15
    assert data["top1"] >= 0.6 > 4 * chance
    assert data["auc"] >= 0.6
    at_04 = next(r for r in data["thresholds"] if r["threshold"] == 0.4)
    assert at_04["precision"] >= 0.8 and at_04["recall"] >= 0.6
    assert places <= names
