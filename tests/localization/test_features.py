"""Local features: SIFT and ORB shapes, a clear error for what is not available."""
from __future__ import annotations

import numpy as np
import pytest
from helpers import scene

from visilab.localization import FeatureExtractor, available_features


def grey(seed):
    return scene(seed).mean(axis=2).astype(np.uint8)


def test_sift_gives_128_d_descriptors():
    d = FeatureExtractor("sift")(grey(0))
    assert d.ndim == 2 and d.shape[1] == 128 and len(d) > 20 and d.dtype == np.float32


def test_orb_bits_are_unpacked_to_256_values():
    image = np.kron(grey(1), np.ones((3, 3), dtype=np.uint8))  # ORB wants larger images
    d = FeatureExtractor("orb")(image)
    assert d.shape[1] == 256 and len(d) > 0 and set(np.unique(d)) <= {0.0, 1.0}


def test_max_features_and_blank_images():
    assert len(FeatureExtractor("sift", max_features=10)(grey(2))) <= 12  # SIFT may keep ties
    assert FeatureExtractor("sift")(np.full((64, 64), 90, np.uint8)).shape == (0, 128)


def test_unknown_or_unavailable_detectors_are_clear_errors():
    with pytest.raises(ValueError, match="unknown feature kind 'akaze'"):
        FeatureExtractor("akaze")
    if "surf" not in available_features():
        with pytest.raises(ValueError, match="SURF is not available in this OpenCV build"):
            FeatureExtractor("surf")
    with pytest.raises(ValueError, match="uint8 grey"):
        FeatureExtractor("sift")(np.zeros((8, 8, 3), np.uint8))
