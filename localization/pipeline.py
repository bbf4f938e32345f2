"""The estimator: images of a map traversal -> vocabulary, Chow-Liu tree, places -> localisation.

``method="fabmap"`` (the paper's baseline) builds everything from all frames of the map
traversal. ``method="fabmap-star"`` first keeps the distinct frames (GIST distance above
theta_GIST); only those build the vocabulary, the tree and the map of places, and every
query is then localised against that whole fixed map.
"""
from __future__ import annotations

import contextlib
import dataclasses
import os
import sys
import warnings
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass

import cv2
import numpy as np
from tqdm import tqdm

from . import choices
from .calibration import Calibration, CalibrationFit, fit_map_calibration, held_out_examples, log_posterior, near_places
from .chow_liu import learn_chow_liu
from .dataset import Traversal, read_image
from .distinct import auto_threshold, select_distinct
from .fabmap import DetectorModel, FabMap
from .features import DEFAULT_MAX_FEATURES, FeatureExtractor, compact_descriptors
from .gist import DESCRIPTOR_SIZE, IMAGE_SIZE, gist_descriptors, grey_of
from .methods import METHOD_LABELS, METHODS  # noqa: F401 (named here too)
from .vocabulary import learn_vocabulary, presence_matrix

__all__ = ["METHODS", "METHOD_LABELS", "Frames", "Localization", "FabMapLocalizer", "extract_frames", "BadImageWarning", "auto_words"]

CALIBRATION_PLACES = 1000
# The vocabulary size when none is given. Top-1 with 1,000 against 2,600-3,000 words: built-in
# library 0.77 -> 0.82, Gardens Point 0.58 -> 0.80 (RTAB-Map: 0.89 at 500, 0.93-0.98 at
# 1,000-3,000). A small map gets one word per DESCRIPTORS_PER_WORD descriptors instead.
DEFAULT_WORDS = 3000
DESCRIPTORS_PER_WORD = 5


class BadImageWarning(UserWarning):
    """An unreadable image was skipped (``skip_bad=True``)."""


@dataclass
class Frames:
    """What the pipeline needs from a set of images, computed once.

    Attributes
    ----------
    names : list of str
        File names (or labels) of the frames that were read.
    descriptors : list of ndarray of shape (M_i, D), float32
    gist : ndarray of shape (N, 512), float32, or None
        Only when requested.
    skipped : list of str
        One message per file that could not be read (``skip_bad=True``), naming it.
    """

    names: list[str]
    descriptors: list[np.ndarray]
    gist: np.ndarray | None
    skipped: list[str]

    def subset(self, index) -> Frames:
        index = list(map(int, index))
        return Frames([self.names[i] for i in index], [self.descriptors[i] for i in index],
                      None if self.gist is None else self.gist[index], list(self.skipped))


def _progress(iterable, desc: str, total: int | None, enabled: bool, unit: str = "img"):
    # A terminal's bar is cleared when its stage ends; a log file keeps each stage's last line
    # (cleared, it would show only the stage's first line, "0%", then a blank one).
    return tqdm(iterable, desc=desc, total=total, disable=not enabled, file=sys.stderr,
                unit=unit, leave=not sys.stderr.isatty(), dynamic_ncols=True)


@contextlib.contextmanager
def _stage(desc: str, enabled: bool, on_done=None):
    """A one-step progress bar for a stage that has no finer progress to show; ``on_done(desc)``
    is called once it has ended well."""
    bar = _progress(None, desc, 1, enabled, unit="stage")
    try:
        yield
        bar.update(1)
    finally:
        bar.close()
    if on_done is not None:
        on_done(desc)


GIST_CHUNK = 16  # images a batched GIST computation takes
NO_DESCRIPTORS = np.empty((0, 128), np.uint8)  # a map frame FAB-MAP* does not keep
READ_AHEAD = 64  # images read and described ahead of the one consumed


def extract_frames(paths, extractor: FeatureExtractor, with_gist: bool, *, skip_bad: bool = False,
                   progress: bool = False, n_jobs: int | None = None, names=None, tick=None) -> Frames:
    """Read images, compute their local descriptors and (optionally) their GIST.

    Parameters
    ----------
    paths : sequence of path-like or ndarray
        Image files, or images already in memory (uint8, (H, W) or (H, W, 3)).
    extractor : FeatureExtractor
    with_gist : bool
    skip_bad : bool
        Skip unreadable files with a :class:`BadImageWarning` instead of raising.
    n_jobs : int, optional
        Threads (OpenCV and the FFTs release the GIL); default: the CPU count, at most 4.
    tick : callable, optional
        Called once per image done (a caller's own progress bar).
    """
    paths = list(paths)
    if names is None:
        names = [os.path.basename(os.fspath(p)) if not isinstance(p, np.ndarray) else f"image{i}"
                 for i, p in enumerate(paths)]
    n_jobs = n_jobs or min(4, os.cpu_count() or 1)

    def work(item):
        try:
            image = item if isinstance(item, np.ndarray) else read_image(item)
        except (ValueError, OSError) as exc:
            if not skip_bad:
                raise
            return exc
        grey_f = grey_of(image)
        grey = np.clip(np.rint(grey_f), 0, 255).astype(np.uint8)
        small = cv2.resize(grey_f, (IMAGE_SIZE, IMAGE_SIZE), interpolation=cv2.INTER_AREA) if with_gist else None
        return compact_descriptors(extractor(grey)), small  # held for the whole map: kept small

    kept_names, descs, skipped = [], [], []
    # GIST a chunk at a time as the images come: the 256x256 float images it starts
    # from (256 KB a frame) are released at once instead of held for the whole traversal.
    smalls, gists = [], []
    with ThreadPoolExecutor(max_workers=n_jobs) as pool:
        # A window of images at a time: pool.map alone would start them all, and finished
        # ones (a 256 KB GIST image each) would pile up while this thread computes GIST.
        windows = (pool.map(work, paths[start:start + READ_AHEAD]) for start in range(0, len(paths), READ_AHEAD))
        results = (result for window in windows for result in window)
        # The bar first: zip asks it for one more item, so it counts the last image too.
        for result, name in zip(_progress(results, "features", len(paths), progress), names):
            if tick is not None:
                tick()
            if isinstance(result, Exception):
                warnings.warn(f"skipped {result}", BadImageWarning, stacklevel=2)
                skipped.append(str(result))
                continue
            kept_names.append(name)
            descs.append(result[0])
            if with_gist:
                smalls.append(result[1])
                if len(smalls) == GIST_CHUNK:
                    gists.append(gist_descriptors(smalls))
                    smalls = []
    gist = None
    if with_gist:
        if smalls:
            gists.append(gist_descriptors(smalls))
        gist = np.concatenate(gists).astype(np.float32) if gists else np.empty((0, DESCRIPTOR_SIZE), np.float32)
    return Frames(kept_names, descs, gist, skipped)


FRAME_CHUNK = 256  # images described, cached and handed on together


def frames_of(items, extractor: FeatureExtractor, with_gist: bool, *, skip_bad: bool = False,
              progress: bool = False) -> Frames:
    """:func:`extract_frames` of image files through the cache (``frame_cache``): a folder
    trained or localised again, with any other parameters, reads its descriptors back.
    Images given in memory are computed as they are."""
    return join_frames(list(frame_chunks(items, extractor, with_gist, skip_bad=skip_bad, progress=progress)), with_gist)


def frame_chunks(paths, extractor: FeatureExtractor, with_gist: bool, *, skip_bad: bool = False,
                 progress: bool = False):
    """The frames of image files ``paths``, FRAME_CHUNK at a time, each chunk through the
    cache: a caller that uses a chunk and lets it go holds one chunk's descriptors at most.
    Images given in memory are one chunk, computed as they are."""
    from .frame_cache import cached_frames

    paths = list(paths)
    if any(isinstance(item, np.ndarray) for item in paths):
        yield extract_frames(paths, extractor, with_gist, skip_bad=skip_bad, progress=progress)
        return
    bar = _progress(None, "features", len(paths), progress)
    computed = [0]

    def tick():
        bar.update(1)
        computed[0] += 1

    try:
        for start in range(0, len(paths), FRAME_CHUNK):
            chunk = paths[start:start + FRAME_CHUNK]
            computed[0] = 0
            frames = cached_frames(chunk, extractor, with_gist, skip_bad=skip_bad, extract=lambda p: extract_frames(
                p, extractor, with_gist, skip_bad=skip_bad, tick=tick))
            bar.update(len(chunk) - computed[0])  # a chunk read back from the cache counts at once
            yield frames
    finally:
        bar.close()


def join_frames(chunks: list[Frames], with_gist: bool) -> Frames:
    gists = [c.gist for c in chunks if c.gist is not None]
    return Frames([n for c in chunks for n in c.names], [d for c in chunks for d in c.descriptors],
                  (np.concatenate(gists) if gists else np.empty((0, DESCRIPTOR_SIZE), np.float32)) if with_gist else None,
                  [s for c in chunks for s in c.skipped])


@dataclass
class Localization:
    """The answer for one query frame.

    Attributes
    ----------
    query : str
    best_place : int
        Index into the map's places.
    best_name : str
        Image name of that place in the map traversal.
    probability : float
        The best place's probability by the localizer's ``posterior`` choice: one of the
        three below.
    new_place_probability : float
        ``p(L_new | Z)``, the paper's.
    posterior : ndarray of shape (N + 1,), or None
        The paper's posterior: all places, then the new place; None in an answer trimmed
        to its ``top_places``.
    featureless : bool
        The image had no local feature (black, flat, tiny): it is reported as a new place
        with probability 1 (``best_place`` is then only the first place, with p = 0).
    p_paper, p_calibrated, p_here : float
        FAB-MAP's posterior of the best place as published; the same calibrated on the
        map; the posterior mass of the places within the tolerance of the best place (a
        stop's duplicates do not split it: what the evaluation judges). None when not known.
    """

    query: str
    best_place: int
    best_name: str
    probability: float
    new_place_probability: float
    posterior: np.ndarray | None
    featureless: bool = False
    p_paper: float | None = None
    p_calibrated: float | None = None
    p_here: float | None = None

    top_places: list[tuple[int, float]] | None = None  # what a trimmed answer keeps instead of the posterior

    def top(self, k: int = 5) -> list[tuple[int, float]]:
        """The k most probable places as (index, probability), best first (a trimmed
        answer has no more than it kept)."""
        if self.posterior is None:
            return self.top_places[:k]
        places = self.posterior[:-1]
        k = min(k, len(places))
        idx = np.argpartition(-places, k - 1)[:k]
        idx = idx[np.argsort(-places[idx], kind="stable")]
        return [(int(i), float(places[i])) for i in idx]

    def trimmed(self, k: int) -> Localization:
        """This answer with its k best places instead of the whole posterior."""
        return dataclasses.replace(self, posterior=None, top_places=self.top(k))


def auto_words(n_descriptors: int) -> int:
    """The vocabulary size for ``n_words=None``: DEFAULT_WORDS, or fewer for a small map."""
    return max(2, min(DEFAULT_WORDS, int(n_descriptors) // DESCRIPTORS_PER_WORD))


class FabMapLocalizer:
    """FAB-MAP / FAB-MAP* localisation against a map learned from one traversal.

    Parameters
    ----------
    method : {"fabmap", "fabmap-star"}
    n_words : int or None
        Vocabulary size K; None: :func:`auto_words` of the training descriptors (3,000, or
        one word per 5 descriptors for a small map).
    features : {"sift", "orb", "surf"}
    max_features : int
        Keypoints an image at most.
    max_side : int
        Images are shrunk to this longer side before feature detection.
    gist_threshold : float or "auto"
        theta_GIST for FAB-MAP* (ignored by FAB-MAP); "auto" is half the median
        consecutive distance of frames that are not the same image (:func:`visilab.localization.distinct.auto_threshold`).
    gist_reference : {"previous", "last-kept"}
        Compare frame i with frame i - 1 (the paper) or with the last kept frame.
    detector : DetectorModel
    new_place : {"mean-field", "sampling"}
        How ``p(Z | L_new)`` is estimated.
    n_samples : int
        Training observations sampled for ``new_place="sampling"``.
    new_place_prior : float
    alpha : float
        Chow-Liu smoothing pseudo-count.
    path : {"full", "fast"}
        Likelihood evaluation (same scores; "fast" uses the inverted index).
    seed : int
    accept_threshold : float
        theta_FABMAP: a query is a known place when its best probability >= this.
    calibration : {"map", "none"}
        "map": fit a temperature and a new-place offset on the map's own places held out
        in turn (:mod:`visilab.localization.calibration`), for ``p_calibrated`` and for
        ``p_here``; "none": both stay on FAB-MAP's raw posterior.
    tolerance : float
        Metres: a place this close to another is the same place, for ``p_here`` and for the
        calibration's right answers (maps with poses).
    tolerance_frames : int
        The same in route frames, for maps without poses.
    posterior : {"paper", "calibrated", "here"}
        Which probability an answer's ``probability`` holds (and theta_FABMAP judges).

    Attributes
    ----------
    vocabulary_ : Vocabulary
    tree_ : ChowLiuTree
    places_ : ndarray of shape (N, K), bool
        One word-presence observation per place.
    place_names_ : list of str
        Map image of each place.
    place_frames_ : ndarray of shape (N,), int
        Index of each place's frame in the map traversal.
    place_positions_ : ndarray of shape (N, 3) or None
    samples_ : ndarray of shape (S, K), bool
        Training observations kept for new-place sampling.
    gist_threshold_ : float or None
        The theta_GIST used (None for FAB-MAP).
    n_training_frames_ : int
        Map frames that were read.
    frame_names_ : list of str or None
        Their names (places are a subset); None for a model file written without them.
    skipped_ : list of str
        Unreadable map images that ``fit(skip_bad=True)`` skipped.
    calibration_ : Calibration
        The fitted temperature and new-place offset of ``p_calibrated`` (identity for
        ``calibration="none"`` or a fit that fell back).
    here_calibration_ : Calibration
        Those of ``p_here``.
    calibration_warning_ : str or None
        Why a posterior fell back to the paper's (one line), None when both were fitted.
    """

    def __init__(self, method: str = choices.DEFAULT_METHOD, n_words: int | None = None,
                 features: str = choices.DEFAULT_FEATURES, max_features: int = DEFAULT_MAX_FEATURES,
                 max_side: int = 640, gist_threshold="auto", gist_reference: str = choices.DEFAULT_GIST_REFERENCE,
                 detector: DetectorModel = DetectorModel(), new_place: str = choices.DEFAULT_NEW_PLACE,
                 n_samples: int = 100, new_place_prior: float = 0.1, alpha: float = 1.0,
                 path: str = choices.DEFAULT_PATH, seed: int = 0, accept_threshold: float = 0.4,
                 calibration: str = choices.DEFAULT_CALIBRATION, tolerance: float = choices.DEFAULT_TOLERANCE,
                 tolerance_frames: int = choices.DEFAULT_TOLERANCE_FRAMES,
                 posterior: str = choices.DEFAULT_POSTERIOR):
        method = choices.Method.check(method, "method")
        gist_reference = choices.GistReference.check(gist_reference, "gist_reference")
        new_place = choices.NewPlace.check(new_place, "new_place")
        path = choices.LikelihoodPath.check(path, "path")
        calibration = choices.CalibrationMode.check(calibration, "calibration")
        posterior = choices.Posterior.check(posterior, "posterior")
        if not (np.isfinite(tolerance) and tolerance >= 0):
            raise ValueError(f"tolerance must be a number >= 0 (metres), got {tolerance}")
        if int(tolerance_frames) < 0:
            raise ValueError(f"tolerance_frames must be >= 0, got {tolerance_frames}")
        if gist_threshold != "auto":
            gist_threshold = float(gist_threshold)
            if not (np.isfinite(gist_threshold) and gist_threshold >= 0):
                raise ValueError(f"GIST threshold must be 'auto' or a number >= 0, got {gist_threshold}")
        if not 0 <= accept_threshold <= 1:
            raise ValueError(f"accept_threshold must be in [0, 1], got {accept_threshold}")
        if n_words is not None and int(n_words) < 2:
            raise ValueError(f"the vocabulary needs at least 2 words, got {n_words}")
        if int(n_samples) < 1:
            raise ValueError(f"n_samples must be >= 1, got {n_samples}")
        if int(seed) < 0:
            raise ValueError(f"seed must be >= 0, got {seed}")
        self.method = method
        self.n_words = None if n_words is None else int(n_words)
        self.extractor = FeatureExtractor(features, int(max_features), int(max_side))
        self.gist_threshold = gist_threshold
        self.gist_reference = gist_reference
        self.detector = detector
        self.new_place = new_place
        self.n_samples = int(n_samples)
        self.new_place_prior = float(new_place_prior)
        self.alpha = float(alpha)
        self.path = path
        self.seed = int(seed)
        self.accept_threshold = float(accept_threshold)
        self.calibration = calibration
        self.tolerance = float(tolerance)
        self.tolerance_frames = int(tolerance_frames)
        self.posterior = posterior
        self.set_calibration(CalibrationFit())
        self._fabmap = None

    # -- fitting --------------------------------------------------------------
    def fit(self, traversal, *, progress: bool = False, skip_bad: bool = False, frames: Frames | None = None,
            on_stage=None):
        """Learn the vocabulary, the tree and the places from a map traversal.

        Parameters
        ----------
        traversal : Traversal or sequence of image paths
        frames : Frames, optional
            Already extracted frames of the traversal (as from :func:`extract_frames`
            with GIST for FAB-MAP*); then nothing is read from disk.
        on_stage : callable, optional
            ``on_stage(name)`` after each of the :attr:`fit_stages` stages once the frames
            are described (a window's progress bar).

        Returns
        -------
        self
        """
        positions = traversal.positions if isinstance(traversal, Traversal) else None
        kept = None
        if frames is None:
            paths = traversal.paths if isinstance(traversal, Traversal) else list(traversal)
            if not paths:
                raise ValueError("the map traversal has no images")
            if self.method == "fabmap-star":
                frames, kept = self._distinct_frames(paths, skip_bad, progress)
            else:
                frames = frames_of(paths, self.extractor, False, skip_bad=skip_bad, progress=progress)
        if len(frames.names) < 2:
            raise ValueError(f"need at least 2 readable map images, got {len(frames.names)}")
        all_names = list(traversal.names) if isinstance(traversal, Traversal) else list(frames.names)
        index_of = {n: i for i, n in enumerate(all_names)}
        frame_index = np.array([index_of.get(n, i) for i, n in enumerate(frames.names)], dtype=np.int64)

        if self.method == "fabmap-star":
            if kept is None:
                if frames.gist is None:
                    raise ValueError("FAB-MAP* needs the GIST of the map frames")
                kept = self._select(frames.gist)
        else:
            kept = np.arange(len(frames.names))
            self.gist_threshold_ = None
        selected = frames.subset(kept)
        descriptors = [d for d in selected.descriptors if len(d)]
        if not descriptors:
            raise ValueError("no local features found in the map images (blank images?)")
        n_words = self.n_words or auto_words(sum(len(d) for d in descriptors))
        with _stage(f"vocabulary ({n_words} words)", progress, on_stage):
            self.vocabulary_ = learn_vocabulary(descriptors, n_words, seed=self.seed)
        with _stage("word presence", progress, on_stage):
            observations = presence_matrix(self.vocabulary_, selected.descriptors)
        with _stage("Chow-Liu tree", progress, on_stage):
            self.tree_ = learn_chow_liu(observations, self.alpha)
        self.places_ = observations
        self.place_names_ = list(selected.names)
        self.place_frames_ = frame_index[kept]
        self.place_positions_ = None if positions is None else np.asarray(positions)[self.place_frames_]
        rng = np.random.default_rng(self.seed)
        count = min(self.n_samples, len(observations))
        self.samples_ = observations[np.sort(rng.choice(len(observations), count, replace=False))]
        self.n_training_frames_ = len(frames.names)
        self.frame_names_ = list(frames.names)
        self.skipped_ = list(frames.skipped)
        self.set_calibration(CalibrationFit())
        self._build()
        if self.calibration == choices.CalibrationMode.MAP:
            with _stage("calibration", progress, on_stage):
                self.set_calibration(self._fit_calibration())
            self._build()
        return self

    @property
    def fit_stages(self) -> int:
        """How many times :meth:`fit` calls ``on_stage``: vocabulary, word presence, the tree, and
        the calibration where it is fitted on the map."""
        return 4 if self.calibration == choices.CalibrationMode.MAP else 3

    def set_calibration(self, fit: CalibrationFit) -> None:
        """Take the calibrated and ``here`` temperatures of ``fit`` (call ``_build`` after)."""
        self.calibration_ = fit.calibrated
        self.here_calibration_ = fit.here
        self.calibration_warning_ = fit.warning()

    def _select(self, gist: np.ndarray) -> np.ndarray:
        """The distinct frames' indices (sets ``gist_threshold_``)."""
        theta = auto_threshold(gist) if self.gist_threshold == "auto" else float(self.gist_threshold)
        kept = select_distinct(gist, theta, self.gist_reference)
        if len(kept) < 2:
            # At theta 0 only frames with the same GIST are dropped: a lower threshold cannot help.
            hint = ("the GIST of every map frame is the same (flat or identical images); use --method fabmap"
                    if theta == 0 else "use a lower --gist-threshold")
            raise ValueError(f"theta_GIST = {theta:.4g} keeps only {len(kept)} frame(s): {hint}")
        self.gist_threshold_ = theta
        return kept

    def _distinct_frames(self, paths, skip_bad: bool, progress: bool) -> tuple[Frames, np.ndarray | None]:
        """FAB-MAP*'s map frames, streamed in two passes over the frame cache: every frame
        described and only its GIST kept, then, once theta_GIST has picked the distinct
        frames, the chunks read back and only those frames' descriptors kept. Memory grows
        with the places, not with the frames. Returns every readable frame (the others with
        no descriptors) and the kept indices."""
        names, gists, skipped = [], [], []
        for chunk in frame_chunks(paths, self.extractor, True, skip_bad=skip_bad, progress=progress):
            names += chunk.names
            gists.append(chunk.gist)
            skipped += chunk.skipped
        if len(names) < 2:
            return Frames(names, [NO_DESCRIPTORS] * len(names), None, skipped), None  # fit() refuses it
        gist = np.concatenate(gists)
        del gists
        kept = self._select(gist)
        keep = np.zeros(len(names), bool)
        keep[kept] = True
        descriptors = []
        for chunk in frame_chunks(paths, self.extractor, True, skip_bad=skip_bad):
            for d in chunk.descriptors:
                # A copy: the cached chunk's descriptors are views of one array, freed with it.
                descriptors.append(d.copy() if keep[len(descriptors)] else NO_DESCRIPTORS)
        return Frames(names, descriptors, gist, skipped), kept

    def _fit_calibration(self) -> CalibrationFit:
        fm = self._fabmap
        # At most CALIBRATION_PLACES held out: the examples are (held out) x (places), so
        # holding out every place of a 10,000-place map would take 0.8 GB.
        every = -(-len(self.place_frames_) // CALIBRATION_PLACES)
        examples = held_out_examples(fm, self.place_frames_, self.place_positions_, every=every,
                                     tolerance_m=self.tolerance, tolerance_frames=self.tolerance_frames)
        return fit_map_calibration(examples, fm._log_place_prior, fm._log_new_prior,
                                   has_poses=self.place_positions_ is not None)

    def tolerance_text(self) -> str:
        """The tolerance as the command line and the lab show it: metres, or route frames."""
        return f"{self.tolerance:g} m" if self.place_positions_ is not None else f"+-{self.tolerance_frames} frames"

    def near_places(self, place: int) -> np.ndarray:
        """The places within the tolerance of ``place`` (N,) bool: what ``p_here`` sums."""
        return near_places(place, self.place_frames_, self.place_positions_, self.tolerance, self.tolerance_frames)

    def _build(self):
        self._fabmap = FabMap(self.tree_, self.places_, self.detector, self.new_place,
                              self.samples_, self.new_place_prior, self.calibration_)

    def _check_fitted(self):
        if self._fabmap is None:
            raise ValueError("this localizer is not fitted yet: call fit() or load a model")

    @property
    def fabmap_(self) -> FabMap:
        self._check_fitted()
        return self._fabmap

    # -- localisation ---------------------------------------------------------
    def observe(self, descriptors: np.ndarray) -> np.ndarray:
        """Word presence (K,) bool of one image's descriptors (M, D)."""
        self._check_fitted()
        return self.vocabulary_.presence(descriptors)

    def localize_observation(self, z: np.ndarray, query: str = "") -> Localization:
        """Localise one word-presence vector of shape (K,).

        An observation without any word (an image without local features) is a new place
        with probability 1: FAB-MAP would score it by which places saw the fewest words and
        place it with p = 0.97 on a small model, though nothing was recognised.
        """
        featureless = not np.any(z)
        if featureless:
            post = np.zeros(len(self.place_names_) + 1)
            post[-1] = 1.0
            best, p = 0, dict.fromkeys(choices.Posterior, 0.0)
        else:
            fm = self.fabmap_
            log_lik, new = fm.log_likelihoods(z, self.path), fm.new_place_log_likelihood(z)

            def posterior(calibration):
                return np.exp(log_posterior(log_lik, new, fm._log_place_prior, fm._log_new_prior, calibration))

            post = posterior(Calibration())
            best = int(np.argmax(post[:-1]))  # the same under any temperature
            p = {choices.Posterior.PAPER: float(post[best]),
                 choices.Posterior.CALIBRATED: float(posterior(self.calibration_)[best]),
                 choices.Posterior.HERE: min(1.0, float(posterior(self.here_calibration_)[:-1][self.near_places(best)].sum()))}
        return Localization(query, best, self.place_names_[best], p[self.posterior], float(post[-1]), post,
                            featureless, p[choices.Posterior.PAPER], p[choices.Posterior.CALIBRATED],
                            p[choices.Posterior.HERE])

    def localize(self, image) -> Localization:
        """Localise one query image (a path or an array (H, W[, 3]) uint8)."""
        self._check_fitted()
        frames = extract_frames([image], self.extractor, False, n_jobs=1)
        return self.localize_observation(self.observe(frames.descriptors[0]), frames.names[0])

    def localize_batch(self, images, *, progress: bool = False, skip_bad: bool = False,
                       frames: Frames | None = None, keep_top: int | None = None) -> tuple[list[Localization], list[str]]:
        """Localise query images in order, a chunk of images at a time (their descriptors
        are released once localised).

        Parameters
        ----------
        keep_top : int, optional
            Keep only each answer's ``keep_top`` best places instead of its whole posterior
            (``Localization.posterior`` is then None): 10,000 answers against 10,000 places
            would otherwise hold 0.8 GB.

        Returns
        -------
        results : list of Localization
            One per readable image.
        skipped : list of str
            Unreadable files (``skip_bad=True``).
        """
        self._check_fitted()
        chunks = [frames] if frames is not None else frame_chunks(images, self.extractor, False, skip_bad=skip_bad,
                                                                   progress=progress)
        results, skipped = [], []
        for chunk in chunks:
            z = presence_matrix(self.vocabulary_, chunk.descriptors)
            for i in range(len(z)):
                answer = self.localize_observation(z[i], chunk.names[i])
                results.append(answer if keep_top is None else answer.trimmed(keep_top))
            skipped.extend(chunk.skipped)
        return results, skipped

    def params(self) -> dict:
        """The constructor parameters, as plain values."""
        return {
            "method": self.method, "n_words": self.n_words, "features": self.extractor.kind,
            "max_features": self.extractor.max_features, "max_side": self.extractor.max_side,
            "gist_threshold": self.gist_threshold, "gist_reference": self.gist_reference,
            "p_z_given_e": self.detector.p_z_given_e, "p_z_given_not_e": self.detector.p_z_given_not_e,
            "new_place": self.new_place, "n_samples": self.n_samples,
            "new_place_prior": self.new_place_prior, "alpha": self.alpha, "path": self.path,
            "seed": self.seed, "accept_threshold": self.accept_threshold, "calibration": self.calibration,
            "tolerance": self.tolerance, "tolerance_frames": self.tolerance_frames, "posterior": self.posterior,
        }
