"""The ``visilab`` command: one sub-command per module in ``visilab.app.commands``.

Every user mistake ends as one line on stderr and exit status 2; set
``VISILAB_DEBUG=1`` to get the traceback instead. A warning is one line too.
"""
from __future__ import annotations

import argparse
import os
import re
import sys
import warnings

from ..renderer.context import ContextError
from .commands import COMMAND_MODULES
from .errors import CliError

USAGE_ERROR = 2
DESCRIPTION = ("visilab: study stencil shadow volumes and FAB-MAP / FAB-MAP* localisation. "
               "Without a command it opens the study app.")


class OneLineParser(argparse.ArgumentParser):
    """argparse, but a usage mistake is one line (``--help`` still shows the usage)."""

    def error(self, message: str):
        self.exit(USAGE_ERROR, f"{self.prog}: error: {message}\n")


# A value such as "-7,1.2,3" (a point): argparse takes anything that starts with "-"
# for an option unless it is one plain number.
_LEADING_MINUS_NUMBER = re.compile(r"-\.?\d")


def glue_negative_values(argv: list[str]) -> list[str]:
    """``--camera -7,1.2,3`` as ``--camera=-7,1.2,3``, which argparse reads as meant."""
    glued, i = [], 0
    while i < len(argv):
        if (argv[i].startswith("--") and "=" not in argv[i] and i + 1 < len(argv)
                and _LEADING_MINUS_NUMBER.match(argv[i + 1])):
            glued.append(f"{argv[i]}={argv[i + 1]}")
            i += 2
        else:
            glued.append(argv[i])
            i += 1
    return glued


def build_parser() -> argparse.ArgumentParser:
    parser = OneLineParser(prog="visilab", description=DESCRIPTION)
    commands = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=OneLineParser)
    for module in COMMAND_MODULES:
        module.register(commands)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    argv = glue_negative_values(sys.argv[1:] if argv is None else argv)
    if not sys.stderr.isatty():
        # A log file gets a progress line every 10 s instead of ten a second (tqdm reads
        # its TQDM_* defaults when first imported, which is after this).
        os.environ.setdefault("TQDM_MININTERVAL", "10")
    # No command opens the study app, as a desktop user expects.
    args, unknown = parser.parse_known_args(argv or ["gui"])
    if unknown:  # argparse would blame "visilab", not the sub-command they were given to
        parser.exit(USAGE_ERROR, f"visilab {args.command}: error: unrecognized arguments: {' '.join(unknown)}\n")
    try:
        with warnings.catch_warnings():
            warnings.showwarning = lambda message, *_: print(f"visilab {args.command}: warning: {message}", file=sys.stderr)
            return args.run(args) or 0
    except (CliError, ValueError, OSError, ContextError) as exc:
        if os.environ.get("VISILAB_DEBUG"):
            raise
        print(f"visilab {args.command}: error: {exc}", file=sys.stderr)
        return USAGE_ERROR
    except KeyboardInterrupt:
        print(f"visilab {args.command}: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
