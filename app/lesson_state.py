"""A lesson onto the labs and back: what ``visilab gui --lesson`` opens and "save lesson" writes.

Plain Python over :class:`RenderLab` and :class:`LocalizeLab` (no window): the
localisation part waits for its data, so it is applied when the study is ready.
"""
from __future__ import annotations

from dataclasses import replace

import numpy as np

from ..renderer.camera import Camera
from .lessons import Lesson, LocalizeState, RenderState
from .localize_lab import LocalizeLab
from .render_lab import Orbit, RenderLab


def apply_render(lab: RenderLab, state: RenderState) -> None:
    """Put the rendering lab in ``state`` (technique, camera, time, mesh ...)."""
    lab.set_technique(state.technique)
    lab.caps = state.caps
    lab.overlays = set()
    for overlay in state.overlays:
        lab.toggle_overlay(overlay, True)
    lab.set_mesh(state.mesh)
    lab.set_precision(state.precision)
    lab.move_light(position=state.light)
    lab.time, lab.paused = state.time, state.paused
    lab.bias, lab.slope_bias, lab.pcf, lab.map_room = state.bias, state.slope_bias, state.pcf, state.map_room
    if state.preset is not None:
        lab.set_preset(state.preset)
    else:
        lab.preset, lab.orbit = None, Orbit.from_camera(Camera(eye=tuple(state.eye), target=tuple(state.target)))


def render_state(lab: RenderLab) -> RenderState:
    camera = lab.camera()
    free = lab.preset is None
    return RenderState(technique=str(lab.technique), caps=lab.caps, overlays=tuple(sorted(str(o) for o in lab.overlays)),
                       preset=lab.preset, eye=tuple(map(float, camera.eye)) if free else None,
                       target=tuple(map(float, camera.target)) if free else None, time=float(lab.time),
                       paused=lab.paused, mesh=lab.mesh, precision=lab.precision,
                       light=tuple(float(v) for v in np.asarray(lab.light)), bias=float(lab.bias),
                       slope_bias=float(lab.slope_bias), pcf=int(lab.pcf), map_room=lab.map_room)


def apply_localize(lab: LocalizeLab, state: LocalizeState) -> None:
    """Load the lesson's dataset (if another) and choose its method, thresholds and query once it is in."""
    lab.method, lab.theta_fabmap = state.method, state.theta_fabmap
    lab.pending_view = state
    wanted = None if state.dataset is None else str(state.dataset)
    loaded = None if lab.source is None else str(lab.source)
    if not lab.ready or wanted != loaded:
        lab.load(state.dataset)
    else:
        lab.apply_pending_view()


def localize_state(lab: LocalizeLab, tab: str) -> LocalizeState:
    return LocalizeState(dataset=None if lab.source is None else str(lab.source), method=lab.method,
                         theta_fabmap=float(lab.theta_fabmap), theta_gist=lab.theta_gist if lab.theta_gist_changed()
                         else None, query=int(lab.index), tab=tab)


def current_lesson(render: RenderLab | None, localize: LocalizeLab | None, tab: str, title: str, look_at: str) -> Lesson:
    lesson = Lesson(title=title, look_at=look_at)
    if render is not None:
        lesson = replace(lesson, render=render_state(render))
    if localize is not None:
        lesson = replace(lesson, localize=localize_state(localize, tab))
    return lesson
