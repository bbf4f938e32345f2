"""The study app's keys: one meaning each, all of them named, the same as visilab window's."""
from __future__ import annotations

from collections import Counter

import dearpygui.dearpygui as dpg

from visilab.app.keys import ACTION_KEYS, CODES, LECTURE_KEYS, help_lines, key_name, setting_keys
from visilab.app.render_lab import RenderLab
from visilab.app.setting_widgets import change
from visilab.app.settings import setting


def every_key() -> list[str]:
    return ([key for lab in ("render", "localize") for key, *_ in setting_keys(lab)]
            + [key for key, _ in ACTION_KEYS] + [name for names, _, _ in LECTURE_KEYS for name in names])


def test_no_key_has_two_meanings_and_each_is_one_dear_pygui_reports():
    keys = every_key()
    assert [key for key, count in Counter(keys).items() if count > 1] == []
    assert set(keys) - {"?"} <= set(CODES.values())
    assert key_name(518) == "PageDown" and key_name(517) == "PageUp"  # Dear ImGui's codes, which the handler reports
    assert key_name(dpg.mvKey_Slash, shift=True) == "?" and key_name(dpg.mvKey_Period) == "."


def test_the_windows_keys_mean_the_same_in_the_study_app():
    # visilab window: T technique, C caps, S V H overlays, Space pause, N step, Up/Down light, 1/2 presets,
    # +/- precision, P save picture, R record.
    assert {"T", "C", "S", "V", "H", "Space", "N", "Up", "Down", "1", "2", "+", "-", "P", "R"} <= set(every_key())
    lab = RenderLab()
    keys = {key: (item, step) for key, _, item, step in setting_keys("render")}
    for key, check in [("T", lambda: lab.technique == "auto"), ("C", lambda: not lab.caps),
                       ("H", lambda: "stencil" in lab.overlays), ("Space", lambda: lab.paused),
                       ("Up", lambda: abs(lab.light[1] - 3.45) < 1e-9), ("2", lambda: lab.preset == "inside"),
                       ("+", lambda: lab.precision == 28)]:
        item, step = keys[key]
        change(item, lab, step(item.get(lab)))
        assert check(), key
    assert setting("render", "technique").get(lab) == "auto"


def test_the_key_help_lists_every_key_once():
    lines = help_lines(("render", "localize"))
    shown = " ".join(keys for keys, _ in lines).replace("Page ", "Page")
    for key in every_key():
        assert key in shown.split(), key
    assert len(lines) == len({what for _, what in lines})
