"""Calibrating FAB-MAP's posterior on the map traversal alone.

FAB-MAP's log-likelihoods sum one term per word over thousands of words that are far
from independent, so they are sharper than the evidence: the best place gets p = 0.999
where it is right 84% of the time; and the new place's likelihood, a different kind of
model, can sit far above or below the places', so the same theta means different things
on different data. Two numbers fix both, as Platt scaling or temperature scaling does
for a classifier:

``log p(L_i | Z) = log p(Z | L_i) / T + log p(L_i) - C`` and
``log p(L_new | Z) = log p(Z | L_new) / T + log p(L_new) + b - C``

with a temperature ``T`` and a new-place offset ``b`` fitted by maximum likelihood.

Nothing is fitted on queries. The examples are the map's own places, each held out in
turn (:func:`held_out_examples`): place j's observation is localised against the map
without the places whose frames lie within ``gap`` frames of j, and the right answer is
any remaining place within the tolerance of j (metres when the map has poses, route
frames otherwise), or the new place when none remains. The default ``gap=0`` leaves out
place j alone: leaving out its neighbours too (``gap=1``, 2) makes the held-out problems
harder than a query from another traversal, and the fitted temperature then makes the
built-in library and RTAB-Map under-confident (docs/calibration.md has the numbers).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.special import logsumexp

MIN_EXAMPLES = 10  # held-out places with a right answer among the rest, needed to fit anything

__all__ = ["MIN_EXAMPLES", "Calibration", "HeldOut", "held_out_examples", "fit_calibration", "log_posterior"]


@dataclass(frozen=True)
class Calibration:
    """A temperature on every log-likelihood and an offset on the new place's."""

    temperature: float = 1.0
    new_place_offset: float = 0.0

    def __post_init__(self):
        if not (np.isfinite(self.temperature) and self.temperature > 0):
            raise ValueError(f"temperature must be a number > 0, got {self.temperature}")
        if not np.isfinite(self.new_place_offset):
            raise ValueError(f"new_place_offset must be finite, got {self.new_place_offset}")


@dataclass
class HeldOut:
    """Localisation problems with known answers, built from the map alone.

    log_lik : ndarray of shape (H, N), ``log p(Z_h | L_i)``; -inf for places left out of problem h
    new_log_lik : ndarray of shape (H,), ``log p(Z_h | L_new)``
    correct : ndarray of shape (H, N), bool; no True in a row: the new place is the answer
    """

    log_lik: np.ndarray
    new_log_lik: np.ndarray
    correct: np.ndarray


def log_posterior(log_lik, new_log_lik, log_place_prior, log_new_prior, calibration: Calibration) -> np.ndarray:
    """``log p(L | Z)`` for the places, then the new place; rows of (..., N + 1).

    ``log_lik`` (..., N), ``new_log_lik`` (...,); -inf likelihoods get probability 0.
    """
    t = calibration.temperature
    log_lik = np.asarray(log_lik, dtype=np.float64)
    new = np.asarray(new_log_lik, dtype=np.float64)[..., None] / t + log_new_prior + calibration.new_place_offset
    joint = np.concatenate([log_lik / t + log_place_prior, new], axis=-1)
    return joint - logsumexp(joint, axis=-1, keepdims=True)


def held_out_examples(fabmap, place_frames, positions=None, *, gap: int = 0, tolerance_m: float = 0.4,
                      tolerance_frames: int = 3, every: int = 1) -> HeldOut:
    """Each ``every``-th place localised against the map without itself and its neighbours.

    Parameters
    ----------
    fabmap : FabMap
    place_frames : ndarray of shape (N,), int
        Each place's frame index in the map traversal (route order).
    positions : ndarray of shape (N, 3), optional
        Place positions: the right answers lie within ``tolerance_m`` of the held-out
        place; without them, within ``tolerance_frames`` route frames.
    gap : int
        Places whose frame is within this many frames of the held-out one are left out
        with it (``gap=0``: only itself).
    """
    frames = np.asarray(place_frames, dtype=np.int64)
    n = len(frames)
    held = np.arange(0, n, max(1, int(every)))
    log_lik = np.empty((len(held), n))
    new_log_lik = np.empty(len(held))
    correct = np.zeros((len(held), n), dtype=bool)
    for row, j in enumerate(held):
        z = fabmap.places[j]
        removed = np.abs(frames - frames[j]) <= gap
        log_lik[row] = np.where(removed, -np.inf, fabmap.log_likelihoods(z))
        new_log_lik[row] = fabmap.new_place_log_likelihood(z)
        if positions is not None:
            near = np.linalg.norm(np.asarray(positions) - positions[j], axis=1) <= tolerance_m
        else:
            near = np.abs(frames - frames[j]) <= tolerance_frames
        correct[row] = near & ~removed
    return HeldOut(log_lik, new_log_lik, correct)


# The fit's likelihood is a mixture (robust to outliers): with probability OUTLIERS a
# held-out problem's answer is any of its candidates. Some problems have no good answer
# left once their place is held out: a robot turning on the spot sees each heading once,
# so without it the nearest heading is 15 degrees away, and FAB-MAP picks the same heading
# at another corner by hundreds of nats. Unbounded, those few set the temperature (19 to
# 24 on some library seeds: then almost nothing reaches p = 0.9); in the mixture each
# costs at most log(candidates / OUTLIERS), 8.5 nats for 500 places.
OUTLIERS = 0.1
# T >= 1: FAB-MAP multiplies the evidence of correlated words, so it can only overstate
# it. A flat floor on each problem's probability was tried instead: it let T fall to 0
# (every answer certain) where most held-out problems are easy (Gardens Point FAB-MAP*).
LOG_T_RANGE = (0.0, 20.0)


def _negative_log_likelihood(params, examples: HeldOut, log_place_prior, log_new_prior) -> float:
    cal = Calibration(float(np.exp(np.clip(params[0], *LOG_T_RANGE))), float(params[1]))
    logp = log_posterior(examples.log_lik, examples.new_log_lik, log_place_prior, log_new_prior, cal)
    target = np.concatenate([examples.correct, ~examples.correct.any(axis=1, keepdims=True)], axis=1)
    right = logsumexp(np.where(target, logp, -np.inf), axis=1)
    candidates = np.isfinite(examples.log_lik).sum(axis=1) + 1
    return -float(np.sum(np.logaddexp(np.log1p(-OUTLIERS) + right, np.log(OUTLIERS / candidates))))


def fit_calibration(examples: HeldOut, log_place_prior: float, log_new_prior: float) -> Calibration:
    """The temperature and new-place offset that maximise the probability the posterior
    gives the right answers of ``examples`` (any correct place, or the new place), in a
    mixture with OUTLIERS of answers drawn at random (a robust likelihood: a few problems
    without a good answer do not set it), with T >= 1.

    ``log_place_prior`` (one place) and ``log_new_prior`` are the priors the posterior uses.
    With fewer than MIN_EXAMPLES held-out places that have a right answer among the rest
    (a map of a few far-apart frames), there is nothing to learn a temperature from: the
    identity is returned.
    """
    from scipy.optimize import minimize  # here, not at the top: importing it adds 0.3 s to the app's start

    if np.count_nonzero(examples.correct.any(axis=1)) < MIN_EXAMPLES:
        return Calibration()
    finite = np.where(np.isfinite(examples.log_lik), examples.log_lik, np.nan)
    # Start where the likelihoods spread over a few nats: their spread per problem.
    spread = float(np.nanmedian(np.nanstd(finite, axis=1))) if np.isfinite(finite).any() else 1.0
    start = np.array([np.log(max(spread, 1.0)), 0.0])
    result = minimize(_negative_log_likelihood, start, args=(examples, log_place_prior, log_new_prior),
                      method="Nelder-Mead", options={"xatol": 1e-4, "fatol": 1e-6, "maxiter": 2000})
    log_t, offset = result.x
    return Calibration(float(np.exp(np.clip(log_t, *LOG_T_RANGE))), float(np.clip(offset, -1e3, 1e3)))
