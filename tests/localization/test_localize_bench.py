"""The benchmark command runs and writes its JSON (speed is reported, never asserted)."""
from __future__ import annotations

import json

import pytest

from visilab.app.cli import main


def test_quick_bench_writes_every_section(tmp_path, capsys):
    out = tmp_path / "bench.json"
    assert main(["bench", "localize", "--quick", "--json", str(out), "--data", str(tmp_path)]) == 0
    data = json.loads(out.read_text())
    assert data["gist_random"]["ms_per_image"] > 0
    assert data["chow_liu"][0]["words"] == 500
    row = data["queries"][0]
    assert row["places"] == 200 and row["full_ms"] > 0 and row["fast_ms"] > 0
    printed = capsys.readouterr().out
    assert data["gardens_point"] is None and "Gardens Point accuracy: skipped (--quick)" in printed
    # The quick sizes measure none of the targets: each says so rather than passing or failing.
    assert all(row["met"] is None for row in data["targets_met"].values())
    assert "targets:" in printed and "MISSED" not in printed and "None" not in printed


def test_gardens_point_accuracy_pools_the_seeds(tmp_path):
    import cv2
    import numpy as np
    from helpers import scene

    from visilab.localization.bench import bench_gardens_point

    for side in ("day_left", "day_right"):
        (tmp_path / side).mkdir()
        for i in range(10):  # the same scenes on both sides: a stand-in for the real route
            cv2.imwrite(str(tmp_path / side / f"Image{i:03d}.jpg"), scene(i))
    result = bench_gardens_point(tmp_path, n_words=30, seeds=(0, 1))
    assert result["seeds"] == [0, 1]
    for method, row in result["methods"].items():
        assert row["method"] == method and row["queries"] == 10
        assert [s["seed"] for s in row["seeds"]] == [0, 1]
        assert row["top1"] == pytest.approx(np.mean([s["top1"] for s in row["seeds"]]))
        assert 0 <= row["ece"] <= 1 and sum(b["count"] for b in row["calibration"]["bins"]) == 20
        for r in row["thresholds"]:  # every answer of both seeds is counted once
            assert r["tp"] + r["fp"] + r["fn"] + r["tn"] == 20
