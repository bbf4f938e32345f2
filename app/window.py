"""``visilab window``: the rendering lab alone in a GLFW window, at full frame rate.

The frame is rendered into the lab's framebuffer and copied to the screen on the
GPU; only the stencil heat map needs the stencil read back. Keys in the spirit of
the original demo are listed on screen.
"""
from __future__ import annotations

import time

import glfw
import moderngl
import numpy as np

from visilab.files import write_image

from ..assets import read_text
from ..renderer.annotate import compose, draw_info, line_height
from ..renderer.context import create_context, set_shared_context
from ..renderer.gl_stencil import read_screen
from ..renderer.options import TECHNIQUES, Overlay, Readback
from .capture import Recorder, picture_path
from .errors import CliError
from .render_lab import RenderLab

KEYS = (
    ("T", "technique"), ("C", "caps"), ("S", "silhouettes"), ("V", "volumes"), ("H", "stencil heat map"),
    ("Space", "pause"), ("N", "step"), ("Up/Down", "light"), ("1/2", "overview / eye inside"),
    ("+/-", "precision"), ("P", "save picture"), ("R", "record / stop"), ("drag/wheel", "orbit/zoom"), ("Esc", "quit"),
)


def handle_key(lab: RenderLab, key: str) -> bool:
    """Apply one key to the lab; False for the key that quits."""
    if key == "escape":
        return False
    actions = {
        "t": lambda: lab.set_technique(TECHNIQUES[(TECHNIQUES.index(lab.technique) + 1) % len(TECHNIQUES)]),
        "c": lambda: setattr(lab, "caps", not lab.caps),
        "s": lambda: lab.toggle_overlay(Overlay.SILHOUETTES, Overlay.SILHOUETTES not in lab.overlays),
        "v": lambda: lab.toggle_overlay(Overlay.VOLUMES, Overlay.VOLUMES not in lab.overlays),
        "h": lambda: lab.toggle_overlay(Overlay.STENCIL, Overlay.STENCIL not in lab.overlays),
        "space": lambda: setattr(lab, "paused", not lab.paused),
        "n": lab.step,
        "up": lambda: lab.move_light(0.25),
        "down": lambda: lab.move_light(-0.25),
        "1": lambda: lab.set_preset("overview"),
        "2": lambda: lab.set_preset("inside"),
        "+": lambda: lab.set_precision(min(96, lab.precision + 4)),
        "-": lambda: lab.set_precision(max(4, lab.precision - 4)),
    }
    if key in actions:
        actions[key]()
    return True


_GLFW_KEYS = {glfw.KEY_ESCAPE: "escape", glfw.KEY_SPACE: "space", glfw.KEY_UP: "up", glfw.KEY_DOWN: "down",
              glfw.KEY_EQUAL: "+", glfw.KEY_KP_ADD: "+", glfw.KEY_MINUS: "-", glfw.KEY_KP_SUBTRACT: "-"}


def _key_name(key: int) -> str | None:
    if key in _GLFW_KEYS:
        return _GLFW_KEYS[key]
    if glfw.KEY_A <= key <= glfw.KEY_Z or glfw.KEY_0 <= key <= glfw.KEY_9:
        return chr(key).lower()
    return None


def hud_lines(lab: RenderLab, fps: float) -> list[str]:
    stats = lab.last_frame.stats if lab.last_frame else None
    lines = [f"{lab.technique}  caps {'on' if lab.caps else 'off'}  {fps:5.1f} fps"
             + (f"  {stats.triangles} triangles  {stats.silhouette_edges} silhouette edges" if stats else "")]
    return lines + ["   ".join(f"{key}: {what}" for key, what in KEYS[i:i + 4]) for i in range(0, len(KEYS), 4)]


class Window:
    def __init__(self, size: tuple[int, int]):
        if not glfw.init():
            raise CliError("GLFW could not start: no display? (run on a desktop, or under xvfb-run -a)")
        glfw.window_hint(glfw.CONTEXT_VERSION_MAJOR, 3)
        glfw.window_hint(glfw.CONTEXT_VERSION_MINOR, 3)
        glfw.window_hint(glfw.OPENGL_PROFILE, glfw.OPENGL_CORE_PROFILE)
        glfw.window_hint(glfw.OPENGL_FORWARD_COMPAT, True)
        self.handle = glfw.create_window(*size, "visilab: stencil shadow volumes", None, None)
        if not self.handle:
            glfw.terminate()
            raise CliError("GLFW could not open an OpenGL 3.3 window")
        glfw.make_context_current(self.handle)
        glfw.swap_interval(0)  # full frame rate, not the display's
        self.ctx = create_context("attach")
        set_shared_context(self.ctx)
        self.lab = RenderLab(size=glfw.get_framebuffer_size(self.handle))
        self.running = True
        self._drag = None
        glfw.set_key_callback(self.handle, self._on_key)
        glfw.set_scroll_callback(self.handle, lambda w, dx, dy: self.lab.zoom(dy))
        self._overlay = self.ctx.program(vertex_shader=read_text("shaders/overlay.vert.glsl"),
                                         fragment_shader=read_text("shaders/overlay.frag.glsl"))
        corners = self.ctx.buffer(np.array([0, 0, 1, 0, 0, 1, 1, 1], np.float32))
        self._quad = self.ctx.vertex_array(self._overlay, [(corners, "2f", "in_corner")])
        self._textures: dict[str, moderngl.Texture] = {}
        self.recorder = Recorder()
        self.message = ""  # the last save, shown in the key band
        self._save_next = False

    def _on_key(self, window, key, scancode, action, mods) -> None:
        name = _key_name(key)
        if action in (glfw.PRESS, glfw.REPEAT) and name == "p":
            self._save_next = True  # the next frame is read back and saved
        elif action == glfw.PRESS and name == "r":
            self._toggle_record()
        elif action in (glfw.PRESS, glfw.REPEAT) and name:
            self.running = handle_key(self.lab, name) and self.running

    def _toggle_record(self) -> None:
        if not self.recorder.recording:
            self.recorder.start()
            self.message = "recording... (R to stop)"
            return
        try:
            path = self.recorder.stop(picture_path("render", ".gif"))
            self.message = f"saved {path}"
        except (OSError, ValueError) as exc:
            self.message = f"not saved: {exc}"

    def _poll_drag(self) -> None:
        x, y = glfw.get_cursor_pos(self.handle)
        if glfw.get_mouse_button(self.handle, glfw.MOUSE_BUTTON_LEFT) == glfw.PRESS:
            if self._drag is not None:
                self.lab.drag(x - self._drag[0], y - self._drag[1])
            self._drag = (x, y)
        else:
            self._drag = None

    def _draw_image(self, name: str, rgba: np.ndarray, rect) -> None:
        height, width = rgba.shape[:2]
        texture = self._textures.get(name)
        if texture is None or texture.size != (width, height):
            if texture is not None:
                texture.release()
            texture = self._textures[name] = self.ctx.texture((width, height), 4)
        # The texture's first row is the image's top row; the shader samples it that way.
        texture.write(np.ascontiguousarray(rgba).tobytes())
        texture.use(0)
        self._overlay["u_viewport"].value = tuple(float(v) for v in self.lab.size)
        self._overlay["u_rect"].value = tuple(float(v) for v in rect)
        self.ctx.enable_only(moderngl.BLEND)
        self._quad.render(moderngl.TRIANGLE_STRIP)
        self.ctx.disable(moderngl.BLEND)

    def frame(self, dt: float, fps: float) -> None:
        self._poll_drag()
        self.lab.size = glfw.get_framebuffer_size(self.handle)
        self.lab.advance(dt)
        width, height = self.lab.size
        screen = self.ctx.screen
        # The heat map is drawn from the stencil, read back; a picture to save or record is read back too.
        if Overlay.STENCIL in self.lab.overlays or self.recorder.recording or self._save_next:
            read = Readback.STENCIL if Overlay.STENCIL in self.lab.overlays else Readback.COLOR
            image = compose(self.lab.render_frame(self.ctx, read=read), self.lab.overlays, info=False)
            self.recorder.add(image, dt)
            if self._save_next:
                self._save_next = False
                path = picture_path("render", ".png")
                try:
                    write_image(path, image)
                    self.message = f"saved {path}"
                except OSError as exc:
                    self.message = f"not saved: {exc}"
            screen.use()
            self._draw_image("frame", np.dstack([image, np.full((height, width), 255, np.uint8)]), (0, 0, width, height))
        else:
            self.lab.render_frame(self.ctx, read=Readback.NONE)
            self.lab.show_on(screen)
            screen.use()
        lines = hud_lines(self.lab, fps) + ([self.message] if self.message else [])
        scale = max(0.4, height / 1100)  # readable from the back of a classroom
        band = line_height(scale) * len(lines) + 14
        hud = draw_info(np.zeros((band, width, 3), np.uint8), lines, scale)
        alpha = np.where(hud.any(axis=2), 255, 150).astype(np.uint8)  # a dark band, opaque text
        self._draw_image("hud", np.dstack([hud, alpha]), (0, 0, width, band))

    def run(self, frames: int | None = None, screenshot: str | None = None, step: float | None = None) -> None:
        last, fps, count = time.perf_counter(), 0.0, 0
        while self.running and not glfw.window_should_close(self.handle):
            now = time.perf_counter()
            dt = step if step is not None else now - last
            fps = 0.9 * fps + 0.1 / max(now - last, 1e-6) if count else 0.0
            last = now
            self.frame(dt, fps)
            if screenshot and count + 1 >= frames:
                write_image(screenshot, np.flipud(read_screen(self.lab.size)))
            glfw.swap_buffers(self.handle)
            glfw.poll_events()
            count += 1
            if frames is not None and count >= frames:
                break

    def close(self) -> None:
        self.lab.release()
        glfw.terminate()
