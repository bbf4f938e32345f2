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

from . import fallback_lines as lines

MIN_EXAMPLES = 10  # held-out places with a right answer among the rest, needed to fit anything
# ...and needed to trust a fit: a map of 40 places (RTAB-Map) fitted temperatures that made its queries
# worse (ECE 0.05 -> 0.22 at 500 words, 0.13 -> 0.50 at 300) and that failed 5-fold cross-validation on
# its own held-out places; 200 (Gardens Point) fitted ones that helped (0.68 -> 0.16). Ten a bin of the ECE.
MIN_TRUSTED = 100

__all__ = ["MIN_EXAMPLES", "MIN_TRUSTED", "Calibration", "CalibrationFit", "HeldOut", "held_out_examples", "near_places",
           "fit_calibration", "fit_map_calibration", "log_posterior"]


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
    here : ndarray of shape (H, N), bool, optional
        The places within the tolerance of each problem's best place (what ``p_here`` sums).
    """

    log_lik: np.ndarray
    new_log_lik: np.ndarray
    correct: np.ndarray
    here: np.ndarray | None = None


def log_posterior(log_lik, new_log_lik, log_place_prior, log_new_prior, calibration: Calibration) -> np.ndarray:
    """``log p(L | Z)`` for the places, then the new place; rows of (..., N + 1).

    ``log_lik`` (..., N), ``new_log_lik`` (...,); -inf likelihoods get probability 0.
    """
    t = calibration.temperature
    log_lik = np.asarray(log_lik, dtype=np.float64)
    new = np.asarray(new_log_lik, dtype=np.float64)[..., None] / t + log_new_prior + calibration.new_place_offset
    joint = np.concatenate([log_lik / t + log_place_prior, new], axis=-1)
    return joint - logsumexp(joint, axis=-1, keepdims=True)


def near_places(place, place_frames, positions=None, tolerance_m: float = 0.4, tolerance_frames: int = 3) -> np.ndarray:
    """The places within the tolerance of ``place``, itself included, (N,) bool: within
    ``tolerance_m`` metres of its position when the map has poses (``positions`` (N, 3)),
    else within ``tolerance_frames`` route frames of its frame."""
    frames = np.asarray(place_frames)
    if positions is not None:
        positions = np.asarray(positions)
        return np.linalg.norm(positions - positions[place], axis=1) <= tolerance_m
    return np.abs(frames - frames[place]) <= tolerance_frames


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
    here = np.zeros((len(held), n), dtype=bool)
    for row, j in enumerate(held):
        z = fabmap.places[j]
        removed = np.abs(frames - frames[j]) <= gap
        log_lik[row] = np.where(removed, -np.inf, fabmap.log_likelihoods(z))
        new_log_lik[row] = fabmap.new_place_log_likelihood(z)
        correct[row] = near_places(j, frames, positions, tolerance_m, tolerance_frames) & ~removed
        best = int(np.argmax(log_lik[row]))
        here[row] = near_places(best, frames, positions, tolerance_m, tolerance_frames) & ~removed
    return HeldOut(log_lik, new_log_lik, correct, here)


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


# -- the fit as the localizer uses it: calibrated and here, each trusted or not --------

@dataclass(frozen=True)
class CalibrationFit:
    """What a map fits: the calibrated posterior's and ``here``'s temperature and offset,
    and, for each, why it fell back to the paper's posterior (None: it did not)."""

    calibrated: Calibration = Calibration()
    here: Calibration = Calibration()
    calibrated_fallback: str | None = None
    here_fallback: str | None = None

    def warning(self) -> str | None:
        """One line naming why a posterior is the paper's, or None when both were fitted."""
        if self.calibrated_fallback and self.calibrated_fallback == self.here_fallback:
            return lines.BOTH.format(why=self.calibrated_fallback)
        parts = [lines.ONE.format(name=name, why=why) for name, why in
                 (("p_calibrated", self.calibrated_fallback), ("p_here", self.here_fallback)) if why]
        return "; ".join(parts) or None


# Held-out top-1 at most this far from chance towards 1: the map's neighbours do not look alike.
ORDER_LIFT = 1 / 3


def _best_rows(examples: HeldOut) -> np.ndarray:
    return np.argmax(examples.log_lik, axis=1)


def _order_problem(examples: HeldOut, has_poses: bool) -> str | None:
    """Why the map's 'right answers' cannot be trusted: the places within the tolerance of a
    held-out place are no likelier to be its best match than any other place."""
    rows = examples.correct.any(axis=1)
    correct = examples.correct[rows]
    top1 = float(np.mean(correct[np.arange(len(correct)), _best_rows(examples)[rows]]))
    candidates = np.isfinite(examples.log_lik[rows]).sum(axis=1)
    chance = float(np.mean(correct.sum(axis=1) / np.maximum(candidates, 1)))
    if top1 > chance + ORDER_LIFT * (1 - chance):
        return None
    return lines.NOT_IN_ORDER.format(top1=f"{top1:.2f}", chance=f"{chance:.2f}",
                                     hint=lines.POSES_HINT if has_poses else lines.ORDER_HINT)


def _bound_problem(calibration: Calibration) -> str | None:
    log_t = np.log(calibration.temperature)
    if LOG_T_RANGE[0] + 1e-3 < log_t < LOG_T_RANGE[1] - 1e-3:
        return None
    return lines.AT_BOUND.format(temperature=f"{calibration.temperature:.3g}", low=f"{np.exp(LOG_T_RANGE[0]):.3g}",
                                 high=f"{np.exp(LOG_T_RANGE[1]):.3g}")


def _held_out_ece(probability, right) -> float:
    from .evaluation import expected_calibration_error

    return expected_calibration_error(np.clip(probability, 0.0, 1.0), right)  # a sum may pass 1 by rounding


def _best_probability(examples: HeldOut, log_place_prior, log_new_prior, calibration: Calibration) -> np.ndarray:
    logp = log_posterior(examples.log_lik, examples.new_log_lik, log_place_prior, log_new_prior, calibration)
    return np.exp(logp[np.arange(len(logp)), _best_rows(examples)])


def _here_log_probabilities(examples: HeldOut, log_place_prior, log_new_prior, calibration: Calibration):
    """``log p_here`` and ``log (1 - p_here)`` of each problem, (H,) each."""
    logp = log_posterior(examples.log_lik, examples.new_log_lik, log_place_prior, log_new_prior, calibration)
    inside = np.concatenate([examples.here, np.zeros((len(logp), 1), bool)], axis=1)
    return (logsumexp(np.where(inside, logp, -np.inf), axis=1),
            logsumexp(np.where(inside, -np.inf, logp), axis=1))


def _here_negative_log_likelihood(params, examples, right, log_place_prior, log_new_prior) -> float:
    cal = Calibration(float(np.exp(np.clip(params[0], *LOG_T_RANGE))), float(np.clip(params[1], -1e3, 1e3)))
    log_here, log_elsewhere = _here_log_probabilities(examples, log_place_prior, log_new_prior, cal)
    return -float(np.sum(np.where(right, log_here, log_elsewhere)))


def fit_here(examples: HeldOut, log_place_prior: float, log_new_prior: float, start: Calibration) -> Calibration:
    """The temperature and offset under which ``p_here`` (the posterior mass within the
    tolerance of the best place) best forecasts whether that best place is right: the
    Bernoulli likelihood of each held-out problem's outcome, maximised from ``start``."""
    from scipy.optimize import minimize  # here, not at the top: importing it adds 0.3 s to the app's start

    right = examples.correct[np.arange(len(examples.correct)), _best_rows(examples)]
    x0 = np.array([np.log(start.temperature), start.new_place_offset])
    result = minimize(_here_negative_log_likelihood, x0, args=(examples, right, log_place_prior, log_new_prior),
                      method="Nelder-Mead", options={"xatol": 1e-3, "fatol": 1e-4, "maxiter": 400})
    log_t, offset = result.x
    return Calibration(float(np.exp(np.clip(log_t, *LOG_T_RANGE))), float(np.clip(offset, -1e3, 1e3)))


def fit_map_calibration(examples: HeldOut, log_place_prior: float, log_new_prior: float, *,
                        has_poses: bool) -> CalibrationFit:
    """Fit ``calibrated`` and ``here`` on held-out map places (``examples`` with ``here``),
    each falling back to the paper's posterior when its fit cannot be trusted:

    - the right answers look no likelier than any place (file order is not capture
      order, or the poses belong to other images) (both);
    - fewer than MIN_TRUSTED held-out places have a right answer (both);
    - the temperature ends at its bound (the one fitted);
    - the fit raises the held-out ECE above the paper's (the one fitted): calibration never
      makes the map's own problems less honest.
    """
    with_answer = int(np.count_nonzero(examples.correct.any(axis=1)))
    why = None
    if with_answer >= MIN_EXAMPLES:  # enough to tell whether the file order is the capture order
        why = _order_problem(examples, has_poses)
    if why is None and with_answer < MIN_TRUSTED:
        why = lines.TOO_FEW.format(with_answer=with_answer, problems=len(examples.correct), needed=MIN_TRUSTED)
    if why:
        return CalibrationFit(calibrated_fallback=why, here_fallback=why)
    paper = Calibration()
    right = examples.correct[np.arange(len(examples.correct)), _best_rows(examples)]

    calibrated = fit_calibration(examples, log_place_prior, log_new_prior)
    calibrated_why = _bound_problem(calibrated)
    if calibrated_why is None:
        before = _held_out_ece(_best_probability(examples, log_place_prior, log_new_prior, paper), right)
        after = _held_out_ece(_best_probability(examples, log_place_prior, log_new_prior, calibrated), right)
        if after > before:
            calibrated_why = lines.RAISES_ECE.format(before=f"{before:.3f}", after=f"{after:.3f}")

    here = fit_here(examples, log_place_prior, log_new_prior, calibrated if calibrated_why is None else paper)
    here_why = _bound_problem(here)
    if here_why is None:
        def here_ece(cal):
            return _held_out_ece(np.exp(_here_log_probabilities(examples, log_place_prior, log_new_prior, cal)[0]), right)

        before, after = here_ece(paper), here_ece(here)
        if after > before:
            here_why = lines.RAISES_HERE_ECE.format(before=f"{before:.3f}", after=f"{after:.3f}")
    return CalibrationFit(paper if calibrated_why else calibrated, paper if here_why else here,
                          calibrated_why, here_why)
