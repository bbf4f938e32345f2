"""``visilab explain``: one query's FAB-MAP match, word by word, as a picture and JSON."""
from __future__ import annotations

import json
import os
from pathlib import Path

from .arguments import positive_int, writable_file


def register(commands) -> None:
    parser = commands.add_parser(
        "explain", help="explain one query's match word by word (picture and JSON)",
        description="Localise IMAGE against MODEL and split log p(Z | best place) - log p(Z | reference) into one "
                    "contribution per vocabulary word along the Chow-Liu tree. The picture shows the query and the "
                    "chosen place with their keypoints coloured by word, shared words joined, and the top words.")
    parser.add_argument("model", metavar="MODEL", help="model file from visilab train")
    parser.add_argument("image", metavar="IMAGE", help="query image")
    parser.add_argument("--out", type=writable_file, metavar="PNG", help="the picture (.png, .pdf or .svg)")
    parser.add_argument("--json", type=writable_file, metavar="FILE", help="the explanation as JSON (every word)")
    parser.add_argument("--reference", choices=("auto", "new-place", "runner-up"), default="auto",
                        help="L_ref: the mean-field new place or the runner-up place (default auto: the new place "
                             "when the model estimates it by mean field)")
    parser.add_argument("--map-dir", metavar="DIR",
                        help="folder of the map images the model was trained on (default: map/ beside the "
                             "query's folder, as in a dataset folder)")
    parser.add_argument("--top", type=positive_int, default=12, metavar="N", help="words listed and drawn (default 12)")
    parser.set_defaults(run=run)


def map_folder(map_dir, image: str) -> Path:
    """The folder of the map images: ``map_dir``, or map/ beside the query's folder."""
    return Path(map_dir) if map_dir else Path(os.path.abspath(image)).parent.parent / "map"


def place_image_path(map_dir, image: str, name: str) -> Path:
    """The map image of a place: in ``map_dir``, or map/ beside the query's folder."""
    path = map_folder(map_dir, image) / name
    if not path.is_file():
        hint = "" if map_dir else "; give --map-dir, the folder of the map images the model was trained on"
        raise ValueError(f"{path}: the chosen place's map image is not there{hint}")
    return path


def run(args) -> int:
    from visilab.files import write_text

    from ...localization import load_model, read_image
    from ...localization.explain import explain_image, image_words
    from ...localization.explain_plot import plot_explanation
    from ...localization.figures import plot_format
    from .arguments import check_outputs

    if args.out:
        plot_format(args.out)
    localizer = load_model(args.model)
    folder = map_folder(args.map_dir, args.image)
    inputs = [(args.model, f"the model {args.model}"), (args.image, f"the query {args.image}"),
              *((folder / name, f"the map image {folder / name}") for name in localizer.place_names_)]
    check_outputs({"--out": args.out, "--json": args.json}, inputs)
    query = read_image(args.image)
    explanation, (points, words) = explain_image(localizer, query, args.reference)
    if not len(words):  # as localize: a new place, p_new = 1, and no best place to explain
        raise ValueError(f"{args.image}: no local features, so a new place (p_new = 1): there is no match to explain")
    place = read_image(place_image_path(args.map_dir, args.image, explanation.best_name)) if args.out else None
    if args.json:  # after the place image is found: a refused run writes nothing
        write_text(args.json, json.dumps(explanation.as_dict(), indent=1) + "\n")
    if args.out:
        plot_explanation(args.out, explanation, query, place, (points, words), image_words(localizer, place),
                         query_name=os.path.basename(args.image), top=args.top)
    against = explanation.reference + (f" {explanation.reference_name}" if explanation.reference_name else "")
    print(f"{os.path.basename(args.image)}: best place {explanation.best_name} (p = {explanation.probability:.3f}); "
          f"log p(Z | best) - log p(Z | {against}) = {explanation.log_likelihood_ratio:.3f}")
    for w in explanation.words[:args.top]:
        print(f"  word {w.word:>5}  parent {w.parent:>5}  query {'yes' if w.in_query else 'no ':<3}  "
              f"place {'yes' if w.in_place else 'no ':<3}  {w.contribution:+.3f}")
    return 0
