"""Rendering and writing the synthetic dataset (needs the GL context; tiny frames keep it fast)."""
import json
import re

import cv2
import numpy as np
import pytest

from visilab.localization.synthetic import (
    GENERATOR_VERSION,
    SynthConfig,
    build_scene,
    config_from_metadata,
    read_metadata,
    read_poses,
    render_poses,
    write_dataset,
)
from visilab.localization.synthetic.motion import KINDS
from visilab.localization.synthetic.render import LibraryRenderer
from visilab.localization.synthetic.traversal import motion_of

TINY = SynthConfig(seed=3, frames=6, size=(80, 60))


def load_rgb(path):
    image = cv2.imread(str(path), cv2.IMREAD_COLOR)
    assert image is not None, path
    return image[:, :, ::-1]


@pytest.fixture(scope="module")
def dataset(tmp_path_factory, gl_context):
    return write_dataset(tmp_path_factory.mktemp("synth") / "lib", TINY)


def test_dataset_has_the_traversal_format(dataset, ctx):
    assert sorted(p.name for p in dataset.iterdir()) == ["map", "metadata.json", "query"]
    for name in ("map", "query"):
        folder = dataset / name
        images = sorted(p.name for p in folder.glob("*.png"))
        assert images == [f"{i:06d}.png" for i in range(TINY.frames)]
        header = (folder / "poses.csv").read_text().splitlines()[0]
        assert header == "image,x,y,z,heading"
        names, poses = read_poses(folder)
        assert names == images and poses.shape == (TINY.frames, 4)
        assert load_rgb(folder / images[0]).shape == (60, 80, 3)
        meta = read_metadata(folder)
        assert meta["traversal"] == name and meta["seed"] == 3 and meta["frames"] == 6
        assert meta["size"] == [80, 60] and meta["generator_version"] == GENERATOR_VERSION
        # What the robot did at each frame, as runs that cover the traversal once.
        kinds = motion_of(meta)
        assert list(kinds) == [KINDS[k] for k in build_scene(TINY, name).motion]
        assert [r["first"] for r in meta["motion"]][0] == 0 and meta["motion"][-1]["last"] == TINY.frames - 1
    query = read_metadata(dataset / "query")
    assert query["offsets"]["lateral_m"] == TINY.query.lateral_offset
    assert query["lighting"]["name"] == "evening" and read_metadata(dataset / "map")["lighting"]["name"] == "day"
    assert len(query["moved_objects"]) == TINY.query.moved_objects
    assert not list(dataset.parent.glob(".*")), "no temporary files or folders left behind"
    assert not [p for p in dataset.rglob(".*")]


def test_metadata_round_trips_to_the_config(dataset):
    for folder in (dataset, dataset / "map", dataset / "query"):
        meta = json.loads((folder / "metadata.json").read_text())
        assert config_from_metadata(meta) == TINY


def test_a_frame_re_rendered_from_its_recorded_pose_matches_the_stored_image(dataset, ctx):
    # Poses are rounded to what poses.csv keeps before rendering, so on the same
    # renderer (llvmpipe here) the re-render is exact; a different GPU driver may
    # differ by rasterisation rounding, hence the loose second bound.
    config = config_from_metadata(read_metadata(dataset))
    for name in ("map", "query"):
        names, poses = read_poses(dataset / name)
        picks = [0, len(names) - 1]
        again = render_poses(config, name, poses[picks])
        for k, image in zip(picks, again):
            stored = load_rgb(dataset / name / names[k])
            diff = np.abs(stored.astype(int) - image.astype(int))
            if "llvmpipe" in ctx.info["GL_RENDERER"]:
                assert diff.max() == 0
            assert diff.mean() < 1.0


def test_same_seed_same_images_other_seed_other_images(ctx):
    a = build_scene(TINY, "map")
    b = build_scene(TINY, "map")
    c = build_scene(SynthConfig(seed=4, frames=6, size=(80, 60)), "map")
    assert np.array_equal(a.vertices, b.vertices) and np.array_equal(a.layers, b.layers)
    pose = a.poses[2]
    with LibraryRenderer(a, (80, 60)) as ra, LibraryRenderer(b, (80, 60)) as rb, LibraryRenderer(c, (80, 60)) as rc:
        ia, ib, ic = ra.render(pose), rb.render(pose), rc.render(pose)
    assert np.array_equal(ia, ib)
    assert np.abs(ia.astype(int) - ic.astype(int)).mean() > 5


def test_consecutive_frames_are_alike_and_map_and_query_differ(ctx):
    config = SynthConfig(frames=400, size=(80, 60))
    scene_map, scene_query = build_scene(config, "map"), build_scene(config, "query")
    # The query frame nearest map frame 20, which the robot drives past (not a stop).
    moving = np.flatnonzero(np.hypot(*np.diff(scene_map.poses[:, :2], axis=0).T) > 0.02)
    i = int(moving[moving >= 20][0])
    nearest = int(np.hypot(*(scene_query.poses[:, :2] - scene_map.poses[i, :2]).T).argmin())
    with LibraryRenderer(scene_map, config.size) as rm, LibraryRenderer(scene_query, config.size) as rq:
        a, b = rm.render(scene_map.poses[i]), rm.render(scene_map.poses[i + 1])
        q = rq.render(scene_query.poses[nearest])
        far = rm.render(scene_map.poses[200])
    step = np.abs(a.astype(int) - b.astype(int)).mean()
    across = np.abs(a.astype(int) - q.astype(int)).mean()
    elsewhere = np.abs(a.astype(int) - far.astype(int)).mean()
    assert step < across < elsewhere * 1.5
    assert a.mean() != pytest.approx(q.mean(), abs=2)  # other lighting


def test_rendered_frame_is_a_library_not_a_blank(ctx):
    scene = build_scene(TINY, "map")
    with LibraryRenderer(scene, (160, 120)) as renderer:
        image = renderer.render(scene.poses[0])
    assert image.shape == (120, 160, 3) and image.dtype == np.uint8
    assert image.std() > 30  # books, not a flat colour
    assert len(np.unique(image.reshape(-1, 3), axis=0)) > 1000


def test_signs_and_end_caps_are_filtered_anisotropically_and_nothing_else(ctx, monkeypatch):
    """Their textures are squeezed into the common layer, so only anisotropic filtering keeps
    their text legible; the rest is drawn trilinearly (5x cheaper under llvmpipe)."""
    from visilab.localization.synthetic import DEFAULT_CONFIG, render
    from visilab.localization.synthetic.textures import texture_layers

    layers = {"sign-0": np.zeros((200, 500, 3), np.uint8), "exit": np.zeros((100, 250, 3), np.uint8),
              "bay-0": np.zeros((512, 256, 3), np.uint8), "floor": np.zeros((256, 256, 3), np.uint8)}
    _, index, stretched = texture_layers(layers)
    assert {name for name, i in index.items() if stretched[i]} == {"sign-0", "exit"}

    scene = build_scene(DEFAULT_CONFIG, "map")
    pose = scene.poses[10]  # the sign "AISLE 1" ahead, face on
    with LibraryRenderer(scene, DEFAULT_CONFIG.size) as renderer:
        sharp = renderer.render(pose).astype(int)
    monkeypatch.setattr(render, "ANISOTROPY", 1.0)
    with LibraryRenderer(scene, DEFAULT_CONFIG.size) as renderer:
        plain = renderer.render(pose).astype(int)
    changed = np.abs(sharp - plain).max(axis=2) > 0
    assert 0.002 < changed.mean() < 0.05  # the sign's pixels, not the shelves and floor
    ys, xs = np.nonzero(changed)
    box = (slice(ys.min(), ys.max() + 1), slice(xs.min(), xs.max() + 1))
    detail = [cv2.Laplacian(image[box].mean(axis=2), cv2.CV_64F).var() for image in (sharp, plain)]
    assert detail[0] > 1.5 * detail[1]  # its text stays sharp


def test_an_interrupted_write_leaves_no_dataset(tmp_path, ctx):
    def stop(done, total):
        if done == 4:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        write_dataset(tmp_path / "lib", TINY, stop)
    assert list(tmp_path.iterdir()) == []


def test_writing_over_a_non_empty_folder_is_refused(tmp_path):
    (tmp_path / "lib").mkdir()
    (tmp_path / "lib" / "keep.txt").write_text("mine")
    with pytest.raises(ValueError, match=re.escape("already exists and is not empty")):
        write_dataset(tmp_path / "lib", TINY)
    assert (tmp_path / "lib" / "keep.txt").read_text() == "mine"


def test_same_seed_writes_byte_identical_datasets(tmp_path, dataset, ctx):
    again = write_dataset(tmp_path / "again", TINY)
    for path in sorted(dataset.rglob("*")):
        if path.is_file():
            assert path.read_bytes() == (again / path.relative_to(dataset)).read_bytes(), path


def test_poses_csv_holds_exactly_the_poses_that_were_rendered(dataset):
    for name in ("map", "query"):
        _, stored = read_poses(dataset / name)
        assert np.array_equal(stored, build_scene(TINY, name).poses)


def test_rendering_leaves_the_shared_context_as_it_found_it(ctx):
    # The rendering lab and the GUI draw on the same context between our frames.
    # A fresh standalone context has no framebuffer object yet: the default one (0) then.
    previous, other = ctx.fbo or ctx.detect_framebuffer(), ctx.simple_framebuffer((8, 8))
    other.use()
    try:
        scene = build_scene(TINY, "map")
        with LibraryRenderer(scene, (32, 24)) as renderer:
            renderer.render(scene.poses[0])
            assert ctx.fbo is other and tuple(ctx.viewport) == (0, 0, 8, 8)
    finally:
        previous.use()  # before other goes: later renders must not return to a released framebuffer
        other.release()
