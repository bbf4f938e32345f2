"""Any mesh: the OBJ reader, the lab's own meshes, and their shadows against the ray cast."""
import numpy as np
import pytest
from render_helpers import agreement as shadow_agreement
from render_helpers import camera_of

from visilab import assets
from visilab.app.cli import main
from visilab.renderer.camera import Camera, preset_camera
from visilab.renderer.connectivity import build_connectivity, close_two_sided, half_edges
from visilab.renderer.mesh import open_box
from visilab.renderer.obj import _parse_lines, _parse_simple, load_obj, parse_obj, write_obj
from visilab.renderer.raycast import shadowed
from visilab.renderer.scene import Scene
from visilab.renderer.shadow_renderer import RenderOptions

MESHES = {name: assets.path(f"meshes/{name}.obj") for name in ("house", "knot", "open_box")}
LOW = Camera(eye=(-7.0, 1.2, 3.0), target=(0.0, 2.5, 0.0))


# -- the reader ------------------------------------------------------------------------
def test_polygons_become_fans_and_index_forms_are_read():
    mesh = parse_obj("""# a unit square and a triangle on top, every index form
v 0 0 0
v 1 0 0
v 1 1 0
v 0 1 0
vt 0 0
vn 0 0 1
f 1/1/1 2/1/1 3//1 4
f -4 -3 -2
""")
    corners = {tuple(map(tuple, np.round(mesh.positions[t]).astype(int).tolist())) for t in mesh.triangles}
    square_fan = {((0, 0, 0), (1, 0, 0), (1, 1, 0)), ((0, 0, 0), (1, 1, 0), (0, 1, 0))}
    assert mesh.triangle_count == 3 and corners == square_fan  # the negative-index face repeats the first
    np.testing.assert_allclose(mesh.normals, [[0, 0, 1]] * 4)


@pytest.mark.parametrize("name", sorted(MESHES))
def test_the_fast_reader_reads_what_the_line_reader_reads(name):
    text = MESHES[name].read_text()
    fast = _parse_simple(text)
    assert fast is not None  # the shipped meshes are plain files: read at numpy's speed
    slow = _parse_lines(text, name)
    np.testing.assert_array_equal(fast[0], slow[0])
    np.testing.assert_array_equal(fast[1], slow[1])
    with_forms = "\n".join(f"f {a}/{a}/{a} {b}//{b} {c}/{c}" for a, b, c in slow[1] + 1)
    vertices = "\n".join(line for line in text.splitlines() if line.startswith("v "))
    np.testing.assert_array_equal(_parse_simple(f"vt 0 0\n{vertices}\n{with_forms}\n")[1], slow[1])


@pytest.mark.parametrize("text", ["v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3 4\nf -1 -2 -3\n",
                                  "v 0 0 0\r\nv 1 0 0\r\n\r\nv 0 1 0\r\nvn 0 0 1\r\nf 1//1 2//1 3//1\r\n",
                                  "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nv 1 1 0\nf 2 4 -2\nf 4/1 3/1 1/1 2/1",
                                  "  # an indented comment\no part\nv 0 0 0\nv 1 0 0\nv 0 1 0\ns off\nf 1 2 3\n",
                                  "mtllib a.mtl\r\no Cube\r\nv 0 0 0\r\nv 1 0 0\r\nv 1 1 0\r\nv 0 1 0\r\nvt 0 0\r\n"
                                  "vn 0 0 1\r\nusemtl a\r\ns 1\r\nf 1/1/1 2/1/1 3/1/1 4/1/1\r\nf 4/1/1 3/1/1 -3/1/1\r\n"])
def test_the_fast_reader_reads_polygons_negative_indices_and_crlf_as_the_line_reader(text):
    fast = _parse_simple(text)
    assert fast is not None
    slow = _parse_lines(text, "x")
    np.testing.assert_array_equal(fast[0], slow[0])
    np.testing.assert_array_equal(fast[1], slow[1])


@pytest.mark.parametrize("text", ["v 0 0 0\nv 1 0 0\nf 1 2 3\nv 0 1 0\n",  # a face looking ahead
                                  "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 -4\n",  # a negative index before the first
                                  "v 0 0 0 # a comment\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
                                  "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2\n", "v 0 0\nf 1 1 1\n",
                                  "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3.5\n", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 0\n",
                                  "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 a/1\n", " v 0 0 0\n",
                                  "v 0 0 nan\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "v 0 0 x\n", "bogus 1\n",
                                  "v 0 0 0\rv 1 0 0\rv 0 1 0\rf 1 2 3\r", "v 0 0 0\nv 1 0\x0b0\nv 0 1 0\nf 1 2 3\n"])
def test_anything_else_goes_to_the_line_reader(text):
    assert _parse_simple(text) is None


def test_whatever_the_fast_reader_takes_the_line_reader_reads_alike():
    """Small files with random insertions (seeded): where the fast reader gives an answer, the
    line reader gives the same one, and does not refuse the file (line breaks, slashes, signs...)."""
    base = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvt 0 0\nvn 0 0 1\nf 1/1/1 2/1/1 3/1/1\nf 2 4 3\nf -1 -2 -3 -4\n# café\n"
    pieces = ["v", "f", "vt", "#", " ", "\t", "\r", "\n", "\r\n", "/", "//", "-", "+", "1", "0", "1e400", "nan", "-1", "3.5",
              "x", "o", "s", "1/2/3", "f 1 2 3 4", "v 1 2 3", "v 1 2 3 4", "\n  #c\n", "\x0b", "\x0c", "\u2028", "\x85", "é"]
    rng, read_fast = np.random.default_rng(0), 0
    for _ in range(400):
        text = base
        for _ in range(rng.integers(1, 5)):
            at = int(rng.integers(0, len(text) + 1))
            text = text[:at] + pieces[rng.integers(len(pieces))] + text[at:]
        fast = _parse_simple(text)
        if fast is not None:
            read_fast += 1
            slow = _parse_lines(text, "x")  # raises if the line reader refuses what the fast one took
            assert np.array_equal(fast[0], slow[0]) and np.array_equal(fast[1], slow[1]), repr(text)
    assert read_fast > 20


def test_duplicate_positions_are_welded_and_collapsed_faces_dropped():
    mesh = parse_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nf 4 6 5\nf 1 2 4\n")
    assert len(mesh.positions) == 4 and mesh.triangle_count == 2
    connectivity = build_connectivity(mesh.triangles)
    assert connectivity.open_edges == 4  # the two triangles share their diagonal


@pytest.mark.parametrize("text, message", [
    ("v 1 2\nf 1 1 1\n", "bad.obj:1: a vertex needs 3 coordinates"),
    ("v 1 2 x\n", "bad.obj:1: vertex coordinates must be numbers"),
    ("v 0 0 0\nv 1 0 0\nf 1 2\n", "bad.obj:3: a face needs at least 3 vertices"),
    ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n", "bad.obj:4: face vertex 4 does not exist"),
    ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 0\n", "bad.obj:4: face vertex 0 does not exist"),
    ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 a/1\n", "bad.obj:4: face vertex 'a/1' is not an index"),
    ("v 0 0 0\nwat 1\n", "bad.obj:2: unknown OBJ statement 'wat'"),
    ("v 0 0 0\n", "bad.obj: no faces"),
    ("v 0 0 0\nv 0 0 0\nv 1 0 0\nf 1 2 3\n", "bad.obj: every face is degenerate"),
])
def test_bad_input_names_the_file_and_line(tmp_path, text, message):
    path = tmp_path / "bad.obj"
    path.write_text(text)
    with pytest.raises(ValueError, match=message.replace(".", r"\.").replace("(", r"\(")):
        load_obj(path)


def test_missing_and_binary_files_are_clear_errors(tmp_path):
    with pytest.raises(ValueError, match="no such mesh file"):
        load_obj(tmp_path / "missing.obj")
    (tmp_path / "binary.obj").write_bytes(bytes(range(256)))
    with pytest.raises(ValueError, match="not a text OBJ file"):
        load_obj(tmp_path / "binary.obj")


def test_written_meshes_read_back(tmp_path):
    mesh = open_box()
    write_obj(tmp_path / "box.obj", mesh, "a comment")
    again = load_obj(tmp_path / "box.obj")
    assert again.triangle_count == mesh.triangle_count
    np.testing.assert_allclose(np.sort(again.positions, axis=0), np.sort(mesh.positions, axis=0), atol=1e-6)


@pytest.mark.parametrize("name, closed, open_edges", [("house", True, 0), ("knot", True, 0), ("open_box", False, 4)])
def test_shipped_meshes_have_the_health_they_claim(name, closed, open_edges):
    mesh = load_obj(MESHES[name])
    connectivity = build_connectivity(mesh.triangles)
    assert connectivity.closed == closed and connectivity.open_edges == open_edges
    assert connectivity.nonmanifold_edges == 0 and connectivity.misoriented_edges == 0
    p0, p1, p2 = (mesh.positions[mesh.triangles[:, k]] for k in range(3))
    assert np.einsum("ij,ij->", p0, np.cross(p1, p2)) > 0  # wound outwards


def test_two_sided_closing_pairs_every_half_edge_with_an_equal_edge():
    mesh = open_box()
    closed_mesh, connectivity = close_two_sided(mesh, build_connectivity(mesh.triangles))
    twin = connectivity.twin
    assert np.all(twin >= 0) and np.all(twin[twin] == np.arange(len(twin)))
    start, end = half_edges(closed_mesh.triangles)
    positions = closed_mesh.positions
    np.testing.assert_allclose(positions[start], positions[end[twin]])
    np.testing.assert_allclose(positions[end], positions[start[twin]])


# -- shadows of any mesh ---------------------------------------------------------------
def agreement(frame) -> float:
    return shadow_agreement(frame, min_judged=None)


def scene_of(name, single_sided=False):
    return Scene(16, load_obj(MESHES[name]), f"{name}.obj", single_sided=single_sided)


# Every camera and two times for the small meshes; the knot's 7,680 triangles make the
# ray cast slow, so it gets one frame from outside and one from inside its shadow.
MESH_FRAMES = [(name, t, camera) for name in ("house", "open_box") for t in (0.0, 7.0)
               for camera in ("overview", "inside", LOW)] + [("knot", 0.0, "overview"), ("knot", 7.0, "inside")]


@pytest.mark.parametrize("name, t, camera", MESH_FRAMES,
                         ids=[f"{n}-{t}-{c if isinstance(c, str) else 'low'}" for n, t, c in MESH_FRAMES])
def test_zfail_and_the_shadow_map_agree_with_ray_casting_on_every_mesh(renderer, name, t, camera):
    scene = scene_of(name)
    state = scene.at(t)
    view = camera_of(scene, state, camera)
    assert agreement(renderer.render(state, view, RenderOptions("zfail"))) >= 0.995
    assert agreement(renderer.render(state, view, RenderOptions("shadowmap"))) >= 0.99


@pytest.mark.parametrize("name", ["house", "knot"])
@pytest.mark.parametrize("t", (0.0, 7.0))
@pytest.mark.parametrize("camera", ["overview", "inside"])
def test_gpu_volumes_match_the_cpu_on_closed_meshes(renderer, name, t, camera):
    scene = scene_of(name)
    state = scene.at(t)
    view = camera_of(scene, state, camera)
    cpu = renderer.render(state, view, RenderOptions("zfail"))
    gpu = renderer.render(state, view, RenderOptions("zfail", volumes="gpu"))
    assert np.mean(cpu.stencil == gpu.stencil) >= 0.999
    assert cpu.stats.volume_triangles == gpu.stats.volume_triangles


def test_an_open_mesh_kept_single_sided_breaks_zfail(renderer):
    """The lesson: z-fail counts from infinity, so a volume left open by an open mesh miscounts."""
    closed, single = scene_of("open_box"), scene_of("open_box", single_sided=True)
    worst = min(agreement(renderer.render(s.at(t), preset_camera("overview", s, s.at(t)), RenderOptions("zfail")))
                for s in (single,) for t in (2.5, 7.0))
    assert worst < 0.97
    for t in (2.5, 7.0):
        state = closed.at(t)
        assert agreement(renderer.render(state, preset_camera("overview", closed, state), RenderOptions("zfail"))) >= 0.995


def test_auto_counts_a_two_sided_shell_with_zfail_where_zpass_would_miscount(renderer):
    """z-pass leaves out the near cap, hidden inside a solid caster; a shell of no thickness shows its back."""
    scene = scene_of("open_box")
    state = scene.at(0.0)
    camera = preset_camera("overview", scene, state)  # high above the light: outside every volume
    assert not shadowed(np.array([camera.eye]), state.light, state.occluder_triangles())[0]
    assert agreement(renderer.render(state, camera, RenderOptions("zpass"))) < 0.995
    frame = renderer.render(state, camera, RenderOptions("auto"))
    assert set(frame.stats.methods.values()) == {"zfail"} and agreement(frame) >= 0.995


def test_mesh_health_is_in_the_info_text(renderer):
    from visilab.renderer.annotate import info_lines

    for name, expected in (("house", "0 open edges, 0 non-manifold edges (closed)"),
                           ("open_box", "4 open edges, 0 non-manifold edges (made two-sided for its shadows)")):
        scene = scene_of(name)
        state = scene.at(0.0)
        frame = renderer.render(state, preset_camera("overview", scene, state), RenderOptions("zfail"))
        assert info_lines(frame)[-1] == f"mesh: {name}.obj, {load_obj(MESHES[name]).triangle_count} triangles, {expected}"


@pytest.mark.parametrize("content, message", [(None, "no such mesh file"), ("v 1 2 3\nf 1 2\n", "broken.obj:2: a face needs")])
def test_render_with_a_bad_mesh_is_one_line_and_status_2(tmp_path, capsys, gl_context, content, message):
    path = tmp_path / "broken.obj"
    if content is not None:
        path.write_text(content)
    assert main(["render", "--mesh", str(path), "--size", "16x16", "--out", str(tmp_path / "f.png")]) == 2
    error = capsys.readouterr().err.strip()
    assert message in error and len(error.splitlines()) == 1
    assert not (tmp_path / "f.png").exists()


def test_render_with_a_mesh_writes_a_dump_of_its_triangles(tmp_path, gl_context):
    dump = tmp_path / "f.npz"
    assert main(["render", "--mesh", str(MESHES["house"]), "--size", "64x48", "--out", str(tmp_path / "f.png"),
                 "--dump", str(dump)]) == 0
    from visilab.renderer.dump import load_dump

    assert load_dump(dump)["occluders"].shape == (4 * 16, 3, 3)
