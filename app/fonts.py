"""The window's fonts: Noto Sans for text and Noto Sans Mono for tables (``assets/fonts``,
SIL Open Font License), with the Vietnamese glyphs.

Each face is rasterised once at the pixel size the font scale asks for, so text on a
projector at ``--font-scale 2`` is drawn from glyphs made at 30 px, not from 15 px
glyphs stretched (Dear ImGui's default bitmap font has ASCII only, and blurs enlarged).
"""
from __future__ import annotations

from dataclasses import dataclass
from importlib.metadata import version

import dearpygui.dearpygui as dpg

from ..assets import path as asset_path

# Dear PyGui 2 (Dear ImGui 1.92) makes the glyphs of any range on demand; 1.x builds only the ranges named.
NAMED_RANGES = int(version("dearpygui").split(".")[0]) < 2
FONT_PX = 15  # the line height at font scale 1 (Dear ImGui's font size: ascent to descent)
SANS = "fonts/NotoSans-Regular.ttf"
MONO = "fonts/NotoSansMono-Regular.ttf"


@dataclass(frozen=True)
class Fonts:
    size: int  # pixels, as loaded
    sans: int | str  # Dear PyGui font items
    mono: int | str


_loaded: dict[str, Fonts] = {}  # the fonts of the Dear PyGui context in use


def pixel_size(font_scale: float) -> int:
    return max(6, round(FONT_PX * font_scale))


def font_path(face: str) -> str:
    return str(asset_path(face))


def load_fonts(font_scale: float = 1.0) -> Fonts:
    """Load both faces at the scale's pixel size and make the sans face the window's own.

    Call once after ``dpg.create_context()``; :func:`bind_mono` draws a table in the other face.
    """
    size = pixel_size(font_scale)
    faces = []
    with dpg.font_registry():
        for face in (SANS, MONO):
            with dpg.font(font_path(face), size) as font:
                if NAMED_RANGES:
                    dpg.add_font_range_hint(dpg.mvFontRangeHint_Default)
                    dpg.add_font_range_hint(dpg.mvFontRangeHint_Vietnamese)
            faces.append(font)
    dpg.bind_font(faces[0])
    _loaded["fonts"] = fonts = Fonts(size, *faces)
    return fonts


def bind_mono(item) -> None:
    """Draw ``item`` (a table) in the monospace face, so that its columns of figures line up."""
    if "fonts" in _loaded:
        dpg.bind_item_font(item, _loaded["fonts"].mono)
