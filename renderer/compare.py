"""One frame by two techniques side by side, and where their shadows disagree.

``compare`` puts shadow volumes beside the shadow map (the GUI's comparison and
``visilab render --compare``); ``split`` any two techniques (``visilab render --split
zpass,zfail``). Both are drawn by :func:`compose_comparison`.
"""
from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from .annotate import compose, draw_info
from .options import VOLUME_TECHNIQUES, RenderOptions, Technique
from .shadow_renderer import Frame, ShadowRenderer

DISAGREE_RGB = (255, 0, 255)


@dataclass
class Comparison:
    """One frame by two techniques, and the pixels where their shadows disagree."""

    left: Frame
    right: Frame
    disagree: np.ndarray  # (H, W) bool: geometry pixels where the two shadow masks differ

    @property
    def volumes(self) -> Frame:
        """:func:`compare`'s shadow-volume frame (the left one)."""
        return self.left

    @property
    def shadow_map(self) -> Frame:
        """:func:`compare`'s shadow-map frame (the right one)."""
        return self.right

    @property
    def disagreement(self) -> float:
        """Share of the geometry pixels where the two techniques disagree."""
        geometry = self.left.depth < 1.0
        return float(self.disagree[geometry].mean()) if geometry.any() else 0.0


def split(renderer: ShadowRenderer, state, camera, options: RenderOptions, techniques: tuple[str, str]) -> Comparison:
    """Render ``state`` by both ``techniques`` (the rest of ``options`` alike) and mark where
    their shadow masks differ."""
    left, right = (renderer.render(state, camera, replace(options, technique=t)) for t in techniques)
    return Comparison(left, right, (left.shadow != right.shadow) & (left.depth < 1.0))


def compare(renderer: ShadowRenderer, state, camera, options: RenderOptions = RenderOptions()) -> Comparison:
    """Shadow volumes (``options.technique`` if it is a volume technique, else z-fail) beside
    the shadow map (``options``' map settings)."""
    technique = options.technique if options.technique in VOLUME_TECHNIQUES else Technique.ZFAIL
    return split(renderer, state, camera, options, (technique, Technique.SHADOWMAP))


def mark(image: np.ndarray, mask: np.ndarray, opacity: float = 0.85) -> np.ndarray:
    out = image.copy()
    out[mask] = (opacity * np.array(DISAGREE_RGB) + (1 - opacity) * out[mask]).astype(np.uint8)
    return out


def technique_label(technique: str) -> str:
    if technique == Technique.SHADOWMAP:
        return "shadow map"
    if technique == Technique.NONE:
        return "no shadows"
    return f"shadow volumes ({technique})"


def compose_comparison(comparison: Comparison, overlays=frozenset(), info: bool = True,
                       difference: bool = True) -> np.ndarray:
    """Side by side, left | right, (H, 2W + 2, 3) uint8, disagreements in magenta.

    With ``info`` each half carries its frame's info text and a strip below both names
    them and says how much they disagree ((H + strip) rows)."""
    left = compose(comparison.left, overlays, info=info)
    right = compose(comparison.right, overlays, info=info)
    if difference:
        left, right = mark(left, comparison.disagree), mark(right, comparison.disagree)
    divider = np.full((left.shape[0], 2, 3), 255, np.uint8)
    image = np.hstack([left, divider, right])
    if info:
        strip = np.full((max(18, image.shape[0] // 16), image.shape[1], 3), 40, np.uint8)
        note = (f"left: {technique_label(comparison.left.technique)}, right: {technique_label(comparison.right.technique)}"
                + (f"; magenta: they disagree on {comparison.disagreement:.2%} of the geometry pixels" if difference else ""))
        image = np.vstack([image, draw_info(strip, [note])])
    return image
