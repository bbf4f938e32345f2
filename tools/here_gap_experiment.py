"""Does leaving a held-out place's neighbours out too make p_here's fit match the queries?

    nice -n 10 .venv/bin/python tools/here_gap_experiment.py DATASET [--method fabmap-star] [--gaps 0,1,2,4]

One model of DATASET's map (a folder with map/ and query/), then for each gap (route frames
left out with the held-out place, as ``held_out_examples(gap=...)``) the fitted temperatures
and what they give on the queries: p_calibrated's and p_here's ECE, and p_here >= 0.9 right.
"""
from __future__ import annotations

import argparse
import json
import sys

import numpy as np

from visilab.localization.calibration import fit_map_calibration, held_out_examples
from visilab.localization.evaluation import correctness, expected_calibration_error
from visilab.localization.pipeline import FabMapLocalizer, frames_of
from visilab.localization.study import dataset_traversals


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("dataset")
    parser.add_argument("--method", default="fabmap-star")
    parser.add_argument("--gaps", default="0,1,2,4")
    args = parser.parse_args(argv)
    map_t, query_t = dataset_traversals(args.dataset)
    loc = FabMapLocalizer(method=args.method, calibration="none")
    map_frames = frames_of(map_t.paths, loc.extractor, True)
    query_frames = frames_of(query_t.paths, loc.extractor, False)
    loc.fit(map_t, frames=map_frames)
    fm = loc.fabmap_
    rows = []
    for gap in map(int, args.gaps.split(",")):
        examples = held_out_examples(fm, loc.place_frames_, loc.place_positions_, gap=gap,
                                     tolerance_m=loc.tolerance, tolerance_frames=loc.tolerance_frames)
        loc.set_calibration(fit_map_calibration(examples, fm._log_place_prior, fm._log_new_prior, has_poses=True))
        results, _ = loc.localize_batch(None, frames=query_frames)
        correct, _ = correctness(loc, query_t, results, loc.tolerance)
        here = np.array([r.p_here for r in results])
        sure = here >= 0.9
        row = {"gap": gap, "T": loc.calibration_.temperature, "T_here": loc.here_calibration_.temperature,
               "ece_calibrated": expected_calibration_error([r.p_calibrated for r in results], correct),
               "ece_here": expected_calibration_error(here, correct), "sure": int(sure.sum()),
               "sure_right": float(correct[sure].mean()) if sure.any() else None, "warning": loc.calibration_warning_}
        rows.append(row)
        print(json.dumps(row), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
