"""The pixel probe against independent answers: the stencil the GPU leaves, and the CPU ray cast."""
import json

import numpy as np
import pytest

from visilab.app.cli import main
from visilab.renderer.camera import preset_camera
from visilab.renderer.dump import load_dump
from visilab.renderer.probe import VolumeProbe
from visilab.renderer.raycast import boundary_mask, shadowed
from visilab.renderer.scene import Scene
from visilab.renderer.shadow_renderer import RenderOptions, ShadowRenderer

SIZE = (96, 72)
PRECISION = 12
STRIDE = 3  # every third pixel of every third row: hundreds of pixels a frame
SETUPS = [("overview", 0.0), ("inside", 2.5)]


def dumped(tmp_path, technique, preset, t):
    dump = tmp_path / f"{technique}.npz"
    status = main(["render", "--technique", technique, "--preset", preset, "--time", str(t), "--size", "96x72",
                   "--precision", str(PRECISION), "--out", str(tmp_path / f"{technique}.png"), "--dump", str(dump)])
    assert status == 0
    return load_dump(dump)


def judged_pixels(*dumps):
    """Sampled pixels one pixel or more from any change of stencil or of geometry: there the
    rasteriser's coverage rules, not the counting, decide."""
    edge = np.zeros(dumps[0]["depth"].shape, bool)
    for fields in dumps:
        edge |= boundary_mask(fields["stencil"]) | boundary_mask(fields["depth"] < 1.0)
    rows, cols = np.mgrid[0:SIZE[1]:STRIDE, 0:SIZE[0]:STRIDE]
    keep = ~edge[rows, cols]
    return list(zip(cols[keep].tolist(), rows[keep].tolist()))


@pytest.mark.parametrize("preset, t", SETUPS)
def test_the_probes_counts_are_the_stencil_the_gpu_leaves_for_both_methods(tmp_path, gl_context, preset, t):
    zpass, zfail = dumped(tmp_path, "zpass", preset, t), dumped(tmp_path, "zfail", preset, t)
    scene = Scene(PRECISION)
    state = scene.at(t)
    probe = VolumeProbe(state, preset_camera(preset, scene, state), SIZE)
    pixels = judged_pixels(zpass, zfail)
    assert len(pixels) > 400
    answers = [probe.at(x, y) for x, y in pixels]
    assert [a.stencil["zpass"] for a in answers] == [int(zpass["stencil"][y, x]) for x, y in pixels]
    assert [a.stencil["zfail"] for a in answers] == [int(zfail["stencil"][y, x]) for x, y in pixels]
    # The check means something: many pixels have volumes on their rays and in shadow.
    assert sum(a.stencil["zfail"] != 0 for a in answers) > 40
    assert sum(len(a.crossings) > 0 for a in answers) > 200
    if preset == "inside":  # there z-pass is short by the volumes the eye is in
        assert sum(a.zpass != a.zfail for a in answers) > 100


def test_the_eye_inside_is_what_a_ray_cast_from_the_eye_says_and_explains_zpass(gl_context):
    scene = Scene(PRECISION)
    state = scene.at(2.5)
    camera = preset_camera("inside", scene, state)
    expected = tuple(o.name for o in state.occluders
                     if shadowed(np.array([camera.eye]), state.light, o.mesh.positions[o.mesh.triangles])[0])
    assert "green" in expected
    probe = VolumeProbe(state, camera, SIZE)
    for x, y in [(10, 10), (48, 36), (85, 60)]:
        answer = probe.at(x, y)
        assert answer.eye_inside == expected
        past = [c for c in answer.crossings if c.behind_eye]
        # The faces the eye is already past: one entered face of each volume it is in, and
        # z-pass is short by exactly those (nothing is clipped at the near plane here).
        assert {c.occluder for c in past if c.face == "front"} >= set(expected)
        assert not any(c.clipped for c in answer.crossings)
        assert answer.zfail - answer.zpass == len(expected)


@pytest.mark.parametrize("technique", ["zfail", "auto"])
def test_shadowed_is_the_frames_verdict_and_agrees_with_the_ray_cast(gl_context, technique):
    scene = Scene(PRECISION)
    state = scene.at(0.0)
    camera = preset_camera("overview", scene, state)
    renderer = ShadowRenderer(gl_context, SIZE)
    frame = renderer.render(state, camera, RenderOptions(technique))
    renderer.release()
    probe = VolumeProbe(state, camera, SIZE)
    edge = boundary_mask(frame.shadow) | boundary_mask(frame.depth < 1.0)
    pixels = [(x, y) for x, y in judged_pixels({"stencil": frame.stencil, "depth": frame.depth}) if not edge[y, x]]
    answers = [probe.at(x, y, technique=technique, methods=frame.stats.methods) for x, y in pixels]
    assert [a.shadowed for a in answers] == [bool(frame.shadow[y, x]) for x, y in pixels]
    agree = np.mean([a.shadowed == a.truth for a in answers])
    assert agree >= 0.99 and sum(a.truth for a in answers) > 20


def test_probe_command_prints_the_json_promised(capsys, gl_context):
    status = main(["probe", "--preset", "inside", "--time", "2.5", "--technique", "zpass", "--size", "96x72",
                   "--precision", str(PRECISION), "--x", "48", "--y", "36", "--json"])
    assert status == 0
    answer = json.loads(capsys.readouterr().out)
    assert {"x", "y", "shadowed", "truth", "stencil", "volumes"} <= set(answer)
    assert (answer["x"], answer["y"]) == (48, 36) and set(answer["stencil"]) == {"zpass", "zfail"}
    assert answer["volumes"] and all({"occluder", "face", "depth", "before_surface"} <= set(v) for v in answer["volumes"])
    depths = [v["depth"] for v in answer["volumes"] if v["depth"] is not None]
    assert depths == sorted(depths)


def test_probe_command_text_names_the_face_the_eye_is_past(capsys, gl_context):
    status = main(["probe", "--preset", "inside", "--time", "2.5", "--size", "96x72", "--precision", str(PRECISION),
                   "--x", "48", "--y", "36"])
    assert status == 0
    text = capsys.readouterr().out
    assert "behind the eye" in text and "the eye is inside the volume of" in text and "stencil: z-pass" in text


def test_a_pixel_off_the_frame_is_one_line(capsys):
    assert main(["probe", "--size", "96x72", "--x", "96", "--y", "0"]) == 2
    assert capsys.readouterr().err.strip() == "visilab probe: error: pixel (96, 0) is outside the 96x72 frame"
