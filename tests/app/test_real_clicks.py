"""The study app driven end to end by real mouse events (xdotool on Xvfb), the way a
teacher clicks it, reading what is where from ``visilab gui --describe``."""
from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import time

import numpy as np
import pytest
from PIL import ImageGrab
from real_app import App, changed, eventually


@pytest.fixture(autouse=True)
def xdotool_installed():
    assert shutil.which("xdotool"), "xdotool is not installed (bash .ci/setup installs it)"


@pytest.fixture
def render_app(display, tmp_path):
    app = App(display, tmp_path, "--lab", "render", "--size", "1280x800")
    yield app
    app.close()


def test_a_teacher_clicks_through_the_rendering_lab(render_app):
    app = render_app
    lab = lambda d: d["labs"]["render"]  # noqa: E731
    picture_rect = app.widget("", "image")["rect"]

    app.click("pause", "button")
    app.wait_for(lambda d: lab(d)["paused"], "pause")
    still = app.picture(picture_rect)
    app.click("step", "button")
    assert app.shows(picture_rect, lambda now: changed(still, now)), "step did not move the scene"

    for technique, name in (("z-pass", "zpass"), ("none", "none"), ("shadow map", "shadowmap"), ("auto", "auto"),
                            ("z-fail", "zfail")):
        before = app.picture(picture_rect)
        app.click(technique, "radio choice")
        app.wait_for(lambda d, n=name: lab(d)["technique"] == n, f"technique {technique}")
        if name == "none":  # the shadows go
            assert app.shows(picture_rect, lambda now, before=before: changed(before, now)), technique

    app.click("caps", "checkbox")
    app.wait_for(lambda d: not lab(d)["caps"], "caps off")
    app.click("caps", "checkbox")
    app.wait_for(lambda d: lab(d)["caps"], "caps on")

    for label, overlay in (("silhouettes", "silhouettes"), ("volumes", "volumes"), ("stencil counts", "stencil")):
        before = app.picture(picture_rect)
        app.click(label, "checkbox")
        app.wait_for(lambda d, o=overlay: o in lab(d)["overlays"], f"{label} on")
        assert app.shows(picture_rect, lambda now, before=before: changed(before, now)), f"{label} on did not show"
        app.click(label, "checkbox")
        app.wait_for(lambda d, o=overlay: o not in lab(d)["overlays"], f"{label} off")
        assert app.shows(picture_rect, lambda now, before=before: not changed(before, now)), f"{label} off left something on the picture"

    app.click("shadow map", "radio choice")
    app.wait_for(lambda d: lab(d)["technique"] == "shadowmap", "shadow map")
    before = app.picture(picture_rect)
    app.click("the shadow map", "checkbox")
    app.wait_for(lambda d: "shadowmap" in lab(d)["overlays"], "the shadow map on")
    assert app.shows(picture_rect, lambda now: changed(before, now))
    app.click("the shadow map", "checkbox")
    app.wait_for(lambda d: "shadowmap" not in lab(d)["overlays"], "the shadow map off")
    app.click("z-fail", "radio choice")

    before = app.picture(picture_rect)
    app.click("eye inside", "button")
    app.wait_for(lambda d: lab(d)["preset"] == "inside", "eye inside")
    assert app.shows(picture_rect, lambda now: changed(before, now))

    before = app.picture(picture_rect)
    app.click("mesh", "combo")
    app.wait_for(lambda d: any(w["label"] == "mesh" and w.get("open") for w in d["widgets"]), "the mesh list open")
    app.click("knot", "combo item")
    app.wait_for(lambda d: lab(d)["mesh"] == "knot", "the knot mesh")
    assert app.shows(picture_rect, lambda now: changed(before, now))
    # The controls stay where they were: the mesh's line does not push them off the window.
    assert app.widget("eye inside", "button")["visible"]


def test_a_teacher_clicks_through_the_localisation_lab(display, tmp_path, gui_library):
    app = App(display, tmp_path, "--lab", "localize", "--size", "1280x800", "--data", str(gui_library))
    try:
        lab = lambda d: d["labs"]["localize"]  # noqa: E731
        app.wait_for(lambda d: lab(d)["ready"] and not lab(d)["busy"], "the data", timeout=600)
        panel = (0, 0, 1280, 800)
        before = app.picture(panel)
        app.click(">", "button")
        app.wait_for(lambda d: lab(d)["query"] == 1, "the next query")
        assert app.shows(panel, lambda now: changed(before, now))
        app.click("FAB-MAP", "radio choice")
        app.wait_for(lambda d: lab(d)["method"] == "fabmap", "FAB-MAP")
        app.click("theta_FABMAP", "slider", at=0.25)
        app.wait_for(lambda d: abs(lab(d)["theta_fabmap"] - 0.25) < 0.05, "theta_FABMAP near 0.25")
        before = app.picture(panel)
        app.click("evaluation", "tab")
        app.wait_for(lambda d: lab(d)["tab"] == "evaluation", "the evaluation tab")
        assert app.shows(panel, lambda now: changed(before, now))
        app.click("step through", "tab")
        app.wait_for(lambda d: lab(d)["tab"] == "step", "the step-through tab")
    finally:
        app.close()


def test_window_keys_turn_the_heat_map_on_and_off_again(display, tmp_path):
    """H twice must give the scene back (the window once kept showing the last heat-map frame)."""
    env = dict(os.environ, DISPLAY=display)
    process = subprocess.Popen([sys.executable, "-m", "visilab", "window", "--size", "640x400"], env=env,
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        def key(name):
            subprocess.run(["xdotool", "mousemove", "320", "240", "key", name], env=env, check=True)

        def grab():
            return np.asarray(ImageGrab.grab(bbox=(0, 100, 640, 400), xdisplay=display)).astype(int)

        def heat_map_share(picture):  # the heat map's saturated blues and greens
            saturation = picture.max(axis=2) - picture.min(axis=2)
            return np.mean(saturation > 90)

        deadline = time.monotonic() + 60
        while time.monotonic() < deadline and grab().std() < 10:  # the first frames
            time.sleep(0.5)
        key("space")  # pause: a still scene
        time.sleep(1.0)
        plain = heat_map_share(grab())
        key("h")
        on = eventually(lambda: heat_map_share(grab()) > plain + 0.05)
        key("h")
        off = eventually(lambda: heat_map_share(grab()) < plain + 0.01)
        assert on and off, (plain, heat_map_share(grab()))
        assert process.poll() is None
    finally:
        process.terminate()
        process.communicate(timeout=30)


def test_a_saved_lesson_reopens_to_the_same_picture(display, tmp_path, run_visilab):
    app = App(display, tmp_path, "--lab", "render", "--size", "1024x700", "--lesson", "zfail-needs-caps")
    try:
        app.wait_for(lambda d: d["labs"]["render"]["technique"] == "zfail" and not d["labs"]["render"]["caps"],
                     "the lesson's state")
        app.click("save lesson", "button")
        deadline = time.monotonic() + 20
        while not list(tmp_path.glob("visilab-lesson-*.json")) and time.monotonic() < deadline:
            time.sleep(0.2)
    finally:
        app.close()
    (saved,) = tmp_path.glob("visilab-lesson-*.json")
    pictures = []
    for lesson in ("zfail-needs-caps", str(saved)):
        shot = tmp_path / f"{len(pictures)}.png"
        result = run_visilab("gui", "--lab", "render", "--size", "1024x700", "--lesson", lesson, "--frames", "3",
                             "--screenshot", str(shot))
        assert result.returncode == 0, result.stderr
        x, y, w, h = json.loads(shot.with_suffix(".json").read_text())["labs"]["render"]["rect"]
        pictures.append(np.asarray(ImageGrab.Image.open(shot))[y:y + h, x:x + w])
    assert np.array_equal(pictures[0], pictures[1])
