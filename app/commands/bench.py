"""``visilab bench``: speed, reported as numbers and ratios measured in one run."""
from __future__ import annotations

import json

from app.commands import arguments


def register(commands) -> None:
    parser = commands.add_parser("bench", help="measure speed", description=__doc__)
    benches = parser.add_subparsers(dest="bench", metavar="WHAT", required=True)
    render = benches.add_parser("render", help="frame time per technique, volume building, connectivity")
    render.add_argument("--json", type=arguments.writable_file, metavar="PATH", help="also write the results as JSON")
    render.add_argument("--frames", type=arguments.positive_int, default=120, help="frames measured per technique")
    render.add_argument("--size", type=arguments.size, default=(800, 600), metavar="WxH")
    render.set_defaults(run=run_render)


def write_json(path, results: dict) -> None:
    from renderer.files import write_atomically

    write_atomically(path, (json.dumps(results, indent=2) + "\n").encode())


def run_render(args) -> int:
    from renderer import bench
    from renderer.context import shared_context

    results = bench.run(shared_context(), args.size, args.frames)
    print(bench.table(results))
    if args.json:
        write_json(args.json, results)
    return 0
