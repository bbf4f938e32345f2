"""The localisation lab's Dear PyGui panel: step through the query run, see FAB-MAP's
answer, its probabilities and the route, and the precision/recall at the thresholds."""
from __future__ import annotations

from collections import OrderedDict
from concurrent.futures import Future, ThreadPoolExecutor
from pathlib import Path

import cv2
import dearpygui.dearpygui as dpg
import numpy as np

from visilab import colours
from visilab.colours import rgba
from visilab.files import write_image

from ..localization.choices import Posterior
from ..localization.dataset import read_image
from ..localization.methods import METHOD_LABELS, METHODS
from .calibration_text import translated_warning
from .capture import Recorder, picture_path
from .fonts import bind_mono
from .help_text import LOCALIZE_HELP
from .i18n import N_, tr
from .localize_lab import MAX_PLAY_RATE, VERDICTS, LocalizeLab, stage_text
from .shared_texture import SharedTexture
from .widgets import help_text, on, rgba_float, with_help

POSTERIOR_LABELS = {Posterior.PAPER: N_("the paper's p"), Posterior.CALIBRATED: N_("calibrated"), Posterior.HERE: N_("p(here)")}
TEXTURE_WIDTH = 320  # the images' textures; shown at whatever size the panel has room for
# The match plot's series, by their msgids: (marker, size, fill, outline)
MATCH_STYLES = {
    N_("correct places"): (dpg.mvPlotMarker_Square, 2, rgba(colours.TRUTH, 120), rgba(colours.TRUTH, 120)),
    N_("accepted, right"): (dpg.mvPlotMarker_Circle, 3, rgba(colours.RIGHT), rgba(colours.RIGHT)),
    N_("accepted, wrong"): (dpg.mvPlotMarker_Cross, 4, rgba(colours.WRONG), rgba(colours.WRONG)),
    N_("rejected, was right"): (dpg.mvPlotMarker_Circle, 3, (0, 0, 0, 0), rgba(colours.MISSED)),
    N_("rejected, was wrong"): (dpg.mvPlotMarker_Cross, 2.5, rgba(colours.WRONG, 110), rgba(colours.WRONG, 110)),
}
ROUTE_STYLES = {  # series label -> (marker or None for a line, size, colour)
    N_("map route"): (None, 2, colours.ROUTE),
    N_("truth"): (dpg.mvPlotMarker_Square, 5, colours.TRUTH),
    N_("chosen, right"): (dpg.mvPlotMarker_Circle, 6, colours.RIGHT),
    N_("chosen, wrong"): (dpg.mvPlotMarker_Cross, 7, colours.WRONG),
}


def load_picture(path: Path, width: int = TEXTURE_WIDTH) -> np.ndarray:
    """An image as (H, W, 3) RGB uint8, ``width`` wide, keeping its aspect."""
    image = read_image(path)[:, :, ::-1]
    height = max(1, round(image.shape[0] * width / image.shape[1]))
    return cv2.resize(image, (width, height), interpolation=cv2.INTER_AREA)


class PictureLoader:
    """:func:`load_picture`, with the frames a playing run shows next read ahead on a thread
    (a PNG takes 3 ms to decode here, and OpenCV lets go of the GIL meanwhile)."""

    def __init__(self, capacity: int = 16):
        self._pool = ThreadPoolExecutor(max_workers=1, thread_name_prefix="visilab-pictures")
        self._ahead: OrderedDict[Path, Future] = OrderedDict()
        self._capacity = capacity

    def load(self, path: Path) -> np.ndarray:
        ahead = self._ahead.pop(path, None)
        return ahead.result() if ahead is not None else load_picture(path)

    def read_ahead(self, paths) -> None:
        for path in paths:
            if path not in self._ahead:
                self._ahead[path] = self._pool.submit(load_picture, path)
        while len(self._ahead) > self._capacity:
            self._ahead.popitem(last=False)


class LocalizePanel:
    """The localisation lab in the study app: the step-through tab and the evaluation tab.

    It owns no state of the lab; its controls call :class:`LocalizeLab` through
    :func:`visilab.app.widgets.on` and :meth:`update` redraws what changed.
    """

    def __init__(self, lab: LocalizeLab, parent, texture_registry, size: tuple[int, int], font_scale: float = 1.0,
                 ctx=None):
        self.lab = lab
        self._registry = texture_registry
        self._ctx = ctx  # Dear PyGui's GL context, attached: the images are handed over in it
        self._scale = font_scale
        self._shown = None  # (study id, method, index, theta) last drawn
        self._texture_size = (TEXTURE_WIDTH, 240)
        self.size = size
        self.picture: np.ndarray | None = None  # query | chosen place, what "save picture" writes
        self.recorder = Recorder(fps=4.0, max_seconds=30.0, max_width=2 * TEXTURE_WIDTH)
        self._explain_window = self._explain_texture = None
        self.query_texture = self.place_texture = None
        self._pictures = PictureLoader()
        self._make_textures(self._texture_size)
        width = size[0]
        with dpg.group(parent=parent):
            self._source_row()
            self.status = dpg.add_text("", wrap=width - 10)
            self.bar = dpg.add_progress_bar(default_value=0.0, width=width - 20)
            with dpg.group(horizontal=True):
                self.method_radio = with_help(dpg.add_radio_button(
                    [METHOD_LABELS[m] for m in METHODS], horizontal=True, default_value=METHOD_LABELS[lab.method],
                    callback=on("method", self._on_method)), "method", LOCALIZE_HELP)
                self.theta_slider = with_help(dpg.add_slider_float(label="theta_FABMAP", width=int(150 * font_scale),
                                               default_value=lab.theta_fabmap, min_value=0.0, max_value=1.0,
                                               callback=on("theta_FABMAP", self._on_theta)), "theta_fabmap", LOCALIZE_HELP)
            with dpg.tab_bar(callback=on("tab", self._on_tab)) as self.tab_bar:
                with dpg.tab(label=tr("step through")) as step_tab:
                    self._step_tab(width)
                with dpg.tab(label=tr("evaluation")) as evaluation_tab:
                    self._evaluation_tab(width)
        self.tabs = {"step": step_tab, "evaluation": evaluation_tab}
        self.resize(size, force=True)

    def show_tab(self, name: str) -> None:
        self.lab.tab = name
        dpg.set_value(self.tab_bar, self.tabs[name])

    def _on_tab(self, tab) -> None:
        self.lab.tab = next((name for name, item in self.tabs.items() if item == tab), "step")

    def _on_evaluation_tab(self, tab) -> None:
        self.lab.evaluation_tab = next((name for name, item in self.evaluation_tabs.items() if item == tab), "table")

    def show_lab_state(self) -> None:
        """The method and theta_FABMAP controls show the lab's values (set from outside, by a lesson)."""
        dpg.set_value(self.method_radio, METHOD_LABELS[self.lab.method])
        dpg.set_value(self.theta_slider, self.lab.theta_fabmap)
        self.show_tab(self.lab.tab)
        dpg.set_value(self.evaluation_tab_bar, self.evaluation_tabs[self.lab.evaluation_tab])

    def current_tab(self) -> str:
        shown = dpg.get_value(self.tab_bar)
        return next((name for name, tab in self.tabs.items() if tab == shown), "step")

    # -- layout ----------------------------------------------------------------------
    def _source_row(self) -> None:
        with dpg.group(horizontal=True):
            with_help(dpg.add_button(label=tr("built-in library"), callback=on("built-in library", lambda _: self.lab.load(None))),
                      "source", LOCALIZE_HELP)
            self.folder = dpg.add_input_text(hint=tr("or a dataset folder (map/ and query/)"),
                                             width=max(120, min(int(420 * self._scale), self.size[0] - int(260 * self._scale))),
                                             on_enter=True, callback=on("dataset folder", lambda v: self.lab.load(v)))
            with_help(dpg.add_button(label=tr("load folder"), callback=on("load folder", lambda _: self._load_typed_folder())),
                      "source", LOCALIZE_HELP)

    def _step_tab(self, width: int) -> None:
        with dpg.group(horizontal=True):
            for label, control, delta in (("<", N_("step <"), -1), (">", N_("step >"), 1)):
                with_help(dpg.add_button(label=label, callback=on(control, lambda _, d=delta: self.lab.step(d))),
                          "step", LOCALIZE_HELP)
            self.play = with_help(dpg.add_button(label=tr("play"), callback=on("play", lambda _: self._toggle_play())),
                                  "step", LOCALIZE_HELP)
            with_help(dpg.add_slider_float(label=tr("/s"), width=int(70 * self._scale), min_value=1.0, max_value=MAX_PLAY_RATE,
                                           default_value=self.lab.play_rate, format="%.0f",
                                           callback=on("queries a second", lambda v: setattr(self.lab, "play_rate", float(v)))),
                      "play_rate", LOCALIZE_HELP)
            with_help(dpg.add_button(label=tr("explain"), callback=on("explain this match", lambda _: self.show_explanation())),
                      "explain", LOCALIZE_HELP)
            with_help(dpg.add_button(label=tr("save picture"), callback=on("save query picture", lambda _: self.save_picture())),
                      "save_picture", LOCALIZE_HELP)
            self.record_button = with_help(dpg.add_button(label=tr("record"), callback=on("record queries",
                                                                                       lambda _: self.toggle_record())),
                                           "record", LOCALIZE_HELP)
        with dpg.group(horizontal=True):
            self.slider = with_help(dpg.add_slider_int(label=tr("query"), width=width - int(290 * self._scale), min_value=0,
                                                       max_value=1, callback=on("query", lambda v: setattr(self.lab, "index", int(v)))),
                                    "step", LOCALIZE_HELP)
        with dpg.group(horizontal=True) as images:
            self.query_image = dpg.add_image(self.query_texture.tag)
            self.place_image = dpg.add_image(self.place_texture.tag)
        with_help(images, "images", LOCALIZE_HELP)
        with dpg.group() as answer_group:
            self.saved_text = dpg.add_text("")
            self.answer = dpg.add_text("", wrap=width - 10)
            self.context = dpg.add_text("", wrap=width - 10)
        self.answer_help = dpg.add_tooltip(answer_group)
        self.answer_help_text = dpg.add_text("", parent=self.answer_help, wrap=520)
        with dpg.group(horizontal=True):
            with dpg.group() as bars:
                with dpg.plot(no_menus=True, no_mouse_pos=True) as self.bars_plot:
                    dpg.add_plot_legend(location=dpg.mvPlot_Location_NorthEast)
                    self.bars_x = dpg.add_plot_axis(dpg.mvXAxis)
                    dpg.set_axis_limits(self.bars_x, -0.6, 5.6)
                    with dpg.plot_axis(dpg.mvYAxis, label="p") as self.bars_y:
                        self.right_bars = _styled_bars(tr("right place"), colours.RIGHT)
                        self.wrong_bars = _styled_bars(tr("wrong place"), colours.WRONG)
                        self.new_bar = _styled_bars(tr("new place"), colours.NEW_PLACE)
                    dpg.set_axis_limits(self.bars_y, 0, 1.05)
            with_help(bars, "bars", LOCALIZE_HELP)
            with dpg.group() as route:
                with dpg.plot(no_menus=True, no_mouse_pos=True) as self.route_plot:
                    dpg.add_plot_legend(location=dpg.mvPlot_Location_NorthEast, outside=True)
                    self.route_x = dpg.add_plot_axis(dpg.mvXAxis, label="x (m)")
                    with dpg.plot_axis(dpg.mvYAxis, label="y (m)") as self.route_y:
                        self.route_series = {label: _styled_series(tr(label), *style) for label, style in ROUTE_STYLES.items()}
                self.no_route = dpg.add_text(tr("This dataset has no poses.csv: no route to draw "
                                                "(correctness comes from matches.csv)."), show=False, wrap=300)
            with_help(route, "route", LOCALIZE_HELP)

    def _evaluation_tab(self, width: int) -> None:
        with dpg.group(horizontal=True):
            self.gist_slider = with_help(dpg.add_slider_float(label="theta_GIST", width=int(120 * self._scale), min_value=0.0,
                                                              max_value=1.0, callback=on("theta_GIST", self._on_theta_gist)),
                                         "theta_gist", LOCALIZE_HELP)
            with_help(dpg.add_button(label=tr("retrain FAB-MAP*"), callback=on("retrain", lambda _: self.lab.retrain())),
                      "retrain", LOCALIZE_HELP)
            with_help(dpg.add_button(label=tr("Chow-Liu tree"), callback=on("Chow-Liu tree", lambda _: self.show_tree())),
                      "tree", LOCALIZE_HELP)
        with dpg.group() as gist:
            with dpg.plot(no_menus=True, no_mouse_pos=True) as self.gist_plot:
                dpg.add_plot_legend(location=dpg.mvPlot_Location_East, outside=True)
                self.gist_x = dpg.add_plot_axis(dpg.mvXAxis, label=tr("map frame"))
                with dpg.plot_axis(dpg.mvYAxis, label=tr("GIST distance")) as self.gist_y:
                    self.gist_line = _styled_series(tr("to previous frame"), None, 1, colours.ROUTE)
                    self.gist_dropped = _styled_series(tr("dropped (a repeat)"), dpg.mvPlotMarker_Cross, 3, colours.DROPPED)
                    self.gist_kept = _styled_series(tr("kept"), dpg.mvPlotMarker_Circle, 2, colours.KEPT)
                    self.gist_threshold = _styled_series("theta_GIST", None, 2, colours.THRESHOLD)
        with_help(gist, "gist", LOCALIZE_HELP)
        with dpg.group(horizontal=True):
            with dpg.group() as pr:
                with dpg.plot(no_menus=True, no_mouse_pos=True) as self.pr_plot:
                    # The methods only: with the dots' entries too the row ran past half a 1280 px window
                    # (the plot's help says what a dot is).
                    dpg.add_plot_legend(location=dpg.mvPlot_Location_South, outside=True, horizontal=True)
                    pr_x = dpg.add_plot_axis(dpg.mvXAxis, label=tr("recall"))
                    dpg.set_axis_limits(pr_x, 0, 1.02)
                    with dpg.plot_axis(dpg.mvYAxis, label=tr("precision")) as self.pr_y:
                        self.pr_lines = {m: _styled_series(METHOD_LABELS[m], None, 2, colours.METHODS[m]) for m in METHODS}
                        self.pr_points = {m: _styled_series(f"##{m} at theta_FABMAP", dpg.mvPlotMarker_Circle, 6,
                                                            colours.METHODS[m]) for m in METHODS}  # ##: no legend entry
                    dpg.set_axis_limits(self.pr_y, 0, 1.02)
            with_help(pr, "pr", LOCALIZE_HELP)
            with dpg.tab_bar(callback=on("evaluation tab", self._on_evaluation_tab)) as self.evaluation_tab_bar:
                with dpg.tab(label=tr("table")) as table_tab:
                    # "recall / precision" and "%" in the caption, not in each column and cell: half a
                    # 1280 px window at font scale 1.5 has no room for them in the monospaced font.
                    self.table_caption = dpg.add_text(tr("the paper's Table 2 (recall / precision, %), on the paper's "
                                                         "posterior p"), wrap=width // 2)
                    with dpg.table(header_row=True, borders_innerH=True, policy=dpg.mvTable_SizingStretchProp) as self.table:
                        bind_mono(self.table)
                        dpg.add_table_column(label="theta", init_width_or_weight=0.5)
                        for method in METHODS:
                            dpg.add_table_column(label=METHOD_LABELS[method])
                with_help(table_tab, "table", LOCALIZE_HELP)
                with dpg.tab(label=tr("reliability")) as reliability_tab:
                    self.ece_text = dpg.add_text("", wrap=width // 2)  # the fall-back line is long
                    with dpg.plot(no_menus=True, no_mouse_pos=True) as self.reliability_plot:
                        dpg.add_plot_legend(location=dpg.mvPlot_Location_South, outside=True, horizontal=True)
                        x_axis = dpg.add_plot_axis(dpg.mvXAxis, label=tr("p of the best place (bin)"))
                        dpg.set_axis_limits(x_axis, 0, 1)
                        with dpg.plot_axis(dpg.mvYAxis, label=tr("share right")) as y_axis:
                            self.reliability_bars = {p: _styled_bars(tr(POSTERIOR_LABELS[p]), colours.POSTERIORS[p])
                                                     for p in Posterior}
                            self.reliability_diagonal = _styled_series(tr("calibrated (p = share right)"), None, 1,
                                                                       colours.ROUTE)
                            dpg.set_value(self.reliability_diagonal, [[0, 1], [0, 1]])
                        dpg.set_axis_limits(y_axis, 0, 1.05)
                    self.reliability_counts = dpg.add_text("", wrap=width // 2)
                with_help(reliability_tab, "reliability", LOCALIZE_HELP)
        self.evaluation_tabs = {"table": table_tab, "reliability": reliability_tab}
        with dpg.group() as matches:
            self.match_summary = dpg.add_text("", wrap=width - 10)
            with dpg.plot(no_menus=True, no_mouse_pos=True) as self.match_plot:
                dpg.add_plot_legend(location=dpg.mvPlot_Location_East, outside=True)  # off the bands
                self.match_x = dpg.add_plot_axis(dpg.mvXAxis, label=tr("query frame"))
                with dpg.plot_axis(dpg.mvYAxis, label=tr("map frame")) as self.match_y:  # short: the plot is low
                    self.match_series = {label: _styled_scatter(tr(label), *style) for label, style in MATCH_STYLES.items()}
                self.match_cursor = dpg.add_drag_line(vertical=True, default_value=0.0, color=(255, 255, 255, 120),
                                                      no_inputs=True)
        with_help(matches, "matches", LOCALIZE_HELP)

    def resize(self, size: tuple[int, int], force: bool = False) -> None:
        """Images and plots grow with the panel (``size`` in pixels)."""
        if tuple(size) == tuple(self.size) and not force:
            return
        self.size = width, height = size
        header = int(130 * self._scale)  # source row, status, bar, method, tabs
        half = width // 2 - 12
        # Step tab: the two images side by side at the texture's aspect, then the answer, then the plots;
        # its own rows (step controls, query slider, three lines of answer) take about 130 px more.
        room = height - header - int(140 * self._scale)
        aspect = self._texture_size[1] / self._texture_size[0]
        image_w = max(120, min(half, int(room * 0.52 / aspect)))
        image_h = int(image_w * aspect)
        for image in (self.query_image, self.place_image):
            dpg.configure_item(image, width=image_w, height=image_h)
        plots = max(120, room - image_h)
        dpg.configure_item(self.bars_plot, width=half, height=plots)
        dpg.configure_item(self.route_plot, width=half, height=plots)
        for text in (self.answer, self.context, self.status, self.match_summary):
            dpg.configure_item(text, wrap=width - 10)
        dpg.configure_item(self.bar, width=width - 20)
        dpg.configure_item(self.slider, width=max(80, width - int(290 * self._scale)))
        # Evaluation tab: the GIST curve, PR curve beside the table, the match view.
        rest = height - header - int(60 * self._scale)
        # The middle row the most: the reliability diagram shares it with two lines of text above
        # and the counts below, and at 1280x800 it was left 60 px of plot.
        # Never lower than its axes and labels need (a projector's font scale on a small window):
        # the panel scrolls instead.
        middle = max(int(rest * 0.45), int(190 * self._scale))
        dpg.configure_item(self.gist_plot, width=width - 20, height=max(int(rest * 0.22), int(110 * self._scale)))
        dpg.configure_item(self.pr_plot, width=half, height=middle)
        dpg.configure_item(self.table, width=half)
        dpg.configure_item(self.reliability_plot, width=half, height=middle - int(60 * self._scale))
        for text in (self.ece_text, self.reliability_counts, self.table_caption):
            dpg.configure_item(text, wrap=half)
        dpg.configure_item(self.match_plot, width=width - 20, height=int(rest * 0.33) - int(20 * self._scale))
        route = self.lab.route() if self.lab.ready else {}
        if route:
            self._fit_route(route["route"])

    # -- callbacks ---------------------------------------------------------------------
    def _on_method(self, label) -> None:
        methods = {v: k for k, v in METHOD_LABELS.items()}
        if label not in methods:
            raise ValueError(tr("unknown method {label!r}").format(label=label))
        self.lab.method = methods[label]

    def _on_theta(self, value) -> None:
        self.lab.theta_fabmap = float(value)

    def _on_theta_gist(self, value) -> None:
        if self.lab.ready:
            self.lab.theta_gist = float(value)

    def _load_typed_folder(self) -> None:
        folder = dpg.get_value(self.folder).strip()
        if not folder:
            raise ValueError(tr("type a dataset folder (with map/ and query/) into the field first"))
        self.lab.load(folder)

    def _toggle_play(self) -> None:
        self.lab.playing = not self.lab.playing

    # -- every frame -------------------------------------------------------------------
    def update(self, seconds: float) -> None:
        """One GUI frame, ``seconds`` after the last (what "play" advances by)."""
        lab = self.lab
        self.query_texture.flush()  # a picture given before its texture existed
        self.place_texture.flush()
        lab.advance(seconds)
        if lab.error:
            dpg.set_value(self.status, tr("error: {message}").format(message=lab.error))
            dpg.configure_item(self.status, color=(255, 90, 90))
        elif lab.busy:
            dpg.set_value(self.status, f"{stage_text(lab.progress.stage)}... {100 * lab.progress.fraction:.0f}%")
            dpg.configure_item(self.status, color=(220, 220, 220))
        elif lab.ready:
            source = tr("built-in library") if lab.source is None else str(lab.source)
            dpg.set_value(self.status, tr("{source}: {frames} map frames, {queries} queries").format(
                source=source, frames=len(lab.study.map), queries=len(lab.study.queries)))
            dpg.configure_item(self.status, color=(220, 220, 220))
        dpg.set_value(self.bar, lab.progress.fraction if lab.busy else (1.0 if lab.ready else 0.0))
        dpg.configure_item(self.play, label=tr("pause") if lab.playing else tr("play"))
        if not lab.ready:
            return
        key = (id(lab.study), lab.method, lab.index, lab.theta_fabmap, lab.theta_gist)
        if key != self._shown:
            self._show(key[:1] != (self._shown or (None,))[:1])
            self._shown = key

    def _show(self, new_study: bool) -> None:
        lab = self.lab
        if new_study:
            self._new_study()
        dpg.set_value(self.slider, lab.index)
        answer = lab.current()
        query, place = self._set_picture(self.query_texture, answer.query_image), self._set_picture(self.place_texture,
                                                                                                     answer.place_image)
        self.picture = np.hstack([query, place])
        if lab.playing:  # the next queries' images, decoded while this one is shown
            ahead = range(lab.index + 1, min(lab.index + 4, len(lab.study.queries)))
            self._pictures.read_ahead(path for i in ahead for path in lab.image_paths(i))
        self.recorder.add(self.picture, 1 / self.recorder.fps)  # one clip frame a query shown
        method = METHOD_LABELS[lab.method]
        dpg.set_value(self.answer, tr("query {query} -> {method} chooses map frame {place}   p = {p:.3f}   "
                                      "p(here) = {here:.3f}   new place {new:.3f}")
                      .format(query=answer.query_image.name, method=method, place=answer.best_name, p=answer.probability,
                              here=answer.p_here, new=answer.new_place_probability))
        dpg.set_value(self.context, tr("{verdict} at theta_FABMAP {theta:.2f}: {why}").format(
            verdict=answer.verdict, theta=lab.theta_fabmap, why=answer.context()))
        dpg.configure_item(self.context, color=rgba(colours.RIGHT if answer.correct else colours.WRONG))
        dpg.set_value(self.answer_help_text, f"{answer.verdict}: {tr(VERDICTS[answer.verdict])}.\n\n"
                                             f"{help_text(LOCALIZE_HELP, 'verdicts')}\n\n{help_text(LOCALIZE_HELP, 'probability')}")
        self._show_bars(answer)
        route = lab.route()
        if route:
            dpg.set_value(self.route_series["truth"], [[route["query"][0]], [route["query"][1]]])
            chosen = [[route["chosen"][0]], [route["chosen"][1]]]
            dpg.set_value(self.route_series["chosen, right"], chosen if answer.correct else [[], []])
            dpg.set_value(self.route_series["chosen, wrong"], [[], []] if answer.correct else chosen)
        self._show_gist()
        self._show_matches(new_study)
        self._show_reliability()
        for method, (recall, precision, point) in lab.curves().items():
            dpg.set_value(self.pr_lines[method], [recall.tolist(), precision.tolist()])
            if point["recall"] is not None and point["precision"] is not None:
                dpg.set_value(self.pr_points[method], [[point["recall"]], [point["precision"]]])

    def _new_study(self) -> None:
        lab = self.lab
        dpg.configure_item(self.slider, max_value=len(lab.study.queries) - 1)
        distances = lab.gist_distances
        dpg.configure_item(self.gist_slider, max_value=float(distances.max()))
        dpg.set_value(self.gist_slider, lab.theta_gist)
        dpg.set_value(self.gist_line, [list(range(1, len(distances) + 1)), distances.tolist()])
        route = lab.route()
        dpg.configure_item(self.route_plot, show=bool(route))
        dpg.configure_item(self.no_route, show=not route)
        if route:
            xy = route["route"]
            dpg.set_value(self.route_series["map route"], [xy[:, 0].tolist(), xy[:, 1].tolist()])
            self._fit_route(xy)
        dpg.set_axis_limits(self.gist_x, 0, len(distances) + 1)
        dpg.set_axis_limits(self.gist_y, 0.0, 1.05 * float(distances.max()))
        first = load_picture(lab.study.queries.path(0))
        if (first.shape[1], first.shape[0]) != self._texture_size:  # the images' aspect: textures to match
            self._make_textures((first.shape[1], first.shape[0]))
        self.resize(self.size, force=True)
        self._fill_table()

    def show_explanation(self) -> None:
        """A window of its own: the query and the chosen place with their words, and the words that decided."""
        if not self.lab.ready:
            raise ValueError(tr("no study loaded yet"))
        explanation, picture = self.lab.explain()
        against = explanation.reference + (f" {explanation.reference_name}" if explanation.reference_name else "")
        self._picture_window(tr("Why {place}: log p(Z | best) - log p(Z | {against}) = {ratio:.2f}").format(
                                 place=explanation.best_name, against=against, ratio=explanation.log_likelihood_ratio),
                             picture,
                             tr("Each word's contribution to log p(Z | best) - log p(Z | reference), with its Chow-Liu "
                                "parent; they add up to the difference (visilab explain MODEL IMAGE --json lists every word)."))

    def show_tree(self) -> None:
        """A window of its own: the chosen method's Chow-Liu tree, its strongest edges as word patches."""
        if not self.lab.ready:
            raise ValueError(tr("no study loaded yet"))
        self._picture_window(tr("{method}: Chow-Liu tree").format(method=METHOD_LABELS[self.lab.method]),
                             self.lab.tree_picture(),
                             tr("Each edge joins a word to its parent in the tree, labelled with their mutual information "
                                "over the map's places: the words the tree says to expect together."))

    def _picture_window(self, title: str, picture: np.ndarray, caption: str) -> None:
        height, width = picture.shape[:2]
        if self._explain_window is not None and dpg.does_item_exist(self._explain_window):
            dpg.delete_item(self._explain_window)
        if self._explain_texture is not None:
            dpg.delete_item(self._explain_texture)
        # Static: uploaded once (a raw texture would be uploaded again every frame, shown or not).
        texture = self._explain_texture = dpg.add_static_texture(width, height, rgba_float(picture), parent=self._registry)
        scale = min(1.0, (self.size[0] * 2 - 60) / width, (self.size[1] - 80) / height)
        with dpg.window(label=title, pos=(20, 40), no_collapse=True) as self._explain_window:
            dpg.add_image(texture, width=int(width * scale), height=int(height * scale))
            dpg.add_text(caption, wrap=int(width * scale))

    def save_picture(self, path=None) -> Path:
        """The query and the chosen place side by side, as PNG (in the working folder unless ``path`` says)."""
        if self.picture is None:
            raise ValueError(tr("no query shown yet"))
        path = Path(path) if path else picture_path("query", ".png")
        write_image(path, self.picture)
        dpg.set_value(self.saved_text, tr("saved {path}").format(path=path))
        return path

    def toggle_record(self, path=None) -> Path | None:
        """Start recording the queries shown (play the run), or stop and write them as a GIF."""
        if not self.recorder.recording:
            self.recorder.start()
            if self.picture is not None:
                self.recorder.add(self.picture, 1 / self.recorder.fps)  # the query shown now is the first frame
            dpg.configure_item(self.record_button, label=tr("stop recording"))
            dpg.set_value(self.saved_text, tr("recording: play or step through the queries, then stop"))
            return None
        dpg.configure_item(self.record_button, label=tr("record"))
        path = self.recorder.stop(Path(path) if path else picture_path("queries", ".gif"))
        dpg.set_value(self.saved_text, tr("saved {path} ({count} queries)").format(path=path, count=len(self.recorder.frames)))
        return path

    def _fit_route(self, xy: np.ndarray) -> None:
        """The whole route with room at every edge, one metre as long across as up (the legend is outside)."""
        low, high = xy.min(axis=0), xy.max(axis=0)
        centre, half = (low + high) / 2, (high - low) / 2 + 0.05 * float(np.ptp(xy, axis=0).max()) + 0.3
        config = dpg.get_item_configuration(self.route_plot)
        width, height = max(1, config["width"] - 200), max(1, config["height"] - 60)  # the data area, roughly
        if half[0] / width < half[1] / height:
            half[0] = half[1] * width / height
        else:
            half[1] = half[0] * height / width
        dpg.set_axis_limits(self.route_x, float(centre[0] - half[0]), float(centre[0] + half[0]))
        dpg.set_axis_limits(self.route_y, float(centre[1] - half[1]), float(centre[1] + half[1]))

    def _make_textures(self, size: tuple[int, int]) -> None:
        """The query's and the place's textures at ``size`` (width, height); the images show them."""
        self._texture_size = size
        for name, image in (("query_texture", "query_image"), ("place_texture", "place_image")):
            old = getattr(self, name)
            setattr(self, name, SharedTexture(self._registry, size, self._ctx))
            if old is not None:
                dpg.configure_item(getattr(self, image), texture_tag=getattr(self, name).tag)
                old.release()

    def _set_picture(self, texture, path: Path) -> np.ndarray:
        """Show the image at ``path`` in ``texture``; returns it as shown, (H, W, 3) uint8."""
        picture = self._pictures.load(path)
        if (picture.shape[1], picture.shape[0]) != self._texture_size:  # a frame of another size: fit it
            picture = cv2.resize(picture, self._texture_size, interpolation=cv2.INTER_AREA)
        texture.show(picture)
        return picture

    def _show_bars(self, answer) -> None:
        top = answer.top
        right = [(i, c.probability) for i, c in enumerate(top) if c.correct]
        wrong = [(i, c.probability) for i, c in enumerate(top) if not c.correct]
        dpg.set_value(self.right_bars, [[i for i, _ in right], [p for _, p in right]])
        dpg.set_value(self.wrong_bars, [[i for i, _ in wrong], [p for _, p in wrong]])
        dpg.set_value(self.new_bar, [[len(top)], [answer.new_place_probability]])
        ticks = tuple((_short_name(c.name), i) for i, c in enumerate(top)) + ((tr("new"), len(top)),)
        dpg.set_axis_ticks(self.bars_x, ticks)

    def _show_gist(self) -> None:
        lab = self.lab
        kept = lab.kept_frames()
        frames = np.arange(1, len(lab.gist_distances) + 1)
        is_kept = np.isin(frames, kept)
        dpg.set_value(self.gist_kept, [frames[is_kept].tolist(), lab.gist_distances[is_kept].tolist()])
        dpg.set_value(self.gist_dropped, [frames[~is_kept].tolist(), lab.gist_distances[~is_kept].tolist()])
        dpg.set_value(self.gist_threshold, [[0, len(frames) + 1], [lab.theta_gist, lab.theta_gist]])
        # The count in the legend: as a line beside the buttons it ran past the panel's edge at 1280 px.
        dpg.configure_item(self.gist_kept, label=tr("kept: {kept} of {total}").format(kept=len(kept), total=len(lab.study.map)))

    def _show_reliability(self) -> None:
        """The chosen method's reliability diagrams, the paper's, the calibrated and p(here) side by side
        in each bin of p: the share of answers that are right."""
        evaluations = self.lab.view.evaluations
        for k, (posterior, evaluation) in enumerate(evaluations.items()):
            rows = [r for r in evaluation.calibration["bins"] if r["count"]]
            centres = [r["lo"] + (k + 0.5) * (r["hi"] - r["lo"]) / len(evaluations) for r in rows]
            dpg.set_value(self.reliability_bars[posterior], [centres, [r["accuracy"] for r in rows]])
            dpg.configure_item(self.reliability_bars[posterior], weight=0.09 / len(evaluations),
                               label=tr("{posterior} (ECE {ece:.3f})").format(posterior=tr(POSTERIOR_LABELS[posterior]),
                                                                             ece=evaluation.ece))
        localizer = self.lab.view.results.localizer
        tolerance = (f"{localizer.tolerance:g} m" if localizer.place_positions_ is not None
                     else tr("+-{frames} frames").format(frames=localizer.tolerance_frames))
        warning = f"\n{translated_warning(localizer.calibration_warning_)}" if localizer.calibration_warning_ else ""
        dpg.set_value(self.ece_text, tr("{method}: expected calibration error (0 is honest), p(here) within {tolerance}")
                      .format(method=METHOD_LABELS[self.lab.method], tolerance=tolerance) + warning)
        rows = [r for r in evaluations[Posterior.PAPER].calibration["bins"] if r["count"]]
        dpg.set_value(self.reliability_counts, tr("answers a bin of the paper's p: ") + ", ".join(
            f"{r['lo']:.1f}-{r['hi']:.1f}: {r['count']}" for r in rows))

    def _show_matches(self, new_study: bool) -> None:
        panel = self.lab.matches()
        right, wrong, rejected = panel.counts()
        dpg.set_value(self.match_summary, tr("{method} at theta_FABMAP {theta:.2f}: {right} right, {wrong} wrong, {rejected} rejected")
                      .format(method=panel.label, theta=panel.theta, right=right, wrong=wrong, rejected=rejected))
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
                    dpg.add_text("-" if recall is None or precision is None else f"{100 * recall:.1f} / {100 * precision:.1f}")


def _short_name(name: str) -> str:
    """A frame's file name short enough for a bar: ``000025.png`` -> ``25``, ``19.jpg`` -> ``19``."""
    stem = Path(name).stem
    return stem.lstrip("0") or "0" if stem.isdigit() else stem


def _styled_series(label: str, marker: int | None, size: float, colour) -> int:
    """A line (``marker`` None) or scatter series in one colour of the colour table."""
    if marker is None:
        series = dpg.add_line_series([], [], label=label)
        component = dpg.mvLineSeries
    else:
        series = dpg.add_scatter_series([], [], label=label)
        component = dpg.mvScatterSeries
    with dpg.theme() as theme, dpg.theme_component(component):
        dpg.add_theme_color(dpg.mvPlotCol_Line, rgba(colour), category=dpg.mvThemeCat_Plots)
        if marker is not None:
            dpg.add_theme_style(dpg.mvPlotStyleVar_Marker, marker, category=dpg.mvThemeCat_Plots)
            dpg.add_theme_style(dpg.mvPlotStyleVar_MarkerSize, size, category=dpg.mvThemeCat_Plots)
            dpg.add_theme_color(dpg.mvPlotCol_MarkerFill, rgba(colour), category=dpg.mvThemeCat_Plots)
            dpg.add_theme_color(dpg.mvPlotCol_MarkerOutline, rgba(colour), category=dpg.mvThemeCat_Plots)
        else:
            dpg.add_theme_style(dpg.mvPlotStyleVar_LineWeight, size, category=dpg.mvThemeCat_Plots)
    dpg.bind_item_theme(series, theme)
    return series


def _styled_bars(label: str, colour) -> int:
    series = dpg.add_bar_series([], [], weight=0.7, label=label)
    with dpg.theme() as theme, dpg.theme_component(dpg.mvBarSeries):
        dpg.add_theme_color(dpg.mvPlotCol_Fill, rgba(colour), category=dpg.mvThemeCat_Plots)
        dpg.add_theme_color(dpg.mvPlotCol_Line, rgba(colour), category=dpg.mvThemeCat_Plots)
    dpg.bind_item_theme(series, theme)
    return series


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
