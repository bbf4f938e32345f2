"""``visilab tree``: the Chow-Liu tree's strongest edges as a picture of word patches."""
from __future__ import annotations

from .arguments import positive_int, writable_file


def register(commands) -> None:
    parser = commands.add_parser(
        "tree", help="draw the Chow-Liu tree's strongest edges, each word as a patch of a map image",
        description="Draw the strongest edges of a model's Chow-Liu tree: each word as a patch of a map image "
                    "where it occurs, the mutual information on the edge. Without MODEL: the built-in library's "
                    "FAB-MAP* model and map images.")
    parser.add_argument("model", metavar="MODEL", nargs="?", help="model file from visilab train")
    parser.add_argument("--out", type=writable_file, required=True, metavar="PNG", help="the picture (.png, .pdf or .svg)")
    parser.add_argument("--map-dir", metavar="DIR", help="folder of the map images the model was trained on (with MODEL)")
    parser.add_argument("--edges", type=positive_int, default=12, metavar="N", help="edges to draw (default 12)")
    parser.add_argument("--no-progress", action="store_true", help="no progress bars (building the built-in library)")
    parser.set_defaults(run=run)


def run(args) -> int:
    from ...localization import load_model
    from ...localization.figures import plot_format
    from ...localization.tree_plot import plot_tree

    plot_format(args.out)
    if args.model is None:
        from .localization import _default_study

        study, _ = _default_study(args.no_progress)
        localizer, map_dir = study.methods["fabmap-star"].localizer, args.map_dir or study.map.folder
    else:
        if not args.map_dir:
            raise ValueError("--map-dir is needed with MODEL: the folder of the map images it was trained on")
        localizer, map_dir = load_model(args.model), args.map_dir
    edges = plot_tree(localizer, map_dir, args.out, args.edges)
    print(f"{args.out}: the {len(edges)} strongest of {localizer.tree_.n_words - 1} edges")
    for edge in edges:
        print(f"  word {edge.word:>5} - parent {edge.parent:>5}  MI {edge.mutual_information:.4f}")
    return 0
