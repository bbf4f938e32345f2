"""The rendering lab's benchmark: frame time per technique, volume building, fill, connectivity.

Techniques are measured round-robin (one frame of each in turn), so the noise of a
shared machine falls on all of them alike, and their ratios can be compared.
"""
from __future__ import annotations

import statistics
import time

import moderngl
import numpy as np
from tqdm import tqdm

from . import gl_stencil
from .camera import Camera, preset_camera
from .connectivity import PairwiseTimeout, build_connectivity, build_connectivity_pairwise
from .mesh import torus
from .options import TECHNIQUES, VOLUME_TECHNIQUES, RenderOptions, Technique, VolumeBuilder
from .passes import Cull, DepthFunc, Draws, Pass
from .scene import Scene, SceneState
from .shadow_renderer import BACKGROUND, ShadowRenderer
from .shadow_volume import NEAR_CAP_OFFSET
from .techniques import UNSEEN, FrameWork, build_volumes, choose_methods, volume_scissors

CONNECTIVITY_PRECISIONS = (23, 71, 224, 708)  # 1,058 to 1,002,528 triangles
PAIRWISE_LIMIT_S = 10.0
# Shadow-map settings measured beside the default one: (texels a face, PCF kernel).
SHADOWMAP_SWEEP = ((256, 1), (512, 3), (1024, 1), (1024, 3))


def frame_times(ctx, size=(800, 600), frames: int = 120, warmup: int = 10, precision: int = 24) -> dict:
    """Median frame and volume-build milliseconds per technique, animated over ``frames`` frames.

    Every technique is measured with the CPU volume builder (``frame_ms``), the volume
    techniques again with the GPU one (``frame_ms_gpu_volumes``), round-robin. Per
    frame also: the CPU builder's time (``build_ms``), the geometry shader's time with
    the rasteriser off (``volume_build_ms["gpu"]``), and the fragments the volume
    passes rasterise (``fill_pixels``).
    """
    scene = Scene(precision)
    renderer = ShadowRenderer(ctx, size)
    # One renderer per shadow-map setting of the sweep: a renderer reallocates its map
    # when the size changes, and that must not be timed as part of a frame.
    sweep_renderers = {sweep: ShadowRenderer(ctx, size) for sweep in SHADOWMAP_SWEEP}
    runs = [(t, "cpu") for t in TECHNIQUES] + [(t, "gpu") for t in VOLUME_TECHNIQUES] + \
        [(t, "scissor") for t in VOLUME_TECHNIQUES] + [("shadowmap", sweep) for sweep in SHADOWMAP_SWEEP]
    frame_ms = {run: [] for run in runs}
    build_ms = {t: [] for t in VOLUME_TECHNIQUES}
    gpu_build_ms, fill = [], {(t, s): [] for t in VOLUME_TECHNIQUES for s in (False, True)}
    try:
        for index in tqdm(range(warmup + frames), desc=f"frames at {size[0]}x{size[1]}", unit="frame", leave=False):
            state = scene.at(index / 30)
            camera = preset_camera("overview", scene, state)
            for technique, volumes in runs:
                if isinstance(volumes, tuple):  # a shadow-map setting of the sweep
                    options = RenderOptions(technique, shadowmap_size=volumes[0], pcf=volumes[1])
                    frame = sweep_renderers[volumes].render(state, camera, options, read="none")
                elif volumes == "scissor":  # CPU volumes, each drawn in its scissor rectangle
                    frame = renderer.render(state, camera, RenderOptions(technique, scissor=True), read="none")
                else:
                    frame = renderer.render(state, camera, RenderOptions(technique, volumes=volumes), read="none")
                if index >= warmup:
                    frame_ms[technique, volumes].append(frame.stats.frame_ms)
                    if volumes == "cpu" and technique in build_ms:
                        build_ms[technique].append(frame.stats.build_ms)
            if index >= warmup:
                gpu_build_ms.append(gpu_volume_build_ms(renderer, state))
                if (index - warmup) % 10 == 0:  # the fill changes slowly; every tenth frame is plenty
                    for technique, scissor in fill:
                        fill[technique, scissor].append(volume_fill(renderer, state, camera,
                                                                    RenderOptions(technique, scissor=scissor)))
    finally:
        renderer.release()
        for other in sweep_renderers.values():
            other.release()
    median = statistics.median
    return {
        "frame_ms": {t: median(frame_ms[t, "cpu"]) for t in TECHNIQUES},
        "frame_ms_gpu_volumes": {t: median(frame_ms[t, "gpu"]) for t in VOLUME_TECHNIQUES},
        "frame_ms_shadowmap": {f"{size}/pcf{pcf}": median(frame_ms["shadowmap", (size, pcf)])
                               for size, pcf in SHADOWMAP_SWEEP},
        "build_ms": {t: median(v) for t, v in build_ms.items()},
        "volume_build_ms": {"cpu": median(build_ms["zfail"]), "gpu": median(gpu_build_ms)},
        "frame_ms_scissor": {t: median(frame_ms[t, "scissor"]) for t in VOLUME_TECHNIQUES},
        "fill_pixels": {t: int(median(v)) for (t, scissor), v in fill.items() if not scissor},
        "fill_pixels_scissor": {t: int(median(v)) for (t, scissor), v in fill.items() if scissor},
        "shadowmap": {"size": RenderOptions().shadowmap_size, "pcf": RenderOptions().pcf},
    }


def volume_fill(renderer: ShadowRenderer, state: SceneState, camera: Camera, options: RenderOptions) -> int:
    """Fragments the volume pass(es) of this frame rasterise (depth test off: all of them).

    The fill rate is what shadow volumes cost: their sides and caps are large and
    drawn into every pixel they cover, whatever is in front. 0 for none/shadowmap.
    """
    ctx = renderer.ctx
    aspect = renderer.size[0] / renderer.size[1]
    methods = choose_methods(options.technique, state, camera, aspect)
    if not methods:
        return 0
    view_proj = (camera.projection(aspect, options.depth_clamp) @ camera.view()).astype(np.float32)
    work = FrameWork(state, camera, options, view_proj, methods, volumes=build_volumes(state, methods, options.caps),
                     size=renderer.size)
    if options.scissor:
        work.scissors = volume_scissors(state, camera, view_proj, renderer.size, options.depth_clamp)
    volumes = renderer.volume_technique.builders[VolumeBuilder.CPU]
    volumes.upload(work.volumes)
    renderer.target.clear(BACKGROUND)
    # Every volume, as the overlay draws them, with the depth test passing everything.
    gl_stencil.apply(ctx, renderer.target.fbo, Pass("fill", Draws.VOLUME_OVERLAY, "count the volumes' fragments",
                                                    color_write=False, depth_write=False, depth_func=DepthFunc.ALWAYS,
                                                    cull=Cull.NONE, depth_clamp=options.depth_clamp))
    renderer.flat_program["u_view_proj"].write(view_proj.T.copy())
    query = ctx.query(samples=True)
    with query:
        for method in set(methods.values()):  # as the count pass draws them: each in its scissor
            volumes.count(work, method)
    gl_stencil.reset(ctx)
    return int(query.samples)


def gpu_volume_build_ms(renderer: ShadowRenderer, state: SceneState, caps: bool = True) -> float:
    """Milliseconds the geometry shader takes to build every occluder's volume with
    the rasteriser off (the building alone, no fill): wall time to ``ctx.finish()``;
    llvmpipe's time queries answer 0 or 2**32 ns here, so they are not used."""
    ctx = renderer.ctx
    volumes = renderer.volume_technique.builders[VolumeBuilder.GPU]
    volumes.bind(state, renderer.scene_buffer.draws(state))
    renderer.target.fbo.use()  # a complete framebuffer, though nothing reaches it
    volumes.program["u_view_proj"].write(np.eye(4, dtype=np.float32).tobytes())
    volumes.program["u_light"].value = tuple(state.light)
    volumes.program["u_offset"].value = NEAR_CAP_OFFSET
    ctx.enable_only(moderngl.RASTERIZER_DISCARD)
    ctx.finish()
    started = time.perf_counter()
    volumes.draw(state, {o.name: Technique.ZFAIL if caps else Technique.ZPASS for o in state.occluders}, caps, UNSEEN)
    ctx.finish()
    wall_ms = (time.perf_counter() - started) * 1e3
    ctx.enable_only(moderngl.NOTHING)
    return wall_ms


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
    results["ratios_gpu_volumes"] = {t: ms / none for t, ms in results["frame_ms_gpu_volumes"].items()}
    results["ratios_scissor"] = {t: ms / none for t, ms in results["frame_ms_scissor"].items()}
    results["ratios_shadowmap"] = {key: ms / none for key, ms in results["frame_ms_shadowmap"].items()}
    results["renderer"] = ctx.info["GL_RENDERER"]
    return results


def table(results: dict) -> str:
    pixels = results["size"][0] * results["size"][1]
    gpu = results.get("frame_ms_gpu_volumes", {})
    lines = [f"frame time at {results['size'][0]}x{results['size'][1]}, median of {results['frames']} frames "
             f"({results['renderer']})",
             f"{'technique':<10}{'frame ms':>10}{'x none':>8}{'volumes ms':>12}{'gpu vol. ms':>13}{'x none':>8}"
             f"{'fill px':>11}{'x screen':>10}"]
    for technique in results["frame_ms"]:
        build = results["build_ms"].get(technique)
        fill = results.get("fill_pixels", {}).get(technique)
        row = (f"{technique:<10}{results['frame_ms'][technique]:>10.2f}{results['ratios'][technique]:>8.2f}"
               f"{'' if build is None else f'{build:.2f}':>12}")
        if technique in gpu:
            row += f"{gpu[technique]:>13.2f}{results['ratios_gpu_volumes'][technique]:>8.2f}"
        else:
            row += f"{'':>13}{'':>8}"
        if fill is not None:
            row += f"{fill:>11,}{fill / pixels:>10.2f}"
        lines.append(row)
    for technique, ms in results.get("frame_ms_scissor", {}).items():
        fill = results["fill_pixels_scissor"][technique]
        lines.append(f"{technique + ' sc.':<10}{ms:>10.2f}{results['ratios_scissor'][technique]:>8.2f}{'':>12}{'':>13}"
                     f"{'':>8}{fill:>11,}{fill / pixels:>10.2f}")
    if "frame_ms_scissor" in results:
        lines += ["", "sc.: each volume drawn in its scissor rectangle only (--scissor); the counts are the same"]
    if "volume_build_ms" in results:
        built = results["volume_build_ms"]
        lines += ["", f"volume building per frame (every caster, z-fail with caps): CPU numpy {built['cpu']:.2f} ms, "
                      f"GPU geometry shader {built['gpu']:.2f} ms (rasteriser off)"]
    if "shadowmap" in results:
        lines.append(f"shadow map: {results['shadowmap']['size']} texels a face, PCF {results['shadowmap']['pcf']}x"
                     f"{results['shadowmap']['pcf']}")
    if "frame_ms_shadowmap" in results:
        lines += ["", f"{'shadow map':<14}{'frame ms':>10}{'x none':>8}"]
        for key, ms in results["frame_ms_shadowmap"].items():
            lines.append(f"{key:<14}{ms:>10.2f}{results['ratios_shadowmap'][key]:>8.2f}")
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
              f"{'ok' if ratios['auto'] <= ratios['zfail'] else 'MISSED'}"]
    if "ratios_scissor" in results:
        best = min(ratios["zfail"], results["ratios_scissor"]["zfail"])
        lines.append(f"  zfail <= 2x none (with or without the scissor): {best:.2f}x {'ok' if best <= 2 else 'MISSED'}")
    if "shadowmap" in ratios:
        line = f"  shadowmap <= 2x none: {ratios['shadowmap']:.2f}x {'ok' if ratios['shadowmap'] <= 2 else 'MISSED'}"
        meeting = [key for key, ratio in results.get("ratios_shadowmap", {}).items() if ratio <= 2]
        if ratios["shadowmap"] > 2 and meeting:
            line += f" at the default map (met at {', '.join(meeting)})"
        lines.append(line)
    lines.append(f"  connectivity of {int(largest):,} triangles <= 2 s: {results['connectivity_s'][largest]:.3f} s "
                 f"{'ok' if results['connectivity_s'][largest] <= 2 else 'MISSED'}")
    return "\n".join(lines)
