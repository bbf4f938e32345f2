"""A picture handed to Dear PyGui as bytes, through the GL context both share.

Dear PyGui's raw textures take float RGBA only and are uploaded again every frame,
shown or not: 16 bytes a pixel, 17 MB a frame for a 1464x732 picture, converted from
uint8 first. Its static textures are uploaded once. ModernGL is attached to Dear
PyGui's GL context (the one-context rule), so the GL texture behind a static texture
can be found, by its size and a marker pixel, and written as uint8 RGB when the picture
changes. Without a ModernGL context the picture goes through a raw texture as before.
"""
from __future__ import annotations

import itertools

import dearpygui.dearpygui as dpg
import moderngl
import numpy as np

from .widgets import rgba_float

_markers = itertools.count(1)


class SharedTexture:
    """A Dear PyGui texture of ``size`` (width, height) showing (H, W, 3) uint8 pictures, top row first.

    ``tag`` is the Dear PyGui item for ``add_image``. Call :meth:`release` when done.
    """

    def __init__(self, registry, size: tuple[int, int], ctx: moderngl.Context | None = None):
        self.size = tuple(size)
        self._ctx = ctx
        self._gl: moderngl.Texture | None = None  # the static texture's GL texture, once found
        self._pending: np.ndarray | None = None  # shown once the GL texture exists (Dear PyGui makes it in its next frame)
        width, height = self.size
        first = np.zeros((height, width, 3), np.uint8)
        if ctx is None:
            self.tag = dpg.add_raw_texture(width, height, rgba_float(first), format=dpg.mvFormat_Float_rgba,
                                           parent=registry)
            return
        # The marker, in pixel (0, 0), tells this texture from any other of its size. Its
        # bytes are k/255 exactly, so Dear PyGui's float upload keeps them.
        serial = next(_markers)
        self._marker = np.array([serial % 251 + 1, serial // 251 % 251 + 1, 200], np.uint8)
        first[0, 0] = self._marker
        self.tag = dpg.add_static_texture(width, height, rgba_float(first), parent=registry)

    def show(self, picture: np.ndarray) -> None:
        """Show ``picture`` from the next frame on."""
        if picture.shape[:2] != (self.size[1], self.size[0]):
            raise ValueError(f"a {picture.shape[1]}x{picture.shape[0]} picture for a {self.size[0]}x{self.size[1]} texture")
        if self._ctx is None:
            dpg.set_value(self.tag, rgba_float(picture))
            return
        if self._gl is None:
            self._gl = self._find()
        if self._gl is None:
            self._pending = picture
            return
        self._gl.write(np.ascontiguousarray(picture), alignment=1)

    def flush(self) -> None:
        """Write a picture held back while the GL texture did not exist yet (call after a frame)."""
        if self._pending is not None:
            picture, self._pending = self._pending, None
            self.show(picture)

    def _find(self) -> moderngl.Texture | None:
        """The GL texture Dear PyGui made for ours: its size, and the marker in its first pixel."""
        from OpenGL import GL

        bound = self._ctx.fbo if isinstance(self._ctx.fbo, moderngl.Framebuffer) else self._ctx.screen
        probe = int(GL.glGenTextures(1))  # names in use lie below a fresh one
        GL.glDeleteTextures([probe])
        width, height = self.size
        found = None
        for name in range(1, probe):
            if not GL.glIsTexture(name):
                continue
            GL.glBindTexture(GL.GL_TEXTURE_2D, name)
            if (GL.glGetTexLevelParameteriv(GL.GL_TEXTURE_2D, 0, GL.GL_TEXTURE_WIDTH) != width
                    or GL.glGetTexLevelParameteriv(GL.GL_TEXTURE_2D, 0, GL.GL_TEXTURE_HEIGHT) != height):
                continue
            rgba = self._ctx.external_texture(name, self.size, 4, 0, "f1")
            reader = self._ctx.framebuffer([rgba])
            pixel = np.frombuffer(reader.read(viewport=(0, 0, 1, 1), components=3), np.uint8)
            reader.release()
            if np.array_equal(pixel, self._marker):
                found = self._ctx.external_texture(name, self.size, 3, 0, "f1")  # written as RGB bytes
                break
        GL.glBindTexture(GL.GL_TEXTURE_2D, 0)
        bound.use()
        return found

    def release(self) -> None:
        """Delete the Dear PyGui texture (it owns the GL one; the wrapper is never released)."""
        self._gl = None
        if dpg.does_item_exist(self.tag):
            dpg.delete_item(self.tag)
