"""Chow-Liu: recover a known tree from its samples; conditionals and likelihoods."""
from __future__ import annotations

import itertools

import numpy as np
import pytest

from visilab.localization import ChowLiuTree, learn_chow_liu, mutual_information


def random_tree(k: int, rng: np.random.Generator) -> ChowLiuTree:
    parents = np.full(k, -1)
    for q in range(1, k):
        parents[q] = rng.integers(0, q)  # a random recursive tree rooted at 0
    order = rng.permutation(k)  # relabel so the root is not always word 0
    relabelled = np.full(k, -1)
    for q in range(k):
        if parents[q] >= 0:
            relabelled[order[q]] = order[parents[q]]
    cond = np.empty((k, 2))
    cond[:, 0] = rng.uniform(0.05, 0.2, k)
    cond[:, 1] = rng.uniform(0.8, 0.95, k)
    root = relabelled < 0
    cond[root] = 0.4
    marg = np.full(k, 0.5)  # only the root's marginal matters for sampling
    marg[root] = 0.4
    return ChowLiuTree(relabelled, marg, cond)


def test_recovers_a_known_tree_from_samples():
    rng = np.random.default_rng(0)
    truth = random_tree(12, rng)
    z = truth.sample(4000, rng)
    learned = learn_chow_liu(z)
    assert learned.edges() == truth.edges()
    # The conditionals are those of the data along the learned orientation.
    q = int(np.flatnonzero(learned.parents_ >= 0)[0])
    p = learned.parents_[q]
    n11 = np.count_nonzero(z[:, q] & z[:, p])
    assert learned.conditionals_[q, 1] == pytest.approx((n11 + 1) / (z[:, p].sum() + 2))


def test_mutual_information_is_symmetric_nonnegative_and_matches_a_direct_sum():
    rng = np.random.default_rng(1)
    z = rng.random((50, 6)) < 0.3
    z[:, 1] = z[:, 0] ^ (rng.random(50) < 0.1)
    mi = mutual_information(z, alpha=1.0)
    np.testing.assert_allclose(mi, mi.T, atol=1e-6)
    assert (mi >= -1e-6).all() and np.all(np.diag(mi) == 0)
    n = len(z)
    i, j = 0, 1
    expected = 0.0
    for a, b in itertools.product((0, 1), repeat=2):
        pab = (np.count_nonzero((z[:, i] == a) & (z[:, j] == b)) + 1) / (n + 4)
        pa = (np.count_nonzero(z[:, i] == a) + 2) / (n + 4)
        pb = (np.count_nonzero(z[:, j] == b) + 2) / (n + 4)
        expected += pab * np.log(pab / (pa * pb))
    assert mi[i, j] == pytest.approx(expected, rel=1e-4)
    assert mi[0, 1] == mi[0].max()


def test_log_prob_is_a_distribution():
    rng = np.random.default_rng(2)
    tree = random_tree(5, rng)
    all_z = np.array(list(itertools.product((0, 1), repeat=5)), dtype=bool)
    assert np.exp(tree.log_prob(all_z)).sum() == pytest.approx(1.0)


def test_rejects_bad_input():
    with pytest.raises(ValueError, match="shape"):
        learn_chow_liu(np.zeros((3, 1), dtype=bool))
    with pytest.raises(ValueError, match="binary"):
        learn_chow_liu(np.full((3, 3), 2))
    with pytest.raises(ValueError, match="root"):
        ChowLiuTree([-1, -1], [0.5, 0.5], [[0.5, 0.5], [0.5, 0.5]])
