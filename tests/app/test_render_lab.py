"""The rendering lab's controls, without a window."""
import numpy as np
import pytest

from visilab.app.render_lab import RenderLab, pass_row
from visilab.app.window import KEYS, handle_key, hud_lines
from visilab.renderer.annotate import overlay_stencil
from visilab.renderer.camera import preset_camera
from visilab.renderer.options import PassBuffer, Technique, VolumeBuilder
from visilab.renderer.passes import TECHNIQUES, frame_passes


def test_time_advances_unless_paused_and_step_always_moves():
    lab = RenderLab(precision=4)
    lab.advance(0.5)
    assert lab.time == pytest.approx(0.5)
    lab.paused = True
    lab.advance(0.5)
    assert lab.time == pytest.approx(0.5)
    lab.step()
    assert lab.time == pytest.approx(0.5 + 1 / 30)


def test_dragging_orbits_around_the_target_keeping_the_distance():
    lab = RenderLab(precision=4)
    before = lab.camera()
    lab.drag(lab.size[0] / 2, 0)  # half the image across: a quarter turn
    after = lab.camera()
    assert lab.preset is None
    assert np.allclose(after.target, before.target)
    offset_before = np.subtract(before.eye, before.target)
    offset_after = np.subtract(after.eye, after.target)
    assert np.linalg.norm(offset_after) == pytest.approx(np.linalg.norm(offset_before))
    horizontal = offset_before[[0, 2]] @ offset_after[[0, 2]]
    assert horizontal == pytest.approx(0, abs=1e-6)


def test_zoom_moves_closer_and_presets_take_the_camera_back():
    lab = RenderLab(precision=4)
    start = np.linalg.norm(np.subtract(lab.camera().eye, lab.camera().target))
    lab.zoom(2)
    closer = np.linalg.norm(np.subtract(lab.camera().eye, lab.camera().target))
    assert closer == pytest.approx(start * 0.81)
    lab.set_preset("overview")
    assert lab.camera() == preset_camera("overview", lab._scene, lab._scene.at(lab.time))
    with pytest.raises(ValueError, match="unknown camera preset"):
        lab.set_preset("sideways")


def test_keys_cycle_the_technique_and_toggle_what_they_name():
    lab = RenderLab(precision=4)
    seen = [lab.technique]
    for _ in TECHNIQUES:
        assert handle_key(lab, "t")
        seen.append(lab.technique)
    assert set(seen) == set(TECHNIQUES) and seen[-1] == seen[0]
    handle_key(lab, "c")
    handle_key(lab, "h")
    handle_key(lab, "space")
    handle_key(lab, "up")
    assert (lab.caps, lab.overlays, lab.paused) == (False, {"stencil"}, True)
    assert lab.light[1] == pytest.approx(3.45)
    handle_key(lab, "2")
    assert lab.preset == "inside"
    assert handle_key(lab, "escape") is False
    assert all(key in " ".join(hud_lines(lab, 30.0)) for key, _ in KEYS)


def test_passes_table_names_the_stencil_operations():
    rows = [pass_row(p) for p in frame_passes("zfail", {"zfail"})]
    volume = next(r for r in rows if r[0] == "volumes (zfail)")
    assert volume[2] == "none"  # no colour or depth writes
    assert volume[4] == "always; F -1 on z-fail, B +1 on z-fail"  # Carmack's reverse: counted behind the surface
    zpass = next(r for r in (pass_row(p) for p in frame_passes("zpass", {"zpass"})) if r[0] == "volumes (zpass)")
    assert zpass[4] == "always; F +1 on z-pass, B -1 on z-pass"
    lit = next(r for r in rows if r[0] == "lit")
    assert lit[4] == "equal 0"
    # Short enough for a narrow column: no word longer than the longest head word wraps inside itself.
    assert max(len(word) for row in rows for cell in row for word in cell.split()) <= len("(shadowmap)")


def test_lab_renders_what_it_says(gl_context, renderers):
    """The picture is the frame of the lab's state with the stencil heat map over it: the
    room fills it, part of it (not all) is in shadow, darker than the lit part."""
    lab = RenderLab(size=(64, 48), precision=6, overlays={"stencil"}, time=1.0)
    try:
        image = lab.render(gl_context)
    finally:
        lab.release()
    frame = lab.last_frame
    assert image.shape == (48, 64, 3)
    state = lab._scene.at(lab.time, lab.light)
    twin = renderers((64, 48)).render(state, preset_camera("overview", lab._scene, state), frame.options)
    np.testing.assert_array_equal(frame.color, twin.color)
    np.testing.assert_array_equal(frame.stencil, twin.stencil)  # the heat map's counts, read without the depth
    geometry = twin.depth < 1
    assert geometry.mean() > 0.9 and 0.05 < twin.shadow[geometry].mean() < 0.5
    assert frame.color[geometry & ~twin.shadow].mean() > 2 * frame.color[twin.shadow].mean()
    np.testing.assert_array_equal(image, overlay_stencil(frame.color, frame.stencil))
    assert np.any(image[frame.stencil != 0] != frame.color[frame.stencil != 0])  # the heat map is drawn
    assert lab.passes_table()[0][0] == "ambient"


def test_a_clicked_pixel_is_probed_on_the_frame_shown(gl_context):
    """The panel's probe of a pixel: its z-fail count is the frame's stencil there, and with the
    eye inside a volume it names the volume."""
    import re

    lab = RenderLab(size=(96, 72), technique="zfail", overlays={"stencil"}, time=2.5, paused=True)
    lab.set_preset("inside")
    try:
        frame = lab.render_frame(gl_context, read="all")
        texts = []
        for x, y in ((20, 20), (48, 36), (80, 60), (10, 65)):
            text = lab.probe(x, y)
            stored = int(re.search(r"z-fail [+-]\d+ \(stored (\d+)\)", text).group(1))
            assert stored == int(frame.stencil[y, x]), (x, y, text)
            texts.append(text)
        assert any("the eye is inside the volume of" in t for t in texts)
        with pytest.raises(ValueError, match="outside the 96x72 picture"):
            lab.probe(96, 10)
    finally:
        lab.release()


def test_the_labs_choices_are_checked_names_and_a_misspelt_one_is_refused(renderer):
    lab = RenderLab(technique="zpass", volumes="gpu", pass_buffer="stencil")
    assert (lab.technique, lab.volumes, lab.pass_buffer) == (Technique.ZPASS, VolumeBuilder.GPU, PassBuffer.STENCIL)
    assert type(lab.technique) is Technique and type(lab.pass_buffer) is PassBuffer
    with pytest.raises(ValueError, match="unknown buffer 'colour': use color, depth, stencil"):
        lab.set_pass_buffer("colour")
    with pytest.raises(ValueError, match="unknown technique 'z-pass'"):
        RenderLab(technique="z-pass")
    state = lab._scene.at(0.0)
    with pytest.raises(ValueError, match="unknown read-back 'colour': use all, color, stencil, none"):
        renderer.render(state, lab.camera(), read="colour")
