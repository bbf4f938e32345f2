"""The frame's passes as data: the stencil recipe of each technique, without GL."""
import re

import pytest

from visilab.renderer.options import Overlay, RenderOptions, Technique, VolumeBuilder
from visilab.renderer.passes import Cull, DepthFunc, Draws, Pass, StencilFunc, StencilOp, StencilOps, frame_passes, volume_pass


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
    volumes = [p for p in passes if p.draws == "volumes"]
    assert {p.method for p in volumes} == methods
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


@pytest.mark.parametrize("fields, message", [
    (dict(draws="scenes"), "pass 'p': unknown draws 'scenes': use scene, volumes, shadowmap_face"),
    (dict(depth_func="lesser"), "pass 'p': unknown depth_func 'lesser': use less, lequal, equal, always"),
    (dict(cull="both"), "pass 'p': unknown cull 'both'"),
    (dict(stencil_func="equals"), "pass 'p': unknown stencil_func 'equals'"),
    (dict(shading="lighted"), "pass 'p': unknown shading 'lighted'"),
    (dict(target="map"), "pass 'p': unknown target 'map'"),
    (dict(stencil_ref=256), "stencil_ref must be an integer in 0..255"),
    (dict(depth_write="no"), "depth_write must be True or False"),
    (dict(draws="volumes"), "a volumes pass, and only one, names its counting method"),
    (dict(draws="volumes", method="zfial"), "unknown counting method 'zfial'"),
    (dict(method="zfail"), "a volumes pass, and only one, names its counting method"),
    (dict(draws="shadowmap_face", target="shadow map"), "a shadowmap_face pass, and only one, names its face"),
    (dict(draws="shadowmap_face", target="shadow map", face=6), "face must be 0..5"),
    (dict(draws="shadowmap_face", face=0), "only they, draw into the shadow map"),
])
def test_a_mistyped_pass_field_fails_when_the_pass_is_made(fields, message):
    with pytest.raises(ValueError, match=re.escape(message)):
        Pass(**{"name": "p", "draws": "scene", "purpose": "a test", **fields})


def test_a_mistyped_stencil_op_fails_when_made():
    with pytest.raises(ValueError, match="unknown stencil op 'incr_warp'"):
        StencilOps(depth_fail="incr_warp")


def test_checked_names_are_the_ones_the_gl_module_knows():
    """Every name a pass may hold has its GL constant, so a checked pass always applies."""
    pytest.importorskip("OpenGL")
    from visilab.renderer import gl_stencil

    assert set(gl_stencil._FUNCS) == set(StencilFunc)
    assert set(gl_stencil._OPS) == set(StencilOp)
    assert set(gl_stencil._DEPTH_FUNCS) == set(DepthFunc)
    assert set(gl_stencil._CULL) | {"none"} == set(Cull)


def test_a_pass_made_from_strings_holds_the_checked_names():
    made = Pass("p", "volumes", "a test", method="zfail", cull="none", stencil_func="always")
    assert made.draws is Draws.VOLUMES and made.method is Technique.ZFAIL and made.cull is Cull.NONE
    assert made.label == "volumes, zfail"
    assert volume_pass("zfail", False).method is Technique.ZFAIL


@pytest.mark.parametrize("fields, message", [
    (dict(technique="zfial"), "unknown technique 'zfial': use zpass, zfail, auto, none, shadowmap"),
    (dict(overlays=frozenset({"stencil", "heat"})), "unknown overlay 'heat': use silhouettes, volumes, stencil, shadowmap"),
    (dict(volumes="gpus"), "unknown volume builder 'gpus': use cpu, gpu"),
])
def test_mistyped_render_options_fail_when_made(fields, message):
    with pytest.raises(ValueError, match=re.escape(message)):
        RenderOptions(**fields)


def test_render_options_hold_the_checked_names():
    options = RenderOptions("auto", overlays=frozenset({"stencil"}), volumes="gpu")
    assert options.technique is Technique.AUTO and options.volumes is VolumeBuilder.GPU
    assert options.overlays == {Overlay.STENCIL} and all(type(o) is Overlay for o in options.overlays)
