"""Local features: SIFT (default), ORB, or SURF where OpenCV offers it.

This is the only module of ``localization`` that touches OpenCV's feature detectors.
"""
from __future__ import annotations

import threading
from dataclasses import dataclass

import cv2
import numpy as np

from .limits import MAX_FEATURES, MAX_SIDE

__all__ = ["FEATURE_KINDS", "DEFAULT_MAX_FEATURES", "FeatureExtractor", "available_features"]

FEATURE_KINDS = ("sift", "orb", "surf")
# Most images reach this budget, so places see similar numbers of words. With an uneven
# count (1500: 170 to 1500 keypoints on Gardens Point) the word-rich places win FAB-MAP's
# likelihood for any word-rich query: their wrong answers had 954 words, the right ones 570.
DEFAULT_MAX_FEATURES = 600


def _surf_factory():
    xfeatures = getattr(cv2, "xfeatures2d", None)
    if xfeatures is None or not hasattr(xfeatures, "SURF_create"):
        return None
    try:
        xfeatures.SURF_create()
    except cv2.error:  # built without the non-free algorithms
        return None
    return xfeatures.SURF_create


def available_features() -> tuple[str, ...]:
    """The feature kinds this OpenCV build provides."""
    kinds = ["sift", "orb"]
    if _surf_factory() is not None:
        kinds.append("surf")
    return tuple(kinds)


@dataclass(frozen=True)
class FeatureExtractor:
    """Detects keypoints and computes descriptors on grey images.

    Parameters
    ----------
    kind : {"sift", "orb", "surf"}
        SIFT and SURF (extended) give 128-d float descriptors like the paper's SURF;
        ORB's 256-bit descriptors are unpacked to 256 values in {0, 1} so that k-means
        and Euclidean quantisation apply unchanged.
    max_features : int
        At most this many keypoints an image (the strongest ones).
    max_side : int
        Images whose longer side exceeds this are shrunk first (``INTER_AREA``). 640
        keeps Gardens Point's accuracy (960 x 540 frames) at half the SIFT time.
    """

    kind: str = "sift"
    max_features: int = DEFAULT_MAX_FEATURES
    max_side: int = 640

    def __post_init__(self):
        if self.kind not in FEATURE_KINDS:
            raise ValueError(f"unknown feature kind {self.kind!r}; choose one of {', '.join(FEATURE_KINDS)}")
        if self.kind == "surf" and _surf_factory() is None:
            raise ValueError(
                "SURF is not available in this OpenCV build (it needs opencv-contrib built with the "
                "non-free algorithms); use --features sift (128-d, like SURF) or orb"
            )
        if not (0 < int(self.max_features) <= MAX_FEATURES and 0 < int(self.max_side) <= MAX_SIDE):
            raise ValueError(f"max_features must be in 1..{MAX_FEATURES} and max_side in 1..{MAX_SIDE}, "
                             f"got {self.max_features} and {self.max_side}")

    @property
    def dimension(self) -> int:
        """Length of one descriptor."""
        return 256 if self.kind == "orb" else 128

    def _detector(self):
        local = _THREAD_LOCAL.__dict__.setdefault("detectors", {})
        key = (self.kind, self.max_features)
        if key not in local:
            if self.kind == "sift":
                local[key] = cv2.SIFT_create(nfeatures=self.max_features)
            elif self.kind == "orb":
                local[key] = cv2.ORB_create(nfeatures=self.max_features)
            else:
                local[key] = _surf_factory()(hessianThreshold=400, extended=True)
        return local[key]

    def __call__(self, grey: np.ndarray) -> np.ndarray:
        """Descriptors of one image.

        Parameters
        ----------
        grey : ndarray of shape (H, W), uint8

        Returns
        -------
        descriptors : ndarray of shape (M, self.dimension), float32
            M may be 0 for a blank image.
        """
        return self.detect(grey)[1]

    def detect(self, grey: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Keypoints and descriptors of one image: where each descriptor was taken.

        Returns
        -------
        points : ndarray of shape (M, 2), float64
            Keypoint (x, y) in ``grey``'s own pixels (before any shrinking).
        descriptors : ndarray of shape (M, self.dimension), float32
            The same rows as :meth:`__call__` gives.
        """
        grey = np.asarray(grey)
        if grey.ndim != 2 or grey.dtype != np.uint8:
            raise ValueError(f"features need a uint8 grey image of shape (H, W), got {grey.dtype} {grey.shape}")
        scale = min(1.0, self.max_side / max(grey.shape))
        if scale < 1:
            size = (max(1, round(grey.shape[1] * scale)), max(1, round(grey.shape[0] * scale)))
            grey = cv2.resize(grey, size, interpolation=cv2.INTER_AREA)
        keypoints, desc = self._detector().detectAndCompute(grey, None)
        if desc is None or len(desc) == 0:
            return np.zeros((0, 2)), np.zeros((0, self.dimension), dtype=np.float32)
        points = np.array([k.pt for k in keypoints], dtype=np.float64).reshape(-1, 2) / scale
        if self.kind == "orb":
            desc = np.unpackbits(desc, axis=1)
        elif self.kind == "surf" and len(desc) > self.max_features:
            desc, points = desc[: self.max_features], points[: self.max_features]
        return points, np.ascontiguousarray(desc, dtype=np.float32)


def compact_descriptors(descriptors: np.ndarray) -> np.ndarray:
    """As uint8 where that is exact (SIFT's and ORB's values are whole numbers in 0..255):
    a quarter of float32's memory, 77 KB a frame instead of 307. Otherwise as given."""
    d = descriptors
    if d.size and d.dtype != np.uint8 and d.min() >= 0 and d.max() <= 255 and np.array_equal(d, np.rint(d)):
        return d.astype(np.uint8)
    return d


_THREAD_LOCAL = threading.local()
