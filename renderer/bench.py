"""The rendering lab's benchmark: frame time per technique, volume building, connectivity.

Techniques are measured round-robin (one frame of each in turn), so the noise of a
shared machine falls on all of them alike, and their ratios can be compared.
"""
from __future__ import annotations

import statistics
import time

import numpy as np
from tqdm import tqdm

from renderer.camera import preset_camera
from renderer.connectivity import PairwiseTimeout, build_connectivity, build_connectivity_pairwise
from renderer.mesh import torus
from renderer.passes import TECHNIQUES, VOLUME_TECHNIQUES
from renderer.scene import Scene
from renderer.shadow_renderer import RenderOptions, ShadowRenderer

CONNECTIVITY_PRECISIONS = (23, 71, 224, 708)  # 1,058 to 1,002,528 triangles
PAIRWISE_LIMIT_S = 10.0


def frame_times(ctx, size=(800, 600), frames: int = 120, warmup: int = 10, precision: int = 24) -> dict:
    """Median frame and volume-build milliseconds per technique, animated over ``frames`` frames."""
    scene = Scene(precision)
    renderer = ShadowRenderer(ctx, size)
    frame_ms = {t: [] for t in TECHNIQUES}
    build_ms = {t: [] for t in TECHNIQUES}
    try:
        for index in tqdm(range(warmup + frames), desc=f"frames at {size[0]}x{size[1]}", unit="frame", leave=False):
            state = scene.at(index / 30)
            camera = preset_camera("overview", scene, state)
            for technique in TECHNIQUES:
                frame = renderer.render(state, camera, RenderOptions(technique), read="none")
                if index >= warmup:
                    frame_ms[technique].append(frame.stats.frame_ms)
                    build_ms[technique].append(frame.stats.build_ms)
    finally:
        renderer.release()
    return {
        "frame_ms": {t: statistics.median(v) for t, v in frame_ms.items()},
        "build_ms": {t: statistics.median(v) for t, v in build_ms.items() if t in VOLUME_TECHNIQUES},
    }


def connectivity_times(precisions=CONNECTIVITY_PRECISIONS, pairwise_limit_s: float = PAIRWISE_LIMIT_S) -> dict:
    """Seconds to build connectivity by edge hashing, and by the thesis' pairwise loop.

    The pairwise method stops once it has run ``pairwise_limit_s``; from then on its
    time is reported as ``None``, with an estimate extrapolated from the part it did.
    """
    hashing, pairwise, pairwise_estimate = {}, {}, {}
    pairwise_gave_up = False
    for precision in tqdm(precisions, desc="connectivity", unit="mesh", leave=False):
        triangles = torus(1.0, 0.3, precision).triangles
        key = str(len(triangles))
        started = time.perf_counter()
        build_connectivity(triangles)
        hashing[key] = time.perf_counter() - started
        if pairwise_gave_up:
            pairwise[key] = None
            continue
        started = time.perf_counter()
        try:
            build_connectivity_pairwise(triangles, deadline=started + pairwise_limit_s)
            pairwise[key] = time.perf_counter() - started
        except PairwiseTimeout as timeout:
            pairwise[key], pairwise_gave_up = None, True
            if timeout.done > 0:
                pairwise_estimate[key] = (time.perf_counter() - started) / timeout.done
    return {"connectivity_s": hashing, "connectivity_pairwise_s": pairwise,
            "connectivity_pairwise_estimate_s": pairwise_estimate}


def run(ctx, size=(800, 600), frames: int = 120) -> dict:
    results = {"size": list(size), "frames": frames}
    results.update(frame_times(ctx, size, frames))
    results.update(connectivity_times())
    none = results["frame_ms"]["none"]
    results["ratios"] = {t: results["frame_ms"][t] / none for t in TECHNIQUES}
    results["renderer"] = ctx.info["GL_RENDERER"]
    return results


def table(results: dict) -> str:
    lines = [f"frame time at {results['size'][0]}x{results['size'][1]}, median of {results['frames']} frames "
             f"({results['renderer']})",
             f"{'technique':<10}{'frame ms':>10}{'x none':>8}{'volumes ms':>12}"]
    for technique in results["frame_ms"]:
        build = results["build_ms"].get(technique)
        lines.append(f"{technique:<10}{results['frame_ms'][technique]:>10.2f}{results['ratios'][technique]:>8.2f}"
                     f"{'' if build is None else f'{build:.2f}':>12}")
    lines += ["", "connectivity build", f"{'triangles':>10}{'hashing s':>12}{'pairwise s':>14}"]
    for key, seconds in results["connectivity_s"].items():
        pairwise = results["connectivity_pairwise_s"].get(key)
        estimate = results["connectivity_pairwise_estimate_s"].get(key)
        shown = f"{pairwise:.3f}" if pairwise is not None else (f"~{estimate:.0f} (est.)" if estimate else "skipped")
        lines.append(f"{int(key):>10}{seconds:>12.3f}{shown:>14}")
    ratios, largest = results["ratios"], max(results["connectivity_s"], key=int)
    lines += ["", "targets:",
              f"  zfail <= 4x none: {ratios['zfail']:.2f}x {'ok' if ratios['zfail'] <= 4 else 'MISSED'}",
              f"  auto <= zfail: {ratios['auto']:.2f}x vs {ratios['zfail']:.2f}x "
              f"{'ok' if ratios['auto'] <= ratios['zfail'] else 'MISSED'}",
              f"  connectivity of {int(largest):,} triangles <= 2 s: {results['connectivity_s'][largest]:.3f} s "
              f"{'ok' if results['connectivity_s'][largest] <= 2 else 'MISSED'}"]
    return "\n".join(lines)
