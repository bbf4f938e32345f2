"""The frame pass by pass (``render --passes``) and one frame by two techniques (``render --split``)."""
import json

import numpy as np
import pytest

from visilab.app.cli import main
from visilab.files import read_png
from visilab.renderer.annotate import depth_image, stencil_image
from visilab.renderer.camera import preset_camera
from visilab.renderer.compare import split
from visilab.renderer.dump import load_dump
from visilab.renderer.shadow_renderer import BACKGROUND, RenderOptions
from visilab.renderer.steps import render_steps


def steps_of(lab, options, t=2.5, preset="overview"):
    scene, renderer = lab
    state = scene.at(t)
    return render_steps(renderer, state, preset_camera(preset, scene, state), options)


def test_each_volume_pass_leaves_the_buffers_the_stencil_recipe_says(lab):
    frame, steps = steps_of(lab, RenderOptions("zfail", overlays=frozenset({"silhouettes"})))
    assert [s.state for s in steps] == frame.passes
    by_name = {s.state.name: s for s in steps}
    ambient, volumes, lit, last = by_name["ambient"], by_name["volumes (zfail)"], by_name["lit"], steps[-1]
    # The ambient pass lays down every depth the frame has, with the stencil untouched.
    np.testing.assert_array_equal(ambient.depth, frame.depth)
    assert not ambient.stencil.any()
    # The volumes count into the stencil and write neither colour nor depth.
    np.testing.assert_array_equal(volumes.stencil, frame.stencil)
    np.testing.assert_array_equal(volumes.color, ambient.color)
    np.testing.assert_array_equal(volumes.depth, ambient.depth)
    assert volumes.stencil.any()
    # The lit pass adds light only where the count is 0.
    changed = np.any(lit.color != volumes.color, axis=-1)
    assert changed.any() and not changed[volumes.stencil != 0].any()
    # The last pass's buffers are the frame's.
    for name in ("color", "depth", "stencil"):
        np.testing.assert_array_equal(getattr(last, name), getattr(frame, name))


def test_the_shadow_map_faces_leave_the_frame_alone_and_fill_the_map(lab):
    frame, steps = steps_of(lab, RenderOptions("shadowmap"))
    faces = [s for s in steps if s.state.target == "shadow map"]
    assert len(faces) == 6 and all(s.shadow_map is not None for s in faces)
    assert all(s.shadow_map is None for s in steps if s.state.target == "frame")
    background = np.round(np.array(BACKGROUND[:3]) * 255)
    for step in faces:
        assert np.all(step.color == background) and np.all(step.depth == 1.0)
    seen = [np.count_nonzero(s.shadow_map < 1e4) for s in faces]
    assert seen == sorted(seen) and seen[0] < seen[-1]  # each face adds its casters to the map
    np.testing.assert_array_equal(steps[-1].color, frame.color)


def test_render_passes_writes_every_pass_and_the_last_is_the_frame(tmp_path, gl_context):
    folder, dump, out = tmp_path / "passes", tmp_path / "frame.npz", tmp_path / "frame.png"
    assert main(["render", "--size", "96x64", "--precision", "8", "--time", "2.5", "--no-info",
                 "--out", str(out), "--dump", str(dump), "--passes", str(folder)]) == 0
    manifest = json.loads((folder / "passes.json").read_text())
    assert [p["name"] for p in manifest["passes"]] == ["ambient", "volumes (zfail)", "lit", "light"]
    for entry in manifest["passes"]:
        assert len(entry["images"]) == 3 and all((folder / name).is_file() for name in entry["images"])
    color, depth, stencil = (read_png(folder / name) for name in manifest["passes"][-1]["images"])
    fields = load_dump(dump)
    np.testing.assert_array_equal(color, read_png(out))
    np.testing.assert_array_equal(color, fields["color"])
    np.testing.assert_array_equal(depth, depth_image(fields["depth"]))
    np.testing.assert_array_equal(stencil, stencil_image(fields["stencil"]))
    assert fields["stencil"].any()


def test_with_the_eye_inside_a_volume_the_split_shows_where_zpass_goes_wrong(lab, tmp_path, capsys, gl_context):
    scene, renderer = lab
    state = scene.at(2.5)
    comparison = split(renderer, state, preset_camera("inside", scene, state), RenderOptions(), ("zpass", "zfail"))
    assert (comparison.left.technique, comparison.right.technique) == ("zpass", "zfail")
    np.testing.assert_array_equal(comparison.disagree, (comparison.left.shadow != comparison.right.shadow)
                                  & (comparison.left.depth < 1))
    assert comparison.disagreement > 0.3
    out = tmp_path / "split.png"
    assert main(["render", "--split", "zpass,zfail", "--preset", "inside", "--time", "2.5", "--size", "96x64",
                 "--precision", "8", "--out", str(out)]) == 0
    image = read_png(out)
    assert image.shape[1] == 2 * 96 + 2 and image.shape[0] > 64  # the labels' strip below
    assert "zpass and zfail disagree on" in capsys.readouterr().out


@pytest.mark.parametrize("arguments, message", [
    (["--split", "zpass"], "expected two different techniques like zpass,zfail"),
    (["--split", "zfail,zfail"], "expected two different techniques"),
    (["--split", "zpass,zfial"], "unknown technique 'zfial'"),
    (["--split", "zpass,zfail", "--compare"], "--split draws two frames"),
    (["--passes", "DIR", "--compare"], "--passes steps through one frame"),
    (["--passes", "missing/DIR"], "folder"),
])
def test_bad_instrument_input_is_one_clear_line(tmp_path, capsys, gl_context, arguments, message):
    arguments = [str(tmp_path / a) if "DIR" in a else a for a in arguments]
    try:
        status = main(["render", "--out", str(tmp_path / "f.png"), "--size", "16x16", *arguments])
    except SystemExit as exit:
        status = exit.code
    assert status == 2
    error = capsys.readouterr().err.strip()
    assert message in error and len(error.splitlines()) == 1
    assert not (tmp_path / "f.png").exists()
