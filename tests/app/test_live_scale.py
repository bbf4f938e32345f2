"""The moving picture's resolution follows the frame rate; a still one is whole."""
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from visilab.app.live_scale import LEVELS, TARGET_FRAME_S, LiveScale, scaled


def run(scale: LiveScale, frame_s: float, frames: int, moving: bool = True, start: float = 0.0) -> tuple[float, float]:
    """``frames`` frames ``frame_s`` apart; returns the last scale and the clock."""
    now, result = start, None
    for _ in range(frames):
        result = scale.tick(moving, now)
        now += frame_s
    return result, now


def test_slow_frames_lower_the_scale_step_by_step_down_to_the_floor():
    scale = LiveScale()
    assert scale.tick(True, 0.0) == 1.0
    result, _ = run(scale, 2 * TARGET_FRAME_S, 7, start=0.1)
    assert result == LEVELS[1]  # one step after five slow frames, not at once
    result, _ = run(scale, 2 * TARGET_FRAME_S, 100, start=1.0)
    assert result == LEVELS[-1] == min(LEVELS)


def test_fast_frames_raise_it_back_and_frames_near_the_target_keep_it():
    scale = LiveScale()
    _, now = run(scale, 2 * TARGET_FRAME_S, 40)
    low = scale.scale
    _, now = run(scale, TARGET_FRAME_S, 40, start=now)  # at the target: inside the band, no change
    assert scale.scale == low
    result, _ = run(scale, 0.3 * TARGET_FRAME_S, 60, start=now)
    assert result == 1.0


def test_a_still_picture_is_whole_and_its_slow_frames_do_not_count():
    scale = LiveScale()
    result, now = run(scale, 3 * TARGET_FRAME_S, 50, moving=False)
    assert result == 1.0 and scale.scale == 1.0
    _, now = run(scale, 2 * TARGET_FRAME_S, 20, start=now)
    assert scale.scale < 1.0
    assert scale.tick(False, now) == 1.0  # paused again: whole, though the moving scale is kept
    assert scale.scale < 1.0


def test_a_fixed_scale_is_kept_and_a_bad_one_refused():
    scale = LiveScale(fixed=0.5)
    result, _ = run(scale, 0.001, 30)
    assert result == 0.5
    assert LiveScale(fixed=0.5).tick(False, 0.0) == 0.5  # asked for: also when still
    for bad in (0.0, 1.5, -1.0):
        with pytest.raises(ValueError, match="render scale"):
            LiveScale(fixed=bad)


def test_scaled_sizes_are_multiples_of_four():
    assert scaled((1464, 732), 0.5) == (732, 368)
    assert scaled((604, 416), 0.64) == (388, 268)
    assert all(v % 4 == 0 for level in LEVELS for v in scaled((603, 415), level))
    assert scaled((40, 30), 0.1) == (16, 16)


def test_save_picture_at_a_live_scale_saves_the_next_frame_whole(display, tmp_path):
    script = Path(__file__).with_name("live_save.py")
    result = subprocess.run([sys.executable, str(script)], capture_output=True, text=True, cwd=tmp_path, timeout=300,
                            env=dict(os.environ, DISPLAY=display))
    assert result.returncode == 0, result.stderr[-2000:]
    report = json.loads(result.stdout.strip().splitlines()[-1])
    assert report["drawn"] == list(scaled(tuple(report["shown"]), 0.5))  # it was drawn at half
    assert not report["written_at_once"]  # GL work waits for the GUI's thread: the next frame
    assert report["saved"] == report["shown"]  # and that frame is drawn whole
    assert report["after"] == report["drawn"]  # then the live scale goes on
