"""A picture handed to Dear PyGui as bytes, through the GL context both share.

Dear PyGui's raw textures take float RGBA only and are uploaded again every frame,
shown or not: 16 bytes a pixel, 17 MB a frame for a 1464x732 picture, converted from
uint8 first. Its static textures are uploaded once. ModernGL is attached to Dear
PyGui's GL context (the one-context rule), so the GL texture behind a static texture
can be found and written as uint8 RGB when the picture changes. Dear PyGui cannot take
a texture made elsewhere (its issue 1122), so it is searched for:

- only among the texture names made between two probes, one before Dear PyGui's next
  frame (when it makes the texture) and one after;
- only 2D RGBA8 textures of the picture's size are read (a texture array, or a depth
  texture of the same size, is skipped without an error), and the one whose first pixel
  holds this texture's marker is it;
- the GL bindings are given back whatever happens;
- when it is not found within ``SEARCH_FRAMES`` frames, the picture goes through a raw
  texture from then on, with one line on stderr. Without a ModernGL context it does so
  from the start.
"""
from __future__ import annotations

import itertools
import sys

import dearpygui.dearpygui as dpg
import moderngl
import numpy as np

from ..renderer import gl_stencil
from .widgets import rgba_float

SEARCH_FRAMES = 3  # Dear PyGui makes a static texture's GL texture in its next frame; a margin
_RGBA8 = (gl_stencil.GL.GL_RGBA, gl_stencil.GL.GL_RGBA8)  # what Dear PyGui asks for, and what drivers report
_markers = itertools.count(1)


class SharedTexture:
    """A Dear PyGui texture of ``size`` (width, height) showing (H, W, 3) uint8 pictures, top row first.

    ``tag`` is the Dear PyGui item for ``add_image`` (a fallback to a raw texture moves the
    images showing it to the new one). Call :meth:`release` when done.
    """

    def __init__(self, registry, size: tuple[int, int], ctx: moderngl.Context | None = None):
        self.size = tuple(size)
        self._registry = registry
        self._ctx = ctx
        self._gl: moderngl.Texture | None = None  # the static texture's GL texture, once found
        self._pending: np.ndarray | None = None  # shown once the GL texture is found (Dear PyGui makes it in its next frame)
        width, height = self.size
        first = np.zeros((height, width, 3), np.uint8)
        if ctx is None:
            self.tag = self._raw_texture(first)
            return
        # The marker, in pixel (0, 0), tells this texture from any other of its size. Its
        # bytes are k/255 exactly, so Dear PyGui's float upload keeps them.
        serial = next(_markers)
        self._marker = np.array([serial % 251 + 1, serial // 251 % 251 + 1, 200], np.uint8)
        first[0, 0] = self._marker
        self._first_probe = gl_stencil.texture_probe()
        self.tag = dpg.add_static_texture(width, height, rgba_float(first), parent=registry)
        self._made_at_frame = dpg.get_frame_count()
        self._searched_at_frame = self._made_at_frame

    def show(self, picture: np.ndarray) -> None:
        """Show ``picture`` from the next frame on."""
        if picture.shape[:2] != (self.size[1], self.size[0]):
            raise ValueError(f"a {picture.shape[1]}x{picture.shape[0]} picture for a {self.size[0]}x{self.size[1]} texture")
        if self._ctx is not None and self._gl is None:
            self._gl = self._search()
        if self._ctx is None:  # no ModernGL context, or the search gave up
            dpg.set_value(self.tag, rgba_float(picture))
        elif self._gl is None:
            self._pending = picture
        else:
            self._gl.write(np.ascontiguousarray(picture), alignment=1)

    def flush(self) -> None:
        """Show a picture held back while the GL texture was not found yet (call after a frame)."""
        if self._pending is not None:
            picture, self._pending = self._pending, None
            self.show(picture)

    def _search(self) -> moderngl.Texture | None:
        """Look once a frame, after Dear PyGui has drawn one; give up after ``SEARCH_FRAMES``."""
        frame = dpg.get_frame_count()
        if frame == self._searched_at_frame:
            return None
        self._searched_at_frame = frame
        found = self._find(gl_stencil.live_textures(self._first_probe, gl_stencil.texture_probe()))
        if found is None and frame - self._made_at_frame >= SEARCH_FRAMES:
            self._fall_back()
        return found

    def _find(self, names: list[int]) -> moderngl.Texture | None:
        """The GL texture among ``names`` that is ours: its size, format, and the marker in its first pixel."""
        bound = self._ctx.fbo if isinstance(self._ctx.fbo, moderngl.Framebuffer) else gl_stencil.default_framebuffer(self._ctx)
        width, height = self.size
        try:
            for name in names:
                found = gl_stencil.texture_2d_format(name)
                if found is None or found[:2] != (width, height) or found[2] not in _RGBA8:
                    continue
                rgba = self._ctx.external_texture(name, self.size, 4, 0, "f1")
                reader = self._ctx.framebuffer([rgba])
                try:
                    pixel = np.frombuffer(reader.read(viewport=(0, 0, 1, 1), components=3), np.uint8)
                finally:
                    reader.release()
                if np.array_equal(pixel, self._marker):
                    return self._ctx.external_texture(name, self.size, 3, 0, "f1")  # written as RGB bytes
            return None
        finally:
            bound.use()

    def _fall_back(self) -> None:
        """From now on, a raw texture: the images that showed the static one show it."""
        width, height = self.size
        print(f"visilab gui: Dear PyGui's GL texture for a {width}x{height} picture was not found in "
              f"{SEARCH_FRAMES} frames; it is shown through a raw texture (slower)", file=sys.stderr)
        static, self.tag = self.tag, self._raw_texture(np.zeros((height, width, 3), np.uint8))
        for item in dpg.get_all_items():
            if dpg.get_item_configuration(item).get("texture_tag") == static:
                dpg.configure_item(item, texture_tag=self.tag)
        dpg.delete_item(static)
        self._ctx = None

    def _raw_texture(self, picture: np.ndarray) -> int:
        width, height = self.size
        return dpg.add_raw_texture(width, height, rgba_float(picture), format=dpg.mvFormat_Float_rgba,
                                   parent=self._registry)

    def release(self) -> None:
        """Delete the Dear PyGui texture (it owns the GL one; the wrapper is never released)."""
        self._gl = None
        if dpg.does_item_exist(self.tag):
            dpg.delete_item(self.tag)
