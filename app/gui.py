"""The study app: the labs in one Dear PyGui window, on the window's own GL context.

ModernGL attaches to the context Dear PyGui made current (the one shared context of
the process); the labs render into their own framebuffers and hand finished frames
to Dear PyGui as textures, then leave the GL state as they found it.
"""
from __future__ import annotations

import json
import os
import time
from dataclasses import dataclass
from pathlib import Path

import dearpygui.dearpygui as dpg

from app.errors import CliError
from app.render_lab import RenderLab
from app.render_panel import CONTROLS_WIDTH, TOOLTIP_DELAY, RenderPanel
from renderer.context import create_context, set_shared_context
from renderer.files import write_atomically

SCREENSHOT_STEP = 1 / 30  # seconds of animation per frame in screenshot runs: reproducible


@dataclass
class GuiOptions:
    labs: tuple[str, ...] = ("render", "localize")
    size: tuple[int, int] = (1280, 800)
    screenshot: str | None = None
    frames: int = 30
    font_scale: float = 1.0


def lab_image_size(window_size: tuple[int, int], labs: int) -> tuple[int, int]:
    """The rendering lab's picture: as large as its panel allows, 4:3."""
    panel_width = window_size[0] // labs
    width = max(160, panel_width - CONTROLS_WIDTH - 40)
    height = max(120, min(int(width * 3 / 4), window_size[1] - 330))
    return (height * 4 // 3) // 4 * 4, height // 4 * 4


def run(options: GuiOptions) -> int:
    if not os.environ.get("DISPLAY") and not os.environ.get("WAYLAND_DISPLAY") and os.name == "posix":
        raise CliError("no display: run on a desktop, or headless under Xvfb (xvfb-run -a visilab ...)")
    started = time.perf_counter()
    if options.screenshot:
        TOOLTIP_DELAY["seconds"] = 1e9
    dpg.create_context()
    try:
        return _run(options, started)
    finally:
        dpg.destroy_context()


def _run(options: GuiOptions, started: float) -> int:
    width, height = options.size
    dpg.create_viewport(title="visilab", width=width, height=height, vsync=False)  # the labs set the pace
    dpg.setup_dearpygui()
    dpg.show_viewport()
    dpg.render_dearpygui_frame()  # the viewport's GL context exists from here on
    ctx = create_context("attach")
    set_shared_context(ctx)
    dpg.set_global_font_scale(options.font_scale)

    registry = dpg.add_texture_registry()
    panels = {}
    with dpg.window(tag="main", no_title_bar=True, no_move=True, no_resize=True):
        with dpg.group(horizontal=True) as row:
            if "render" in options.labs:
                with dpg.child_window(width=width // len(options.labs) - 12, border=False) as render_area:
                    dpg.add_text("Rendering lab: stencil shadow volumes")
                lab = RenderLab(size=lab_image_size(options.size, len(options.labs)))
                panels["render"] = RenderPanel(lab, render_area, registry)
    dpg.set_primary_window("main", True)

    step = SCREENSHOT_STEP if options.screenshot else None
    first_frame_s, frames, last = None, 0, time.perf_counter()
    fps_started = None
    def on_resize():
        size = dpg.get_viewport_client_width(), dpg.get_viewport_client_height()
        for child in dpg.get_item_children(row, slot=1):
            dpg.configure_item(child, width=size[0] // len(options.labs) - 12)
        if "render" in panels:
            panels["render"].resize(lab_image_size(size, len(options.labs)))

    dpg.set_viewport_resize_callback(lambda: pending.append(True))
    pending = []
    while dpg.is_dearpygui_running():
        if pending:  # resize between frames, not inside Dear PyGui's callback
            pending.clear()
            on_resize()
        now = time.perf_counter()
        for panel in panels.values():
            panel.update(ctx, step or (now - last))
        last = now
        ctx.screen.use()
        dpg.render_dearpygui_frame()
        frames += 1
        if first_frame_s is None:
            first_frame_s, fps_started = time.perf_counter() - started, time.perf_counter()
            first_frame_at = time.time()  # wall clock, for a launcher timing the whole start-up
        if options.screenshot and frames >= options.frames:
            break
    fps = (frames - 1) / (time.perf_counter() - fps_started) if frames > 1 else 0.0
    if options.screenshot:
        _write_screenshot(options.screenshot, panels, first_frame_s, first_frame_at, fps)
    for panel in panels.values():
        panel.lab.release()
    return 0


def _write_screenshot(path: str, panels: dict, first_frame_s: float, first_frame_at: float, fps: float) -> None:
    """Save what the window shows, and beside it a JSON of what was on screen where."""
    # A texture set in one frame reaches the screen in the next, and the capture reads
    # the frame drawn before it: draw twice so the capture holds the last frame set.
    dpg.render_dearpygui_frame()
    dpg.render_dearpygui_frame()
    dpg.output_frame_buffer(file=str(path))
    for _ in range(10):
        dpg.render_dearpygui_frame()
        if Path(path).exists() and Path(path).stat().st_size > 0:
            break
    state = {"first_frame_s": first_frame_s, "first_frame_at": first_frame_at, "fps": fps, "labs": {}}
    if "render" in panels:
        lab = panels["render"].lab
        camera = lab.camera()
        state["labs"]["render"] = {
            "rect": panels["render"].image_rect(), "time": lab.time, "technique": lab.technique, "caps": lab.caps,
            "overlays": sorted(lab.overlays), "precision": lab.precision, "light": lab.light.tolist(),
            "eye": list(camera.eye), "target": list(camera.target),
        }
    write_atomically(Path(path).with_suffix(".json"), json.dumps(state, indent=2).encode())
