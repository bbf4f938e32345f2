"""The localisation lab's live state, without any window: data source, training in the
background, the query being studied, the thresholds, and what the panel plots.

Rendering the built-in library needs the GL context, which belongs to the GUI's
thread: that step runs on the main thread between GUI frames (``run_main_thread_work``
pumps the GUI from its progress callback). Training is CPU work and runs in a worker
thread, so the window stays responsive.
"""
from __future__ import annotations

import threading
import time
from dataclasses import dataclass, replace
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from ..localization.choices import Posterior
from ..localization.distinct import consecutive_distances, select_distinct
from ..localization.evaluation import DEFAULT_THRESHOLDS, correct_places, pr_table, summarize
from ..localization.match_plot import MatchPanel, match_panel
from ..localization.methods import METHOD_LABELS, METHODS
from .i18n import N_, tr

if TYPE_CHECKING:
    from ..localization.study import Study

PLAY_RATE = 4.0  # queries a second: slow enough to read each answer in front of a class
MAX_PLAY_RATE = 30.0
PUMP_EVERY_S = 0.1  # while the built-in library renders on the window's thread: the window at about 8 frames/s


@dataclass
class Progress:
    stage: str = ""
    fraction: float = 0.0


VERDICTS = {  # msgids: translated where shown
    "TP": N_("true positive: accepted, and the chosen place is right"),
    "FP": N_("false positive: accepted, but the chosen place is wrong"),
    "FN": N_("false negative: rejected (below theta_FABMAP), though the query's place is in the map"),
    "TN": N_("true negative: rejected, and the query's place is not in the map"),
}
# The localisation stack's progress stages: English there (the command line prints them),
# listed here as msgids so that the window shows them translated.
STAGES = (N_("rendering the built-in library"), N_("checking the folder against the cache"),
          N_("map features and GIST"), N_("query features"), N_("done"),
          N_("training FAB-MAP and FAB-MAP*: vocabulary, Chow-Liu tree, places"),
          N_("training FAB-MAP*: vocabulary, Chow-Liu tree, places"),
          N_("FAB-MAP and FAB-MAP*: localising the queries"), N_("FAB-MAP*: localising the queries"))


def stage_text(stage: str) -> str:
    """A progress stage in the language shown (an unlisted one stays as the stack said it)."""
    return tr(stage) if stage in STAGES else stage


@dataclass(frozen=True)
class Candidate:
    """One of the most probable places of a query."""

    name: str  # the map image of the place
    probability: float
    correct: bool  # within the tolerance of the query's true position (or listed in matches.csv)


@dataclass(frozen=True)
class QueryAnswer:
    """The query being studied, the method's answer for it, and what makes it right or wrong."""

    index: int
    query_image: Path
    place_image: Path
    best_name: str
    probability: float  # the best place's p by the model's posterior choice (the paper's by default)
    p_here: float  # the posterior mass within the tolerance of the best place
    new_place_probability: float
    top: tuple[Candidate, ...]  # best first
    accepted: bool  # probability >= theta_FABMAP
    correct: bool
    verdict: str  # TP, FP, FN or TN (VERDICTS)
    distance: float | None  # metres from the chosen place to the query's true position (poses only)
    tolerance: float | None  # metres (poses only)
    correct_names: tuple[str, ...]  # the map images that would have been right

    def context(self) -> str:
        """Why the verdict: the distance against the tolerance, or the frames that were right."""
        if self.distance is not None:
            text = (tr("{distance:.2f} m from the truth, within the {tolerance:g} m tolerance") if self.correct
                    else tr("{distance:.2f} m from the truth, outside the {tolerance:g} m tolerance"))
            return text.format(distance=self.distance, tolerance=self.tolerance)
        if not self.correct_names:
            return tr("no map frame is listed for this query: it is not in the map")
        shown = ", ".join(self.correct_names[:4]) + (" ..." if len(self.correct_names) > 4 else "")
        return (tr("listed in matches.csv {frames}") if self.correct else tr("matches.csv lists {frames}")).format(frames=shown)


class MethodView:
    """One method's answers, scored once (they change only when the study does)."""

    def __init__(self, study: Study, method: str, tolerance: float):
        self.results = study.methods[method]
        self.localizations = study.localizations(method)
        # Scored once here, with every correct place (the match view draws them);
        # Study.evaluate would rebuild the localizations and their scores.
        self.matches = match_panel(METHOD_LABELS[method], self.results.localizer, study.queries,
                                   self.localizations, tolerance)
        self.correct, self.in_map = self.matches.correct, self.matches.in_map
        self.correct_places = correct_places(self.results.localizer, study.queries, self.localizations, tolerance)
        # The paper's Table 2 is on the paper's posterior; the reliability tab shows all three.
        self.evaluations = {p: summarize(self.results.best_probability(p), self.correct, self.in_map) for p in Posterior}
        self.evaluation = self.evaluations[Posterior.PAPER]

    def operating_point(self, theta: float) -> dict:
        """Recall and precision when queries below ``theta`` are declared "not in the map"."""
        return pr_table(self.results.best_probability(), self.correct, self.in_map, [theta])[0]


class LocalizeLab:
    """The localisation lab's state: which study is loaded (or loading), the method and thresholds
    chosen, the query being studied, and what the panel draws of them.

    Loading and retraining run in a worker thread (``busy``, ``progress``); a failure is
    kept in ``error`` and the study shown stays as it was. Everything else is plain and
    synchronous, so tests drive it without a window.
    """

    def __init__(self, tolerance: float = 0.4):
        self.tolerance = tolerance
        self.method = "fabmap-star"
        self.theta_fabmap = 0.4
        self.theta_gist: float | None = None
        self.index = 0
        self.playing = False
        self.play_rate = PLAY_RATE  # queries a second while playing
        self._play_clock = 0.0  # seconds of play not yet turned into a step
        self.source: Path | None = None  # None: the built-in library
        self.study: Study | None = None
        self.error: str | None = None
        self.progress = Progress()
        self._worker: threading.Thread | None = None
        self._main_thread_work = None
        self._views: dict[str, MethodView] = {}
        self.gist_distances: np.ndarray | None = None
        self.tab = "step"  # the panel's tab shown: step or evaluation
        self.evaluation_tab = "table"  # and the evaluation tab's own: table or reliability
        self.pending_view = None  # a lesson's localisation settings, applied when its study is in
        self._model_theta_gist: float | None = None

    # -- loading -------------------------------------------------------------------------
    @property
    def busy(self) -> bool:
        return self._worker is not None or self._main_thread_work is not None

    def load(self, folder=None) -> None:
        """Start loading the built-in study (``folder=None``) or training on a dataset folder."""
        if self.busy:
            return
        source, self.error = (Path(folder) if folder else None), None
        self._start_worker(lambda: self._load_study(source), source)

    def _load_study(self, folder: Path | None) -> Study | None:
        """The worker's part of :meth:`load`; None when the built-in library must be rendered first
        (GL work: it is handed to the GUI's thread). The localisation stack is imported here, in
        the background, so that the window's first frame does not wait for it."""
        from ..localization.study import ensure_default_study, ensure_folder_study
        from ..localization.synthetic.cache import default_dataset_key, default_dataset_path, is_complete

        if folder is not None:
            return ensure_folder_study(folder, self._report)
        if not is_complete(default_dataset_path(), default_dataset_key()):
            self.progress = Progress("rendering the built-in library", 0.0)
            self._main_thread_work = self._render_default_library
            return None
        return ensure_default_study(self._report)[0]

    def retrain(self) -> None:
        """Train FAB-MAP* again with the slider's theta_GIST (FAB-MAP does not use it: it is kept)."""
        from ..localization.study import DEFAULT_TRAINING, build_study
        from ..localization.synthetic.cache import default_dataset_path

        if self.busy or not self.ready:
            return
        folder = self.source or default_dataset_path()
        training = dict(DEFAULT_TRAINING, gist_threshold=float(self.theta_gist))
        self.error, previous = None, self.study
        self._start_worker(lambda: build_study(folder, self._report, training, methods=("fabmap-star",), previous=previous),
                           self.source)

    def run_main_thread_work(self, pump) -> None:
        """Do pending GL work on this (the GUI's) thread, calling ``pump()`` now and then. The lab
        stays ``busy`` meanwhile: the window shows the work's progress, and nothing else starts."""
        work = self._main_thread_work
        if work is None:
            return
        try:
            work(pump)
        finally:
            self._main_thread_work = None

    def _render_default_library(self, pump) -> None:
        from ..localization.study import ensure_default_study, render_default_library

        pumped = [time.perf_counter()]

        def progress(stage, done, total):
            self._report(stage, done, total)
            if time.perf_counter() - pumped[0] >= PUMP_EVERY_S:  # a frame of the window now and then: it stays alive
                pump()
                pumped[0] = time.perf_counter()
        try:
            _, frames = render_default_library(progress)
        except Exception as exc:  # shown in the window; the app goes on
            self.error = tr("could not render the built-in library: {message}").format(message=exc)
            return
        self._start_worker(lambda: ensure_default_study(self._report, frames=frames)[0], None)

    def _start_worker(self, job, source: Path | None) -> None:
        """Run ``job`` (a study of ``source``) in the background; the study shown changes only if it succeeds."""
        def run():
            try:
                study = job()
                if study is not None:  # None: handed on (see _load_study)
                    self._set_study(study)  # scoring it may fail too (truth the map cannot match)
                    self.source = source
            except Exception as exc:  # a folder without images, a failed training: shown, never a crash
                self.error = str(exc)
                # A lesson's view is dropped with its failed retrain (else it retrains forever), and
                # theta_GIST is again the one of the FAB-MAP* still shown.
                self.pending_view, self.theta_gist = None, self._model_theta_gist
            finally:
                self._worker = None
        self._worker = threading.Thread(target=run, name="localization-training", daemon=True)
        self._worker.start()

    def _report(self, stage: str, done: int, total: int) -> None:
        self.progress = Progress(stage, done / total if total else 1.0)

    def _set_study(self, study: Study) -> None:
        # The GUI's thread reads these while this runs in the worker: ``study`` (what ``ready``
        # tests) is set last, once everything it shows is in place.
        self._views = {method: MethodView(study, method, self.tolerance) for method in METHODS}
        self.theta_gist = float(study.methods["fabmap-star"].localizer.gist_threshold_)
        self.index = min(self.index, len(study.queries) - 1)
        self._model_theta_gist = self.theta_gist
        self.gist_distances = consecutive_distances(study.map_gist)  # (M - 1,): between consecutive map frames
        self.study = study

    @property
    def model_theta_gist(self) -> float | None:
        """The theta_GIST FAB-MAP* was trained with."""
        return self._model_theta_gist

    def theta_gist_changed(self) -> bool:
        """Whether theta_GIST was moved from the one FAB-MAP* was trained with."""
        return self.ready and self.theta_gist != self._model_theta_gist

    def apply_pending_view(self) -> None:
        """A lesson's method, thresholds and query, on the study now loaded (theta_GIST retrains FAB-MAP*)."""
        view, self.pending_view = self.pending_view, None
        if view is None or not self.ready:
            return
        self.method, self.theta_fabmap = view.method, view.theta_fabmap
        self.index = int(np.clip(view.query, 0, len(self.study.queries) - 1))
        if view.theta_gist is not None and abs(view.theta_gist - self._model_theta_gist) > 1e-9:
            self.theta_gist = float(view.theta_gist)
            self.pending_view = view  # the query again once FAB-MAP* is retrained
            self.retrain()

    def wait(self, timeout: float | None = None) -> None:
        """Block until background work ends (tests and screenshot runs)."""
        worker = self._worker
        if worker is not None:
            worker.join(timeout)

    # -- stepping ------------------------------------------------------------------------
    @property
    def ready(self) -> bool:
        return self.study is not None

    def step(self, delta: int) -> None:
        if self.ready:
            self.index = int(np.clip(self.index + delta, 0, len(self.study.queries) - 1))

    def advance(self, seconds: float) -> None:
        """``seconds`` of "play": ``play_rate`` queries a second, stopping at the end."""
        if self.pending_view is not None and self.ready and not self.busy:
            self.apply_pending_view()  # a lesson's view, now that its study is in
        if not (self.playing and self.ready):
            self._play_clock = 0.0
            return
        self._play_clock += seconds * self.play_rate
        steps = int(self._play_clock + 1e-9)  # thirty 1/30 s frames at 4 a second sum to 3.9999...
        self._play_clock -= steps
        last = len(self.study.queries) - 1
        self.index = min(self.index + steps, last)
        if self.index == last:
            self.playing = False

    # -- what is shown -------------------------------------------------------------------
    @property
    def view(self) -> MethodView:
        return self._views[self.method]

    def image_paths(self, index: int) -> tuple[Path, Path]:
        """Query ``index``'s image and the image of the map frame the method chose for it."""
        localizer = self.view.results.localizer
        place_frame = int(localizer.place_frames_[self.view.localizations[index].best_place])
        return self.study.queries.path(index), self.study.map.path(place_frame)

    def current(self) -> QueryAnswer:
        """The query being studied and the method's answer for it."""
        view, study, i = self.view, self.study, self.index
        answer = view.localizations[i]
        localizer = view.results.localizer
        accepted = answer.probability >= self.theta_fabmap
        correct = bool(view.correct[i])
        right = set(view.correct_places[i].tolist())
        query_image, place_image = self.image_paths(i)
        distance = None
        if study.queries.positions is not None and localizer.place_positions_ is not None:
            distance = float(np.linalg.norm(localizer.place_positions_[answer.best_place] - study.queries.positions[i]))
        return QueryAnswer(
            index=i, query_image=query_image, place_image=place_image,
            best_name=answer.best_name, probability=answer.probability, p_here=answer.p_here,
            new_place_probability=answer.new_place_probability,
            top=tuple(Candidate(localizer.place_names_[p], prob, p in right) for p, prob in answer.top(5)),
            accepted=accepted, correct=correct,
            verdict=("TP" if correct else "FP") if accepted else ("FN" if view.in_map[i] else "TN"),
            distance=distance, tolerance=self.tolerance if distance is not None else None,
            correct_names=tuple(localizer.place_names_[p] for p in sorted(right)),
        )

    def explain(self) -> tuple[object, np.ndarray]:
        """Why the method chose its place for the current query: the words that moved the decision most
        (``visilab explain``), and the picture of both images with their words, as (H, W, 3) uint8."""
        from ..localization.dataset import read_image
        from ..localization.explain import explain_image, image_words
        from ..localization.explain_plot import explanation_figure
        from ..localization.figures import figure_rgb

        localizer = self.view.results.localizer
        query_path = self.study.queries.path(self.index)
        query = read_image(query_path)
        explanation, query_words = explain_image(localizer, query)
        place = read_image(self.study.map.folder / explanation.best_name)
        figure = explanation_figure(explanation, query, place, query_words, image_words(localizer, place),
                                    query_name=query_path.name)
        return explanation, figure_rgb(figure)

    def tree_picture(self, count: int = 12) -> np.ndarray:
        """The chosen method's Chow-Liu tree, its ``count`` strongest edges with a patch of each word
        (``visilab tree``), as (H, W, 3) uint8."""
        from ..localization.figures import figure_rgb
        from ..localization.tree_plot import strongest_edges, tree_figure, word_patches

        localizer = self.view.results.localizer
        edges = strongest_edges(localizer, count)
        patches = word_patches(localizer, self.study.map.folder, {w for e in edges for w in (e.word, e.parent)})
        title = tr("{method}: the Chow-Liu tree's strongest edges").format(method=METHOD_LABELS[self.method])
        return figure_rgb(tree_figure(edges, patches, title=title))

    def route(self) -> dict:
        """Map-frame positions (the route), and the current query's truth and chosen place (x, y)."""
        study = self.study
        if study.map.positions is None or study.queries.positions is None:
            return {}
        answer = self.view.localizations[self.index]
        places = self.view.results.localizer.place_positions_
        return {"route": study.map.positions[:, :2], "places": places[:, :2],
                "query": study.queries.positions[self.index, :2], "chosen": places[answer.best_place, :2]}

    def kept_frames(self) -> np.ndarray:
        """Map frames FAB-MAP* keeps at the current theta_GIST."""
        return select_distinct(self.study.map_gist, self.theta_gist)

    def table(self) -> list[tuple]:
        """(theta, recall and precision of each method) at the paper's thresholds."""
        rows = []
        tables = {m: self._views[m].evaluation.table for m in METHODS}
        for i, theta in enumerate(DEFAULT_THRESHOLDS):
            rows.append((theta, *[(tables[m][i]["recall"], tables[m][i]["precision"]) for m in METHODS]))
        return rows

    def matches(self) -> MatchPanel:
        """The current method's answers against the truth, accepted at the current theta_FABMAP."""
        return replace(self.view.matches, theta=self.theta_fabmap)

    def curves(self) -> dict:
        """Method -> (recall, precision) arrays of its PR curve, and its point at theta_FABMAP."""
        out = {}
        for method in METHODS:
            view = self._views[method]
            _, recall, precision = view.evaluation.curve
            out[method] = (recall, precision, view.operating_point(self.theta_fabmap))
        return out
