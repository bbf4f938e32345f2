"""The rendering lab's Dear PyGui panel: the live frame and the controls around it."""
from __future__ import annotations

import dearpygui.dearpygui as dpg
import numpy as np

from visilab.app.help_text import RENDER_HELP
from visilab.app.render_lab import RenderLab
from visilab.renderer.obj import SHIPPED_MESHES
from visilab.renderer.passes import TECHNIQUES

TECHNIQUE_LABELS = {"zpass": "z-pass", "zfail": "z-fail", "auto": "auto", "none": "none", "shadowmap": "shadow map"}
CONTROLS_WIDTH = 230
SLIDER_WIDTH = 120


TOOLTIP_DELAY = {"seconds": 0.3}  # screenshot runs set it out of reach: no help popping up in pictures


def with_help(item, key: str, texts: dict = RENDER_HELP):
    with dpg.tooltip(item, delay=TOOLTIP_DELAY["seconds"]):
        dpg.add_text(texts[key])
    return item


def rgba_float(image: np.ndarray) -> np.ndarray:
    """(H, W, 3) uint8 to the flat float RGBA Dear PyGui's raw textures take."""
    rgba = np.empty(image.shape[:2] + (4,), np.float32)
    rgba[..., :3] = image
    rgba[..., :3] *= 1 / 255
    rgba[..., 3] = 1.0
    return rgba.reshape(-1)


class RenderPanel:
    def __init__(self, lab: RenderLab, parent, texture_registry):
        self.lab = lab
        self._registry = texture_registry
        self._passes_shown = None
        self._last_mouse = None
        width, height = lab.size
        self.texture = dpg.add_raw_texture(width, height, np.zeros(width * height * 4, np.float32),
                                           format=dpg.mvFormat_Float_rgba, parent=texture_registry)
        with dpg.group(horizontal=True, parent=parent):
            with dpg.group():
                self.image = with_help(dpg.add_image(self.texture), "image")
                self.counts = dpg.add_text("")
                with dpg.group() as plot_group:  # plots take no tooltips; their group does
                    with dpg.plot(height=110, width=width, no_menus=True, no_box_select=True) as self.plot:
                        self.x_axis = dpg.add_plot_axis(dpg.mvXAxis, no_tick_labels=True)
                        with dpg.plot_axis(dpg.mvYAxis, label="ms") as self.y_axis:
                            self.series = dpg.add_line_series([], [])
                with_help(plot_group, "frame_time")
            with dpg.group():
                self._controls()
        with dpg.group(parent=parent) as table_group:
            dpg.add_text("Passes of this frame")
            with dpg.table(header_row=True, borders_innerH=True, borders_outerV=True, resizable=True) as self.table:
                for column in ("pass", "draws", "writes", "depth test", "stencil"):
                    dpg.add_table_column(label=column)
        with_help(table_group, "passes")
        with dpg.handler_registry():
            dpg.add_mouse_wheel_handler(callback=self._on_wheel)

    def _controls(self) -> None:
        lab = self.lab
        dpg.add_text("Technique")
        with_help(dpg.add_radio_button([TECHNIQUE_LABELS[t] for t in TECHNIQUES], default_value=TECHNIQUE_LABELS[lab.technique],
                                       callback=lambda s, v: lab.set_technique(_technique_from_label(v))), "technique")
        with_help(dpg.add_checkbox(label="caps", default_value=lab.caps, callback=lambda s, v: setattr(lab, "caps", v)), "caps")
        with_help(dpg.add_checkbox(label="volumes on the GPU", default_value=lab.volumes == "gpu",
                                   callback=lambda s, v: setattr(lab, "volumes", "gpu" if v else "cpu")), "gpu_volumes")
        with_help(dpg.add_checkbox(label="compare with shadow map", default_value=lab.compare,
                                   callback=lambda s, v: setattr(lab, "compare", v)), "compare")
        with dpg.tree_node(label="shadow map", default_open=False):
            with_help(dpg.add_combo(["256", "512", "1024", "2048"], label="texels", width=SLIDER_WIDTH,
                                    default_value=str(lab.shadowmap_size),
                                    callback=lambda s, v: setattr(lab, "shadowmap_size", int(v))), "map_size")
            with_help(dpg.add_slider_float(label="bias", width=SLIDER_WIDTH, default_value=lab.bias, min_value=0.0,
                                           max_value=0.2, callback=lambda s, v: setattr(lab, "bias", v)), "bias")
            with_help(dpg.add_slider_float(label="slope", width=SLIDER_WIDTH, default_value=lab.slope_bias, min_value=0.0,
                                           max_value=4.0, callback=lambda s, v: setattr(lab, "slope_bias", v)), "slope_bias")
            with_help(dpg.add_combo(["1", "3", "5", "7"], label="PCF", width=SLIDER_WIDTH, default_value=str(lab.pcf),
                                    callback=lambda s, v: setattr(lab, "pcf", int(v))), "pcf")
        dpg.add_separator()
        dpg.add_text("Show")
        for name in ("silhouettes", "volumes", "stencil", "shadowmap"):
            label = {"stencil": "stencil counts", "shadowmap": "the shadow map"}.get(name, name)
            with_help(dpg.add_checkbox(label=label, default_value=name in lab.overlays,
                                       callback=lambda s, v, n=name: lab.toggle_overlay(n, v)), name)
        dpg.add_separator()
        with dpg.group(horizontal=True):
            self.pause_button = with_help(dpg.add_button(label="pause", width=60, callback=self._toggle_pause), "pause")
            with_help(dpg.add_button(label="step", width=60, callback=lambda: lab.step()), "step")
        with_help(dpg.add_slider_float(label="speed", width=SLIDER_WIDTH, default_value=lab.speed, min_value=0.0, max_value=3.0,
                                       callback=lambda s, v: setattr(lab, "speed", v)), "speed")
        with_help(dpg.add_slider_float(label="light y", width=SLIDER_WIDTH, default_value=float(lab.light[1]), min_value=0.5, max_value=8.5,
                                       callback=lambda s, v: lab.move_light(position=[lab.light[0], v, lab.light[2]])), "light")
        with_help(dpg.add_slider_int(label="precision", width=SLIDER_WIDTH, default_value=lab.precision, min_value=3, max_value=96,
                                     callback=lambda s, v: lab.set_precision(v)), "precision")
        with_help(dpg.add_combo(["tori", *SHIPPED_MESHES], label="mesh", width=SLIDER_WIDTH, default_value=lab.mesh,
                                callback=lambda s, v: lab.set_mesh(v)), "mesh")
        dpg.add_separator()
        dpg.add_text("Camera")
        with dpg.group(horizontal=True):
            with_help(dpg.add_button(label="overview", width=80, callback=lambda: lab.set_preset("overview")), "overview")
            with_help(dpg.add_button(label="eye inside", width=90, callback=lambda: lab.set_preset("inside")), "inside")

    def resize(self, size: tuple[int, int]) -> None:
        """Give the picture a new size (the window was resized)."""
        if tuple(size) == tuple(self.lab.size):
            return
        self.lab.size = tuple(size)
        old = self.texture
        self.texture = dpg.add_raw_texture(size[0], size[1], np.zeros(size[0] * size[1] * 4, np.float32),
                                           format=dpg.mvFormat_Float_rgba, parent=self._registry)
        dpg.configure_item(self.image, texture_tag=self.texture, width=size[0], height=size[1])
        dpg.configure_item(self.plot, width=size[0])
        dpg.delete_item(old)

    def _toggle_pause(self) -> None:
        self.lab.paused = not self.lab.paused
        dpg.configure_item(self.pause_button, label="play" if self.lab.paused else "pause")

    def _on_wheel(self, sender, delta) -> None:
        if dpg.is_item_hovered(self.image):
            self.lab.zoom(delta)

    def _poll_drag(self) -> None:
        mouse = dpg.get_mouse_pos(local=False)
        dragging = dpg.is_mouse_button_down(dpg.mvMouseButton_Left)
        if dragging and self._last_mouse is not None:
            self.lab.drag(mouse[0] - self._last_mouse[0], mouse[1] - self._last_mouse[1])
        self._last_mouse = mouse if dragging and (self._last_mouse is not None or dpg.is_item_hovered(self.image)) else None

    def update(self, ctx, dt: float) -> None:
        """Advance, render, and show the new frame and its numbers."""
        self._poll_drag()
        self.lab.advance(dt)
        dpg.set_value(self.texture, rgba_float(self.lab.render(ctx)))
        frame = self.lab.last_frame
        stats = frame.stats
        lines = [f"t {self.lab.time:.2f} s  {stats.triangles} triangles",
                 f"{stats.silhouette_edges} silhouette edges  frame {stats.frame_ms:.1f} ms"]
        if frame.mesh_health:
            lines.append(frame.mesh_health)
        if self.lab.disagreement is not None:
            lines.append(f"volumes and map disagree on {100 * self.lab.disagreement:.2f}% of pixels (magenta)")
        dpg.set_value(self.counts, "\n".join(lines))
        history = list(self.lab.frame_ms)
        dpg.set_value(self.series, [list(range(len(history))), history])
        dpg.set_axis_limits(self.x_axis, 0, self.lab.frame_ms.maxlen)
        dpg.set_axis_limits(self.y_axis, 0, max(10.0, 1.2 * max(history)))
        rows = self.lab.passes_table()
        if rows != self._passes_shown:
            dpg.delete_item(self.table, children_only=True, slot=1)
            for row, state in zip(rows, self.lab.last_frame.passes):
                with dpg.table_row(parent=self.table):
                    with dpg.tooltip(dpg.add_text(row[0]), delay=TOOLTIP_DELAY["seconds"]):  # the name explains the purpose
                        dpg.add_text(state.purpose)
                    for cell in row[1:]:
                        dpg.add_text(cell)
            self._passes_shown = rows

    def image_rect(self) -> list[int]:
        """Where the lab's picture is in the viewport: x, y, width, height."""
        x, y = dpg.get_item_rect_min(self.image)
        return [int(x), int(y), *self.lab.size]


def _technique_from_label(label: str) -> str:
    return {v: k for k, v in TECHNIQUE_LABELS.items()}[label]
