"""The measurements of docs/calibration.md: three posteriors per query, on several datasets.

    nice -n 10 .venv/bin/python tools/calibration_bench.py --out RESULTS DATASET...

DATASET is a folder with ``map/`` and ``query/`` (a synthetic library from ``visilab dataset
synth``), ``gardens-point`` (day_left -> day_right, +-3 frames), ``gardens-point-1m``
(the same with poses 1 m apart, evaluated at 3 m) or ``rtabmap`` (frames 1-40 -> 41-84).
Each dataset's numbers go to ``RESULTS/<name>.json`` as soon as they are measured, so a
long run can be read while it goes on; a dataset whose file exists is skipped.
``--table`` prints the Markdown table of docs/calibration.md from those files instead;
``--plot FIGURE.png DATASET...`` draws those datasets' reliability diagrams (a row each: the
paper's, the calibrated and ``here``, both methods in each).
"""
from __future__ import annotations

import argparse
import csv
import json
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from visilab.files import write_text
from visilab.localization.bench import _gardens_point_folders
from visilab.localization.calibration import Calibration, log_posterior
from visilab.localization.choices import METHODS, Method, Posterior
from visilab.localization.dataset import load_traversal
from visilab.localization.evaluation import DEFAULT_THRESHOLDS, correctness, expected_calibration_error, summarize, table2_shape
from visilab.localization.pipeline import FabMapLocalizer, frames_of
from visilab.localization.study import dataset_traversals
from visilab.localization.vocabulary import presence_matrix

SHARED = Path(__file__).resolve().parents[1] / ".." / "shared" / "data"


def _gardens_point(tmp: Path, metres: bool):
    """day_left -> day_right; with ``metres`` both get poses 1 m apart instead of matches.csv."""
    map_t, query_t = _gardens_point_folders(SHARED / "gardens_point", tmp)
    if not metres:
        return map_t, query_t, {}
    (Path(query_t.folder) / "matches.csv").unlink()
    for folder in (map_t.folder, query_t.folder):
        rows = "".join(f"{name},{float(i):.1f},0.0\n" for i, name in enumerate(map_t.names))
        (Path(folder) / "poses.csv").write_text("image,x,y\n" + rows)
    return load_traversal(map_t.folder), load_traversal(query_t.folder), {"tolerance": 3.0}


def _rtabmap(tmp: Path):
    source = SHARED / "rtabmap_samples"
    map_dir, query_dir = tmp / "map", tmp / "query"
    map_dir.mkdir()
    query_dir.mkdir()
    for k in range(1, 85):
        (map_dir if k <= 40 else query_dir).joinpath(f"{k}.jpg").symlink_to(source / "images" / f"{k}.jpg")
    with open(source / "gt_loop_closures.csv", newline="") as fh:
        pairs = [(r["query_image"], r["matching_earlier_image"]) for r in csv.DictReader(fh)]
    rows = [(q, m) for q, m in pairs if int(q[:-4]) > 40 and int(m[:-4]) <= 40]
    (query_dir / "matches.csv").write_text("query_image,map_image\n" + "".join(f"{q},{m}\n" for q, m in rows))
    return load_traversal(map_dir), load_traversal(query_dir), {}


ORACLE_TEMPERATURES = np.exp(np.linspace(0.0, np.log(1000.0), 31))


class QueryEvidence:
    """What every temperature's ``p_here`` needs of the queries, computed once: each query's
    log-likelihoods, its new place's and the places near its best (queries with features)."""

    def __init__(self, loc, query_frames):
        self.fabmap = fm = loc.fabmap_
        z = presence_matrix(loc.vocabulary_, query_frames.descriptors)
        self.seen = z.any(axis=1)  # a query without features is a new place whatever the temperature
        self.log_lik = np.array([fm.log_likelihoods(q) for q in z[self.seen]])
        self.new = np.array([fm.new_place_log_likelihood(q) for q in z[self.seen]])
        self.near = np.array([loc.near_places(b) for b in np.argmax(self.log_lik, axis=1)])

    def here(self, calibration: Calibration) -> np.ndarray:
        """``p_here`` of every query under ``calibration``."""
        fm = self.fabmap
        post = np.exp(log_posterior(self.log_lik, self.new, fm._log_place_prior, fm._log_new_prior, calibration))[:, :-1]
        here = np.zeros(len(self.seen))
        here[self.seen] = np.clip(np.where(self.near, post, 0).sum(axis=1), 0, 1)
        return here


def here_oracle(loc, query_frames, correct) -> dict:
    """A diagnostic, never used to choose: p_here's ECE at each temperature of a grid, chosen
    on the queries themselves (offset as fitted): the best any temperature can do."""
    evidence = QueryEvidence(loc, query_frames)
    curve = []
    for t in ORACLE_TEMPERATURES:
        here = evidence.here(Calibration(float(t), loc.here_calibration_.new_place_offset))
        sure = here >= 0.9
        curve.append({"temperature": float(t), "ece": expected_calibration_error(here, correct),
                      "sure": int(sure.sum()), "sure_right": float(correct[sure].mean()) if sure.any() else None})
    best = min(curve, key=lambda c: c["ece"])
    return {"best": best, "curve": curve}


def measure(name: str, map_t, query_t, options: dict) -> dict:
    tolerance = options.get("tolerance", 0.4) if query_t.positions is not None else None
    probe = FabMapLocalizer(**options)
    map_frames = frames_of(map_t.paths, probe.extractor, True)
    query_frames = frames_of(query_t.paths, probe.extractor, False)
    report = {"dataset": name, "map_frames": len(map_t), "queries": len(query_t), "methods": {}}
    tables = {}
    for method in METHODS:
        loc = FabMapLocalizer(method=method, **options)
        start = time.perf_counter()
        loc.fit(map_t, frames=map_frames)
        fit_s = time.perf_counter() - start
        start = time.perf_counter()
        loc._fit_calibration()  # once more, alone, for its time
        calibration_s = time.perf_counter() - start
        results, _ = loc.localize_batch(None, frames=query_frames)
        correct, in_map = correctness(loc, query_t, results, tolerance if tolerance is not None else 0.4)
        row = {"places": len(loc.place_names_), "fit_s": fit_s, "calibration_s": calibration_s,
               "temperature": loc.calibration_.temperature, "offset": loc.calibration_.new_place_offset,
               "here_temperature": loc.here_calibration_.temperature,
               "here_offset": loc.here_calibration_.new_place_offset, "warning": loc.calibration_warning_}
        for posterior in Posterior:
            p = np.array([getattr(r, f"p_{posterior}") for r in results])
            ev = summarize(p, correct, in_map, DEFAULT_THRESHOLDS)
            sure = p >= 0.9
            row[posterior] = {"ece": ev.ece, "top1": ev.top1, "auc": ev.auc,
                              "recall_at_100_precision": ev.recall_at_100_precision,
                              "sure": int(sure.sum()), "sure_right": float(correct[sure].mean()) if sure.any() else None,
                              "bins": ev.calibration["bins"], "table": ev.table}
            tables[(method, posterior)] = ev.table
        row["here_oracle"] = here_oracle(loc, query_frames, correct)
        report["methods"][method] = row
        print(f"{name} {method}: {row['places']} places, fit {fit_s:.1f} s (calibration {calibration_s:.1f} s), "
              f"T {row['temperature']:.3g}, T_here {row['here_temperature']:.3g}, "
              + ", ".join(f"ECE {p} {row[p]['ece']:.3f}" for p in Posterior)
              + f", p_here>=0.9 right {row['here']['sure_right']} ({row['here']['sure']})"
              + f", oracle here ECE {row['here_oracle']['best']['ece']:.3f} at T {row['here_oracle']['best']['temperature']:.3g}"
              + (f"; {row['warning']}" if row["warning"] else ""), flush=True)
    report["table2_shape"] = {p: table2_shape(tables[(Method.FABMAP, p)], tables[(Method.FABMAP_STAR, p)])
                              for p in Posterior}
    print(f"{name} Table 2 shape (of 9): {report['table2_shape']}", flush=True)
    return report


def _sure(row: dict) -> str:
    return "-" if row["sure_right"] is None else f"{row['sure_right']:.2f} ({row['sure']})"


def _oracle(row: dict) -> str:
    best = row.get("here_oracle", {}).get("best")
    return "-" if best is None else f"{best['ece']:.3f} ({best['temperature']:.3g})"


def table(results: Path) -> str:
    """The Markdown table of every RESULTS/*.json: per dataset and method, the ECE of the three
    posteriors, p_here >= 0.9 right, the temperatures, the fit's seconds; then Table 2's shape."""
    lines = ["| data | method | places | top-1 | ECE paper | ECE calibrated | ECE here | p_here >= 0.9 right (n) "
             "| T, T_here | fit s (calibration s) | oracle ECE here (T) | fallback |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for path in sorted(results.glob("*.json")):
        report = json.loads(path.read_text())
        for method, row in report["methods"].items():
            lines.append(f"| {report['dataset']} | {method} | {row['places']} | {row['paper']['top1']:.3f} "
                         f"| {row['paper']['ece']:.3f} | {row['calibrated']['ece']:.3f} | {row['here']['ece']:.3f} "
                         f"| {_sure(row['here'])} | {row['temperature']:.3g}, {row['here_temperature']:.3g} "
                         f"| {row['fit_s']:.0f} ({row['calibration_s']:.1f}) | {_oracle(row)} | {row['warning'] or ''} |")
        shape = report["table2_shape"]
        lines.append(f"| {report['dataset']} | Table 2 shape (of 9) | paper {shape['paper']}, calibrated "
                     f"{shape['calibrated']}, here {shape['here']} | | | | | | | | | |")
    return "\n".join(lines)


def plot(results: Path, names: list[str], path: Path) -> None:
    from types import SimpleNamespace

    from visilab.localization.figures import new_figure, save_figure
    from visilab.localization.methods import METHOD_LABELS
    from visilab.localization.reliability_plot import draw_reliability

    fig = new_figure(4.6 * len(Posterior), 4.2 * len(names))
    for row, name in enumerate(names):
        report = json.loads((results / f"{name}.json").read_text())
        for col, posterior in enumerate(Posterior):
            evaluations = {METHOD_LABELS[m]: SimpleNamespace(ece=r[posterior]["ece"], calibration={"bins": r[posterior]["bins"]})
                           for m, r in report["methods"].items()}
            draw_reliability(fig.add_subplot(len(names), len(Posterior), row * len(Posterior) + col + 1), evaluations,
                             f"{name}: p_{posterior}")
    fig.tight_layout()
    save_figure(fig, path)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("datasets", nargs="*", metavar="DATASET")
    parser.add_argument("--out", required=True, type=Path, metavar="DIR")
    parser.add_argument("--table", action="store_true", help="print the table of what DIR holds")
    parser.add_argument("--plot", type=Path, metavar="FIGURE.png", help="draw the reliability diagrams of DATASET...")
    args = parser.parse_args(argv)
    if args.plot:
        plot(args.out, [Path(d).name for d in args.datasets], args.plot)
        return 0
    if args.table:
        print(table(args.out))
        return 0
    args.out.mkdir(parents=True, exist_ok=True)
    for dataset in args.datasets:
        name = Path(dataset).name
        target = args.out / f"{name}.json"
        if target.exists():
            continue
        with tempfile.TemporaryDirectory() as tmp:
            if dataset in ("gardens-point", "gardens-point-1m"):
                map_t, query_t, options = _gardens_point(Path(tmp), dataset.endswith("1m"))
            elif dataset == "rtabmap":
                map_t, query_t, options = _rtabmap(Path(tmp))
            else:
                (map_t, query_t), options = dataset_traversals(dataset), {}
            report = measure(name, map_t, query_t, options)
        write_text(target, json.dumps(report, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
