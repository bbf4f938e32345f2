"""The one place that makes visilab's ModernGL context.

Headless on Linux through EGL (Mesa's llvmpipe when there is no GPU), a hidden
GLFW window where EGL is missing, or attached to a context some other library
already made current (Dear PyGui's, in the GUI).
"""
from __future__ import annotations

import sys

import moderngl

REQUIRED_VERSION = 330
MISSING_PACKAGES_HINT = (
    "install Mesa's EGL and DRI drivers (Debian/Ubuntu: apt-get install libegl1 libegl-mesa0 "
    "libgl1-mesa-dri), or run on a desktop with OpenGL 3.3 drivers"
)


class ContextError(RuntimeError):
    """No usable OpenGL 3.3 context could be made."""


_shared: moderngl.Context | None = None


def create_context(backend: str = "auto") -> moderngl.Context:
    """Create a new ModernGL context.

    Parameters
    ----------
    backend : {"auto", "egl", "glfw", "attach"}
        ``auto`` tries EGL on Linux, then a hidden GLFW window. ``attach`` wraps the
        context that is current on this thread (e.g. Dear PyGui's).
    """
    if backend == "attach":
        return _checked(moderngl.create_context(require=REQUIRED_VERSION), "attached")
    attempts = {"egl": [_egl], "glfw": [_glfw], "auto": [_egl, _glfw] if sys.platform.startswith("linux") else [_glfw]}
    if backend not in attempts:
        raise ValueError(f"unknown GL backend {backend!r}: use auto, egl, glfw or attach")
    reasons = []
    for make in attempts[backend]:
        try:
            return make()
        except Exception as exc:  # every backend fails in its own way; we report them all at once
            reasons.append(f"{make.__name__.strip('_')}: {str(exc).splitlines()[0] if str(exc) else type(exc).__name__}")
    version = f"{REQUIRED_VERSION // 100}.{REQUIRED_VERSION % 100 // 10}"
    raise ContextError(f"no OpenGL {version} context ({'; '.join(reasons)}); {MISSING_PACKAGES_HINT}")


def shared_context() -> moderngl.Context:
    """The process-wide context both labs render with, created on first use."""
    global _shared
    if _shared is None:
        _shared = create_context()
    return _shared


def set_shared_context(ctx: moderngl.Context) -> None:
    """Make ``ctx`` the shared context (the GUI attaches to its own window's context)."""
    global _shared
    _shared = ctx


def _checked(ctx: moderngl.Context, how: str) -> moderngl.Context:
    if ctx.version_code < REQUIRED_VERSION:
        version = ctx.version_code
        ctx.release()
        raise ContextError(f"the {how} context offers OpenGL {version}, visilab needs {REQUIRED_VERSION}")
    return ctx


def _egl() -> moderngl.Context:
    return _checked(moderngl.create_standalone_context(backend="egl", require=REQUIRED_VERSION), "EGL")


_glfw_windows = []  # hidden windows must outlive their contexts


def _glfw() -> moderngl.Context:
    import glfw

    if not glfw.init():
        raise ContextError("GLFW could not initialise (no display?)")
    glfw.window_hint(glfw.VISIBLE, glfw.FALSE)
    glfw.window_hint(glfw.CONTEXT_VERSION_MAJOR, 3)
    glfw.window_hint(glfw.CONTEXT_VERSION_MINOR, 3)
    glfw.window_hint(glfw.OPENGL_PROFILE, glfw.OPENGL_CORE_PROFILE)
    glfw.window_hint(glfw.OPENGL_FORWARD_COMPAT, True)
    window = glfw.create_window(16, 16, "visilab", None, None)
    if not window:
        raise ContextError("GLFW could not open a hidden window")
    glfw.make_context_current(window)
    _glfw_windows.append(window)
    return _checked(moderngl.create_context(require=REQUIRED_VERSION), "GLFW")
