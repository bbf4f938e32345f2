"""Shadow volumes and the shadow map on the same frame, and where they disagree.

The GUI and ``visilab render --compare`` both call :func:`compare` then
:func:`compose_comparison`.
"""
from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from visilab.renderer.annotate import compose, draw_info
from visilab.renderer.options import VOLUME_TECHNIQUES, RenderOptions, Technique
from visilab.renderer.shadow_renderer import Frame, ShadowRenderer

DISAGREE_RGB = (255, 0, 255)


@dataclass
class Comparison:
    """One frame by shadow volumes and by the shadow map, and the pixels where they disagree."""

    volumes: Frame
    shadow_map: Frame
    disagree: np.ndarray  # (H, W) bool: geometry pixels where the two shadow masks differ

    @property
    def disagreement(self) -> float:
        """Share of the geometry pixels where the two techniques disagree."""
        geometry = self.volumes.depth < 1.0
        return float(self.disagree[geometry].mean()) if geometry.any() else 0.0


def compare(renderer: ShadowRenderer, state, camera, options: RenderOptions = RenderOptions()) -> Comparison:
    """Render ``state`` twice, by volumes (``options.technique`` if it is one, else z-fail)
    and by the shadow map (``options``' map settings), and mark where their masks differ."""
    technique = options.technique if options.technique in VOLUME_TECHNIQUES else Technique.ZFAIL
    volumes = renderer.render(state, camera, replace(options, technique=technique))
    shadow_map = renderer.render(state, camera, replace(options, technique=Technique.SHADOWMAP))
    disagree = (volumes.shadow != shadow_map.shadow) & (volumes.depth < 1.0)
    return Comparison(volumes, shadow_map, disagree)


def mark(image: np.ndarray, mask: np.ndarray, opacity: float = 0.85) -> np.ndarray:
    out = image.copy()
    out[mask] = (opacity * np.array(DISAGREE_RGB) + (1 - opacity) * out[mask]).astype(np.uint8)
    return out


def compose_comparison(comparison: Comparison, overlays=frozenset(), info: bool = True,
                       difference: bool = True) -> np.ndarray:
    """Side by side, volumes | shadow map, (H, 2W + 2, 3) uint8, disagreements in magenta.

    With ``info`` a strip below both says how much they disagree ((H + strip) rows)."""
    left = compose(comparison.volumes, overlays, info=info)
    right = compose(comparison.shadow_map, overlays, info=info)
    if difference:
        left, right = mark(left, comparison.disagree), mark(right, comparison.disagree)
    divider = np.full((left.shape[0], 2, 3), 255, np.uint8)
    image = np.hstack([left, divider, right])
    if info:
        strip = np.full((max(18, image.shape[0] // 16), image.shape[1], 3), 40, np.uint8)
        note = (f"left: shadow volumes ({comparison.volumes.technique}), right: shadow map"
                + (f"; magenta: they disagree on {comparison.disagreement:.2%} of the geometry pixels" if difference else ""))
        image = np.vstack([image, draw_info(strip, [note])])
    return image
