"""``visilab bench localize``: speed of each stage and accuracy on Gardens Point.

Speed is measured, printed and written as JSON, never asserted. Accuracy needs the
Gardens Point Walking data (``day_left`` as training set and map, ``day_right`` as
queries, ground truth +-3 frames); without it that part is skipped and says so.
"""
from __future__ import annotations

import json
import os
import platform
import tempfile
import time
from pathlib import Path

import numpy as np

from visilab.files import write_text

from .chow_liu import learn_chow_liu
from .dataset import load_traversal, read_image
from .evaluation import DEFAULT_THRESHOLDS, correctness, format_table, summarize
from .fabmap import FabMap
from .features import FeatureExtractor
from .gist import gist_descriptors
from .pipeline import METHOD_LABELS, FabMapLocalizer, extract_frames
from .vocabulary import learn_vocabulary, presence_matrix

__all__ = ["run_bench", "OPENFABMAP_PEER", "TARGETS"]

# openFABMAP on the same pairing (Gardens Point day_left -> day_right), measured on this
# kind of machine (README, Results). Its sampled new place, averaged over training images
# that are also the map, is 1/(N+1) for every query, so at 0.4 it accepts nearly every
# query and its precision is its top-1 (these two were once quoted swapped).
OPENFABMAP_PEER = {
    "top1": 0.505, "recall_at_0.4": 0.98, "precision_at_0.4": 0.505, "recall_at_100_precision": 0.0,
    "sift_s": 33.0, "clustering_s": 60.0, "word_histograms_s": 29.0, "chow_liu_s": 24.0,
    "query_full_ms": 78.0, "query_fast_ms": 0.36, "words": 2600, "training_images": 200,
}
TARGETS = {"gist_ms_per_image": 5.0, "query_full_ms_1000x5000": 10.0, "chow_liu_s_5000": 10.0}
GIST_TARGET_BATCH = 64  # smaller batches (the quick run's 8) do not measure the target


def _timed(fn, *args, **kwargs):
    start = time.perf_counter()
    result = fn(*args, **kwargs)
    return result, time.perf_counter() - start


def _say(log, text):
    if log:
        log(text)


def synthetic_observations(n: int, k: int, words_per_image: int, rng: np.random.Generator) -> np.ndarray:
    """Random word presences with a Zipf-like word frequency (n, k) bool."""
    weights = 1.0 / np.arange(1, k + 1) ** 0.6
    weights = rng.permutation(weights / weights.sum())
    z = np.zeros((n, k), dtype=bool)
    for i in range(n):
        z[i, rng.choice(k, size=min(words_per_image, k), replace=False, p=weights)] = True
    return z


def bench_gist(images: list[np.ndarray]) -> dict:
    """The default (decimated) GIST, and the exact reference path for comparison."""
    gist_descriptors(images[:2])  # warm the filter-bank caches
    gist_descriptors(images[:2], exact=True)
    fast, seconds = _timed(gist_descriptors, images)
    exact, exact_seconds = _timed(gist_descriptors, images, exact=True)
    change = np.linalg.norm(fast - exact, axis=1) / np.maximum(np.linalg.norm(exact, axis=1), 1e-30)
    return {"images": len(images), "seconds": seconds, "ms_per_image": 1000 * seconds / len(images),
            "exact_ms_per_image": 1000 * exact_seconds / len(images),
            "max_relative_change_vs_exact": float(change.max())}


def bench_chow_liu(k: int, n: int, rng) -> tuple[dict, object, np.ndarray]:
    z = synthetic_observations(n, k, 300, rng)
    tree, seconds = _timed(learn_chow_liu, z)
    return {"words": k, "training_observations": n, "seconds": seconds}, tree, z


def bench_queries(tree, n_places: int, rng, n_queries: int = 30) -> dict:
    k = tree.n_words
    places = synthetic_observations(n_places, k, 300, rng)
    fm = FabMap(tree, places)
    queries = synthetic_observations(n_queries, k, 300, rng)
    out = {"places": n_places, "words": k, "queries": n_queries}
    for path in ("full", "fast"):
        fm.posterior(queries[0], path)  # builds the dense matrix / inverted index once
        times = []
        for z in queries:
            start = time.perf_counter()
            fm.posterior(z, path)
            times.append(1000 * (time.perf_counter() - start))
        # The median resists the load spikes of a shared machine; the mean is kept too.
        out[f"{path}_ms"] = float(np.median(times))
        out[f"{path}_mean_ms"] = float(np.mean(times))
    return out


def _gardens_point_folders(root: Path, tmp: Path, tolerance_frames: int = 3):
    """day_left as the map, day_right as queries with a +-3-frame matches.csv (symlinks)."""
    left, right = root / "day_left", root / "day_right"
    map_dir, query_dir = tmp / "day_left", tmp / "day_right"
    map_dir.mkdir()
    query_dir.mkdir()
    names = sorted(p.name for p in left.glob("Image*.jpg"))
    if not names or sorted(p.name for p in right.glob("Image*.jpg")) != names:
        raise ValueError(f"{root}: day_left and day_right must hold the same ImageNNN.jpg files")
    rows = ["query_image,map_image"]
    for i, name in enumerate(names):
        (map_dir / name).symlink_to(left / name)
        (query_dir / name).symlink_to(right / name)
        for j in range(max(0, i - tolerance_frames), min(len(names), i + tolerance_frames + 1)):
            rows.append(f"{name},{names[j]}")
    (query_dir / "matches.csv").write_text("\n".join(rows) + "\n")
    return load_traversal(map_dir), load_traversal(query_dir)


def _evaluate_over_seeds(method, n_words, seeds, map_t, query_t, map_frames, query_frames):
    """One model per vocabulary seed; the answers of all seeds pooled into one PR table
    (one seed alone moves top-1 by up to 0.065 on these 200 queries)."""
    probabilities, correct, in_map, per_seed = [], [], [], []
    for seed in seeds:
        loc = FabMapLocalizer(method=method, n_words=n_words, seed=seed)
        _, fit_s = _timed(loc.fit, map_t, frames=map_frames)
        (res, _), loc_s = _timed(loc.localize_batch, None, frames=query_frames)
        c, m = correctness(loc, query_t, res)
        p = [r.probability for r in res]
        ev = summarize(p, c, m, DEFAULT_THRESHOLDS)
        per_seed.append(dict(seed=seed, top1=ev.top1, auc=ev.auc, ece=ev.ece, recall_at_100_precision=ev.recall_at_100_precision,
                             places=len(loc.place_names_), gist_threshold=loc.gist_threshold_, fit_s=fit_s,
                             localize_ms_per_query=1000 * loc_s / len(res)))
        probabilities += p
        correct.append(c)
        in_map.append(m)
    pooled = summarize(probabilities, np.concatenate(correct), np.concatenate(in_map), DEFAULT_THRESHOLDS)
    return dict(pooled.as_dict(method=method), ece=pooled.ece, queries=len(query_frames.names), seeds=per_seed)


def bench_gardens_point(root: Path, n_words: int, seeds=(0, 1, 2), log=None) -> dict:
    extractor = FeatureExtractor("sift")
    with tempfile.TemporaryDirectory() as tmp:
        map_t, query_t = _gardens_point_folders(root, Path(tmp))
        raw, read_s = _timed(lambda: [read_image(p) for p in map_t.paths])
        stages = {"read_s": read_s}
        small = [im.mean(axis=2) for im in raw]
        stages["gist"] = bench_gist(small)
        map_frames, stages["sift_s"] = _timed(extract_frames, map_t.paths, extractor, True)
        query_frames, stages["query_sift_s"] = _timed(extract_frames, query_t.paths, extractor, False)
        stages["descriptors_per_image"] = float(np.mean([len(d) for d in map_frames.descriptors]))
        all_desc = np.concatenate(map_frames.descriptors)
        vocab, stages["clustering_s"] = _timed(learn_vocabulary, all_desc, n_words, 0)
        z, stages["word_histograms_s"] = _timed(presence_matrix, vocab, map_frames.descriptors)
        _, stages["chow_liu_s"] = _timed(learn_chow_liu, z)
        stages["descriptors"] = int(len(all_desc))
        _say(log, f"Gardens Point stages (200 images): {json.dumps({k: v for k, v in stages.items() if k != 'gist'})}")
        results = {"stages": stages, "methods": {}, "seeds": list(seeds)}
        for method in ("fabmap", "fabmap-star"):
            row = _evaluate_over_seeds(method, n_words, seeds, map_t, query_t, map_frames, query_frames)
            results["methods"][method] = row
            top1 = [s["top1"] for s in row["seeds"]]
            ece = [s["ece"] for s in row["seeds"]]
            _say(log, f"\n{METHOD_LABELS[method]}: {row['seeds'][0]['places']} places; {len(seeds)} vocabulary seeds pooled "
                      f"({len(seeds)} x {row['queries']} answers): top-1 {row['top1']:.3f} (one seed "
                      f"{min(top1):.3f}-{max(top1):.3f}), recall@100%P {row['recall_at_100_precision']:.3f}, "
                      f"AUC {row['auc']:.3f}, ECE {row['ece']:.3f} (one seed {min(ece):.3f}-{max(ece):.3f})")
            _say(log, format_table(row["thresholds"]))
        # Target: FAB-MAP* at least as good as FAB-MAP wherever precision >= 90%. None when
        # no threshold reaches 90% precision for either method (nothing to compare).
        star = {r["threshold"]: r for r in results["methods"]["fabmap-star"]["thresholds"]}
        compared, ok = 0, True
        for row in results["methods"]["fabmap"]["thresholds"]:
            s = star[row["threshold"]]
            if (row["precision"] or 0) >= 0.9 or (s["precision"] or 0) >= 0.9:
                compared += 1
                ok &= (s["recall"] or 0) >= (row["recall"] or 0) and (s["precision"] or 0) >= (row["precision"] or 0)
        results["thresholds_with_precision_ge_0.9"] = compared
        results["fabmap_star_at_least_as_good_where_precision_ge_0.9"] = bool(ok) if compared else None
        _say(log, f"\nthresholds where either method reaches 90% precision (pooled): {compared}"
                  + ("" if not compared else f"; FAB-MAP* at least as good at all of them: {ok}"))
    return results


def targets_met(report: dict) -> dict:
    """Each of the issue's targets: what was measured and whether it is met (None where
    this run could not measure it: no Gardens Point data, or no threshold reaching 90%)."""
    gp = report.get("gardens_point")
    gist = [g["ms_per_image"] for g in (report["gist_random"], gp and gp["stages"]["gist"])
            if g and g["images"] >= GIST_TARGET_BATCH]
    full = [q["full_ms"] for q in report["queries"] if (q["places"], q["words"]) == (1000, 5000)]
    chow_liu = [c["seconds"] for c in report["chow_liu"] if c["words"] == 5000]
    star = gp["fabmap_star_at_least_as_good_where_precision_ge_0.9"] if gp else None

    def at_most(name, measured, note=""):
        met = max(measured) <= TARGETS[name] if measured else None
        return f"{name} <= {TARGETS[name]:g}{note}", {"measured": measured, "met": met}

    targets = dict([at_most("gist_ms_per_image", gist, " (random images, Gardens Point)"),
                    at_most("query_full_ms_1000x5000", full), at_most("chow_liu_s_5000", chow_liu)])
    targets["fabmap_star_at_least_as_good_where_precision_ge_0.9"] = {"measured": star, "met": star}
    return targets


def run_bench(data_dir=None, out=None, n_words: int = 2600, seeds: int = 3, quick: bool = False, log=print) -> dict:
    """Run the benchmark; return (and write to ``out``, atomically) the numbers.

    Parameters
    ----------
    data_dir : path, optional
        Folder holding ``gardens_point/``; without it the accuracy part is skipped.
    seeds : int
        Vocabulary seeds 0 .. seeds - 1 whose Gardens Point answers are pooled.
    quick : bool
        Small sizes only (a smoke run for tests): no 10,000-place or 10,000-word runs.
    """
    rng = np.random.default_rng(0)
    report = {"machine": {"cpus": os.cpu_count(), "python": platform.python_version(),
                          "numpy": np.__version__}, "targets": TARGETS, "openfabmap_peer": OPENFABMAP_PEER}
    images = [rng.random((540, 960)) * 255 for _ in range(8 if quick else 64)]
    report["gist_random"] = bench_gist(images)
    gs = report["gist_random"]
    _say(log, f"GIST: {gs['ms_per_image']:.2f} ms an image (batch of {len(images)}, 960x540; exact path "
              f"{gs['exact_ms_per_image']:.2f} ms, descriptors within {100 * gs['max_relative_change_vs_exact']:.2f}% of it)")
    sizes = [(500, 100)] if quick else [(2600, 200), (5000, 200), (10000, 200)]
    report["chow_liu"], trees = [], {}
    for k, n in sizes:
        row, tree, _ = bench_chow_liu(k, n, rng)
        report["chow_liu"].append(row)
        trees[k] = tree
        _say(log, f"Chow-Liu: {k} words from {n} observations: {row['seconds']:.2f} s")
    grid = [(200, 500)] if quick else [(1000, 5000), (10000, 5000), (1000, 10000), (10000, 10000)]
    report["queries"] = []
    for n_places, k in grid:
        row = bench_queries(trees[k], n_places, rng)
        report["queries"].append(row)
        _say(log, f"query: {n_places} places x {k} words: full {row['full_ms']:.2f} ms, fast {row['fast_ms']:.3f} ms"
                  " (median of 30 queries)")
    gp = Path(data_dir) / "gardens_point" if data_dir else None
    report["gardens_point"] = None
    if quick:
        _say(log, "Gardens Point accuracy: skipped (--quick)")
    elif gp is None or not gp.is_dir():
        _say(log, f"Gardens Point accuracy: skipped (no {gp or 'data folder'})")
    else:
        report["gardens_point"] = bench_gardens_point(gp, n_words, range(seeds), log)
    report["targets_met"] = targets_met(report)
    verdicts = {True: "ok", False: "MISSED", None: "not measured"}

    def shown(measured):
        if isinstance(measured, list):
            return ", ".join(f"{v:.2f}" for v in measured) or "-"
        return "-" if measured is None else str(measured)

    _say(log, "\ntargets:\n" + "\n".join(f"  {name}: {shown(row['measured'])} {verdicts[row['met']]}"
                                       for name, row in report["targets_met"].items()))
    if out:
        write_text(out, json.dumps(report, indent=2) + "\n")
    return report
