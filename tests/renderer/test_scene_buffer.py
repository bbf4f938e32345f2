"""The scene stays on the GPU: a frame sends matrices, and volumes are built in each caster's frame."""
import numpy as np
import pytest

from visilab import assets
from visilab.renderer.camera import preset_camera
from visilab.renderer.obj import load_obj
from visilab.renderer.options import RenderOptions
from visilab.renderer.scene import Scene
from visilab.renderer.shadow_volume import build_shadow_volume


@pytest.fixture
def uploads(renderer, monkeypatch):
    """The names the renderer's buffer pool writes, in order."""
    written = []
    upload = renderer.pool.upload

    def counting(name, *args, **kwargs):
        written.append(name)
        return upload(name, *args, **kwargs)

    monkeypatch.setattr(renderer.pool, "upload", counting)
    return written


@pytest.mark.parametrize("technique, volumes", [("none", "cpu"), ("zfail", "gpu"), ("shadowmap", "cpu")])
def test_later_frames_send_no_geometry(renderer, uploads, technique, volumes):
    scene = Scene(12)  # shapes of its own: the first frame uploads them
    options = RenderOptions(technique, volumes=volumes)
    frames = []
    for t in (0.0, 0.5, 1.0):
        state = scene.at(t)
        frames.append(renderer.render(state, preset_camera("overview", scene, state), options))
    assert uploads.count("scene") == 1
    assert not np.array_equal(frames[0].color, frames[2].color)  # the casters moved all the same


def test_another_mesh_is_uploaded_and_drawn(renderer, uploads):
    tori, knot = Scene(12), Scene(8, mesh=load_obj(assets.path("meshes/knot.obj")))
    for scene in (tori, knot, tori):
        state = scene.at(0.3)
        frame = renderer.render(state, preset_camera("overview", scene, state), RenderOptions("zfail", volumes="gpu"))
        assert frame.stats.triangles == state.triangle_count and frame.shadow.any()
    assert uploads.count("scene") == 3


@pytest.mark.parametrize("mesh", [None, "knot", "house"])
def test_a_volume_built_in_the_casters_frame_is_the_world_one(mesh):
    scene = Scene(12, mesh=mesh and load_obj(assets.path(f"meshes/{mesh}.obj")))
    state = scene.at(1.7, light=(0.5, 3.0, -0.4))
    for occluder in state.occluders:
        world = occluder.mesh
        expected = build_shadow_volume(world.positions, world.triangles, occluder.connectivity, state.light)
        volume = occluder.shadow_volume(state.light)
        np.testing.assert_array_equal(volume.triangles, expected.triangles)
        np.testing.assert_array_equal(volume.silhouette, expected.silhouette)
        np.testing.assert_allclose(volume.vertices, expected.vertices, atol=1e-9)
        np.testing.assert_allclose(occluder.bounds(), [world.positions.min(axis=0), world.positions.max(axis=0)])
