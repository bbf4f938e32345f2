"""Table 2's shape on the paper's posterior against the vocabulary's seed, on one dataset.

    nice -n 10 .venv/bin/python tools/table2_vocabulary_seeds.py DATASET --seeds 0,1,2,3,4 --out FILE.json
    .venv/bin/python tools/table2_vocabulary_seeds.py --plot FIGURE.png FILE.json...

DATASET is a folder with ``map/`` and ``query/`` (``visilab dataset synth``). The frames
are described once; each seed learns both methods' vocabularies anew (the only thing the
seed changes), and the script prints, per seed, each method's top-1 and the thresholds
at which FAB-MAP* has the higher recall at equal or better precision (docs/calibration.md).
``--plot`` draws the JSON files: one panel a dataset, each seed's nine operating points
(recall, precision) of both methods. ``--summary`` prints the Markdown table of
docs/calibration.md from the JSON files: per dataset, the shape at each seed and the shape
of the answers pooled over the seeds (each threshold's true and false positives and
false negatives summed: the method's expected table, not one vocabulary's draw).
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
    labels = {Method.FABMAP: "FAB-MAP", Method.FABMAP_STAR: "FAB-MAP*"}

    def draw(ax, table, method, **style):
        rows = [r for r in table if r["recall"] is not None and r["precision"] is not None]
        ax.plot([r["recall"] for r in rows], [r["precision"] for r in rows], "-o", color=colours[method], **style)

    for i, result in enumerate(results):
        report = json.loads(result.read_text())
        runs = report["runs"]
        ax = fig.add_subplot(grid_rows, columns, i + 1)
        for run in runs:
            for method in METHODS:
                draw(ax, run[method]["table"], method, ms=2, lw=0.8, alpha=0.45)
        pooled = {m: pooled_table(runs, m) for m in METHODS}
        for method in METHODS:
            draw(ax, pooled[method], method, ms=4, lw=2.2, label=f"{labels[method]}, pooled over the seeds")
        shapes = ", ".join(str(run["table2_shape"]) for run in runs)
        pooled_shape = table2_shape(pooled[Method.FABMAP], pooled[Method.FABMAP_STAR])
        ax.set_title(f"{Path(report['dataset']).name}: shape {shapes}; pooled {pooled_shape} of 9", fontsize=9)
        ax.set_xlabel("recall")
        ax.set_ylabel("precision")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, loc="lower left")
    fig.suptitle("theta_FABMAP 0.1-0.9 on the paper's posterior: thin, one line a vocabulary seed; thick, pooled",
                 fontsize=10)
    fig.tight_layout(rect=(0, 0, 1, 0.985))
    save_figure(fig, path)


def described(dataset: Path):
    """The dataset's map and query traversals and their frames, described once (the map's
    with GIST, for FAB-MAP*)."""
    map_t, query_t = dataset_traversals(dataset)
    probe = FabMapLocalizer(calibration="none")
    return map_t, query_t, frames_of(map_t.paths, probe.extractor, True), frames_of(query_t.paths, probe.extractor, False)


def paper_evaluation(loc: FabMapLocalizer, query_t, query_frames):
    """``loc``'s answers to the queries, judged at 0.4 m on the paper's posterior."""
    results, _ = loc.localize_batch(None, frames=query_frames)
    correct, in_map = correctness(loc, query_t, results, 0.4)
    return summarize(np.array([r.p_paper for r in results]), correct, in_map, DEFAULT_THRESHOLDS)


def pooled_table(runs: list[dict], method: str) -> list[dict]:
    """One method's table with each threshold's counts summed over the runs (seeds)."""
    rows = []
    for at_theta in zip(*(run[method]["table"] for run in runs), strict=True):
        tp, fp, fn = (sum(r[k] for r in at_theta) for k in ("tp", "fp", "fn"))
        rows.append({"threshold": at_theta[0]["threshold"], "tp": tp, "fp": fp, "fn": fn,
                     "recall": tp / (tp + fn) if tp + fn else None, "precision": tp / (tp + fp) if tp + fp else None})
    return rows


def summary(results: list[Path]) -> str:
    lines = ["| library run | shape per vocabulary seed | seeds with >= 7 of 9 | pooled over the seeds "
             "| top-1 FAB-MAP | top-1 FAB-MAP* |", "|---|---|---|---|---|---|"]
    for result in results:
        report = json.loads(result.read_text())
        runs = report["runs"]
        shapes = [run["table2_shape"] for run in runs]
        pooled = table2_shape(pooled_table(runs, Method.FABMAP), pooled_table(runs, Method.FABMAP_STAR))
        top1 = {m: [run[m]["top1"] for run in runs] for m in METHODS}
        lines.append(f"| {Path(report['dataset']).name} | {', '.join(map(str, shapes))} "
                     f"| {sum(s >= 7 for s in shapes)} of {len(shapes)} | {pooled} | "
                     + " | ".join(f"{np.mean(top1[m]):.3f} ({min(top1[m]):.3f}-{max(top1[m]):.3f})" for m in METHODS)
                     + " |")
    return "\n".join(lines)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("dataset", type=Path, nargs="+", help="a dataset folder (or, with --plot, JSON files)")
    parser.add_argument("--seeds", default="0,1,2,3,4", help="vocabulary seeds, comma-separated")
    parser.add_argument("--out", type=Path, metavar="FILE.json")
    parser.add_argument("--plot", type=Path, metavar="FIGURE.png")
    parser.add_argument("--summary", action="store_true", help="print the table of the JSON files given")
    args = parser.parse_args(argv)
    if args.plot:
        plot(args.plot, args.dataset)
        return 0
    if args.summary:
        print(summary(args.dataset))
        return 0
    if args.out is None or len(args.dataset) != 1:
        parser.error("give one DATASET and --out FILE.json")
    args.dataset = args.dataset[0]
    map_t, query_t, map_frames, query_frames = described(args.dataset)
    runs = []
    for seed in (int(s) for s in args.seeds.split(",")):
        run, tables = {"seed": seed}, {}
        for method in METHODS:
            loc = FabMapLocalizer(method=method, calibration="none", seed=seed).fit(map_t, frames=map_frames)
            ev = paper_evaluation(loc, query_t, query_frames)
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
