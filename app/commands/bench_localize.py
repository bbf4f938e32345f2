"""``visilab bench localize``: stage timings and Gardens Point accuracy of the localisation lab
(``register_bench`` adds it to ``visilab bench``)."""
from __future__ import annotations

import os
from pathlib import Path

from .arguments import positive_int, writable_file

DEFAULT_DATA = Path(__file__).resolve().parents[3] / "shared" / "data"


def register_bench(bench_subparsers) -> None:
    parser = bench_subparsers.add_parser(
        "localize", help="time GIST, features, vocabulary, Chow-Liu and queries; Gardens Point accuracy",
        description="Print and write (JSON) the localisation lab's speed and accuracy numbers.")
    parser.add_argument("--json", type=writable_file, default="bench_localize.json", metavar="FILE",
                        help="where to write the numbers (default bench_localize.json)")
    parser.add_argument("--data", metavar="DIR",
                        help=f"folder holding gardens_point/ (default $VISILAB_DATA, else {DEFAULT_DATA})")
    parser.add_argument("--words", type=positive_int, default=2600, metavar="K",
                        help="vocabulary size for Gardens Point (default 2600, like the openFABMAP peer)")
    parser.add_argument("--seeds", type=positive_int, default=3, metavar="N",
                        help="Gardens Point accuracy pooled over vocabulary seeds 0..N-1 (default 3)")
    parser.add_argument("--quick", action="store_true", help="small sizes only (a smoke run)")
    parser.set_defaults(run=run_bench_localize)


def run_bench_localize(args) -> int:
    from ...localization.bench import run_bench

    if args.data is not None and not os.path.isdir(args.data):  # a typo must not pass as "no data here"
        raise ValueError(f"--data {args.data}: no such folder")
    data = args.data or os.environ.get("VISILAB_DATA", str(DEFAULT_DATA))
    run_bench(data, args.json, n_words=args.words, seeds=args.seeds, quick=args.quick)
    print(f"wrote {args.json}")
    return 0
