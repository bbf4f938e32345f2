"""``visilab dataset synth``: render the synthetic library (map and query traversals)."""
from __future__ import annotations

import argparse
import sys
import time

from .arguments import positive_int, seed, size
from .progress import progress_bar


def register(subparsers) -> None:
    dataset = subparsers.add_parser("dataset", help="make datasets for the localisation lab",
                                    description="Make datasets for the localisation lab.")
    actions = dataset.add_subparsers(dest="action", metavar="ACTION", parser_class=type(dataset))
    dataset.set_defaults(run=lambda args: _missing_action(dataset))
    synth = actions.add_parser(
        "synth", help="render the synthetic indoor library",
        description="Render two traversals (map, query) of a robot route through a synthetic library: "
                    "DIR/map/ and DIR/query/ with NNNNNN.png, poses.csv, metadata.json, and DIR/metadata.json.")
    synth.add_argument("--out", required=True, metavar="DIR", help="folder to create (must not exist, or be empty)")
    synth.add_argument("--frames", type=frames, default=500, metavar="N", help="frames per traversal (default 500)")
    synth.add_argument("--size", type=size, default=(320, 240), metavar="WxH", help="image size (default 320x240)")
    synth.add_argument("--seed", type=seed, default=0, metavar="S", help="random seed (default 0)")
    synth.add_argument("--set", dest="overrides", action="append", default=[], type=knob, metavar="KNOB=VALUE",
                       help="set a data knob, e.g. library.aisles=6, library.repetition=0.9, "
                            "query.lateral_offset=0.3, query_lighting.lights_off=0.5 (repeatable)")
    synth.add_argument("--force", action="store_true", help="replace DIR if it exists: once the new dataset is complete, DIR and "
                            "everything in it are deleted (refused for the working directory and the folders above it)")
    synth.set_defaults(run=run_synth)
    default = actions.add_parser(
        "default", help="make sure the built-in dataset is in the cache; print its folder",
        description="Render the built-in synthetic library into visilab's cache folder unless it is already "
                    "there and complete (VISILAB_CACHE_DIR overrides the folder), then print its path.")
    default.set_defaults(run=run_default)


def run_synth(args) -> int:
    from ...localization.synthetic import SynthConfig, with_overrides, write_dataset
    from ...localization.synthetic.traversal import check_output

    config = with_overrides(SynthConfig(seed=args.seed, frames=args.frames, size=args.size), dict(args.overrides))
    check_output(args.out, args.force, hint="remove it, or pass --force to replace it")
    start = time.perf_counter()
    with progress_bar("rendering") as progress:
        out = write_dataset(args.out, config, progress, overwrite=args.force)
    print(f"wrote {out} (2 x {config.frames} frames at {config.size[0]}x{config.size[1]}, seed {config.seed}) "
          f"in {time.perf_counter() - start:.1f} s", file=sys.stderr)
    return 0


def run_default(args) -> int:
    from ...localization.synthetic import ensure_default_dataset

    with progress_bar("rendering the built-in library") as progress:
        path = ensure_default_dataset(progress)
    print(path)
    return 0


def frames(text: str) -> int:
    value = positive_int(text)
    if value < 2:
        raise argparse.ArgumentTypeError(f"a traversal needs at least 2 frames, got {value}")
    return value


def knob(text: str) -> tuple[str, str]:
    name, sep, value = text.partition("=")
    if not sep or not name.strip() or not value.strip():
        raise argparse.ArgumentTypeError(f"expected KNOB=VALUE like library.aisles=6, got {text!r}")
    return name.strip(), value.strip()


def _missing_action(parser) -> int:
    print(f"{parser.prog}: error: choose an action: synth or default", file=sys.stderr)
    return 2
