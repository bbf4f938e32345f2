"""The real GUI under Xvfb: what the window shows is what the lab renders."""
import json

import cv2
import numpy as np
from render_helpers import assert_image_close

from visilab.app.render_lab import RenderLab
from visilab.files import read_png
from visilab.renderer.camera import Camera


def offscreen_twin(state: dict, ctx) -> np.ndarray:
    """Render, with the headless context, the lab state the GUI reported."""
    x, y, width, height = state["rect"]
    lab = RenderLab(size=(width, height), technique=state["technique"], caps=state["caps"],
                    overlays=set(state["overlays"]), precision=state["precision"], time=state["time"],
                    light=np.array(state["light"]))
    lab.orbit = None
    lab.preset = None
    lab.camera = lambda: Camera(eye=tuple(state["eye"]), target=tuple(state["target"]))
    image = lab.render(ctx)
    lab.release()
    return image


def test_render_lab_screenshot_shows_the_offscreen_frame(tmp_path, run_visilab, gl_context):
    shot = tmp_path / "gui.png"
    result = run_visilab("gui", "--lab", "render", "--size", "1024x720", "--frames", "8", "--screenshot", str(shot))
    assert result.returncode == 0, result.stderr
    picture = read_png(shot)
    assert picture.shape == (720, 1024, 3)
    state = json.loads(shot.with_suffix(".json").read_text())["labs"]["render"]
    x, y, width, height = state["rect"]
    assert 0 <= x and x + width <= 1024 and 0 <= y and y + height <= 720
    assert_image_close(picture[y:y + height, x:x + width], offscreen_twin(state, gl_context), "GUI frame")
    # Not a blank or corrupt window: the controls around the picture are drawn too.
    outside = np.ones(picture.shape[:2], bool)
    outside[y:y + height, x:x + width] = False
    assert picture[outside].std() > 10


def test_a_live_scale_draws_fewer_pixels_shown_at_the_same_size(tmp_path, run_visilab, gl_context):
    shot = tmp_path / "gui.png"
    result = run_visilab("gui", "--lab", "render", "--size", "1024x720", "--frames", "8", "--screenshot", str(shot),
                         "--render-scale", "0.5")
    assert result.returncode == 0, result.stderr
    state = json.loads(shot.with_suffix(".json").read_text())["labs"]["render"]
    x, y, width, height = state["rect"]
    assert state["rendered"] == [width // 2 // 4 * 4, round(height / 2 / 4) * 4]  # half, in multiples of 4
    half = offscreen_twin(state | {"rect": [x, y, *state["rendered"]]}, gl_context)
    shown = read_png(shot)[y:y + height, x:x + width]
    # Dear PyGui scales the half-size picture up; scaled back down it is that picture.
    down = cv2.resize(shown, tuple(state["rendered"]), interpolation=cv2.INTER_AREA)
    assert_image_close(down, half, "half-size GUI frame", max_mean=3.0, max_changed=0.02)


def test_gui_without_a_display_is_one_clear_line(tmp_path):
    import os
    import subprocess
    import sys

    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    result = subprocess.run([sys.executable, "-m", "visilab", "gui", "--screenshot", str(tmp_path / "x.png")],
                            capture_output=True, text=True, env=env, timeout=60)
    assert result.returncode == 2
    assert result.stderr.strip() == "visilab gui: error: no display: run on a desktop, or headless under Xvfb (xvfb-run -a visilab ...)"


def test_frames_without_a_screenshot_runs_that_many_frames_and_exits(run_visilab):
    result = run_visilab("gui", "--lab", "render", "--size", "640x480", "--frames", "5", timeout=120)
    assert result.returncode == 0, result.stderr


def test_a_jpeg_screenshot_is_a_jpeg_and_another_format_is_one_clear_line(tmp_path, run_visilab):
    shot = tmp_path / "gui.jpg"
    result = run_visilab("gui", "--lab", "render", "--size", "640x480", "--frames", "3", "--screenshot", str(shot))
    assert result.returncode == 0, result.stderr
    assert shot.read_bytes()[:3] == b"\xff\xd8\xff"  # the JPEG signature
    assert read_png(shot).shape == (480, 640, 3)
    result = run_visilab("gui", "--lab", "render", "--frames", "3", "--screenshot", str(tmp_path / "gui.gif"))
    assert result.returncode == 2
    assert result.stderr.strip() == f"visilab gui: error: {tmp_path / 'gui.gif'}: a screenshot is PNG or JPEG (.png, .jpg, .jpeg)"
    assert not (tmp_path / "gui.gif").exists()


def test_a_display_that_cannot_be_opened_is_one_line_and_exit_2(tmp_path):
    import os
    import subprocess
    import sys

    env = dict(os.environ, DISPLAY=":97")
    result = subprocess.run([sys.executable, "-m", "visilab", "gui", "--frames", "3"], capture_output=True, text=True,
                            env=env, timeout=60)
    assert result.returncode == 2
    assert result.stderr.strip() == ("visilab gui: error: cannot open the display :97: is the X server running? "
                                     "(headless: xvfb-run -a visilab ...)")
