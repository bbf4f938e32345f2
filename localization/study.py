"""What the localisation lab shows: FAB-MAP and FAB-MAP* trained on one map traversal,
every query frame localised by both, and the built-in default of it cached once.

A dataset folder holds a ``map/`` and a ``query/`` traversal (the synthetic library's
layout). The default study is the synthetic library with both models trained on it,
built into the user's cache the first time and loaded afterwards; an interrupted
build is never loaded (see ``visilab.localization.synthetic.cache``).
"""
from __future__ import annotations

import hashlib
import json
import threading
import warnings
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from visilab.files import atomic_path, digest_file
from visilab.npz import read_npz

from . import pipeline
from .choices import Posterior
from .dataset import Traversal, load_traversal
from .evaluation import DEFAULT_THRESHOLDS, Evaluation, correctness, format_rows, summarize, unknown_map_images
from .frame_stream import FrameStream
from .model_io import FORMAT_VERSION, load_model, save_model
from .pipeline import METHODS, FabMapLocalizer, Frames, Localization, extract_frames
from .synthetic.cache import CacheWarning, default_dataset_key, default_dataset_path, ensure_cached, ensure_default_dataset, invalidate
from .threads import one_thread

# (map frames, query frames) as read and described: kept in memory so a retrain skips the images
FrameSets = tuple[Frames, Frames]

Progress = Callable[[str, int, int], None]  # (stage, done, total)
STUDY_VERSION = 4
DEFAULT_STUDY = "default-study"
DEFAULT_TRAINING = {"n_words": None, "features": "sift", "seed": 0, "gist_threshold": "auto"}
RESULTS_FILE = "results.npz"
CHUNK = 24  # images (or queries) per progress step


@dataclass
class MethodResults:
    """One method's model and its answer for every query frame.

    posteriors : ndarray of shape (Q, N + 1), float64: the paper's posterior, the N places, then
        the new place (float32 would round the confident answers to 1.0 and tie them)
    calibrated, here : ndarray of shape (Q,), float64
        Each answer's ``p_calibrated`` and ``p_here``.
    """

    localizer: FabMapLocalizer
    posteriors: np.ndarray
    calibrated: np.ndarray
    here: np.ndarray

    def localization(self, index: int, query: str) -> Localization:
        post = self.posteriors[index].astype(np.float64)
        best = int(np.argmax(post[:-1]))
        p = {Posterior.PAPER: float(post[best]), Posterior.CALIBRATED: float(self.calibrated[index]),
             Posterior.HERE: float(self.here[index])}
        return Localization(query, best, self.localizer.place_names_[best], p[self.localizer.posterior],
                            float(post[-1]), post, False, *p.values())

    def best_probability(self, posterior: str = Posterior.PAPER) -> np.ndarray:
        """Each answer's probability by ``posterior``, (Q,)."""
        return {Posterior.PAPER: self.posteriors[:, :-1].max(axis=1), Posterior.CALIBRATED: self.calibrated,
                Posterior.HERE: self.here}[Posterior.check(posterior, "posterior")]


@dataclass
class Study:
    map: Traversal
    queries: Traversal
    map_gist: np.ndarray  # (M, 512), every map frame, for the distinct-frame curve
    methods: dict  # method -> MethodResults
    frames: FrameSets | None = field(default=None, repr=False)  # None when loaded from disk

    def localizations(self, method: str) -> list[Localization]:
        results = self.methods[method]
        return [results.localization(i, name) for i, name in enumerate(self.queries.names)]

    def correctness(self, method: str, tolerance: float = 0.4) -> tuple[np.ndarray, np.ndarray]:
        return correctness(self.methods[method].localizer, self.queries, self.localizations(method), tolerance)

    def evaluate(self, method: str, tolerance: float = 0.4, thresholds=DEFAULT_THRESHOLDS,
                 posterior: str = Posterior.PAPER) -> Evaluation:
        """The paper's evaluation of ``method``, judging the probability ``posterior`` names."""
        correct, in_map = self.correctness(method, tolerance)
        return summarize(self.methods[method].best_probability(posterior), correct, in_map, thresholds)


def dataset_traversals(folder) -> tuple[Traversal, Traversal]:
    """The ``map/`` and ``query/`` traversals of a dataset folder, validated."""
    folder = Path(folder)
    for part in ("map", "query"):
        if not (folder / part).is_dir():
            raise ValueError(f"{folder}: a dataset folder needs map/ and query/ traversals; {part}/ is missing")
    queries = load_traversal(folder / "query")
    if not queries.has_truth:
        raise ValueError(f"{folder / 'query'}: no ground truth (poses.csv or matches.csv) to score the queries")
    map_traversal = load_traversal(folder / "map")
    unknown = unknown_map_images(map_traversal.names, queries)
    if unknown:
        raise ValueError(f"{folder / 'query' / 'matches.csv'}: {len(unknown)} row(s) name a map image "
                         f"that is not in {folder / 'map'}: {format_rows(unknown)}")
    return map_traversal, queries


def build_study(folder, progress: Progress | None = None, training: dict = DEFAULT_TRAINING,
                methods=METHODS, previous: Study | None = None, frames: FrameSets | None = None) -> Study:
    """Train ``methods`` on ``folder/map`` and localise every frame of ``folder/query``.

    The images are read and described once (or not at all: ``frames``, or the frames of
    ``previous``, a study of the same folder); the methods share the descriptors and are
    trained side by side. With ``previous``, the methods not in ``methods`` are kept as
    they were: a new theta_GIST retrains FAB-MAP* alone.
    """
    progress = progress or (lambda stage, done, total: None)
    map_traversal, queries = dataset_traversals(folder)
    localizers = {method: FabMapLocalizer(method=method, **training) for method in methods}
    if frames is None and previous is not None:
        frames = previous.frames
    if frames is not None:
        map_frames, query_frames = frames
    else:
        extractor = next(iter(localizers.values())).extractor
        map_frames = _extract(map_traversal.paths, extractor, True, "map features and GIST", progress)
        query_frames = _extract(queries.paths, extractor, False, "query features", progress)
    labels = " and ".join(pipeline.METHOD_LABELS[m] for m in localizers)
    training_stage = f"training {labels}: vocabulary, Chow-Liu tree, places"
    trained, stages = [0], sum(localizer.fit_stages for localizer in localizers.values())
    localised, lock, total = [0], threading.Lock(), len(query_frames.names) * len(localizers)
    progress(training_stage, 0, stages)

    def stage_done(_name: str) -> None:
        with lock:  # both methods' stages on one bar
            trained[0] += 1
            progress(training_stage, trained[0], stages)

    def train_and_localize(method: str) -> MethodResults:
        localizer = localizers[method].fit(map_traversal, frames=map_frames, on_stage=stage_done)
        answers = []
        for start in range(0, len(query_frames.names), CHUNK):
            answers += localizer.localize_batch([], frames=_frames_slice(query_frames, start, start + CHUNK))[0]
            with lock:  # one bar for both methods: it never jumps back
                localised[0] += min(CHUNK, len(query_frames.names) - start)
                progress(f"{labels}: localising the queries", localised[0], total)
        return MethodResults(localizer, np.array([r.posterior for r in answers], np.float64),
                             np.array([r.p_calibrated for r in answers]), np.array([r.p_here for r in answers]))

    # The methods side by side, BLAS and OpenMP on one thread each: one method's k-means is
    # mostly one thread's work, so two of them fill two cores.
    results = dict(previous.methods) if previous is not None else {}
    with one_thread(), ThreadPoolExecutor(len(localizers), thread_name_prefix="train") as pool:
        for method, done in [(m, pool.submit(train_and_localize, m)) for m in localizers]:
            results[method] = done.result()
    progress("done", 1, 1)
    return Study(map_traversal, queries, map_frames.gist, {m: results[m] for m in METHODS}, (map_frames, query_frames))


def _frames_slice(frames: Frames, start: int, stop: int) -> Frames:
    return Frames(names=frames.names[start:stop], descriptors=frames.descriptors[start:stop],
                  gist=None if frames.gist is None else frames.gist[start:stop], skipped=[])


def save_study(study: Study, folder) -> None:
    """Both models (the ``visilab train`` format) and the answers, into ``folder``."""
    folder = Path(folder)
    for method, results in study.methods.items():
        save_model(results.localizer, folder / f"{method}.npz")
    arrays = {f"{part}_{m}": getattr(r, part) for m, r in study.methods.items()
              for part in ("posteriors", "calibrated", "here")}
    with atomic_path(folder / RESULTS_FILE) as tmp, open(tmp, "wb") as handle:
        np.savez(handle, version=np.array(STUDY_VERSION), map_gist=study.map_gist,
                 queries=np.array(json.dumps(study.queries.names)), **arrays)


def load_study(folder, dataset) -> Study:
    """Read what :func:`save_study` wrote, checking it against the dataset it was built on."""
    folder, path = Path(folder), Path(folder) / RESULTS_FILE
    map_traversal, queries = dataset_traversals(dataset)
    try:
        fields = read_npz(path, ("version", "map_gist", "queries"),
                          [f"{kind}_{m}" for m in METHODS for kind in ("posteriors", "calibrated", "here")],
                          what="visilab study")
    except OSError as exc:  # missing: the entry is rebuilt as for a corrupt one
        raise ValueError(str(exc)) from None
    version = fields["version"]
    if version.shape != () or version.dtype.kind not in "iu" or int(version) != STUDY_VERSION:
        raise ValueError(f"{path}: study version {version.tolist()!r} is not {STUDY_VERSION}; rebuild it")
    try:
        names = json.loads(str(fields["queries"]))
    except ValueError as exc:
        raise ValueError(f"{path}: corrupt query names ({exc})") from None
    if names != queries.names:
        raise ValueError(f"{path}: built for other query images than {dataset}/query")
    if fields["map_gist"].shape != (len(map_traversal), 512):
        raise ValueError(f"{path}: map GIST has shape {fields['map_gist'].shape}, expected ({len(map_traversal)}, 512)")
    methods = {}
    for method in METHODS:
        localizer = load_model(folder / f"{method}.npz")
        posteriors = fields.get(f"posteriors_{method}")
        calibrated, here = fields.get(f"calibrated_{method}"), fields.get(f"here_{method}")
        if (posteriors is None or posteriors.shape != (len(queries), len(localizer.place_names_) + 1)
                or any(p is None or p.shape != (len(queries),) for p in (calibrated, here))):
            raise ValueError(f"{path}: the {method} answers do not match its model or the queries")
        methods[method] = MethodResults(localizer, posteriors, calibrated, here)
    return Study(map_traversal, queries, fields["map_gist"], methods)


def default_study_key() -> dict:
    # Every parameter of both models and the automatic vocabulary size's rule, so a changed
    # library default rebuilds the study.
    return _models_key(DEFAULT_TRAINING) | {"dataset": default_dataset_key()}


def _models_key(training: dict) -> dict:
    """What a study's models depend on besides the images: the formats, every parameter of both
    models, and the automatic vocabulary size's rule."""
    return {"study": STUDY_VERSION, "model_format": FORMAT_VERSION,
            "training": {m: FabMapLocalizer(method=m, **training).params() for m in METHODS},
            "auto_words": [pipeline.DEFAULT_WORDS, pipeline.DESCRIPTORS_PER_WORD]}


def render_default_library(progress: Progress | None = None) -> tuple[Path, FrameSets | None]:
    """The built-in library, rendered into the cache unless it is there (GL work: on the
    thread that owns the context). Returns its folder and, when it was rendered now, its
    frames described as they were rendered (``ensure_default_study(frames=...)`` takes them)."""
    progress = progress or (lambda stage, done, total: None)
    with FrameStream(FabMapLocalizer(**DEFAULT_TRAINING).extractor, {"map": True, "query": False}) as stream:
        dataset = ensure_default_dataset(lambda done, total: progress("rendering the built-in library", done, total),
                                         on_frame=stream.add)
        if not stream.count:
            return dataset, None
        frames = stream.frames()
    return dataset, (frames["map"], frames["query"])


def ensure_default_study(progress: Progress | None = None, frames: FrameSets | None = None) -> tuple[Study, Path]:
    """The built-in study: the synthetic library rendered and both models trained once,
    into the user's cache; later calls load them. Returns the study and its folder
    (which holds ``fabmap.npz`` and ``fabmap-star.npz``). ``frames``: the library's, from
    :func:`render_default_library`."""
    progress = progress or (lambda stage, done, total: None)
    if frames is None:
        dataset, frames = render_default_library(progress)
    else:  # rendered just now, on the GL thread
        dataset = default_dataset_path()

    def cached() -> Path:
        return ensure_cached(DEFAULT_STUDY, lambda into: save_study(build_study(dataset, progress, frames=frames), into),
                             default_study_key())

    folder = cached()
    try:
        return load_study(folder, dataset), folder
    except ValueError as exc:  # a file corrupt inside, its size intact: built once more
        warnings.warn(f"cache entry {folder}: {exc}; rebuilding the entry", CacheWarning, stacklevel=2)
        invalidate(folder)
    folder = cached()
    return load_study(folder, dataset), folder


def folder_study_key(folder, training: dict = DEFAULT_TRAINING) -> dict:
    """What a dataset folder's cached study depends on: every file's bytes under map/ and query/,
    and every parameter of both models."""
    digest = hashlib.blake2b(digest_size=16)
    folder = Path(folder)
    for part in ("map", "query"):
        for path in sorted(p for p in (folder / part).rglob("*") if p.is_file()):
            digest.update(str(path.relative_to(folder)).encode() + b"\0")
            digest_file(digest, path)
    return _models_key(training) | {"content": digest.hexdigest()}


def ensure_folder_study(folder, progress: Progress | None = None) -> Study:
    """A dataset folder's study, trained once and cached by the folder's content; later calls load it."""
    progress = progress or (lambda stage, done, total: None)
    dataset_traversals(folder)  # a bad folder is its own error, before any hashing
    progress("checking the folder against the cache", 0, 1)
    key = folder_study_key(folder)
    built = {}

    def build(into):
        built["study"] = build_study(folder, progress)
        save_study(built["study"], into)

    entry = ensure_cached(f"study-{key['content']}", build, key)
    try:
        study = built.get("study") or load_study(entry, folder)
    except ValueError as exc:  # a file corrupt inside, its size intact: built once more
        warnings.warn(f"cache entry {entry}: {exc}; rebuilding the entry", CacheWarning, stacklevel=2)
        invalidate(entry)
        entry = ensure_cached(f"study-{key['content']}", build, key)
        study = built.get("study") or load_study(entry, folder)
    progress("done", 1, 1)
    return study


def _extract(paths, extractor, with_gist: bool, stage: str, progress: Progress) -> Frames:
    parts = []
    for start in range(0, len(paths), CHUNK):
        progress(stage, start, len(paths))
        parts.append(extract_frames(paths[start:start + CHUNK], extractor, with_gist))
    progress(stage, len(paths), len(paths))
    return Frames(
        names=[n for p in parts for n in p.names],
        descriptors=[d for p in parts for d in p.descriptors],
        gist=np.concatenate([p.gist for p in parts]) if with_gist else None,
        skipped=[s for p in parts for s in p.skipped],
    )
