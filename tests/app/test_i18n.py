"""The message catalog: the locale's choice of language, gettext's fallback to the English
msgid, and a Vietnamese entry for every msgid the source marks."""
import string
from pathlib import Path

import polib
import pytest
from babel.messages.extract import extract_from_dir

from visilab.app import i18n

ROOT = Path(__file__).resolve().parents[2]
# What docs/translating.md extracts with: tr() and N_() mark texts, on() and run_guarded() name
# the controls that the error line shows.
KEYWORDS = {"tr": None, "N_": None, "on": None, "run_guarded": None}


@pytest.fixture
def language():
    """Tests set the language; it is put back after them."""
    before = i18n._state["language"]
    yield i18n.set_language
    i18n._state["language"] = before


@pytest.mark.parametrize("environ, expected", [
    ({}, "en"),
    ({"LANG": "vi_VN.UTF-8"}, "vi"),
    ({"LANG": "vi"}, "vi"),
    ({"LANG": "C.UTF-8"}, "en"),
    ({"LANG": "en_GB.UTF-8"}, "en"),
    ({"LC_MESSAGES": "vi_VN.UTF-8", "LANG": "en_US.UTF-8"}, "vi"),
    ({"LC_ALL": "en_US.UTF-8", "LC_MESSAGES": "vi_VN.UTF-8"}, "en"),
    ({"LANGUAGE": "vi", "LC_ALL": "en_US.UTF-8"}, "vi"),
    ({"LANGUAGE": "fr:vi:en", "LANG": "en_US.UTF-8"}, "vi"),  # the first language visilab has
    ({"LANGUAGE": "", "LC_ALL": "", "LANG": "vi_VN.UTF-8"}, "vi"),  # empty counts as unset
    ({"LANGUAGE": "fr", "LANG": "vi_VN.UTF-8"}, "en"),  # none of LANGUAGE's: the msgids, as gettext
])
def test_the_locale_chooses_the_language_in_gettexts_order(environ, expected):
    assert i18n.language_from(environ) == expected


def test_english_is_the_msgid_and_vietnamese_comes_from_the_catalog(language):
    language("en")
    assert i18n.tr("evaluation") == "evaluation"
    language("vi")
    assert i18n.tr("evaluation") == "đánh giá"
    assert i18n.tr("recall") == "độ triệu hồi" and i18n.tr("precision") == "độ chính xác"
    assert i18n.tr("kept: {kept} of {total}").format(kept=286, total=500) == "giữ: 286 trên 500"


def test_a_text_without_a_translation_is_shown_in_english_and_recorded(language, tmp_path, monkeypatch):
    po = tmp_path / "visilab.po"
    po.write_text('msgid ""\nmsgstr "Content-Type: text/plain; charset=utf-8\\n"\n\n'
                  'msgid "kept"\nmsgstr "giữ"\n\n'
                  '#, fuzzy\nmsgid "dropped"\nmsgstr "bỏ"\n\n'
                  'msgid "new"\nmsgstr ""\n', encoding="utf-8")
    monkeypatch.setattr(i18n, "catalog_path", lambda code: po)
    i18n.catalog.cache_clear()
    monkeypatch.setattr(i18n, "missing", set())
    try:
        language("vi")
        assert [i18n.tr(text) for text in ("kept", "dropped", "new", "absent")] == ["giữ", "dropped", "new", "absent"]
        assert i18n.missing == {"dropped", "new", "absent"}  # a fuzzy entry is no translation (msgfmt drops it)
    finally:
        i18n.catalog.cache_clear()


def test_a_broken_catalog_is_one_error_naming_its_file(tmp_path, monkeypatch):
    po = tmp_path / "visilab.po"
    po.write_text('msgid "kept"\nmsgstr "giữ"\nmsgid\n', encoding="utf-8")  # a msgid without its text
    monkeypatch.setattr(i18n, "catalog_path", lambda code: po)
    i18n.catalog.cache_clear()
    try:
        with pytest.raises(i18n.CatalogError, match=f"^{po}: not a readable gettext catalog: .*line 3"):
            i18n.set_language("vi")
    finally:
        i18n.catalog.cache_clear()


def test_an_unknown_language_is_refused():
    with pytest.raises(ValueError, match="unknown language 'fr'"):
        i18n.set_language("fr")


def source_msgids() -> dict[str, str]:
    """Every msgid the window's source marks, with where it is first marked."""
    found = {}
    for filename, line, message, _, _ in extract_from_dir(ROOT / "app", keywords=KEYWORDS):
        found.setdefault(message, f"app/{filename}:{line}")
    return found


def test_every_marked_text_of_the_source_has_a_vietnamese_entry():
    msgids = source_msgids()
    assert len(msgids) > 150
    catalog = i18n.catalog("vi")
    missing = {where: msgid for msgid, where in msgids.items() if msgid not in catalog}
    assert missing == {}


def fields(text: str) -> list[str]:
    return sorted(name for _, name, _, _ in string.Formatter().parse(text) if name is not None)


def test_every_translation_keeps_the_placeholders_of_its_msgid():
    """tr("saved {path}").format(path=...) must work in Vietnamese too: same fields, no stray brace."""
    entries = polib.pofile(str(i18n.catalog_path("vi")))
    assert [e.msgid for e in entries if fields(e.msgid) != fields(e.msgstr)] == []


def test_every_shipped_lesson_and_lecture_text_has_a_vietnamese_entry():
    """The banner shows a lesson's title and what to look at through tr: the catalog must have them."""
    from visilab.app.lessons import shipped_lectures, shipped_lessons

    texts = [lesson for lecture in shipped_lectures() for lesson in lecture.lessons] + shipped_lessons()
    msgids = {t for lesson in texts for t in (lesson.title, lesson.look_at)} | {lec.title for lec in shipped_lectures()}
    catalog = i18n.catalog("vi")
    assert sorted(m for m in msgids if m not in catalog) == []
    steps = [lesson.look_at for lecture in shipped_lectures() for lesson in lecture.lessons]
    assert all(len(catalog[m]) <= 200 for m in steps)  # two lines of the banner at 1280 px, font scale 1.5


def test_every_pass_purpose_the_passes_table_shows_has_a_vietnamese_entry():
    """Hovering a pass's name shows its purpose through tr: every pass of every frame's recipe needs one."""
    import itertools

    from visilab.renderer.options import COUNTING_METHODS, OVERLAYS, Technique
    from visilab.renderer.passes import frame_passes

    purposes = {p.purpose
                for technique, clamp, room, front in itertools.product(Technique, *[(False, True)] * 3)
                for p in frame_passes(technique, set(COUNTING_METHODS), frozenset(OVERLAYS), clamp, room, front)}
    assert len(purposes) == 13  # 9 passes, and the shadow-map faces' 4 cases
    catalog = i18n.catalog("vi")
    assert sorted(p for p in purposes if p not in catalog) == []
