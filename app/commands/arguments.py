"""Argument types shared by the sub-commands: each rejects bad input with one clear line."""
from __future__ import annotations

import argparse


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


def vector3(text: str) -> tuple[float, float, float]:
    """``X,Y,Z`` of three finite numbers."""
    try:
        values = tuple(float(p) for p in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected three numbers like 1,2.5,-3, got {text!r}") from None
    if len(values) != 3 or not all(abs(v) < float("inf") for v in values):
        raise argparse.ArgumentTypeError(f"expected three finite numbers like 1,2.5,-3, got {text!r}")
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
    def parse(text: str) -> int:
        value = whole_number(text)
        if not low <= value <= high:
            raise argparse.ArgumentTypeError(f"must be in {low}..{high}, got {value}")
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
