"""``visilab gui``: the study app (``visilab`` with no arguments opens it too)."""
from __future__ import annotations

import argparse
from pathlib import Path

from ...renderer.options import OVERLAYS, TECHNIQUES
from ..errors import CliError
from ..i18n import LANGUAGES
from . import arguments
from .render import overlay_list

LABS = ("render", "localize")


def add_gui_arguments(parser) -> None:
    parser.add_argument("--lab", choices=LABS, help="open one lab full-window (for a projector)")
    parser.add_argument("--size", type=arguments.size, default=(1280, 800), metavar="WxH", help="window size")
    parser.add_argument("--font-scale", type=arguments.bounded_float(0.5, 4), default=1.0,
                        help="larger text for a projector (0.5..4)")
    parser.add_argument("--language", choices=tuple(LANGUAGES), default=None,
                        help="the window's language (default: from LANGUAGE, LC_ALL, LC_MESSAGES, LANG; vi... is "
                             "Vietnamese); the command line stays English")
    parser.add_argument("--screenshot", type=arguments.writable_file, metavar="FILE",
                        help="run --frames frames, save what the window shows as PNG or JPEG (by the extension), "
                             "and a .json of its state beside it, and exit")
    parser.add_argument("--frames", type=arguments.positive_int, default=None,
                        help="frames to run, then exit (with --screenshot: frames before it, default 30)")
    parser.add_argument("--describe", type=arguments.writable_file, metavar="FILE",
                        help="keep FILE up to date with a JSON of every widget: label, kind, value, rect on screen")
    parser.add_argument("--play", action="store_true", help="start stepping through the query run")
    parser.add_argument("--play-rate", type=arguments.positive_float, default=None, metavar="Q",
                        help="queries a second while playing (default 4; screenshot runs count 1/30 s a frame)")
    parser.add_argument("--localize-tab", choices=("step", "evaluation"), default="step",
                        help="the localisation lab's tab shown first")
    parser.add_argument("--technique", choices=TECHNIQUES, default="zfail", help="the rendering lab's first technique")
    parser.add_argument("--overlay", type=overlay_list, default=frozenset(), metavar="LIST",
                        help=f"overlays shown from the start, comma-separated: {', '.join(OVERLAYS)}")
    parser.add_argument("--render-scale", type=render_scale, default=None, metavar="auto|S",
                        help="the moving picture's resolution, a share of its size in (0, 1]; default auto: "
                             "lowered while the frame rate is under 20 frames/s (1 with --screenshot)")
    parser.add_argument("--lesson", metavar="NAME|FILE",
                        help="open both labs as a lesson left them: a shipped lesson (visilab lessons) or a lesson file")
    parser.add_argument("--lecture", metavar="NAME|FILE",
                        help="give a lecture: its lessons in order, Page Down / Page Up (a clicker) to move; a shipped "
                             "lecture (visilab lectures) or a lecture file")
    parser.add_argument("--step", type=arguments.positive_int, default=1, metavar="K",
                        help="with --lecture: open its K-th lesson (from 1)")
    parser.add_argument("--data", metavar="DIR", help="the localisation lab's dataset folder (map/ and query/); "
                                                      "default: the built-in synthetic library")


def render_scale(text: str) -> float | str:
    """``auto`` or a share of the picture's size in (0, 1]."""
    if text == "auto":
        return text
    scale = arguments.positive_float(text)
    if scale > 1:
        raise argparse.ArgumentTypeError(f"a render scale is at most 1, not {text}")
    return scale


def register(commands) -> None:
    parser = commands.add_parser("gui", help="open the study app",
                                 description="Open the study app with both labs (plain `visilab` opens it too).")
    add_gui_arguments(parser)
    parser.set_defaults(run=run)


def check_gui_outputs(args) -> None:
    """Refuse a screenshot, its JSON or a description that would replace the lesson or a dataset image."""
    from ..lessons import load_lesson

    inputs, datasets = [], [args.data]
    if args.lesson:
        lesson = load_lesson(args.lesson)
        if "/" in args.lesson or "\\" in args.lesson or args.lesson.endswith(".json"):  # a file, not a shipped name
            inputs.append((args.lesson, f"the lesson {args.lesson}"))
        datasets.append(lesson.localize.dataset)
    inputs += [(path, f"the dataset file {path}") for dataset in datasets if dataset for part in ("map", "query")
               for path in sorted(Path(dataset, part).glob("*")) if path.is_file()]
    outputs = {"--screenshot": args.screenshot, "--describe": args.describe}
    if args.screenshot:
        outputs["--screenshot's JSON"] = str(Path(args.screenshot).with_suffix(".json"))
    arguments.check_outputs(outputs, inputs)


def run(args) -> int:
    if args.lesson and args.lecture:
        raise CliError("--lesson and --lecture: open one or the other")
    if args.step != 1 and not args.lecture:
        raise CliError("--step counts the lessons of a --lecture")
    from ..gui import GuiOptions
    from ..gui import run as run_gui

    check_gui_outputs(args)
    labs = (args.lab,) if args.lab else LABS
    return run_gui(GuiOptions(labs=labs, size=args.size, screenshot=args.screenshot, frames=args.frames,
                              font_scale=args.font_scale, data=args.data, play=args.play, play_rate=args.play_rate,
                              localize_tab=args.localize_tab, describe=args.describe, technique=args.technique,
                              overlays=tuple(sorted(args.overlay)), lesson=args.lesson, lecture=args.lecture,
                              step=args.step,
                              render_scale=args.render_scale, language=args.language))
