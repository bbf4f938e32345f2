"""What every panel of the study app builds its controls with: one guard for every
callback, hover help, and the frame-to-texture conversion.

Dear PyGui calls a callback with as many of ``(sender, app_data, user_data)`` as its
``__code__.co_argcount`` says (one fewer for a bound method), and does not call a
callable without ``__code__`` (a ``functools.partial``) at all. So a
``lambda s, v, n=name: ...`` receives ``user_data`` (None) as ``n``. Every callback of
the app is made by :func:`on`: a plain three-parameter function whatever the action
takes, so the convention cannot bite, and an error is shown instead of ending the app.
"""
from __future__ import annotations

import os
import sys
import traceback
from collections.abc import Callable
from dataclasses import dataclass

import cv2
import dearpygui.dearpygui as dpg
import numpy as np

from .i18n import tr

TOOLTIP_DELAY = {"seconds": 0.3}  # screenshot runs set it out of reach: no help popping up in pictures


@dataclass(frozen=True)
class ShownError:
    control: str  # what the user touched, as labelled on screen
    message: str


class ErrorLog:
    """Errors of the callbacks and of the panels' frames, newest last, for the window to show."""

    def __init__(self):
        self.errors: list[ShownError] = []

    def report(self, control: str, exc: BaseException) -> None:
        message = str(exc) or type(exc).__name__
        # The same error every frame (a panel that keeps failing) is one entry, not thousands.
        if not (self.errors and (self.errors[-1].control, self.errors[-1].message) == (control, message)):
            self.errors.append(ShownError(control, message))
        print(f"visilab gui: {control}: {message}", file=sys.stderr)
        if os.environ.get("VISILAB_DEBUG"):
            traceback.print_exception(exc)

    def latest(self) -> ShownError | None:
        return self.errors[-1] if self.errors else None

    def clear(self) -> None:
        self.errors.clear()


ERRORS = ErrorLog()


def run_guarded(control: str, action: Callable, *args) -> bool:
    """Run ``action(*args)``; an exception is logged for the window, never raised. True if it ran cleanly."""
    try:
        action(*args)
    except Exception as exc:  # the lesson goes on: the error is shown where the teacher looks
        ERRORS.report(control, exc)
        return False
    return True


def on(control: str, action: Callable[[object], object]) -> Callable[[object, object, object], None]:
    """A Dear PyGui callback for the control labelled ``control``: ``action(app_data)``, guarded.

    ``action`` gets the widget's value (None for a button) and nothing else.
    """
    def callback(sender, app_data, user_data):
        run_guarded(control, action, app_data)
    callback.control = control  # the widget test names the control it fires
    return callback


def fire(item, app_data=None) -> None:
    """Call ``item``'s registered callback exactly as Dear PyGui does (the tests' click)."""
    callback = dpg.get_item_callback(item)
    if callback is None:
        raise ValueError(f"item {item} has no callback")
    code = getattr(callback, "__code__", None)
    if code is None:
        raise TypeError(f"Dear PyGui never calls {callback!r}: it has no __code__")
    count = code.co_argcount - (1 if hasattr(callback, "__self__") else 0)
    args = (item, app_data, dpg.get_item_user_data(item))
    callback(*args[:count], *([None] * max(0, count - 3)))


def help_text(texts: dict, key: str) -> str:
    """``texts[key]`` in the language shown (a tuple: its paragraphs, each translated)."""
    text = texts[key]
    return "\n".join(tr(part) for part in text) if isinstance(text, tuple) else tr(text)


def with_help(item, key: str, texts: dict):
    """Hover help ``texts[key]`` on ``item`` (the concept, not what the widget does); returns ``item``."""
    return with_tooltip(item, help_text(texts, key))


def with_tooltip(item, text: str):
    """Hover help ``text`` (already in the language shown) on ``item``; returns ``item``."""
    with dpg.tooltip(item, delay=TOOLTIP_DELAY["seconds"]):
        dpg.add_text(text)  # the texts break their own lines
    return item


def rgba_float(image: np.ndarray) -> np.ndarray:
    """(H, W, 3) uint8 to the flat float RGBA Dear PyGui's raw textures take."""
    # Widen to RGBA in uint8 first, then scale contiguously: 6x faster than filling
    # three float channels in place (4 ms against 25 ms a 1464x732 frame).
    rgba = cv2.cvtColor(np.ascontiguousarray(image), cv2.COLOR_RGB2RGBA)
    return np.multiply(rgba, np.float32(1 / 255), dtype=np.float32).reshape(-1)
