"""Each volume drawn only in its scissor rectangle counts exactly as the whole volume does."""
import numpy as np
import pytest

from visilab.renderer.annotate import compose
from visilab.renderer.camera import preset_camera
from visilab.renderer.options import RenderOptions
from visilab.renderer.scene import Scene
from visilab.renderer.scissor import box_corners, scissor_rect, swept_region_points

SIZE = (240, 180)


@pytest.mark.parametrize("technique", ["zpass", "zfail", "auto"])
@pytest.mark.parametrize("preset", ["overview", "inside"])
def test_scissored_volumes_count_what_the_whole_volumes_count(renderers, technique, preset):
    scene, renderer = Scene(12), renderers(SIZE)
    cut = 0
    for t in (0.0, 1.3, 2.9, 4.4):
        state = scene.at(t)
        camera = preset_camera(preset, scene, state)
        whole = renderer.render(state, camera, RenderOptions(technique)).stencil.copy()
        scissored = renderer.render(state, camera, RenderOptions(technique, scissor=True))
        np.testing.assert_array_equal(scissored.stencil, whole, err_msg=f"{technique} {preset} t={t}")
        # The eye inside a volume (z-pass's miscount) keeps that volume's rectangle whole.
        cut += sum(w * h < SIZE[0] * SIZE[1] for _, _, w, h in scissored.scissors)
    assert cut > 0  # the rectangles did cut something: the test compares two different draws


def test_the_swept_region_holds_every_point_the_volume_shadows_in_the_room():
    rng = np.random.default_rng(3)
    light, lower, upper = np.array([0.0, 3.0, 0.0]), np.array([1.0, 1.0, -0.5]), np.array([2.0, 1.6, 0.5])
    room_lower, room_upper = np.array([-9.0, 0.0, -9.0]), np.array([9.0, 9.0, 9.0])
    region = swept_region_points(light, lower, upper, room_lower, room_upper)
    # Points of the region: from the light through the box, beyond it, kept inside the room.
    through = lower + rng.random((4000, 3)) * (upper - lower)
    scale = 1 + rng.random((4000, 1)) * 20
    shadowed = light + scale * (through - light)
    shadowed = shadowed[np.all((shadowed >= room_lower) & (shadowed <= room_upper), axis=1)]
    # Each lies in the region's bounding box (a weaker, checkable form of its hull).
    assert np.all(shadowed >= region.min(axis=0) - 1e-6) and np.all(shadowed <= region.max(axis=0) + 1e-6)
    assert len(box_corners(lower, upper)) == 8


def test_a_rectangle_is_cut_at_the_near_plane_and_empty_behind_the_eye():
    view_proj = np.eye(4)
    view_proj[3] = [0, 0, -1, 0]  # w = -z: the eye at the origin looking down -z
    ahead = np.array([[-0.5, -0.5, -1.0], [0.5, 0.5, -1.0]])
    assert scissor_rect(ahead, view_proj, (100, 100)) == (24, 24, 52, 52)
    assert scissor_rect(-ahead, view_proj, (100, 100)) == (0, 0, 0, 0)  # all behind the eye
    straddling = np.array([[0.0, 0.0, -1.0], [0.2, 0.0, 1.0]])  # one point ahead, one behind
    x, y, w, h = scissor_rect(straddling, view_proj, (100, 100), near=0.5)
    assert x <= 50 and x + w > 50 and w < 100  # cut at w = 0.5, not widened to the whole screen


def test_the_overlay_outlines_the_rectangles_and_changes_nothing_else(renderers):
    scene, renderer = Scene(12), renderers(SIZE)
    state = scene.at(1.3)
    camera = preset_camera("overview", scene, state)
    frame = renderer.render(state, camera, RenderOptions("zfail", overlays=frozenset({"scissor"})))
    shown = compose(frame, {"scissor"}, info=False)
    changed = np.any(shown != frame.color, axis=2)
    assert changed.any()
    assert np.all(shown[changed] == 255)  # white dashes only
