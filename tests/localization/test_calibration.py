"""The calibration fit: it recovers a known temperature and new-place offset, and its
held-out examples leave out a place's neighbours and name the right answers."""
from __future__ import annotations

import numpy as np
import pytest
from calibration_helpers import LOG_NEW, LOG_PLACE, sampled_problems, shuffled, with_best_as_here
from scipy.special import softmax

from visilab.localization.calibration import Calibration, HeldOut, fit_calibration, fit_map_calibration, held_out_examples, log_posterior


def with_outliers(problems: HeldOut, count: int, seed=1) -> HeldOut:
    """``problems`` and ``count`` more whose right answer is 400 nats below the rest: a
    held-out place whose only look-alike was itself."""
    rng = np.random.default_rng(seed)
    log_lik = rng.normal(0, 30, (count, problems.log_lik.shape[1]))
    log_lik[:, 0] -= 400
    correct = np.zeros(log_lik.shape, dtype=bool)
    correct[:, 0] = True
    return HeldOut(np.concatenate([problems.log_lik, log_lik]),
                   np.concatenate([problems.new_log_lik, rng.normal(0, 30, count)]),
                   np.concatenate([problems.correct, correct]))


@pytest.mark.parametrize("temperature, offset", [(12.0, -2.0), (3.0, 1.5)])
def test_fit_recovers_a_known_temperature_and_offset_despite_outliers(temperature, offset):
    clean = sampled_problems(temperature, offset)
    fitted = fit_calibration(clean, LOG_PLACE, LOG_NEW)
    # The robust likelihood takes some hard clean problems for outliers: 10.6 for 12, 2.7 for 3...
    assert fitted.temperature == pytest.approx(temperature, rel=0.15)
    assert fitted.new_place_offset == pytest.approx(offset, abs=0.7)
    # ...and 3% of problems without a good answer do not move it (unbounded, T went to 15-22).
    robust = fit_calibration(with_outliers(clean, 90), LOG_PLACE, LOG_NEW)
    assert robust.temperature == pytest.approx(fitted.temperature, rel=0.02)


def test_posterior_is_tempered_and_sums_to_one():
    logp = log_posterior(np.array([0.0, -10.0]), np.array(-10.0), 0.0, 0.0, Calibration(10.0, 0.0))
    p = np.exp(logp)
    assert p.sum() == pytest.approx(1.0)
    assert p[0] == pytest.approx(softmax([0.0, -1.0, -1.0])[0])


class _Map:
    """A stand-in FabMap: a place's likelihood is minus its distance along the route."""

    def __init__(self, n):
        self.places = np.arange(n)

    def log_likelihoods(self, z):
        return -np.abs(self.places - z).astype(float)

    def new_place_log_likelihood(self, z):
        return -5.0


def test_held_out_examples_leave_out_the_neighbours_and_name_the_right_answers():
    frames = np.array([0, 1, 2, 3, 4, 10])
    examples = held_out_examples(_Map(6), frames, gap=1, tolerance_frames=3)
    # Place 2 (frame 2): frames 1-3 left out; frames 0 and 4 remain within 3 frames.
    assert np.isneginf(examples.log_lik[2, [1, 2, 3]]).all() and np.isfinite(examples.log_lik[2, [0, 4, 5]]).all()
    assert examples.correct[2].tolist() == [True, False, False, False, True, False]
    # Place 5 (frame 10): nothing remains within 3 frames: the new place is the answer.
    assert not examples.correct[5].any()
    positions = np.column_stack([frames * 0.1, np.zeros(6), np.zeros(6)])
    by_metres = held_out_examples(_Map(6), frames, positions, gap=1, tolerance_m=0.15)
    assert by_metres.correct[2].tolist() == [False] * 6  # frames 0 and 4 are 0.2 m away


def test_too_few_examples_with_a_right_answer_leave_the_posterior_alone():
    examples = sampled_problems(5.0, 0.0, n_problems=30)
    examples.correct[:] = False
    examples.correct[:5, 0] = True
    assert fit_calibration(examples, LOG_PLACE, LOG_NEW) == Calibration()


def test_a_calibration_must_be_positive_and_finite():
    with pytest.raises(ValueError, match="temperature"):
        Calibration(0.0)
    with pytest.raises(ValueError, match="offset"):
        Calibration(1.0, float("nan"))


def test_a_trusted_fit_calibrates_both_posteriors():
    fit = fit_map_calibration(with_best_as_here(sampled_problems(12.0, -2.0)), LOG_PLACE, LOG_NEW, has_poses=True)
    assert fit.warning() is None
    assert fit.calibrated.temperature == pytest.approx(12.0, rel=0.15)
    assert fit.here.temperature > 1  # the paper's posterior is over-confident for here too


def test_a_map_too_small_to_trust_keeps_the_papers_posterior():
    # 40 held-out places (the RTAB-Map samples' map) fitted temperatures that made the queries
    # worse: below MIN_TRUSTED the fit falls back, though it would have found the temperature.
    from visilab.localization.calibration import MIN_TRUSTED

    few = sampled_problems(12.0, -2.0, n_problems=MIN_TRUSTED)
    with_answer = int(few.correct.any(axis=1).sum())
    assert 10 < with_answer < MIN_TRUSTED  # enough to fit anything (and to check the file order), too few to trust
    fit = fit_map_calibration(with_best_as_here(few), LOG_PLACE, LOG_NEW, has_poses=True)
    assert fit.calibrated == fit.here == Calibration()
    assert fit.warning() == (f"calibration falls back to the paper's posterior: {with_answer} of {MIN_TRUSTED} "
                             "held-out map places have another place within the tolerance: too few to trust a fit "
                             f"(at least {MIN_TRUSTED} needed)")
    enough = sampled_problems(12.0, -2.0, n_problems=3 * MIN_TRUSTED)
    assert fit_map_calibration(with_best_as_here(enough), LOG_PLACE, LOG_NEW, has_poses=True).calibrated.temperature > 1


def test_file_order_that_is_not_capture_order_falls_back_and_says_why():
    fit = fit_map_calibration(with_best_as_here(shuffled(sampled_problems(12.0, -2.0))), LOG_PLACE, LOG_NEW,
                              has_poses=False)
    assert fit.calibrated == fit.here == Calibration()
    assert fit.warning().startswith("calibration falls back to the paper's posterior: neighbouring map frames look "
                                    "no more alike than any others")
    assert fit.warning().endswith("are the file names in capture order?")


def test_a_temperature_at_its_bound_falls_back():
    # Answers sharper than FAB-MAP's own posterior: the fit stops at T = 1, its bound.
    fit = fit_map_calibration(with_best_as_here(sampled_problems(0.3, 0.0)), LOG_PLACE, LOG_NEW, has_poses=True)
    assert fit.calibrated == Calibration() and "at its bound" in fit.calibrated_fallback
    assert fit.here == Calibration()  # p_here, sharper still, stops there too: one line names both
    assert fit.warning() == ("calibration falls back to the paper's posterior: the fitted temperature 1 is at its "
                             "bound (1 to 4.85e+08)")
