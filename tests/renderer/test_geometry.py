"""Mesh, connectivity and shadow-volume geometry, without GL."""
import numpy as np
import pytest

from visilab.renderer.connectivity import build_connectivity, build_connectivity_pairwise
from visilab.renderer.mesh import box, torus, welded_triangles
from visilab.renderer.shadow_volume import build_shadow_volume, face_planes, facing_light

LIGHTS = [np.array([3.0, 0.5, 0.2]), np.array([0.1, 4.0, -0.3]), np.array([-2.0, -1.0, 2.5])]


@pytest.mark.parametrize("precision", [3, 8, 24])
def test_torus_is_closed_and_has_the_promised_triangle_count(precision):
    mesh = torus(1.0, 0.3, precision)
    connectivity = build_connectivity(mesh.triangles)
    assert mesh.triangle_count == 2 * precision**2
    assert (connectivity.open_edges, connectivity.nonmanifold_edges, connectivity.misoriented_edges) == (0, 0, 0)
    assert np.all(connectivity.twin >= 0)


def test_torus_triangles_face_outwards():
    mesh = torus(0.7, 0.35, 12)
    planes = face_planes(mesh.positions, mesh.triangles)
    vertex_normals = mesh.normals[mesh.triangles].mean(axis=1)
    assert np.all(np.einsum("ij,ij->i", planes[:, :3], vertex_normals) > 0)


def test_twins_are_opposite_half_edges_of_another_triangle():
    triangles = torus(1.0, 0.3, 10).triangles
    twin = build_connectivity(triangles).twin
    start, end = triangles.reshape(-1), np.roll(triangles, -1, axis=1).reshape(-1)
    assert np.array_equal(twin[twin], np.arange(len(twin)))
    assert np.array_equal(start[twin], end) and np.array_equal(end[twin], start)
    assert np.all(twin // 3 != np.arange(len(twin)) // 3)


def test_hashing_agrees_with_the_thesis_pairwise_method():
    triangles = torus(1.0, 0.3, 9).triangles
    assert np.array_equal(build_connectivity(triangles).twin, build_connectivity_pairwise(triangles))


def test_open_and_nonmanifold_edges_are_reported():
    _, closed_box = welded_triangles(box([0, 0, 0], [1, 1, 1]))
    assert build_connectivity(closed_box).closed
    report = build_connectivity(closed_box[:-2])  # one face removed: 4 open edges
    assert (report.open_edges, report.nonmanifold_edges) == (4, 0)
    fan = np.array([[0, 1, 2], [1, 0, 3], [0, 1, 4]])  # edge 0-1 used three times
    report = build_connectivity(fan)
    assert report.nonmanifold_edges == 1 and report.open_edges == 6
    flipped = np.array([[0, 1, 2], [0, 1, 3]])  # same direction twice: inconsistent winding
    assert build_connectivity(flipped).misoriented_edges == 1
    assert not build_connectivity(flipped).closed


@pytest.mark.parametrize("light", LIGHTS)
def test_silhouette_forms_closed_loops(light):
    mesh = torus(1.0, 0.3, 16)
    volume = build_shadow_volume(mesh.positions, mesh.triangles, build_connectivity(mesh.triangles), light)
    degree = np.bincount(volume.silhouette.reshape(-1), minlength=len(mesh.positions))
    assert len(volume.silhouette) > 0
    assert np.all(degree % 2 == 0)


@pytest.mark.parametrize("light", LIGHTS)
def test_capped_volume_is_closed_and_consistently_wound(light):
    mesh = torus(0.7, 0.35, 16)
    volume = build_shadow_volume(mesh.positions, mesh.triangles, build_connectivity(mesh.triangles), light)
    assert build_connectivity(volume.triangles).closed
    lit = np.count_nonzero(facing_light(face_planes(mesh.positions, mesh.triangles), light))
    assert volume.near_cap_triangles == lit
    assert volume.far_cap_triangles == mesh.triangle_count - lit
    assert volume.side_triangles == 2 * len(volume.silhouette)


def test_uncapped_volume_is_open_exactly_along_the_silhouette():
    mesh = torus(1.0, 0.3, 12)
    light = LIGHTS[0]
    volume = build_shadow_volume(mesh.positions, mesh.triangles, build_connectivity(mesh.triangles), light, caps=False)
    report = build_connectivity(volume.triangles)
    assert volume.near_cap_triangles == volume.far_cap_triangles == 0
    assert report.open_edges == 2 * len(volume.silhouette)  # near and far rims


def test_volume_vertices_lie_behind_the_mesh_and_at_infinity():
    mesh = torus(1.0, 0.3, 8)
    light = LIGHTS[1]
    volume = build_shadow_volume(mesh.positions, mesh.triangles, build_connectivity(mesh.triangles), light)
    count = len(mesh.positions)
    finite, infinite = volume.vertices[:count], volume.vertices[count:]
    assert np.all(finite[:, 3] == 1) and np.all(infinite[:, 3] == 0)
    farther = np.linalg.norm(finite[:, :3] - light, axis=1) - np.linalg.norm(mesh.positions - light, axis=1)
    assert np.allclose(farther, 0.002)
    directions = infinite[:, :3] / np.linalg.norm(infinite[:, :3], axis=1, keepdims=True)
    expected = mesh.positions - light
    assert np.allclose(directions, expected / np.linalg.norm(expected, axis=1, keepdims=True))
