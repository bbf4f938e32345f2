"""Held-out problems with a known answer, for the calibration's tests and its fall-back line's."""
from __future__ import annotations

import numpy as np

from visilab.localization.calibration import Calibration, HeldOut, log_posterior

LOG_PLACE, LOG_NEW = np.log(0.9 / 20), np.log(0.1)


def sampled_problems(temperature, offset, n_problems=3000, n_places=20, seed=0) -> HeldOut:
    """Likelihoods whose posterior at (temperature, offset) is the truth: each answer is
    drawn from it."""
    rng = np.random.default_rng(seed)
    log_lik = rng.normal(0, 30, (n_problems, n_places))
    new_log_lik = rng.normal(0, 30, n_problems)
    posterior = np.exp(log_posterior(log_lik, new_log_lik, LOG_PLACE, LOG_NEW, Calibration(temperature, offset)))
    answers = np.array([rng.choice(n_places + 1, p=p / p.sum()) for p in posterior])
    correct = np.zeros((n_problems, n_places), dtype=bool)
    rows = np.flatnonzero(answers < n_places)
    correct[rows, answers[rows]] = True
    return HeldOut(log_lik, new_log_lik, correct)


def with_best_as_here(problems: HeldOut) -> HeldOut:
    """``problems`` whose ``here`` is the best place alone (no neighbours)."""
    here = np.zeros_like(problems.correct)
    here[np.arange(len(here)), np.argmax(problems.log_lik, axis=1)] = True
    return HeldOut(problems.log_lik, problems.new_log_lik, problems.correct, here)


def shuffled(problems: HeldOut, seed=2) -> HeldOut:
    """``problems`` whose right answers belong to other problems: they look like any place
    (a map whose file order is not its capture order)."""
    correct = np.random.default_rng(seed).permutation(problems.correct)
    return HeldOut(problems.log_lik, problems.new_log_lik, correct, problems.here)
