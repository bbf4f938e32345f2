# The public API, as scikit-image writes it: lazy_loader.attach_stub (in __init__.py) reads
# these imports and loads each module on first use; editors and type checkers read them as
# imports. Ruff keeps the two lists equal (F401 for a name missing from __all__, F822 for one
# that is not imported).
from .chow_liu import ChowLiuTree, learn_chow_liu, mutual_information
from .dataset import Traversal, load_traversal, read_image
from .distinct import auto_threshold, consecutive_distances, select_distinct
from .evaluation import (
    DEFAULT_THRESHOLDS,
    Evaluation,
    correct_places,
    correctness,
    expected_calibration_error,
    pr_table,
    reliability,
    summarize,
)
from .fabmap import DetectorModel, FabMap
from .features import FeatureExtractor, available_features
from .gist import gabor_bank, gist_descriptor, gist_descriptors
from .match_plot import match_panel, plot_matches
from .model_io import FORMAT_VERSION, load_model, save_model
from .pipeline import METHODS, BadImageWarning, FabMapLocalizer, Frames, Localization, extract_frames
from .pr_plot import plot_pr
from .reliability_plot import plot_reliability, plot_reliability_panels
from .vocabulary import Vocabulary, learn_vocabulary, presence_matrix

__all__ = [
    "ChowLiuTree", "learn_chow_liu", "mutual_information", "Traversal", "load_traversal",
    "read_image", "auto_threshold", "consecutive_distances", "select_distinct",
    "DEFAULT_THRESHOLDS", "Evaluation", "correct_places", "correctness",
    "expected_calibration_error", "pr_table", "reliability", "summarize", "DetectorModel", "FabMap",
    "FeatureExtractor", "available_features", "gabor_bank", "gist_descriptor", "gist_descriptors",
    "match_panel", "plot_matches", "FORMAT_VERSION", "load_model", "save_model", "METHODS",
    "BadImageWarning", "FabMapLocalizer", "Frames", "Localization", "extract_frames", "plot_pr",
    "plot_reliability", "plot_reliability_panels", "Vocabulary", "learn_vocabulary", "presence_matrix",
]
