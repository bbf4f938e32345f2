"""The test that matters: the stencil's shadow against rays cast to the light on the CPU."""
import numpy as np
import pytest
from render_helpers import agreement, camera_of, render

from visilab.app.cli import main
from visilab.renderer.camera import Camera
from visilab.renderer.dump import load_dump
from visilab.renderer.raycast import shadowed

TIMES = (0.0, 2.5, 7.0)
# Low: near the floor, in some shadow at some times. High: above the tori, never in shadow.
LOW = Camera(eye=(-7.0, 1.2, 3.0), target=(0.0, 2.5, 0.0))
HIGH = Camera(eye=(-6.0, 7.5, -5.0), target=(0.0, 2.0, 0.0))


def eye_of(lab, t, camera):
    scene = lab[0]
    return camera_of(scene, scene.at(t), camera).eye


def eye_in_shadow(frame, camera_eye) -> bool:
    return bool(shadowed(np.array([camera_eye]), frame.light, frame.occluders)[0])


@pytest.mark.parametrize("t", TIMES)
@pytest.mark.parametrize("camera", ["overview", "inside", LOW, HIGH], ids=["overview", "inside", "low", "high"])
@pytest.mark.parametrize("technique", ["zfail", "auto"])
def test_zfail_and_auto_agree_with_ray_casting_everywhere(lab, t, camera, technique):
    assert agreement(render(lab, t, camera, technique)) >= 0.995


@pytest.mark.parametrize("t", TIMES)
@pytest.mark.parametrize("camera", ["overview", HIGH], ids=["overview", "high"])
def test_zpass_agrees_with_ray_casting_with_the_eye_outside_every_volume(lab, t, camera):
    frame = render(lab, t, camera, "zpass")
    assert not eye_in_shadow(frame, eye_of(lab, t, camera))
    assert agreement(frame) >= 0.995


@pytest.mark.parametrize("t", TIMES)
def test_with_the_eye_inside_a_volume_zpass_goes_wrong_and_zfail_stays_right(lab, t):
    assert eye_in_shadow(render(lab, t, "inside", "zfail"), eye_of(lab, t, "inside"))
    assert agreement(render(lab, t, "inside", "zpass")) < 0.5
    assert agreement(render(lab, t, "inside", "zfail")) >= 0.995


def test_zfail_without_caps_goes_wrong(lab):
    """The lesson of capping: z-fail counts from infinity, so an open far end miscounts."""
    assert agreement(render(lab, 0.0, "overview", "zfail", caps=False)) < 0.99


def test_auto_chooses_zfail_only_for_occluders_that_can_shadow_the_near_plane(lab):
    inside = render(lab, 0.0, "inside", "auto")
    assert inside.stats.methods["green"] == "zfail"  # the eye is in the green torus' shadow
    overview = render(lab, 0.0, "overview", "auto")
    assert "zpass" in overview.stats.methods.values()


@pytest.mark.parametrize("technique, preset", [("zfail", "inside"), ("auto", "overview")])
def test_a_dumped_frame_checks_out_against_ray_casting(tmp_path, gl_context, technique, preset):
    dump = tmp_path / "frame.npz"
    status = main(["render", "--technique", technique, "--preset", preset, "--time", "2.5", "--size", "160x120",
                   "--precision", "16", "--out", str(tmp_path / "frame.png"), "--dump", str(dump)])
    assert status == 0
    fields = load_dump(dump)
    assert fields["technique"] == technique
    if technique == "zfail":
        assert fields["caps"] is True
    assert agreement(fields) >= 0.995
