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
    lesson_to_dict,
    load_lesson,
    render_arguments,
    save_lesson,
    shipped_lessons,
    shipped_names,
)
from visilab.app.settings import SETTINGS, defaults
from visilab.renderer.dump import load_dump
from visilab.renderer.raycast import boundary_mask, shadowed, unproject

WANTED = {"zpass-eye-inside", "zfail-needs-caps", "shadow-acne", "fabmap-vs-fabmap-star"}
# A value other than the default for every setting of both labs (the round trips below).
OTHER_VALUES = {
    "render": {"technique": "auto", "caps": False, "depth_clamp": True, "volumes": "gpu", "scissor": True,
               "beside": "shadowmap", "overlays": ("stencil", "volumes"), "shadowmap_size": 1024, "bias": 0.0,
               "slope_bias": 1.5, "pcf": 3, "map_room": True, "pass_view": True, "pass": 2, "pass_buffer": "stencil",
               "paused": True, "speed": 0.5, "time": 4.25, "light": (0.5, 3.0, -0.5), "precision": 12, "mesh": "knot",
               "camera": {"eye": (1.0, 2.0, 3.5), "target": (0.0, 2.0, 0.0)}},
    "localize": {"dataset": "DATA", "method": "fabmap", "theta_fabmap": 0.65, "theta_gist": 0.12, "query": 17,
                 "tab": "evaluation", "evaluation_tab": "reliability"},
}


def test_the_four_lessons_the_issue_asks_for_are_shipped_and_load():
    assert WANTED <= set(shipped_names())
    for lesson in shipped_lessons():
        assert lesson.title and lesson.look_at and lesson.name in shipped_names()


def test_every_setting_has_a_value_other_than_its_default_in_the_round_trip():
    for lab, settings in SETTINGS.items():
        assert set(OTHER_VALUES[lab]) == {s.key for s in settings}, f"a {lab} setting is missing from the round trip"
        for setting in settings:
            assert OTHER_VALUES[lab][setting.key] != setting.default, setting.key


def test_a_saved_lesson_loads_back_equal_with_every_setting_changed(tmp_path):
    (tmp_path / "data").mkdir()
    localize = dict(OTHER_VALUES["localize"], dataset=str(tmp_path / "data"))
    lesson = Lesson("A camera of my own", "look at the floor", defaults("render").replace(**OTHER_VALUES["render"]),
                    defaults("localize").replace(**localize))
    path = tmp_path / "mine.json"
    save_lesson(path, lesson)
    assert load_lesson(path) == replace(lesson, name="mine")
    assert json.loads(path.read_text())["localize"]["dataset"] == "data"  # relative to the lesson's file
    assert not list(tmp_path.glob(".*tmp"))  # written through a temporary file, none left
    for shipped in shipped_lessons():  # the shipped files are what save_lesson writes
        save_lesson(tmp_path / f"{shipped.name}.json", shipped)
        assert load_lesson(tmp_path / f"{shipped.name}.json") == shipped


def test_a_lesson_folder_with_its_mesh_and_data_moves_as_one(tmp_path):
    folder = tmp_path / "course"
    (folder / "meshes").mkdir(parents=True)
    (folder / "data").mkdir()
    (folder / "meshes" / "mine.obj").write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n")
    lesson = Lesson("Mine", "my own mesh", defaults("render").replace(mesh=str(folder / "meshes" / "mine.obj")),
                    defaults("localize").replace(dataset=str(folder / "data")))
    save_lesson(folder / "mine.json", lesson)
    assert json.loads((folder / "mine.json").read_text())["render"]["mesh"] == "meshes/mine.obj"
    moved = tmp_path / "elsewhere"
    folder.rename(moved)
    reopened = load_lesson(moved / "mine.json")
    assert reopened.render.mesh == str(moved / "meshes" / "mine.obj")
    assert reopened.localize.dataset == str(moved / "data")
    (moved / "meshes" / "mine.obj").unlink()
    with pytest.raises(LessonError, match=r"mine.json: render.mesh: .*mine.obj is not a file"):
        load_lesson(moved / "mine.json")


def broken(change):
    data = lesson_to_dict(load_lesson("zpass-eye-inside"))
    change(data)
    return data


@pytest.mark.parametrize("change, problem", [
    (lambda d: d.update(version=3), "lesson version 3, this visilab reads versions 1 to 2"),
    (lambda d: d.update(version=[2]), "lesson version [2]"),
    (lambda d: d.update(format="other"), "not a visilab lesson"),
    (lambda d: d.pop("look_at"), "the lesson lacks look_at"),
    (lambda d: d["render"].update(technique="zmiddle"), "render.technique must be one of"),
    (lambda d: d["render"].update(camera={"preset": "top"}), "render.camera must be one of"),
    (lambda d: d["render"].update(camera={"eye": [1, 2]}), "render.camera must be"),
    (lambda d: d["render"].update(camera={"eye": [1e308, 2, 3], "target": [0, 0, 0]}), "render.camera must be in"),
    (lambda d: d["render"].update(light=[0, "up", 0]), "render.light must be a finite number"),
    (lambda d: d["render"].update(paused="yes"), "render.paused must be true or false"),
    (lambda d: d["render"].update(precision=100000), "render.precision must be a whole number in 3..1024"),
    (lambda d: d["render"].update(time=int("9" * 400)), "render.time must be a finite number"),
    (lambda d: d["render"].update(shadowmap_size=10**6), "render.shadowmap_size must be a whole number"),
    (lambda d: d["render"].update(volumes="fpga"), "render.volumes must be one of cpu, gpu"),
    (lambda d: d["render"].update(mesh="teapot"), "render.mesh must be one of"),
    (lambda d: d["render"].update(colour="red"), "render has unknown field(s) colour"),
    (lambda d: d["localize"].update(theta_fabmap=1.5), "localize.theta_fabmap must be in [0, 1]"),
    (lambda d: d["localize"].update(theta_gist=1e9), "localize.theta_gist must be in [0, 1000]"),
    (lambda d: d["localize"].update(query=-1), "localize.query must be a whole number in 0..10000000"),
    (lambda d: d["localize"].update(tab="map"), "localize.tab must be one of"),
    (lambda d: d["localize"].update(dataset="no/such/folder"), "localize.dataset: "),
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
    (tmp_path / "deep.json").write_text("[" * 100000 + "]" * 100000)
    with pytest.raises(LessonError, match=r"deep.json: not a JSON lesson file"):
        load_lesson(tmp_path / "deep.json")
    with pytest.raises(LessonError, match=r"/dev/zero: cannot read: not a regular file"):
        load_lesson("/dev/zero")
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


def rendered(tmp_path, state, **changes) -> dict:
    """The lesson's frame through ``visilab render`` (smaller), as a dump."""
    state = state.replace(precision=min(state.precision, 16), **changes)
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
    biased = false_shadow(rendered(tmp_path, state, bias=defaults("render").bias, slope_bias=defaults("render").slope_bias))
    assert acne > 0.05 and biased < 0.01


# -- the shipped lectures: each step's claim --------------------------------------------------------
def lecture_step(lecture: str, name: str):
    from visilab.app.lessons import load_lecture

    return next(lesson for lesson in load_lecture(lecture).lessons if lesson.name == name)


@pytest.mark.parametrize("name, changes, verdict", [
    ("the-scene", {}, "right"),
    ("silhouettes", {}, "right"),
    ("the-volumes", {}, "right"),
    ("counting-by-z-pass", {}, "right"),
    ("the-eye-inside", {}, "wrong"),
    ("the-eye-inside", {"technique": "zfail"}, "right"),  # what the next step switches to
    ("z-fail", {}, "right"),
    ("caps", {}, "wrong"),
    ("caps", {"caps": True}, "right"),
    ("the-infinite-far-plane", {}, "right"),
    ("the-infinite-far-plane", {"depth_clamp": True}, "right"),  # D: the same counts
])
def test_each_hard_shadows_step_shows_what_it_says_against_the_ray_cast(tmp_path, gl_context, name, changes, verdict):
    agreed = agreement(rendered(tmp_path, lecture_step("hard-shadows", name).render, **changes))
    assert agreed >= 0.995 if verdict == "right" else agreed < 0.99, agreed


def test_the_shadow_map_beside_the_volumes_differs_only_along_edges_and_acne_goes_with_bias(tmp_path, gl_context):
    beside = lecture_step("hard-shadows", "shadow-map-beside").render
    assert beside.beside == "shadowmap" and beside.technique == "zfail"
    assert agreement(rendered(tmp_path, beside, technique="shadowmap")) >= 0.97
    acne = lecture_step("hard-shadows", "acne-and-bias").render
    assert false_shadow(rendered(tmp_path, acne)) > 0.05
    fixed = false_shadow(rendered(tmp_path, acne, bias=defaults("render").bias, slope_bias=defaults("render").slope_bias))
    assert fixed < 0.01


def test_a_lecture_lists_lesson_files_beside_it_and_names_a_missing_one(tmp_path):
    from visilab.app.lessons import add_to_lecture, load_lecture

    save_lesson(tmp_path / "one.json", load_lesson("zpass-eye-inside"))
    (tmp_path / "talk.json").write_text(json.dumps({"format": "visilab-lecture", "version": 1, "title": "My talk",
                                                    "lessons": ["one.json", "shadow-acne"]}))
    lecture = load_lecture(tmp_path / "talk.json")
    assert [lesson.title for lesson in lecture.lessons] == [load_lesson("zpass-eye-inside").title,
                                                            load_lesson("shadow-acne").title]
    (tmp_path / "one.json").unlink()
    with pytest.raises(LessonError, match=r"talk.json: lesson 1: .*one.json: cannot read: no such file"):
        load_lecture(tmp_path / "talk.json")
    written = tmp_path / "written.json"
    assert add_to_lecture(written, load_lesson("shadow-acne")) == 1
    assert add_to_lecture(written, load_lesson("zfail-needs-caps")) == 2
    assert [s.render for s in load_lecture(written).lessons] == [load_lesson(n).render
                                                                 for n in ("shadow-acne", "zfail-needs-caps")]


@pytest.mark.parametrize("lecture, problem", [
    ({"format": "visilab-lesson", "version": 1, "title": "t", "lessons": ["a"]}, "not a visilab lecture"),
    ({"format": "visilab-lecture", "version": 2, "title": "t", "lessons": ["a"]}, "lecture version 2"),
    ({"format": "visilab-lecture", "version": 1, "title": "t", "lessons": []}, "lessons must be a list of 1 to 200"),
    ({"format": "visilab-lecture", "version": 1, "title": "t", "lessons": [{"title": "x"}]}, "lesson 1: lesson 1 lacks look_at"),
    ({"format": "visilab-lecture", "version": 1, "title": "t",
      "lessons": [{"title": "x", "look_at": "y", "render": {"precision": 2}}]}, "lesson 1: render.precision must be"),
])
def test_a_bad_lecture_is_one_line_naming_the_file_and_the_problem(tmp_path, lecture, problem):
    from visilab.app.lessons import load_lecture

    path = tmp_path / "bad.json"
    path.write_text(json.dumps(lecture))
    with pytest.raises(LessonError) as error:
        load_lecture(path)
    assert str(error.value).startswith(f"{path}: ") and problem in str(error.value) and "\n" not in str(error.value)


def test_lectures_command_lists_names_titles_and_steps(capsys):
    from visilab.app.lessons import shipped_lectures

    assert main(["lectures", "--names"]) == 0
    assert capsys.readouterr().out.split() == ["appearance-based-localisation", "hard-shadows"]
    assert main(["lectures"]) == 0
    out = capsys.readouterr().out
    for lecture in shipped_lectures():
        assert f"{lecture.name}: {lecture.title}\n" in out
        assert all(f". {lesson.title}\n" in out for lesson in lecture.lessons)


def test_every_look_at_fits_the_banner():
    from visilab.app.lessons import shipped_lectures

    for lecture in shipped_lectures():
        for lesson in lecture.lessons:  # two lines of the banner at 1280 px, font scale 1.5
            assert len(lesson.look_at) <= 200, lesson.name
