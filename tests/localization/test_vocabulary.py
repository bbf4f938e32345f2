"""Vocabulary: seeded k-means, quantisation to the nearest centre, word presence."""
from __future__ import annotations

import numpy as np
import pytest

from visilab.localization import Vocabulary, learn_vocabulary, presence_matrix


def test_quantize_is_the_nearest_centre():
    rng = np.random.default_rng(0)
    centers = rng.normal(size=(50, 16)).astype(np.float32)
    x = rng.normal(size=(5000, 16)).astype(np.float32)
    brute = np.argmin(((x[:, None, :] - centers[None]) ** 2).sum(axis=2), axis=1)
    assert (Vocabulary(centers).quantize(x, chunk=777) == brute).mean() > 0.999  # float32 ties aside


def test_kmeans_finds_separated_clusters_and_is_seeded():
    rng = np.random.default_rng(1)
    truth = rng.normal(scale=20, size=(8, 4))
    x = np.concatenate([c + rng.normal(size=(300, 4)) for c in truth])
    a = learn_vocabulary(x, 8, seed=3)
    b = learn_vocabulary(x, 8, seed=3)
    np.testing.assert_array_equal(a.centers_, b.centers_)
    dist = np.linalg.norm(a.centers_[:, None] - truth[None], axis=2)
    assert sorted(np.argmin(dist, axis=1).tolist()) == list(range(8))
    assert dist.min(axis=1).max() < 1.0


def test_presence_matrix():
    voc = Vocabulary(np.array([[0.0, 0.0], [10.0, 0.0], [0.0, 10.0]]))
    sets = [np.array([[0.1, 0.0], [9.0, 1.0], [0.2, 0.1]]), np.zeros((0, 2)), np.array([[1.0, 9.0]])]
    z = presence_matrix(voc, sets)
    assert z.tolist() == [[True, True, False], [False, False, False], [False, False, True]]
    assert voc.presence(sets[0]).tolist() == [True, True, False]


def test_errors():
    with pytest.raises(ValueError, match="descriptors for a vocabulary"):
        learn_vocabulary(np.zeros((5, 3)), 10)
    with pytest.raises(ValueError, match="shape"):
        Vocabulary(np.zeros((4, 3))).quantize(np.zeros((2, 2)))


def test_a_vocabulary_of_one_array_a_frame_is_the_one_of_the_stacked_descriptors():
    rng = np.random.default_rng(5)
    frames = [rng.normal(size=(n, 16)).astype(np.float32) for n in (30, 0, 55, 12, 80)]
    for max_samples in (1000, 60):  # all rows, and a subsample across the frames
        stacked = learn_vocabulary(np.concatenate(frames), 6, seed=2, max_samples=max_samples)
        listed = learn_vocabulary(frames, 6, seed=2, max_samples=max_samples)
        np.testing.assert_array_equal(listed.centers_, stacked.centers_)
