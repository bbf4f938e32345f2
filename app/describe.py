"""``visilab gui --describe FILE``: every widget of the window with its label, value and
place on screen, so that a script (or the real-click test) can click what it names.

A radio button's choices, an open combo's items and the tab headers are entries of
their own; clicking the centre of an entry's rect (a checkbox's or radio choice's box:
its left end, ``"click"``) does what its label says.
"""
from __future__ import annotations

import dearpygui.dearpygui as dpg

KINDS = {
    "mvButton": "button", "mvCheckbox": "checkbox", "mvRadioButton": "radio", "mvSliderFloat": "slider",
    "mvSliderInt": "slider", "mvCombo": "combo", "mvInputText": "input", "mvTab": "tab", "mvImage": "image",
    "mvTreeNode": "tree node", "mvCollapsingHeader": "header",
}
_CLOSED: dict[int, dict] = {}  # combo -> its rect while closed
# Dear ImGui's default style, in pixels (the font scale scales the font alone: its size is the loaded font's).
FRAME_PADDING_Y, ITEM_SPACING, INNER_SPACING, POPUP_PADDING_Y = 3, (8, 4), 4, 8


def describe_window(app) -> dict:
    """The window's client area in screen pixels and its widgets in window pixels."""
    x, y = dpg.get_viewport_pos()
    widgets = []
    for lab, area in app.areas.items():
        for item, within in _items_under(area):
            widgets.extend(entry | {"within": list(within)} for entry in _entries(item, lab, app.fonts))
    for item, within in _items_under(app.banner):  # save lesson, dismiss: of the window, not of a lab
        widgets.extend(entry | {"within": list(within)} for entry in _entries(item, None, app.fonts))
    # Each lab's panel (a child window has no rect of its own: its place in the main window, which
    # fills the viewport): what lies past its edge is cut off.
    areas = {lab: [*(int(v) for v in dpg.get_item_pos(area)), dpg.get_item_width(area), dpg.get_item_height(area)]
             for lab, area in app.areas.items()}
    return {"window": {"x": int(x), "y": int(y), "width": dpg.get_viewport_client_width(),
                       "height": dpg.get_viewport_client_height()},
            "areas": areas, "widgets": widgets, "labs": app.state(moving=False), "lecture": app.lecture_state()}


def _items_under(item, within: tuple[str, ...] = ()):
    """(item, the labels of the tabs and collapsing headers it lies in) for everything under ``item``."""
    for slot in range(4):
        for child in dpg.get_item_children(item, slot) or []:
            yield child, within
            kind = dpg.get_item_info(child)["type"].split("::")[-1]
            inner = within + (dpg.get_item_label(child) or "",) if kind in ("mvTab", "mvCollapsingHeader") else within
            yield from _items_under(child, inner)


def _kind(item) -> str | None:
    return KINDS.get(dpg.get_item_info(item)["type"].split("::")[-1])


def _entries(item, lab, fonts) -> list[dict]:
    kind = _kind(item)
    if kind is None:
        return []
    config = dpg.get_item_configuration(item)
    shown = bool(config.get("show", True)) and dpg.is_item_visible(item)
    x, y = (int(v) for v in dpg.get_item_rect_min(item))
    w, h = (int(v) for v in dpg.get_item_rect_size(item))
    label = config.get("label") or ""
    value = dpg.get_value(item) if kind not in ("button", "image", "tab", "tree node", "header") else None
    base = {"label": label.split("##")[0], "kind": kind, "value": _plain(value), "rect": [x, y, w, h], "lab": lab,
            "visible": shown, "enabled": bool(config.get("enabled", True)),
            "shown": bool(config.get("show", True))}
    if kind in ("slider", "combo", "input") and config.get("width", 0) > 0:
        base["frame"] = [x, y, int(config["width"]), h]  # the control itself, left of its label
        if kind == "slider":
            base["range"] = [config.get("min_value"), config.get("max_value")]
    if kind == "radio":
        return [base | {"kind": "radio", "label": label}] + _radio_choices(item, base, config, fonts)
    if kind == "combo":
        # While its list is open, Dear PyGui (2.3) reports the list's state for a combo: not visible,
        # a rect of height 0 under it. Its own place is the one seen while it was closed.
        base["open"] = bool(config.get("show", True)) and not shown and w > 0 and h == 0 and item in _CLOSED
        if base["open"]:
            base |= _CLOSED[item] | {"open": True}
        elif shown:
            _CLOSED[item] = {"rect": base["rect"], "frame": base.get("frame"), "visible": True}
        return [base] + _combo_items(item, base, config, fonts.size)
    if kind == "checkbox":
        box = fonts.size + 2 * FRAME_PADDING_Y
        base["click"] = [x + box // 2, y + h // 2]
    return [base]


def _radio_choices(item, base, config, fonts) -> list[dict]:
    x, y, w, h = base["rect"]
    items = config.get("items") or []
    if not items:
        return []
    box = fonts.size + 2 * FRAME_PADDING_Y
    entries = []
    if config.get("horizontal"):
        widths = [box + INNER_SPACING + dpg.get_text_size(str(choice), font=fonts.sans)[0] for choice in items]
        stretch = (w - ITEM_SPACING[0] * (len(items) - 1)) / sum(widths)  # calibrated on the measured width
        left = x
        for choice, width in zip(items, widths):
            width *= stretch
            entries.append(_choice(base, choice, [int(left), y, int(width), h], box))
            left += width + ITEM_SPACING[0]
    else:
        pitch = (h + ITEM_SPACING[1]) / len(items)
        for i, choice in enumerate(items):
            entries.append(_choice(base, choice, [x, int(y + i * pitch), w, int(pitch - ITEM_SPACING[1])], box))
    return entries


def _choice(base, choice, rect, box) -> dict:
    common = {key: base[key] for key in ("lab", "visible", "enabled")}
    return common | {"label": str(choice), "kind": "radio choice", "value": base["value"] == choice, "rect": rect,
                     "click": [int(rect[0] + box / 2), int(rect[1] + rect[3] / 2)]}


def _combo_items(item, base, config, font_px: int) -> list[dict]:
    """Where the items of the combo's list lie once it is open (under the combo, one a line)."""
    x, y, w, h = base.get("frame", base["rect"])
    pitch = font_px + ITEM_SPACING[1]
    top = y + h + POPUP_PADDING_Y
    common = {key: base[key] for key in ("lab", "enabled")}
    return [common | {"label": str(choice), "kind": "combo item", "value": base["value"] == choice,
                      "rect": [x, int(top + i * pitch), w, font_px], "visible": base["open"]}
            for i, choice in enumerate(config.get("items") or [])]


def _plain(value):
    if isinstance(value, float):
        return round(value, 4)
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    return value
