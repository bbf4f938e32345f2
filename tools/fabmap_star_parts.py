"""Which of FAB-MAP*'s two changes makes its Table 2: the vocabulary and tree learned on the
distinct frames, or the map of distinct places?

    nice -n 10 .venv/bin/python tools/fabmap_star_parts.py DATASET --seeds 0,1,2

DATASET is a folder with ``map/`` and ``query/`` (``visilab dataset synth``). For each
vocabulary seed, both methods are fitted as usual, then mixed: FAB-MAP's vocabulary and tree
with FAB-MAP*'s places, and FAB-MAP*'s vocabulary and tree with every frame a place. Each
line gives top-1, AUC and the Table 2 shape on the paper's posterior against the variant it
differs from in one part only (docs/calibration.md).
"""
from __future__ import annotations

import argparse
import copy
import sys
from pathlib import Path

import numpy as np
from table2_vocabulary_seeds import described, paper_evaluation

from visilab.localization.evaluation import table2_shape
from visilab.localization.pipeline import FabMapLocalizer
from visilab.localization.vocabulary import presence_matrix


def with_places(loc: FabMapLocalizer, observations, names, frames, positions) -> FabMapLocalizer:
    """``loc``'s vocabulary and tree over other places."""
    mixed = copy.copy(loc)
    mixed.places_, mixed.place_names_ = observations, list(names)
    mixed.place_frames_, mixed.place_positions_ = frames, positions
    mixed._build()
    return mixed


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("dataset", type=Path)
    parser.add_argument("--seeds", default="0", help="vocabulary seeds, comma-separated")
    args = parser.parse_args(argv)
    map_t, query_t, map_frames, query_frames = described(args.dataset)

    for seed in (int(s) for s in args.seeds.split(",")):
        fabmap = FabMapLocalizer(method="fabmap", calibration="none", seed=seed).fit(map_t, frames=map_frames)
        star = FabMapLocalizer(method="fabmap-star", calibration="none", seed=seed).fit(map_t, frames=map_frames)
        kept = np.searchsorted(fabmap.place_frames_, star.place_frames_)
        variants = {
            "FAB-MAP (all frames: words, tree, places)": fabmap,
            "all-frame words and tree, distinct places": with_places(
                fabmap, fabmap.places_[kept], star.place_names_, star.place_frames_, star.place_positions_),
            "distinct words and tree, every frame a place": with_places(
                star, presence_matrix(star.vocabulary_, map_frames.descriptors), fabmap.place_names_,
                fabmap.place_frames_, fabmap.place_positions_),
            "FAB-MAP* (distinct frames: words, tree, places)": star,
        }
        tables = {}
        for name, loc in variants.items():
            ev = paper_evaluation(loc, query_t, query_frames)
            tables[name] = ev.table
            print(f"{args.dataset.name} seed {seed}: {name}: {len(loc.place_names_)} places, top-1 {ev.top1:.3f}, "
                  f"AUC {ev.auc:.3f}", flush=True)
        names = list(variants)
        for base, other, what in ((0, 1, "the places alone (FAB-MAP's words)"),
                                  (2, 3, "the places alone (FAB-MAP*'s words)"),
                                  (0, 2, "the words and tree alone (every frame a place)"),
                                  (0, 3, "both (the paper's comparison)")):
            print(f"{args.dataset.name} seed {seed}: Table 2 shape changing {what}: "
                  f"{table2_shape(tables[names[base]], tables[names[other]])} of 9", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
