"""The calibration's fall-back line in the window's language.

A model keeps the line in English (``calibration_warning_``, as ``visilab train`` prints it),
made from the templates of ``localization/fallback_lines.py``; the window reads it back
against the same templates and shows it translated. A line no template matches is shown as it is.
"""
from __future__ import annotations

import re

from ..localization.fallback_lines import HINTS, LINES, REASONS
from .i18n import tr


def translated_warning(text: str) -> str:
    """``text``, a model's calibration warning, in the window's language."""
    return "; ".join(_line(part) for part in text.split("; "))


def _line(text: str) -> str:
    fields = _match(LINES, text)
    if fields is None:
        return text
    template, values = fields
    reason = _match(REASONS, values["why"])
    if reason is not None:
        why_template, why_values = reason
        if "hint" in why_values:
            why_values["hint"] = tr(why_values["hint"]) if why_values["hint"] in HINTS else why_values["hint"]
        values["why"] = tr(why_template).format(**why_values)
    return tr(template).format(**values)


def _match(templates, text: str):
    """The first template ``text`` was made from, and its fields' text."""
    for template in templates:
        found = re.fullmatch(_pattern(template), text)
        if found:
            return template, found.groupdict()
    return None


def _pattern(template: str) -> str:
    parts = re.split(r"\{(\w+)\}", template)  # literal, field, literal, field, ..., literal
    return "".join(re.escape(part) if i % 2 == 0 else f"(?P<{part}>.+?)" for i, part in enumerate(parts))
