"""The window's language: ``tr(english)`` is the text in the language shown.

gettext semantics: the msgid is the English text itself, and a message the catalog
lacks (or marks fuzzy) is shown in English. The catalog is the gettext ``.po`` source
(``assets/locale/vi/LC_MESSAGES/visilab.po``), read as it is: no compiled ``.mo`` to keep
in step. Every msgid asked for is recorded, so a test can tell which shown text has
no translation. The command line stays English: only the window calls :func:`tr`.
"""
from __future__ import annotations

import os
from collections.abc import Mapping
from functools import cache

import polib

from ..assets import path as asset_path

LANGUAGES = {"en": "English", "vi": "Tiếng Việt"}  # code -> its name in itself, for the switch
DOMAIN = "visilab"
LOCALE_VARIABLES = ("LANGUAGE", "LC_ALL", "LC_MESSAGES", "LANG")  # gettext's order


class CatalogError(ValueError):
    """A catalog that cannot be read: its file and what is wrong."""


def language_from(environ: Mapping[str, str]) -> str:
    """The language the locale asks for: the first of LANGUAGE, LC_ALL, LC_MESSAGES, LANG that is set.

    ``vi...`` (``vi``, ``vi_VN.UTF-8``) is Vietnamese, anything else English; LANGUAGE may list
    several (``fr:vi``): the first one visilab has wins, as gettext does.
    """
    for name in LOCALE_VARIABLES:
        value = environ.get(name, "")
        if not value:
            continue
        for entry in value.split(":") if name == "LANGUAGE" else [value]:
            code = entry.split("_")[0].split(".")[0].lower()
            if code in LANGUAGES:
                return code
        return "en"
    return "en"


_state: dict[str, str | None] = {"language": None}  # None: from the locale, when first asked
asked: set[str] = set()  # every msgid tr was asked for
missing: set[str] = set()  # asked for in a language whose catalog has no translation


def language() -> str:
    if _state["language"] is None:
        _state["language"] = language_from(os.environ)
    return _state["language"]


def set_language(code: str) -> None:
    if code not in LANGUAGES:
        raise ValueError(f"unknown language {code!r}: one of {', '.join(LANGUAGES)}")
    catalog(code)  # a broken catalog fails here, not on the first text shown
    _state["language"] = code


def catalog_path(code: str):
    return asset_path(f"locale/{code}/LC_MESSAGES/{DOMAIN}.po")


@cache
def catalog(code: str) -> dict[str, str]:
    """msgid -> translation of the language ``code`` (English: none needed)."""
    if code == "en":
        return {}
    path = catalog_path(code)
    try:
        entries = polib.pofile(str(path), encoding="utf-8")
    except (OSError, ValueError) as exc:  # polib raises OSError on a syntax error, naming the line
        raise CatalogError(f"{path}: not a readable gettext catalog: {exc}") from None
    return {entry.msgid: entry.msgstr for entry in entries if entry.translated()}  # translated(): not fuzzy


def N_(english: str) -> str:
    """Mark ``english`` as a msgid for extraction where it is defined; :func:`tr` translates it where shown."""
    return english


def tr(english: str) -> str:
    """``english`` in the language shown; English when the catalog has no translation."""
    asked.add(english)
    if language() == "en":
        return english
    text = catalog(language()).get(english)
    if text is None:
        missing.add(english)
        return english
    return text
