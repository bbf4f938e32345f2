"""Shadow mapping: the cube faces' geometry without GL, then the map's verdict against
rays cast to the light on the CPU, and the classic failures made visible."""
import numpy as np
import pytest
from render_helpers import agreement as shadow_agreement
from render_helpers import render, shadow_verdicts

from visilab import assets
from visilab.app.cli import main
from visilab.renderer import cube_faces, techniques
from visilab.renderer.camera import Camera, preset_camera
from visilab.renderer.dump import load_dump
from visilab.renderer.obj import load_obj
from visilab.renderer.passes import frame_passes
from visilab.renderer.raycast import unproject
from visilab.renderer.scene import ROOM_LOWER, ROOM_UPPER, Scene
from visilab.renderer.shadow_renderer import RenderOptions, ShadowRenderer
from visilab.renderer.techniques import map_front_faces_only

PRECISION = 16
LOW = Camera(eye=(-7.0, 1.2, 3.0), target=(0.0, 2.5, 0.0))
HIGH = Camera(eye=(-6.0, 7.5, -5.0), target=(0.0, 2.0, 0.0))


# -- the faces, without GL -------------------------------------------------------------
def test_every_direction_lands_inside_the_90_degree_part_of_its_face():
    light = np.array([0.3, 3.2, -0.4])
    rng = np.random.default_rng(1)
    directions = rng.normal(size=(2000, 3))
    faces = cube_faces.major_face(directions)
    size = 256
    border = cube_faces.border_texels(size)
    matrices = cube_faces.face_view_projections(light, size)
    points = light + 5 * directions / np.linalg.norm(directions, axis=1, keepdims=True)
    for face in range(6):
        chosen = points[faces == face]
        clip = np.column_stack([chosen, np.ones(len(chosen))]) @ matrices[face].T
        ndc = clip[:, :3] / clip[:, 3:]
        texel = (ndc[:, :2] * 0.5 + 0.5) * size
        assert np.all(clip[:, 3] > 0)
        assert texel.min() >= border - 1e-6 and texel.max() <= size - border + 1e-6


def test_the_lookup_axes_are_the_projection_the_faces_are_drawn_with():
    light, size = np.array([1.0, 2.0, 3.0]), 128
    matrices = cube_faces.face_view_projections(light, size)
    right, up = cube_faces.face_axes(light, size)
    rng = np.random.default_rng(2)
    points = light + rng.normal(size=(300, 3)) * 4
    d = points - light
    for face in range(6):
        mine = cube_faces.major_face(d) == face
        clip = np.column_stack([points[mine], np.ones(mine.sum())]) @ matrices[face].T
        major = np.abs(d[mine]).max(axis=1)
        st = np.column_stack([d[mine] @ right[face], d[mine] @ up[face]]) * (cube_faces.focal(size) / major)[:, None]
        np.testing.assert_allclose(st, clip[:, :2] / clip[:, 3:], atol=1e-9)
        window = (clip[:, 2] / clip[:, 3]) * 0.5 + 0.5
        np.testing.assert_allclose(cube_faces.linear_depth(window), major, rtol=1e-4)


def test_unfolded_cross_places_the_six_inner_faces():
    size = 64
    atlas = np.zeros((2 * size, 3 * size), np.float32)
    for face in range(6):
        x, y, w, h = cube_faces.tile_viewport(face, size)
        atlas[y:y + h, x:x + w] = face
    cross = cube_faces.unfold_cross(atlas, size)
    inner = size - 2 * cube_faces.border_texels(size)
    assert cross.shape == (3 * inner, 4 * inner)
    assert cross[inner // 2, inner + inner // 2] == cube_faces.FACES.index("+y")
    assert [cross[inner + inner // 2, c * inner + inner // 2] for c in range(4)] == [0, 4, 1, 5]
    assert np.isnan(cross[0, 0])


def test_a_sphere_is_drawn_into_every_face_it_reaches():
    """The per-face caster culling may draw too much, never too little: any point of a
    sphere that lands in a face's view makes that face draw the sphere."""
    light = np.array([0.3, 3.2, -0.4])
    matrices = cube_faces.face_view_projections(light, 128)
    planes = cube_faces.frustum_planes(matrices)
    rng = np.random.default_rng(4)
    centres = light + rng.uniform(-4, 4, size=(300, 3))
    radii = rng.uniform(0.1, 1.5, size=300)
    seen = cube_faces.faces_seeing_spheres(planes, centres, radii)
    inside = rng.normal(size=(300, 64, 3))
    inside *= (rng.uniform(0, 1, size=(300, 64, 1)) ** (1 / 3)) / np.linalg.norm(inside, axis=-1, keepdims=True)
    points = centres[:, None] + radii[:, None, None] * inside
    for face, m in enumerate(matrices):
        clip = np.concatenate([points, np.ones((300, 64, 1))], axis=-1) @ m.T
        in_view = np.all(np.abs(clip[..., :3]) <= clip[..., 3:], axis=-1).any(axis=1)
        assert np.all(seen[face][in_view])
    assert 0.2 < seen.mean() < 0.8  # and it does cull
    ahead = cube_faces.faces_seeing_spheres(planes, light[None] + [[0, 0, 3.0]], np.array([0.5]))[:, 0]
    assert ahead.tolist() == [False, False, False, False, True, False]  # +z only


def test_shadow_map_frame_is_six_depth_faces_then_the_lit_pass():
    assert "caster" in frame_passes("shadowmap", set())[0].purpose
    assert "surface" in frame_passes("shadowmap", set(), map_room=True)[0].purpose
    passes = frame_passes("shadowmap", set())
    faces = [p for p in passes if p.target == "shadow map"]
    assert [(p.draws, p.face) for p in faces] == [("shadowmap_face", k) for k in range(6)]
    assert all(p.depth_write and not p.color_write and p.cull == "none" and p.stencil_func is None for p in faces)
    assert [p.name for p in passes[6:]] == ["lit (shadow map)", "light"]
    assert all(p.stencil_func is None for p in passes)
    closed = frame_passes("shadowmap", set(), map_front_faces_only=True)
    assert all(p.cull == "back" for p in closed if p.target == "shadow map")


def test_bad_map_settings_are_refused():
    for kwargs, message in ((dict(shadowmap_size=8), "16..4096"), (dict(pcf=4), "PCF kernel"),
                            (dict(bias=float("nan")), "finite")):
        with pytest.raises(ValueError, match=message):
            RenderOptions("shadowmap", **kwargs)


# -- the map against the ray cast ------------------------------------------------------
def agreement(frame) -> float:
    """Off both the map's and the ray cast's shadow boundaries (see below)."""
    return shadow_agreement(frame, off_truth_edges=True, min_judged=0.7)


# The bar is 99% of the pixels off shadow boundaries (both the map's and the ray
# cast's), not the volumes' 99.5%: the default map (512 texels a face) resolves the
# shadow's outline to a texel, and the bias moves it a little (measured: >= 99.9% here).
@pytest.mark.parametrize("t", (0.0, 2.5, 7.0))
@pytest.mark.parametrize("camera", ["overview", "inside", LOW, HIGH], ids=["overview", "inside", "low", "high"])
def test_shadow_map_agrees_with_ray_casting(lab, t, camera):
    assert agreement(render(lab, t, camera, "shadowmap")) >= 0.99


def test_without_bias_the_map_shadows_lit_surfaces_acne(lab):
    """Shadow acne: each surface compares with its own depth in the map, and loses half the time.

    With the room in the map the floor and walls show it; by default only the casters
    are in the map, and the acne is on the tori alone."""
    def false_shadow(frame, where=None):
        shadow, truth, geometry = shadow_verdicts(frame)
        judged = geometry & ~truth & (True if where is None else where)
        return np.mean(shadow[judged])
    assert false_shadow(render(lab, 2.5, "overview", "shadowmap", bias=0.0, slope_bias=0.0, pcf=1, map_room=True)) > 0.05
    assert false_shadow(render(lab, 2.5, "overview", "shadowmap", map_room=True)) < 0.01
    unbiased = render(lab, 2.5, "overview", "shadowmap", bias=0.0, slope_bias=0.0, pcf=1)
    points = unproject(unbiased.depth, unbiased.view, unbiased.proj)
    room = np.any(np.abs(points - ROOM_LOWER) < 0.02, axis=-1) | np.any(np.abs(points - ROOM_UPPER) < 0.02, axis=-1)
    tori = (unbiased.depth < 1) & ~room
    assert false_shadow(unbiased, tori) > 0.05
    assert false_shadow(render(lab, 2.5, "overview", "shadowmap"), tori) < 0.02


def test_too_much_bias_detaches_the_shadows_peter_panning(lab):
    def missed_shadow(frame):
        shadow, truth, geometry = shadow_verdicts(frame)
        return np.mean(~shadow[geometry & truth])
    assert missed_shadow(render(lab, 2.5, LOW, "shadowmap")) < 0.03
    assert missed_shadow(render(lab, 2.5, LOW, "shadowmap", bias=0.6)) > 0.1


def test_a_coarse_map_agrees_less_than_a_fine_one(lab):
    coarse, fine = (render(lab, 2.5, "overview", "shadowmap", shadowmap_size=s, pcf=1) for s in (16, 1024))
    assert agreement(coarse) < agreement(fine)


def test_shadowmap_dump_keeps_the_contract(tmp_path, gl_context):
    dump = tmp_path / "frame.npz"
    status = main(["render", "--technique", "shadowmap", "--shadowmap-size", "512", "--bias", "0.02", "--pcf", "5",
                   "--time", "2.5", "--size", "160x120", "--precision", "16", "--overlay", "shadowmap",
                   "--out", str(tmp_path / "frame.png"), "--dump", str(dump)])
    assert status == 0
    fields = load_dump(dump)
    assert (fields["technique"], fields["caps"]) == ("shadowmap", False)
    assert not fields["stencil"].any()  # the map's verdict is in `shadow`, not in the stencil
    assert shadow_agreement(fields, min_judged=None) >= 0.99


@pytest.mark.parametrize("mesh", ["tori", "open_box"])
def test_culling_back_faces_leaves_the_map_as_it_was(ctx, renderers, monkeypatch, mesh):
    """From outside a closed caster (or a two-sided shell) the light meets a front face
    first: the map drawn without back faces is the map drawn with them."""
    scene = Scene(PRECISION) if mesh == "tori" else Scene(PRECISION, load_obj(assets.path(f"meshes/{mesh}.obj")))
    state = scene.at(2.5)
    assert map_front_faces_only(state)
    renderer, maps = renderers((64, 48)), []
    for front_only in (True, False):
        monkeypatch.setattr(techniques, "map_front_faces_only", lambda state, value=front_only: value)
        frame = renderer.render(state, preset_camera("overview", scene, state), RenderOptions("shadowmap"), read="none")
        assert {p.cull for p in frame.passes if p.draws == "shadowmap_face"} == {"back" if front_only else "none"}
        maps.append(renderer.shadow_map.read())
    culled, both = maps
    seen = both < cube_faces.NOTHING
    assert np.array_equal(culled < cube_faces.NOTHING, seen)
    assert np.abs(culled - both)[seen].max() < 1e-3  # metres; coincident shell sides differ in rounding


def test_open_casters_and_a_light_inside_one_keep_both_sides_in_the_map():
    single = Scene(PRECISION, load_obj(assets.path("meshes/open_box.obj")), single_sided=True)
    assert not map_front_faces_only(single.at(0.0))
    tori = Scene(PRECISION)
    inside = tori.at(0.0, light=tori.tube_centre_point(0, 0.0, 0.0))
    assert not map_front_faces_only(inside)


def test_changing_the_map_settings_between_frames_gives_each_setting_its_own_frame(ctx, renderers):
    """The GUI changes the size and kernel live: the map is reallocated and a program made
    per kernel, and each frame is the one a renderer new to that setting draws."""
    live = renderers((64, 48))
    scene = Scene(8)
    state = scene.at(0.5)
    camera = preset_camera("overview", scene, state)
    settings = ((64, 1), (256, 5), (64, 1), (128, 7), (256, 3))
    frames = [live.render(state, camera, RenderOptions("shadowmap", shadowmap_size=size, pcf=pcf)) for size, pcf in settings]
    live.render(state, camera, RenderOptions("zfail", volumes="gpu"))
    assert live.shadow_map.size == 256  # the volumes frame left the last map alone
    for (size, pcf), frame in zip(settings, frames):
        fresh = ShadowRenderer(ctx, (64, 48))
        try:
            expected = fresh.render(state, camera, RenderOptions("shadowmap", shadowmap_size=size, pcf=pcf))
        finally:
            fresh.release()
        assert np.array_equal(frame.shadow, expected.shadow) and np.array_equal(frame.color, expected.color)
    assert len({frame.light_share.tobytes() for frame in frames}) == 4  # each setting its own verdict; 1 and 3 alike
