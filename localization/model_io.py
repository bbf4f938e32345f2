"""A trained localizer as one versioned ``.npz`` file, written atomically.

Contents (all plain arrays, loaded with ``allow_pickle=False``):

``format`` ("visilab-localization"), ``version`` (int), ``params`` (JSON text of the
constructor parameters plus the learned theta_GIST and calibration; a file without them
is uncalibrated), ``vocabulary`` (K, D) float32,
``tree_parents`` (K,), ``tree_marginals`` (K,), ``tree_conditionals`` (K, 2),
``places`` (N, ceil(K / 8)) uint8 (bit-packed word presences), ``place_names`` (N,) str,
``place_frames`` (N,), ``place_positions`` (N, 3) or (0, 3) when unknown,
``samples`` (S, ceil(K / 8)) uint8, ``n_training_frames`` (), ``frame_names``
(n_training_frames,) str: every map frame read, so that an evaluation can tell a map image
that was never trained on from one FAB-MAP* left out (optional: files written before it
was added load with ``frame_names_ = None``).

Version 2 adds to ``params`` the tolerance (``tolerance``, ``tolerance_frames``), the
posterior an answer reports (``posterior``), ``p_here``'s temperature and offset
(``here_temperature_``, ``here_new_place_offset_``) and why a fit fell back to the
paper's posterior (``calibration_warning_``). A version 1 file still loads: the paper's
tolerance (0.4 m, +-3 frames), and ``p_here`` summed on its calibrated posterior.
"""
from __future__ import annotations

import json
import math

import numpy as np

from visilab.files import atomic_path
from visilab.npz import read_npz

from . import choices
from .calibration import Calibration
from .chow_liu import ChowLiuTree
from .fabmap import DetectorModel
from .pipeline import FabMapLocalizer
from .vocabulary import Vocabulary

__all__ = ["FORMAT_VERSION", "save_model", "load_model"]

FORMAT = "visilab-localization"
FORMAT_VERSION = 2
READABLE_VERSIONS = (1, 2)
REQUIRED = ("format", "version", "params", "vocabulary", "tree_parents", "tree_marginals", "tree_conditionals",
            "places", "place_names", "place_frames", "place_positions", "samples", "n_training_frames")


def save_model(localizer: FabMapLocalizer, path) -> None:
    """Write a fitted localizer to ``path`` (atomically: a complete file or none)."""
    localizer._check_fitted()
    params = dict(localizer.params(), gist_threshold_=localizer.gist_threshold_,
                  temperature_=localizer.calibration_.temperature,
                  new_place_offset_=localizer.calibration_.new_place_offset,
                  here_temperature_=localizer.here_calibration_.temperature,
                  here_new_place_offset_=localizer.here_calibration_.new_place_offset,
                  calibration_warning_=localizer.calibration_warning_)
    positions = localizer.place_positions_
    arrays = {
        "format": np.array(FORMAT),
        "version": np.array(FORMAT_VERSION),
        "params": np.array(json.dumps(params)),
        "vocabulary": localizer.vocabulary_.centers_,
        "tree_parents": localizer.tree_.parents_,
        "tree_marginals": localizer.tree_.marginals_,
        "tree_conditionals": localizer.tree_.conditionals_,
        "places": np.packbits(localizer.places_, axis=1),
        "place_names": np.array(localizer.place_names_, dtype=str),
        "place_frames": np.asarray(localizer.place_frames_, dtype=np.int64),
        "place_positions": np.zeros((0, 3)) if positions is None else np.asarray(positions, dtype=np.float64),
        "samples": np.packbits(localizer.samples_, axis=1),
        "n_training_frames": np.array(localizer.n_training_frames_),
    }
    if localizer.frame_names_ is not None:
        arrays["frame_names"] = np.array(localizer.frame_names_, dtype=str)
    with atomic_path(path) as tmp:
        with open(tmp, "wb") as fh:
            np.savez_compressed(fh, **arrays)


def load_model(path) -> FabMapLocalizer:
    """Read a model written by :func:`save_model`.

    Raises
    ------
    ValueError
        When the file is not a visilab model, is from another format version, or its
        arrays are corrupt or disagree in shape.
    OSError
        When it cannot be read.
    """
    try:
        fh = open(path, "rb")
    except OSError as exc:
        raise OSError(f"{path}: cannot read: {exc.strerror or exc}") from None
    with fh:
        magic = fh.read(4)
        fh.seek(0)
        if magic != b"PK\x03\x04":
            raise ValueError(f"{path}: not a visilab model file (not an .npz archive)")
    arrays = read_npz(path, (), optional=(*REQUIRED, "frame_names"), what="visilab model file")
    if "format" not in arrays or arrays["format"].shape != () or str(arrays["format"]) != FORMAT:
        raise ValueError(f"{path}: not a visilab localisation model")
    missing = [name for name in REQUIRED if name not in arrays]
    if missing:
        raise ValueError(f"{path}: corrupt visilab model file (missing {', '.join(missing)})")
    version = arrays["version"]
    if version.shape != () or version.dtype.kind not in "iu":
        raise ValueError(f"{path}: corrupt visilab model file (version {version.tolist()!r} is not a whole number)")
    version = int(version)
    if version not in READABLE_VERSIONS:
        raise ValueError(
            f"{path}: model file version {version}, this visilab reads versions "
            f"{', '.join(map(str, READABLE_VERSIONS))}; train the model again with this version"
        )
    try:
        params = json.loads(str(arrays["params"]))
        _check_params(params)
        vocabulary = Vocabulary(arrays["vocabulary"])
        k = vocabulary.n_words
        tree = ChowLiuTree(arrays["tree_parents"], arrays["tree_marginals"], arrays["tree_conditionals"])
        if tree.n_words != k:
            raise ValueError(f"the tree has {tree.n_words} words, the vocabulary {k}")
        places = _unpack(arrays["places"], k, "places")
        samples = _unpack(arrays["samples"], k, "samples")
        names = [str(n) for n in arrays["place_names"]]
        frames = arrays["place_frames"]
        positions = arrays["place_positions"]
        n = places.shape[0]
        if len(names) != n or frames.shape != (n,):
            raise ValueError(f"{n} places but {len(names)} names and {frames.shape} frame indices")
        if positions.shape not in ((0, 3), (n, 3)):
            raise ValueError(f"place positions have shape {positions.shape}, expected ({n}, 3) or (0, 3)")
        if positions.dtype.kind not in "iuf" or not np.isfinite(positions).all():
            raise ValueError("place positions must be finite numbers")
        n_frames = int(arrays["n_training_frames"])
        if frames.dtype.kind not in "iu" or (n > 1 and not np.all(np.diff(frames) > 0)) or (n and frames.min() < 0):
            raise ValueError("place frame indices must be whole numbers >= 0, increasing")
        if arrays["n_training_frames"].dtype.kind not in "iu" or n_frames < n:
            raise ValueError(f"{n_frames} map frames for {n} places")
        if params["method"] == "fabmap" and n != n_frames:
            raise ValueError(f"a FAB-MAP model of {n} places from {n_frames} map frames: FAB-MAP keeps every frame")
        bad = next((name for name in names if not _is_file_name(name)), None)
        if bad is not None:
            raise ValueError(f"place name {bad!r} is not a file name in the map folder")
        frame_names = [str(f) for f in arrays["frame_names"]] if "frame_names" in arrays else None
        if frame_names is not None and (len(frame_names) != n_frames or not set(names) <= set(frame_names)):
            raise ValueError(f"{len(frame_names)} frame names for {n_frames} map frames, "
                             "or place names that are not among them")
        loc = FabMapLocalizer(
            method=params["method"], n_words=params["n_words"], features=params["features"],
            max_features=params["max_features"], max_side=params["max_side"], gist_threshold=params["gist_threshold"],
            gist_reference=params["gist_reference"],
            detector=DetectorModel(params["p_z_given_e"], params["p_z_given_not_e"]),
            new_place=params["new_place"], n_samples=params["n_samples"],
            new_place_prior=params["new_place_prior"], alpha=params["alpha"], path=params["path"],
            seed=params["seed"], accept_threshold=params["accept_threshold"],
            calibration=params.get("calibration", "none"),
            tolerance=params.get("tolerance", choices.DEFAULT_TOLERANCE),
            tolerance_frames=params.get("tolerance_frames", choices.DEFAULT_TOLERANCE_FRAMES),
            posterior=params.get("posterior", choices.DEFAULT_POSTERIOR),
        )
        if vocabulary.dimension != loc.extractor.dimension:
            raise ValueError(f"vocabulary of dimension {vocabulary.dimension} for {loc.extractor.kind} features")
        loc.vocabulary_ = vocabulary
        loc.tree_ = tree
        loc.places_ = places
        loc.place_names_ = names
        loc.place_frames_ = frames.astype(np.int64)
        loc.place_positions_ = positions if len(positions) else None
        loc.samples_ = samples
        loc.gist_threshold_ = params.get("gist_threshold_")
        loc.n_training_frames_ = n_frames
        loc.frame_names_ = frame_names
        loc.skipped_ = []
        calibrated = Calibration(float(params.get("temperature_", 1.0)), float(params.get("new_place_offset_", 0.0)))
        here = Calibration(float(params.get("here_temperature_", calibrated.temperature)),
                           float(params.get("here_new_place_offset_", calibrated.new_place_offset)))
        loc.calibration_, loc.here_calibration_ = calibrated, here
        warning = params.get("calibration_warning_")
        if warning is not None and not isinstance(warning, str):
            raise ValueError(f"calibration_warning_ must be text, got {warning!r}")
        loc.calibration_warning_ = warning
        loc._build()  # FabMap checks the parameters it uses (the new-place prior, ...)
    except KeyError as exc:
        raise ValueError(f"{path}: corrupt visilab model file (missing {exc})") from None
    except (ValueError, TypeError) as exc:
        raise ValueError(f"{path}: corrupt visilab model file ({exc})") from None
    return loc


def _is_file_name(name: str) -> bool:
    """A plain file name: place names are read as files of the map folder, never as paths."""
    return name not in ("", ".", "..") and not any(c in name for c in "/\\\0")


# Each parameter's type: a file may not smuggle a float seed, a string word count or a NaN.
_PARAM_TYPES = {"method": str, "features": str, "max_side": int, "max_features": int, "seed": int,
                "n_samples": int, "alpha": float, "new_place_prior": float, "p_z_given_e": float,
                "p_z_given_not_e": float, "accept_threshold": float}

_KIND_NAMES = {int: "a whole number", float: "a finite number", str: "text"}


def _check_params(params) -> None:
    if not isinstance(params, dict):
        raise ValueError("params is not a JSON object")
    for name, kind in _PARAM_TYPES.items():
        value = params.get(name)
        ok = (isinstance(value, int) if kind is int else
              isinstance(value, (int, float)) and math.isfinite(value) if kind is float else isinstance(value, kind))
        if isinstance(value, bool) or not ok:
            raise ValueError(f"parameter {name} = {value!r} is not {_KIND_NAMES[kind]}")
    threshold = params.get("gist_threshold_")
    if params["method"] == "fabmap-star" and not (isinstance(threshold, (int, float)) and math.isfinite(threshold)
                                                  and threshold >= 0):
        raise ValueError(f"a FAB-MAP* model with theta_GIST {threshold!r}")
    if params["method"] == "fabmap" and threshold is not None:
        raise ValueError("a FAB-MAP model with a theta_GIST: FAB-MAP keeps every frame")


def _unpack(packed: np.ndarray, k: int, what: str) -> np.ndarray:
    if packed.ndim != 2 or packed.dtype != np.uint8 or packed.shape[1] != (k + 7) // 8 or packed.shape[0] < 1:
        raise ValueError(f"{what} have shape {packed.shape}, expected (N >= 1, {(k + 7) // 8}) uint8")
    return np.unpackbits(packed, axis=1, count=k).astype(bool)
