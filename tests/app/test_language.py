"""The study app in Vietnamese, as a vi_VN.UTF-8 locale alone opens it: every text shown has a
catalog entry, the localisation lab's words are Vietnamese, and the banner's language list
switches the window live, labs as they were."""
import json
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

from visilab.app.i18n import LOCALE_VARIABLES

WALK = Path(__file__).with_name("language_walk.py")
# Names the field keeps in English, symbols and units: not words to translate.
NAMES = ("FAB-MAP*", "FAB-MAP", "theta_FABMAP", "theta_GIST", "GIST", "Chow-Liu", "theta", "TP", "FP", "FN", "TN",
         "matches.csv", "poses.csv", "map/", "query/", ".png")


@pytest.fixture(scope="module")
def reports(tmp_path_factory, display, small_library):
    dataset = small_library(5, 30)
    cache = tmp_path_factory.mktemp("language-cache")  # the second run loads the study the first trained
    walked = {}
    for language, locale in (("en", "en_US.UTF-8"), ("vi", "vi_VN.UTF-8")):
        folder = tmp_path_factory.mktemp(f"language-{language}")
        env = {k: v for k, v in os.environ.items() if k not in LOCALE_VARIABLES}
        env |= {"DISPLAY": display, "VISILAB_CACHE_DIR": str(cache), "LANG": locale}
        result = subprocess.run([sys.executable, str(WALK), str(dataset), str(folder / "report.json")],
                                capture_output=True, text=True, env=env, timeout=900, cwd=folder)
        assert result.returncode == 0, result.stderr[-3000:]
        walked[language] = json.loads((folder / "report.json").read_text(encoding="utf-8"))
    return walked


def localisation_texts(report) -> list[str]:
    return [text for key in sorted(report["localize"]) for text in report["localize"][key]] + report["windows"]


def is_words(text: str) -> bool:
    """Whether ``text`` holds a word to translate once the names, paths and numbers are taken out."""
    for name in NAMES:
        text = text.replace(name, " ")
    return re.search(r"[^\W\d_]{2,}", re.sub(r"\S*/\S*", " ", text)) is not None


def comparable(texts: list[str]) -> list[str]:
    """Texts without what changes from run to run: paths (the folder saved into) and numbers (frame times).

    The notice of the last save is the panel's, not the labs' state: a rebuilt window starts without it.
    """
    return [re.sub(r"\d+", "N", re.sub(r"\S*/\S*", "PATH", text)) for text in texts
            if not re.match(r"(saved|đã lưu) ", text)]


def test_a_vietnamese_locale_alone_chooses_vietnamese(reports):
    assert (reports["en"]["language"], reports["vi"]["language"]) == ("en", "vi")


def test_every_text_shown_in_vietnamese_has_a_catalog_entry(reports):
    assert reports["vi"]["missing"] == []


def test_the_localisation_lab_and_the_error_line_speak_vietnamese(reports):
    english, vietnamese = localisation_texts(reports["en"]), localisation_texts(reports["vi"])
    assert len(english) == len(vietnamese)  # the same window, label for label
    pairs = [(en, vi) for en, vi in zip(english, vietnamese) if is_words(en)]
    assert len(pairs) > 40
    differ = sum(en != vi for en, vi in pairs) / len(pairs)
    vietnamese_letters = sum(any(c.isalpha() and not c.isascii() for c in vi) for _, vi in pairs) / len(pairs)
    assert differ >= 0.9, [pair for pair in pairs if pair[0] == pair[1]]
    assert vietnamese_letters >= 1 / 3
    (error,) = reports["vi"]["localize"]["error"]
    assert error.startswith("lỗi ở mở thư mục: hãy gõ"), error


def test_switching_the_language_live_shows_the_window_the_other_language_opens_with(reports):
    english, vietnamese = reports["en"], reports["vi"]
    assert comparable(vietnamese["switched"]) == comparable(english["final"])
    assert comparable(english["switched"]) == comparable(vietnamese["final"])
    assert comparable(vietnamese["back"]) == comparable(vietnamese["final"])  # the labs' state survives the rebuild
