"""Argument types shared by the sub-commands: each rejects bad input with one clear line."""
from __future__ import annotations

import argparse
import os


def size(text: str) -> tuple[int, int]:
    """``WxH`` with both sides in 1..8192."""
    parts = text.lower().split("x")
    try:
        width, height = (int(p) for p in parts)
    except ValueError:
        raise argparse.ArgumentTypeError(f"size must look like 800x600, got {text!r}") from None
    if not (0 < width <= 8192 and 0 < height <= 8192):
        raise argparse.ArgumentTypeError(f"size sides must be in 1..8192, got {text!r}")
    return width, height


# Metres from the room's centre: the room is 10 m across; at 1e308 the matrices overflow and
# the frame is black, with only numpy's "invalid value" warning.
MAX_COORDINATE = 1e4


def vector3(text: str) -> tuple[float, float, float]:
    """``X,Y,Z`` of three finite numbers, each within ``MAX_COORDINATE``."""
    try:
        values = tuple(float(p) for p in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected three numbers like 1,2.5,-3, got {text!r}") from None
    if len(values) != 3 or not all(abs(v) < float("inf") for v in values):
        raise argparse.ArgumentTypeError(f"expected three finite numbers like 1,2.5,-3, got {text!r}")
    if not all(abs(v) <= MAX_COORDINATE for v in values):
        raise argparse.ArgumentTypeError(f"coordinates must be within +-{MAX_COORDINATE:g} m, got {text!r}")
    return values


def whole_number(text: str) -> int:
    try:
        return int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a whole number, got {text!r}") from None


def seed(text: str) -> int:
    value = whole_number(text)
    if not 0 <= value < 2**63:
        raise argparse.ArgumentTypeError(f"seed must be in 0..2^63-1, got {value}")
    return value


def positive_int(text: str) -> int:
    value = whole_number(text)
    if value <= 0:
        raise argparse.ArgumentTypeError(f"must be positive, got {value}")
    return value


def finite_float(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if not abs(value) < float("inf"):
        raise argparse.ArgumentTypeError(f"expected a finite number, got {text!r}")
    return value


def positive_float(text: str) -> float:
    value = finite_float(text)
    if value <= 0:
        raise argparse.ArgumentTypeError(f"must be positive, got {value:g}")
    return value


def nonnegative_float(text: str) -> float:
    value = finite_float(text)
    if value < 0:
        raise argparse.ArgumentTypeError(f"must be >= 0, got {value:g}")
    return value


def bounded_int(low: int, high: int):
    """A whole number in ``low..high``; the message names the limits."""
    return _bounded(whole_number, low, high)


def bounded_float(low: float, high: float):
    """A finite number in ``low..high``; the message names the limits."""
    return _bounded(finite_float, low, high)


def _bounded(read, low, high):
    def shown(value) -> str:
        return f"{value:g}" if isinstance(value, float) else str(value)

    def parse(text: str):
        value = read(text)
        if not low <= value <= high:
            raise argparse.ArgumentTypeError(f"must be in {shown(low)}..{shown(high)}, got {shown(value)}")
        return value
    return parse


def writable_file(text: str) -> str:
    """A path that can be written as a file (checked before long work starts; the rules are
    ``visilab.files``': a read-only file is refused, a device or a link's target written through)."""
    from visilab.files import check_writable

    try:
        check_writable(text)
    except OSError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None
    return text


def check_outputs(outputs: dict, inputs=(), folders: dict | None = None) -> None:
    """Refuse, before any work is done, an output that would replace an input or another output.

    ``outputs`` maps a label (``--out``, or ``--screenshot's JSON`` for a file written beside
    one) to a path or None; ``inputs`` is ``(path, what)`` pairs, every file the command
    reads; ``folders`` maps a label to an output folder, which claims every path inside it.
    Paths are compared as given and as their links resolve (a replaced link loses the input).
    """
    def same_file(path):
        return {os.path.abspath(path), os.path.realpath(path)}

    taken = {}  # a resolved path -> what it is, an input or the output that claimed it
    for path, what in inputs:
        taken |= dict.fromkeys(same_file(path), what)
    claimed_folders = {label: os.path.realpath(path) for label, path in (folders or {}).items() if path}
    for label, path in outputs.items():
        if path is None:
            continue
        keys = same_file(path)
        for folder_label, folder in claimed_folders.items():
            if any(os.path.commonpath([key, folder]) == folder for key in keys):
                raise ValueError(f"{label} {path} is inside {folder_label} {folder}, which is written into; "
                                 "write it elsewhere")
        clash = next((taken[key] for key in keys if key in taken), None)
        if clash in outputs:
            raise ValueError(f"{clash} and {label} name the same file {path}; write them to two files")
        if clash is not None:
            raise ValueError(f"{label} {path} would replace {clash}; write it elsewhere")
        taken |= dict.fromkeys(keys, label)
    for path, what in inputs:
        for folder_label, folder in claimed_folders.items():
            if os.path.commonpath([os.path.realpath(path), folder]) == folder:
                raise ValueError(f"{folder_label} {folder} holds {what}, which it could replace; "
                                 "write into another folder")
