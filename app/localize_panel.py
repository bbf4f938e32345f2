"""The localisation lab's Dear PyGui panel: step through the query run, see FAB-MAP's
answer, its probabilities and the route, and the precision/recall at the thresholds."""
from __future__ import annotations

from pathlib import Path

import cv2
import dearpygui.dearpygui as dpg
import numpy as np

from visilab.app.help_text import LOCALIZE_HELP
from visilab.app.localize_lab import MAX_PLAY_RATE, LocalizeLab
from visilab.app.render_panel import rgba_float, with_help
from visilab.localization.dataset import read_image
from visilab.localization.pipeline import METHOD_LABELS, METHODS

THUMB = (240, 180)
# The match plot's series: (marker, size, fill, outline), as the CLI's match plot draws them.
RIGHT, WRONG, GREY, NONE = (26, 150, 65, 255), (215, 25, 28, 255), (150, 150, 150, 160), (0, 0, 0, 0)
MATCH_STYLES = {
    "correct places": (dpg.mvPlotMarker_Square, 2, GREY, GREY),
    "accepted, right": (dpg.mvPlotMarker_Circle, 3, RIGHT, RIGHT),
    "accepted, wrong": (dpg.mvPlotMarker_Cross, 4, WRONG, WRONG),
    "rejected, was right": (dpg.mvPlotMarker_Circle, 3, NONE, RIGHT),
    "rejected, was wrong": (dpg.mvPlotMarker_Cross, 2.5, WRONG, (215, 25, 28, 130)),
}


def thumbnail(path: Path) -> np.ndarray:
    """An image as (H, W, 3) RGB uint8 of size THUMB."""
    return cv2.resize(read_image(path)[:, :, ::-1], THUMB, interpolation=cv2.INTER_AREA)


class LocalizePanel:
    def __init__(self, lab: LocalizeLab, parent, texture_registry, width: int):
        self.lab = lab
        self._shown = None  # (study id, method, index, theta) last drawn
        blank = np.zeros(THUMB[0] * THUMB[1] * 4, np.float32)
        self.query_texture = dpg.add_raw_texture(*THUMB, blank, format=dpg.mvFormat_Float_rgba, parent=texture_registry)
        self.place_texture = dpg.add_raw_texture(*THUMB, blank, format=dpg.mvFormat_Float_rgba, parent=texture_registry)
        with dpg.group(parent=parent):
            self._source_row()
            self.status = dpg.add_text("")
            self.bar = dpg.add_progress_bar(default_value=0.0, width=width - 20)
            with dpg.group(horizontal=True):
                with_help(dpg.add_radio_button([METHOD_LABELS[m] for m in METHODS], horizontal=True,
                                               default_value=METHOD_LABELS[lab.method], callback=self._on_method),
                          "method", LOCALIZE_HELP)
                with_help(dpg.add_slider_float(label="theta_FABMAP", width=150, default_value=lab.theta_fabmap,
                                               min_value=0.0, max_value=1.0, callback=self._on_theta),
                          "theta_fabmap", LOCALIZE_HELP)
            with dpg.tab_bar() as self.tab_bar:
                with dpg.tab(label="step through") as step_tab:
                    self._step_tab(width)
                with dpg.tab(label="evaluation") as evaluation_tab:
                    self._evaluation_tab(width)
        self.tabs = {"step": step_tab, "evaluation": evaluation_tab}

    def show_tab(self, name: str) -> None:
        dpg.set_value(self.tab_bar, self.tabs[name])

    # -- layout ----------------------------------------------------------------------
    def _source_row(self) -> None:
        with dpg.group(horizontal=True):
            with_help(dpg.add_button(label="built-in library", callback=lambda: self.lab.load(None)), "source", LOCALIZE_HELP)
            self.folder = dpg.add_input_text(hint="or a dataset folder (map/ and query/)", width=260,
                                             on_enter=True, callback=lambda s, v: self.lab.load(v))
            with_help(dpg.add_button(label="load folder", callback=lambda: self.lab.load(dpg.get_value(self.folder))),
                      "source", LOCALIZE_HELP)

    def _step_tab(self, width: int) -> None:
        with dpg.group(horizontal=True):
            for label, delta in (("<", -1), (">", 1)):
                with_help(dpg.add_button(label=label, width=30, callback=lambda s, a, u: self.lab.step(u), user_data=delta),
                          "step", LOCALIZE_HELP)
            self.play = with_help(dpg.add_button(label="play", width=50, callback=self._toggle_play), "step", LOCALIZE_HELP)
            with_help(dpg.add_slider_float(label="/s", width=70, min_value=1.0, max_value=MAX_PLAY_RATE,
                                           default_value=self.lab.play_rate, format="%.0f",
                                           callback=lambda s, v: setattr(self.lab, "play_rate", float(v))),
                      "play_rate", LOCALIZE_HELP)
            self.slider = with_help(dpg.add_slider_int(label="query", width=width - 290, min_value=0, max_value=1,
                                                       callback=lambda s, v: setattr(self.lab, "index", v)),
                                    "step", LOCALIZE_HELP)
        with dpg.group(horizontal=True) as images:
            dpg.add_image(self.query_texture)
            dpg.add_image(self.place_texture)
        with_help(images, "images", LOCALIZE_HELP)
        self.answer = dpg.add_text("")
        with dpg.group(horizontal=True):
            with dpg.group() as bars:
                with dpg.plot(height=200, width=width // 2 - 16, no_menus=True, no_mouse_pos=True):
                    self.bars_x = dpg.add_plot_axis(dpg.mvXAxis)
                    dpg.set_axis_ticks(self.bars_x, (("1st", 0), ("2nd", 1), ("3rd", 2), ("4th", 3), ("5th", 4), ("new", 5)))
                    dpg.set_axis_limits(self.bars_x, -0.6, 5.6)
                    with dpg.plot_axis(dpg.mvYAxis, label="p") as self.bars_y:
                        self.bars = dpg.add_bar_series([], [], weight=0.7)
                        self.new_bar = dpg.add_bar_series([], [], weight=0.7, label="new place")
                    dpg.set_axis_limits(self.bars_y, 0, 1)
            with_help(bars, "bars", LOCALIZE_HELP)
            with dpg.group() as route:
                with dpg.plot(height=200, width=width // 2 - 16, no_menus=True, equal_aspects=True, no_mouse_pos=True):
                    dpg.add_plot_legend(location=dpg.mvPlot_Location_NorthEast)
                    self.route_x = dpg.add_plot_axis(dpg.mvXAxis, label="x (m)")
                    with dpg.plot_axis(dpg.mvYAxis, label="y (m)") as self.route_y:
                        self.route_line = dpg.add_line_series([], [], label="map route")
                        self.truth_point = dpg.add_scatter_series([], [], label="truth")
                        self.right_point = dpg.add_scatter_series([], [], label="chosen, right")
                        self.wrong_point = dpg.add_scatter_series([], [], label="chosen, wrong")
            with_help(route, "route", LOCALIZE_HELP)

    def _evaluation_tab(self, width: int) -> None:
        with dpg.group(horizontal=True):
            self.gist_slider = with_help(dpg.add_slider_float(label="theta_GIST", width=170, min_value=0.0, max_value=1.0,
                                                              callback=self._on_theta_gist), "theta_gist", LOCALIZE_HELP)
            with_help(dpg.add_button(label="retrain", callback=lambda: self.lab.retrain()), "retrain", LOCALIZE_HELP)
            self.kept = dpg.add_text("")
        with dpg.group() as gist:
            with dpg.plot(height=150, width=width - 20, no_menus=True, no_mouse_pos=True):
                dpg.add_plot_legend(location=dpg.mvPlot_Location_NorthEast)
                self.gist_x = dpg.add_plot_axis(dpg.mvXAxis, label="map frame")
                with dpg.plot_axis(dpg.mvYAxis, label="GIST distance") as self.gist_y:
                    self.gist_line = dpg.add_line_series([], [], label="to previous frame")
                    self.gist_kept = dpg.add_scatter_series([], [], label="kept")
                    with dpg.theme() as small_markers, dpg.theme_component(dpg.mvScatterSeries):
                        dpg.add_theme_style(dpg.mvPlotStyleVar_MarkerSize, 2, category=dpg.mvThemeCat_Plots)
                    dpg.bind_item_theme(self.gist_kept, small_markers)
                self.gist_threshold = dpg.add_drag_line(vertical=False, default_value=0.0, color=(255, 80, 80, 255),
                                                        no_inputs=True)
        with_help(gist, "gist", LOCALIZE_HELP)
        with dpg.group(horizontal=True):
            with dpg.group() as pr:
                with dpg.plot(height=230, width=width // 2 - 16, no_menus=True, no_mouse_pos=True):
                    dpg.add_plot_legend(location=dpg.mvPlot_Location_SouthWest)
                    pr_x = dpg.add_plot_axis(dpg.mvXAxis, label="recall")
                    dpg.set_axis_limits(pr_x, 0, 1.02)
                    with dpg.plot_axis(dpg.mvYAxis, label="precision") as self.pr_y:
                        self.pr_lines = {m: dpg.add_line_series([], [], label=METHOD_LABELS[m]) for m in METHODS}
                        self.pr_points = {m: dpg.add_scatter_series([], [], label=f"{METHOD_LABELS[m]} at theta_FABMAP")
                                          for m in METHODS}
                    dpg.set_axis_limits(self.pr_y, 0, 1.02)
            with_help(pr, "pr", LOCALIZE_HELP)
            with dpg.group() as table_group:
                with dpg.table(header_row=True, borders_innerH=True, width=width // 2 - 16) as self.table:
                    dpg.add_table_column(label="theta")
                    for method in METHODS:
                        dpg.add_table_column(label=f"{METHOD_LABELS[method]} R / P")
            with_help(table_group, "table", LOCALIZE_HELP)
        with dpg.group() as matches:
            self.match_summary = dpg.add_text("")
            with dpg.plot(height=220, width=width - 20, no_menus=True, no_mouse_pos=True):
                dpg.add_plot_legend(location=dpg.mvPlot_Location_East, outside=True)  # off the bands
                self.match_x = dpg.add_plot_axis(dpg.mvXAxis, label="query frame")
                with dpg.plot_axis(dpg.mvYAxis, label="map frame chosen") as self.match_y:
                    self.match_series = {label: _styled_scatter(label, *style) for label, style in MATCH_STYLES.items()}
                self.match_cursor = dpg.add_drag_line(vertical=True, default_value=0.0, color=(255, 255, 255, 120),
                                                      no_inputs=True)
        with_help(matches, "matches", LOCALIZE_HELP)

    # -- callbacks ---------------------------------------------------------------------
    def _on_method(self, sender, label) -> None:
        self.lab.method = {v: k for k, v in METHOD_LABELS.items()}[label]

    def _on_theta(self, sender, value) -> None:
        self.lab.theta_fabmap = float(value)

    def _on_theta_gist(self, sender, value) -> None:
        if self.lab.ready:
            self.lab.theta_gist = float(value)

    def _toggle_play(self) -> None:
        self.lab.playing = not self.lab.playing

    # -- every frame -------------------------------------------------------------------
    def update(self, seconds: float) -> None:
        """One GUI frame, ``seconds`` after the last (what "play" advances by)."""
        lab = self.lab
        lab.advance(seconds)
        if lab.error:
            dpg.set_value(self.status, f"error: {lab.error}")
            dpg.configure_item(self.status, color=(255, 90, 90))
        elif lab.busy:
            dpg.set_value(self.status, f"{lab.progress.stage}...")
            dpg.configure_item(self.status, color=(220, 220, 220))
        elif lab.ready:
            source = "built-in library" if lab.source is None else str(lab.source)
            dpg.set_value(self.status, f"{source}: {len(lab.study.map)} map frames, {len(lab.study.queries)} queries")
            dpg.configure_item(self.status, color=(220, 220, 220))
        dpg.set_value(self.bar, lab.progress.fraction if lab.busy else (1.0 if lab.ready else 0.0))
        dpg.configure_item(self.play, label="pause" if lab.playing else "play")
        if not lab.ready:
            return
        key = (id(lab.study), lab.method, lab.index, lab.theta_fabmap, lab.theta_gist)
        if key != self._shown:
            self._show(key[:1] != (self._shown or (None,))[:1])
            self._shown = key

    def _show(self, new_study: bool) -> None:
        lab = self.lab
        if new_study:
            dpg.configure_item(self.slider, max_value=len(lab.study.queries) - 1)
            distances = lab.gist_distances
            dpg.configure_item(self.gist_slider, max_value=float(distances.max()))
            dpg.set_value(self.gist_slider, lab.theta_gist)
            dpg.set_value(self.gist_line, [list(range(1, len(distances) + 1)), distances.tolist()])
            route = lab.route()
            if route:
                dpg.set_value(self.route_line, [route["route"][:, 0].tolist(), route["route"][:, 1].tolist()])
                dpg.fit_axis_data(self.route_x)
                dpg.fit_axis_data(self.route_y)
            dpg.fit_axis_data(self.gist_x)
            dpg.set_axis_limits(self.gist_y, 0.0, 1.05 * float(distances.max()))
            self._fill_table()
        dpg.set_value(self.slider, lab.index)
        answer = lab.current()
        dpg.set_value(self.query_texture, rgba_float(thumbnail(answer["query_image"])))
        dpg.set_value(self.place_texture, rgba_float(thumbnail(answer["place_image"])))
        dpg.set_value(self.answer, f"query {lab.index}: {answer['query_image'].name} -> place {answer['best_name']}  "
                                   f"p = {answer['probability']:.3f}  new place {answer['new_place_probability']:.3f}  "
                                   f"{answer['verdict']}")
        top = answer["top"]
        dpg.set_value(self.bars, [list(range(len(top))), [p for _, p in top]])
        dpg.set_value(self.new_bar, [[len(top)], [answer["new_place_probability"]]])
        route = lab.route()
        if route:
            dpg.set_value(self.truth_point, [[route["query"][0]], [route["query"][1]]])
            right = answer["correct"]
            chosen = [[route["chosen"][0]], [route["chosen"][1]]]
            dpg.set_value(self.right_point, chosen if right else [[], []])
            dpg.set_value(self.wrong_point, [[], []] if right else chosen)
        kept = lab.kept_frames()
        dpg.set_value(self.gist_kept, [kept[1:].tolist(), lab.gist_distances[kept[1:] - 1].tolist()])
        dpg.set_value(self.gist_threshold, lab.theta_gist)
        dpg.set_value(self.kept, f"FAB-MAP* keeps {len(kept)} of {len(lab.study.map)} map frames")
        self._show_matches(new_study)
        for method, (recall, precision, point) in lab.curves().items():
            dpg.set_value(self.pr_lines[method], [recall.tolist(), precision.tolist()])
            if point["recall"] is not None and point["precision"] is not None:
                dpg.set_value(self.pr_points[method], [[point["recall"]], [point["precision"]]])

    def _show_matches(self, new_study: bool) -> None:
        panel = self.lab.matches()
        dpg.set_value(self.match_summary, f"{panel.label} at theta_FABMAP {panel.theta:.2f}: {panel.summary()}")
        dpg.set_value(self.match_series["correct places"], [panel.truth[:, 0].tolist(), panel.truth[:, 1].tolist()])
        for label, mask in panel.groups().items():
            dpg.set_value(self.match_series[label],
                          [panel.query_frames[mask].tolist(), panel.chosen_frames[mask].tolist()])
        dpg.set_value(self.match_cursor, float(self.lab.index))
        if new_study:
            dpg.set_axis_limits(self.match_x, -0.5, panel.n_queries - 0.5)
            dpg.set_axis_limits(self.match_y, -0.5, panel.n_map_frames - 0.5)

    def _fill_table(self) -> None:
        dpg.delete_item(self.table, children_only=True, slot=1)
        for theta, *cells in self.lab.table():
            with dpg.table_row(parent=self.table):
                dpg.add_text(f"{theta:.1f}")
                for recall, precision in cells:
                    dpg.add_text("-" if recall is None or precision is None else f"{100 * recall:.1f}% / {100 * precision:.1f}%")


def _styled_scatter(label: str, marker: int, size: float, fill, outline) -> int:
    """A scatter series drawn with its own marker, size and colours."""
    series = dpg.add_scatter_series([], [], label=label)
    with dpg.theme() as theme, dpg.theme_component(dpg.mvScatterSeries):
        dpg.add_theme_style(dpg.mvPlotStyleVar_Marker, marker, category=dpg.mvThemeCat_Plots)
        dpg.add_theme_style(dpg.mvPlotStyleVar_MarkerSize, size, category=dpg.mvThemeCat_Plots)
        dpg.add_theme_color(dpg.mvPlotCol_MarkerFill, fill, category=dpg.mvThemeCat_Plots)
        dpg.add_theme_color(dpg.mvPlotCol_MarkerOutline, outline, category=dpg.mvThemeCat_Plots)
    dpg.bind_item_theme(series, theme)
    return series
