import pytest

from visilab.renderer import context


def test_shared_context_is_one_opengl_33_context(gl_context):
    assert context.shared_context() is gl_context
    assert gl_context.version_code >= context.REQUIRED_VERSION


def test_unknown_backend_is_a_clear_error():
    with pytest.raises(ValueError, match="unknown GL backend 'vulkan'"):
        context.create_context("vulkan")


def test_missing_gl_names_the_system_packages(monkeypatch):
    def no_egl(**kwargs):
        raise Exception("eglGetDisplay failed")

    monkeypatch.setattr(context.moderngl, "create_standalone_context", no_egl)
    with pytest.raises(context.ContextError, match="libegl-mesa0") as error:
        context.create_context("egl")
    assert "eglGetDisplay failed" in str(error.value)
