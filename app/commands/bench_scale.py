"""``visilab bench scale``: how time and memory grow with the traversal and with the mesh.

Every step runs as its own ``visilab`` process, as a user would run it, so that its wall
time includes Python's start and its peak memory (the kernel's ``ru_maxrss`` of that
process alone) is its own.
"""
from __future__ import annotations

import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from . import arguments

FRAME_SIZES = (500, 2000, 10000)
TRIANGLE_SIZES = (10_000, 100_000, 1_000_000)
LATER_FRAMES = 10  # frames timed after the first, per technique
TARGETS = {  # issue targets, for the 2-core machine
    "train_s_at_10000": 600.0, "train_rss_gb_at_10000": 3.0, "localize_ms_per_query": 40.0,
    "train_per_frame_growth_10000_vs_500": 1.5, "mesh_first_frame_s_at_1000000": 5.0,
    "mesh_rss_gb_at_1000000": 1.5, "gpu_volume_frame_vs_none_at_1000000": 3.0,
}


def register_bench(benches) -> None:
    scale = benches.add_parser("scale", help="time and peak memory against the traversal's frames and the mesh's "
                                             "triangles, with a log-log plot")
    scale.add_argument("--frames", type=_sizes, default=FRAME_SIZES, metavar="N,N,...",
                       help=f"map (and query) frames of the synthetic traversals (default {_listed(FRAME_SIZES)}; "
                            "none: meshes only)")
    scale.add_argument("--triangles", type=_sizes, default=TRIANGLE_SIZES, metavar="T,T,...",
                       help=f"triangles of the generated torus meshes (default {_listed(TRIANGLE_SIZES)}; "
                            "none: traversals only)")
    scale.add_argument("--json", type=arguments.writable_file, metavar="PATH", help="also write the results as JSON")
    scale.add_argument("--plot", type=arguments.writable_file, metavar="PNG", help="write the log-log plot")
    scale.add_argument("--work", metavar="DIR", help="keep the datasets and models here (default: a temporary folder)")
    scale.set_defaults(run=run_scale)


def _sizes(text: str) -> tuple[int, ...]:
    if text == "none":  # only the other half of the bench
        return ()
    values = tuple(arguments.positive_int(part) for part in text.split(",") if part)
    if not values:
        raise argparse.ArgumentTypeError("give at least one size")
    return tuple(sorted(set(values)))


def _listed(sizes) -> str:
    return ",".join(str(s) for s in sizes)


def measured(command: list[str], log: Path, cache: Path | None = None) -> dict:
    """Run ``command``; its wall seconds and peak resident memory in GB. Raises with its last line on failure.

    ``cache``: the run's own, emptied first, so that nothing computed before is read back."""
    env = dict(os.environ, PYTHONUNBUFFERED="1")
    if cache is not None:
        shutil.rmtree(cache, ignore_errors=True)
        env["VISILAB_CACHE_DIR"] = str(cache)
    started = time.perf_counter()
    with open(log, "w") as out:
        process = subprocess.Popen(command, stdout=out, stderr=subprocess.STDOUT, env=env)
        _, status, usage = os.wait4(process.pid, 0)
    process.returncode = os.waitstatus_to_exitcode(status)
    seconds = time.perf_counter() - started
    if process.returncode != 0:
        lines = log.read_text().strip().splitlines()
        raise OSError(f"{' '.join(command[2:5])}... failed: {lines[-1] if lines else process.returncode}")
    return {"s": seconds, "rss_gb": usage.ru_maxrss / 1024**2}  # ru_maxrss is in KB on Linux


def _visilab(*args) -> list[str]:
    return [sys.executable, "-m", "visilab", *map(str, args)]


def localisation_sizes(sizes, work: Path) -> list[dict]:
    rows = []
    for frames in sizes:
        folder = work / f"library-{frames}"
        if (folder / "metadata.json").is_file():  # made by an earlier run with --work (written last)
            generate = {"s": None}
        else:
            print(f"{frames} frames: rendering the library...", flush=True)
            generate = measured(_visilab("dataset", "synth", "--out", folder, "--frames", frames, "--force"),
                                work / f"synth-{frames}.log")
        print(f"{frames} frames: training FAB-MAP*...", flush=True)
        train = measured(_visilab("train", folder / "map", "--out", work / f"model-{frames}.npz", "--no-progress"),
                         work / f"train-{frames}.log", cache=work / "cache")
        print(f"{frames} frames: localising the query run...", flush=True)
        localize = measured(_visilab("localize", work / f"model-{frames}.npz", folder / "query", "--out",
                                     work / f"results-{frames}.csv", "--no-progress"), work / f"localize-{frames}.log",
                            cache=work / "cache")
        rows.append({"frames": frames, "generate_s": generate["s"], "train_s": train["s"], "train_rss_gb": train["rss_gb"],
                     "train_ms_per_frame": 1e3 * train["s"] / frames, "localize_s": localize["s"],
                     "localize_rss_gb": localize["rss_gb"], "localize_ms_per_query": 1e3 * localize["s"] / frames})
        print(_row_text(rows[-1]), flush=True)
    return rows


def mesh_sizes(sizes, work: Path) -> list[dict]:
    rows = []
    for triangles in sizes:
        path = work / f"torus-{triangles}.obj"
        precision = max(3, round((triangles / 2) ** 0.5))  # a torus has 2 * precision^2 triangles
        subprocess.run([sys.executable, "-c", "import sys; from visilab.renderer.mesh import torus; "
                        "from visilab.renderer.obj import write_obj; "
                        "write_obj(sys.argv[1], torus(1.0, 0.35, int(sys.argv[2])))", str(path), str(precision)],
                       check=True)
        row = {"triangles": 2 * precision**2}
        for volumes in ("cpu", "gpu"):
            first = measured(_visilab("render", "--mesh", path, "--technique", "zfail", "--volumes", volumes,
                                      "--out", work / f"frame-{triangles}-{volumes}.png"), work / f"render-{triangles}.log")
            row[f"first_frame_s_{volumes}"], row[f"rss_gb_{volumes}"] = first["s"], first["rss_gb"]
        later = subprocess.run([sys.executable, "-m", "visilab.app.commands.bench_scale", str(path)], check=True,
                               capture_output=True, text=True)
        row |= json.loads(later.stdout.strip().splitlines()[-1])
        rows.append(row)
        print(_mesh_text(row), flush=True)
    return rows


def later_frame_ms(path) -> dict:
    """Median ms of the frames after the first, per technique, four copies of the mesh turning."""
    import statistics

    from ...renderer.camera import preset_camera
    from ...renderer.context import create_context
    from ...renderer.obj import load_obj
    from ...renderer.options import RenderOptions
    from ...renderer.scene import Scene
    from ...renderer.shadow_renderer import ShadowRenderer

    ctx = create_context("egl")
    scene = Scene(8, mesh=load_obj(path), mesh_name=Path(path).name)
    renderer = ShadowRenderer(ctx, (800, 600))
    result = {}
    for name, options in (("none", RenderOptions("none")), ("zfail_cpu", RenderOptions("zfail")),
                          ("zfail_gpu", RenderOptions("zfail", volumes="gpu"))):
        times = []
        for i in range(LATER_FRAMES + 1):
            state = scene.at(i / 30)
            frame = renderer.render(state, preset_camera("overview", scene, state), options, read="none")
            times.append(frame.stats.frame_ms)
        result[f"later_ms_{name}"] = statistics.median(times[1:])
    return result


def _row_text(row: dict) -> str:
    return (f"  {row['frames']:>6} frames: train {row['train_s']:.1f} s ({row['train_ms_per_frame']:.1f} ms a frame, "
            f"peak {row['train_rss_gb']:.2f} GB), localise {row['localize_ms_per_query']:.1f} ms a query end to end "
            f"(peak {row['localize_rss_gb']:.2f} GB)"
            + (f"; rendering the library took {row['generate_s']:.0f} s" if row["generate_s"] is not None else ""))


def _mesh_text(row: dict) -> str:
    return (f"  {row['triangles']:>9,} triangles: load and first z-fail frame {row['first_frame_s_cpu']:.2f} s (CPU volumes, "
            f"peak {row['rss_gb_cpu']:.2f} GB), {row['first_frame_s_gpu']:.2f} s (GPU, {row['rss_gb_gpu']:.2f} GB); later "
            f"frames none {row['later_ms_none']:.0f} ms, z-fail CPU {row['later_ms_zfail_cpu']:.0f} ms, "
            f"GPU {row['later_ms_zfail_gpu']:.0f} ms")


def targets(results: dict) -> dict:
    """Each target as ``{"value", "bound", "met"}``; ``value`` None where its size was not run."""
    by_frames = {r["frames"]: r for r in results["localisation"]}
    by_triangles = {r["triangles"]: r for r in results["meshes"]}
    largest = max(by_triangles, default=0)
    big = by_triangles[largest] if largest >= 900_000 else None  # the 1M size, if it was run
    values = {
        "train_s_at_10000": by_frames.get(10000, {}).get("train_s"),
        "train_rss_gb_at_10000": by_frames.get(10000, {}).get("train_rss_gb"),
        "localize_ms_per_query": max((r["localize_ms_per_query"] for r in results["localisation"]), default=None),
        "train_per_frame_growth_10000_vs_500": (by_frames[10000]["train_ms_per_frame"] / by_frames[500]["train_ms_per_frame"]
                                                if 10000 in by_frames and 500 in by_frames else None),
        "mesh_first_frame_s_at_1000000": big and min(big["first_frame_s_cpu"], big["first_frame_s_gpu"]),
        "mesh_rss_gb_at_1000000": big and min(big["rss_gb_cpu"], big["rss_gb_gpu"]),
        "gpu_volume_frame_vs_none_at_1000000": big and big["later_ms_zfail_gpu"] / big["later_ms_none"],
    }
    return {name: {"value": None if value is None else round(value, 3), "bound": TARGETS[name],
                   "met": None if value is None else value <= TARGETS[name]} for name, value in values.items()}


def plot(results: dict, path) -> None:
    from ...localization.figures import new_figure, save_figure

    fig = new_figure(11, 4.2)
    left, right = fig.add_subplot(1, 2, 1), fig.add_subplot(1, 2, 2)
    rows = results["localisation"]
    if rows:
        frames = [r["frames"] for r in rows]
        left.loglog(frames, [r["train_s"] for r in rows], "o-", label="train FAB-MAP*, s")
        left.loglog(frames, [r["localize_s"] for r in rows], "s-", label="localise the query run, s")
        left.loglog(frames, [r["train_rss_gb"] for r in rows], "^--", label="train's peak memory, GB")
        left.set_xlabel("map frames (and as many queries)")
        left.legend(loc="upper left", fontsize=8)
        left.grid(True, which="both", alpha=0.3)
    meshes = results["meshes"]
    if meshes:
        tris = [r["triangles"] for r in meshes]
        right.loglog(tris, [r["first_frame_s_cpu"] for r in meshes], "o-", label="load + first z-fail frame (CPU volumes), s")
        right.loglog(tris, [r["first_frame_s_gpu"] for r in meshes], "o:", label="load + first z-fail frame (GPU volumes), s")
        right.loglog(tris, [r["later_ms_zfail_gpu"] / 1e3 for r in meshes], "s-", label="later z-fail frame (GPU volumes), s")
        right.loglog(tris, [r["later_ms_none"] / 1e3 for r in meshes], "x-", label="later frame without shadows, s")
        right.loglog(tris, [r["rss_gb_cpu"] for r in meshes], "^--", label="peak memory, GB")
        right.set_xlabel("triangles of the mesh (four copies drawn)")
        right.legend(loc="upper left", fontsize=8)
        right.grid(True, which="both", alpha=0.3)
    fig.suptitle("visilab bench scale: time and memory against size (log-log)")
    fig.tight_layout()
    save_figure(fig, path)


def run_scale(args) -> int:
    from .bench import write_json

    with tempfile.TemporaryDirectory(prefix="visilab-scale-") as temporary:
        work = Path(args.work) if args.work else Path(temporary)
        work.mkdir(parents=True, exist_ok=True)
        results = {"machine": f"{os.cpu_count()} cores", "localisation": localisation_sizes(args.frames, work),
                   "meshes": mesh_sizes(args.triangles, work)}
    results["targets"] = targets(results)
    print("targets:")
    for name, target in results["targets"].items():
        verdict = "not run" if target["met"] is None else ("ok" if target["met"] else "MISSED")
        value = "-" if target["value"] is None else f"{target['value']:g}"
        print(f"  {name}: {value} (bound {target['bound']:g}) {verdict}")
    if args.json:
        write_json(args.json, results)
    if args.plot:
        plot(results, args.plot)
    return 0


if __name__ == "__main__":  # the later frames of one mesh, in a process of their own (bench scale runs it)
    print(json.dumps(later_frame_ms(sys.argv[1])))
