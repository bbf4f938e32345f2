"""Shared fixtures: one GL context for the whole run, checked for GL errors around each test,
and the renderers the rendering tests draw with (the checks they share: ``render_helpers``)."""
from __future__ import annotations

from pathlib import Path

import pytest

SHARED_DATA = Path(__file__).resolve().parents[2] / "shared" / "data"


@pytest.fixture(scope="session", autouse=True)
def private_cache(tmp_path_factory):
    """The run's own cache of built-in data and trained studies: never the user's."""
    with pytest.MonkeyPatch.context() as patch:
        patch.setenv("VISILAB_CACHE_DIR", str(tmp_path_factory.mktemp("visilab-cache")))
        yield


@pytest.fixture(scope="session", autouse=True)
def english_window():
    """The window in English whatever the machine's locale: the GUI tests find controls by their English labels."""
    with pytest.MonkeyPatch.context() as patch:
        patch.setenv("LANGUAGE", "en")
        yield


@pytest.fixture(scope="session")
def gl_context():
    from visilab.renderer.context import shared_context

    return shared_context()


@pytest.fixture
def ctx(gl_context):
    """The shared context, asserted free of GL errors before and after the test."""
    assert gl_context.error == "GL_NO_ERROR", "a previous test left a GL error"
    yield gl_context
    assert gl_context.error == "GL_NO_ERROR"


@pytest.fixture(scope="module")
def renderers(gl_context):
    """``renderers(size)``: one ShadowRenderer a size for the module, released after it."""
    from visilab.renderer.shadow_renderer import ShadowRenderer

    made = {}

    def renderer_of(size=(160, 120)):
        if size not in made:
            made[size] = ShadowRenderer(gl_context, size)
        return made[size]

    yield renderer_of
    for renderer in made.values():
        renderer.release()


@pytest.fixture(scope="module")
def renderer(renderers):
    """A 160x120 renderer."""
    return renderers((160, 120))


@pytest.fixture(scope="module")
def lab(renderer):
    """(the tori at precision 16, a 160x120 renderer)."""
    from visilab.renderer.scene import Scene

    return Scene(16), renderer


@pytest.fixture(scope="session")
def small_library(tmp_path_factory, gl_context):
    """``small_library(seed, frames)``: a folder of the synthetic library at 160x120, rendered once a run."""
    from visilab.localization.synthetic import SynthConfig, write_dataset

    made = {}

    def make(seed: int, frames: int) -> Path:
        if (seed, frames) not in made:
            folder = tmp_path_factory.mktemp(f"library-{seed}-{frames}") / "lib"
            write_dataset(folder, SynthConfig(seed=seed, frames=frames, size=(160, 120)))
            made[seed, frames] = folder
        return made[seed, frames]
    return make


@pytest.fixture(scope="session")
def shared_data() -> Path:
    """The real image sequences beside the checkout; tests that need them skip when absent."""
    if not SHARED_DATA.is_dir():
        pytest.skip(f"reference data not present at {SHARED_DATA}")
    return SHARED_DATA


def pytest_addoption(parser):
    parser.addoption("--regen-golden", action="store_true", help="rewrite the golden images under tests/golden/")


@pytest.fixture
def regen_golden(request) -> bool:
    return request.config.getoption("--regen-golden")
