"""The Chow-Liu tree as a picture: its strongest edges, each word shown by a patch of a
map image where it occurs, the mutual information on the edge."""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .chow_liu import mutual_information
from .explain import image_words
from .figures import new_figure, save_figure
from .pipeline import FabMapLocalizer

__all__ = ["TreeEdge", "strongest_edges", "word_patches", "tree_figure", "plot_tree"]


@dataclass(frozen=True)
class TreeEdge:
    word: int
    parent: int
    mutual_information: float  # nats, as the tree was learned with (the places' presences, smoothed)


def strongest_edges(localizer: FabMapLocalizer, count: int = 12) -> list[TreeEdge]:
    """The ``count`` edges of the model's tree of most mutual information, strongest first.

    The tree was learned on the places' word presences (``places_``) with the model's
    smoothing ``alpha``, so this is the weight each edge had in the spanning tree."""
    parents = localizer.tree_.parents_
    words = np.flatnonzero(parents >= 0)
    mi = mutual_information(localizer.places_, localizer.alpha)[words, parents[words]]
    order = np.argsort(-mi, kind="stable")[:count]
    return [TreeEdge(int(words[i]), int(parents[words[i]]), float(mi[i])) for i in order]


def word_patches(localizer: FabMapLocalizer, map_dir, words, side: int | None = None) -> dict[int, tuple[np.ndarray, str]]:
    """For each word, a square patch (BGR) around a keypoint of that word in a map image,
    and the image's name; words no readable image shows are left out.

    The images read are the places that saw the words (the first place for each), so
    only a few images are opened."""
    from .dataset import read_image

    wanted = {int(w) for w in words}
    by_place: dict[int, set[int]] = {}
    for word in wanted:
        seen = np.flatnonzero(localizer.places_[:, word])
        if len(seen):
            by_place.setdefault(int(seen[0]), set()).add(word)
    patches = {}
    for place, place_words in sorted(by_place.items()):
        name = localizer.place_names_[place]
        image = read_image(Path(map_dir) / name)
        points, image_word = image_words(localizer, image)
        half = (side or max(16, min(image.shape[:2]) // 5)) // 2
        padded = np.pad(image, ((half, half), (half, half), (0, 0)), mode="edge")
        for word in place_words:
            at = np.flatnonzero(image_word == word)
            if len(at):
                x, y = np.rint(points[at[0]]).astype(int)
                patches[word] = (padded[y:y + 2 * half, x:x + 2 * half], name)
    return patches


def tree_figure(edges: list[TreeEdge], patches: dict, title: str = "Chow-Liu tree: the strongest edges"):
    """Each edge as word patch -- MI -- parent patch, strongest first, three edges a row."""
    columns = 3
    rows = max(1, -(-len(edges) // columns))
    fig = new_figure(12, 2.1 * rows + 0.6)
    fig.suptitle(title, fontsize=11)
    grid = fig.add_gridspec(rows, 4 * columns, width_ratios=[1, 0.75, 1, 0.35] * columns,
                            left=0.02, right=0.99, top=1 - 0.6 / (2.1 * rows + 0.6), bottom=0.04, hspace=0.55)
    for k, edge in enumerate(edges):
        row, column = divmod(k, columns)
        for offset, word, role in ((0, edge.word, "word"), (2, edge.parent, "its parent")):
            ax = fig.add_subplot(grid[row, 4 * column + offset])
            ax.set_xticks([])
            ax.set_yticks([])
            patch = patches.get(word)
            if patch is None:
                ax.text(0.5, 0.5, "in no\nmap image", ha="center", va="center", fontsize=8)
            else:
                ax.imshow(patch[0][..., ::-1], interpolation="nearest")
                ax.plot(patch[0].shape[1] / 2 - 0.5, patch[0].shape[0] / 2 - 0.5, marker="+", ms=10, mew=1.5,
                        color="yellow")  # the keypoint
                ax.set_xlabel(patch[1], fontsize=7)
            ax.set_title(f"{role} {word}", fontsize=8)
        link = fig.add_subplot(grid[row, 4 * column + 1])
        link.set_axis_off()
        link.set_xlim(0, 1)
        link.set_ylim(0, 1)
        link.plot([0, 1], [0.5, 0.5], color="0.25", lw=1.5 + 6 * edge.mutual_information / max(edges[0].mutual_information, 1e-12))
        link.text(0.5, 0.62, f"MI {edge.mutual_information:.3f}", ha="center", va="bottom", fontsize=9)
        link.text(0.5, 0.38, f"#{k + 1}", ha="center", va="top", fontsize=8, color="0.4")
    return fig


def plot_tree(localizer: FabMapLocalizer, map_dir, path, count: int = 12, title: str | None = None) -> list[TreeEdge]:
    """The picture of the ``count`` strongest edges, written to ``path``; returns the edges."""
    edges = strongest_edges(localizer, count)
    patches = word_patches(localizer, map_dir, {w for e in edges for w in (e.word, e.parent)})
    save_figure(tree_figure(edges, patches, title or f"Chow-Liu tree of {localizer.tree_.n_words} words: "
                                                      f"the {len(edges)} strongest edges (mutual information, nats)"),
                path)
    return edges
