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

from visilab.app.errors import CliError
from visilab.app.localize_lab import LocalizeLab
from visilab.app.localize_panel import LocalizePanel
from visilab.app.render_lab import RenderLab
from visilab.app.render_panel import CONTROLS_WIDTH, TOOLTIP_DELAY, RenderPanel
from visilab.files import write_bytes
from visilab.renderer.context import create_context, set_shared_context

SCREENSHOT_STEP = 1 / 30  # seconds of animation per frame in screenshot runs: reproducible


@dataclass
class GuiOptions:
    labs: tuple[str, ...] = ("render", "localize")
    size: tuple[int, int] = (1280, 800)
    screenshot: str | None = None
    frames: int = 30
    font_scale: float = 1.0
    data: str | None = None  # the localisation lab's dataset folder; None: the built-in library
    play: bool = False  # start stepping through the query run
    play_rate: float | None = None  # queries a second while playing; None: the lab's default
    localize_tab: str = "step"  # the localisation panel's tab shown first: step or evaluation
    wait_s: float = 600.0  # screenshot runs: longest wait for the localisation lab's data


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
    # On a desktop the display's refresh paces the labs; screenshot and benchmark runs go flat out.
    dpg.create_viewport(title="visilab", width=width, height=height, vsync=options.screenshot is None)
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
            if "localize" in options.labs:
                panel_width = width // len(options.labs) - 12
                with dpg.child_window(width=panel_width, border=False) as localize_area:
                    dpg.add_text("Localisation lab: FAB-MAP and FAB-MAP*")
                localize_lab = LocalizeLab()
                localize_lab.playing = options.play
                if options.play_rate is not None:
                    localize_lab.play_rate = options.play_rate
                panels["localize"] = LocalizePanel(localize_lab, localize_area, registry, panel_width)
                panels["localize"].show_tab(options.localize_tab)
                localize_lab.load(options.data)
    dpg.set_primary_window("main", True)

    render_panel, localize_panel = panels.get("render"), panels.get("localize")
    step = SCREENSHOT_STEP if options.screenshot else None
    clock = {"last": time.perf_counter()}

    def tick() -> None:
        """One frame of the whole window."""
        now = time.perf_counter()
        seconds, clock["last"] = step or (now - clock["last"]), now
        if render_panel:
            render_panel.update(ctx, seconds)
        if localize_panel:
            localize_panel.update(seconds)
        ctx.screen.use()
        dpg.render_dearpygui_frame()
        if "first_frame_s" not in clock:
            clock["first_frame_s"], clock["first_frame_at"] = time.perf_counter() - started, time.time()

    def on_resize() -> None:
        size = dpg.get_viewport_client_width(), dpg.get_viewport_client_height()
        for child in dpg.get_item_children(row, slot=1):
            dpg.configure_item(child, width=size[0] // len(options.labs) - 12)
        if render_panel:
            render_panel.resize(lab_image_size(size, len(options.labs)))

    pending = []
    dpg.set_viewport_resize_callback(lambda: pending.append(True))
    fps_started, counted = None, 0
    while dpg.is_dearpygui_running():
        if pending:  # resize between frames, not inside Dear PyGui's callback
            pending.clear()
            on_resize()
        if localize_panel:  # GL work of the localisation lab, with the window kept alive
            localize_panel.lab.run_main_thread_work(tick)
        tick()
        # A screenshot waits for the localisation lab's data (or its error), then counts frames.
        settled = not (localize_panel and localize_panel.lab.busy) or time.perf_counter() - started > options.wait_s
        if settled and not counted:
            fps_started = time.perf_counter()  # the frame rate of the settled window, not of the wait
        counted += settled
        if options.screenshot and counted >= options.frames:
            break
    fps = counted / (time.perf_counter() - fps_started) if counted else 0.0
    if options.screenshot:
        # first_frame_at is wall-clock time, for a launcher timing the whole start-up
        _write_screenshot(options.screenshot, panels, clock["first_frame_s"], clock["first_frame_at"], fps)
    if render_panel:
        render_panel.lab.release()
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
    if "localize" in panels:
        lab = panels["localize"].lab
        state["labs"]["localize"] = {"ready": lab.ready, "error": lab.error, "method": lab.method,
                                     "query": lab.index, "theta_fabmap": lab.theta_fabmap}
    if "render" in panels:
        lab = panels["render"].lab
        camera = lab.camera()
        state["labs"]["render"] = {
            "rect": panels["render"].image_rect(), "time": lab.time, "technique": lab.technique, "caps": lab.caps,
            "overlays": sorted(lab.overlays), "precision": lab.precision, "light": lab.light.tolist(),
            "eye": list(camera.eye), "target": list(camera.target),
        }
    write_bytes(Path(path).with_suffix(".json"), json.dumps(state, indent=2).encode())
