"""FAB-MAP likelihoods against brute-force enumeration; the fast path against the full one."""
from __future__ import annotations

import itertools
import math

import numpy as np
import pytest

from visilab.localization import ChowLiuTree, DetectorModel, FabMap, learn_chow_liu


def tiny_tree(rng, k=4):
    parents = np.array([-1] + [int(rng.integers(0, q)) for q in range(1, k)])
    cond = rng.uniform(0.1, 0.9, (k, 2))
    marg = rng.uniform(0.2, 0.6, k)
    cond[0] = marg[0]
    return ChowLiuTree(parents, marg, cond)


def brute_force_likelihood(tree, place_obs, z, d1, d0, mean_field=False):
    """sum over every hidden appearance e in {0,1}^K of prod_q p(z_q | e_q, z_p) p(e_q | L)."""
    k = tree.n_words

    def p_z_given_e(s, e):
        p1 = d1 if e else d0
        return p1 if s else 1 - p1

    def p_e_given_place(q, e):
        m = tree.marginals_[q]
        if mean_field:
            return m if e else 1 - m
        o = place_obs[q]
        num1 = p_z_given_e(o, 1) * m
        num0 = p_z_given_e(o, 0) * (1 - m)
        p1 = num1 / (num1 + num0)
        return p1 if e else 1 - p1

    def p_z_given_e_parent(q, s, e, zp):
        if tree.parents_[q] < 0:
            return p_z_given_e(s, e)
        m = tree.marginals_[q]

        def unnorm(v):
            c = tree.conditionals_[q, zp]
            return p_z_given_e(v, e) * (c if v else 1 - c) / (m if v else 1 - m)

        return unnorm(s) / (unnorm(0) + unnorm(1))

    total = 0.0
    for e in itertools.product((0, 1), repeat=k):
        term = 1.0
        for q in range(k):
            p = tree.parents_[q]
            zp = int(z[p]) if p >= 0 else 0
            term *= p_z_given_e_parent(q, int(z[q]), e[q], zp) * p_e_given_place(q, e[q])
        total += term
    return total


@pytest.mark.parametrize("d0", [0.0, 0.05])
def test_likelihoods_equal_brute_force_enumeration(d0):
    rng = np.random.default_rng(0)
    tree = tiny_tree(rng)
    places = rng.random((3, 4)) < 0.5
    fm = FabMap(tree, places, DetectorModel(0.39, d0))
    for z in itertools.product((0, 1), repeat=4):
        z = np.array(z, dtype=bool)
        expected = [math.log(brute_force_likelihood(tree, places[i], z, 0.39, d0)) for i in range(3)]
        np.testing.assert_allclose(fm.log_likelihoods(z, "full"), expected, rtol=1e-5, atol=1e-5)
        mf = math.log(brute_force_likelihood(tree, None, z, 0.39, d0, mean_field=True))
        assert fm.new_place_log_likelihood(z) == pytest.approx(mf, rel=1e-9, abs=1e-9)


def test_likelihood_is_a_distribution_over_observations():
    rng = np.random.default_rng(1)
    tree = tiny_tree(rng, k=5)
    places = rng.random((2, 5)) < 0.5
    fm = FabMap(tree, places, DetectorModel(0.39, 0.01))
    all_z = np.array(list(itertools.product((0, 1), repeat=5)), dtype=bool)
    total = sum(np.exp(fm.log_likelihoods(z)) for z in all_z)
    np.testing.assert_allclose(total, [1.0, 1.0], rtol=1e-5)


def test_posterior_is_bayes_rule_with_the_new_place():
    rng = np.random.default_rng(2)
    tree = tiny_tree(rng)
    places = rng.random((3, 4)) < 0.5
    samples = rng.random((4, 4)) < 0.5
    for method in ("mean-field", "sampling"):
        fm = FabMap(tree, places, DetectorModel(0.39, 0.0), new_place=method, samples=samples, new_place_prior=0.2)
        z = np.array([1, 0, 1, 1], dtype=bool)
        lik = [brute_force_likelihood(tree, places[i], z, 0.39, 0.0) for i in range(3)]
        if method == "sampling":
            new = np.mean([brute_force_likelihood(tree, s, z, 0.39, 0.0) for s in samples])
        else:
            new = brute_force_likelihood(tree, None, z, 0.39, 0.0, mean_field=True)
        joint = np.array([li * 0.8 / 3 for li in lik] + [new * 0.2])
        np.testing.assert_allclose(fm.posterior(z), joint / joint.sum(), rtol=1e-5)


@pytest.mark.parametrize("d0", [0.0, 0.005])
def test_fast_path_equals_full_path(d0):
    rng = np.random.default_rng(3)
    k, n = 300, 200
    train = rng.random((150, k)) < rng.uniform(0.01, 0.2, k)
    tree = learn_chow_liu(train)
    places = rng.random((n, k)) < rng.uniform(0.01, 0.2, k)
    fm = FabMap(tree, places, DetectorModel(0.39, d0))
    for _ in range(20):
        z = rng.random(k) < 0.08
        full = fm.log_likelihoods(z, "full")
        fast = fm.log_likelihoods(z, "fast")
        np.testing.assert_allclose(fast, full, rtol=1e-5, atol=1e-2)
        assert int(np.argmax(fast)) == int(np.argmax(full))
        np.testing.assert_allclose(fm.posterior(z, "fast"), fm.posterior(z, "full"), atol=1e-4)
    empty = np.zeros(k, dtype=bool)
    np.testing.assert_allclose(fm.log_likelihoods(empty, "fast"), fm.log_likelihoods(empty, "full"), atol=1e-2)


def test_a_query_equal_to_a_place_prefers_that_place():
    rng = np.random.default_rng(4)
    k = 200
    train = rng.random((100, k)) < 0.1
    tree = learn_chow_liu(train)
    places = rng.random((30, k)) < 0.1
    fm = FabMap(tree, places)
    for i in (0, 7, 29):
        post = fm.posterior(places[i])
        assert int(np.argmax(post)) == i and post[i] > 0.9


def test_rejects_inconsistent_input():
    rng = np.random.default_rng(5)
    tree = tiny_tree(rng)
    with pytest.raises(ValueError, match="places"):
        FabMap(tree, np.zeros((2, 5), dtype=bool))
    with pytest.raises(ValueError, match="samples"):
        FabMap(tree, np.zeros((2, 4), dtype=bool), new_place="sampling")
    with pytest.raises(ValueError, match="p\\(z\\|not e\\)"):
        DetectorModel(0.3, 0.5)
    fm = FabMap(tree, np.zeros((2, 4), dtype=bool))
    with pytest.raises(ValueError, match="shape"):
        fm.posterior(np.zeros(5, dtype=bool))
