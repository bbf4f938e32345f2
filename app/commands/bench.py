"""``visilab bench``: speed, reported as numbers and ratios measured in one run."""
from __future__ import annotations

import json

from visilab.app.commands import arguments
from visilab.app.commands.bench_localize import register_bench as register_localize_bench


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
                                         "the query run playing), and time to its first frame")
    gui.add_argument("--json", type=arguments.writable_file, metavar="PATH", help="also write the results as JSON")
    gui.add_argument("--frames", type=arguments.positive_int, default=150, help="frames to run")
    gui.add_argument("--size", type=arguments.size, default=(1280, 800), metavar="WxH")
    gui.set_defaults(run=run_gui)
    register_localize_bench(benches)


def write_json(path, results: dict) -> None:
    from visilab.files import write_bytes

    write_bytes(path, (json.dumps(results, indent=2) + "\n").encode())


def run_render(args) -> int:
    from visilab.renderer import bench
    from visilab.renderer.context import shared_context

    results = bench.run(shared_context(), args.size, args.frames)
    print(bench.table(results))
    if args.json:
        write_json(args.json, results)
    return 0


def run_gui(args) -> int:
    """Run the real app as a user would (a fresh process; on a private Xvfb if there is no
    display) and read back what it measured."""
    import contextlib
    import os
    import subprocess
    import sys
    import tempfile
    import time
    from pathlib import Path

    from visilab.app.headless import xvfb_display

    display = contextlib.nullcontext(os.environ.get("DISPLAY")) if os.environ.get("DISPLAY") else xvfb_display()
    with display as name, tempfile.TemporaryDirectory() as folder:
        shot = Path(folder) / "gui.png"
        launched = time.time()
        result = subprocess.run([sys.executable, "-m", "visilab", "gui", "--size", f"{args.size[0]}x{args.size[1]}",
                                 "--frames", str(args.frames), "--screenshot", str(shot), "--play",
                                 "--play-rate", "30"],  # a new query every frame (1/30 s): the heaviest case
                                env=dict(os.environ, DISPLAY=name), capture_output=True, text=True)
        if result.returncode != 0:
            raise OSError(f"the app failed: {result.stderr.strip().splitlines()[-1] if result.stderr.strip() else result.returncode}")
        state = json.loads(shot.with_suffix(".json").read_text())
    results = {"size": list(args.size), "frames": args.frames, "fps": state["fps"],
               "launch_to_first_frame_s": state["first_frame_at"] - launched, "labs": sorted(state["labs"])}
    print(f"study app at {args.size[0]}x{args.size[1]} with labs {', '.join(results['labs'])}: "
          f"{results['fps']:.1f} frames/s over {args.frames} frames (target >= 20), "
          f"launch to first frame {results['launch_to_first_frame_s']:.2f} s (target <= 3)")
    if args.json:
        write_json(args.json, results)
    return 0
