"""The frame's passes as data: the stencil recipe of each technique, without GL."""
import pytest

from visilab.renderer.passes import StencilOps, frame_passes


def by_name(passes):
    return {p.name: p for p in passes}


def test_none_is_one_lit_pass_without_stencil():
    passes = frame_passes("none", set())
    assert [p.draws for p in passes] == ["scene", "light"]
    assert passes[0].stencil_func is None


@pytest.mark.parametrize("technique, methods", [("zpass", {"zpass"}), ("zfail", {"zfail"}), ("auto", {"zpass", "zfail"})])
def test_shadow_frame_is_ambient_then_volumes_then_lit(technique, methods):
    passes = frame_passes(technique, methods)
    names = [p.name for p in passes]
    assert names[0] == "ambient" and names[-2:] == ["lit", "light"]
    ambient, lit = passes[0], by_name(passes)["lit"]
    assert ambient.depth_write and ambient.color_write and ambient.shading == "ambient"
    assert (lit.stencil_func, lit.stencil_ref, lit.depth_func, lit.depth_write) == ("equal", 0, "equal", False)
    volumes = [p for p in passes if p.draws.startswith("volumes:")]
    assert {p.draws.split(":")[1] for p in volumes} == methods
    for volume in volumes:
        assert not volume.color_write and not volume.depth_write
        assert volume.cull == "none" and volume.stencil_func == "always"


def test_zpass_counts_faces_in_front_and_zfail_faces_behind():
    zpass = by_name(frame_passes("zpass", {"zpass"}))["volumes (zpass)"]
    assert zpass.front == StencilOps(depth_pass="incr_wrap") and zpass.back == StencilOps(depth_pass="decr_wrap")
    zfail = by_name(frame_passes("zfail", {"zfail"}))["volumes (zfail)"]
    assert zfail.back == StencilOps(depth_fail="incr_wrap") and zfail.front == StencilOps(depth_fail="decr_wrap")


def test_overlays_come_after_the_lit_pass_and_write_no_depth():
    passes = frame_passes("zfail", {"zfail"}, frozenset({"volumes", "silhouettes"}))
    names = [p.name for p in passes]
    assert names.index("volume overlay") > names.index("lit") and names.index("silhouettes") > names.index("lit")
    for p in passes[names.index("lit"):]:
        assert not p.depth_write


def test_unknown_technique_is_refused():
    with pytest.raises(ValueError, match="unknown technique 'shadow'"):
        frame_passes("shadow", set())
