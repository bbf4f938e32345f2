"""Lessons and lectures: the state of both labs in a small JSON file, with a title and what to
look at; a lecture is an ordered list of lessons with a title.

A lesson file (``assets/lessons/NAME.json`` for the shipped ones)::

    {"format": "visilab-lesson", "version": 2, "title": "...", "look_at": "...",
     "render": {"technique": "zpass", "caps": true, "overlays": ["stencil"],
                "camera": {"preset": "inside"} or {"eye": [x, y, z], "target": [x, y, z]}, ...},
     "localize": {"dataset": null, "method": "fabmap-star", "query": 0, "tab": "step", ...}}

Each lab's keys are those of ``app/settings.py`` (``visilab gui --describe`` reports them under
the same names); a key left out takes its default, so version 1 files read as they are. A mesh
(``.obj``) or dataset path is relative to the lesson's file, so a folder of lessons with their
meshes and data can be zipped and shared.

A lecture file (``assets/lectures/NAME.json`` for the shipped ones)::

    {"format": "visilab-lecture", "version": 1, "title": "...",
     "lessons": ["a-lesson-file.json", "a-shipped-lesson-name", {"title": ..., "look_at": ..., "render": ...}]}

Plain Python: the study app applies a lesson to its labs.
"""
from __future__ import annotations

import json
import os
from dataclasses import dataclass, field
from pathlib import Path

from visilab.files import write_bytes

from ..assets import path as asset_path
from .settings import MESH_NAMES, State, checked_state, defaults, json_value, short_repr

LESSON_FORMAT, LESSON_VERSION = "visilab-lesson", 2
LECTURE_FORMAT, LECTURE_VERSION = "visilab-lecture", 1
MAX_FILE_BYTES = 1 << 20  # a lesson or lecture is a few kB: anything larger is not one
MAX_LECTURE_LESSONS = 200


class LessonError(ValueError):
    """A lesson or lecture that cannot be read; the message is one line naming the file."""


@dataclass(frozen=True)
class Lesson:
    title: str
    look_at: str
    render: State = field(default_factory=lambda: defaults("render"))
    localize: State = field(default_factory=lambda: defaults("localize"))
    name: str = ""  # the file's stem; not stored in it


@dataclass(frozen=True)
class Lecture:
    title: str
    lessons: tuple[Lesson, ...]
    name: str = ""


# -- where the shipped ones are ------------------------------------------------------------------
def _shipped(folder: str) -> list[str]:
    return sorted(p.name[:-len(".json")] for p in asset_path(folder).iterdir() if p.name.endswith(".json"))


def shipped_names() -> list[str]:
    return _shipped("lessons")


def shipped_lecture_names() -> list[str]:
    return _shipped("lectures")


def shipped_lessons() -> list[Lesson]:
    return [load_lesson(name) for name in shipped_names()]


def shipped_lectures() -> list[Lecture]:
    return [load_lecture(name) for name in shipped_lecture_names()]


def _source(name_or_path, folder: str, names: list[str], what: str) -> tuple[Path, str]:
    """The file of a shipped ``what`` by name, or the path given; and the name it goes by."""
    text = str(name_or_path)
    if "/" in text or "\\" in text or text.endswith(".json"):
        return Path(text), Path(text).stem
    if text not in names:
        raise LessonError(f"no shipped {what} named {text!r}: use one of {', '.join(names)}, or a {what} file's path")
    return Path(str(asset_path(folder).joinpath(f"{text}.json"))), text


def _read_json(path: Path, shown: str, what: str):
    """The JSON of a small regular file; one line naming it for anything else."""
    try:
        if not path.is_file():
            raise LessonError(f"{shown}: cannot read: {'no such file' if not path.exists() else 'not a regular file'}")
        with path.open("rb") as file:
            data = file.read(MAX_FILE_BYTES + 1)
    except OSError as exc:
        raise LessonError(f"{shown}: cannot read: {exc.strerror or exc}") from None
    if len(data) > MAX_FILE_BYTES:
        raise LessonError(f"{shown}: not a {what} file (larger than {MAX_FILE_BYTES // 1024} KiB)")
    try:
        return json.loads(data.decode("utf-8"))
    except (UnicodeDecodeError, json.JSONDecodeError, RecursionError, ValueError) as exc:
        raise LessonError(f"{shown}: not a JSON {what} file ({str(exc).splitlines()[0][:120]})") from None


# -- lessons ---------------------------------------------------------------------------------------
def load_lesson(name_or_path) -> Lesson:
    """A shipped lesson by name (``zpass-eye-inside``) or a lesson file by path."""
    path, name = _source(name_or_path, "lessons", shipped_names(), "lesson")
    shown = str(name_or_path)
    data = _read_json(path, shown, "lesson")
    try:
        return lesson_from_dict(data, name, path.parent)
    except ValueError as exc:
        raise LessonError(f"{shown}: {exc}") from None


def save_lesson(path, lesson: Lesson) -> None:
    """Write ``lesson`` to ``path`` atomically (a complete file or none)."""
    path = Path(path)
    text = json.dumps(lesson_to_dict(lesson, path.parent), indent=2, ensure_ascii=False) + "\n"
    write_bytes(path, text.encode("utf-8"))


def lesson_to_dict(lesson: Lesson, folder: Path | None = None) -> dict:
    """The lesson's JSON; paths relative to ``folder`` (the file's) where they can be."""
    render = {key: json_value(value) for key, value in lesson.render.items()}
    localize = {key: json_value(value) for key, value in lesson.localize.items()}
    if render["mesh"] not in MESH_NAMES:
        render["mesh"] = _relative(render["mesh"], folder)
    if localize["dataset"] is not None:
        localize["dataset"] = _relative(localize["dataset"], folder)
    return {"format": LESSON_FORMAT, "version": LESSON_VERSION, "title": lesson.title, "look_at": lesson.look_at,
            "render": render, "localize": localize}


def lesson_from_dict(data, name: str = "", folder: Path | None = None, check_files: bool = True) -> Lesson:
    """Check every field of a lesson's JSON; a ValueError says which one is wrong and why.

    ``folder``: the lesson file's, which its mesh and dataset paths are relative to.
    """
    top = _object(data, "the lesson", {"format", "version", "title", "look_at"}, {"render", "localize"})
    if top["format"] != LESSON_FORMAT:
        raise ValueError(f"not a visilab lesson (format {short_repr(top['format'])})")
    if type(top["version"]) is not int or not 1 <= top["version"] <= LESSON_VERSION:
        raise ValueError(f"lesson version {short_repr(top['version'])}, this visilab reads versions 1 to {LESSON_VERSION}")
    return _lesson(top, name, folder, check_files)


def _lesson(top: dict, name: str, folder: Path | None, check_files: bool) -> Lesson:
    title, look_at = _text(top["title"], "title"), _text(top["look_at"], "look_at")
    render = checked_state("render", top.get("render", {}), "render")
    localize = checked_state("localize", top.get("localize", {}), "localize")
    if render["mesh"] not in MESH_NAMES:
        render["mesh"] = _resolve(render["mesh"], folder, "render.mesh", Path.is_file, "file", check_files)
    if localize["dataset"] is not None:
        localize["dataset"] = _resolve(localize["dataset"], folder, "localize.dataset", Path.is_dir, "folder",
                                       check_files)
    return Lesson(title, look_at, render, localize, name)


def _resolve(value: str, folder: Path | None, where: str, exists, kind: str, check: bool) -> str:
    path = Path(value).expanduser()
    if not path.is_absolute() and folder is not None:
        path = folder / path
    path = Path(os.path.abspath(path))
    if check and not exists(path):
        raise ValueError(f"{where}: {path} is not a {kind} (paths are relative to the lesson's file)")
    return str(path)


def _relative(value: str, folder: Path | None) -> str:
    if folder is None:
        return value
    try:
        return Path(os.path.relpath(value, os.path.abspath(folder))).as_posix()
    except ValueError:  # another drive (Windows): keep it absolute
        return value


# -- lectures --------------------------------------------------------------------------------------
def load_lecture(name_or_path) -> Lecture:
    """A shipped lecture by name (``hard-shadows``) or a lecture file by path."""
    path, name = _source(name_or_path, "lectures", shipped_lecture_names(), "lecture")
    shown = str(name_or_path)
    data = _read_json(path, shown, "lecture")
    try:
        top = _object(data, "the lecture", {"format", "version", "title", "lessons"})
        if top["format"] != LECTURE_FORMAT:
            raise ValueError(f"not a visilab lecture (format {short_repr(top['format'])})")
        if top["version"] != LECTURE_VERSION:
            raise ValueError(f"lecture version {short_repr(top['version'])}, this visilab reads version {LECTURE_VERSION}")
        title = _text(top["title"], "title")
        items = top["lessons"]
        if not isinstance(items, list) or not 1 <= len(items) <= MAX_LECTURE_LESSONS:
            raise ValueError(f"lessons must be a list of 1 to {MAX_LECTURE_LESSONS} lessons, got {short_repr(items)}")
    except ValueError as exc:
        raise LessonError(f"{shown}: {exc}") from None
    lessons = []
    for number, item in enumerate(items, 1):
        where = f"lesson {number}"
        if isinstance(item, str):
            reference = item if item in shipped_names() else str(path.parent / item)
            try:
                lessons.append(load_lesson(reference))
            except LessonError as exc:
                raise LessonError(f"{shown}: {where}: {exc}") from None
            continue
        try:
            lessons.append(_lesson(_object(item, where, {"title", "look_at"}, {"render", "localize", "name"}),
                                   str(item.get("name", f"{name}-{number}")), path.parent, True))
        except ValueError as exc:
            raise LessonError(f"{shown}: {where}: {exc}") from None
    return Lecture(title, tuple(lessons), name)


def lecture_to_dict(lecture: Lecture, folder: Path | None = None) -> dict:
    """The lecture's JSON, its lessons inline."""
    lessons = []
    for lesson in lecture.lessons:
        entry = lesson_to_dict(lesson, folder)
        lessons.append({"name": lesson.name, "title": entry["title"], "look_at": entry["look_at"],
                        "render": entry["render"], "localize": entry["localize"]})
    return {"format": LECTURE_FORMAT, "version": LECTURE_VERSION, "title": lecture.title, "lessons": lessons}


def save_lecture(path, lecture: Lecture) -> None:
    path = Path(path)
    text = json.dumps(lecture_to_dict(lecture, path.parent), indent=2, ensure_ascii=False) + "\n"
    write_bytes(path, text.encode("utf-8"))


def add_to_lecture(path, lesson: Lesson, title: str = "A lecture of saved views") -> int:
    """Append ``lesson`` to the lecture file at ``path`` (made if missing); returns its step, from 1."""
    path = Path(path)
    lecture = load_lecture(path) if path.exists() else Lecture(title, ())
    if len(lecture.lessons) >= MAX_LECTURE_LESSONS:
        raise LessonError(f"{path}: a lecture holds at most {MAX_LECTURE_LESSONS} lessons")
    named = Lesson(lesson.title, lesson.look_at, lesson.render, lesson.localize,
                   lesson.name or f"{path.stem}-{len(lecture.lessons) + 1}")
    save_lecture(path, Lecture(lecture.title, (*lecture.lessons, named), lecture.name))
    return len(lecture.lessons) + 1


# -- what ``visilab render`` draws of a lesson ----------------------------------------------------------
def render_arguments(state: State) -> list[str]:
    """The ``visilab render`` options that draw this state's frame (the CLI's view of a lesson)."""
    args = ["--technique", state.technique, "--time", repr(state.time), "--precision", str(state.precision),
            "--light", ",".join(map(repr, state.light)), "--bias", repr(state.bias),
            "--slope-bias", repr(state.slope_bias), "--pcf", str(state.pcf),
            "--shadowmap-size", str(state.shadowmap_size), "--volumes", state.volumes]
    camera = state.camera
    if "preset" in camera:
        args += ["--preset", camera["preset"]]
    else:
        args += ["--camera=" + ",".join(map(repr, camera["eye"])), "--target=" + ",".join(map(repr, camera["target"]))]
    flags = {"--no-caps": not state.caps, "--depth-clamp": state.depth_clamp, "--scissor": state.scissor,
             "--map-room": state.map_room}
    args += [name for name, on in flags.items() if on]
    if state.overlays:
        args += ["--overlay", ",".join(state.overlays)]
    if state.mesh != "tori":
        args += ["--mesh", state.mesh if state.mesh not in MESH_NAMES else str(asset_path(f"meshes/{state.mesh}.obj"))]
    return args


# -- field checks: each raises a ValueError naming the field --------------------------------
def _object(value, where: str, required: set, optional: set = frozenset()) -> dict:
    if not isinstance(value, dict):
        raise ValueError(f"{where} must be a JSON object, got {type(value).__name__}")
    missing = sorted(required - set(value))
    if missing:
        raise ValueError(f"{where} lacks {', '.join(missing)}")
    unknown = sorted(set(value) - required - set(optional))
    if unknown:
        raise ValueError(f"{where} has unknown field(s) {', '.join(unknown)}")
    return value


def _text(value, where: str) -> str:
    if not isinstance(value, str) or not value.strip() or "\n" in value or len(value) > 2000:
        raise ValueError(f"{where} must be one non-empty line of text (at most 2000 characters), got {short_repr(value)}")
    return value
