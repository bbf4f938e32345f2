"""Lessons: the state of both labs in one small JSON file, with a title and what to look at.

A lesson file (``assets/lessons/NAME.json`` for the shipped ones)::

    {"format": "visilab-lesson", "version": 1, "title": "...", "look_at": "...",
     "render": {"technique": "zpass", "caps": true, "overlays": ["stencil"],
                "camera": {"preset": "inside"} or {"eye": [x, y, z], "target": [x, y, z]},
                "time": 2.5, "paused": true, "mesh": "tori", "precision": 24, "light": [0, 3.2, 0],
                "bias": 0.01, "slope_bias": 0.7, "pcf": 1, "map_room": false},
     "localize": {"dataset": null, "method": "fabmap-star", "theta_fabmap": 0.4,
                  "theta_gist": null, "query": 0, "tab": "step"}}

The shadow-map settings (``bias`` .. ``map_room``) may be left out (the render defaults);
everything else is required. ``dataset`` null is the built-in library; ``theta_gist``
null is the model's own. Plain Python: the study app applies a lesson to its labs.
"""
from __future__ import annotations

import json
import math
from dataclasses import asdict, dataclass, field
from pathlib import Path

from visilab.files import write_bytes

from ..assets import path as asset_path
from ..renderer.camera import PRESETS
from ..renderer.obj import SHIPPED_MESHES
from ..renderer.options import OVERLAYS, PCF_KERNELS, TECHNIQUES, RenderOptions

FORMAT = "visilab-lesson"
VERSION = 1
MESHES = ("tori", *SHIPPED_MESHES)
METHODS = ("fabmap", "fabmap-star")
TABS = ("step", "evaluation")
_DEFAULTS = RenderOptions()


class LessonError(ValueError):
    """A lesson that cannot be read; the message is one line naming the file."""


@dataclass(frozen=True)
class RenderState:
    """The rendering lab. Camera: ``preset``, or ``eye`` and ``target`` (then ``preset`` is None)."""

    technique: str = "zfail"
    caps: bool = True
    overlays: tuple[str, ...] = ()
    preset: str | None = "overview"
    eye: tuple[float, float, float] | None = None
    target: tuple[float, float, float] | None = None
    time: float = 0.0
    paused: bool = False
    mesh: str = "tori"
    precision: int = 24
    light: tuple[float, float, float] = (0.0, 3.2, 0.0)
    bias: float = _DEFAULTS.bias
    slope_bias: float = _DEFAULTS.slope_bias
    pcf: int = _DEFAULTS.pcf
    map_room: bool = _DEFAULTS.map_room


@dataclass(frozen=True)
class LocalizeState:
    """The localisation lab: ``dataset`` None is the built-in library, ``query`` an index of its query run."""

    dataset: str | None = None
    method: str = "fabmap-star"
    theta_fabmap: float = 0.4
    theta_gist: float | None = None
    query: int = 0
    tab: str = "step"


@dataclass(frozen=True)
class Lesson:
    title: str
    look_at: str
    render: RenderState = field(default_factory=RenderState)
    localize: LocalizeState = field(default_factory=LocalizeState)
    name: str = ""  # the file's stem; not stored in it


def lessons_folder():
    return asset_path("lessons")


def shipped_names() -> list[str]:
    return sorted(p.name[:-len(".json")] for p in lessons_folder().iterdir() if p.name.endswith(".json"))


def shipped_lessons() -> list[Lesson]:
    return [load_lesson(name) for name in shipped_names()]


def load_lesson(name_or_path) -> Lesson:
    """A shipped lesson by name (``zpass-eye-inside``) or a lesson file by path."""
    text = str(name_or_path)
    if "/" not in text and "\\" not in text and not text.endswith(".json"):
        if text not in shipped_names():
            raise LessonError(f"no shipped lesson named {text!r}: use one of {', '.join(shipped_names())}, "
                              "or a lesson file's path")
        source, name = lessons_folder().joinpath(f"{text}.json"), text
    else:
        source, name = Path(text), Path(text).stem
    try:
        data = json.loads(source.read_text(encoding="utf-8"))
    except OSError as exc:
        raise LessonError(f"{text}: cannot read: {exc.strerror or exc}") from None
    except (UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise LessonError(f"{text}: not a JSON lesson file ({exc})") from None
    try:
        return lesson_from_dict(data, name)
    except ValueError as exc:
        raise LessonError(f"{text}: {exc}") from None


def save_lesson(path, lesson: Lesson) -> None:
    """Write ``lesson`` to ``path`` atomically (a complete file or none)."""
    text = json.dumps(lesson_to_dict(lesson), indent=2) + "\n"
    write_bytes(path, text.encode("utf-8"))


def lesson_to_dict(lesson: Lesson) -> dict:
    render = asdict(lesson.render)
    eye, target, preset = render.pop("eye"), render.pop("target"), render.pop("preset")
    camera = {"preset": preset} if preset is not None else {"eye": list(eye), "target": list(target)}
    render = {"technique": render.pop("technique"), "caps": render.pop("caps"), "overlays": list(render.pop("overlays")),
              "camera": camera, **render, "light": list(lesson.render.light)}
    return {"format": FORMAT, "version": VERSION, "title": lesson.title, "look_at": lesson.look_at,
            "render": render, "localize": asdict(lesson.localize)}


def lesson_from_dict(data, name: str = "") -> Lesson:
    """Check every field of a lesson's JSON; a ValueError says which one is wrong and why."""
    top = _fields(data, "the lesson", {"format", "version", "title", "look_at", "render", "localize"})
    if top["format"] != FORMAT:
        raise ValueError(f"not a visilab lesson (format {top['format']!r})")
    if top["version"] != VERSION:
        raise ValueError(f"lesson version {top['version']!r}, this visilab reads version {VERSION}")
    title, look_at = (_text(top[key], key) for key in ("title", "look_at"))
    optional = {"bias", "slope_bias", "pcf", "map_room"}
    r = _fields(top["render"], "render", {"technique", "caps", "overlays", "camera", "time", "paused", "mesh",
                                          "precision", "light"}, optional)
    camera = _camera(r["camera"])
    overlays = r["overlays"]
    if not isinstance(overlays, list) or not all(o in OVERLAYS for o in overlays):
        raise ValueError(f"render.overlays must be a list of {', '.join(OVERLAYS)}, got {overlays!r}")
    precision = r["precision"]
    if type(precision) is not int or precision < 3:
        raise ValueError(f"render.precision must be a whole number >= 3, got {precision!r}")
    pcf = r.get("pcf", _DEFAULTS.pcf)
    if pcf not in PCF_KERNELS or type(pcf) is not int:
        raise ValueError(f"render.pcf must be one of {', '.join(map(str, PCF_KERNELS))}, got {pcf!r}")
    render = RenderState(
        technique=_choice(r["technique"], TECHNIQUES, "render.technique"), caps=_flag(r["caps"], "render.caps"),
        overlays=tuple(overlays), **camera, time=_number(r["time"], "render.time"),
        paused=_flag(r["paused"], "render.paused"), mesh=_choice(r["mesh"], MESHES, "render.mesh"),
        precision=precision, light=_point(r["light"], "render.light"),
        bias=_number(r.get("bias", _DEFAULTS.bias), "render.bias"),
        slope_bias=_number(r.get("slope_bias", _DEFAULTS.slope_bias), "render.slope_bias"), pcf=pcf,
        map_room=_flag(r.get("map_room", _DEFAULTS.map_room), "render.map_room"))
    loc = _fields(top["localize"], "localize", {"dataset", "method", "theta_fabmap", "theta_gist", "query", "tab"})
    dataset = loc["dataset"]
    if dataset is not None:
        dataset = _text(dataset, "localize.dataset")
    theta_fabmap = _number(loc["theta_fabmap"], "localize.theta_fabmap")
    if not 0 <= theta_fabmap <= 1:
        raise ValueError(f"localize.theta_fabmap must be in [0, 1], got {theta_fabmap}")
    theta_gist = loc["theta_gist"]
    if theta_gist is not None and _number(theta_gist, "localize.theta_gist") < 0:
        raise ValueError(f"localize.theta_gist must be >= 0 or null, got {theta_gist}")
    query = loc["query"]
    if type(query) is not int or query < 0:
        raise ValueError(f"localize.query must be a whole number >= 0 (a query index), got {query!r}")
    localize = LocalizeState(dataset, _choice(loc["method"], METHODS, "localize.method"), theta_fabmap,
                             None if theta_gist is None else float(theta_gist), query,
                             _choice(loc["tab"], TABS, "localize.tab"))
    return Lesson(title, look_at, render, localize, name)


def render_arguments(state: RenderState) -> list[str]:
    """The ``visilab render`` options that draw this state's frame (the CLI's view of a lesson)."""
    args = ["--technique", state.technique, "--time", repr(state.time), "--precision", str(state.precision),
            "--light", ",".join(map(repr, state.light)), "--bias", repr(state.bias),
            "--slope-bias", repr(state.slope_bias), "--pcf", str(state.pcf)]
    if state.preset is not None:
        args += ["--preset", state.preset]
    else:
        args += ["--camera=" + ",".join(map(repr, state.eye)), "--target=" + ",".join(map(repr, state.target))]
    if not state.caps:
        args.append("--no-caps")
    if state.overlays:
        args += ["--overlay", ",".join(state.overlays)]
    if state.mesh != "tori":
        args += ["--mesh", str(asset_path(f"meshes/{state.mesh}.obj"))]
    if state.map_room:
        args.append("--map-room")
    return args


# -- field checks: each raises a ValueError naming the field --------------------------------
def _fields(value, where: str, required: set, optional: frozenset | set = frozenset()) -> dict:
    if not isinstance(value, dict):
        raise ValueError(f"{where} must be a JSON object, got {type(value).__name__}")
    missing = sorted(required - set(value))
    if missing:
        raise ValueError(f"{where} lacks {', '.join(missing)}")
    unknown = sorted(set(value) - required - set(optional))
    if unknown:
        raise ValueError(f"{where} has unknown field(s) {', '.join(unknown)}")
    return value


def _camera(value) -> dict:
    if isinstance(value, dict) and set(value) == {"preset"}:
        return {"preset": _choice(value["preset"], PRESETS, "render.camera.preset")}
    if isinstance(value, dict) and set(value) == {"eye", "target"}:
        eye, target = _point(value["eye"], "render.camera.eye"), _point(value["target"], "render.camera.target")
        if eye == target:
            raise ValueError("render.camera.eye and target are the same point")
        return {"preset": None, "eye": eye, "target": target}
    raise ValueError(f"render.camera must be {{\"preset\": NAME}} or {{\"eye\": [x, y, z], \"target\": [x, y, z]}}, "
                     f"got {value!r}")


def _text(value, where: str) -> str:
    if not isinstance(value, str) or not value.strip() or "\n" in value:
        raise ValueError(f"{where} must be one non-empty line of text, got {value!r}")
    return value


def _choice(value, choices, where: str) -> str:
    if value not in choices or not isinstance(value, str):
        raise ValueError(f"{where} must be one of {', '.join(choices)}, got {value!r}")
    return value


def _flag(value, where: str) -> bool:
    if not isinstance(value, bool):
        raise ValueError(f"{where} must be true or false, got {value!r}")
    return value


def _number(value, where: str) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        raise ValueError(f"{where} must be a finite number, got {value!r}")
    return float(value)


def _point(value, where: str) -> tuple[float, float, float]:
    if not isinstance(value, list) or len(value) != 3:
        raise ValueError(f"{where} must be three numbers [x, y, z], got {value!r}")
    return tuple(_number(v, where) for v in value)
