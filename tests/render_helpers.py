"""Checks the rendering tests share: pictures close to each other, shadows against the ray cast."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from visilab.renderer.camera import preset_camera
from visilab.renderer.options import RenderOptions
from visilab.renderer.raycast import boundary_mask, shadowed, unproject

MAX_MEAN_DIFFERENCE = 1.0  # grey levels, over all pixels and channels
MAX_CHANGED_SHARE = 0.002  # pixels whose largest channel difference exceeds 24 levels


def camera_of(scene, state, camera):
    """A preset camera by its name (``"overview"``, ``"inside"``), or the camera given."""
    return preset_camera(camera, scene, state) if isinstance(camera, str) else camera


def render(lab, t, camera, technique, **options):
    """The frame of ``lab`` (a scene and a renderer) at time ``t`` seen by ``camera`` (see :func:`camera_of`)."""
    scene, renderer = lab
    state = scene.at(t)
    return renderer.render(state, camera_of(scene, state, camera), RenderOptions(technique, **options))


def image_difference(actual: np.ndarray, expected: np.ndarray) -> tuple[float, float]:
    """(mean absolute difference, share of pixels off by more than 24 levels in some channel)."""
    assert actual.shape == expected.shape, f"shape {actual.shape} is not {expected.shape}"
    difference = np.abs(actual.astype(int) - expected.astype(int))
    return float(difference.mean()), float(np.mean(difference.max(axis=-1) > 24))


def assert_image_close(actual: np.ndarray, expected: np.ndarray, name: str = "image", failures: Path | None = None,
                       max_mean: float = MAX_MEAN_DIFFERENCE, max_changed: float = MAX_CHANGED_SHARE) -> None:
    """Fail unless two (H, W, 3) uint8 pictures are equal up to a few edge pixels; with
    ``failures``, write ``NAME.actual.png`` and an amplified ``NAME.diff.png`` there first."""
    mean, changed = image_difference(actual, expected)
    if mean <= max_mean and changed <= max_changed:
        return
    note = ""
    if failures is not None:
        from visilab.files import write_png

        difference = np.abs(actual.astype(int) - expected.astype(int))
        write_png(failures / f"{name}.actual.png", actual)
        write_png(failures / f"{name}.diff.png", np.clip(difference * 4, 0, 255).astype(np.uint8))
        note = f"; see {name}.actual.png and {name}.diff.png in {failures}"
    raise AssertionError(f"{name}: mean difference {mean:.2f} (max {max_mean}), {changed:.2%} of pixels changed "
                         f"(max {max_changed:.1%}){note}")


def shadow_verdicts(frame) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(the frame's shadow, the ray cast's, geometry) per pixel, each (H, W) bool, for a
    ``Frame`` or a loaded dump: the truth casts a ray from each visible surface point to
    the light against the occluder triangles."""
    get = frame.__getitem__ if isinstance(frame, dict) else frame.__getattribute__
    depth, shadow = get("depth"), get("shadow")
    geometry = depth < 1.0
    truth = np.zeros_like(geometry)
    truth[geometry] = shadowed(unproject(depth, get("view"), get("proj"))[geometry], get("light"), get("occluders"))
    return shadow, truth, geometry


def agreement(frame, off_truth_edges: bool = False, min_judged: float | None = 0.8) -> float:
    """Share of the judged pixels where the frame's shadow equals the ray cast's.

    Judged: geometry one pixel or more away from the frame's shadow boundary (and from
    the ray cast's, with ``off_truth_edges``: a shadow map resolves the outline to a
    texel). ``min_judged``: the share of the picture that must be judged for the
    answer to mean anything."""
    shadow, truth, geometry = shadow_verdicts(frame)
    judged = geometry & ~boundary_mask(shadow)
    if off_truth_edges:
        judged &= ~boundary_mask(truth)
    if min_judged is not None:
        assert judged.mean() > min_judged, "too few pixels judged for the test to mean anything"
    return float(np.mean(truth[judged] == shadow[judged]))
