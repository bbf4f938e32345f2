"""The names the localisation lab is set up by, and their defaults, in one place.

Each set of names is one :class:`~visilab.renderer.options.Choice` (a ``StrEnum``): the
command line takes its ``choices=`` and ``default=`` from here, the estimator checks its
parameters against them, and the GUI's lessons name the same members. Importing this
module costs nothing (no scipy, OpenCV or Dear PyGui).
"""
from __future__ import annotations

from ..renderer.options import Choice


class Method(Choice):
    """FAB-MAP (every frame) or FAB-MAP* (the distinct frames only)."""

    FABMAP = "fabmap"
    FABMAP_STAR = "fabmap-star"


class LikelihoodPath(Choice):
    """How ``p(Z | L_i)`` is evaluated: a dense product, or the inverted index (same scores)."""

    FULL = "full"
    FAST = "fast"


class NewPlace(Choice):
    """How ``p(Z | L_new)`` is estimated."""

    MEAN_FIELD = "mean-field"
    SAMPLING = "sampling"


class CalibrationMode(Choice):
    """Whether a temperature and new-place offset are fitted on the map's own places."""

    MAP = "map"
    NONE = "none"


class Posterior(Choice):
    """Which probability a query's answer reports as ``probability``."""

    PAPER = "paper"  # FAB-MAP's posterior of the best place, as published
    CALIBRATED = "calibrated"  # the same, tempered on held-out map places
    HERE = "here"  # the posterior mass within the tolerance of the best place


class GistReference(Choice):
    """What FAB-MAP* compares frame i's GIST with: frame i - 1 (the paper) or the last kept frame."""

    PREVIOUS = "previous"
    LAST_KEPT = "last-kept"


class FeatureKind(Choice):
    """The local features the vocabulary is built on."""

    SIFT = "sift"
    ORB = "orb"
    SURF = "surf"


class Verdict(Choice):
    """One query's outcome at a threshold, as the paper counts it."""

    TP = "TP"
    FP = "FP"
    FN = "FN"
    TN = "TN"


METHODS = tuple(Method)
DEFAULT_METHOD = Method.FABMAP_STAR
DEFAULT_PATH = LikelihoodPath.FULL
DEFAULT_NEW_PLACE = NewPlace.MEAN_FIELD
DEFAULT_CALIBRATION = CalibrationMode.MAP
DEFAULT_POSTERIOR = Posterior.PAPER  # Table 2 and theta_FABMAP = 0.4 are the paper's, on its posterior
DEFAULT_GIST_REFERENCE = GistReference.PREVIOUS
DEFAULT_FEATURES = FeatureKind.SIFT
DEFAULT_TOLERANCE = 0.4  # metres: the paper's delta
DEFAULT_TOLERANCE_FRAMES = 3  # route frames either side, for a map without poses (Gardens Point's usual truth)
