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
from .fonts import bind_mono, load_fonts, pixel_size
from .help_text import LESSON_HELP
from .i18n import LANGUAGES, N_, language, set_language, tr
from .keys import help_lines, key_name, setting_keys
from .lesson_state import apply_localize, apply_render, current_lesson
from .lessons import Lecture, Lesson, LessonError, add_to_lecture, load_lecture, load_lesson, save_lesson
from .live_scale import LiveScale
from .localize_lab import LocalizeLab
from .localize_panel import LocalizePanel
from .render_lab import RenderLab
from .render_panel import RenderPanel
from .setting_widgets import change
from .settings import json_value, read_state
from .widgets import ERRORS, TOOLTIP_DELAY, on, run_guarded, with_help

SCREENSHOT_STEP = 1 / 30  # seconds of animation per frame in screenshot runs: reproducible
ERROR_COLOUR = (255, 90, 90)
LESSON_COLOUR = (255, 220, 120)
PANEL_GAP = 12
DESCRIBE_AFTER_FRAMES = 3  # items have their places once a frame or two laid them out
WINDOW_BACKGROUND = (37, 37, 38, 255)  # Dear PyGui's own window colour
WAITING_FRAME_S = 0.05  # while the localisation lab trains: no frames flat out
FLY_SECONDS = 0.8  # the camera's way from one lesson's view to the next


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
    lecture: str | None = None  # a shipped lecture's name or a lecture file: lessons in order, keys to move
    step: int = 1  # the lecture's lesson to open with, from 1
    technique: str = "zfail"  # the rendering lab's first technique
    overlays: tuple[str, ...] = ()  # and the overlays it shows from the start
    render_scale: float | str | None = None  # the moving picture's resolution: "auto" adapts; None: auto,
    # but 1 in a screenshot run (its pictures must not depend on the machine's speed)
    language: str | None = None  # "en" or "vi" (app/i18n.py); None: from the locale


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
    try:  # a bad lesson or lecture is one line, before any window opens
        if options.lesson:
            load_lesson(options.lesson)
        if options.lecture:
            lecture = load_lecture(options.lecture)
            if not 1 <= options.step <= len(lecture.lessons):
                raise CliError(f"{options.lecture}: --step {options.step}: the lecture has steps 1 to {len(lecture.lessons)}")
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
        if options.language:
            set_language(options.language)
        self.fonts = load_fonts(options.font_scale)
        width, height = options.size
        # On a desktop the display's refresh paces the labs; screenshot and benchmark runs go flat out.
        dpg.create_viewport(title="visilab", width=width, height=height, vsync=options.screenshot is None)
        dpg.setup_dearpygui()
        dpg.show_viewport()
        dpg.render_dearpygui_frame()  # the viewport's GL context exists from here on
        self.ctx = create_context("attach")
        set_shared_context(self.ctx)
        self.step = SCREENSHOT_STEP if options.screenshot else None
        self.lesson: Lesson | None = None
        self.lecture: Lecture | None = load_lecture(options.lecture) if options.lecture else None
        self.step_index = options.step - 1  # the lecture's lesson shown, from 0
        self.writing: Path | None = None  # the lecture "add to lecture" writes
        self.first_frame_s = self.first_frame_at = None
        self._last = time.perf_counter()
        self._resize_pending = False
        self._language_pending: str | None = None  # chosen in the banner; the window is rebuilt between frames
        self._layout_key = None
        self.frames_drawn = 0
        self.settled_at = self.frames_before_settled = None  # when the localisation lab's data came in, frames drawn by then
        self._build()

    def _panel_size(self, size) -> tuple[int, int]:
        labs = len(self.options.labs)
        line = pixel_size(self.options.font_scale)
        banner = (line + 10) + 2 * (line + 4) + 8  # a row of buttons, two lines of what to look at
        return size[0] // labs - PANEL_GAP - 8, size[1] - banner - 24

    def _render_scale(self) -> float | None:
        """The rendering lab's fixed live scale, or None to adapt it (see ``GuiOptions.render_scale``)."""
        scale = self.options.render_scale
        if scale is None:
            return 1.0 if self.options.screenshot else None
        return None if scale == "auto" else float(scale)

    def _build(self, labs: dict | None = None) -> None:
        """Make the window's widgets; ``labs``: the labs of a window rebuilt (a new language), as they are."""
        options = self.options
        registry = self._registry = dpg.add_texture_registry()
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
            with dpg.group() as self.banner:
                self._banner()
            with dpg.group(horizontal=True) as self.row:
                self.areas = {}
                if "render" in options.labs:
                    with dpg.child_window(width=panel[0], height=panel[1], border=False, no_scrollbar=True) as area:
                        dpg.add_text(tr("Rendering lab: stencil shadow volumes"))
                    self.areas["render"] = area
                    lab = labs["render"] if labs else RenderLab(technique=options.technique, overlays=set(options.overlays))
                    self.render_panel = RenderPanel(lab, area, registry, (panel[0], panel[1] - 24), options.font_scale,
                                                    LiveScale(self._render_scale()), self.ctx)
                if "localize" in options.labs:
                    with dpg.child_window(width=panel[0], height=panel[1], border=False) as area:
                        dpg.add_text(tr("Localisation lab: FAB-MAP and FAB-MAP*"))
                    self.areas["localize"] = area
                    lab = labs["localize"] if labs else LocalizeLab()
                    if not labs:
                        lab.playing = options.play
                        if options.play_rate is not None:
                            lab.play_rate = options.play_rate
                    self.localize_panel = LocalizePanel(lab, area, registry, (panel[0], panel[1] - 24), options.font_scale,
                                                        self.ctx)
                    self.localize_panel.show_tab(lab.tab if labs else options.localize_tab)
                    if not labs and not (options.lesson or options.lecture):  # a lesson names its own dataset
                        lab.load(options.data)
        dpg.set_primary_window("main", True)
        # The viewport's clear is the main window's background: a drawn one is a blended
        # full-window rectangle, 10 ms a frame at 1920x1080 in Mesa's software rasteriser.
        # (After set_primary_window, which resets the window's flags.)
        dpg.set_viewport_clear_color(WINDOW_BACKGROUND)
        dpg.configure_item("main", no_background=True)
        self._keys_window()
        if options.lesson and not labs:
            self.open_lesson(load_lesson(options.lesson))
        elif self.lecture and not labs:
            self.go_to(self.step_index, fly=False)
        with dpg.handler_registry():
            dpg.add_key_press_handler(callback=on("keys", self._on_key))
        dpg.set_viewport_resize_callback(on("window resize", lambda _: setattr(self, "_resize_pending", True)))

    # -- language ------------------------------------------------------------------------
    def _choose_language(self, name) -> None:
        codes = {shown: code for code, shown in LANGUAGES.items()}
        if name not in codes:
            raise ValueError(f"unknown language {name!r}")
        self._language_pending = codes[name]

    def switch_language(self, code: str) -> None:
        """Show every text in the language ``code``: the window's widgets are made again, from the labs as they are."""
        labs = {name: panel.lab for name, panel in (("render", self.render_panel), ("localize", self.localize_panel))
                if panel is not None}
        set_language(code)
        # Everything the panels made: windows, their textures, themes and handlers (the fonts stay).
        kinds = ("mvWindowAppItem", "mvTheme", "mvHandlerRegistry")
        for item in dpg.get_all_items():
            if dpg.does_item_exist(item) and dpg.get_item_info(item)["type"].split("::")[-1] in kinds:
                dpg.delete_item(item)
        dpg.delete_item(self._registry)
        self._build(labs)
        for panel in (self.render_panel, self.localize_panel):
            if panel is not None:
                panel.show_lab_state()
        self._show_lesson_text()
        self._on_resize()  # the panels at the window's size now, not the size it opened with

    def _banner(self) -> None:
        """The lecture's arrows, save lesson, add to lecture, keys, the step and title, errors; under
        them what to look at."""
        with dpg.group(horizontal=True):
            if self.lecture:
                with_help(dpg.add_button(label="<", callback=on(N_("previous lesson"), lambda _: self.press("PageUp"))),
                          "previous_lesson", LESSON_HELP)
                with_help(dpg.add_button(label=">", callback=on(N_("next lesson"), lambda _: self.press("PageDown"))),
                          "next_lesson", LESSON_HELP)
            with_help(dpg.add_button(label=tr("save lesson"), callback=on("save lesson", lambda _: self.save_lesson())),
                      "save_lesson", LESSON_HELP)
            with_help(dpg.add_button(label=tr("add to lecture"), callback=on("add to lecture",
                                                                               lambda _: self.add_to_lecture())),
                      "add_to_lecture", LESSON_HELP)
            with_help(dpg.add_button(label=tr("keys"), callback=on("keys", lambda _: self.toggle_keys())), "keys", LESSON_HELP)
            self.title_text = dpg.add_text("", color=LESSON_COLOUR)
            self.error_text = dpg.add_text("", color=ERROR_COLOUR, wrap=self.options.size[0] - 480)
            self.dismiss = dpg.add_button(label=tr("dismiss"), show=False, callback=on("dismiss the error",
                                                                                  lambda _: ERRORS.clear()))
            dpg.add_combo(list(LANGUAGES.values()), default_value=LANGUAGES[language()],
                          width=int(110 * self.options.font_scale), callback=on("language", self._choose_language))
        self.lesson_text = dpg.add_text("", color=LESSON_COLOUR, wrap=self.options.size[0] - 24)

    def _keys_window(self) -> None:
        """The key-help overlay (F1 or ?) and the blank screen (B or .), both hidden at first."""
        lines = help_lines(self.options.labs)
        width = max(len(keys) for keys, _ in lines) + 2
        text = "\n".join(f"{keys:<{width}}{tr(what)}" for keys, what in lines)
        with dpg.window(label=tr("Keys"), show=False, modal=False, no_collapse=True, autosize=True,
                        pos=(40, 60)) as self.keys_window:
            self.keys_text = dpg.add_text(text)
            bind_mono(self.keys_text)  # the keys in a column
        # A viewport drawlist cannot be hidden in Dear PyGui 2.3 (show is ignored): a black window is.
        with dpg.window(show=False, no_title_bar=True, no_move=True, no_resize=True, no_scrollbar=True,
                        no_collapse=True, pos=(0, 0), width=8192, height=8192) as self.blank:
            pass
        with dpg.theme() as black, dpg.theme_component(dpg.mvAll):
            dpg.add_theme_color(dpg.mvThemeCol_WindowBg, (0, 0, 0, 255))
            dpg.add_theme_style(dpg.mvStyleVar_WindowBorderSize, 0)
        dpg.bind_item_theme(self.blank, black)

    # -- lessons and lectures ----------------------------------------------------------------
    def open_lesson(self, lesson: Lesson, fly: bool = False) -> None:
        """Both labs as the lesson left them; its title and what to look at in the banner."""
        self.lesson = lesson
        if self.options.data and lesson.localize.dataset is None:  # --data stands for the built-in library
            lesson = Lesson(lesson.title, lesson.look_at, lesson.render,
                            lesson.localize.replace(dataset=str(Path(self.options.data).resolve())), lesson.name)
        if self.render_panel:
            apply_render(self.render_panel.lab, lesson.render, FLY_SECONDS if fly else 0.0)
            self.render_panel.show_lab_state()
        if self.localize_panel:
            apply_localize(self.localize_panel.lab, lesson.localize)
            self.localize_panel.show_lab_state()
        self._show_lesson_text()

    def _show_lesson_text(self) -> None:
        lesson = self.lesson
        if lesson is None:
            return
        where = f"{self.step_index + 1} / {len(self.lecture.lessons)}   " if self.lecture else ""
        dpg.set_value(self.title_text, f"{where}{tr(lesson.title)}")
        dpg.set_value(self.lesson_text, tr(lesson.look_at))

    def go_to(self, index: int, fly: bool = True) -> None:
        """Open the lecture's lesson ``index`` (from 0; kept within the lecture), flying the camera there."""
        if not self.lecture:
            return
        self.step_index = max(0, min(len(self.lecture.lessons) - 1, index))
        self.set_blank(False)
        self.open_lesson(self.lecture.lessons[self.step_index], fly=fly)

    def lecture_state(self) -> dict | None:
        """What ``--describe`` reports of the lecture: its name, title, and the step shown (from 1)."""
        if not self.lecture:
            return None
        return {"name": self.lecture.name, "title": self.lecture.title, "step": self.step_index + 1,
                "steps": len(self.lecture.lessons), "blank": dpg.is_item_shown(self.blank)}

    def _current(self) -> Lesson:
        title = self.lesson.title if self.lesson else "A saved view"
        look_at = self.lesson.look_at if self.lesson else "What the labs showed when this lesson was saved."
        return current_lesson(self.render_panel.lab if self.render_panel else None,
                              self.localize_panel.lab if self.localize_panel else None, title, look_at)

    def save_lesson(self, path=None) -> Path:
        """The current state of both labs as a lesson file (in the working folder unless ``path`` says)."""
        path = Path(path) if path else picture_path("lesson", ".json")
        save_lesson(path, self._current())
        dpg.set_value(self.lesson_text, tr("saved {path}").format(path=path))
        return path

    def add_to_lecture(self, path=None) -> Path:
        """Add the current state to the lecture being written (made in the working folder at the first add)."""
        if path is not None:
            self.writing = Path(path)
        elif self.writing is None:
            self.writing = picture_path("lecture", ".json")
        step = add_to_lecture(self.writing, self._current())
        dpg.set_value(self.lesson_text, tr("added step {step} to {path}").format(step=step, path=self.writing))
        return self.writing

    # -- keys ------------------------------------------------------------------------------
    def set_blank(self, blank: bool) -> None:
        """A black screen while the teacher talks (B or . again brings the labs back)."""
        dpg.configure_item(self.blank, show=blank)
        if blank:
            dpg.focus_item(self.blank)

    def toggle_keys(self) -> None:
        dpg.configure_item(self.keys_window, show=not dpg.is_item_shown(self.keys_window))

    def _on_key(self, code) -> None:
        if self.localize_panel and dpg.is_item_active(self.localize_panel.folder):
            return  # typing a folder's name
        shift = dpg.is_key_down(dpg.mvKey_LShift) or dpg.is_key_down(dpg.mvKey_RShift)
        name = key_name(int(code), shift)
        if name is not None:
            self.press(name)

    def press(self, name: str) -> bool:
        """Do what key ``name`` does (as :mod:`app.keys` names them); False if it does nothing here."""
        lecture = {"PageDown": 1, "Right": 1, "PageUp": -1, "Left": -1}
        if name in lecture:
            self.go_to(self.step_index + lecture[name])
        elif name in ("Home", "End"):
            self.go_to(0 if name == "Home" else len(self.lecture.lessons) - 1 if self.lecture else 0)
        elif name in ("B", "."):
            self.set_blank(not dpg.is_item_shown(self.blank))
        elif name in ("F1", "?"):
            self.toggle_keys()
        else:
            return self._press_lab_key(name)
        return True

    def _press_lab_key(self, name: str) -> bool:
        panels = {"render": self.render_panel, "localize": self.localize_panel}
        for lab_name, panel in panels.items():
            if panel is None:
                continue
            for key, _, item, step in setting_keys(lab_name):
                if key == name:
                    change(item, panel.lab, step(item.get(panel.lab)))
                    panel.show_lab_state()
                    return True
        if self.render_panel and name in ("N", "P", "R"):
            {"N": lambda: self.render_panel.lab.step(), "P": self.render_panel.save_picture,
             "R": self.render_panel.toggle_record}[name]()
            return True
        return False

    # -- one frame -------------------------------------------------------------------------
    def frame(self) -> None:
        """Advance the labs, show them, draw the window; nothing a panel raises ends the app."""
        if self._language_pending:  # rebuilt between frames, not inside Dear PyGui's callback
            code, self._language_pending = self._language_pending, None
            run_guarded("language", self.switch_language, code)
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
        dpg.set_value(self.error_text, tr("error in {control}: {message}").format(control=tr(error.control),
                                                                                  message=error.message) if error else "")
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
        """What each lab shows now, every setting under its lesson key (``moving=False``: without
        what changes every frame)."""
        state = {}
        if self.localize_panel:
            lab = self.localize_panel.lab
            settings = {key: json_value(value) for key, value in read_state("localize", lab).items()}
            state["localize"] = {"ready": lab.ready, "busy": lab.busy, "error": lab.error, **settings}
        if self.render_panel:
            lab = self.render_panel.lab
            settings = {key: json_value(value) for key, value in read_state("render", lab).items()}
            if not moving:
                settings.pop("time")
                if "eye" in settings["camera"]:
                    settings.pop("camera")
            state["render"] = {"rect": self.render_panel.image_rect(), "preset": lab.preset, **settings}
            if moving:
                camera = lab.camera()
                state["render"] |= {"eye": list(camera.eye), "target": list(camera.target), "rendered": list(lab.size)}
        return state

    def close(self) -> None:
        if self.render_panel:
            self.render_panel.lab.release()
