"""Traversal loading: natural order, poses.csv / matches.csv, errors naming file and row."""
from __future__ import annotations

import numpy as np
import pytest

from visilab.localization import load_traversal
from visilab.localization.dataset import natural_key


def touch_images(folder, names):
    folder.mkdir(parents=True, exist_ok=True)
    for n in names:
        (folder / n).write_bytes(b"")
    return folder


def test_natural_order_and_ignored_files(tmp_path):
    touch_images(tmp_path, ["10.jpg", "2.jpg", "1.PNG", "b.bmp", "a.jpeg", "notes.txt"])
    (tmp_path / "metadata.json").write_text("{}")
    (tmp_path / "sub").mkdir()
    t = load_traversal(tmp_path)
    assert t.names == ["1.PNG", "2.jpg", "10.jpg", "a.jpeg", "b.bmp"]
    assert t.positions is None and t.matches is None and not t.has_truth
    assert sorted(["img10", "img9", "img100"], key=natural_key) == ["img9", "img10", "img100"]


def test_poses_with_optional_columns(tmp_path):
    touch_images(tmp_path, ["1.png", "2.png"])
    (tmp_path / "poses.csv").write_text("image,x,y,z,heading\n2.png,1,2,3,90\n1.png,0.5,0,0,-10\n")
    t = load_traversal(tmp_path)
    np.testing.assert_array_equal(t.positions, [[0.5, 0, 0], [1, 2, 3]])
    np.testing.assert_array_equal(t.headings, [-10, 90])
    (tmp_path / "poses.csv").write_text("image,x,y\n1.png,0,0\n2.png,1,1\n")
    t = load_traversal(tmp_path)
    assert t.positions[:, 2].tolist() == [0, 0] and t.headings is None


def test_matches_with_several_rows_and_not_in_map(tmp_path):
    touch_images(tmp_path, ["q1.png", "q2.png"])
    (tmp_path / "matches.csv").write_text("query_image,map_image\nq1.png,m1.png\nq1.png,m2.png\nq2.png,\n")
    t = load_traversal(tmp_path)
    assert t.matches == {"q1.png": frozenset({"m1.png", "m2.png"}), "q2.png": frozenset()}


@pytest.mark.parametrize("content, message", [
    ("image,x\n1.png,0\n", "header must be image,x,y"),
    ("image,x,y\n1.png,0,0\n1.png,1,1\n2.png,0,0\n", r"row 3: duplicate row for image '1.png'"),
    ("image,x,y\n1.png,0,nan\n2.png,0,0\n", r"row 2: y = 'nan' is not finite"),
    ("image,x,y\n1.png,0,abc\n2.png,0,0\n", r"row 2: y = 'abc' is not a number"),
    ("image,x,y\n1.png,0,0\n3.png,0,0\n", r"row 3: image '3.png' is not in"),
    ("image,x,y\n1.png,0,0\n", r"no pose for 1 image\(s\), first '2.png'"),
    ("image,x,y\n1.png,0,0,7\n2.png,0,0\n", r"row 2: expected 3 values"),
    ("", "empty file"),
])
def test_poses_errors_name_the_file_and_row(tmp_path, content, message):
    touch_images(tmp_path, ["1.png", "2.png"])
    (tmp_path / "poses.csv").write_text(content)
    with pytest.raises(ValueError, match=message) as info:
        load_traversal(tmp_path)
    assert "poses.csv" in str(info.value)


@pytest.mark.parametrize("content, message", [
    ("query_image,map_image\n1.png,a.png\n1.png,a.png\n2.png,b.png\n", "row 3: duplicate row"),
    ("query_image,map_image\n1.png,a.png\n", r"no row for 1 image\(s\), first '2.png'"),
    ("query,map\n1.png,a.png\n", "header must be query_image,map_image"),
])
def test_matches_errors(tmp_path, content, message):
    touch_images(tmp_path, ["1.png", "2.png"])
    (tmp_path / "matches.csv").write_text(content)
    with pytest.raises(ValueError, match=message):
        load_traversal(tmp_path)


def test_folder_errors(tmp_path):
    with pytest.raises(ValueError, match="no images"):
        load_traversal(tmp_path)
    with pytest.raises(OSError, match="not a folder"):
        load_traversal(tmp_path / "missing")
    touch_images(tmp_path, ["1.png"])
    (tmp_path / "poses.csv").write_text("image,x,y\n1.png,0,0\n")
    (tmp_path / "matches.csv").write_text("query_image,map_image\n1.png,\n")
    with pytest.raises(ValueError, match="both poses.csv and matches.csv"):
        load_traversal(tmp_path)


def test_a_dataset_folder_refuses_matches_naming_an_image_not_in_its_map(tmp_path):
    from visilab.localization.study import dataset_traversals

    touch_images(tmp_path / "map", ["1.png", "2.png"])
    touch_images(tmp_path / "query", ["q1.png", "q2.png"])
    (tmp_path / "query" / "matches.csv").write_text("query_image,map_image\nq1.png,1.png\nq2.png,2.PNG\n")
    with pytest.raises(ValueError, match=r"query/matches.csv: 1 row\(s\) name a map image that is not in .*map: q2.png -> 2.PNG"):
        dataset_traversals(tmp_path)
    (tmp_path / "query" / "matches.csv").write_text("query_image,map_image\nq1.png,1.png\nq2.png,2.png\n")
    map_traversal, queries = dataset_traversals(tmp_path)
    assert map_traversal.names == ["1.png", "2.png"] and queries.matches["q2.png"] == {"2.png"}
