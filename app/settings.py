"""Every setting of both labs, described once: its lesson key, its widget and label, its hover
help, its key on the keyboard, the values it takes and when it applies.

The rendering panel builds its controls from :data:`RENDER_SETTINGS`, the localisation panel
binds its controls to :data:`LOCALIZE_SETTINGS`, and lessons, the greying-out and
``--describe`` all read the same entries, so no setting can be forgotten by one of them
(the spirit of ``renderer/options.py`` and pygfx's render-function registry).
Plain Python: no window, no GL.
"""
from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..localization.methods import METHOD_LABELS, METHODS
from ..renderer import cube_faces
from ..renderer.camera import PRESETS
from ..renderer.obj import SHIPPED_MESHES
from ..renderer.options import PCF_KERNELS, TECHNIQUES, VOLUME_TECHNIQUES, Overlay, PassBuffer, RenderOptions, Technique
from .i18n import N_

MAX_PRECISION = 1024  # as ``visilab render --precision``: 2 x 1024^2 triangles a torus
ROOM_LIMIT = 100.0  # metres: a camera point further out sees the room as a dot
LIGHT_LOW, LIGHT_HIGH = (-8.5, 0.3, -8.5), (8.5, 8.7, 8.5)  # inside the room (RenderLab.move_light)
MAX_TIME = 1e6  # seconds of animation
MESH_NAMES = ("tori", *SHIPPED_MESHES)
TABS = ("step", "evaluation")
EVALUATION_TABS = ("table", "reliability")  # the evaluation tab's own tabs: Table 2, the reliability diagrams
TECHNIQUE_LABELS = {"zpass": "z-pass", "zfail": "z-fail", "auto": N_("auto"), "none": N_("none"), "shadowmap": N_("shadow map")}
SHADOWMAP_SIZES = (256, 512, 1024, 2048)
PASS_BUFFERS = tuple(PassBuffer)  # what "pass by pass" shows of the pass
_OPTIONS = RenderOptions()  # the renderer's defaults are the lab's


class State(dict):
    """One lab's settings by lesson key; ``state.technique`` reads ``state["technique"]``."""

    def __getattr__(self, key):
        try:
            return self[key]
        except KeyError:
            raise AttributeError(key) from None

    def replace(self, **changes) -> State:
        unknown = set(changes) - set(self)
        if unknown:
            raise KeyError(f"no setting {', '.join(sorted(unknown))}")
        return State(self, **changes)


@dataclass(frozen=True)
class Setting:
    """One setting of a lab.

    key : the lesson file's key, and ``--describe``'s
    label : the control's label on screen (English; translated where shown)
    help : the hover-help entry (``app/help_text.py``)
    widget : how the panel shows it: checkbox, radio, combo, slider, slider_int, checks (one
        checkbox per choice), presets (one button per choice), toggle (a button that flips it),
        tabs, text; None: no control of its own (the time: the animation moves it)
    default : the value of a fresh lab, and of a lesson that leaves the key out
    check : a lesson's JSON value -> the value (a ValueError says what is wrong)
    get, set : read and change it on the lab
    choices, labels : the values a choice control offers, and what it shows for each
    limits : a slider's range (a lesson may go further, within ``check``)
    to_widget, from_widget : the control's value from the setting's, and back (given the current value)
    applies : whether the lab's other settings let it change anything (greyed out if not)
    keys : the keyboard keys that change it, with what each does (named in its hover help)
    words : whether the choices' labels are words (translated) or numbers and names (shown as they are)
    """

    key: str
    label: str
    help: str
    widget: str | None
    default: object
    check: Callable[[object], object]
    get: Callable[[object], object]
    set: Callable[[object, object], None]
    choices: tuple = ()
    labels: dict = field(default_factory=dict)
    limits: tuple[float, float] | None = None
    to_widget: Callable[[object], object] | None = None
    from_widget: Callable[[object, object], object] | None = None
    applies: Callable[[object], bool] = lambda lab: True
    words: bool = True  # the choices' labels are words to translate (not numbers or file names)
    keys: tuple[tuple[str, str], ...] = ()

    def widget_value(self, value):
        if self.to_widget is not None:
            return self.to_widget(value)
        if self.labels:
            return self.labels[value]
        return value

    def value_of(self, widget_value, current):
        """The setting's value for a control showing ``widget_value`` (``current``: the value now)."""
        if self.from_widget is not None:
            return self.from_widget(widget_value, current)
        if self.labels:
            by_label = {label: value for value, label in self.labels.items()}
            if widget_value not in by_label:
                raise ValueError(f"unknown {self.label} {widget_value!r}")
            return by_label[widget_value]
        return widget_value


# -- value checks: each raises a ValueError saying what the value must be ----------------------
def flag(value) -> bool:
    if not isinstance(value, bool):
        raise ValueError(f"must be true or false, got {value!r}")
    return value


def number(low: float, high: float):
    def check(value) -> float:
        if isinstance(value, bool) or not isinstance(value, int | float) or not _finite(value):
            raise ValueError(f"must be a finite number, got {short_repr(value)}")
        if not low <= value <= high:
            raise ValueError(f"must be in [{low:g}, {high:g}], got {value:g}")
        return float(value)
    return check


def _finite(value: int | float) -> bool:
    try:
        return math.isfinite(value)
    except OverflowError:  # a whole number of hundreds of digits
        return False


def whole(low: int, high: int):
    def check(value) -> int:
        if type(value) is not int or not low <= value <= high:
            raise ValueError(f"must be a whole number in {low}..{high}, got {short_repr(value)}")
        return value
    return check


def one_of(choices, nullable: bool = False):
    def check(value):
        if value is None and nullable:
            return None
        if not isinstance(value, str | int) or isinstance(value, bool) or value not in choices:
            allowed = ", ".join(map(str, choices)) + (", or null" if nullable else "")
            raise ValueError(f"must be one of {allowed}, got {short_repr(value)}")
        return value
    return check


def point(low=(-ROOM_LIMIT,) * 3, high=(ROOM_LIMIT,) * 3):
    def check(value) -> tuple[float, float, float]:
        if not isinstance(value, list | tuple) or len(value) != 3:
            raise ValueError(f"must be three numbers [x, y, z], got {short_repr(value)}")
        return tuple(number(lo, hi)(v) for v, lo, hi in zip(value, low, high))
    return check


def overlay_list(value) -> tuple[str, ...]:
    if not isinstance(value, list | tuple) or not all(isinstance(o, str) and o in tuple(Overlay) for o in value):
        raise ValueError(f"must be a list of {', '.join(Overlay)}, got {short_repr(value)}")
    return tuple(sorted(set(value)))


def camera(value) -> dict:
    """``{"preset": NAME}`` or ``{"eye": [x, y, z], "target": [x, y, z]}``, each point within the limit."""
    if isinstance(value, dict) and set(value) == {"preset"}:
        return {"preset": one_of(PRESETS)(value["preset"])}
    if isinstance(value, dict) and set(value) == {"eye", "target"}:
        eye, target = point()(value["eye"]), point()(value["target"])
        if eye == target:
            raise ValueError("has the same point as eye and target")
        return {"eye": eye, "target": target}
    raise ValueError(f'must be {{"preset": NAME}} or {{"eye": [x, y, z], "target": [x, y, z]}} with coordinates '
                     f"within {ROOM_LIMIT:g} m, got {short_repr(value)}")


def mesh(value) -> str:
    """A shipped mesh's name, or an OBJ file's path (made absolute against the lesson's folder by the reader)."""
    if isinstance(value, str) and (value in MESH_NAMES or value.lower().endswith(".obj")):
        return value
    raise ValueError(f"must be one of {', '.join(MESH_NAMES)} or an .obj file's path, got {short_repr(value)}")


def folder_or_none(value) -> str | None:
    if value is None or (isinstance(value, str) and value.strip() and "\n" not in value):
        return value
    raise ValueError(f"must be a folder's path or null (the built-in library), got {short_repr(value)}")


def gist_threshold(value) -> float | None:
    return None if value is None else number(0.0, 1e3)(value)


def short_repr(value) -> str:
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


# -- the rendering lab ------------------------------------------------------------------------
def _attribute(name: str, convert=lambda v: v):
    return (lambda lab: convert(getattr(lab, name))), (lambda lab, value: setattr(lab, name, value))


def _render_camera(lab) -> dict:
    if lab.preset is not None:
        return {"preset": lab.preset}
    camera = lab.camera()
    return {"eye": tuple(map(float, camera.eye)), "target": tuple(map(float, camera.target))}


def _overlays_toggle(name: str):
    return lambda current: tuple(sorted(set(current) ^ {name}))


def _set_overlays(lab, names) -> None:
    lab.overlays = set()
    for name in names:
        lab.toggle_overlay(name, True)


def _cycle(choices):
    return lambda current: choices[(choices.index(current) + 1) % len(choices)]


def _volumes(lab) -> bool:
    return lab.technique in VOLUME_TECHNIQUES


def _shadow_map(lab) -> bool:
    return lab.technique == Technique.SHADOWMAP or lab.compare == Technique.SHADOWMAP


def _attribute(name: str, convert=lambda v: v):
    """get and set of the lab attribute ``name``."""
    return {"get": lambda lab: convert(getattr(lab, name)), "set": lambda lab, value: setattr(lab, name, value)}


def _method(name: str, convert=lambda v: v):
    """get of the attribute ``name``, set through the lab's ``set_NAME`` (which checks)."""
    return {"get": lambda lab: convert(getattr(lab, name)), "set": lambda lab, value: getattr(lab, f"set_{name}")(value)}


def _render_camera(lab) -> dict:
    if lab.preset is not None:
        return {"preset": lab.preset}
    camera = lab.camera()
    return {"eye": tuple(map(float, camera.eye)), "target": tuple(map(float, camera.target))}


def _set_overlays(lab, names) -> None:
    lab.overlays = set()
    for name in names:
        lab.toggle_overlay(name, True)


def _toggle(name: str):
    return lambda current: tuple(sorted(set(current) ^ {name}))


def _cycle(choices):
    return lambda current: choices[(list(choices).index(current) + 1) % len(choices)]


def _volumes(lab) -> bool:
    return lab.technique in VOLUME_TECHNIQUES


def _counts(lab) -> bool:
    return lab.technique in VOLUME_TECHNIQUES or lab.compare in VOLUME_TECHNIQUES


def _shadow_map(lab) -> bool:
    return Technique.SHADOWMAP in (lab.technique, lab.compare)


def _light_y(change: float):
    return lambda light: (light[0], float(np.clip(light[1] + change, LIGHT_LOW[1], LIGHT_HIGH[1])), light[2])


OVERLAY_LABELS = {Overlay.SILHOUETTES: N_("silhouettes"), Overlay.VOLUMES: N_("volumes"),
                  Overlay.STENCIL: N_("stencil counts"), Overlay.SHADOWMAP: N_("the shadow map"), Overlay.SCISSOR: N_("scissors")}
OVERLAY_KEYS = {Overlay.SILHOUETTES: "S", Overlay.VOLUMES: "V", Overlay.STENCIL: "H", Overlay.SHADOWMAP: "M",
                Overlay.SCISSOR: "X"}
OVERLAY_ON_OFF = {Overlay.SILHOUETTES: N_("silhouettes on/off"), Overlay.VOLUMES: N_("volumes on/off"),
                  Overlay.STENCIL: N_("stencil counts on/off"), Overlay.SHADOWMAP: N_("the shadow map on/off"),
                  Overlay.SCISSOR: N_("scissors on/off")}
BESIDE_LABELS = {None: N_("nothing"), **TECHNIQUE_LABELS}

RENDER_SETTINGS: tuple[Setting, ...] = (
    Setting("technique", N_("technique"), "technique", "radio", str(_OPTIONS.technique), one_of(TECHNIQUES), **_method("technique", str),
            choices=TECHNIQUES, labels=TECHNIQUE_LABELS, keys=(("T", N_("next technique"), _cycle(TECHNIQUES)),)),
    Setting("caps", N_("caps"), "caps", "checkbox", _OPTIONS.caps, flag, **_attribute("caps"),
            applies=lambda lab: lab.technique in ("zfail", "auto"), keys=(("C", N_("caps on/off"), lambda v: not v),)),
    Setting("depth_clamp", N_("depth clamp"), "depth_clamp", "checkbox", _OPTIONS.depth_clamp, flag,
            **_attribute("depth_clamp"), applies=_counts, keys=(("D", N_("infinite far plane / depth clamp"), lambda v: not v),)),
    Setting("volumes", N_("volumes on the GPU"), "gpu_volumes", "checkbox", str(_OPTIONS.volumes), one_of(("cpu", "gpu")),
            **_attribute("volumes", str), to_widget=lambda v: v == "gpu", from_widget=lambda on, _: "gpu" if on else "cpu",
            applies=_counts, keys=(("G", N_("volumes on the CPU / GPU"), lambda v: "cpu" if v == "gpu" else "gpu"),)),
    Setting("scissor", N_("scissor the volumes"), "scissor_volumes", "checkbox", _OPTIONS.scissor, flag, **_attribute("scissor"),
            applies=_volumes),
    Setting("beside", N_("beside"), "compare", "combo", None, one_of(TECHNIQUES, nullable=True),
            get=lambda lab: None if lab.compare is None else str(lab.compare), set=lambda lab, v: lab.set_compare(v),
            choices=(None, *TECHNIQUES), labels=BESIDE_LABELS,
            keys=(("W", N_("next technique beside"), _cycle((None, *TECHNIQUES))),)),
    Setting("overlays", N_("Show"), "overlays", "checks", (), overlay_list,
            get=lambda lab: tuple(sorted(str(o) for o in lab.overlays)), set=_set_overlays, choices=tuple(Overlay),
            labels=OVERLAY_LABELS, applies=lambda lab: lab.technique != "none",
            keys=tuple((OVERLAY_KEYS[o], OVERLAY_ON_OFF[o], _toggle(o)) for o in Overlay)),
    Setting("shadowmap_size", N_("texels"), "map_size", "combo", _OPTIONS.shadowmap_size,
            lambda v: whole(cube_faces.MIN_SIZE, cube_faces.MAX_SIZE)(v), **_attribute("shadowmap_size", int),
            choices=SHADOWMAP_SIZES, labels={s: str(s) for s in SHADOWMAP_SIZES}, applies=_shadow_map, words=False),
    Setting("bias", N_("bias"), "bias", "slider", _OPTIONS.bias, number(0.0, 1.0), **_attribute("bias", float), limits=(0.0, 0.2),
            applies=_shadow_map, keys=(("[", N_("bias down"), lambda v: max(0.0, round(v - 0.005, 4))),
                                       ("]", N_("bias up"), lambda v: min(1.0, round(v + 0.005, 4))))),
    Setting("slope_bias", N_("slope"), "slope_bias", "slider", _OPTIONS.slope_bias, number(0.0, 10.0), **_attribute("slope_bias", float),
            limits=(0.0, 4.0), applies=_shadow_map),
    Setting("pcf", N_("PCF"), "pcf", "combo", _OPTIONS.pcf, one_of(PCF_KERNELS), **_attribute("pcf", int), choices=PCF_KERNELS,
            labels={k: str(k) for k in PCF_KERNELS}, applies=_shadow_map, words=False),
    Setting("map_room", N_("the room in the map"), "map_room", "checkbox", _OPTIONS.map_room, flag, **_attribute("map_room"),
            applies=_shadow_map),
    Setting("pass_view", N_("stop after pass"), "pass_view", "checkbox", False, flag, **_attribute("pass_view"),
            keys=(("K", N_("stop after a pass on/off"), lambda v: not v),)),
    Setting("pass", N_("pass"), "pass_view", "slider_int", 1, whole(1, 64),
            get=lambda lab: int(lab.pass_index) + 1, set=lambda lab, v: setattr(lab, "pass_index", v - 1), limits=(1, 4),
            applies=lambda lab: lab.pass_view, keys=((",", N_("previous pass"), lambda v: max(1, v - 1)),
                                                     (";", N_("next pass"), lambda v: min(64, v + 1)))),
    Setting("pass_buffer", N_("buffer"), "pass_view", "radio", "color", one_of(PASS_BUFFERS), **_method("pass_buffer", str),
            choices=PASS_BUFFERS, labels={"color": N_("colour"), "depth": N_("depth"), "stencil": N_("stencil")},
            applies=lambda lab: lab.pass_view),
    Setting("paused", N_("pause"), "pause", "toggle", False, flag, **_attribute("paused"), labels={False: N_("pause"), True: N_("play")},
            keys=(("Space", N_("pause / play"), lambda v: not v),)),
    Setting("speed", N_("speed"), "speed", "slider", 1.0, number(0.0, 10.0), **_attribute("speed", float), limits=(0.0, 3.0)),
    Setting("time", N_("time"), "time", None, 0.0, number(-MAX_TIME, MAX_TIME), **_attribute("time", float)),
    Setting("light", N_("light y"), "light", "slider", (0.0, 3.2, 0.0), point(LIGHT_LOW, LIGHT_HIGH),
            get=lambda lab: tuple(float(x) for x in np.asarray(lab.light)), set=lambda lab, v: lab.move_light(position=v),
            limits=(0.5, 8.5), to_widget=lambda v: v[1], from_widget=lambda y, v: (v[0], float(y), v[2]),
            keys=(("Up", N_("light up"), _light_y(0.25)), ("Down", N_("light down"), _light_y(-0.25)))),
    Setting("precision", N_("precision"), "precision", "slider_int", 24, whole(3, MAX_PRECISION), **_method("precision", int),
            limits=(3, 96), keys=(("+", N_("finer tori"), lambda v: min(96, v + 4)), ("-", N_("coarser tori"), lambda v: max(4, v - 4)))),
    Setting("mesh", N_("mesh"), "mesh", "combo", "tori", mesh, **_method("mesh", str), choices=MESH_NAMES,
            labels={m: m for m in MESH_NAMES}, to_widget=lambda v: v if v in MESH_NAMES else Path(v).name,
            from_widget=lambda label, current: current if label == Path(current).name else label, words=False),
    Setting("camera", N_("Camera"), "camera", "presets", {"preset": "overview"}, camera,
            get=_render_camera, set=lambda lab, v: lab.set_camera(v), choices=PRESETS,
            labels={"overview": N_("overview"), "inside": N_("eye inside")},
            keys=(("1", N_("overview"), lambda v: {"preset": "overview"}), ("2", N_("eye inside"), lambda v: {"preset": "inside"}))),
)

# -- the localisation lab -----------------------------------------------------------------------
def _set_theta_gist(lab, value) -> None:
    """Move theta_GIST (None: the one FAB-MAP* was trained with); retraining is the lab's own step."""
    if lab.ready:
        lab.theta_gist = lab.model_theta_gist if value is None else value


LOCALIZE_SETTINGS: tuple[Setting, ...] = (
    Setting("dataset", N_("dataset folder"), "source", "text", None, folder_or_none,
            get=lambda lab: None if lab.source is None else str(lab.source), set=lambda lab, v: lab.load(v)),
    Setting("method", N_("method"), "method", "radio", "fabmap-star", one_of(METHODS), **_attribute("method"),
            choices=METHODS, labels=METHOD_LABELS, keys=(("F", N_("FAB-MAP / FAB-MAP*"), _cycle(METHODS)),)),
    Setting("theta_fabmap", N_("theta_FABMAP"), "theta_fabmap", "slider", 0.4, number(0.0, 1.0),
            **_attribute("theta_fabmap", float), limits=(0.0, 1.0)),
    Setting("theta_gist", N_("theta_GIST"), "theta_gist", "slider", None, gist_threshold,
            get=lambda lab: lab.theta_gist if lab.theta_gist_changed() else None, set=_set_theta_gist),
    Setting("query", N_("query"), "step", "slider_int", 0, whole(0, 10**7), get=lambda lab: int(lab.index),
            set=lambda lab, v: lab.step(v - lab.index), keys=(("J", N_("previous query"), lambda v: max(0, v - 1)),
                                           ("L", N_("next query"), lambda v: v + 1))),
    Setting("tab", N_("tab"), "step", "tabs", "step", one_of(TABS), **_attribute("tab"),
            choices=TABS, labels={"step": N_("step through"), "evaluation": N_("evaluation")},
            keys=(("E", N_("step through / evaluation"), _cycle(TABS)),)),
    Setting("evaluation_tab", N_("evaluation tab"), "table", "tabs", "table", one_of(EVALUATION_TABS),
            **_attribute("evaluation_tab"), choices=EVALUATION_TABS,
            labels={"table": N_("table"), "reliability": N_("reliability")},
            keys=(("Y", N_("Table 2 / reliability"), _cycle(EVALUATION_TABS)),)),
)

SETTINGS = {"render": RENDER_SETTINGS, "localize": LOCALIZE_SETTINGS}


def setting(lab: str, key: str) -> Setting:
    return next(s for s in SETTINGS[lab] if s.key == key)


def defaults(lab: str) -> State:
    return State({s.key: s.default for s in SETTINGS[lab]})


def read_state(lab_name: str, lab) -> State:
    return State({s.key: s.get(lab) for s in SETTINGS[lab_name]})


def checked_state(lab_name: str, values: dict, where: str) -> State:
    """A lesson's part for one lab: every key known and checked; keys left out take their defaults."""
    if not isinstance(values, dict):
        raise ValueError(f"{where} must be a JSON object, got {type(values).__name__}")
    known = {s.key: s for s in SETTINGS[lab_name]}
    unknown = sorted(set(values) - set(known))
    if unknown:
        raise ValueError(f"{where} has unknown field(s) {', '.join(unknown)}: use {', '.join(known)}")
    state = defaults(lab_name)
    for key, value in values.items():
        try:
            state[key] = known[key].check(value)
        except ValueError as exc:
            raise ValueError(f"{where}.{key} {exc}") from None
    return state


def json_value(value):
    """A setting's value as JSON writes it (tuples as lists)."""
    if isinstance(value, tuple):
        return [json_value(v) for v in value]
    if isinstance(value, dict):
        return {k: json_value(v) for k, v in value.items()}
    return value
