"""The real GUI under Xvfb: what the window shows is what the lab renders."""
import json

import numpy as np
from render_helpers import assert_image_close

from visilab.app.render_lab import RenderLab
from visilab.renderer.camera import Camera
from visilab.renderer.files import read_png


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
    outside = picture[:, x + width + 10:]
    assert outside.std() > 10


def test_gui_without_a_display_is_one_clear_line(tmp_path):
    import os
    import subprocess
    import sys

    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    result = subprocess.run([sys.executable, "-m", "visilab", "gui", "--screenshot", str(tmp_path / "x.png")],
                            capture_output=True, text=True, env=env, timeout=60)
    assert result.returncode == 2
    assert result.stderr.strip() == "visilab gui: error: no display: run on a desktop, or headless under Xvfb (xvfb-run -a visilab ...)"
