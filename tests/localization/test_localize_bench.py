"""The benchmark command runs and writes its JSON (speed is reported, never asserted)."""
from __future__ import annotations

import json

from app.cli import main


def test_quick_bench_writes_every_section(tmp_path, capsys):
    out = tmp_path / "bench.json"
    assert main(["bench", "localize", "--quick", "--json", str(out), "--data", str(tmp_path / "no-data")]) == 0
    data = json.loads(out.read_text())
    assert data["gist_synthetic"]["ms_per_image"] > 0
    assert data["chow_liu"][0]["words"] == 500
    row = data["queries"][0]
    assert row["places"] == 200 and row["full_ms"] > 0 and row["fast_ms"] > 0
    printed = capsys.readouterr().out
    assert data["gardens_point"] is None and "skipped" in printed
    targets = data["targets_met"]
    assert targets["gist_ms_per_image <= 5 (synthetic, Gardens Point)"]["measured"] == [data["gist_synthetic"]["ms_per_image"]]
    assert targets["fabmap_star_at_least_as_good_where_precision_ge_0.9"]["met"] is None  # no Gardens Point here
    assert "targets:" in printed and "not measured" in printed
