"""``visilab window``: the rendering lab alone, full frame rate, keyboard-driven."""
from __future__ import annotations

from . import arguments


def register(commands) -> None:
    parser = commands.add_parser("window", help="the rendering lab in a window of its own (keys on screen)",
                                 description="The rendering lab alone in a window, at full frame rate, driven by the "
                                             "keyboard (keys on screen).")
    parser.add_argument("--size", type=arguments.size, default=(1280, 720), metavar="WxH")
    parser.add_argument("--frames", type=arguments.positive_int, help="close after this many frames")
    parser.add_argument("--screenshot", type=arguments.writable_file, metavar="FILE",
                        help="save the last frame as PNG or JPEG, by the extension (with --frames; animation steps "
                             "1/30 s a frame)")
    parser.set_defaults(run=run)


def run(args) -> int:
    from visilab.files import IMAGE_SUFFIXES

    from ..errors import CliError
    from ..window import Window

    if args.screenshot and not args.frames:
        raise CliError("--screenshot needs --frames N")
    if args.screenshot and not args.screenshot.lower().endswith(IMAGE_SUFFIXES):
        raise CliError(f"{args.screenshot}: a screenshot is PNG or JPEG ({', '.join(IMAGE_SUFFIXES)})")
    window = Window(args.size)
    try:
        window.run(frames=args.frames, screenshot=args.screenshot, step=1 / 30 if args.screenshot else None)
    finally:
        window.close()
    return 0
