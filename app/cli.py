"""The ``visilab`` command: one sub-command per module in ``app.commands``.

Every user mistake ends as one line on stderr and exit status 2; set
``VISILAB_DEBUG=1`` to get the traceback instead.
"""
from __future__ import annotations

import argparse
import os
import sys

from app.commands import COMMAND_MODULES
from app.errors import CliError
from renderer.context import ContextError

USAGE_ERROR = 2


class OneLineParser(argparse.ArgumentParser):
    """argparse, but a usage mistake is one line (``--help`` still shows the usage)."""

    def error(self, message: str):
        self.exit(USAGE_ERROR, f"{self.prog}: error: {message}\n")


def build_parser() -> argparse.ArgumentParser:
    parser = OneLineParser(prog="visilab", description=__doc__.splitlines()[0])
    commands = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=OneLineParser)
    for module in COMMAND_MODULES:
        module.register(commands)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    argv = sys.argv[1:] if argv is None else argv
    # No command opens the study app, as a desktop user expects.
    args = parser.parse_args(argv or ["gui"])
    try:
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
