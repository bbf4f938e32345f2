"""The calibration's fall-back line, made by the calibration code, shown in Vietnamese."""
import re

import pytest
from calibration_helpers import LOG_NEW, LOG_PLACE, sampled_problems, shuffled, with_best_as_here

from visilab.app import i18n
from visilab.app.calibration_text import translated_warning
from visilab.localization.calibration import (
    MIN_TRUSTED,
    Calibration,
    CalibrationFit,
    HeldOut,
    _bound_problem,
    fit_map_calibration,
)


@pytest.fixture
def vietnamese():
    before = i18n._state["language"]
    i18n.set_language("vi")
    yield
    i18n._state["language"] = before


def problems(count: int, order_lost: bool = False) -> HeldOut:
    """Held-out problems whose answers follow the posterior at T = 12 (or belong to other problems)."""
    made = sampled_problems(12.0, -2.0, n_problems=count)
    return with_best_as_here(shuffled(made) if order_lost else made)


def warnings_the_code_makes() -> list[str]:
    bound = _bound_problem(Calibration(1.0))
    return [fit_map_calibration(problems(MIN_TRUSTED), LOG_PLACE, LOG_NEW, has_poses=True).warning(),
            fit_map_calibration(problems(3000, order_lost=True), LOG_PLACE, LOG_NEW, has_poses=False).warning(),
            fit_map_calibration(problems(3000, order_lost=True), LOG_PLACE, LOG_NEW, has_poses=True).warning(),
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
