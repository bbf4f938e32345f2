"""The study app's keyboard: a presenter's clicker (Page Down / Page Up), the lecture keys, and a
key for each control on a lesson's path, the same as ``visilab window``'s where they overlap.

The settings' keys come from their descriptions (``app/settings.py``); this module names the
keys Dear PyGui reports and lists them all for the key-help overlay (F1 or ?).
"""
from __future__ import annotations

import dearpygui.dearpygui as dpg

from .i18n import N_
from .settings import SETTINGS

# The lecture's keys: what presentation software does with them.
LECTURE_KEYS = (
    (("PageDown", "Right"), "Page Down / Right", N_("next lesson")),
    (("PageUp", "Left"), "Page Up / Left", N_("previous lesson")),
    (("Home",), "Home", N_("first lesson")),
    (("End",), "End", N_("last lesson")),
    (("B", "."), "B / .", N_("blank the screen (again: show it)")),
    (("F1", "?"), "F1 / ?", N_("these keys")),
)
# Actions that are not settings.
ACTION_KEYS = (("N", N_("step one frame")), ("P", N_("save picture")), ("R", N_("record / stop")))
SPECIAL = {"Right": "mvKey_Right", "Left": "mvKey_Left",
           "Home": "mvKey_Home", "End": "mvKey_End", "Up": "mvKey_Up", "Down": "mvKey_Down", "Space": "mvKey_Spacebar",
           "F1": "mvKey_F1", ".": "mvKey_Period", ",": "mvKey_Comma", "[": "mvKey_Open_Brace",
           "]": "mvKey_Close_Brace", "-": "mvKey_Minus", "/": "mvKey_Slash"}
# Dear PyGui 2.3's mvKey_Next, mvKey_Prior, mvKey_Colon and mvKey_Plus hold GLFW's codes (267, 266,
# 59, 61), but its key handlers report Dear ImGui's: these are ImGuiKey_PageDown, PageUp, Semicolon
# and Equal (the + key), as the real-key test presses them.
IMGUI_KEYS = {518: "PageDown", 517: "PageUp", 601: ";", 602: "+"}
ALIASES = {"mvKey_Add": "+", "mvKey_Subtract": "-"}  # the keypad's


def _codes() -> dict[int, str]:
    codes = {getattr(dpg, f"mvKey_{c}"): c for c in "ABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789"}
    codes |= {getattr(dpg, constant): name for name, constant in SPECIAL.items()}
    codes |= {getattr(dpg, constant): name for constant, name in ALIASES.items()}
    return codes | IMGUI_KEYS


CODES = _codes()


def key_name(code: int, shift: bool = False) -> str | None:
    """Our name of the key Dear PyGui reports (``?`` is shift and slash)."""
    name = CODES.get(code)
    return "?" if name == "/" and shift else name


def setting_keys(lab: str) -> list[tuple[str, str, object, object]]:
    """(key, what it does, setting, change) for each key of a lab's settings."""
    return [(key, what, setting, change) for setting in SETTINGS[lab] for key, what, change in setting.keys]


def help_lines(labs) -> list[tuple[str, str]]:
    """(keys, what) for the key-help overlay: the lecture's keys, then each lab's (``what`` in English:
    a msgid)."""
    lines = [(shown, what) for _, shown, what in LECTURE_KEYS]
    if "render" in labs:
        lines += [(key, what) for key, what, _, _ in setting_keys("render")] + list(ACTION_KEYS)
    if "localize" in labs:
        lines += [(key, what) for key, what, _, _ in setting_keys("localize")]
    return lines
