"""What is drawn on the read-back image: the stencil heat map, its legend, the info text.

These run on the CPU after the frame (the stencil is read back anyway), with OpenCV's
drawing functions; they never change the GL buffers the frame was judged by.
"""
from __future__ import annotations

import functools

import cv2
import numpy as np

from . import cube_faces

# Stencil counts wrap: 255 is -1, 254 is -2 (z-pass with the eye inside a volume).
HEAT_LEVELS = ((-2, "<=-2"), (-1, "-1"), (1, "1"), (2, "2"), (3, "3"), (4, "4+"))
_HEAT_RGB = {-2: (120, 0, 160), -1: (200, 60, 255), 1: (40, 120, 255), 2: (40, 220, 120),
             3: (255, 210, 40), 4: (255, 60, 40)}


def signed_counts(stencil: np.ndarray) -> np.ndarray:
    """Stencil bytes as the signed counts they stand for (INCR_WRAP/DECR_WRAP arithmetic)."""
    return stencil.astype(np.int16) - 256 * (stencil >= 128)


@functools.cache
def _heat_table() -> np.ndarray:
    """(256, 3) uint8: the colour of each stencil byte; byte 0 (count 0) is black."""
    table = np.zeros((256, 3), np.uint8)
    for byte in range(1, 256):
        count = byte - 256 if byte >= 128 else byte
        table[byte] = _HEAT_RGB[max(-2, min(4, count))]
    return table


def heat_colors(stencil: np.ndarray) -> np.ndarray:
    """(H, W, 3) uint8 colour per stencil count; count 0 is black."""
    # A per-channel table lookup in OpenCV: 10x faster than numpy's table[stencil].
    return cv2.LUT(cv2.cvtColor(stencil, cv2.COLOR_GRAY2RGB), _heat_table()[None])


def overlay_stencil(color: np.ndarray, stencil: np.ndarray, opacity: float = 0.6) -> np.ndarray:
    """Blend the heat map over ``color`` where the count is not 0, and add a legend."""
    # Blend the whole picture and keep the blend where counted: whole-image OpenCV
    # arithmetic is 7x faster than numpy's masked indexing (2 ms against 15 ms at 604x416).
    blended = cv2.addWeighted(heat_colors(stencil), opacity, color, 1 - opacity, 0.0)
    out = color.copy()
    np.copyto(out, blended, where=(stencil != 0)[..., None])
    _draw_legend(out)
    return out


def stencil_image(stencil: np.ndarray) -> np.ndarray:
    """The stencil alone as the heat map (count 0 black) with its legend, (H, W, 3) uint8."""
    out = heat_colors(stencil)
    _draw_legend(out)
    return out


def depth_image(depth: np.ndarray) -> np.ndarray:
    """Window depth as grey, (H, W, 3) uint8: near white, far dark, stretched over what
    was drawn (depth < 1); nothing drawn (the cleared 1.0) is black."""
    drawn = depth < 1.0
    grey = np.zeros(depth.shape)
    if drawn.any():
        low, high = float(depth[drawn].min()), float(depth[drawn].max())
        grey[drawn] = 255 - 195 * (depth[drawn] - low) / max(high - low, 1e-9)
    return np.repeat(grey.astype(np.uint8)[..., None], 3, axis=2)


def _draw_legend(image: np.ndarray) -> None:
    height, width = image.shape[:2]
    scale = max(0.28, min(width, height) / 1400)
    box = max(6, round(height / 32))
    title_width = cv2.getTextSize("stencil count", cv2.FONT_HERSHEY_SIMPLEX, scale, 1)[0][0]
    x0 = width - max(4 * box, title_width) - 10
    y = height - 8 - (len(HEAT_LEVELS) + 1) * (box + 4)
    _shade(image, (x0 - 6, y - 4), (width - 2, height - 2))
    _text(image, "stencil count", (x0, y + box - 4), scale)
    for count, label in HEAT_LEVELS:
        y += box + 4
        cv2.rectangle(image, (x0, y), (x0 + box, y + box), _HEAT_RGB[count], -1)
        _text(image, label, (x0 + box + 6, y + box - 3), scale)


def line_height(scale: float) -> int:
    return round(24 * scale / 0.5)


def draw_info(image: np.ndarray, lines: list[str], scale: float | None = None) -> np.ndarray:
    """Small text in the top-left corner on a dark panel, one entry per line."""
    out = image.copy()
    scale = scale or max(0.28, min(out.shape[:2]) / 1400)
    step = line_height(scale)
    width = max(cv2.getTextSize(line, cv2.FONT_HERSHEY_SIMPLEX, scale, 1)[0][0] for line in lines)
    _shade(out, (4, 4), (16 + width, 10 + step * len(lines)))
    for row, line in enumerate(lines):
        _text(out, line, (10, 4 + step * (row + 1) - 4), scale)
    return out


def _shade(image: np.ndarray, corner: tuple[int, int], far_corner: tuple[int, int]) -> None:
    """Darken a rectangle so white text reads on bright walls and dark shadows alike."""
    (x0, y0), (x1, y1) = corner, far_corner
    region = image[y0:y1, x0:x1]
    region[:] = (region * 0.35).astype(np.uint8)


def _text(image: np.ndarray, text: str, origin: tuple[int, int], scale: float) -> None:
    cv2.putText(image, text, origin, cv2.FONT_HERSHEY_SIMPLEX, scale, (255, 255, 255), 1, cv2.LINE_AA)


def shadow_map_image(cross: np.ndarray) -> np.ndarray:
    """The unfolded cube of distances as grey levels, near white, far dark; (H, W, 3) uint8.

    Distances are shown on a log scale so the tori and the walls both read, stretched
    over the texels that saw something (those that saw nothing are black, so the
    casters' own depths show); faces outside the cross are a dark blue.
    """
    valid = np.isfinite(cross)
    seen = valid & (cross < cube_faces.NOTHING)
    logs = np.log(np.clip(np.where(seen, cross, 1.0), 0.05, None))
    low, high = (np.percentile(logs[seen], [1, 99]) if seen.any() else (0.0, 1.0))
    grey = 1 - np.clip((logs - low) / max(high - low, 1e-6), 0, 1)
    image = np.repeat((60 + 195 * grey)[..., None], 3, axis=2).astype(np.uint8)
    image[valid & ~seen] = 0
    image[~valid] = (20, 24, 48)
    return image


def draw_scissors(image: np.ndarray, rects, color=(255, 255, 255)) -> np.ndarray:
    """Each volume's scissor rectangle (x, y, width, height from the bottom left) outlined, dashed."""
    out = image.copy()
    height = out.shape[0]
    for x, y, w, h in rects:
        top, bottom = height - (y + h), height - 1 - y
        for start in range(x, x + w, 12):  # dashes: the rectangles cross the picture's own edges
            out[[max(top, 0), bottom], start:min(start + 6, x + w)] = color
        for start in range(max(top, 0), bottom + 1, 12):
            out[start:min(start + 6, bottom + 1), [x, max(x, x + w - 1)]] = color
    return out


def inset_shadow_map(image: np.ndarray, cross: np.ndarray, share: float = 0.34) -> np.ndarray:
    """Put the unfolded shadow map in the bottom-left corner, ``share`` of the width."""
    out = image.copy()
    height, width = out.shape[:2]
    inset_width = max(8, int(width * share))
    inset_height = max(6, inset_width * cross.shape[0] // cross.shape[1])
    if inset_height > height - 8:
        inset_height = height - 8
        inset_width = inset_height * cross.shape[1] // cross.shape[0]
    # Shrunk first (nearest: a distance is never averaged with a NaN or across a silhouette),
    # then coloured: the grey mapping of the full cross took 50-100 ms a frame in the GUI.
    small = cv2.resize(cross, (inset_width, inset_height), interpolation=cv2.INTER_NEAREST)
    picture = shadow_map_image(small)
    y0 = height - inset_height - 4
    out[y0:y0 + inset_height, 4:4 + inset_width] = picture
    cv2.rectangle(out, (3, y0 - 1), (4 + inset_width, y0 + inset_height), (255, 255, 255), 1)
    scale = max(0.28, min(width, height) / 1400)
    _text(out, "shadow map (unfolded cube)", (8, y0 + int(14 * scale / 0.4)), scale)
    return out


def info_lines(frame) -> list[str]:
    """The info text of a frame: technique and its settings, the work, the mesh's health."""
    stats = frame.stats
    technique = frame.technique
    options = frame.options
    if technique == "auto":
        zfail = sum(m == "zfail" for m in stats.methods.values())
        technique = f"auto ({len(stats.methods) - zfail} z-pass, {zfail} z-fail)"
    if frame.technique == "shadowmap":
        lines = [f"technique: shadow map   {options.shadowmap_size}/face   bias {options.bias:g} m   "
                 f"slope {options.slope_bias:g}   PCF {options.pcf}x{options.pcf}",
                 f"triangles: {stats.triangles}",
                 f"frame: {stats.frame_ms:.1f} ms"]
    else:
        builder = f"   volumes: {options.volumes}" if options is not None and frame.technique != "none" else ""
        lines = [f"technique: {technique}   caps: {'on' if frame.caps else 'off'}{builder}",
                 f"triangles: {stats.triangles}   silhouette edges: {stats.silhouette_edges}",
                 f"frame: {stats.frame_ms:.1f} ms   volumes built in {stats.build_ms:.1f} ms"]
    health = getattr(frame, "mesh_health", None)
    if health:
        lines.append(health)
    return lines


def compose(frame, overlays, info: bool = True) -> np.ndarray:
    """The picture the user sees: the frame, the stencil heat map and shadow map if asked, the info text."""
    image = frame.color
    if "stencil" in overlays and frame.stencil is not None:
        image = overlay_stencil(image, frame.stencil)
    if "shadowmap" in overlays and getattr(frame, "shadow_map", None) is not None:
        image = inset_shadow_map(image, frame.shadow_map)
    if "scissor" in overlays and getattr(frame, "scissors", None):
        image = draw_scissors(image, frame.scissors)
    if info:
        image = draw_info(image, info_lines(frame))
    return image
