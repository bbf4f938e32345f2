"""The study app: the labs in one Dear PyGui window, on the window's own GL context.

ModernGL attaches to the context Dear PyGui made current (the one shared context of
the process); the labs render into their own framebuffers and hand finished frames
to Dear PyGui as textures, then leave the GL state as they found it.

Every widget callback and every panel's frame runs guarded (``app/widgets.py``): an
error is shown in the window's error line, naming the control, and the app goes on.
"""
from __future__ import annotations

import json
import os
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import dearpygui.dearpygui as dpg

from visilab.files import IMAGE_SUFFIXES, write_bytes

from ..renderer.context import create_context, set_shared_context
from .capture import picture_path
from .describe import describe_window
from .errors import CliError
from .help_text import LESSON_HELP
from .lesson_state import apply_localize, apply_render, current_lesson
from .lessons import Lesson, LessonError, load_lesson, save_lesson
from .live_scale import LiveScale
from .localize_lab import LocalizeLab
from .localize_panel import LocalizePanel
from .render_lab import RenderLab
from .render_panel import RenderPanel
from .widgets import ERRORS, TOOLTIP_DELAY, on, run_guarded, with_help

SCREENSHOT_STEP = 1 / 30  # seconds of animation per frame in screenshot runs: reproducible
ERROR_COLOUR = (255, 90, 90)
LESSON_COLOUR = (255, 220, 120)
PANEL_GAP = 12
DESCRIBE_AFTER_FRAMES = 3  # items have their places once a frame or two laid them out
WINDOW_BACKGROUND = (37, 37, 38, 255)  # Dear PyGui's own window colour
WAITING_FRAME_S = 0.05  # while the localisation lab trains: no frames flat out


@dataclass
class GuiOptions:
    labs: tuple[str, ...] = ("render", "localize")
    size: tuple[int, int] = (1280, 800)
    screenshot: str | None = None
    frames: int | None = None  # with a screenshot: frames before it (default 30); alone: frames, then exit
    font_scale: float = 1.0
    data: str | None = None  # the localisation lab's dataset folder; None: the built-in library
    play: bool = False  # start stepping through the query run
    play_rate: float | None = None  # queries a second while playing; None: the lab's default
    localize_tab: str = "step"  # the localisation panel's tab shown first: step or evaluation
    wait_s: float = 600.0  # screenshot runs: longest wait for the localisation lab's data
    describe: str | None = None  # a JSON file kept up to date with every widget's place on screen
    lesson: str | None = None  # a shipped lesson's name or a lesson file: both labs' state to open with
    technique: str = "zfail"  # the rendering lab's first technique
    overlays: tuple[str, ...] = ()  # and the overlays it shows from the start
    render_scale: float | str | None = None  # the moving picture's resolution: "auto" adapts; None: auto,
    # but 1 in a screenshot run (its pictures must not depend on the machine's speed)


def check_display() -> Callable[[], None]:
    """One clear line when no window can be opened (Dear PyGui would abort on a GLFW assertion).

    Returns the function that closes the test connection: call it once the app's window is
    open, since an X server with no client left resets, and a window opened meanwhile fails.
    """
    if os.name != "posix":
        return lambda: None
    display = os.environ.get("DISPLAY")
    if not display and not os.environ.get("WAYLAND_DISPLAY"):
        raise CliError("no display: run on a desktop, or headless under Xvfb (xvfb-run -a visilab ...)")
    import glfw  # the same library Dear PyGui opens its window with

    glfw.ERROR_REPORTING = "ignore"  # the one line below says it
    if not glfw.init():
        raise CliError(f"cannot open the display {display or os.environ.get('WAYLAND_DISPLAY')}: is the X server "
                       "running? (headless: xvfb-run -a visilab ...)")
    return glfw.terminate


def run(options: GuiOptions) -> int:
    started = time.perf_counter()
    if options.lesson:
        try:
            load_lesson(options.lesson)  # a bad lesson is one line, before any window opens
        except LessonError as exc:
            raise CliError(str(exc)) from None
    if options.screenshot and Path(options.screenshot).suffix.lower() not in IMAGE_SUFFIXES:
        raise CliError(f"{options.screenshot}: a screenshot is PNG or JPEG ({', '.join(IMAGE_SUFFIXES)})")
    close_check = check_display()
    if options.screenshot:
        TOOLTIP_DELAY["seconds"] = 1e9
    ERRORS.clear()
    dpg.create_context()
    try:
        try:
            app = StudyApp(options, started)
        finally:
            close_check()
        try:
            app.run()
        finally:
            app.close()
    finally:
        dpg.destroy_context()
    return 0


class StudyApp:
    """The window: both labs' panels and the error line, one frame at a time.

    Built by the constructor (Dear PyGui's context must exist); :meth:`frame` draws
    one frame; :meth:`run` is the main loop of ``visilab gui``.
    """

    def __init__(self, options: GuiOptions, started: float | None = None):
        self.options = options
        self.started = time.perf_counter() if started is None else started
        width, height = options.size
        # On a desktop the display's refresh paces the labs; screenshot and benchmark runs go flat out.
        dpg.create_viewport(title="visilab", width=width, height=height, vsync=options.screenshot is None)
        dpg.setup_dearpygui()
        dpg.show_viewport()
        dpg.render_dearpygui_frame()  # the viewport's GL context exists from here on
        self.ctx = create_context("attach")
        set_shared_context(self.ctx)
        dpg.set_global_font_scale(options.font_scale)
        self.step = SCREENSHOT_STEP if options.screenshot else None
        self.lesson: Lesson | None = None
        self.first_frame_s = self.first_frame_at = None
        self._last = time.perf_counter()
        self._resize_pending = False
        self._layout_key = None
        self.frames_drawn = 0
        self.settled_at = self.frames_before_settled = None  # when the localisation lab's data came in, frames drawn by then
        self._build()

    def _panel_size(self, size) -> tuple[int, int]:
        labs = len(self.options.labs)
        banner = int(34 * self.options.font_scale)
        return size[0] // labs - PANEL_GAP - 8, size[1] - banner - 24

    def _render_scale(self) -> float | None:
        """The rendering lab's fixed live scale, or None to adapt it (see ``GuiOptions.render_scale``)."""
        scale = self.options.render_scale
        if scale is None:
            return 1.0 if self.options.screenshot else None
        return None if scale == "auto" else float(scale)

    def _build(self) -> None:
        options = self.options
        registry = dpg.add_texture_registry()
        with dpg.theme() as theme:
            # Child windows draw no background of their own (borders still mark them): each one
            # drawn is a blended rectangle, 14 ms a frame for a lab's area at 1920x1080 in llvmpipe.
            with dpg.theme_component(dpg.mvAll):
                dpg.add_theme_color(dpg.mvThemeCol_ChildBg, (0, 0, 0, 0))
            # Dear PyGui draws a disabled control like an enabled one unless told: grey it out.
            for kind in (dpg.mvCheckbox, dpg.mvSliderFloat, dpg.mvSliderInt, dpg.mvCombo, dpg.mvRadioButton, dpg.mvButton):
                with dpg.theme_component(kind, enabled_state=False):
                    dpg.add_theme_color(dpg.mvThemeCol_Text, (115, 115, 115))
                    dpg.add_theme_color(dpg.mvThemeCol_CheckMark, (100, 100, 100))
                    dpg.add_theme_color(dpg.mvThemeCol_FrameBg, (38, 38, 42))
                    dpg.add_theme_color(dpg.mvThemeCol_SliderGrab, (70, 70, 75))
        dpg.bind_theme(theme)
        panel = self._panel_size(options.size)
        self.render_panel = self.localize_panel = None
        with dpg.window(tag="main", no_title_bar=True, no_move=True, no_resize=True, no_scrollbar=True):
            with dpg.group(horizontal=True) as self.banner:
                with_help(dpg.add_button(label="save lesson", callback=on("save lesson", lambda _: self.save_lesson())),
                          "save_lesson", LESSON_HELP)
                self.lesson_text = dpg.add_text("", color=LESSON_COLOUR, wrap=options.size[0] - 140)
                self.error_text = dpg.add_text("", color=ERROR_COLOUR, wrap=options.size[0] - 140)
                self.dismiss = dpg.add_button(label="dismiss", show=False, callback=on("dismiss the error",
                                                                                      lambda _: ERRORS.clear()))
            with dpg.group(horizontal=True) as self.row:
                self.areas = {}
                if "render" in options.labs:
                    with dpg.child_window(width=panel[0], height=panel[1], border=False, no_scrollbar=True) as area:
                        dpg.add_text("Rendering lab: stencil shadow volumes")
                    self.areas["render"] = area
                    lab = RenderLab(technique=options.technique, overlays=set(options.overlays))
                    self.render_panel = RenderPanel(lab, area, registry, (panel[0], panel[1] - 24), options.font_scale,
                                                    LiveScale(self._render_scale()), self.ctx)
                if "localize" in options.labs:
                    with dpg.child_window(width=panel[0], height=panel[1], border=False) as area:
                        dpg.add_text("Localisation lab: FAB-MAP and FAB-MAP*")
                    self.areas["localize"] = area
                    lab = LocalizeLab()
                    lab.playing = options.play
                    if options.play_rate is not None:
                        lab.play_rate = options.play_rate
                    self.localize_panel = LocalizePanel(lab, area, registry, (panel[0], panel[1] - 24), options.font_scale,
                                                        self.ctx)
                    self.localize_panel.show_tab(options.localize_tab)
                    if not options.lesson:  # a lesson names its own dataset
                        lab.load(options.data)
        dpg.set_primary_window("main", True)
        # The viewport's clear is the main window's background: a drawn one is a blended
        # full-window rectangle, 10 ms a frame at 1920x1080 in Mesa's software rasteriser.
        # (After set_primary_window, which resets the window's flags.)
        dpg.set_viewport_clear_color(WINDOW_BACKGROUND)
        dpg.configure_item("main", no_background=True)
        if options.lesson:
            self.open_lesson(load_lesson(options.lesson))
        dpg.set_viewport_resize_callback(on("window resize", lambda _: setattr(self, "_resize_pending", True)))

    # -- lessons ---------------------------------------------------------------------------
    def open_lesson(self, lesson: Lesson) -> None:
        """Both labs as the lesson left them; its title and what to look at in the banner."""
        self.lesson = lesson
        if self.render_panel:
            apply_render(self.render_panel.lab, lesson.render)
            self.render_panel.show_lab_state()
        if self.localize_panel:
            apply_localize(self.localize_panel.lab, lesson.localize)
            self.localize_panel.show_tab(lesson.localize.tab)
            self.localize_panel.show_lab_state()
        dpg.set_value(self.lesson_text, f"{lesson.title}: {lesson.look_at}")

    def save_lesson(self, path=None) -> Path:
        """The current state of both labs as a lesson file (in the working folder unless ``path`` says)."""
        title = self.lesson.title if self.lesson else "A saved view"
        look_at = self.lesson.look_at if self.lesson else "What the labs showed when this lesson was saved."
        tab = self.localize_panel.current_tab() if self.localize_panel else "step"
        lesson = current_lesson(self.render_panel.lab if self.render_panel else None,
                                self.localize_panel.lab if self.localize_panel else None, tab, title, look_at)
        path = Path(path) if path else picture_path("lesson", ".json")
        save_lesson(path, lesson)
        dpg.set_value(self.lesson_text, f"saved {path}")
        return path

    # -- one frame -------------------------------------------------------------------------
    def frame(self) -> None:
        """Advance the labs, show them, draw the window; nothing a panel raises ends the app."""
        if self._resize_pending:  # resize between frames, not inside Dear PyGui's callback
            self._resize_pending = False
            run_guarded("window resize", self._on_resize)
        if self.localize_panel:  # GL work of the localisation lab, with the window kept alive
            run_guarded("localisation lab", self.localize_panel.lab.run_main_thread_work, self._draw)
        self._draw()

    def _draw(self) -> None:
        now = time.perf_counter()
        seconds, self._last = self.step or (now - self._last), now
        if self.render_panel:
            run_guarded("rendering lab", self.render_panel.update, self.ctx, seconds)
        if self.localize_panel:
            run_guarded("localisation lab", self.localize_panel.update, seconds)
        self._show_error()
        self.ctx.screen.use()
        dpg.render_dearpygui_frame()
        if self.first_frame_s is None:
            self.first_frame_s, self.first_frame_at = time.perf_counter() - self.started, time.time()
        self.frames_drawn += 1
        if self.options.describe and self.frames_drawn >= DESCRIBE_AFTER_FRAMES:
            self._write_description()

    def _show_error(self) -> None:
        error = ERRORS.latest()
        dpg.set_value(self.error_text, f"error in {error.control}: {error.message}" if error else "")
        dpg.configure_item(self.dismiss, show=error is not None)

    def _on_resize(self) -> None:
        size = dpg.get_viewport_client_width(), dpg.get_viewport_client_height()
        panel = self._panel_size(size)
        for area in self.areas.values():
            dpg.configure_item(area, width=panel[0], height=panel[1])
        if self.render_panel:
            self.render_panel.resize((panel[0], panel[1] - 24))
        if self.localize_panel:
            self.localize_panel.resize((panel[0], panel[1] - 24))

    def _write_description(self) -> None:
        """Keep ``--describe FILE`` up to date: rewritten whenever what is where changes."""
        description = describe_window(self)
        key = json.dumps(description, sort_keys=True)
        if key != self._layout_key:
            self._layout_key = key
            write_bytes(Path(self.options.describe), json.dumps(description, indent=2).encode())

    # -- the main loop -------------------------------------------------------------------
    def settled(self) -> bool:
        """Nothing left to wait for: the localisation lab's data is in (or failed), or the wait ran out."""
        busy = self.localize_panel is not None and self.localize_panel.lab.busy
        return not busy or time.perf_counter() - self.started > self.options.wait_s

    def run(self) -> None:
        options = self.options
        frames = options.frames if options.frames is not None else (30 if options.screenshot else None)
        fps_started, counted = None, 0
        while dpg.is_dearpygui_running():
            self.frame()
            # A screenshot waits for the localisation lab's data (or its error), then counts frames.
            busy = self.localize_panel is not None and self.localize_panel.lab.busy
            settled = self.settled() if options.screenshot else True
            if busy:
                time.sleep(WAITING_FRAME_S)  # leave a core to the training (a screenshot waits for it)
            if settled and not counted:
                fps_started = time.perf_counter()  # the frame rate of the settled window, not of the wait
                self.settled_at, self.frames_before_settled = time.time(), self.frames_drawn
            counted += settled
            if frames is not None and counted >= frames:
                break
        self.fps = counted / (time.perf_counter() - fps_started) if counted else 0.0
        if options.screenshot:
            self.save_screenshot(options.screenshot)

    def save_screenshot(self, path: str) -> None:
        """Save what the window shows, and beside it a JSON of what was on screen where."""
        from .capture import capture_window

        capture_window(path)
        # first_frame_at is wall-clock time, for a launcher timing the whole start-up
        state = {"first_frame_s": self.first_frame_s, "first_frame_at": self.first_frame_at, "fps": self.fps,
                 "settled_at": self.settled_at, "frames_before_settled": self.frames_before_settled,
                 "labs": self.state(), "error": None if ERRORS.latest() is None else ERRORS.latest().message}
        write_bytes(Path(path).with_suffix(".json"), json.dumps(state, indent=2).encode())

    def state(self, moving: bool = True) -> dict:
        """What each lab shows now (``moving=False``: without what changes every frame)."""
        state = {}
        if self.localize_panel:
            lab, panel = self.localize_panel.lab, self.localize_panel
            state["localize"] = {"ready": lab.ready, "busy": lab.busy, "error": lab.error, "method": lab.method,
                                 "query": lab.index, "theta_fabmap": lab.theta_fabmap, "tab": panel.current_tab()}
        if self.render_panel:
            lab = self.render_panel.lab
            camera = lab.camera()
            state["render"] = {"rect": self.render_panel.image_rect(), "technique": lab.technique, "caps": lab.caps,
                               "overlays": sorted(lab.overlays), "precision": lab.precision, "mesh": lab.mesh,
                               "paused": lab.paused, "light": lab.light.tolist(), "preset": lab.preset}
            if moving:
                state["render"] |= {"time": lab.time, "eye": list(camera.eye), "target": list(camera.target),
                                    "rendered": list(lab.size)}
        return state

    def close(self) -> None:
        if self.render_panel:
            self.render_panel.lab.release()
