"""Localisation lab: GIST, bag of words, Chow-Liu tree, FAB-MAP and FAB-MAP*.

Public API (everything else is private to its module):

- :func:`gist_descriptor`, :func:`gist_descriptors`, :func:`gabor_bank` (``visilab.localization.gist``)
- :func:`select_distinct`, :func:`auto_threshold`, :func:`consecutive_distances` (``.distinct``)
- :class:`FeatureExtractor`, :func:`available_features` (``.features``)
- :class:`Vocabulary`, :func:`learn_vocabulary`, :func:`presence_matrix` (``.vocabulary``)
- :class:`ChowLiuTree`, :func:`learn_chow_liu`, :func:`mutual_information` (``.chow_liu``)
- :class:`DetectorModel`, :class:`FabMap` (``.fabmap``: likelihoods and posterior on word presences)
- :class:`FabMapLocalizer`, :class:`Localization`, :class:`Frames`, :func:`extract_frames`,
  :data:`METHODS`, :class:`BadImageWarning` (``.pipeline``: the estimator)
- :class:`Traversal`, :func:`load_traversal`, :func:`read_image` (``.dataset``)
- :func:`save_model`, :func:`load_model`, :data:`FORMAT_VERSION` (``.model_io``)
- :class:`Evaluation`, :func:`correct_places`, :func:`correctness`, :func:`pr_table`, :func:`summarize`,
  :func:`reliability`, :func:`expected_calibration_error`, :data:`DEFAULT_THRESHOLDS` (``.evaluation``)
- :func:`plot_pr` (``.pr_plot``); :func:`plot_reliability`, :func:`plot_reliability_panels` (``.reliability_plot``);
  :func:`match_panel`, :func:`plot_matches` (``.match_plot``)

The names are listed in ``__init__.pyi``.
"""

# Names load their module on first use, so the FAB-MAP and Chow-Liu maths import without
# OpenCV, matplotlib or GL: ``from visilab.localization import FabMap`` loads fabmap.py alone.
import lazy_loader

__getattr__, __dir__, __all__ = lazy_loader.attach_stub(__name__, __file__)
