"""Lectures given as a teacher gives them: real keys (xdotool on Xvfb) through both shipped
lectures, every control of the lessons' path on screen at a projector's sizes, and every
setting's round trip through "save lesson"."""
from __future__ import annotations

import json

import numpy as np
import pytest
from PIL import Image
from real_app import App

from visilab.app.i18n import catalog
from visilab.app.lessons import Lesson, load_lecture, load_lesson, save_lesson, shipped_lecture_names
from visilab.app.settings import SETTINGS, defaults, json_value

TAB_LABELS = {"step": "step through", "evaluation": "evaluation"}  # the localisation tabs, as shown in English


@pytest.fixture(scope="module")
def lecture_data(small_library):
    return small_library(5, 100)  # 100 queries: a lecture's later query shows as the last, 99


@pytest.fixture(scope="module")
def cache(tmp_path_factory):
    """One model cache for the module: the data is trained once, then loaded."""
    return tmp_path_factory.mktemp("cache")


def shows_lesson(description: dict, lesson: Lesson, labs=("render", "localize")) -> bool:
    """Whether every setting the window reports is the lesson's (the time and a free camera move)."""
    shown = description["labs"]
    for lab in labs:
        if lab not in shown or (lab == "localize" and not shown[lab]["ready"]):
            return False
        state = getattr(lesson, lab)
        for key, value in shown[lab].items():
            if key in state and key not in ("time", "dataset") and json_value(state[key]) != value:
                if not (key == "query" and value == min(state[key], 99)):
                    return False
    return True


@pytest.mark.parametrize("name", ["hard-shadows", "appearance-based-localisation"])
def test_a_presenters_keys_walk_through_the_lecture_as_each_lesson_says(display, tmp_path, lecture_data, cache, name):
    lecture = load_lecture(name)
    app = App(display, tmp_path, "--lecture", name, "--size", "1280x800", "--data", str(lecture_data), cache=cache)
    try:
        step = lambda d: d["lecture"]["step"]  # noqa: E731
        app.wait_for(lambda d: shows_lesson(d, lecture.lessons[0]), "the first lesson", timeout=600)
        assert app.read()["lecture"] | {"blank": False} == {"name": name, "title": lecture.title, "step": 1,
                                                            "steps": len(lecture.lessons), "blank": False}
        app.key("Next")
        app.key("Right")
        app.wait_for(lambda d: step(d) == 3, "step 3 after Page Down and Right")
        app.key("Prior")
        app.wait_for(lambda d: step(d) == 2 and shows_lesson(d, lecture.lessons[1]), "step 2 after Page Up")
        for number, lesson in enumerate(lecture.lessons[2:], 3):
            app.key("Next" if number % 2 else "Right")
            app.wait_for(lambda d, n=number, s=lesson: step(d) == n and shows_lesson(d, s), f"lesson {number}",
                         timeout=120)
        app.key("Next")  # past the last lesson: it stays
        app.key("Home")
        app.wait_for(lambda d: step(d) == 1 and shows_lesson(d, lecture.lessons[0]), "Home: the first lesson")
        app.key("End")
        app.wait_for(lambda d: step(d) == len(lecture.lessons), "End: the last lesson")
        app.key("b")
        app.wait_for(lambda d: d["lecture"]["blank"], "B: a blank screen")
        app.key("period")
        app.wait_for(lambda d: not d["lecture"]["blank"], ". again: the labs")
    finally:
        stderr = app.close()
    assert "error" not in stderr.lower(), stderr


def lesson_path(description: dict, tab: str | None, language: str = "en") -> list[dict]:
    """The controls a lecture reaches: all but those under "more", and only the tab shown of each lab
    (the section and tab names as the window shows them in ``language``)."""
    shown = catalog(language) if language != "en" else {}
    name = lambda english: shown.get(english, english)  # noqa: E731
    inner = description["labs"].get("localize", {}).get("evaluation_tab")
    path = []
    for widget in description["widgets"]:
        within = widget["within"]
        if widget["kind"] in ("combo item", "image") or name("more") in within or not widget.get("shown", True):
            continue  # a combo's list, the pictures, the settings off the path, a hidden button (dismiss)
        if widget["lab"] == "localize" and within and (within[0] != name(TAB_LABELS[tab])
                                                       or within[1:2] not in ([], [name(inner)])):
            continue  # in a tab not shown (the evaluation tab's own tabs: table or reliability)
        if widget["lab"] == "render" and within and within[0] != name("controls"):
            continue
        path.append(widget)
    return path


def off_screen(description: dict, tab: str, language: str = "en") -> list[str]:
    """The lesson-path controls that are not wholly inside the window, or that run past their
    lab's panel sideways (cut off there: the panels scroll up and down only)."""
    window, found = description["window"], []
    for widget in lesson_path(description, tab, language):
        x, y, w, h = widget["rect"]
        left, _, width, _ = description["areas"].get(widget["lab"], [0, 0, window["width"], 0])
        if not (widget["visible"] and x >= 0 and y >= 0 and x + w <= window["width"] and y + h <= window["height"]
                and left <= x and x + w <= left + width):
            found.append(f"{widget['kind']} {widget['label']!r} of {widget['lab']}: {widget['rect']}")
    return found


@pytest.mark.parametrize("size, labs, scale, language", [
    ("1280x800", None, 1.0, "en"), ("1280x800", None, 1.5, "en"), ("1920x1080", "render", 1.0, "en"),
    ("1920x1080", "render", 1.5, "en"), ("1920x1080", "localize", 1.0, "en"), ("1920x1080", "localize", 1.5, "en"),
    ("1280x800", None, 1.0, "vi"), ("1280x800", None, 1.5, "vi"),  # Vietnamese words are longer: the same layout
])
def test_every_control_on_a_lectures_path_is_on_screen(display, tmp_path, lecture_data, cache, size, labs, scale, language):
    args = ["--size", size, "--font-scale", str(scale), "--data", str(lecture_data), "--language", language]
    app = App(display, tmp_path, *args + (["--lab", labs] if labs else []), cache=cache)
    try:
        ready = lambda d: "localize" not in d["labs"] or d["labs"]["localize"]["ready"]  # noqa: E731
        for tab in ("step", "evaluation"):
            if tab == "evaluation" and labs != "render":
                app.key("e")
            app.wait_for(lambda d, t=tab: ready(d) and d["labs"].get("localize", {"tab": t})["tab"] == t,
                         f"the {tab} tab", timeout=600)
            try:  # the tab's widgets are laid out a frame or two after it is shown
                description = app.wait_for(lambda d, t=tab: not off_screen(d, t, language), "every control on screen",
                                           timeout=30)
            except AssertionError:
                description = app.read()
            assert len(lesson_path(description, tab, language)) >= (10 if labs else 25)
            assert off_screen(description, tab, language) == [], f"off screen at {size}, font scale {scale}, {language}"
    finally:
        app.close()


def test_every_setting_changed_saves_and_reopens_to_the_same_values_and_picture(display, tmp_path, run_visilab):
    from test_lessons import OTHER_VALUES

    first = tmp_path / "first.json"
    save_lesson(first, Lesson("Every setting", "every setting changed", defaults("render").replace(**OTHER_VALUES["render"])))
    app = App(display, tmp_path, "--lab", "render", "--size", "1024x700", "--lesson", str(first))
    try:
        app.wait_for(lambda d: shows_lesson(d, load_lesson(first), ("render",)), "the lesson's state")
        app.click("save lesson", "button")
        saved = app.wait_for_file(tmp_path, "visilab-lesson-*.json")
    finally:
        app.close()
    assert load_lesson(saved).render == load_lesson(first).render
    pictures, values = [], []
    for lesson in (first, saved):
        shot = tmp_path / f"{len(pictures)}.png"
        result = run_visilab("gui", "--lab", "render", "--size", "1024x700", "--lesson", str(lesson), "--frames", "3",
                             "--screenshot", str(shot))
        assert result.returncode == 0, result.stderr
        state = json.loads(shot.with_suffix(".json").read_text())["labs"]["render"]
        x, y, w, h = state.pop("rect")
        pictures.append(np.asarray(Image.open(shot))[y:y + h, x:x + w])
        values.append(state)
    assert values[0] == values[1]
    assert {key: values[0][key] for key in OTHER_VALUES["render"] if key != "camera"} == \
        {key: json_value(value) for key, value in OTHER_VALUES["render"].items() if key != "camera"}
    assert np.array_equal(pictures[0], pictures[1])


def test_the_localisation_settings_save_and_reopen(display, tmp_path, lecture_data, cache):
    values = {"method": "fabmap", "theta_fabmap": 0.65, "query": 17, "tab": "evaluation", "evaluation_tab": "reliability",
              "dataset": str(lecture_data)}
    first = tmp_path / "first.json"
    save_lesson(first, Lesson("Localise", "every setting changed", localize=defaults("localize").replace(**values)))
    app = App(display, tmp_path, "--lab", "localize", "--size", "1280x800", "--lesson", str(first), cache=cache)
    try:
        app.wait_for(lambda d: shows_lesson(d, load_lesson(first), ("localize",)), "the lesson's state", timeout=600)
        app.click("save lesson", "button")
        saved = app.wait_for_file(tmp_path, "visilab-lesson-*.json")
    finally:
        app.close()
    assert load_lesson(saved).localize == load_lesson(first).localize


def test_the_shipped_lectures_are_the_two_the_sources_ask_for():
    assert shipped_lecture_names() == ["appearance-based-localisation", "hard-shadows"]
    assert {s.key for s in SETTINGS["render"]} >= {"volumes", "scissor", "beside", "shadowmap_size", "pass"}
