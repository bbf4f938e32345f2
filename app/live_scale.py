"""How much of its picture's resolution the rendering lab draws while it moves.

On a machine without a GPU the picture of a projector-sized window costs more than a
frame at 20 frames/s allows: Mesa's software rasteriser fills the shadow volumes, and
Dear PyGui re-uploads every raw texture each frame. While the picture moves, the lab
renders fewer pixels and Dear PyGui scales them up (dynamic resolution, as games do);
a paused picture, a saved one and every ``--screenshot`` run are at full resolution.
"""
from __future__ import annotations

import time
from collections import deque

LEVELS = (1.0, 0.8, 0.64, 0.5)  # a few fixed steps (textures are remade on a change); below half it blurs
TARGET_FRAME_S = 1 / 20
SLOWER, FASTER = 1.05, 0.7  # step down above 105% of the target frame time, up below 70% of it
WINDOW = 5  # frames between decisions; the median of their times decides


class LiveScale:
    """The share of the picture's width and height to render: fixed, or adapted to the frame rate.

    ``fixed`` None adapts; a number in (0, 1] is used as it is.
    """

    def __init__(self, fixed: float | None = None, target_frame_s: float = TARGET_FRAME_S):
        if fixed is not None and not 0 < fixed <= 1:
            raise ValueError(f"a render scale is in (0, 1], not {fixed}")
        self.fixed, self.target_frame_s = fixed, target_frame_s
        self._level = 0
        self._times: deque[float] = deque(maxlen=WINDOW)
        self._last: float | None = None

    @property
    def scale(self) -> float:
        return self.fixed if self.fixed is not None else LEVELS[self._level]

    def tick(self, moving: bool, now: float | None = None) -> float:
        """Call once a frame (``now``: its time in seconds, default the clock's); returns the
        scale to render this frame at (1 when not ``moving``)."""
        now = time.perf_counter() if now is None else now
        if self._last is not None and moving:
            self._times.append(now - self._last)
        self._last = now
        if self.fixed is not None:
            return self.fixed
        if not moving:
            self._times.clear()  # a paused picture's slow frames say nothing of the moving one's
            return 1.0
        if len(self._times) == WINDOW:
            self._decide(sorted(self._times)[WINDOW // 2])
        return self.scale

    def _decide(self, frame_s: float) -> None:
        if frame_s > SLOWER * self.target_frame_s and self._level < len(LEVELS) - 1:
            self._level += 1
        elif frame_s < FASTER * self.target_frame_s and self._level > 0:
            self._level -= 1
        else:
            return
        self._times.clear()  # judge the new scale by its own frames


def scaled(size: tuple[int, int], scale: float) -> tuple[int, int]:
    """``size`` times ``scale`` in multiples of 4 pixels (a comparison splits the width in two), at least 16."""
    return max(16, round(size[0] * scale / 4) * 4), max(16, round(size[1] * scale / 4) * 4)
