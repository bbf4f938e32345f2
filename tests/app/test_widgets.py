"""Every widget of the study app, fired as Dear PyGui fires it, on the real window."""
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

WALK = Path(__file__).with_name("widget_walk.py")


@pytest.fixture(scope="module")
def walk_report(tmp_path_factory, display, gui_library):
    report = tmp_path_factory.mktemp("walk") / "report.json"
    env = dict(os.environ, DISPLAY=display, VISILAB_CACHE_DIR=str(report.parent / "cache"))
    result = subprocess.run([sys.executable, str(WALK), str(gui_library), str(report)], capture_output=True,
                            text=True, env=env, timeout=900, cwd=report.parent)
    assert result.returncode == 0, result.stderr[-3000:]
    return json.loads(report.read_text())


def test_every_widget_does_what_its_label_says_without_an_error(walk_report):
    assert walk_report["problems"] == []


def test_every_kind_of_control_of_both_labs_was_fired(walk_report):
    fired = {entry["control"] for entry in walk_report["fired"]}
    must = {"technique", "caps", "silhouettes", "volumes", "stencil counts", "the shadow map",
            "pause", "step", "mesh", "precision", "eye inside", "method", "theta_FABMAP", "step >", "query",
            "play", "theta_GIST", "retrain", "load folder", "built-in library"}
    assert must <= fired, must - fired
    kinds = {entry["kind"] for entry in walk_report["fired"]}
    assert {"mvCheckbox", "mvRadioButton", "mvCombo", "mvSliderFloat", "mvSliderInt", "mvButton"} <= kinds


def test_an_error_in_a_callback_is_shown_in_the_window_and_the_app_goes_on(walk_report):
    assert walk_report["raising_control_shown"].startswith("error in probe: division by zero")
    assert walk_report["alive_after_error"]
