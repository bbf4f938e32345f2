"""``visilab bench``: speed, reported as numbers and ratios measured in one run."""
from __future__ import annotations

import json

from . import arguments
from .bench_first_start import FIRST_START_TARGET_S, time_first_start
from .bench_localize import register_bench as register_localize_bench
from .bench_scale import register_bench as register_scale_bench


def register(commands) -> None:
    parser = commands.add_parser("bench", help="measure speed",
                                 description="Measure speed (and, for localize, accuracy); print the numbers and "
                                             "ratios of one run and write them as JSON.")
    benches = parser.add_subparsers(dest="bench", metavar="WHAT", required=True)
    render = benches.add_parser("render", help="frame time per technique, volume building, connectivity")
    render.add_argument("--json", type=arguments.writable_file, metavar="PATH", help="also write the results as JSON")
    render.add_argument("--frames", type=arguments.positive_int, default=120, help="frames measured per technique")
    render.add_argument("--size", type=arguments.size, default=(800, 600), metavar="WxH")
    render.set_defaults(run=run_render)
    gui = benches.add_parser("gui", help="frames per second of the whole study app (both labs live: the tori turning, "
                                         "the query run playing), time to its first frame, and its first start "
                                         "with an empty cache")
    gui.add_argument("--json", type=arguments.writable_file, metavar="PATH", help="also write the results as JSON")
    gui.add_argument("--frames", type=arguments.positive_int, default=150, help="frames to run")
    gui.add_argument("--size", type=arguments.size, default=(1280, 800), metavar="WxH")
    gui.set_defaults(run=run_gui)
    register_localize_bench(benches)
    register_scale_bench(benches)


def write_json(path, results: dict) -> None:
    from visilab.files import write_bytes

    write_bytes(path, (json.dumps(results, indent=2) + "\n").encode())


def run_render(args) -> int:
    from ...renderer import bench
    from ...renderer.context import shared_context

    results = bench.run(shared_context(), args.size, args.frames)
    print(bench.table(results))
    if args.json:
        write_json(args.json, results)
    return 0


# The study app's scenarios: (name, window size, arguments). Every overlay on and the query run
# playing a new query every frame (1/30 s) are the heaviest case of each.
GUI_SCENARIOS = (
    ("both labs, every overlay", None, ("--overlay", "silhouettes,volumes,stencil", "--play", "--play-rate", "30",
                                        "--render-scale", "auto")),
    ("rendering lab alone", (1920, 1080), ("--lab", "render", "--render-scale", "auto")),
    ("rendering lab alone, full resolution", (1920, 1080), ("--lab", "render", "--render-scale", "1")),
)
GUI_TARGETS = {"fps": 20.0, "launch_to_first_frame_s": 2.0}
GUI_REFERENCES = {"rendering lab alone, full resolution"}  # what the live scale saves, not a target


def run_gui(args) -> int:
    """Run the real app as a user would (a fresh process; on a private Xvfb if there is no
    display) in each scenario, and read back what it measured."""
    import contextlib
    import os

    from ..headless import xvfb_display

    display = contextlib.nullcontext(os.environ.get("DISPLAY")) if os.environ.get("DISPLAY") else \
        xvfb_display(screen="2000x1200x24")
    results = {"frames": args.frames, "scenarios": [], "targets": {}}
    with display as name:
        first = time_first_start(name, tuple(args.size))
        results["first_start"] = first
        results["targets"]["first start, empty cache"] = _target(first["first_start_s"], FIRST_START_TARGET_S, at_least=False)
        print(f"first start with an empty cache at {args.size[0]}x{args.size[1]} (the built-in library rendered, both "
              f"methods trained): {first['first_start_s']:.1f} s (target <= {FIRST_START_TARGET_S:g}), "
              f"{first['cpu_s']:.1f} CPU s, peak memory {first['peak_memory_gb']:.2f} GB, "
              f"{first['fps_while_loading']:.1f} frames/s meanwhile", flush=True)
        for title, size, extra in GUI_SCENARIOS:
            size = size or tuple(args.size)
            measured = _time_gui(name, size, args.frames, extra)
            results["scenarios"].append({"scenario": title, "size": list(size), **measured})
            shown, rendered = measured["picture"], measured["rendered_at_end"]
            live = f", picture {shown[0]}x{shown[1]} drawn at {rendered[0]}x{rendered[1]}" if rendered else ""
            print(f"{title} at {size[0]}x{size[1]}{live}: {measured['fps']:.1f} frames/s over {args.frames} frames "
                  f"(target >= {GUI_TARGETS['fps']:g}), launch to first frame {measured['launch_to_first_frame_s']:.2f} s "
                  f"(target <= {GUI_TARGETS['launch_to_first_frame_s']:g}; process start to the first frame drawn)")
    for i, scenario in enumerate(results["scenarios"]):
        if scenario["scenario"] in GUI_REFERENCES:
            continue
        results["targets"][f"fps {scenario['scenario']}"] = _target(scenario["fps"], GUI_TARGETS["fps"], at_least=True)
        if i == 0:
            results["targets"]["launch to first frame"] = _target(scenario["launch_to_first_frame_s"],
                                                                  GUI_TARGETS["launch_to_first_frame_s"], at_least=False)
    if args.json:
        write_json(args.json, results)
    return 0


def _target(value: float, bound: float, at_least: bool) -> dict:
    return {"value": round(value, 3), "bound": bound, "met": value >= bound if at_least else value <= bound}


def _time_gui(display: str, size, frames: int, extra) -> dict:
    import os
    import subprocess
    import sys
    import tempfile
    import time
    from pathlib import Path

    with tempfile.TemporaryDirectory() as folder:
        shot = Path(folder) / "gui.png"
        launched = time.time()
        result = subprocess.run([sys.executable, "-m", "visilab", "gui", "--size", f"{size[0]}x{size[1]}",
                                 "--frames", str(frames), "--screenshot", str(shot), *extra],
                                env=dict(os.environ, DISPLAY=display), capture_output=True, text=True)
        if result.returncode != 0:
            last = result.stderr.strip().splitlines()[-1] if result.stderr.strip() else result.returncode
            raise OSError(f"the app failed: {last}")
        state = json.loads(shot.with_suffix(".json").read_text())
    render = state["labs"].get("render", {})
    rendered = render.get("rendered")
    return {"fps": state["fps"], "launch_to_first_frame_s": state["first_frame_at"] - launched,
            "labs": sorted(state["labs"]), "picture": render.get("rect", [0, 0])[2:],
            "rendered_at_end": rendered}
