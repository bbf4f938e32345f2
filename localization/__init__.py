"""Localisation lab: GIST, bag of words, Chow-Liu tree, FAB-MAP and FAB-MAP*.

Public API (everything else is private to its module):

- :func:`gist_descriptor`, :func:`gist_descriptors`, :func:`gabor_bank` (``localization.gist``)
- :func:`select_distinct`, :func:`auto_threshold`, :func:`consecutive_distances` (``.distinct``)
- :class:`FeatureExtractor`, :func:`available_features` (``.features``)
- :class:`Vocabulary`, :func:`learn_vocabulary`, :func:`presence_matrix` (``.vocabulary``)
- :class:`ChowLiuTree`, :func:`learn_chow_liu`, :func:`mutual_information` (``.chow_liu``)
- :class:`DetectorModel`, :class:`FabMap` (``.fabmap``: likelihoods and posterior on word presences)
- :class:`FabMapLocalizer`, :class:`Localization`, :func:`extract_frames` (``.pipeline``: the estimator)
- :class:`Traversal`, :func:`load_traversal`, :func:`read_image` (``.dataset``)
- :func:`save_model`, :func:`load_model`, :data:`FORMAT_VERSION` (``.model_io``)
- :func:`correct_places`, :func:`correctness`, :func:`pr_table`, :func:`summarize` (``.evaluation``)
- :func:`plot_pr` (``.pr_plot``); :func:`match_panel`, :func:`plot_matches` (``.match_plot``)
"""
from .chow_liu import ChowLiuTree, learn_chow_liu, mutual_information
from .dataset import Traversal, load_traversal, read_image
from .distinct import auto_threshold, consecutive_distances, select_distinct
from .evaluation import DEFAULT_THRESHOLDS, Evaluation, correct_places, correctness, pr_table, summarize
from .fabmap import DetectorModel, FabMap
from .features import FeatureExtractor, available_features
from .gist import gabor_bank, gist_descriptor, gist_descriptors
from .model_io import FORMAT_VERSION, load_model, save_model
from .pipeline import METHODS, BadImageWarning, FabMapLocalizer, Frames, Localization, extract_frames
from .match_plot import match_panel, plot_matches
from .pr_plot import plot_pr
from .vocabulary import Vocabulary, learn_vocabulary, presence_matrix

__all__ = [
    "gist_descriptor", "gist_descriptors", "gabor_bank",
    "select_distinct", "auto_threshold", "consecutive_distances",
    "FeatureExtractor", "available_features",
    "Vocabulary", "learn_vocabulary", "presence_matrix",
    "ChowLiuTree", "learn_chow_liu", "mutual_information",
    "DetectorModel", "FabMap",
    "METHODS", "FabMapLocalizer", "Localization", "Frames", "extract_frames", "BadImageWarning",
    "Traversal", "load_traversal", "read_image",
    "FORMAT_VERSION", "save_model", "load_model",
    "DEFAULT_THRESHOLDS", "Evaluation", "correct_places", "correctness", "pr_table", "summarize",
    "plot_pr", "match_panel", "plot_matches",
]
