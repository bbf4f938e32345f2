"""The geometry-shader volume builder against the numpy one."""
import numpy as np
import pytest

from visilab.renderer.camera import Camera, preset_camera
from visilab.renderer.connectivity import build_connectivity
from visilab.renderer.mesh import box, torus, welded_triangles
from visilab.renderer.shadow_renderer import RenderOptions
from visilab.renderer.shadow_volume import adjacency_indices

LOW = Camera(eye=(-7.0, 1.2, 3.0), target=(0.0, 2.5, 0.0))


def test_adjacency_names_the_far_vertex_of_each_neighbour():
    mesh = torus(1.0, 0.3, 6)
    connectivity = build_connectivity(mesh.triangles)
    adjacency = adjacency_indices(mesh.triangles, connectivity)
    assert adjacency.shape == (len(mesh.triangles), 6)
    np.testing.assert_array_equal(adjacency[:, 0::2], mesh.triangles)
    rotations = {tuple(np.roll(t, r)) for t in mesh.triangles for r in range(3)}
    for f, triangle in enumerate(mesh.triangles):
        for k in range(3):
            a, b, far = triangle[k], triangle[(k + 1) % 3], adjacency[f, 2 * k + 1]
            assert far not in (a, b)
            # the triangle (b, a, far) is in the mesh, up to rotation
            assert (b, a, far) in rotations


def test_an_open_edge_gets_the_triangle_itself_turned_over():
    positions, triangles = welded_triangles(box((0, 0, 0), (1, 1, 1)))
    open_box = triangles[2:]  # no lid: drop one face's two triangles
    adjacency = adjacency_indices(open_box, build_connectivity(open_box))
    twin = build_connectivity(open_box).twin.reshape(-1, 3)
    open_f, open_k = np.nonzero(twin < 0)
    assert len(open_f) == 4
    for f, k in zip(open_f, open_k):
        assert adjacency[f, 2 * k + 1] == open_box[f, (k + 2) % 3]


# Not bit-exact: the CPU builds the volume vertices in float64 and rounds them once,
# the geometry shader computes them in float32, so a rasterised edge can move by a
# pixel where it passes within rounding of a pixel centre (measured: <= 10 of 19,200
# pixels). The triangle counts, which come from the facing tests, are equal exactly.
@pytest.mark.parametrize("t", (0.0, 2.5, 7.0))
@pytest.mark.parametrize("camera", ["overview", "inside", LOW], ids=["overview", "inside", "low"])
@pytest.mark.parametrize("technique", ["zfail", "zpass", "auto"])
def test_gpu_volumes_give_the_cpu_stencil(lab, t, camera, technique):
    scene, renderer = lab
    state = scene.at(t)
    camera = preset_camera(camera, scene, state) if isinstance(camera, str) else camera
    cpu = renderer.render(state, camera, RenderOptions(technique, volumes="cpu"))
    gpu = renderer.render(state, camera, RenderOptions(technique, volumes="gpu"))
    assert np.mean(cpu.stencil == gpu.stencil) >= 0.999
    assert np.mean(cpu.shadow == gpu.shadow) >= 0.999
    assert gpu.stats.volume_triangles == cpu.stats.volume_triangles
    assert gpu.stats.silhouette_edges == cpu.stats.silhouette_edges
    assert gpu.caps == cpu.caps and not gpu.volumes


def test_gpu_volumes_do_no_cpu_volume_work(lab):
    scene, renderer = lab
    state = scene.at(1.0)
    frame = renderer.render(state, preset_camera("overview", scene, state),
                            RenderOptions("zfail", volumes="gpu", overlays=frozenset({"volumes"})))
    assert frame.volumes == [] and frame.stats.build_ms < 5
