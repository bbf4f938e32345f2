"""A setting's control in the window, made from its description (``app/settings.py``).

:func:`add_control` builds it, :func:`show` puts the lab's value in it, :func:`change`
is the one way a control or a key changes a setting. Every callback is made by
:func:`visilab.app.widgets.on`.
"""
from __future__ import annotations

import dearpygui.dearpygui as dpg

from .i18n import tr
from .settings import Setting
from .widgets import help_text as help_of
from .widgets import on, with_tooltip


def change(setting: Setting, lab, value) -> None:
    """Set ``setting`` on ``lab`` to ``value`` (checked as a lesson's value is)."""
    setting.set(lab, setting.check(value))


def _shown(setting: Setting) -> dict:
    """Each choice's label in the language shown."""
    return {value: tr(label) if setting.words else label for value, label in setting.labels.items()}


def shown_value(setting: Setting, value):
    """What the control shows for ``value``."""
    if setting.to_widget is None and setting.labels:
        return _shown(setting)[value]
    return setting.widget_value(value)


def _from_control(setting: Setting, lab):
    def apply(widget_value) -> None:
        if setting.from_widget is None and setting.labels:
            by_label = {label: value for value, label in _shown(setting).items()}
            if widget_value not in by_label:
                raise ValueError(f"unknown {setting.label} {widget_value!r}")
            value = by_label[widget_value]
        else:
            value = setting.value_of(widget_value, setting.get(lab))
        change(setting, lab, value)
    return apply


def help_text(setting: Setting, texts: dict, choice=None) -> str:
    """The concept, then the keys that change it."""
    text = help_of(texts, str(choice) if setting.widget in ("checks", "presets") and choice is not None else setting.help)
    keys = [f"{key}: {tr(what)}" for key, what, _ in setting.keys
            if choice is None or setting.widget not in ("checks", "presets") or what.startswith(setting.labels[choice])]
    return text + ("\n" + tr("Keys: {keys}").format(keys=", ".join(keys)) if keys else "")


def add_control(setting: Setting, lab, width: int, texts: dict) -> dict[str, int]:
    """The control(s) of ``setting`` in the current container: ``{name: item}``, the name being the
    setting's key, or ``key.choice`` for each checkbox or button of a choice."""
    kind, label = setting.widget, tr(setting.label)
    value = shown_value(setting, setting.get(lab)) if kind not in ("checks", "presets") else None
    choices = [_shown(setting)[c] for c in setting.choices] if setting.labels else []
    if kind == "checkbox":
        item = dpg.add_checkbox(label=label, default_value=value, callback=on(setting.label, _from_control(setting, lab)))
    elif kind == "radio":
        item = dpg.add_radio_button(choices, default_value=value, callback=on(setting.label, _from_control(setting, lab)))
    elif kind == "combo":
        item = dpg.add_combo(choices, label=label, width=width, default_value=value,
                             callback=on(setting.label, _from_control(setting, lab)))
    elif kind in ("slider", "slider_int"):
        add = dpg.add_slider_float if kind == "slider" else dpg.add_slider_int
        low, high = setting.limits
        item = add(label=label, width=width, default_value=value, min_value=low, max_value=high,
                   callback=on(setting.label, _from_control(setting, lab)))
    elif kind == "toggle":
        item = dpg.add_button(label=value, callback=on(setting.label, lambda _: change(setting, lab, not setting.get(lab))))
    elif kind == "checks":
        items = {}
        for choice in setting.choices:
            items[f"{setting.key}.{choice}"] = with_tooltip(dpg.add_checkbox(
                label=tr(setting.labels[choice]), default_value=choice in setting.get(lab),
                callback=on(setting.labels[choice], _toggle_choice(setting, lab, choice))), help_text(setting, texts, choice))
        return items
    elif kind == "presets":
        items = {}
        with dpg.group():
            for choice in setting.choices:
                items[f"{setting.key}.{choice}"] = with_tooltip(dpg.add_button(
                    label=tr(setting.labels[choice]), callback=on(setting.labels[choice], _preset(setting, lab, choice))),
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
        dpg.configure_item(items[setting.key], label=tr(setting.labels.get(value, setting.label)))
    elif setting.widget in ("checkbox", "radio", "combo", "slider", "slider_int"):
        dpg.set_value(items[setting.key], shown_value(setting, value))


def enable(setting: Setting, items: dict[str, int], lab) -> None:
    """Grey out the control(s) when the lab's other settings leave it nothing to change."""
    enabled = setting.applies(lab)
    names = [f"{setting.key}.{c}" for c in setting.choices] if setting.widget in ("checks", "presets") else [setting.key]
    for name in names:
        dpg.configure_item(items[name], enabled=enabled)
