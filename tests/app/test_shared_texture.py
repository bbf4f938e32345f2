"""The picture reaches Dear PyGui's own GL texture beside other textures of its size, or
falls back to a raw texture, on the real window (tests/app/shared_texture_run.py)."""
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

SCRIPT = Path(__file__).with_name("shared_texture_run.py")


@pytest.fixture(scope="module")
def run(display):
    result = subprocess.run([sys.executable, str(SCRIPT)], capture_output=True, text=True,
                            env=dict(os.environ, DISPLAY=display), timeout=300)
    assert result.returncode == 0, result.stderr[-3000:]
    return json.loads(result.stdout), result.stderr.splitlines()


def test_the_texture_is_found_beside_an_array_and_a_depth_texture_of_its_size(run):
    report, _ = run
    assert report["found"] and report["found_shows"] == [255, 0, 0]  # the red picture, written as bytes
    assert report["error"] == "GL_NO_ERROR"
    assert report["state_kept"]  # the 2D binding and the framebuffer, after every search


def test_a_texture_never_found_falls_back_to_a_raw_one_with_one_line(run):
    report, stderr = run
    assert report["lost_searches"] == 3  # one a frame, SEARCH_FRAMES of them, then no more
    assert report["lost_moved"] and report["lost_shows"] == [0, 255, 0]  # the image shows the raw texture
    assert report["lost_error"] == "GL_NO_ERROR" and report["lost_state_kept"]
    assert len(stderr) == 1 and "shown through a raw texture" in stderr[0], stderr
