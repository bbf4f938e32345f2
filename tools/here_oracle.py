"""The lowest ECE p_here can reach on a dataset's queries, its temperature and new-place
offset both chosen on the queries themselves (FAB-MAP*; a diagnostic, never used to choose).

    nice -n 10 .venv/bin/python tools/here_oracle.py DATASET...

DATASET is a folder with ``map/`` and ``query/`` (``visilab dataset synth``), judged at 0.4 m.
``calibration_bench.py`` sweeps the temperature alone, with the offset the map fitted; this
sweeps both, over the same evidence (``calibration_bench.QueryEvidence``), so that "no
temperature reaches the target" (docs/calibration.md) also holds for any offset.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np
from calibration_bench import QueryEvidence
from table2_vocabulary_seeds import described

from visilab.localization.calibration import Calibration
from visilab.localization.evaluation import correctness, expected_calibration_error
from visilab.localization.pipeline import FabMapLocalizer

TEMPERATURES = np.exp(np.linspace(0.0, np.log(1000.0), 41))
OFFSETS = np.concatenate([-np.logspace(0, 3, 13)[::-1], [0.0], np.logspace(0, 3, 13)])


def best_here_ece(dataset: Path) -> tuple[float, float, float]:
    """(ECE, T, b) of the best grid point."""
    map_t, query_t, map_frames, query_frames = described(dataset)
    loc = FabMapLocalizer(method="fabmap-star", calibration="none").fit(map_t, frames=map_frames)
    results, _ = loc.localize_batch(None, frames=query_frames)
    correct, _ = correctness(loc, query_t, results, 0.4)
    evidence = QueryEvidence(loc, query_frames)
    return min((expected_calibration_error(evidence.here(Calibration(t, b)), correct), float(t), float(b))
               for t in TEMPERATURES for b in OFFSETS)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("datasets", type=Path, nargs="+", metavar="DATASET")
    for dataset in parser.parse_args(argv).datasets:
        ece, t, b = best_here_ece(dataset)
        print(f"{dataset.name}: FAB-MAP* p_here's best ECE {ece:.3f} (T {t:.3g}, offset {b:.3g})", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
