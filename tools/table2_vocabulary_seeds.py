"""Table 2's shape on the paper's posterior against the vocabulary's seed, on one dataset.

    nice -n 10 .venv/bin/python tools/table2_vocabulary_seeds.py DATASET --seeds 0,1,2,3,4 --out FILE.json
    .venv/bin/python tools/table2_vocabulary_seeds.py --plot FIGURE.png FILE.json...

DATASET is a folder with ``map/`` and ``query/`` (``visilab dataset synth``). The frames
are described once; each seed learns both methods' vocabularies anew (the only thing the
seed changes), and the script prints, per seed, each method's top-1 and the thresholds
at which FAB-MAP* has the higher recall at equal or better precision (docs/calibration.md).
``--plot`` draws the JSON files: one panel a dataset, each seed's nine operating points
(recall, precision) of both methods.
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

from visilab.files import write_text
from visilab.localization.choices import METHODS, Method
from visilab.localization.evaluation import DEFAULT_THRESHOLDS, correctness, summarize, table2_shape
from visilab.localization.pipeline import FabMapLocalizer, frames_of
from visilab.localization.study import dataset_traversals


def plot(path: Path, results: list[Path]) -> None:
    from visilab.localization.figures import new_figure, save_figure

    columns = min(2, len(results))
    grid_rows = -(-len(results) // columns)
    fig = new_figure(4.6 * columns, 3.9 * grid_rows)
    colours = {Method.FABMAP: "tab:blue", Method.FABMAP_STAR: "tab:red"}
    for i, result in enumerate(results):
        report = json.loads(result.read_text())
        ax = fig.add_subplot(grid_rows, columns, i + 1)
        for run in report["runs"]:
            for method in METHODS:
                rows = [r for r in run[method]["table"] if r["recall"] is not None and r["precision"] is not None]
                label = (f"{'FAB-MAP*' if method == Method.FABMAP_STAR else 'FAB-MAP'}"
                         if run is report["runs"][0] else None)
                ax.plot([r["recall"] for r in rows], [r["precision"] for r in rows], "-o", ms=2.5, lw=1,
                        color=colours[method], alpha=0.75, label=label)
        shapes = ", ".join(str(run["table2_shape"]) for run in report["runs"])
        ax.set_title(f"{Path(report['dataset']).name}: Table 2 shape {shapes} of 9", fontsize=9)
        ax.set_xlabel("recall")
        ax.set_ylabel("precision")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8, loc="lower left")
    fig.suptitle("theta_FABMAP 0.1-0.9 on the paper's posterior, one line per vocabulary seed", fontsize=10)
    fig.tight_layout()
    save_figure(fig, path)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("dataset", type=Path, nargs="+", help="a dataset folder (or, with --plot, JSON files)")
    parser.add_argument("--seeds", default="0,1,2,3,4", help="vocabulary seeds, comma-separated")
    parser.add_argument("--out", type=Path, metavar="FILE.json")
    parser.add_argument("--plot", type=Path, metavar="FIGURE.png")
    args = parser.parse_args(argv)
    if args.plot:
        plot(args.plot, args.dataset)
        return 0
    if args.out is None or len(args.dataset) != 1:
        parser.error("give one DATASET and --out FILE.json")
    args.dataset = args.dataset[0]
    map_t, query_t = dataset_traversals(args.dataset)
    probe = FabMapLocalizer(calibration="none")
    map_frames = frames_of(map_t.paths, probe.extractor, True)
    query_frames = frames_of(query_t.paths, probe.extractor, False)
    runs = []
    for seed in (int(s) for s in args.seeds.split(",")):
        run, tables = {"seed": seed}, {}
        for method in METHODS:
            loc = FabMapLocalizer(method=method, calibration="none", seed=seed).fit(map_t, frames=map_frames)
            results, _ = loc.localize_batch(None, frames=query_frames)
            correct, in_map = correctness(loc, query_t, results, 0.4)
            ev = summarize(np.array([r.p_paper for r in results]), correct, in_map, DEFAULT_THRESHOLDS)
            run[method] = {"places": len(loc.place_names_), "top1": ev.top1, "auc": ev.auc, "table": ev.table}
            tables[method] = ev.table
        run["table2_shape"] = table2_shape(tables[Method.FABMAP], tables[Method.FABMAP_STAR])
        runs.append(run)
        print(f"{args.dataset.name} vocabulary seed {seed}: top-1 FAB-MAP {run[Method.FABMAP]['top1']:.3f}, "
              f"FAB-MAP* {run[Method.FABMAP_STAR]['top1']:.3f}; Table 2 shape {run['table2_shape']} of 9", flush=True)
        write_text(args.out, json.dumps({"dataset": str(args.dataset), "runs": runs}, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
