"""``visilab tree``: the Chow-Liu tree's strongest edges as a picture of word patches."""
from __future__ import annotations

from pathlib import Path

from .arguments import bounded_int, check_outputs, writable_file

MAX_EDGES = 200  # a picture of more word pairs is unreadable, and each costs a map image read


def register(commands) -> None:
    parser = commands.add_parser(
        "tree", help="draw the Chow-Liu tree's strongest edges, each word as a patch of a map image",
        description="Draw the strongest edges of a model's Chow-Liu tree: each word as a patch of a map image "
                    "where it occurs, the mutual information on the edge. Without MODEL: the built-in library's "
                    "FAB-MAP* model and map images.")
    parser.add_argument("model", metavar="MODEL", nargs="?", help="model file from visilab train")
    parser.add_argument("--out", type=writable_file, required=True, metavar="PNG", help="the picture (.png, .pdf or .svg)")
    parser.add_argument("--map-dir", metavar="DIR", help="folder of the map images the model was trained on (with MODEL)")
    parser.add_argument("--edges", type=bounded_int(1, MAX_EDGES), default=12, metavar="N",
                        help=f"edges to draw (1..{MAX_EDGES}, default 12)")
    parser.add_argument("--no-progress", action="store_true", help="no progress bars (building the built-in library)")
    parser.set_defaults(run=run)


def run(args) -> int:
    from ...localization import load_model
    from ...localization.figures import plot_format
    from ...localization.tree_plot import plot_tree

    plot_format(args.out)
    if args.model is None:
        from .localization import _default_study

        study, folder = _default_study(args.no_progress)
        model = folder / "fabmap-star.npz"
        localizer, map_dir = study.methods["fabmap-star"].localizer, args.map_dir or study.map.folder
    else:
        if not args.map_dir:
            raise ValueError("--map-dir is needed with MODEL: the folder of the map images it was trained on")
        model, localizer, map_dir = args.model, load_model(args.model), args.map_dir
    check_outputs({"--out": args.out}, [(model, f"the model {model}"), *(
        (Path(map_dir) / name, f"the map image {Path(map_dir) / name}") for name in localizer.place_names_)])
    edges = plot_tree(localizer, map_dir, args.out, args.edges)
    print(f"{args.out}: the {len(edges)} strongest of {localizer.tree_.n_words - 1} edges")
    for edge in edges:
        print(f"  word {edge.word:>5} - parent {edge.parent:>5}  MI {edge.mutual_information:.4f}")
    return 0
