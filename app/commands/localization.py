"""``visilab train``, ``visilab localize`` and ``visilab evaluate``: the localisation lab's command line."""
from __future__ import annotations

import argparse
import contextlib
import csv
import io
import json
import os
import sys
import warnings

from ...localization import choices
from ...localization.choices import CalibrationMode, FeatureKind, GistReference, LikelihoodPath, Method, NewPlace, Posterior
from ...localization.limits import MAX_FEATURES, MAX_SIDE
from .arguments import bounded_int, check_outputs, finite_float, positive_int, seed, writable_file

DEFAULT_TOLERANCE = choices.DEFAULT_TOLERANCE


def _gist_threshold(text: str):
    if text == "auto":
        return "auto"
    try:
        value = finite_float(text)
    except argparse.ArgumentTypeError:
        value = None
    if value is None or value < 0:
        raise argparse.ArgumentTypeError(f"must be 'auto' or a number >= 0, got {text!r}")
    return value


def _thresholds(text: str) -> list[float]:
    """Distinct numbers in [0, 1], in increasing order like the default."""
    try:
        values = [float(p) for p in text.split(",")]
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected numbers like 0.1,0.2,0.5, got {text!r}") from None
    if not all(0 <= v <= 1 for v in values):
        raise argparse.ArgumentTypeError(f"thresholds must be numbers in [0, 1], got {text!r}")
    if len(set(values)) != len(values):
        raise argparse.ArgumentTypeError(f"thresholds must differ from each other, got {text!r}")
    return sorted(values)


def _words(text: str) -> int:
    value = positive_int(text)
    if value < 2:
        raise argparse.ArgumentTypeError(f"the vocabulary needs at least 2 words, got {value}")
    return value


def _tolerance(text: str) -> float:
    value = finite_float(text)
    if value < 0:
        raise argparse.ArgumentTypeError(f"tolerance must be >= 0, got {text!r}")
    return value


def register(subparsers) -> None:
    train = subparsers.add_parser(
        "train", help="learn a FAB-MAP / FAB-MAP* model from a map traversal folder",
        description="Learn the vocabulary, Chow-Liu tree and map of places from the images of MAP_DIR. "
                    "Without MAP_DIR: render the built-in synthetic library and train the default FAB-MAP and "
                    "FAB-MAP* models on it, once, into the user's cache.")
    train.add_argument("map_dir", metavar="MAP_DIR", nargs="?",
                       help="folder of map images (see README: Traversal format); default: the built-in library")
    train.add_argument("--out", type=writable_file, metavar="MODEL", help="model file to write (.npz), with MAP_DIR")
    train.add_argument("--method", choices=tuple(Method), default=choices.DEFAULT_METHOD,
                       help="fabmap: all frames; fabmap-star: distinct frames only (default)")
    train.add_argument("--gist-threshold", type=_gist_threshold, default=None, metavar="X|auto",
                       help="theta_GIST for fabmap-star (default auto: half the median consecutive GIST distance of frames that differ)")
    train.add_argument("--gist-reference", choices=tuple(GistReference), default=choices.DEFAULT_GIST_REFERENCE,
                       help="compare each frame with the previous frame (paper) or the last kept one")
    train.add_argument("--words", type=_words, default=None, metavar="K",
                       help="vocabulary size (default 3000, or one word per 5 descriptors for a small map)")
    train.add_argument("--features", choices=tuple(FeatureKind), default=choices.DEFAULT_FEATURES,
                       help="local features (default sift)")
    train.add_argument("--max-features", type=bounded_int(1, MAX_FEATURES), default=600, metavar="N",
                       help=f"keypoints per image at most, the strongest (1..{MAX_FEATURES}, default 600)")
    train.add_argument("--max-side", type=bounded_int(1, MAX_SIDE), default=640, metavar="PX",
                       help=f"shrink images to this longer side before feature detection (1..{MAX_SIDE}, default 640)")
    train.add_argument("--new-place", choices=tuple(NewPlace), default=choices.DEFAULT_NEW_PLACE,
                       help="how p(Z | new place) is estimated (default mean-field)")
    train.add_argument("--calibration", choices=tuple(CalibrationMode), default=choices.DEFAULT_CALIBRATION,
                       help="map: fit p_calibrated and p_here on the map's own frames held out in turn (default); "
                            "none: both stay on FAB-MAP's raw posterior")
    train.add_argument("--tolerance", type=_tolerance, default=choices.DEFAULT_TOLERANCE, metavar="METRES",
                       help="places this close are the same place, for p_here and the calibration's right answers "
                            f"(maps with poses.csv; default {choices.DEFAULT_TOLERANCE:g}); stored in the model")
    train.add_argument("--tolerance-frames", type=_frames, default=choices.DEFAULT_TOLERANCE_FRAMES, metavar="K",
                       help="the same for a map without poses: route frames +-K "
                            f"(default {choices.DEFAULT_TOLERANCE_FRAMES}); stored in the model")
    train.add_argument("--seed", type=seed, default=0, metavar="S", help="seed for k-means and sampling (default 0)")
    train.add_argument("--skip-bad", action="store_true", help="skip unreadable images with a warning")
    train.add_argument("--no-progress", action="store_true", help="no progress bars")
    train.set_defaults(run=run_train)

    localize = subparsers.add_parser(
        "localize", help="localise each image of a folder against a trained model",
        description="Write, per query image, the best place, its probability, the new-place probability and the top 5.")
    localize.add_argument("model", metavar="MODEL", help="model file from visilab train")
    localize.add_argument("query_dir", metavar="QUERY_DIR", help="folder of query images")
    localize.add_argument("--out", required=True, type=writable_file, metavar="CSV", help="results file to write")
    _posterior_option(localize, "which posterior the probability column holds")
    _common_query_options(localize)
    localize.set_defaults(run=run_localize)

    evaluate = subparsers.add_parser(
        "evaluate", help="precision/recall of a model on a query folder with ground truth",
        description="Localise QUERY_DIR and compare with its poses.csv or matches.csv (the paper's TP/FP/FN). "
                    "Without MODEL and QUERY_DIR: both default models on the built-in library's query run, "
                    "side by side (the paper's Table 2).")
    evaluate.add_argument("model", metavar="MODEL", nargs="?", help="model file from visilab train")
    evaluate.add_argument("query_dir", metavar="QUERY_DIR", nargs="?",
                          help="folder of query images with poses.csv or matches.csv")
    evaluate.add_argument("--tolerance", type=_tolerance, default=None, metavar="METRES",
                          help=f"a place within this distance of the query is correct (poses.csv only; "
                               f"default: the model's, {DEFAULT_TOLERANCE:g} unless trained with another)")
    evaluate.add_argument("--thresholds", type=_thresholds, default=None, metavar="LIST",
                          help="theta_FABMAP values (default 0.1,0.2,...,0.9)")
    evaluate.add_argument("--plot", type=writable_file, metavar="FILE",
                          help="write the precision/recall curve (.png, .pdf or .svg)")
    evaluate.add_argument("--reliability-plot", type=writable_file, metavar="FILE",
                          help="write the reliability diagram: fraction right per bin of p (.png, .pdf or .svg)")
    evaluate.add_argument("--match-plot", type=writable_file, metavar="FILE",
                          help="write each query's chosen map frame against the truth (.png, .pdf or .svg)")
    evaluate.add_argument("--json", type=writable_file, metavar="FILE", help="write the metrics as JSON")
    _posterior_option(evaluate, "which posterior theta_FABMAP judges (the table, recall, AUC)")
    _common_query_options(evaluate)
    evaluate.set_defaults(run=run_evaluate)


def _frames(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        value = -1
    if value < 0:
        raise argparse.ArgumentTypeError(f"must be a whole number of frames >= 0, got {text!r}")
    return value


def _posterior_option(parser, what: str) -> None:
    parser.add_argument("--posterior", choices=tuple(Posterior), default=choices.DEFAULT_POSTERIOR,
                        help=f"{what}: paper (FAB-MAP as published, default), calibrated (the same, tempered on "
                             "the map), here (the mass within the tolerance of the best place)")


def _common_query_options(parser) -> None:
    parser.add_argument("--path", choices=tuple(LikelihoodPath), default=None,
                        help="likelihood evaluation: full, or the inverted-index fast path (same scores)")
    parser.add_argument("--skip-bad", action="store_true", help="skip unreadable images with a warning")
    parser.add_argument("--no-progress", action="store_true", help="no progress bars")


def _warn(command: str, text: str) -> None:
    print(f"visilab {command}: warning: {text}", file=sys.stderr)


def _check_outputs(outputs: dict, model=None, traversal=None) -> None:
    """Refuse an output that would replace an input (the model, an image or the truth
    file of the folder) or another output, before any work is done."""
    inputs = [(model, f"the model {model}")] if model else []
    if traversal is not None:
        inputs += [(traversal.folder / name, f"{name} of {traversal.folder}")
                   for name in [*traversal.names, "poses.csv", "matches.csv"]]
    check_outputs(outputs, inputs)


def _report_skipped(command: str, skipped: list[str]) -> None:
    if skipped:
        print(f"visilab {command}: warning: skipped {len(skipped)} unreadable image(s):", file=sys.stderr)
        for message in skipped:
            print(f"  {message}", file=sys.stderr)


@contextlib.contextmanager
def _quiet_bad_images():
    """Skipped images are listed once at the end, not as Python warnings on the way."""
    from ...localization import BadImageWarning

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", BadImageWarning)
        yield


def _default_study(no_progress: bool):
    """The built-in library and both default models, built once into the cache."""
    from ...localization.study import ensure_default_study
    from .progress import staged_progress

    with staged_progress() as progress:
        return ensure_default_study(None if no_progress else progress)


def localizer_options(args) -> dict:
    """FabMapLocalizer's keyword arguments from ``visilab train``'s options."""
    return dict(method=args.method, n_words=args.words, features=args.features, max_features=args.max_features,
                max_side=args.max_side, gist_threshold="auto" if args.gist_threshold is None else args.gist_threshold,
                gist_reference=args.gist_reference, new_place=args.new_place, seed=args.seed,
                calibration=args.calibration, tolerance=args.tolerance, tolerance_frames=args.tolerance_frames)


def run_train(args) -> int:
    from ...localization import FabMapLocalizer, load_traversal, save_model

    if args.map_dir is None:
        if args.out:
            raise ValueError("--out needs MAP_DIR; without it the default models go to the cache")
        study, folder = _default_study(args.no_progress)
        for method, results in study.methods.items():
            print(f"{folder / (method + '.npz')}: {method}, {len(results.localizer.place_names_)} places "
                  f"from {len(study.map)} frames of the built-in library")
        return 0
    if not args.out:
        raise ValueError("--out MODEL is required with MAP_DIR")

    traversal = load_traversal(args.map_dir)
    _check_outputs({"--out": args.out}, traversal=traversal)
    if args.method == "fabmap" and args.gist_threshold is not None:
        _warn("train", "--gist-threshold is ignored with --method fabmap, which keeps every frame")
    localizer = FabMapLocalizer(**localizer_options(args))
    with _quiet_bad_images():
        localizer.fit(traversal, progress=not args.no_progress, skip_bad=args.skip_bad)
    save_model(localizer, args.out)
    kept = len(localizer.place_names_)
    theta = "" if localizer.gist_threshold_ is None else f", theta_GIST {localizer.gist_threshold_:.4g}"
    print(f"{args.out}: {args.method}, {kept} places from {localizer.n_training_frames_} frames{theta}, "
          f"{localizer.vocabulary_.n_words} words")
    print(calibration_summary(localizer))
    if localizer.calibration_warning_:
        _warn("train", localizer.calibration_warning_)
    _report_skipped("train", localizer.skipped_)
    return 0


def calibration_summary(localizer) -> str:
    """The tolerance and the fitted temperatures, as train and evaluate print them."""
    return (f"tolerance {localizer.tolerance_text()}; calibrated: T {localizer.calibration_.temperature:.3g}, "
            f"here: T {localizer.here_calibration_.temperature:.3g}")


def _localize(args):
    from ...localization import load_model, load_traversal

    localizer = load_model(args.model)
    if args.path:
        localizer.path = args.path
    localizer.posterior = args.posterior
    queries = load_traversal(args.query_dir)
    return localizer, queries


def _run_queries(args, localizer, queries):
    with _quiet_bad_images():
        # Five best places an answer (what localize writes), not whole posteriors: memory
        # that grows with queries x places.
        results, skipped = localizer.localize_batch(queries.paths, progress=not args.no_progress,
                                                    skip_bad=args.skip_bad, keep_top=5)
    if not results:
        raise ValueError(f"{queries.folder}: none of the query images could be read")
    return results, skipped


def run_localize(args) -> int:
    from visilab.files import write_text

    localizer, queries = _localize(args)
    _check_outputs({"--out": args.out}, args.model, queries)
    results, skipped = _run_queries(args, localizer, queries)
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    # best_place_index counts the model's places from 0, in map order.
    # probability is the --posterior one; p_paper, p_calibrated and p_here all three; top5 the paper's.
    writer.writerow(["query_image", "best_image", "best_place_index", "probability", "new_place_probability", "top5",
                     "p_paper", "p_calibrated", "p_here"])
    for r in results:
        if r.featureless:  # no best place to name: a new place, p_new = 1
            writer.writerow([r.query, "", "", "0", "1", "", "0", "0", "0"])
            continue
        top = ";".join(f"{localizer.place_names_[i]}:{p:.6g}" for i, p in r.top(5))
        writer.writerow([r.query, r.best_name, r.best_place, f"{r.probability:.6g}",
                         f"{r.new_place_probability:.6g}", top,
                         f"{r.p_paper:.6g}", f"{r.p_calibrated:.6g}", f"{r.p_here:.6g}"])
    write_text(args.out, buffer.getvalue())
    accepted = sum(r.probability >= localizer.accept_threshold for r in results)
    print(f"{args.out}: {len(results)} queries, {accepted} localised with p_{args.posterior} >= "
          f"{localizer.accept_threshold:g}")
    featureless = [r.query for r in results if r.featureless]
    if featureless:
        shown = ", ".join(featureless[:3]) + (f", ... ({len(featureless) - 3} more)" if len(featureless) > 3 else "")
        print(f"{len(featureless)} query image(s) without local features, reported as a new place "
              f"(empty best_image, new_place_probability 1): {shown}")
    _report_skipped("localize", skipped)
    return 0


def _tolerance_of(args) -> float:
    return DEFAULT_TOLERANCE if args.tolerance is None else args.tolerance


def _check_evaluate_outputs(args, queries=None) -> None:
    from ...localization.figures import plot_format

    for path in (args.plot, args.match_plot, args.reliability_plot):
        if path:
            plot_format(path)
    _check_outputs({"--json": args.json, "--plot": args.plot, "--match-plot": args.match_plot,
                    "--reliability-plot": args.reliability_plot}, args.model, queries)


POSTERIOR_TITLES = {Posterior.PAPER: "the paper's posterior", Posterior.CALIBRATED: "calibrated",
                    Posterior.HERE: "p(here)"}


def _by_posterior(evaluations: dict) -> dict:
    """method label -> posterior -> Evaluation, as the side-by-side reliability diagram's panels."""
    return {POSTERIOR_TITLES[p]: {label: by[p] for label, by in evaluations.items()} for p in Posterior}


def _eces(by: dict) -> str:
    return ", ".join(f"{p} {by[p].ece:.4f}" for p in Posterior)


def run_evaluate_default(args) -> int:
    """Both default models on the built-in query run: the paper's Table 2 for this data."""
    from visilab.files import write_text

    from ...localization import match_panel, plot_matches, plot_pr, plot_reliability_panels
    from ...localization.evaluation import DEFAULT_THRESHOLDS, format_side_by_side
    from ...localization.pipeline import METHOD_LABELS

    _check_evaluate_outputs(args)
    tolerance = _tolerance_of(args)
    study, _ = _default_study(args.no_progress)
    everything = {method: {p: study.evaluate(method, tolerance, args.thresholds or DEFAULT_THRESHOLDS, p)
                           for p in Posterior} for method in study.methods}
    evaluations = {method: by[args.posterior] for method, by in everything.items()}
    print(f"built-in library, {len(study.queries)} queries, tolerance {tolerance:g} m, on the {args.posterior} "
          f"posterior (places: {', '.join(f'{METHOD_LABELS[m]} {len(r.localizer.place_names_)}' for m, r in study.methods.items())})")
    print(format_side_by_side({METHOD_LABELS[m]: e for m, e in evaluations.items()}))
    for method, by in everything.items():
        print(f"{METHOD_LABELS[method]} ECE by posterior: {_eces(by)}")
    if args.json:
        payload = {m: e.as_dict(method=m, tolerance=tolerance, query_dir="built-in library", posterior=args.posterior,
                                ece_by_posterior={p: everything[m][p].ece for p in Posterior})
                   for m, e in evaluations.items()}
        write_text(args.json, json.dumps(payload, indent=2) + "\n")
    if args.plot:
        plot_pr({METHOD_LABELS[m]: e for m, e in evaluations.items()}, args.plot,
                title=f"FAB-MAP vs FAB-MAP*: built-in library ({args.posterior} posterior)")
    if args.reliability_plot:
        plot_reliability_panels(_by_posterior({METHOD_LABELS[m]: by for m, by in everything.items()}),
                                args.reliability_plot, title="Reliability: built-in library")
    if args.match_plot:
        panels = [match_panel(METHOD_LABELS[m], r.localizer, study.queries, study.localizations(m), tolerance)
                  for m, r in study.methods.items()]
        plot_matches(panels, args.match_plot, title=f"Answers on the built-in library (tolerance {tolerance:g} m)")
    return 0


def run_evaluate(args) -> int:
    from visilab.files import write_text

    from ...localization import correctness, match_panel, plot_matches, plot_pr, plot_reliability_panels, summarize
    from ...localization.evaluation import DEFAULT_THRESHOLDS, format_metric, format_rows, format_table, unknown_map_images
    from ...localization.pipeline import METHOD_LABELS

    if args.model is None:
        return run_evaluate_default(args)
    if args.query_dir is None:
        raise ValueError("QUERY_DIR is needed with MODEL")

    localizer, queries = _localize(args)
    _check_evaluate_outputs(args, queries)
    if not queries.has_truth:
        raise ValueError(f"{queries.folder}: no poses.csv or matches.csv, nothing to evaluate against")
    if queries.positions is not None and localizer.place_positions_ is None:
        raise ValueError(f"{queries.folder} has poses.csv but the model {args.model} was trained without poses")
    # matches.csv names the correct map images itself: no distance is involved.
    tolerance = (localizer.tolerance if args.tolerance is None else args.tolerance) if queries.positions is not None else None
    if tolerance is None and args.tolerance is not None:
        _warn("evaluate", f"--tolerance is ignored: {queries.folder / 'matches.csv'} lists the correct map images")
    elif tolerance is not None and tolerance != localizer.tolerance:
        _warn("evaluate", f"judged at {tolerance:g} m, but {args.model} fitted p_here and its calibration at "
                          f"{localizer.tolerance:g} m (visilab train --tolerance)")
    if localizer.calibration_warning_ and args.posterior != Posterior.PAPER:  # the paper's is never fitted
        _warn("evaluate", f"{args.model}: {localizer.calibration_warning_}")
    # A model file written before frame names were stored has none to check against.
    unknown = [] if localizer.frame_names_ is None else unknown_map_images(localizer.frame_names_, queries)
    if unknown:
        _warn("evaluate", f"{queries.folder / 'matches.csv'}: {len(unknown)} row(s) name a map image that "
                          f"{args.model} was not trained on, so they can never be found: {format_rows(unknown)}")
    results, skipped = _run_queries(args, localizer, queries)
    correct, in_map = correctness(localizer, queries, results, tolerance)
    if not in_map.any():
        truth = f"within {tolerance:g} of" if tolerance is not None else "listed for"
        _warn("evaluate", f"no query has a place of {args.model} {truth} it, so nothing can be found: "
                          "is this the model of the map these queries were recorded against?")
    by = {p: summarize([getattr(r, f"p_{p}") for r in results], correct, in_map, args.thresholds or DEFAULT_THRESHOLDS)
          for p in Posterior}
    evaluation = by[args.posterior]
    method = localizer.method
    label = METHOD_LABELS[method]
    print(f"{label} on {queries.folder} ({evaluation.queries} queries, {len(localizer.place_names_)} places), "
          f"on the {args.posterior} posterior; {calibration_summary(localizer)}")
    print(format_table(evaluation.table))
    print(f"recall at 100% precision: {format_metric(evaluation.recall_at_100_precision)}")
    print(f"area under the PR curve:  {format_metric(evaluation.auc)}")
    print(f"top-1 correct:            {evaluation.top1:.4f}")
    print(f"calibration error (ECE):  {evaluation.ece:.4f} ({_eces(by)})")
    if args.json:
        payload = evaluation.as_dict(method=method, tolerance=tolerance, model=args.model,
                                     query_dir=str(queries.folder), skipped=skipped, posterior=args.posterior,
                                     ece_by_posterior={p: by[p].ece for p in Posterior},
                                     calibration_warning=localizer.calibration_warning_)
        write_text(args.json, json.dumps(payload, indent=2) + "\n")
    if args.plot:
        plot_pr({label: evaluation}, args.plot, title=f"{label} ({os.path.basename(args.model)}) on {queries.folder}")
    if args.reliability_plot:
        plot_reliability_panels(_by_posterior({label: by}), args.reliability_plot,
                                title=f"Reliability: {label} ({os.path.basename(args.model)})")
    if args.match_plot:
        plot_matches([match_panel(label, localizer, queries, results, tolerance)], args.match_plot,
                     title=f"{os.path.basename(args.model)} on {queries.folder} ("
                           + ("truth: matches.csv)" if tolerance is None else f"tolerance {tolerance:g})"))
    _report_skipped("evaluate", skipped)
    return 0
