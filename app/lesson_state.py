"""A lesson onto the labs and back: what ``visilab gui --lesson`` opens and "save lesson" writes.

Plain Python over :class:`RenderLab` and :class:`LocalizeLab` (no window), through the
settings of ``app/settings.py``: the localisation part waits for its data, so it is applied
when the study is ready.
"""
from __future__ import annotations

from .lessons import Lesson
from .localize_lab import LocalizeLab
from .render_lab import RenderLab
from .settings import RENDER_SETTINGS, State, defaults, read_state, setting


def apply_render(lab: RenderLab, state: State, fly_seconds: float = 0.0) -> None:
    """Put the rendering lab in ``state``; ``fly_seconds`` > 0 moves the camera there smoothly."""
    for item in RENDER_SETTINGS:
        if item.key == "camera" and fly_seconds > 0:
            lab.fly_to(state.camera, fly_seconds)
        else:
            item.set(lab, state[item.key])


def render_state(lab: RenderLab) -> State:
    return read_state("render", lab)


def apply_localize(lab: LocalizeLab, state: State) -> None:
    """Load the lesson's dataset (if another) and choose its method, thresholds and query once it is in."""
    for key in ("method", "theta_fabmap", "tab", "evaluation_tab"):  # the rest waits for the study (apply_pending_view)
        setting("localize", key).set(lab, state[key])
    lab.pending_view = state
    wanted = None if state.dataset is None else str(state.dataset)
    loaded = None if lab.source is None else str(lab.source)
    if not lab.ready or wanted != loaded:
        lab.load(state.dataset)
    else:
        lab.apply_pending_view()


def localize_state(lab: LocalizeLab) -> State:
    return read_state("localize", lab)


def current_lesson(render: RenderLab | None, localize: LocalizeLab | None, title: str, look_at: str) -> Lesson:
    return Lesson(title, look_at, render_state(render) if render is not None else defaults("render"),
                  localize_state(localize) if localize is not None else defaults("localize"))
