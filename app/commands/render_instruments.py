"""``visilab render --passes DIR`` and ``--split A,B``: the frame pass by pass, and one
frame by two techniques side by side (the teaching instruments of the rendering lab)."""
from __future__ import annotations

import argparse
import os

from ...renderer.options import TECHNIQUES, Technique


def technique_pair(text: str) -> tuple[Technique, Technique]:
    """``A,B``: two different techniques."""
    names = [part.strip() for part in text.split(",")]
    if len(names) != 2 or names[0] == names[1]:
        raise argparse.ArgumentTypeError(f"expected two different techniques like zpass,zfail, got {text!r}")
    try:
        return tuple(Technique.check(name, "technique") for name in names)
    except ValueError as error:
        raise argparse.ArgumentTypeError(str(error)) from None


def passes_folder(text: str) -> str:
    """A folder to write into: it exists, or its parent does (it is then made)."""
    if os.path.exists(text) and not os.path.isdir(text):
        raise argparse.ArgumentTypeError(f"{text} is a file, not a folder")
    parent = os.path.dirname(os.path.abspath(text))
    if not os.path.isdir(text) and not os.path.isdir(parent):
        raise argparse.ArgumentTypeError(f"cannot make {text}: folder {parent} does not exist")
    if not os.access(text if os.path.isdir(text) else parent, os.W_OK):
        raise argparse.ArgumentTypeError(f"cannot write into {text}")
    return text


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--passes", type=passes_folder, metavar="DIR",
                        help="also write the colour, depth and stencil buffers as each pass left them into DIR, "
                             "with DIR/passes.json naming them in frame order")
    parser.add_argument("--split", type=technique_pair, metavar="A,B",
                        help=f"the same frame by two techniques side by side ({', '.join(TECHNIQUES)}), "
                             "disagreements in magenta; the PNG is twice as wide")


def check(args) -> None:
    """Refuse combinations that ask for more than one frame's buffers."""
    if args.split and (args.compare or args.dump or args.passes):
        raise ValueError("--split draws two frames: leave out --compare, --dump and --passes")
    if args.passes and args.compare:
        raise ValueError("--passes steps through one frame: leave out --compare")


def run_split(args, renderer, state, camera, options) -> None:
    from visilab.files import write_png

    from ...renderer.compare import compose_comparison, split

    comparison = split(renderer, state, camera, options, args.split)
    write_png(args.out, compose_comparison(comparison, args.overlay, info=args.info))
    print(f"{args.split[0]} and {args.split[1]} disagree on {comparison.disagreement:.2%} of the geometry pixels")


def render_with_passes(args, renderer, state, camera, options):
    """The frame, and the ``{path: bytes}`` of its pass-by-pass pictures in ``args.passes``."""
    from ...renderer.steps import render_steps, steps_files

    frame, steps = render_steps(renderer, state, camera, options)
    return frame, steps_files(args.passes, steps)
