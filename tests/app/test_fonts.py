"""The window draws Vietnamese with every diacritic: a line drawn by the study app's font in a
Dear PyGui window matches the same line drawn by FreeType (Pillow) from the same font file,
and not the line with its diacritics taken off."""
import json
import os
import subprocess
import sys
import unicodedata
from pathlib import Path

import numpy as np
from PIL import Image, ImageDraw, ImageFont
from scipy.ndimage import binary_dilation

PROBE = Path(__file__).with_name("font_probe.py")
TEXT = "Đồ án tốt nghiệp: độ triệu hồi, ngưỡng, bản đồ bóng"


def ink(gray: np.ndarray) -> np.ndarray:
    """The text's pixels, cropped to their bounding box (light text on a dark ground)."""
    mask = gray > gray.min() + 0.5 * (gray.max() - gray.min())
    rows, cols = np.flatnonzero(mask.any(axis=1)), np.flatnonzero(mask.any(axis=0))
    return mask[rows[0]:rows[-1] + 1, cols[0]:cols[-1] + 1]


def freetype_ink(text: str, font_file: str, pixel_size: int) -> np.ndarray:
    """``text`` drawn by FreeType at Dear ImGui's size: ``pixel_size`` from ascent to descent, not the em."""
    probe = ImageFont.truetype(font_file, 1000)
    em = pixel_size * 1000 / sum(probe.getmetrics())
    font = ImageFont.truetype(font_file, em)
    image = Image.new("L", (int(em * len(text)), 3 * pixel_size))
    ImageDraw.Draw(image).text((pixel_size, pixel_size), text, font=font, fill=255)
    return ink(np.asarray(image, dtype=float))


def agreement(a: np.ndarray, b: np.ndarray) -> float:
    """The share of each one's ink within a pixel of the other's (the worse of the two), top left aligned."""
    height, width = max(a.shape[0], b.shape[0]), max(a.shape[1], b.shape[1])
    a, b = (np.pad(m, ((0, height - m.shape[0]), (0, width - m.shape[1]))) for m in (a, b))
    near_a, near_b = binary_dilation(a, iterations=1), binary_dilation(b, iterations=1)
    return min(np.sum(a & near_b) / np.sum(a), np.sum(b & near_a) / np.sum(b))


def without_diacritics(text: str) -> str:
    plain = "".join(c for c in unicodedata.normalize("NFD", text) if not unicodedata.combining(c))
    return plain.replace("Đ", "D").replace("đ", "d")


def test_the_window_draws_vietnamese_as_freetype_draws_it_from_the_same_font(display, tmp_path):
    """At --font-scale 2 (30 px): at 15 px a diacritic is a few faint pixels, too few to tell a missing one."""
    shot = tmp_path / "probe.png"
    result = subprocess.run([sys.executable, str(PROBE), TEXT, "2", str(shot)], capture_output=True,
                            text=True, env=dict(os.environ, DISPLAY=display), timeout=120)
    assert result.returncode == 0, result.stderr[-2000:]
    probe = json.loads(shot.with_suffix(".json").read_text())
    x, y, w, h = probe["rect"]
    window = ink(np.asarray(Image.open(shot).convert("L"), dtype=float)[y:y + h, x:x + w])
    drawn = freetype_ink(TEXT, probe["font"], probe["size"])
    plain = freetype_ink(without_diacritics(TEXT), probe["font"], probe["size"])
    assert abs(window.shape[0] - drawn.shape[0]) <= 1 and abs(window.shape[1] - drawn.shape[1]) <= 0.02 * drawn.shape[1]
    assert agreement(window, drawn) > 0.9
    assert agreement(window, plain) < agreement(window, drawn) - 0.1  # the diacritics are what agrees
