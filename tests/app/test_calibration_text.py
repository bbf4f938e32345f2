"""The calibration's fall-back line, made by the calibration code, shown in Vietnamese."""
import re

import numpy as np
import pytest

from visilab.app import i18n
from visilab.app.calibration_text import translated_warning
from visilab.localization.calibration import (
    MIN_TRUSTED,
    Calibration,
    CalibrationFit,
    HeldOut,
    _bound_problem,
    fit_map_calibration,
    log_posterior,
)

LOG_PLACE, LOG_NEW = np.log(0.9 / 20), np.log(0.1)


@pytest.fixture
def vietnamese():
    before = i18n._state["language"]
    i18n.set_language("vi")
    yield
    i18n._state["language"] = before


def problems(count: int, shuffled: bool = False) -> HeldOut:
    """Held-out problems whose answers follow the posterior at T = 12 (or are shuffled)."""
    rng = np.random.default_rng(0)
    log_lik, new_log_lik = rng.normal(0, 30, (count, 20)), rng.normal(0, 30, count)
    posterior = np.exp(log_posterior(log_lik, new_log_lik, LOG_PLACE, LOG_NEW, Calibration(12.0, -2.0)))
    answers = np.array([rng.choice(21, p=p / p.sum()) for p in posterior])
    correct = np.zeros((count, 20), bool)
    correct[np.flatnonzero(answers < 20), answers[answers < 20]] = True
    if shuffled:
        correct = rng.permutation(correct)
    here = np.zeros_like(correct)
    here[np.arange(count), np.argmax(log_lik, axis=1)] = True
    return HeldOut(log_lik, new_log_lik, correct, here)


def warnings_the_code_makes() -> list[str]:
    bound = _bound_problem(Calibration(1.0))
    return [fit_map_calibration(problems(MIN_TRUSTED), LOG_PLACE, LOG_NEW, has_poses=True).warning(),
            fit_map_calibration(problems(3000, shuffled=True), LOG_PLACE, LOG_NEW, has_poses=False).warning(),
            fit_map_calibration(problems(3000, shuffled=True), LOG_PLACE, LOG_NEW, has_poses=True).warning(),
            CalibrationFit(calibrated_fallback=bound).warning(),
            CalibrationFit(calibrated_fallback=bound, here_fallback="something new").warning()]


@pytest.mark.parametrize("index", range(5))
def test_each_fall_back_line_is_shown_in_vietnamese_with_its_numbers(vietnamese, index):
    english = warnings_the_code_makes()[index]
    shown = translated_warning(english)
    assert shown != english
    for english_words in ("falls back", "is the paper's", "held-out", "too few", "look no more", "at its bound",
                          "capture order", "belong to"):
        assert english_words not in shown, shown
    numbers = re.compile(r"\d+(?:\.\d+)?(?:e[+-]\d+)?")
    assert numbers.findall(english) == numbers.findall(shown)


def test_a_line_made_elsewhere_is_kept_as_it_is(vietnamese):
    assert translated_warning("p_here is the paper's: something new") == "p_here là của bài báo: something new"
    assert translated_warning("an old model's own words") == "an old model's own words"


def test_english_shows_the_line_unchanged():
    for english in warnings_the_code_makes():
        assert translated_warning(english) == english


def test_every_template_of_the_line_has_a_vietnamese_entry():
    """The templates live with the calibration code, outside the window's marked source."""
    from visilab.localization import fallback_lines

    catalog = i18n.catalog("vi")
    templates = fallback_lines.LINES + fallback_lines.REASONS + fallback_lines.HINTS
    assert sorted(t for t in templates if t not in catalog) == []
