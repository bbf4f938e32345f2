"""Golden images: the lab's pictures must not drift unnoticed.

Rendered on Mesa's llvmpipe, where they are reproducible; the tolerance allows for
another Mesa build rasterising edges a little differently. On failure the actual
picture and an amplified difference are written beside the golden one. Regenerate
with ``pytest tests/renderer/test_golden.py --regen-golden`` after checking them.
"""
from pathlib import Path

import pytest
from render_helpers import assert_image_close

from visilab.files import read_png, write_png
from visilab.renderer.annotate import compose
from visilab.renderer.camera import preset_camera
from visilab.renderer.scene import Scene
from visilab.renderer.shadow_renderer import RenderOptions

GOLDEN = Path(__file__).resolve().parents[1] / "golden"

CASES = {
    "overview_zfail_overlays": (1.0, "overview", RenderOptions("zfail", overlays=frozenset({"stencil", "silhouettes", "volumes"}))),
    "overview_none": (1.0, "overview", RenderOptions("none")),
    "inside_zpass_stencil": (2.5, "inside", RenderOptions("zpass", overlays=frozenset({"stencil"}))),
    "inside_zfail": (2.5, "inside", RenderOptions("zfail")),
    "overview_auto_nocaps": (4.0, "overview", RenderOptions("auto", caps=False)),
    "overview_shadowmap_overlay": (1.0, "overview", RenderOptions("shadowmap", overlays=frozenset({"shadowmap"}))),
    "overview_shadowmap_acne": (1.0, "overview", RenderOptions("shadowmap", bias=0.0, slope_bias=0.0, pcf=1, map_room=True)),
}


@pytest.mark.parametrize("name", sorted(CASES))
def test_frame_matches_its_golden_image(renderers, regen_golden, name):
    t, preset, options = CASES[name]
    scene = Scene(24)
    state = scene.at(t)
    frame = renderers((200, 150)).render(state, preset_camera(preset, scene, state), options)
    actual = compose(frame, options.overlays, info=False)
    golden_path = GOLDEN / f"{name}.png"
    if regen_golden or not golden_path.exists():
        write_png(golden_path, actual)
        if not regen_golden:
            pytest.fail(f"{golden_path} did not exist and was written; check it and commit it")
    assert_image_close(actual, read_png(golden_path), name, failures=GOLDEN)
