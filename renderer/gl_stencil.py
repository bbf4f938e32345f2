"""The stencil buffer, through raw OpenGL: the one module that imports PyOpenGL.

ModernGL 5.x has no stencil API (moderngl issue 676), so this module makes the
``DEPTH24_STENCIL8`` framebuffer, applies a pass's stencil state, clears the
stencil and reads it back. Everything ModernGL can do (masks, depth test, culling,
blending) stays with ModernGL, so its cached state never goes stale.
"""
from __future__ import annotations

import ctypes
from types import SimpleNamespace

import moderngl
import numpy as np
from OpenGL.error import GLError
from OpenGL.raw.GL.VERSION import GL_1_0, GL_1_1, GL_1_4, GL_2_0, GL_3_0, GL_3_2

from .passes import Pass, Target

# PyOpenGL's raw entry points of the GL versions this module needs, as one namespace:
# importing OpenGL.GL wraps every extension first, 0.3 s of every command's start
# (these cost 0.1 s). Raw functions fill arrays instead of returning; they check errors once
# OpenGL.GL is loaded, which PyOpenGL's array handling does at the first array filled.
GL = SimpleNamespace(**{name: getattr(version, name) for version in (GL_1_0, GL_1_1, GL_1_4, GL_2_0, GL_3_0, GL_3_2)
                        for name in dir(version) if name.startswith(("gl", "GL_"))})

_FUNCS = {"always": GL.GL_ALWAYS, "equal": GL.GL_EQUAL, "notequal": GL.GL_NOTEQUAL, "less": GL.GL_LESS,
          "lequal": GL.GL_LEQUAL, "greater": GL.GL_GREATER}
_OPS = {"keep": GL.GL_KEEP, "zero": GL.GL_ZERO, "replace": GL.GL_REPLACE, "incr": GL.GL_INCR,
        "decr": GL.GL_DECR, "incr_wrap": GL.GL_INCR_WRAP, "decr_wrap": GL.GL_DECR_WRAP, "invert": GL.GL_INVERT}
_DEPTH_FUNCS = {"less": "<", "lequal": "<=", "equal": "==", "always": "1"}
_CULL = {"back": "back", "front": "front"}
DEPTH_CLAMP = GL.GL_DEPTH_CLAMP


def _new_name(generate) -> int:
    """One name from a raw ``glGen*`` entry point."""
    names = np.zeros(1, np.uint32)
    generate(1, names)
    return int(names[0])


def _read_pixels(size: tuple[int, int], format: int, channels: int) -> np.ndarray:
    """The bound read framebuffer's pixels as (H, W, channels) uint8, bottom row first."""
    pixels = np.empty((size[1], size[0], channels), np.uint8)
    GL.glPixelStorei(GL.GL_PACK_ALIGNMENT, 1)
    # A ctypes array: what the raw entry point takes, and what it takes once OpenGL.GL
    # (imported by others) has given it PyOpenGL's array handling.
    GL.glReadPixels(0, 0, size[0], size[1], format, GL.GL_UNSIGNED_BYTE,
                    (ctypes.c_ubyte * pixels.size).from_buffer(pixels))
    return pixels


class StencilFramebuffer:
    """An offscreen RGBA8 + DEPTH24_STENCIL8 framebuffer, wrapped as a ModernGL framebuffer."""

    def __init__(self, ctx: moderngl.Context, size: tuple[int, int]):
        self.ctx = ctx
        self.size = size
        self.color = ctx.renderbuffer(size, 4)
        self._depth_stencil = _new_name(GL.glGenRenderbuffers)
        GL.glBindRenderbuffer(GL.GL_RENDERBUFFER, self._depth_stencil)
        GL.glRenderbufferStorage(GL.GL_RENDERBUFFER, GL.GL_DEPTH24_STENCIL8, *size)
        self._glo = _new_name(GL.glGenFramebuffers)
        GL.glBindFramebuffer(GL.GL_FRAMEBUFFER, self._glo)
        GL.glFramebufferRenderbuffer(GL.GL_FRAMEBUFFER, GL.GL_COLOR_ATTACHMENT0, GL.GL_RENDERBUFFER, self.color.glo)
        GL.glFramebufferRenderbuffer(GL.GL_FRAMEBUFFER, GL.GL_DEPTH_STENCIL_ATTACHMENT, GL.GL_RENDERBUFFER, self._depth_stencil)
        status = GL.glCheckFramebufferStatus(GL.GL_FRAMEBUFFER)
        if status != GL.GL_FRAMEBUFFER_COMPLETE:
            raise RuntimeError(f"the depth-stencil framebuffer is incomplete (status 0x{status:x})")
        self.fbo = ctx.detect_framebuffer(self._glo)

    def clear(self, color=(0.0, 0.0, 0.0, 1.0)) -> None:
        """Clear colour, depth and stencil (``fbo.clear`` leaves the stencil alone)."""
        self.fbo.color_mask = (True, True, True, True)
        self.fbo.depth_mask = True
        self.fbo.use()
        self.fbo.clear(*color, depth=1.0)
        GL.glStencilMask(0xFF)
        GL.glClearStencil(0)
        GL.glClear(GL.GL_STENCIL_BUFFER_BIT)

    def read_color(self) -> np.ndarray:
        """(H, W, 3) uint8, bottom row first (as GL stores it)."""
        data = self.fbo.read(components=3, alignment=1)
        return np.frombuffer(data, np.uint8).reshape(self.size[1], self.size[0], 3)

    def read_rgba(self) -> np.ndarray:
        """(H, W, 4) uint8, bottom row first."""
        data = self.fbo.read(components=4, alignment=1)
        return np.frombuffer(data, np.uint8).reshape(self.size[1], self.size[0], 4)

    def read_depth(self) -> np.ndarray:
        """(H, W) float32 window depth in [0, 1], bottom row first."""
        data = self.fbo.read(attachment=-1, components=1, dtype="f4", alignment=1)
        return np.frombuffer(data, np.float32).reshape(self.size[1], self.size[0])

    def read_stencil(self) -> np.ndarray:
        """(H, W) uint8 stencil values, bottom row first."""
        GL.glBindFramebuffer(GL.GL_READ_FRAMEBUFFER, self._glo)
        return _read_pixels(self.size, GL.GL_STENCIL_INDEX, 1)[..., 0]

    def blit_color(self, screen: moderngl.Framebuffer) -> None:
        """Copy the colour to ``screen`` (same size) on the GPU. ModernGL's copy_framebuffer
        also copies depth, which fails between different depth formats."""
        GL.glBindFramebuffer(GL.GL_READ_FRAMEBUFFER, self._glo)
        # ModernGL's depth read leaves this framebuffer's read buffer at GL_NONE, and a blit
        # from GL_NONE copies nothing: the window then showed its last frame for ever.
        GL.glReadBuffer(GL.GL_COLOR_ATTACHMENT0)
        GL.glBindFramebuffer(GL.GL_DRAW_FRAMEBUFFER, screen.glo)
        width, height = self.size
        GL.glBlitFramebuffer(0, 0, width, height, 0, 0, width, height, GL.GL_COLOR_BUFFER_BIT, GL.GL_NEAREST)

    def release(self) -> None:
        if self.ctx.fbo is self.fbo:  # leave nobody holding a framebuffer about to vanish
            default_framebuffer(self.ctx).use()
        self.fbo.release()
        GL.glDeleteFramebuffers(1, np.array([self._glo], np.uint32))
        GL.glDeleteRenderbuffers(1, np.array([self._depth_stencil], np.uint32))
        self.color.release()


# -- textures another library made on this context (Dear PyGui's) ------------------------
def texture_probe() -> int:
    """A texture name generated and deleted at once: the names made after it lie above it
    (Mesa counts names up; a driver that hands out freed names gives this one next)."""
    name = _new_name(GL.glGenTextures)
    GL.glDeleteTextures(1, np.array([name], np.uint32))
    return name


def live_textures(first: int, stop: int) -> list[int]:
    """The texture names in use from ``first`` up to ``stop`` (two :func:`texture_probe`)."""
    return [name for name in range(first, stop) if GL.glIsTexture(name)]


def texture_2d_format(name: int) -> tuple[int, int, int] | None:
    """(width, height, internal format) of texture ``name``, or None if it is not a 2D texture.

    Binding a texture array or a cube map as 2D is a GL error, caught here: PyOpenGL raises
    it (its array handling, used by the first call that fills an array, imports ``OpenGL.GL``,
    which checks these entry points too), or, with its checks off, it is read back. The 2D
    binding of the active unit is restored.
    """
    bound = np.zeros(1, np.int32)
    GL.glGetIntegerv(GL.GL_TEXTURE_BINDING_2D, bound)
    while GL.glGetError() != GL.GL_NO_ERROR:  # what an earlier call left must not be taken for ours
        pass
    try:
        GL.glBindTexture(GL.GL_TEXTURE_2D, name)
        if GL.glGetError() != GL.GL_NO_ERROR:  # PyOpenGL's checks off
            return None
        values = []
        for parameter in (GL.GL_TEXTURE_WIDTH, GL.GL_TEXTURE_HEIGHT, GL.GL_TEXTURE_INTERNAL_FORMAT):
            value = np.zeros(1, np.int32)
            GL.glGetTexLevelParameteriv(GL.GL_TEXTURE_2D, 0, parameter, value)
            values.append(int(value[0]))
        return tuple(values)
    except GLError:  # PyOpenGL's checks on
        return None
    finally:
        GL.glBindTexture(GL.GL_TEXTURE_2D, int(bound[0]))


def default_framebuffer(ctx: moderngl.Context) -> moderngl.Framebuffer:
    """Framebuffer 0: the window's, or a headless context's (ModernGL's ``ctx.screen`` is None there)."""
    return ctx.screen or ctx.detect_framebuffer(0)


def read_screen(size: tuple[int, int]) -> np.ndarray:
    """The window's back buffer as (H, W, 3) uint8, bottom row first. ModernGL's
    ``ctx.screen.read`` selects a colour attachment, which the default framebuffer lacks."""
    GL.glBindFramebuffer(GL.GL_READ_FRAMEBUFFER, 0)
    GL.glReadBuffer(GL.GL_BACK)
    return _read_pixels(size, GL.GL_RGB, 3)


def apply(ctx: moderngl.Context, fbo: moderngl.Framebuffer, state: Pass) -> None:
    """Put the GL into the state ``state`` describes (before drawing its geometry)."""
    if state.target != Target.SHADOW_MAP:  # the map is depth only: its framebuffer refuses a colour mask
        fbo.color_mask = (state.color_write,) * 4
    fbo.depth_mask = state.depth_write
    fbo.use()  # ModernGL applies the masks here, not when they are set

    flags = moderngl.DEPTH_TEST
    if state.cull in _CULL:
        flags |= moderngl.CULL_FACE
        ctx.cull_face = _CULL[state.cull]
    if state.blend:
        flags |= moderngl.BLEND
        ctx.blend_func = moderngl.SRC_ALPHA, moderngl.ONE_MINUS_SRC_ALPHA
    ctx.enable_only(flags)
    ctx.depth_func = _DEPTH_FUNCS[state.depth_func]

    (GL.glEnable if state.depth_clamp else GL.glDisable)(DEPTH_CLAMP)
    if state.stencil_func is None:
        GL.glDisable(GL.GL_STENCIL_TEST)
        return
    GL.glEnable(GL.GL_STENCIL_TEST)
    GL.glStencilMask(0xFF)
    GL.glStencilFuncSeparate(GL.GL_FRONT_AND_BACK, _FUNCS[state.stencil_func], state.stencil_ref, 0xFF)
    for face, ops in ((GL.GL_FRONT, state.front), (GL.GL_BACK, state.back)):
        GL.glStencilOpSeparate(face, _OPS[ops.stencil_fail], _OPS[ops.depth_fail], _OPS[ops.depth_pass])


def reset(ctx: moderngl.Context) -> None:
    """Leave the GL as others expect it: stencil test and depth clamp off, default masks."""
    GL.glDisable(GL.GL_STENCIL_TEST)
    GL.glDisable(DEPTH_CLAMP)
    GL.glStencilMask(0xFF)
    ctx.enable_only(moderngl.NOTHING)
    ctx.depth_func = "<"


def scissor(rect: tuple[int, int, int, int] | None) -> None:
    """Draw only inside ``rect`` (x, y, width, height from the bottom left), or everywhere (None)."""
    if rect is None:
        GL.glDisable(GL.GL_SCISSOR_TEST)
        return
    GL.glEnable(GL.GL_SCISSOR_TEST)
    GL.glScissor(*(int(v) for v in rect))
