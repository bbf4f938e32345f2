"""A setting's control in the window, made from its description (``app/settings.py``).

:func:`add_control` builds it, :func:`show` puts the lab's value in it, :func:`change`
is the one way a control or a key changes a setting. Every callback is made by
:func:`visilab.app.widgets.on`.
"""
from __future__ import annotations

import dearpygui.dearpygui as dpg

from .settings import Setting
from .widgets import on, with_tooltip


def change(setting: Setting, lab, value) -> None:
    """Set ``setting`` on ``lab`` to ``value`` (checked as a lesson's value is)."""
    setting.set(lab, setting.check(value))


def _from_control(setting: Setting, lab):
    return lambda widget_value: change(setting, lab, setting.value_of(widget_value, setting.get(lab)))


def help_text(setting: Setting, texts: dict, choice=None) -> str:
    """The concept, then the keys that change it."""
    text = texts[str(choice) if setting.widget in ("checks", "presets") and choice is not None else setting.help]
    keys = [f"{key}: {what}" for key, what, _ in setting.keys
            if choice is None or setting.widget not in ("checks", "presets") or what.startswith(setting.labels[choice])]
    return text + ("\nKey " + ", ".join(keys) if keys else "")


def add_control(setting: Setting, lab, width: int, texts: dict) -> dict[str, int]:
    """The control(s) of ``setting`` in the current container: ``{name: item}``, the name being the
    setting's key, or ``key.choice`` for each checkbox or button of a choice."""
    kind, label = setting.widget, setting.label
    value = setting.widget_value(setting.get(lab)) if kind not in ("checks", "presets") else None
    if kind == "checkbox":
        item = dpg.add_checkbox(label=label, default_value=value, callback=on(label, _from_control(setting, lab)))
    elif kind == "radio":
        item = dpg.add_radio_button([setting.labels[c] for c in setting.choices], default_value=value,
                                    callback=on(label, _from_control(setting, lab)))
    elif kind == "combo":
        item = dpg.add_combo([setting.labels[c] for c in setting.choices], label=label, width=width,
                             default_value=value, callback=on(label, _from_control(setting, lab)))
    elif kind in ("slider", "slider_int"):
        add = dpg.add_slider_float if kind == "slider" else dpg.add_slider_int
        low, high = setting.limits
        item = add(label=label, width=width, default_value=value, min_value=low, max_value=high,
                   callback=on(label, _from_control(setting, lab)))
    elif kind == "toggle":
        item = dpg.add_button(label=value, callback=on(label, lambda _: change(setting, lab, not setting.get(lab))))
    elif kind == "checks":
        items = {}
        for choice in setting.choices:
            shown = setting.labels[choice]
            items[f"{setting.key}.{choice}"] = with_tooltip(dpg.add_checkbox(
                label=shown, default_value=choice in setting.get(lab),
                callback=on(f"show {shown}", _toggle_choice(setting, lab, choice))), help_text(setting, texts, choice))
        return items
    elif kind == "presets":
        items = {}
        with dpg.group():
            for choice in setting.choices:
                shown = setting.labels[choice]
                items[f"{setting.key}.{choice}"] = with_tooltip(dpg.add_button(
                    label=shown, callback=on(f"camera {shown}", _preset(setting, lab, choice))),
                    help_text(setting, texts, choice))
        return items
    else:
        raise ValueError(f"setting {setting.key} has no control of kind {kind!r}")
    return {setting.key: with_tooltip(item, help_text(setting, texts))}


def _toggle_choice(setting: Setting, lab, choice):
    def toggle(on_now) -> None:
        chosen = set(setting.get(lab))
        (chosen.add if on_now else chosen.discard)(choice)
        change(setting, lab, tuple(sorted(chosen)))
    return toggle


def _preset(setting: Setting, lab, choice):
    return lambda _: change(setting, lab, {"preset": choice})


def show(setting: Setting, items: dict[str, int], lab) -> None:
    """The control(s) show the lab's value (after a lesson or a key changed it)."""
    value = setting.get(lab)
    if setting.widget == "checks":
        for choice in setting.choices:
            dpg.set_value(items[f"{setting.key}.{choice}"], choice in value)
    elif setting.widget == "toggle":
        dpg.configure_item(items[setting.key], label=setting.labels.get(value, setting.label))
    elif setting.widget in ("checkbox", "radio", "combo", "slider", "slider_int"):
        dpg.set_value(items[setting.key], setting.widget_value(value))


def enable(setting: Setting, items: dict[str, int], lab) -> None:
    """Grey out the control(s) when the lab's other settings leave it nothing to change."""
    enabled = setting.applies(lab)
    names = [f"{setting.key}.{c}" for c in setting.choices] if setting.widget in ("checks", "presets") else [setting.key]
    for name in names:
        dpg.configure_item(items[name], enabled=enabled)
