"""Localisation lab: GIST, bag of words, Chow-Liu tree, FAB-MAP and FAB-MAP*.

Public API (everything else is private to its module):

- :func:`gist_descriptor`, :func:`gist_descriptors`, :func:`gabor_bank` (``visilab.localization.gist``)
- :func:`select_distinct`, :func:`auto_threshold`, :func:`consecutive_distances` (``.distinct``)
- :class:`FeatureExtractor`, :func:`available_features` (``.features``)
- :class:`Vocabulary`, :func:`learn_vocabulary`, :func:`presence_matrix` (``.vocabulary``)
- :class:`ChowLiuTree`, :func:`learn_chow_liu`, :func:`mutual_information` (``.chow_liu``)
- :class:`DetectorModel`, :class:`FabMap` (``.fabmap``: likelihoods and posterior on word presences)
- :class:`FabMapLocalizer`, :class:`Localization`, :func:`extract_frames` (``.pipeline``: the estimator)
- :class:`Traversal`, :func:`load_traversal`, :func:`read_image` (``.dataset``)
- :func:`save_model`, :func:`load_model`, :data:`FORMAT_VERSION` (``.model_io``)
- :func:`correct_places`, :func:`correctness`, :func:`pr_table`, :func:`summarize`,
  :func:`reliability`, :func:`expected_calibration_error` (``.evaluation``)
- :func:`plot_pr` (``.pr_plot``); :func:`plot_reliability`, :func:`plot_reliability_panels` (``.reliability_plot``);
  :func:`match_panel`, :func:`plot_matches` (``.match_plot``)
"""

# Names load their module on first use (PEP 562), so the FAB-MAP and Chow-Liu maths
# import without OpenCV, matplotlib or GL: ``from visilab.localization import FabMap``
# loads fabmap.py alone.
import importlib

_MODULE_OF = {
    "ChowLiuTree": "chow_liu",
    "learn_chow_liu": "chow_liu",
    "mutual_information": "chow_liu",
    "Traversal": "dataset",
    "load_traversal": "dataset",
    "read_image": "dataset",
    "auto_threshold": "distinct",
    "consecutive_distances": "distinct",
    "select_distinct": "distinct",
    "DEFAULT_THRESHOLDS": "evaluation",
    "Evaluation": "evaluation",
    "correct_places": "evaluation",
    "correctness": "evaluation",
    "expected_calibration_error": "evaluation",
    "reliability": "evaluation",
    "pr_table": "evaluation",
    "summarize": "evaluation",
    "DetectorModel": "fabmap",
    "FabMap": "fabmap",
    "FeatureExtractor": "features",
    "available_features": "features",
    "gabor_bank": "gist",
    "gist_descriptor": "gist",
    "gist_descriptors": "gist",
    "FORMAT_VERSION": "model_io",
    "load_model": "model_io",
    "save_model": "model_io",
    "METHODS": "pipeline",
    "BadImageWarning": "pipeline",
    "FabMapLocalizer": "pipeline",
    "Frames": "pipeline",
    "Localization": "pipeline",
    "extract_frames": "pipeline",
    "match_panel": "match_plot",
    "plot_matches": "match_plot",
    "plot_pr": "pr_plot",
    "plot_reliability": "reliability_plot",
    "plot_reliability_panels": "reliability_plot",
    "Vocabulary": "vocabulary",
    "learn_vocabulary": "vocabulary",
    "presence_matrix": "vocabulary",
}

__all__ = list(_MODULE_OF)


def __getattr__(name: str):
    if name not in _MODULE_OF:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(importlib.import_module(f".{_MODULE_OF[name]}", __name__), name)
    globals()[name] = value  # later look-ups skip this function
    return value


def __dir__():
    return sorted([*globals(), *_MODULE_OF])
