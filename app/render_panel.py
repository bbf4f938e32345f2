"""The rendering lab's Dear PyGui panel: the live frame and the controls around it."""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import cv2
import dearpygui.dearpygui as dpg
import numpy as np

from visilab.files import write_image

from ..renderer.obj import SHIPPED_MESHES
from ..renderer.options import TECHNIQUES, VOLUME_TECHNIQUES, Overlay
from .capture import Recorder, picture_path
from .help_text import RENDER_HELP
from .live_scale import LiveScale, scaled
from .render_lab import PASS_BUFFERS, RenderLab
from .shared_texture import SharedTexture
from .widgets import TOOLTIP_DELAY, on, with_help

TECHNIQUE_LABELS = {"zpass": "z-pass", "zfail": "z-fail", "auto": "auto", "none": "none", "shadowmap": "shadow map"}
OVERLAY_LABELS = {Overlay.SILHOUETTES: "silhouettes", Overlay.VOLUMES: "volumes", Overlay.STENCIL: "stencil counts",
                  Overlay.SHADOWMAP: "the shadow map",
                  Overlay.SCISSOR: "scissor rectangles"}
CONTROLS_WIDTH = 250  # at font scale 1; the column scrolls instead of widening
SLIDER_WIDTH = 120
BELOW_PICTURE = 300  # room under the picture, side by side: counts, controls, passes (px at font scale 1)
COMPARE_NOTHING = "nothing"
MAX_ASPECT = 2.0  # wider pictures leave the room's walls as thin strips
PASS_COLUMNS = ("pass", "draws", "writes", "depth test", "stencil")


@dataclass(frozen=True)
class RenderLayout:
    """Where the panel's parts go in a panel of ``size`` pixels (see :func:`render_layout`)."""

    picture: tuple[int, int]
    controls_beside: bool  # True: controls in a column left of the picture; False: under it
    controls_height: int  # the scrolling controls column's height
    table_height: int


def render_layout(size: tuple[int, int], font_scale: float = 1.0) -> RenderLayout:
    """The picture takes the room that is left: a wide panel puts the controls beside it, a narrow one under it."""
    width, height = size
    controls = int(CONTROLS_WIDTH * font_scale)
    if width - controls >= 1.15 * height:  # a projector's single lab: controls at the left, picture beside
        table = int(110 + 80 * font_scale)  # the passes table scrolls past its first rows
        picture_height = height - table - int(75 * font_scale)
        picture = (min(width - controls - 24, int(MAX_ASPECT * picture_height)), picture_height)
        return RenderLayout(_even(picture), True, height - 16, table)
    picture = _even((width - 16, min((width - 16) * 3 // 4, height - int(BELOW_PICTURE * font_scale))))
    under = height - picture[1] - int(75 * font_scale)  # below the picture and its two lines of numbers
    return RenderLayout(picture, False, under, under - int(30 * font_scale))


def _even(size) -> tuple[int, int]:
    return max(160, int(size[0]) // 4 * 4), max(120, int(size[1]) // 4 * 4)


class RenderPanel:
    """The rendering lab in the study app: the picture, its numbers, the controls and the passes table.

    It owns no state of the lab: every control calls a :class:`RenderLab` method
    through :func:`visilab.app.widgets.on`, and :meth:`update` shows the lab each frame.
    """

    def __init__(self, lab: RenderLab, parent, texture_registry, size: tuple[int, int], font_scale: float = 1.0,
                 live_scale: LiveScale | None = None, ctx=None):
        self.lab = lab
        self.live_scale = live_scale or LiveScale(fixed=1.0)
        self._ctx = ctx  # Dear PyGui's GL context, attached: the lab renders in it and hands it the picture
        self._save_pending: Path | None = None  # "save picture" while drawn at a live scale: saved next frame
        self._registry = texture_registry
        self._font_scale = font_scale
        self._passes_shown = None
        self._last_mouse = None
        self._pressed_at, self._moved = None, 0.0  # where a press on the picture began, and how far it moved
        self.picture: np.ndarray | None = None
        self.recorder = Recorder()
        self.saved: str = ""  # what the last save wrote, shown under the buttons
        self.layout = render_layout(size, font_scale)
        lab.size = self.layout.picture  # the pixels rendered; the picture is shown at layout.picture
        self.texture = self._new_texture(lab.size)
        self.controls: dict[str, int] = {}  # name -> item, for enabling what applies
        controls_width = int(CONTROLS_WIDTH * font_scale)
        with dpg.group(parent=parent) as self.root:
            if self.layout.controls_beside:
                with dpg.group(horizontal=True):
                    self.controls_window = dpg.add_child_window(width=controls_width, height=self.layout.controls_height)
                    with dpg.group() as right:
                        self._picture(right)
                        self._passes_table(right)
            else:
                self._picture(self.root)
                with dpg.group(horizontal=True):
                    self.controls_window = dpg.add_child_window(width=controls_width, height=self.layout.controls_height)
                    with dpg.group() as right:
                        self._passes_table(right)
        self._controls(self.controls_window)
        with dpg.handler_registry():
            dpg.add_mouse_wheel_handler(callback=on("zoom (mouse wheel)", self._on_wheel))

    # -- layout ----------------------------------------------------------------------
    def _picture(self, parent) -> None:
        width, height = self.layout.picture
        self.image = with_help(dpg.add_image(self.texture.tag, width=width, height=height, parent=parent), "image",
                               RENDER_HELP)
        self.counts = dpg.add_text("", parent=parent, wrap=width)
        self.notes = dpg.add_text("", parent=parent, wrap=width, color=(255, 200, 90))
        self.probe_text = dpg.add_text("", parent=parent, wrap=width, color=(170, 210, 255))

    def _passes_table(self, parent) -> None:
        with dpg.group(parent=parent) as table_group:
            dpg.add_text("Passes of this frame")
            with dpg.child_window(height=self.layout.table_height, width=-1, border=False,
                                  horizontal_scrollbar=False) as self.table_window:
                with dpg.table(header_row=True, borders_innerH=True, borders_outerV=True, resizable=True,
                               policy=dpg.mvTable_SizingStretchProp) as self.table:
                    for column, weight in zip(PASS_COLUMNS, (1.3, 1.1, 0.9, 1.1, 2.6)):
                        dpg.add_table_column(label=column, init_width_or_weight=weight)
        with_help(table_group, "passes", RENDER_HELP)

    def _controls(self, parent) -> None:
        lab = self.lab
        slider = int(SLIDER_WIDTH * self._font_scale)
        dpg.push_container_stack(parent)
        dpg.add_text("Technique")
        self.controls["technique"] = with_help(dpg.add_radio_button(
            [TECHNIQUE_LABELS[t] for t in TECHNIQUES], default_value=TECHNIQUE_LABELS[lab.technique],
            callback=on("technique", lambda label: lab.set_technique(_technique_from_label(label)))), "technique", RENDER_HELP)
        self.controls["caps"] = with_help(dpg.add_checkbox(label="caps", default_value=lab.caps,
                                                           callback=on("caps", lambda v: setattr(lab, "caps", bool(v)))),
                                          "caps", RENDER_HELP)
        self.controls["volumes"] = with_help(dpg.add_checkbox(
            label="volumes on the GPU", default_value=lab.volumes == "gpu",
            callback=on("volumes on the GPU", lambda v: setattr(lab, "volumes", "gpu" if v else "cpu"))), "gpu_volumes", RENDER_HELP)
        self.controls["scissor"] = with_help(dpg.add_checkbox(
            label="scissor the volumes", default_value=lab.scissor,
            callback=on("scissor the volumes", lambda v: setattr(lab, "scissor", bool(v)))), "scissor_volumes", RENDER_HELP)
        self.controls["compare"] = with_help(dpg.add_combo(
            [COMPARE_NOTHING, *(TECHNIQUE_LABELS[t] for t in TECHNIQUES)], label="beside", width=slider,
            default_value=COMPARE_NOTHING if not lab.compare else TECHNIQUE_LABELS[lab.compare],
            callback=on("beside", lambda v: lab.set_compare(None if v == COMPARE_NOTHING else _technique_from_label(v)))),
            "compare", RENDER_HELP)
        with dpg.tree_node(label="shadow map", default_open=False) as self.controls["shadow map"]:
            self.controls["texels"] = with_help(dpg.add_combo(
                ["256", "512", "1024", "2048"], label="texels", width=slider, default_value=str(lab.shadowmap_size),
                callback=on("shadow map texels", lambda v: setattr(lab, "shadowmap_size", int(v)))), "map_size", RENDER_HELP)
            self.controls["bias"] = with_help(dpg.add_slider_float(
                label="bias", width=slider, default_value=lab.bias, min_value=0.0, max_value=0.2,
                callback=on("shadow map bias", lambda v: setattr(lab, "bias", float(v)))), "bias", RENDER_HELP)
            self.controls["slope"] = with_help(dpg.add_slider_float(
                label="slope", width=slider, default_value=lab.slope_bias, min_value=0.0, max_value=4.0,
                callback=on("shadow map slope bias", lambda v: setattr(lab, "slope_bias", float(v)))), "slope_bias", RENDER_HELP)
            self.controls["pcf"] = with_help(dpg.add_combo(
                ["1", "3", "5", "7"], label="PCF", width=slider, default_value=str(lab.pcf),
                callback=on("shadow map PCF", lambda v: setattr(lab, "pcf", int(v)))), "pcf", RENDER_HELP)
        with dpg.tree_node(label="pass by pass", default_open=False):
            self.controls["pass view"] = with_help(dpg.add_checkbox(
                label="stop after a pass", default_value=lab.pass_view,
                callback=on("stop after a pass", lambda v: setattr(lab, "pass_view", bool(v)))), "pass_view", RENDER_HELP)
            self.controls["pass"] = with_help(dpg.add_slider_int(
                label="pass", width=slider, min_value=1, max_value=4, default_value=lab.pass_index + 1,
                callback=on("pass", lambda v: setattr(lab, "pass_index", int(v) - 1))), "pass_view", RENDER_HELP)
            self.controls["buffer"] = with_help(dpg.add_radio_button(
                list(PASS_BUFFERS), horizontal=True, default_value=lab.pass_buffer,
                callback=on("buffer", lambda v: lab.set_pass_buffer(v))), "pass_view", RENDER_HELP)
        dpg.add_separator()
        dpg.add_text("Show")
        for name, label in OVERLAY_LABELS.items():
            # The overlay's name is bound now, as a default of the action (which takes only the value).
            self.controls[f"show {name}"] = with_help(dpg.add_checkbox(
                label=label, default_value=name in lab.overlays,
                callback=on(f"show {label}", lambda v, name=name: lab.toggle_overlay(name, bool(v)))), name, RENDER_HELP)
        dpg.add_separator()
        with dpg.group(horizontal=True):
            self.pause_button = with_help(dpg.add_button(label="pause", callback=on("pause", lambda _: self._toggle_pause())),
                                          "pause", RENDER_HELP)
            with_help(dpg.add_button(label="step", callback=on("step", lambda _: lab.step())), "step", RENDER_HELP)
        self.controls["speed"] = with_help(dpg.add_slider_float(
            label="speed", width=slider, default_value=lab.speed, min_value=0.0, max_value=3.0,
            callback=on("speed", lambda v: setattr(lab, "speed", float(v)))), "speed", RENDER_HELP)
        self.controls["light y"] = with_help(dpg.add_slider_float(
            label="light y", width=slider, default_value=float(lab.light[1]), min_value=0.5, max_value=8.5,
            callback=on("light y", lambda v: lab.move_light(position=[lab.light[0], float(v), lab.light[2]]))),
            "light", RENDER_HELP)
        self.controls["precision"] = with_help(dpg.add_slider_int(
            label="precision", width=slider, default_value=lab.precision, min_value=3, max_value=96,
            callback=on("precision", lambda v: lab.set_precision(int(v)))), "precision", RENDER_HELP)
        self.controls["mesh"] = with_help(dpg.add_combo(["tori", *SHIPPED_MESHES], label="mesh", width=slider, default_value=lab.mesh,
                                callback=on("mesh", lambda v: lab.set_mesh(v))), "mesh", RENDER_HELP)
        dpg.add_separator()
        dpg.add_text("Camera")
        with dpg.group(horizontal=True):
            with_help(dpg.add_button(label="overview", callback=on("camera overview", lambda _: lab.set_preset("overview"))),
                      "overview", RENDER_HELP)
            with_help(dpg.add_button(label="eye inside", callback=on("camera eye inside", lambda _: lab.set_preset("inside"))),
                      "inside", RENDER_HELP)
        dpg.add_separator()
        dpg.add_text("Pictures for slides")
        with dpg.group(horizontal=True):
            with_help(dpg.add_button(label="save picture", callback=on("save picture", lambda _: self.save_picture())),
                      "save_picture", RENDER_HELP)
            self.record_button = with_help(dpg.add_button(label="record", callback=on("record", lambda _: self.toggle_record())),
                                           "record", RENDER_HELP)
        self.saved_text = dpg.add_text("", wrap=int(CONTROLS_WIDTH * self._font_scale) - 16)
        dpg.add_separator()
        with dpg.group() as plot_group:  # plots take no tooltips; their group does
            with dpg.plot(height=int(100 * self._font_scale), width=-1, no_menus=True, no_box_select=True) as self.plot:
                self.x_axis = dpg.add_plot_axis(dpg.mvXAxis, no_tick_labels=True)
                with dpg.plot_axis(dpg.mvYAxis, label="ms") as self.y_axis:
                    self.series = dpg.add_line_series([], [])
        with_help(plot_group, "frame_time", RENDER_HELP)
        dpg.pop_container_stack()

    def show_lab_state(self) -> None:
        """Every control shows the lab's value (after the lab was set from outside, by a lesson)."""
        lab = self.lab
        values = {"technique": TECHNIQUE_LABELS[lab.technique], "caps": lab.caps, "volumes": lab.volumes == "gpu",
                  "compare": TECHNIQUE_LABELS[lab.compare] if lab.compare else COMPARE_NOTHING,
                  "texels": str(lab.shadowmap_size), "bias": lab.bias, "slope": lab.slope_bias, "pcf": str(lab.pcf),
                  "speed": lab.speed, "light y": float(lab.light[1]), "precision": lab.precision, "mesh": lab.mesh,
                  "pass view": lab.pass_view, "pass": lab.pass_index + 1, "buffer": lab.pass_buffer}
        values |= {f"show {name}": name in lab.overlays for name in OVERLAY_LABELS}
        for name, value in values.items():
            dpg.set_value(self.controls[name], value)
        dpg.configure_item(self.pause_button, label="play" if lab.paused else "pause")

    def resize(self, size: tuple[int, int]) -> None:
        """Lay the panel out for a panel of ``size`` (the window was resized)."""
        layout = render_layout(size, self._font_scale)
        if layout == self.layout:
            return
        self.layout = layout
        dpg.configure_item(self.controls_window, height=layout.controls_height)
        dpg.configure_item(self.table_window, height=layout.table_height)
        width, height = layout.picture
        self._render_at(layout.picture)
        dpg.configure_item(self.image, width=width, height=height)
        dpg.configure_item(self.counts, wrap=width)
        dpg.configure_item(self.notes, wrap=width)
        dpg.configure_item(self.probe_text, wrap=width)

    def _new_texture(self, size: tuple[int, int]) -> SharedTexture:
        return SharedTexture(self._registry, size, self._ctx)

    def _render_at(self, size: tuple[int, int]) -> None:
        """Render ``size`` pixels from now on (the image keeps its size on screen and scales them)."""
        if tuple(self.lab.size) == tuple(size):
            return
        self.lab.size = size
        old, self.texture = self.texture, self._new_texture(size)
        dpg.configure_item(self.image, texture_tag=self.texture.tag)
        old.release()

    def save_picture(self, path=None) -> Path:
        """The lab's picture alone (no controls), as PNG; in the working folder unless ``path`` says."""
        if self.picture is None:
            raise ValueError("no picture yet")
        path = Path(path) if path else picture_path("render", ".png")
        if tuple(self.lab.size) == self.layout.picture:
            self._write_picture(path, self.picture)
        else:  # drawn at a live scale: the next frame is drawn whole and saved (GL work: the GUI's thread)
            self._save_pending = path
        return path

    def _write_picture(self, path: Path, picture: np.ndarray) -> None:
        write_image(path, picture)
        self.saved = f"saved {path}"
        dpg.set_value(self.saved_text, self.saved)

    def toggle_record(self, path=None) -> Path | None:
        """Start recording the picture, or stop and write the clip (a GIF in the working folder)."""
        if not self.recorder.recording:
            self.recorder.start()
            dpg.configure_item(self.record_button, label="stop recording")
            dpg.set_value(self.saved_text, f"recording (at most {self.recorder.max_frames // self.recorder.fps:.0f} s)...")
            return None
        dpg.configure_item(self.record_button, label="record")
        path = self.recorder.stop(Path(path) if path else picture_path("render", ".gif"))
        self.saved = f"saved {path} ({len(self.recorder.frames)} frames)"
        dpg.set_value(self.saved_text, self.saved)
        return path

    def _toggle_pause(self) -> None:
        self.lab.paused = not self.lab.paused
        dpg.configure_item(self.pause_button, label="play" if self.lab.paused else "pause")

    def _on_wheel(self, delta) -> None:
        if dpg.is_item_hovered(self.image):
            self.lab.zoom(delta)

    def _poll_drag(self) -> None:
        """A drag on the picture orbits the camera; a click without moving probes the pixel."""
        mouse = dpg.get_mouse_pos(local=False)
        dragging = dpg.is_mouse_button_down(dpg.mvMouseButton_Left)
        if dragging and self._last_mouse is not None:
            sx, sy = self._to_rendered()
            self.lab.drag((mouse[0] - self._last_mouse[0]) * sx, (mouse[1] - self._last_mouse[1]) * sy)
            self._moved += abs(mouse[0] - self._last_mouse[0]) + abs(mouse[1] - self._last_mouse[1])
        elif dragging and dpg.is_item_hovered(self.image):
            self._pressed_at, self._moved = mouse, 0.0
        elif not dragging and self._pressed_at is not None:
            if self._moved < 3:
                self.probe_at(self._pressed_at)
            self._pressed_at = None
        self._last_mouse = mouse if dragging and (self._last_mouse is not None or dpg.is_item_hovered(self.image)) else None

    def probe_at(self, screen_point) -> None:
        """Probe the picture's pixel under ``screen_point`` (window coordinates) and show what the ray crosses."""
        x, y = dpg.get_item_rect_min(self.image)
        sx, sy = self._to_rendered()
        pixel = int((screen_point[0] - x) * sx), int((screen_point[1] - y) * sy)
        text = ""
        try:
            text = self.lab.probe(*pixel)
        finally:
            dpg.set_value(self.probe_text, text)

    # -- every frame -------------------------------------------------------------------
    def update(self, ctx, dt: float) -> None:
        """Advance, render, and show the new frame and its numbers."""
        self._poll_drag()
        self.lab.advance(dt)
        moving = not self.lab.paused or self._pressed_at is not None
        scale = 1.0 if self._save_pending is not None else self.live_scale.tick(moving)
        self._render_at(scaled(self.layout.picture, scale) if scale < 1 else self.layout.picture)
        self.picture = self.lab.render(ctx)  # (H, W, 3) uint8, at the live scale
        self.texture.show(self.picture)
        if self._save_pending is not None:
            path, self._save_pending = self._save_pending, None
            self._write_picture(path, self.picture)
        if self.recorder.recording:  # a clip's frames are all the picture's size on screen
            self.recorder.add(self._as_shown(self.picture), dt)
        frame = self.lab.last_frame
        stats = frame.stats
        lines = [f"t {self.lab.time:.2f} s   {stats.triangles} triangles   {stats.silhouette_edges} silhouette edges   "
                 f"frame {stats.frame_ms:.1f} ms"]
        if frame.mesh_health:
            lines.append(frame.mesh_health)
        if self.lab.disagreement is not None:
            lines.append(f"volumes and map disagree on {100 * self.lab.disagreement:.2f}% of pixels (magenta)")
        dpg.set_value(self.counts, "\n".join(lines))
        dpg.set_value(self.notes, "\n".join(self.lab.notes()))
        self._enable_what_applies()
        history = list(self.lab.frame_ms)
        dpg.set_value(self.series, [list(range(len(history))), history])
        dpg.set_axis_limits(self.x_axis, 0, self.lab.frame_ms.maxlen)
        dpg.set_axis_limits(self.y_axis, 0, max(10.0, 1.2 * max(history)))
        rows = self.lab.passes_table()
        if self.lab.pass_view:  # the pass shown is marked in its table
            dpg.configure_item(self.controls["pass"], max_value=len(rows))
            rows = [((">> " if i == self.lab.pass_index else "") + row[0], *row[1:]) for i, row in enumerate(rows)]
        if rows != self._passes_shown:
            dpg.delete_item(self.table, children_only=True, slot=1)
            for row, state in zip(rows, self.lab.last_frame.passes):
                with dpg.table_row(parent=self.table):
                    for column, cell in enumerate(row):
                        text = dpg.add_text(cell, wrap=0)  # wraps at the column's edge: no cell is cut
                        with dpg.tooltip(text, delay=TOOLTIP_DELAY["seconds"]):
                            dpg.add_text(state.purpose if column == 0 else cell, wrap=480)
            self._passes_shown = rows

    def _enable_what_applies(self) -> None:
        """Grey out the controls the current technique ignores (their notes say why)."""
        technique, volumes = self.lab.technique, self.lab.technique in VOLUME_TECHNIQUES
        shadow_map = technique == "shadowmap" or self.lab.compare == "shadowmap"
        compared = bool(self.lab.compare)
        states = {"caps": technique in ("zfail", "auto"), "volumes": volumes or compared, "scissor": volumes,
                  "show scissor": volumes,
                  "texels": shadow_map, "bias": shadow_map, "slope": shadow_map, "pcf": shadow_map,
                  "show silhouettes": technique != "none", "show volumes": volumes or compared,
                  "show stencil": volumes or compared, "show shadowmap": shadow_map}
        for name, enabled in states.items():
            dpg.configure_item(self.controls[name], enabled=enabled)

    def image_rect(self) -> list[int]:
        """Where the lab's picture is in the viewport: x, y, width, height."""
        x, y = dpg.get_item_rect_min(self.image)
        return [int(x), int(y), *self.layout.picture]

    def _as_shown(self, picture: np.ndarray) -> np.ndarray:
        width, height = self.layout.picture
        if picture.shape[:2] == (height, width):
            return picture
        return cv2.resize(picture, (width, height), interpolation=cv2.INTER_LINEAR)

    def _to_rendered(self) -> tuple[float, float]:
        """Rendered pixels per pixel on screen, across and down (1 at full resolution)."""
        return self.lab.size[0] / self.layout.picture[0], self.lab.size[1] / self.layout.picture[1]


def _technique_from_label(label: str) -> str:
    techniques = {v: k for k, v in TECHNIQUE_LABELS.items()}
    if label not in techniques:
        raise ValueError(f"unknown technique {label!r}")
    return techniques[label]
