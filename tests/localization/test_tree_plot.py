"""The Chow-Liu tree picture: its edges' mutual information, the word patches, the command."""
from __future__ import annotations

import numpy as np
import pytest
from helpers import write_traversal

from visilab.app.cli import main
from visilab.files import read_png
from visilab.localization import FabMapLocalizer, load_traversal
from visilab.localization.tree_plot import strongest_edges, word_patches


@pytest.fixture(scope="module")
def trained(tmp_path_factory):
    map_dir = write_traversal(tmp_path_factory.mktemp("tree") / "map", list(range(10)))
    return FabMapLocalizer(method="fabmap", n_words=40).fit(load_traversal(map_dir)), map_dir


def lidstone_mi(a: np.ndarray, b: np.ndarray, alpha: float) -> float:
    """Mutual information of two binary columns from their 2x2 table, one cell at a time."""
    n = len(a)
    joint = {(i, j): (np.sum((a == i) & (b == j)) + alpha) / (n + 4 * alpha) for i in (0, 1) for j in (0, 1)}
    pa = {i: joint[i, 0] + joint[i, 1] for i in (0, 1)}
    pb = {j: joint[0, j] + joint[1, j] for j in (0, 1)}
    return sum(p * np.log(p / (pa[i] * pb[j])) for (i, j), p in joint.items())


def test_strongest_edges_are_tree_edges_with_their_mutual_information_strongest_first(trained):
    localizer, _ = trained
    edges = strongest_edges(localizer, 8)
    assert len(edges) == 8 and all(frozenset((e.word, e.parent)) in localizer.tree_.edges() for e in edges)
    z = localizer.places_
    for edge in edges:
        assert edge.mutual_information == pytest.approx(lidstone_mi(z[:, edge.word], z[:, edge.parent], localizer.alpha),
                                                        rel=1e-5)
    everything = strongest_edges(localizer, localizer.tree_.n_words)
    assert len(everything) == localizer.tree_.n_words - 1
    values = [e.mutual_information for e in everything]
    assert values == sorted(values, reverse=True) and values[:8] == [e.mutual_information for e in edges]


def test_each_word_patch_comes_from_a_map_image_that_shows_the_word(trained):
    localizer, map_dir = trained
    words = {w for e in strongest_edges(localizer, 6) for w in (e.word, e.parent)}
    patches = word_patches(localizer, map_dir, words, side=32)
    assert set(patches) == words  # every word of the tree came from some map image
    for word, (patch, name) in patches.items():
        assert patch.shape == (32, 32, 3) and patch.std() > 0
        assert localizer.places_[localizer.place_names_.index(name), word]


def test_tree_command_draws_the_picture_and_needs_the_map_images(trained, tmp_path, capsys):
    _, map_dir = trained
    model = tmp_path / "model.npz"
    assert main(["train", str(map_dir), "--out", str(model), "--method", "fabmap", "--words", "40", "--no-progress"]) == 0
    out = tmp_path / "tree.png"
    assert main(["tree", str(model), "--map-dir", str(map_dir), "--out", str(out), "--edges", "6"]) == 0
    assert "the 6 strongest of 39 edges" in capsys.readouterr().out
    image = read_png(out)
    assert image.shape[1] > image.shape[0] and image.std() > 10
    assert main(["tree", str(model), "--out", str(out)]) == 2
    assert capsys.readouterr().err.strip() == ("visilab tree: error: --map-dir is needed with MODEL: the folder of "
                                               "the map images it was trained on")
