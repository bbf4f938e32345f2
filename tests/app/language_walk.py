"""Drive the study app in the language the locale chooses and report every text it showed.

Run as a program on a display (``test_language.py`` does): ``python language_walk.py DATASET REPORT``.
Both labs, both tabs of the localisation lab, its picture windows, the record and play
states and an error line; then the window switched live to the other language and back
(the banner's language list), and the msgids that were shown without a translation
(``visilab.app.i18n.missing``).
"""
from __future__ import annotations

import sys

import dearpygui.dearpygui as dpg
from widget_walk import frames, wait_ready, write_report

from visilab.app import gui, i18n
from visilab.app.widgets import ERRORS, fire


def texts_of(item) -> list[str]:
    """The labels and texts of ``item`` and everything under it, in layout order."""
    found = []
    config = dpg.get_item_configuration(item)
    kind = dpg.get_item_info(item)["type"].split("::")[-1]
    for key in ("label", "hint"):
        if isinstance(config.get(key), str) and config[key]:
            found.append(config[key].split("##")[0])
    if kind == "mvText":
        found.append(str(dpg.get_value(item)))
    if kind == "mvRadioButton":
        found.extend(str(choice) for choice in config.get("items") or [])
    for slot in range(4):
        for child in dpg.get_item_children(item, slot) or []:
            found.extend(texts_of(child))
    return [text for text in found if text.strip()]


def window_texts(app) -> list[str]:
    return [text for item in (app.banner, *app.areas.values()) for text in texts_of(item)]


def switch_language(app, code: str) -> None:
    """Choose ``code``'s language in the banner's list, as a user does."""
    def under(item):
        for child in dpg.get_item_children(item, 1) or []:
            yield child
            yield from under(child)
    (choice,) = [item for item in under(app.banner) if dpg.get_item_info(item)["type"].endswith("mvCombo")]
    fire(choice, i18n.LANGUAGES[code])
    frames(app)


def button(panel_area, label: str):
    """The button of the localisation panel labelled ``label`` (in the language shown)."""
    def walk(item):
        for slot in range(4):
            for child in dpg.get_item_children(item, slot) or []:
                if dpg.get_item_configuration(child).get("label") == label:
                    return child
                found = walk(child)
                if found is not None:
                    return found
        return None
    found = walk(panel_area)
    assert found is not None, f"no {label!r} in the localisation lab"
    return found


def main(dataset: str, report_path: str) -> int:
    dpg.create_context()
    app = gui.StudyApp(gui.GuiOptions(size=(1280, 800), data=dataset, screenshot="unused.png"))
    tr = i18n.tr
    seen = {}
    try:
        wait_ready(app)
        panel, area = app.localize_panel, app.areas["localize"]
        for label in (tr("play"), tr("record"), tr("explain"), tr("Chow-Liu tree"), ">"):  # their states and windows
            fire(button(area, label))
            frames(app)
        seen["playing"] = texts_of(area)
        for label in ("pause", "stop recording"):
            fire(button(area, tr(label)))
            frames(app)
        for tab in ("step", "evaluation"):
            panel.show_tab(tab)
            frames(app)
            seen[tab] = texts_of(area)
        fire(button(area, tr("load folder")))  # with the field empty: an error, shown in the error line
        frames(app)
        seen["error"] = [dpg.get_value(app.error_text)]
        ERRORS.clear()
        frames(app)
        language = i18n.language()
        report = {"language": language, "localize": seen, "render": texts_of(app.areas["render"]),
                  "windows": [text for window in dpg.get_windows() if window != dpg.get_alias_id("main")
                              for text in texts_of(window)],
                  "final": window_texts(app)}
        switch_language(app, "vi" if language == "en" else "en")
        report["switched"] = window_texts(app)
        switch_language(app, language)
        report["back"] = window_texts(app)
        report["missing"] = sorted(i18n.missing)
    finally:
        app.close()
        dpg.destroy_context()
    write_report(report_path, report)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1], sys.argv[2]))
