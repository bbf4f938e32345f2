"""The rendering lab's Dear PyGui panel: the live frame and the controls around it."""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import cv2
import dearpygui.dearpygui as dpg
import numpy as np

from visilab.files import write_image

from .capture import Recorder, picture_path
from .fonts import pixel_size
from .help_text import RENDER_HELP
from .i18n import N_, tr
from .live_scale import LiveScale, scaled
from .render_lab import RenderLab
from .setting_widgets import add_control, enable, show
from .settings import RENDER_SETTINGS, setting
from .shared_texture import SharedTexture
from .widgets import TOOLTIP_DELAY, on, with_help

SECTION_COLOUR = (150, 200, 255)

CONTROLS_WIDTH = 250  # a controls column at font scale 1, beside the picture
NARROW_COLUMN = 190  # the least width of a column under the picture, at font scale 1
SLIDER_WIDTH = 110
MAX_ASPECT = 2.0  # wider pictures leave the room's walls as thin strips
MIN_PICTURE_HEIGHT = 200
PASS_COLUMNS = (N_("pass"), N_("draws"), N_("writes"), N_("depth"), N_("stencil"))
PASS_COLUMN_HELP = (N_("the pass, in the order drawn"), N_("what it draws"), N_("the buffers it writes"),
                    N_("its depth test and the faces it draws"),
                    N_("its stencil test, then what front (F) and back (B) faces add when the depth test passes or fails"))
# The controls in sections, in the order a lecture on hard shadows meets them. The first
# ones are on the lectures' path and always on screen; "more" holds the rest.
SECTIONS = (
    (N_("Technique"), ("technique", "caps", "depth_clamp", "beside")),
    (N_("Show"), ("overlays",)),
    (N_("Camera"), ("camera", "paused", "step")),
    (N_("Shadow map"), ("shadowmap_size", "bias", "slope_bias")),
    (N_("Pass by pass"), ("pass_view", "pass", "pass_buffer")),
)
MORE = ("pcf", "map_room", "volumes", "scissor", "speed", "light", "precision", "mesh", "pictures", "frame_time")
ON_PATH = tuple(key for _, keys in SECTIONS for key in keys)
# The words of the passes table (renderer/passes.py names them in English), marked for the catalog.
PASS_WORDS = (N_("ambient"), N_("volumes (zpass)"), N_("volumes (zfail)"), N_("lit"), N_("lit scene"), N_("light"),
              N_("volume overlay"), N_("silhouettes"), N_("lit (shadow map)"), N_("shadow map"), N_("scene"),
              N_("volumes"), N_("shadowmap_face"), N_("volume_overlay"), N_("colour"), N_("depth"), N_("none"),
              N_("less"), N_("lequal"), N_("equal"), N_("always"), N_("both faces"), N_("front faces"),
              N_("back faces"), N_("off"), N_("{face} {change} on {when}"))


def rows_of(key: str) -> int:
    """Lines a control takes (for the layout)."""
    if key == "paused":
        return 0  # beside step, on one line
    if key == "frame_time":
        return 5
    item = setting("render", key) if key not in ("step", "pictures") else None
    if item is not None and item.widget in ("radio", "checks", "presets"):
        return len(item.choices)
    return 2 if key == "pictures" else 1


@dataclass(frozen=True)
class RenderLayout:
    """Where the panel's parts go in a panel of ``size`` pixels (see :func:`render_layout`)."""

    picture: tuple[int, int]
    controls_beside: bool  # True: controls in columns left of the picture; False: under it
    columns: tuple[tuple[int, ...], ...]  # the sections (indices into SECTIONS) of each column
    column_width: int
    controls_height: int
    table_height: int  # 0: the passes table is in a tab beside the controls
    more_open: bool  # the "more" section starts open
    text_width: int  # where the lines under the picture wrap


FRAME_PADDING, ITEM_SPACING = (4, 2), (8, 3)  # the controls' style: tighter than Dear ImGui's (4, 3), (8, 4)


def line_height(font_scale: float) -> float:
    """A control's line in pixels: the font, its frame's padding, the spacing under it."""
    return pixel_size(font_scale) + 2 * FRAME_PADDING[1] + ITEM_SPACING[1] + 1


def _columns(count: int) -> tuple[tuple[int, ...], ...]:
    """SECTIONS in ``count`` columns, in order, the tallest as short as it can be."""
    heights = [1 + sum(rows_of(k) for k in keys) for _, keys in SECTIONS]
    best = None
    for cuts in _cut_points(len(SECTIONS), count):
        columns = tuple(tuple(range(a, b)) for a, b in zip((0, *cuts), (*cuts, len(SECTIONS))))
        tallest = max(sum(heights[i] for i in column) for column in columns)
        if best is None or tallest < best[0]:
            best = (tallest, columns)
    return best[1]


def _cut_points(n: int, count: int):
    if count == 1:
        yield ()
        return
    for first in range(1, n - count + 2):
        for rest in _cut_points(n - first, count - 1):
            yield (first, *(first + r for r in rest))


def column_rows(columns) -> int:
    heights = [1 + sum(rows_of(k) for k in keys) for _, keys in SECTIONS]
    return max(sum(heights[i] for i in column) for column in columns) + 1  # + the "more" header


def render_layout(size: tuple[int, int], font_scale: float = 1.0) -> RenderLayout:
    """The picture takes the room that is left: a wide panel puts the controls beside it, a narrow one
    under it, in as many columns as fit; every control on a lecture's path stays on screen."""
    width, height = size
    line = line_height(font_scale)
    text_lines = 3 * (pixel_size(font_scale) + 4) + 8  # the numbers under the picture and two lines of notes
    if width >= 1.6 * height:  # a projector's single lab: the controls in columns at the left
        for count in (1, 2, 3):
            columns = _columns(count)
            if column_rows(columns) * line + 9 * line <= height:  # room for "more" too
                break
        column = int(CONTROLS_WIDTH * font_scale)
        table = int(110 + 80 * font_scale)
        picture_height = height - table - text_lines - int(30 * font_scale)
        picture_width = min(width - count * (column + 8) - 24, int(MAX_ASPECT * picture_height))
        picture = _even((picture_width, picture_height))
        return RenderLayout(picture, True, columns, column, height - 16, table, True, picture[0])
    count = max(1, min(3, int((width - 16) // NARROW_COLUMN)))  # labels are short: three fit at 1.5 too
    columns = _columns(count)
    controls = int(column_rows(columns) * line) + 8
    tabs = int(24 * font_scale)
    picture_height = max(MIN_PICTURE_HEIGHT, height - controls - text_lines - tabs - 12)
    picture = _even((min(width - 16, int(MAX_ASPECT * picture_height)), min((width - 16) * 3 // 4, picture_height)))
    column = (width - 16) // count - 8
    return RenderLayout(picture, False, columns, column, controls, 0, False, width - 16)


_COMPACT = []


def compact_theme():
    """The controls' tighter spacing (made once per Dear PyGui context)."""
    if not _COMPACT or not dpg.does_item_exist(_COMPACT[0]):
        with dpg.theme() as theme, dpg.theme_component(dpg.mvAll):
            dpg.add_theme_style(dpg.mvStyleVar_FramePadding, *FRAME_PADDING)
            dpg.add_theme_style(dpg.mvStyleVar_ItemSpacing, *ITEM_SPACING)
        _COMPACT[:] = [theme]
    return _COMPACT[0]


def _even(size) -> tuple[int, int]:
    return max(160, int(size[0]) // 4 * 4), max(120, int(size[1]) // 4 * 4)


class RenderPanel:
    """The rendering lab in the study app: the picture, its numbers, the controls and the passes table.

    It owns no state of the lab: every control is made from the lab's settings
    (``app/settings.py``) and changes the lab through them, and :meth:`update` shows the
    lab each frame.
    """

    def __init__(self, lab: RenderLab, parent, texture_registry, size: tuple[int, int], font_scale: float = 1.0,
                 live_scale: LiveScale | None = None, ctx=None):
        self.lab = lab
        self.live_scale = live_scale or LiveScale(fixed=1.0)
        self._ctx = ctx  # Dear PyGui's GL context, attached: the lab renders in it and hands it the picture
        self._save_pending: Path | None = None  # "save picture" while drawn at a live scale: saved next frame
        self._registry = texture_registry
        self._font_scale = font_scale
        self._last_mouse = None
        self._pressed_at, self._moved = None, 0.0  # where a press on the picture began, and how far it moved
        self.picture: np.ndarray | None = None
        self.recorder = Recorder()
        self.saved: str = ""  # what the last save wrote, shown under the buttons
        self.layout = render_layout(size, font_scale)
        lab.size = self.layout.picture  # the pixels rendered; the picture is shown at layout.picture
        self.texture = self._new_texture(lab.size)
        self.root = dpg.add_group(parent=parent)
        self._build()
        with dpg.handler_registry():
            dpg.add_mouse_wheel_handler(callback=on("zoom (mouse wheel)", self._on_wheel))

    # -- layout ----------------------------------------------------------------------
    def _build(self) -> None:
        """The panel's widgets for ``self.layout``, under ``self.root``."""
        self.controls: dict[str, int] = {}  # setting key (or key.choice) -> item
        self._passes_shown = None
        dpg.push_container_stack(self.root)
        try:
            if self.layout.controls_beside:
                with dpg.group(horizontal=True):
                    self._control_columns()
                    with dpg.group():
                        self._picture()
                        self._passes_table()
            else:
                self._picture()
                with dpg.tab_bar():
                    with dpg.tab(label=tr("controls")):
                        with dpg.group(horizontal=True):
                            self._control_columns()
                    with dpg.tab(label=tr("passes of this frame")):
                        self._passes_table()
        finally:
            dpg.pop_container_stack()
        self.show_lab_state()

    def _picture(self) -> None:
        width, height = self.layout.picture
        self.image = with_help(dpg.add_image(self.texture.tag, width=width, height=height), "image", RENDER_HELP)
        wrap = max(width, self.layout.text_width)  # the lines may run past a narrow picture
        self.counts = dpg.add_text("", wrap=wrap)
        self.notes = dpg.add_text("", wrap=wrap, color=(255, 200, 90))
        self.probe_text = dpg.add_text("", wrap=wrap, color=(170, 210, 255))

    def _passes_table(self) -> None:
        with dpg.group() as table_group:
            if self.layout.table_height:
                dpg.add_text(tr("Passes of this frame"))
            with dpg.child_window(height=self.layout.table_height or -1, width=-1, border=False,
                                  horizontal_scrollbar=False) as self.table_window:
                self.table = dpg.add_table(header_row=True, borders_innerH=True, borders_outerV=True,
                                           policy=dpg.mvTable_SizingStretchProp)
        with_help(table_group, "passes", RENDER_HELP)

    def _control_columns(self) -> None:
        """The sections in the layout's columns; "more" (the rest of the settings) under the last."""
        width = self.layout.column_width
        for number, column in enumerate(self.layout.columns):
            with dpg.child_window(width=width, height=self.layout.controls_height, border=False, no_scrollbar=True,
                                  horizontal_scrollbar=False) as area:
                dpg.bind_item_theme(area, compact_theme())
                for index in column:
                    title, keys = SECTIONS[index]
                    dpg.add_text(tr(title), color=SECTION_COLOUR)
                    self._section(keys, width)
                if number == len(self.layout.columns) - 1:
                    with dpg.collapsing_header(label=tr("more"), default_open=self.layout.more_open) as self.more:
                        self._section(MORE, width)

    def _section(self, keys, width: int) -> None:
        slider = min(int(SLIDER_WIDTH * self._font_scale), width - int(60 * self._font_scale))
        for key in keys:
            if key == "paused":
                continue  # drawn with step, on one line
            if key == "step":
                with dpg.group(horizontal=True):
                    self.controls.update(add_control(setting("render", "paused"), self.lab, slider, RENDER_HELP))
                    self.controls["step"] = with_help(dpg.add_button(label=tr("step"), callback=on(
                        "step", lambda _: self.lab.step())), "step", RENDER_HELP)
            elif key == "pictures":
                self._pictures_row()
            elif key == "frame_time":
                self._frame_time_plot()
            else:
                self.controls.update(add_control(setting("render", key), self.lab, slider, RENDER_HELP))

    def _pictures_row(self) -> None:
        with dpg.group(horizontal=True):
            self.controls["save picture"] = with_help(dpg.add_button(
                label=tr("save picture"), callback=on("save picture", lambda _: self.save_picture())), "save_picture", RENDER_HELP)
            self.record_button = with_help(dpg.add_button(label=tr("record"), callback=on("record", lambda _: self.toggle_record())),
                                           "record", RENDER_HELP)
        self.saved_text = dpg.add_text(self.saved, wrap=self.layout.column_width - 16)

    def _frame_time_plot(self) -> None:
        with dpg.group() as plot_group:  # plots take no tooltips; their group does
            with dpg.plot(height=int(90 * self._font_scale), width=-1, no_menus=True, no_box_select=True):
                self.x_axis = dpg.add_plot_axis(dpg.mvXAxis, no_tick_labels=True)
                with dpg.plot_axis(dpg.mvYAxis, label="ms") as self.y_axis:
                    self.series = dpg.add_line_series([], [])
        with_help(plot_group, "frame_time", RENDER_HELP)

    def show_lab_state(self) -> None:
        """Every control shows the lab's value (after a lesson or a key changed it)."""
        for item in RENDER_SETTINGS:
            if item.widget is not None:
                show(item, self.controls, self.lab)
        dpg.configure_item(self.controls["pass"], max_value=max(1, len(self.lab.passes_table())))

    def resize(self, size: tuple[int, int]) -> None:
        """Lay the panel out for a panel of ``size`` (the window was resized)."""
        layout = render_layout(size, self._font_scale)
        if layout == self.layout:
            return
        self.layout = layout
        self._render_at(layout.picture)
        dpg.delete_item(self.root, children_only=True)
        self._build()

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
        self.saved = tr("saved {path}").format(path=path)
        dpg.set_value(self.saved_text, self.saved)

    def toggle_record(self, path=None) -> Path | None:
        """Start recording the picture, or stop and write the clip (a GIF in the working folder)."""
        if not self.recorder.recording:
            self.recorder.start()
            dpg.configure_item(self.record_button, label=tr("stop recording"))
            dpg.set_value(self.saved_text, tr("recording (at most {seconds:.0f} s)...").format(
                seconds=self.recorder.max_frames // self.recorder.fps))
            return None
        dpg.configure_item(self.record_button, label=tr("record"))
        path = self.recorder.stop(Path(path) if path else picture_path("render", ".gif"))
        self.saved = tr("saved {path} ({frames} frames)").format(path=path, frames=len(self.recorder.frames))
        dpg.set_value(self.saved_text, self.saved)
        return path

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
        lines = [tr("t {time:.2f} s   {triangles} triangles   {edges} silhouette edges   frame {ms:.1f} ms").format(
            time=self.lab.time, triangles=stats.triangles, edges=stats.silhouette_edges, ms=stats.frame_ms)]
        if frame.mesh_health:
            lines.append(frame.mesh_health)
        if self.lab.disagreement is not None:
            lines.append(tr("volumes and map disagree on {share:.2f}% of pixels (magenta)").format(
                share=100 * self.lab.disagreement))
        dpg.set_value(self.counts, "\n".join(lines))
        dpg.set_value(self.notes, "\n".join(tr(note) for note in self.lab.notes()))
        self._enable_what_applies()
        history = list(self.lab.frame_ms)
        dpg.set_value(self.series, [list(range(len(history))), history])
        dpg.set_axis_limits(self.x_axis, 0, self.lab.frame_ms.maxlen)
        dpg.set_axis_limits(self.y_axis, 0, max(10.0, 1.2 * max(history)))
        self._show_passes()

    def _show_passes(self) -> None:
        """The passes table, rebuilt when its rows change: columns as wide as their longest words need."""
        rows = self.lab.passes_table(tr)
        if self.lab.pass_view:  # the pass shown is marked in its table
            dpg.configure_item(self.controls["pass"], max_value=len(rows))
            rows = [((">> " if i == self.lab.pass_index else "") + row[0], *row[1:]) for i, row in enumerate(rows)]
        if rows == self._passes_shown:
            return
        dpg.delete_item(self.table, children_only=True)
        for column, head in enumerate(PASS_COLUMNS):
            # A column's share is its longest text's: words wrap between them, never inside one.
            weight = max(len(tr(head)), *(len(row[column]) for row in rows)) if rows else len(tr(head))
            dpg.add_table_column(label=tr(head), init_width_or_weight=float(weight), parent=self.table)
        for row, state in zip(rows, self.lab.last_frame.passes):
            with dpg.table_row(parent=self.table):
                for column, cell in enumerate(row):
                    text = dpg.add_text(cell, wrap=0)
                    with dpg.tooltip(text, delay=TOOLTIP_DELAY["seconds"]):
                        dpg.add_text(tr(state.purpose) if column == 0 else tr(PASS_COLUMN_HELP[column]) + ":\n" + cell,
                                     wrap=480)
        self._passes_shown = rows

    def _enable_what_applies(self) -> None:
        """Grey out the controls the current technique ignores (their notes say why)."""
        for item in RENDER_SETTINGS:
            if item.widget is not None:
                enable(item, self.controls, self.lab)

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
