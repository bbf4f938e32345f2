"""Procedural textures for the library, as numpy arrays: no GL, no files.

Every texture is an (H, W, 3) uint8 RGB array, top row first. They are drawn at
their natural aspect ratio and stretched to the common layer size by
:func:`texture_layers`; the geometry maps them back onto panels of the right shape.
"""
from __future__ import annotations

import cv2
import numpy as np

from .layout import LOWSHELF_TEXTURES, Layout

LAYER_SIZE = (256, 512)  # width, height of every texture layer
STRETCHED = 2.5  # signs, boards, end caps, the exit: text a camera can read, squeezed 2.5x or more

# Book-cloth colours: deep reds, blues, greens, browns, black, cream, a few brights.
BOOK_COLOURS = np.array([
    (120, 20, 25), (150, 35, 30), (90, 15, 40), (25, 40, 95), (30, 60, 120), (20, 30, 60),
    (25, 75, 45), (40, 95, 60), (15, 50, 35), (95, 60, 30), (120, 80, 45), (70, 45, 25),
    (25, 25, 28), (200, 185, 150), (225, 210, 175), (170, 150, 110), (200, 150, 40),
    (180, 90, 30), (90, 110, 130), (130, 130, 125), (60, 110, 130), (150, 60, 90),
], dtype=np.float32)
MARK_COLOURS = np.array([(215, 180, 90), (235, 235, 225), (20, 20, 20), (190, 160, 70)], dtype=np.float32)
WOOD = np.array((150, 108, 68), dtype=np.float32)


def bay_texture(rng: np.random.Generator, levels: int, width_px: int = 256, height_px: int = 512,
                low: bool = False) -> np.ndarray:
    """A shelf bay full of books: wooden frame, ``levels`` shelves, spines of varied
    colour, width and height, with title bands, title-like marks and call-number labels."""
    w, h = width_px, height_px
    img = np.empty((h, w, 3), np.float32)
    img[:] = (28, 22, 18)  # the dark back of the shelf
    side, board, top = 8, 9, 12
    level_h = (h - top) / levels
    for level in range(levels):
        y_bottom = int(round(top + (level + 1) * level_h)) - board  # the board this level stands on
        y_top = int(round(top + level * level_h))
        x = side + int(rng.integers(0, 6))
        while x < w - side - 3:
            bw = int(rng.integers(5, 17))
            if rng.random() < 0.04:  # a gap, or a book lying flat
                x += int(rng.integers(4, 20))
                continue
            bw = min(bw, w - side - x)
            if bw < 3:
                break
            bh = int((y_bottom - y_top - 4) * rng.uniform(0.62, 0.97))
            colour = BOOK_COLOURS[rng.integers(len(BOOK_COLOURS))] * rng.uniform(0.75, 1.15)
            y0 = y_bottom - bh
            spine = np.empty((bh, bw, 3), np.float32)
            spine[:] = colour
            # Title bands near the top and bottom of the spine.
            mark = MARK_COLOURS[rng.integers(len(MARK_COLOURS))]
            for _ in range(int(rng.integers(0, 3))):
                yb = int(rng.integers(2, max(3, bh // 5)))
                spine[yb:yb + int(rng.integers(1, 3))] = mark
                spine[bh - yb - 2:bh - yb] = mark
            # Title-like marks: short dashes down the middle of the spine.
            if bw >= 6:
                ymark = int(bh * rng.uniform(0.15, 0.3))
                yend = int(bh * rng.uniform(0.55, 0.75))
                cx0, cx1 = bw // 2 - max(1, bw // 5), bw // 2 + max(1, bw // 5)
                while ymark < yend:
                    dash = int(rng.integers(2, 6))
                    spine[ymark:ymark + dash, cx0:cx1] = mark
                    ymark += dash + int(rng.integers(1, 3))
            # A white call-number label near the bottom.
            if bw >= 7 and rng.random() < 0.7:
                ly = bh - int(rng.integers(10, 16))
                spine[ly:ly + 7, 1:bw - 1] = (235, 232, 220)
                spine[ly + 2:ly + 3, 2:bw - 2] = (40, 40, 40)
                spine[ly + 4:ly + 5, 2:bw - 3] = (40, 40, 40)
            # Round spines: darker at the edges.
            profile = 0.72 + 0.28 * np.sin(np.linspace(0.15, np.pi - 0.15, bw)) ** 0.6
            spine *= profile[None, :, None]
            img[y0:y_bottom, x:x + bw] = spine
            x += bw + (1 if rng.random() < 0.3 else 0)
        # The board under this level, with a lit front edge.
        img[y_bottom:y_bottom + board] = WOOD * 0.92
        img[y_bottom:y_bottom + 2] = WOOD * 1.12
    img[:top] = WOOD
    img[:, :side] = WOOD * 0.85
    img[:, w - side:] = WOOD * 0.85
    if low:
        img[-board:] = WOOD * 0.8
    img += rng.normal(0.0, 3.0, img.shape).astype(np.float32)
    return _u8(img)


def sign_texture(aisle: int, bays: int) -> np.ndarray:
    """A hanging aisle sign: the aisle number and the call-number range it holds."""
    img = np.zeros((200, 500, 3), np.uint8)
    img[:] = (20, 45, 110)
    cv2.rectangle(img, (6, 6), (493, 193), (235, 235, 235), 4)
    _centred_text(img, f"AISLE {aisle + 1}", 92, 2.3, 6)
    lo = aisle * 100
    _centred_text(img, f"{lo:03d} - {lo + 99:03d}", 160, 1.3, 3)
    return img


def endcap_texture(rng: np.random.Generator, row: int, end: str) -> np.ndarray:
    """The label on a shelf row's end: row number, subject and a call-number range."""
    subjects = ["HISTORY", "PHYSICS", "ART", "POETRY", "LAW", "MEDICINE", "TRAVEL", "MUSIC", "BIOLOGY",
                "ECONOMICS", "CHEMISTRY", "NOVELS", "MATHS", "GEOGRAPHY", "PHILOSOPHY", "COMPUTING"]
    img = np.zeros((300, 400, 3), np.uint8)
    img[:] = (215, 210, 196)
    band = tuple(int(c) for c in rng.integers(30, 160, 3))
    img[:80] = band
    _centred_text(img, f"{row + 1}{'A' if end == 'south' else 'B'}", 62, 1.8, 5, (250, 250, 250))
    _centred_text(img, str(rng.choice(subjects)), 160, 1.1, 3, (30, 30, 30))
    lo = int(rng.integers(0, 900))
    _centred_text(img, f"{lo} - {lo + int(rng.integers(10, 99))}", 240, 1.2, 3, (30, 30, 30))
    return img


def poster_texture(rng: np.random.Generator) -> np.ndarray:
    """A poster: bold shapes in a seeded palette and a title."""
    titles = ["READ!", "QUIET", "SCIENCE", "OPEN DAY", "POETRY", "CHESS", "JAZZ", "WIFI", "EXAMS", "BOOK FAIR",
              "MARS", "OCEANS", "HISTORY", "ART"]
    h, w = 560, 400
    img = np.zeros((h, w, 3), np.uint8)
    bg = rng.integers(20, 235, 3)
    img[:] = bg
    for _ in range(int(rng.integers(3, 7))):
        colour = tuple(int(c) for c in rng.integers(0, 255, 3))
        shape = rng.integers(3)
        cx, cy = int(rng.integers(0, w)), int(rng.integers(h // 5, h))
        if shape == 0:
            cv2.circle(img, (cx, cy), int(rng.integers(30, 160)), colour, -1, cv2.LINE_AA)
        elif shape == 1:
            cv2.rectangle(img, (cx, cy), (cx + int(rng.integers(40, 250)), cy + int(rng.integers(40, 250))), colour, -1)
        else:
            pts = rng.integers(0, [w, h], size=(3, 2)).astype(np.int32)
            cv2.fillPoly(img, [pts], colour, cv2.LINE_AA)
    img[:110] = np.clip(bg.astype(int) // 3, 0, 255)
    _centred_text(img, str(rng.choice(titles)), 80, 1.9, 5, (250, 250, 240))
    cv2.rectangle(img, (0, 0), (w - 1, h - 1), (250, 250, 250), 10)
    return img


def window_texture(rng: np.random.Generator) -> np.ndarray:
    """A window: sky, a seeded skyline of trees and buildings, white frame and mullions."""
    h, w = 480, 330
    t = np.linspace(0.0, 1.0, h)[:, None]
    top, bottom = np.array((90, 150, 230), np.float32), np.array((200, 225, 245), np.float32)
    img = np.repeat((top * (1 - t) + bottom * t)[:, None, :], w, axis=1).reshape(h, w, 3)
    horizon = int(h * rng.uniform(0.55, 0.75))
    x = 0
    while x < w:
        bw = int(rng.integers(25, 90))
        if rng.random() < 0.5:  # a building
            bh = int(rng.integers(40, 220))
            shade = rng.uniform(0.4, 0.8)
            img[horizon - bh:, x:x + bw] = np.array((185, 175, 165)) * shade
            for wy in range(horizon - bh + 10, horizon - 10, 22):
                img[wy:wy + 9, x + 5:x + bw - 5:12] = (60, 70, 90)
        else:  # a tree
            r = bw // 2
            cv2.circle(img, (x + r, horizon - r), r, tuple(float(c) for c in np.array((50, 110, 55)) *
                                                             rng.uniform(0.7, 1.2)), -1, cv2.LINE_AA)
        x += bw
    img[horizon:] = (95, 120, 80)
    frame = (235, 235, 230)
    img[:14], img[-14:], img[:, :14], img[:, -14:] = frame, frame, frame, frame
    img[:, w // 2 - 5:w // 2 + 5] = frame
    img[h // 2 - 5:h // 2 + 5] = frame
    return _u8(img)


def clock_texture() -> np.ndarray:
    img = np.zeros((300, 300, 3), np.uint8)
    img[:] = (200, 200, 200)
    cv2.circle(img, (150, 150), 140, (245, 245, 240), -1, cv2.LINE_AA)
    cv2.circle(img, (150, 150), 140, (30, 30, 30), 10, cv2.LINE_AA)
    for k in range(12):
        a = k * np.pi / 6
        p0 = (int(150 + 110 * np.sin(a)), int(150 - 110 * np.cos(a)))
        p1 = (int(150 + 128 * np.sin(a)), int(150 - 128 * np.cos(a)))
        cv2.line(img, p0, p1, (30, 30, 30), 6, cv2.LINE_AA)
    cv2.line(img, (150, 150), (150, 60), (20, 20, 20), 9, cv2.LINE_AA)
    cv2.line(img, (150, 150), (215, 185), (20, 20, 20), 7, cv2.LINE_AA)
    return img


def floor_texture(rng: np.random.Generator) -> np.ndarray:
    """Carpet tiles, four 50 cm tiles per texture repeat (1 m), alternating pile direction."""
    n = 256
    img = np.empty((n, n, 3), np.float32)
    base = np.array((95, 85, 80), np.float32)
    for i in range(2):
        for j in range(2):
            shade = 1.0 + (0.06 if (i + j) % 2 else -0.06)
            img[i * 128:(i + 1) * 128, j * 128:(j + 1) * 128] = base * shade
    stripes = (np.arange(n // 2) % 4 < 2).astype(np.float32) * 5
    img[:128, :128] += stripes[None, :, None]
    img[128:, 128:] += stripes[None, :, None]
    img[:128, 128:] += stripes[:, None, None]
    img[128:, :128] += stripes[:, None, None]
    img += rng.normal(0.0, 8.0, (n, n, 1)).astype(np.float32)
    img[::128] *= 0.75
    img[:, ::128] *= 0.75
    return _u8(img)


def ceiling_texture(rng: np.random.Generator) -> np.ndarray:
    """Acoustic ceiling tiles, a 60 cm grid (the texture repeats every 1.2 m)."""
    n = 256
    img = np.full((n, n, 3), 222.0, np.float32)
    img += rng.normal(0.0, 6.0, (n, n, 1)).astype(np.float32)
    img[rng.random((n, n)) < 0.02] -= 40
    grid = (200, 200, 205)
    for k in (0, 128):
        img[k:k + 3] = grid
        img[:, k:k + 3] = grid
    return _u8(img)


def wall_texture(rng: np.random.Generator) -> np.ndarray:
    """Painted wall with a skirting board at the bottom (the texture spans floor to ceiling)."""
    h, w = 512, 128
    img = np.empty((h, w, 3), np.float32)
    img[:] = (188, 182, 166)
    img += rng.normal(0.0, 3.0, (h, w, 1)).astype(np.float32)
    img[-18:] = (90, 70, 55)
    img[-19] = (60, 50, 40)
    img[:6] = (225, 225, 220)  # the cornice
    return _u8(img)


def cart_texture(rng: np.random.Generator) -> np.ndarray:
    """A book trolley's side: two low levels of books in a grey metal frame."""
    img = bay_texture(rng, 2, 256, 256, low=True)
    img[:, :10] = img[:, -10:] = (110, 110, 118)
    img[:10] = img[-10:] = (110, 110, 118)
    return img


def board_texture(rng: np.random.Generator) -> np.ndarray:
    """A cork notice board with pinned sheets, cards and a header strip."""
    h, w = 320, 480
    img = np.empty((h, w, 3), np.float32)
    img[:] = (165, 120, 75)
    img += rng.normal(0.0, 10.0, (h, w, 1)).astype(np.float32)
    img = _u8(img)
    for _ in range(int(rng.integers(6, 12))):
        pw, ph = int(rng.integers(50, 120)), int(rng.integers(40, 140))
        x, y = int(rng.integers(15, w - pw - 15)), int(rng.integers(15, h - ph - 15))
        paper = tuple(int(c) for c in (rng.choice([245, 250, 235]), rng.integers(200, 256), rng.integers(160, 256)))
        cv2.rectangle(img, (x, y), (x + pw, y + ph), paper, -1)
        for ly in range(y + 10, y + ph - 6, 9):
            cv2.line(img, (x + 6, ly), (x + 6 + int(rng.integers(pw // 3, pw - 10)), ly), (60, 60, 70), 2)
        cv2.circle(img, (x + pw // 2, y + 5), 4, tuple(int(c) for c in rng.integers(0, 255, 3)), -1)
    cv2.rectangle(img, (0, 0), (w - 1, h - 1), (110, 75, 45), 14)
    return img


def door_texture() -> np.ndarray:
    """A wooden door in a grey frame, with a wired-glass pane and a push bar."""
    h, w = 420, 200
    img = np.empty((h, w, 3), np.float32)
    img[:] = (125, 85, 50)
    img += (np.sin(np.arange(w) / 3.0) * 4)[None, :, None]  # grain
    img[:, :10] = img[:, -10:] = (120, 120, 125)
    img[:10] = (120, 120, 125)
    img[50:170, 60:140] = (170, 195, 210)
    img[50:170:12, 60:140] = (140, 160, 175)
    img[50:170, 60:140:12] = (140, 160, 175)
    img[225:237, 25:175] = (200, 200, 205)
    img[237:240, 25:175] = (90, 90, 95)
    return _u8(img)


def exit_texture() -> np.ndarray:
    img = np.zeros((100, 250, 3), np.uint8)
    img[:] = (20, 150, 60)
    _centred_text(img, "EXIT", 72, 2.0, 5, (250, 250, 250))
    return img


def lowshelf_texture(rng: np.random.Generator) -> np.ndarray:
    """The front of a low bookcase against a wall: three levels of books."""
    return bay_texture(rng, 3, 256, 256)


def texture_set(layout: Layout, rng: np.random.Generator) -> dict[str, np.ndarray]:
    """Every texture the layout names, by name, drawn from ``rng`` in a fixed order."""
    p = layout.params
    out: dict[str, np.ndarray] = {}
    out["floor"] = floor_texture(rng)
    out["ceiling"] = ceiling_texture(rng)
    out["wall"] = wall_texture(rng)
    for k in range(p.pool_size):
        out[f"pool-{k}"] = bay_texture(rng, p.shelf_levels)
    for name in sorted({b.texture for b in layout.bays if b.texture.startswith("bay-")}, key=_natural):
        out[name] = bay_texture(rng, p.shelf_levels)
    out["cart"] = cart_texture(rng)
    for k in range(LOWSHELF_TEXTURES):
        out[f"low-{k}"] = lowshelf_texture(rng)
    for mark in sorted(layout.landmarks, key=lambda m: _natural(m.texture)):
        if mark.texture in out:
            continue
        kind = mark.texture.split("-")[0]
        if kind == "sign":
            out[mark.texture] = sign_texture(int(mark.texture.split("-")[1]), p.bays_per_row)
        elif kind == "endcap":
            _, row, end = mark.texture.split("-")
            out[mark.texture] = endcap_texture(rng, int(row), end)
        elif kind == "poster":
            out[mark.texture] = poster_texture(rng)
        elif kind == "window":
            out[mark.texture] = window_texture(rng)
        elif kind == "board":
            out[mark.texture] = board_texture(rng)
        elif kind == "door":
            out[mark.texture] = door_texture()
        elif kind == "exit":
            out[mark.texture] = exit_texture()
        elif kind == "clock":
            out[mark.texture] = clock_texture()
        else:
            raise ValueError(f"no texture recipe for {mark.texture!r}")
    return out


def texture_layers(textures: dict[str, np.ndarray]) -> tuple[np.ndarray, dict[str, int], np.ndarray]:
    """Stack the textures into one (layers, H, W, 3) array at :data:`LAYER_SIZE`, map each
    name to its layer index, and say which layers that stretch squeezes by
    :data:`STRETCHED` or more along one axis (their panels need anisotropic filtering to stay sharp)."""
    w, h = LAYER_SIZE
    names = list(textures)
    stack = np.empty((len(names), h, w, 3), np.uint8)
    stretched = np.zeros(len(names), bool)
    for i, name in enumerate(names):
        img = textures[name]
        stack[i] = img if img.shape[:2] == (h, w) else cv2.resize(img, (w, h), interpolation=cv2.INTER_AREA)
        squeeze = (img.shape[1] / w) / (img.shape[0] / h)
        stretched[i] = max(squeeze, 1 / squeeze) >= STRETCHED
    return stack, {name: i for i, name in enumerate(names)}, stretched


def _centred_text(img, text, baseline, scale, thickness, colour=(245, 245, 245)):
    font = cv2.FONT_HERSHEY_DUPLEX
    (tw, _), _ = cv2.getTextSize(text, font, scale, thickness)
    cv2.putText(img, text, ((img.shape[1] - tw) // 2, baseline), font, scale, colour, thickness, cv2.LINE_AA)


def _natural(name: str):
    head, _, tail = name.rpartition("-")
    return (head, int(tail)) if tail.isdigit() else (name, -1)


def _u8(img: np.ndarray) -> np.ndarray:
    return np.clip(img + 0.5, 0, 255).astype(np.uint8)
