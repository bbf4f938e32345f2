"""Lessons: the file format (round trip, refusal), the shipped ones, and what each one shows."""
from __future__ import annotations

import json
from dataclasses import replace

import numpy as np
import pytest

from visilab.app.cli import main
from visilab.app.lessons import (
    Lesson,
    LessonError,
    LocalizeState,
    RenderState,
    lesson_to_dict,
    load_lesson,
    render_arguments,
    save_lesson,
    shipped_lessons,
    shipped_names,
)
from visilab.renderer.dump import load_dump
from visilab.renderer.raycast import boundary_mask, shadowed, unproject

WANTED = {"zpass-eye-inside", "zfail-needs-caps", "shadow-acne", "fabmap-vs-fabmap-star"}


def test_the_four_lessons_the_issue_asks_for_are_shipped_and_load():
    assert WANTED <= set(shipped_names())
    for lesson in shipped_lessons():
        assert lesson.title and lesson.look_at and lesson.name in shipped_names()


def test_a_saved_lesson_loads_back_equal(tmp_path):
    lesson = Lesson("A camera of my own", "look at the floor",
                    RenderState("auto", False, ("stencil", "volumes"), None, (1.0, 2.0, 3.5), (0.0, 2.0, 0.0), 4.25, True,
                                "knot", 12, (0.5, 3.0, -0.5), bias=0.0, slope_bias=1.5, pcf=3, map_room=True),
                    LocalizeState("/data/gardens", "fabmap", 0.65, 0.12, 17, "evaluation"))
    path = tmp_path / "mine.json"
    save_lesson(path, lesson)
    assert load_lesson(path) == replace(lesson, name="mine")
    assert not list(tmp_path.glob(".*tmp"))  # written through a temporary file, none left
    for shipped in shipped_lessons():  # the shipped files are what save_lesson writes
        save_lesson(tmp_path / f"{shipped.name}.json", shipped)
        assert load_lesson(tmp_path / f"{shipped.name}.json") == shipped


def broken(change):
    data = lesson_to_dict(load_lesson("zpass-eye-inside"))
    change(data)
    return data


@pytest.mark.parametrize("change, problem", [
    (lambda d: d.update(version=2), "lesson version 2, this visilab reads version 1"),
    (lambda d: d.update(format="other"), "not a visilab lesson"),
    (lambda d: d.pop("look_at"), "the lesson lacks look_at"),
    (lambda d: d["render"].update(technique="zmiddle"), "render.technique must be one of"),
    (lambda d: d["render"].update(camera={"preset": "top"}), "render.camera.preset must be one of"),
    (lambda d: d["render"].update(camera={"eye": [1, 2]}), "render.camera must be"),
    (lambda d: d["render"].update(light=[0, "up", 0]), "render.light must be a finite number"),
    (lambda d: d["render"].update(paused="yes"), "render.paused must be true or false"),
    (lambda d: d["render"].update(colour="red"), "render has unknown field(s) colour"),
    (lambda d: d["localize"].update(theta_fabmap=1.5), "localize.theta_fabmap must be in [0, 1]"),
    (lambda d: d["localize"].update(query=-1), "localize.query must be a whole number >= 0"),
    (lambda d: d["localize"].update(tab="map"), "localize.tab must be one of"),
])
def test_a_bad_lesson_is_one_line_naming_the_file_and_the_problem(tmp_path, change, problem):
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(broken(change)))
    with pytest.raises(LessonError) as error:
        load_lesson(path)
    message = str(error.value)
    assert message.startswith(f"{path}: ") and problem in message and "\n" not in message


def test_unreadable_lessons_and_unknown_names(tmp_path):
    (tmp_path / "text.json").write_text("{not json")
    with pytest.raises(LessonError, match=r"text.json: not a JSON lesson file"):
        load_lesson(tmp_path / "text.json")
    with pytest.raises(LessonError, match=r"missing.json: cannot read"):
        load_lesson(tmp_path / "missing.json")
    with pytest.raises(LessonError, match="no shipped lesson named 'zmiddle': use one of"):
        load_lesson("zmiddle")


def test_lessons_command_lists_names_titles_and_lines(capsys):
    assert main(["lessons", "--names"]) == 0
    assert capsys.readouterr().out.split("\n")[:-1] == shipped_names()
    assert main(["lessons"]) == 0
    out = capsys.readouterr().out
    for lesson in shipped_lessons():
        assert f"{lesson.name}: {lesson.title}\n    look at: {lesson.look_at}\n" in out


def rendered(tmp_path, state: RenderState, **changes) -> dict:
    """The lesson's frame through ``visilab render`` (smaller), as a dump."""
    state = replace(state, precision=min(state.precision, 16), **changes)
    dump = tmp_path / "frame.npz"
    assert main(["render", *render_arguments(state), "--size", "160x120", "--out", str(tmp_path / "f.png"),
                 "--dump", str(dump)]) == 0
    return load_dump(dump)


def verdicts(fields):
    """(the frame's shadow, the ray cast's, geometry) per pixel."""
    geometry = fields["depth"] < 1.0
    truth = np.zeros_like(geometry)
    truth[geometry] = shadowed(unproject(fields["depth"], fields["view"], fields["proj"])[geometry], fields["light"],
                               fields["occluders"])
    return fields["shadow"], truth, geometry


def agreement(fields) -> float:
    """Share of geometry pixels off the shadow's edges where the frame agrees with the ray cast."""
    shadow, truth, geometry = verdicts(fields)
    judged = geometry & ~boundary_mask(shadow)
    return float(np.mean(truth[judged] == shadow[judged]))


def false_shadow(fields) -> float:
    """Share of the lit pixels the frame shadows (acne is speckle: no edges left out)."""
    shadow, truth, geometry = verdicts(fields)
    return float(np.mean(shadow[geometry & ~truth]))


@pytest.mark.parametrize("name, wrong, right", [
    ("zpass-eye-inside", {}, {"technique": "zfail"}),
    ("zfail-needs-caps", {}, {"caps": True}),
])
def test_the_stencil_lessons_show_the_failure_they_name_and_the_fix_mends_it(tmp_path, gl_context, name, wrong, right):
    state = load_lesson(name).render
    assert agreement(rendered(tmp_path, state, **wrong)) < 0.99
    assert agreement(rendered(tmp_path, state, **right)) >= 0.995


def test_the_acne_lesson_shadows_lit_surfaces_until_the_bias_is_raised(tmp_path, gl_context):
    state = load_lesson("shadow-acne").render
    assert state.bias == 0 and state.technique == "shadowmap"
    acne = false_shadow(rendered(tmp_path, state))
    biased = false_shadow(rendered(tmp_path, state, bias=RenderState.bias, slope_bias=RenderState.slope_bias))
    assert acne > 0.05 and biased < 0.01
