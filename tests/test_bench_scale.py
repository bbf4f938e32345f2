"""visilab bench scale: each step measured in a process of its own, the targets read from the sizes run."""
import json

from visilab.app.cli import main
from visilab.app.commands import bench_scale
from visilab.files import read_png


def fake(frames, triangles):
    return {"localisation": [{"frames": n, "train_s": n * 0.05, "train_rss_gb": 0.2 + n * 1e-4,
                              "train_ms_per_frame": 50.0, "localize_s": n * 0.03, "localize_ms_per_query": 30.0,
                              "localize_rss_gb": 0.3, "generate_s": 1.0} for n in frames],
            "meshes": [{"triangles": t, "first_frame_s_cpu": 1 + t * 5e-6, "first_frame_s_gpu": 1 + t * 4e-6,
                        "rss_gb_cpu": 0.3 + t * 1e-6, "rss_gb_gpu": 0.3, "later_ms_none": 10.0,
                        "later_ms_zfail_cpu": 60.0, "later_ms_zfail_gpu": 25.0} for t in triangles]}


def test_targets_are_judged_from_the_sizes_run_and_left_open_otherwise():
    full = bench_scale.targets(fake((500, 2000, 10000), (10_000, 1_000_000)))
    assert full["train_s_at_10000"] == {"value": 500.0, "bound": 600.0, "met": True}
    assert full["train_per_frame_growth_10000_vs_500"]["value"] == 1.0
    assert full["mesh_first_frame_s_at_1000000"] == {"value": 5.0, "bound": 5.0, "met": True}
    assert full["gpu_volume_frame_vs_none_at_1000000"]["value"] == 2.5
    small = bench_scale.targets(fake((500,), (10_000,)))
    assert small["train_s_at_10000"] == {"value": None, "bound": 600.0, "met": None}
    assert small["mesh_rss_gb_at_1000000"]["met"] is None
    assert small["localize_ms_per_query"]["met"] is True


def test_a_plot_of_both_curves_is_written(tmp_path):
    bench_scale.plot(fake((500, 2000), (10_000, 100_000)), tmp_path / "scale.png")
    assert read_png(tmp_path / "scale.png").shape[1] > 600


def test_a_small_run_end_to_end(tmp_path, capsys):
    out = tmp_path / "scale.json"
    assert main(["bench", "scale", "--frames", "12", "--triangles", "800", "--json", str(out)]) == 0
    results = json.loads(out.read_text())
    (row,), (mesh,) = results["localisation"], results["meshes"]
    assert row["frames"] == 12 and row["train_s"] > 0 and row["train_rss_gb"] > 0.05
    assert mesh["triangles"] == 800 and mesh["later_ms_zfail_gpu"] > 0 and mesh["rss_gb_cpu"] > 0.05
    assert results["targets"]["train_s_at_10000"]["met"] is None
    assert "targets:" in capsys.readouterr().out


def test_either_half_can_be_left_out(capsys):
    assert main(["bench", "scale", "--frames", "none", "--triangles", "none"]) == 0
    out = capsys.readouterr().out
    assert "train_s_at_10000: - (bound 600) not run" in out and "mesh_first_frame_s_at_1000000: - (bound 5) not run" in out
