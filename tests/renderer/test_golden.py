"""Golden images: the lab's pictures must not drift unnoticed.

Rendered on Mesa's llvmpipe, where they are reproducible; the tolerance allows for
another Mesa build rasterising edges a little differently. On failure the actual
picture and an amplified difference are written beside the golden one. Regenerate
with ``pytest tests/renderer/test_golden.py --regen-golden`` after checking them.
"""
from pathlib import Path

import numpy as np
import pytest

from visilab.files import read_png, write_png
from visilab.renderer.annotate import compose
from visilab.renderer.camera import preset_camera
from visilab.renderer.scene import Scene
from visilab.renderer.shadow_renderer import RenderOptions, ShadowRenderer

GOLDEN = Path(__file__).resolve().parents[1] / "golden"
MAX_MEAN_DIFFERENCE = 1.0  # grey levels, over all pixels and channels
MAX_CHANGED_SHARE = 0.002  # pixels whose largest channel difference exceeds 24 levels

CASES = {
    "overview_zfail_overlays": (1.0, "overview", RenderOptions("zfail", overlays=frozenset({"stencil", "silhouettes", "volumes"}))),
    "overview_none": (1.0, "overview", RenderOptions("none")),
    "inside_zpass_stencil": (2.5, "inside", RenderOptions("zpass", overlays=frozenset({"stencil"}))),
    "inside_zfail": (2.5, "inside", RenderOptions("zfail")),
    "overview_auto_nocaps": (4.0, "overview", RenderOptions("auto", caps=False)),
    "overview_shadowmap_overlay": (1.0, "overview", RenderOptions("shadowmap", overlays=frozenset({"shadowmap"}))),
    "overview_shadowmap_acne": (1.0, "overview", RenderOptions("shadowmap", bias=0.0, slope_bias=0.0, pcf=1, map_room=True)),
}


@pytest.fixture(scope="module")
def renderer(gl_context):
    renderer = ShadowRenderer(gl_context, (200, 150))
    yield renderer
    renderer.release()


@pytest.mark.parametrize("name", sorted(CASES))
def test_frame_matches_its_golden_image(renderer, regen_golden, name):
    t, preset, options = CASES[name]
    scene = Scene(24)
    state = scene.at(t)
    frame = renderer.render(state, preset_camera(preset, scene, state), options)
    actual = compose(frame, options.overlays, info=False)
    golden_path = GOLDEN / f"{name}.png"
    if regen_golden or not golden_path.exists():
        write_png(golden_path, actual)
        if not regen_golden:
            pytest.fail(f"{golden_path} did not exist and was written; check it and commit it")
    golden = read_png(golden_path)
    difference = np.abs(actual.astype(int) - golden.astype(int))
    mean, changed = difference.mean(), np.mean(difference.max(axis=2) > 24)
    if mean > MAX_MEAN_DIFFERENCE or changed > MAX_CHANGED_SHARE:
        write_png(GOLDEN / f"{name}.actual.png", actual)
        write_png(GOLDEN / f"{name}.diff.png", np.clip(difference * 4, 0, 255).astype(np.uint8))
        pytest.fail(f"{name}: mean difference {mean:.2f} (max {MAX_MEAN_DIFFERENCE}), {changed:.2%} of pixels changed "
                    f"(max {MAX_CHANGED_SHARE:.1%}); see {name}.actual.png and {name}.diff.png in {GOLDEN}")
