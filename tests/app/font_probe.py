"""Draw one line of text in the study app's font, in a Dear PyGui window, and save what the
window shows with the text's place in it.

Run as a program on a display (``test_fonts.py`` does): ``python font_probe.py TEXT FONT_SCALE OUT.png``;
``OUT.json`` beside it holds the text's rect and the font's file and pixel size.
"""
from __future__ import annotations

import json
import sys
from pathlib import Path

import dearpygui.dearpygui as dpg

from visilab.app.capture import capture_window
from visilab.app.fonts import SANS, font_path, load_fonts


def main(text: str, font_scale: float, out: str) -> int:
    dpg.create_context()
    try:
        fonts = load_fonts(font_scale)
        dpg.create_viewport(title="font probe", width=900, height=200)
        dpg.setup_dearpygui()
        dpg.show_viewport()
        with dpg.window(tag="main"):
            item = dpg.add_text(text)
        dpg.set_primary_window("main", True)
        for _ in range(5):
            dpg.render_dearpygui_frame()
        x, y = dpg.get_item_rect_min(item)
        w, h = dpg.get_item_rect_size(item)
        capture_window(out)
    finally:
        dpg.destroy_context()
    Path(out).with_suffix(".json").write_text(json.dumps(
        {"rect": [int(x), int(y), int(w), int(h)], "font": font_path(SANS), "size": fonts.size}))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1], float(sys.argv[2]), sys.argv[3]))
