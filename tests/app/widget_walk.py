"""Fire every interactive widget of the study app through its registered callback, the way
Dear PyGui calls it, and check the lab's state and picture after each.

Run as a program on a display (``test_widgets.py`` does): ``python widget_walk.py DATASET REPORT``.
It builds the real window in this process, so it must not share a process with other GL tests.
"""
from __future__ import annotations

import json
import sys
import time

import dearpygui.dearpygui as dpg
import numpy as np

from visilab.app import gui
from visilab.app.localize_lab import LocalizeLab
from visilab.app.widgets import ERRORS, fire, on

BUILT_IN_SKIPPED = "the built-in library is not rendered in the widget test"


def frames(app, n=3):
    for _ in range(n):
        app.frame()


def wait_ready(app, timeout=600, must_succeed=True):
    """Frames until the localisation lab's work is done; it must have a study unless told otherwise."""
    lab = app.localize_panel.lab
    deadline = time.monotonic() + timeout
    while lab.busy and time.monotonic() < deadline:
        app.frame()
        time.sleep(0.05)
    frames(app)
    if must_succeed:
        assert lab.ready and not lab.busy, f"the localisation lab did not get ready: {lab.error}"


def interactive_items(app):
    """Every item under the panels (and the error line) that has a callback, in layout order."""
    found = []

    def walk(item):
        for slot in range(4):
            for child in dpg.get_item_children(item, slot) or []:
                if dpg.get_item_callback(child) is not None:
                    found.append(child)
                walk(child)
    for area in (app.banner, *app.areas.values()):
        walk(area)
    return found


def values_to_try(item):
    """The app_data a user's clicks would send this widget, ending where it started."""
    kind = dpg.get_item_info(item)["type"].split("::")[-1]
    config, value = dpg.get_item_configuration(item), dpg.get_value(item)
    if kind == "mvCheckbox":
        return [not value, value]
    if kind in ("mvRadioButton", "mvCombo"):
        return [v for v in config["items"] if v != value] + [value]
    if kind in ("mvSliderFloat", "mvSliderInt"):
        return [config["max_value"], config["min_value"], value]
    if kind == "mvButton":
        return [None, None]  # twice: a toggle (pause, play) ends where it started
    if kind == "mvInputText":
        return ["/nonexistent/dataset"]
    if kind == "mvTabBar":  # each tab, ending on the one shown
        tabs = dpg.get_item_children(item, 1)
        return [t for t in tabs if t != value] + [value]
    raise AssertionError(f"no user input known for a {kind} ({config.get('label')})")


def picture(app):
    return None if app.render_panel.picture is None else app.render_panel.picture.copy()


def main(dataset: str, report_path: str) -> int:
    load_study = LocalizeLab._load_study

    def refuse_built_in(lab, folder):
        if folder is None:
            raise RuntimeError(BUILT_IN_SKIPPED)
        return load_study(lab, folder)
    LocalizeLab._load_study = refuse_built_in

    dpg.create_context()
    options = gui.GuiOptions(size=(1280, 800), data=dataset, screenshot="unused.png")
    app = gui.StudyApp(options)
    report = {"fired": [], "problems": []}
    try:
        wait_ready(app)
        render, localize = app.render_panel.lab, app.localize_panel.lab
        render.paused = True  # a still scene: a changed picture is the control's doing
        frames(app)
        for item in interactive_items(app):
            control = getattr(dpg.get_item_callback(item), "control", None)
            if control is None:
                report["problems"].append(f"item {item} ({dpg.get_item_configuration(item).get('label')}): "
                                          "its callback was not made by widgets.on")
                continue
            if control == "language":
                continue  # it rebuilds every widget of the window: test_language.py switches it
            kind = dpg.get_item_info(item)["type"].split("::")[-1]
            for attempt, value in enumerate(values_to_try(item)):
                before = picture(app)
                state_before = (render.technique, render.caps, sorted(render.overlays), render.mesh, render.precision,
                                render.time, render.preset, localize.method, localize.index, localize.theta_fabmap)
                if control == "load folder":
                    dpg.set_value(app.localize_panel.folder, dataset)  # what the user typed first
                fire(item, value)
                frames(app)
                if control in ("retrain", "load folder", "dataset folder", "built-in library"):
                    wait_ready(app, must_succeed=False)
                error = ERRORS.latest()
                expected_error = control in ("built-in library", "dataset folder")
                if error is not None and not expected_error:
                    report["problems"].append(f"{control} = {value!r}: error shown: {error.message}")
                ERRORS.clear()
                check = EXPECTATIONS.get(control)
                if check is not None:
                    problem = check(render, localize, value, state_before)
                    if problem:
                        report["problems"].append(f"{control} = {value!r}: {problem}")
                changes_picture = PICTURE_CONTROLS.get(control)
                once = kind == "mvButton" and attempt > 0  # a preset button changes the view the first time
                if changes_picture and changes_picture(render, value) and before is not None and not once:
                    if np.array_equal(before, picture(app)):
                        report["problems"].append(f"{control} = {value!r}: the picture did not change")
                report["fired"].append({"control": control, "value": value, "kind": kind})
            if control in ("built-in library", "dataset folder"):
                localize.load(dataset)  # back to the test data, as "load folder" would
                wait_ready(app)
        # A raising control shows its error in the window, and the app goes on.
        probe = dpg.add_button(label="probe", parent=app.areas["render"], callback=on("probe", lambda _: 1 / 0))
        fire(probe)
        frames(app)
        shown = dpg.get_value(app.error_text)
        report["raising_control_shown"] = shown
        report["alive_after_error"] = dpg.is_dearpygui_running()
    finally:
        app.close()
        dpg.destroy_context()
    write_report(report_path, report)
    return 0


def write_report(path: str, report: dict) -> None:
    with open(path, "w", encoding="utf-8") as handle:
        json.dump(report, handle, indent=2, default=str, ensure_ascii=False)



def _technique(label):
    return {"z-pass": "zpass", "z-fail": "zfail", "auto": "auto", "none": "none", "shadow map": "shadowmap"}[label]


def _expect(condition, text):
    return None if condition else text


EXPECTATIONS = {
    "technique": lambda r, lz, v, b: _expect(r.technique == _technique(v), f"technique is {r.technique}"),
    "caps": lambda r, lz, v, b: _expect(r.caps == v, f"caps is {r.caps}"),
    "depth clamp": lambda r, lz, v, b: _expect(r.depth_clamp == v, f"depth clamp is {r.depth_clamp}"),
    "scissor the volumes": lambda r, lz, v, b: _expect(r.scissor == v, f"scissor is {r.scissor}"),
    "the room in the map": lambda r, lz, v, b: _expect(r.map_room == v, f"map room is {r.map_room}"),
    "scissors": lambda r, lz, v, b: _expect(("scissor" in r.overlays) == v, f"overlays {r.overlays}"),
    "tab": lambda r, lz, v, b: _expect(lz.tab in ("step", "evaluation"), f"tab {lz.tab}"),
    "evaluation tab": lambda r, lz, v, b: _expect(lz.evaluation_tab in ("table", "reliability"), f"tab {lz.evaluation_tab}"),
    "volumes on the GPU": lambda r, lz, v, b: _expect(r.volumes == ("gpu" if v else "cpu"), f"volumes {r.volumes}"),
    "beside": lambda r, lz, v, b: _expect(r.compare == (None if v == "nothing" else _technique(v)), f"beside {r.compare}"),
    "stop after pass": lambda r, lz, v, b: _expect(r.pass_view == v, f"pass view {r.pass_view}"),
    "pass": lambda r, lz, v, b: _expect(r.pass_index == v - 1 or not r.pass_view, f"pass {r.pass_index}"),
    "buffer": lambda r, lz, v, b: _expect(r.pass_buffer == {"colour": "color"}.get(v, v), f"buffer {r.pass_buffer}"),
    "silhouettes": lambda r, lz, v, b: _expect(("silhouettes" in r.overlays) == v, f"overlays {r.overlays}"),
    "volumes": lambda r, lz, v, b: _expect(("volumes" in r.overlays) == v, f"overlays {r.overlays}"),
    "stencil counts": lambda r, lz, v, b: _expect(("stencil" in r.overlays) == v, f"overlays {r.overlays}"),
    "the shadow map": lambda r, lz, v, b: _expect(("shadowmap" in r.overlays) == v, f"overlays {r.overlays}"),
    "texels": lambda r, lz, v, b: _expect(r.shadowmap_size == int(v), f"texels {r.shadowmap_size}"),
    "bias": lambda r, lz, v, b: _expect(abs(r.bias - v) < 1e-6, f"bias {r.bias}"),
    "slope": lambda r, lz, v, b: _expect(abs(r.slope_bias - v) < 1e-6, f"slope {r.slope_bias}"),
    "PCF": lambda r, lz, v, b: _expect(r.pcf == int(v), f"pcf {r.pcf}"),
    "speed": lambda r, lz, v, b: _expect(abs(r.speed - v) < 1e-6, f"speed {r.speed}"),
    "light y": lambda r, lz, v, b: _expect(abs(r.light[1] - np.clip(v, 0.3, 8.7)) < 1e-6, f"light {r.light}"),
    "precision": lambda r, lz, v, b: _expect(r.precision == v, f"precision {r.precision}"),
    "mesh": lambda r, lz, v, b: _expect(r.mesh == v, f"mesh {r.mesh}"),
    "step": lambda r, lz, v, b: _expect(r.time > b[5], "time did not advance"),
    "overview": lambda r, lz, v, b: _expect(r.preset == "overview", f"preset {r.preset}"),
    "eye inside": lambda r, lz, v, b: _expect(r.preset == "inside", f"preset {r.preset}"),
    "method": lambda r, lz, v, b: _expect({"FAB-MAP": "fabmap", "FAB-MAP*": "fabmap-star"}[v] == lz.method,
                                          f"method {lz.method}"),
    "theta_FABMAP": lambda r, lz, v, b: _expect(abs(lz.theta_fabmap - v) < 1e-6, f"theta {lz.theta_fabmap}"),
    "step <": lambda r, lz, v, b: _expect(lz.index == max(0, b[8] - 1), f"index {lz.index} from {b[8]}"),
    "step >": lambda r, lz, v, b: _expect(lz.index == min(len(lz.study.queries) - 1, b[8] + 1), f"index {lz.index}"),
    "query": lambda r, lz, v, b: _expect(lz.index == v, f"index {lz.index}"),
    "queries a second": lambda r, lz, v, b: _expect(abs(lz.play_rate - v) < 1e-6, f"rate {lz.play_rate}"),
    "theta_GIST": lambda r, lz, v, b: _expect(abs(lz.theta_gist - v) < 1e-6, f"theta_GIST {lz.theta_gist}"),
    "built-in library": lambda r, lz, v, b: _expect(lz.error and BUILT_IN_SKIPPED in lz.error, f"error {lz.error}"),
    "dataset folder": lambda r, lz, v, b: _expect(lz.error and "/nonexistent/dataset" in lz.error, f"error {lz.error}"),
    "load folder": lambda r, lz, v, b: _expect(lz.ready and lz.error is None, f"error {lz.error}"),
    "retrain": lambda r, lz, v, b: _expect(lz.ready and lz.error is None, f"error {lz.error}"),
}

# Controls whose effect must show in the rendering lab's picture (given the value set).
PICTURE_CONTROLS = {
    "technique": lambda r, v: v == "none",  # the shadows go (auto after z-pass can look the same)
    "silhouettes": lambda r, v: r.technique != "none",
    "volumes": lambda r, v: r.technique in ("zpass", "zfail", "auto"),
    "stencil counts": lambda r, v: r.technique in ("zpass", "zfail", "auto"),
    "the shadow map": lambda r, v: r.technique == "shadowmap",
    "light y": lambda r, v: True,
    "precision": lambda r, v: True,
    "mesh": lambda r, v: True,
    "step": lambda r, v: True,
    "eye inside": lambda r, v: True,
    "beside": lambda r, v: v != "nothing",
    "stop after pass": lambda r, v: v,  # the last pass alone differs from the whole frame with its light
}


if __name__ == "__main__":
    sys.exit(main(sys.argv[1], sys.argv[2]))
