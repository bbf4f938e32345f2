"""Write (and read back) the synthetic dataset in visilab's traversal format.

A traversal folder holds ``000000.png``, ``000001.png``... (natural sort = frame
order), ``poses.csv`` with the header ``image,x,y,z,heading`` (metres, degrees
counter-clockwise from +x; ``image`` relative to the folder) and ``metadata.json``.
A dataset folder holds ``map/``, ``query/`` and a top-level ``metadata.json``.

Every file is written to a temporary name in its folder and renamed into place, and
a dataset is built in a hidden sibling folder renamed to its final name only when
complete, so an interrupted run never leaves a folder that looks finished.
"""
from __future__ import annotations

import csv
import io
import json
import os
import shutil
import tempfile
from collections.abc import Callable
from pathlib import Path

import cv2
import numpy as np

from visilab.files import building_folder, temporary_prefix, write_bytes, write_text

from .config import GENERATOR_VERSION, TRAVERSALS, SynthConfig, _traversal
from .motion import KINDS
from .render import LibraryRenderer
from .route import POSE_DECIMALS, route_length
from .scene import Scene, build_scenes

Progress = Callable[[int, int], None]  # (frames done, frames in total)
OnFrame = Callable[[str, str, np.ndarray], None]  # (traversal, file name, the BGR image its PNG holds)
FORMAT = "visilab-traversal"
DATASET_FORMAT = "visilab-synthetic-dataset"
FORMAT_VERSION = 1
POSES_HEADER = ("image", "x", "y", "z", "heading")
PNG_OPTIONS = [cv2.IMWRITE_PNG_COMPRESSION, 1]


def image_name(index: int) -> str:
    return f"{index:06d}.png"


def write_dataset(out, config: SynthConfig, progress: Progress | None = None, *, overwrite: bool = False) -> Path:
    """Render both traversals of ``config`` into ``out`` (``out/map``, ``out/query``,
    ``out/metadata.json``), atomically: ``out`` appears only once complete.

    Raises ``ValueError`` when ``out`` exists (unless ``overwrite``) or is a file, and
    ``OSError`` when its parent folder is missing or not writable.
    """
    out = check_output(out, overwrite)
    parent = out.absolute().parent
    with building_folder(out) as tmp:
        write_dataset_into(tmp, config, progress)
        if out.exists():
            old = Path(tempfile.mkdtemp(prefix=temporary_prefix(out.name) + "old-", dir=parent))
            os.replace(out, old / out.name)
            shutil.rmtree(old)
        os.replace(tmp, out)
    return out


def check_output(out, overwrite: bool = False, hint: str = "remove it, or overwrite") -> Path:
    """Check, before any work, that a dataset can be written to ``out``."""
    out = Path(out)
    if out.exists() and not out.is_dir():
        raise ValueError(f"{out} exists and is not a folder")
    here = Path.cwd().resolve()
    if out.exists() and (out.resolve() == here or out.resolve() in here.parents):
        # It is replaced as a whole, and the folder we stand in cannot be: write beside it.
        raise ValueError(f"{out} is or contains the working directory; write the dataset to another folder")
    if out.exists() and not overwrite and any(out.iterdir()):
        raise ValueError(f"{out} already exists and is not empty ({hint})")
    parent = out.absolute().parent
    if not parent.is_dir():
        raise OSError(f"cannot write {out}: folder {parent} does not exist")
    if not os.access(parent, os.W_OK):
        raise OSError(f"cannot write {out}: folder {parent} is not writable")
    return out


def write_dataset_into(folder, config: SynthConfig, progress: Progress | None = None,
                       on_frame: OnFrame | None = None) -> None:
    """Render both traversals into the existing, empty ``folder`` (not atomic as a whole:
    :func:`write_dataset` and the cache wrap it). The top-level metadata comes last.
    ``on_frame`` sees every frame as it is written (to describe it without reading it back)."""
    folder = Path(folder)
    total = config.frames * len(TRAVERSALS)
    if progress is not None:
        progress(0, total)  # before the scene is built (about a second), so a bar shows at once
    scenes = build_scenes(config)
    done = 0
    for name in TRAVERSALS:
        def step(k, _frames, offset=done):
            if progress is not None:
                progress(offset + k, total)

        write_traversal(folder / name, scenes[name], config, step, on_frame)
        done += config.frames
    meta = {
        "format": DATASET_FORMAT,
        "format_version": FORMAT_VERSION,
        "generator": "visilab synthetic library",
        "generator_version": GENERATOR_VERSION,
        "seed": config.seed,
        "frames": config.frames,
        "size": list(config.size),
        "traversals": {name: name for name in TRAVERSALS},
        "route_length_m": round(route_length(scenes["map"].layout), 4),
        "config": config.to_dict(),
    }
    write_text(folder / "metadata.json", json.dumps(meta, indent=2) + "\n")


def write_traversal(folder, scene: Scene, config: SynthConfig, progress: Progress | None = None,
                    on_frame: OnFrame | None = None) -> None:
    """Render ``scene``'s poses into ``folder`` (created): images, ``poses.csv``, ``metadata.json``."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    with LibraryRenderer(scene, config.size) as renderer:
        for i, pose in enumerate(scene.poses):
            bgr = np.ascontiguousarray(renderer.render(pose)[:, :, ::-1])
            ok, png = cv2.imencode(".png", bgr, PNG_OPTIONS)
            if not ok:
                raise OSError(f"could not encode frame {i} as PNG")
            write_bytes(folder / image_name(i), png.tobytes())
            if on_frame is not None:
                on_frame(scene.traversal, image_name(i), bgr)
            if progress is not None:
                progress(i + 1, len(scene.poses))
    write_text(folder / "poses.csv", poses_csv(scene.poses))
    write_text(folder / "metadata.json", json.dumps(traversal_metadata(scene, config), indent=2) + "\n")


def traversal_metadata(scene: Scene, config: SynthConfig) -> dict:
    q = config.query
    is_query = scene.traversal == "query"
    steps = np.hypot(*np.diff(scene.poses[:, :2], axis=0).T)
    return {
        "format": FORMAT,
        "format_version": FORMAT_VERSION,
        "generator": "visilab synthetic library",
        "generator_version": GENERATOR_VERSION,
        "traversal": scene.traversal,
        "seed": config.seed,
        "frames": int(len(scene.poses)),
        "size": list(config.size),
        "images": "NNNNNN.png, numbered from 000000 in route order",
        "poses": "poses.csv: image,x,y,z,heading; metres, heading in degrees counter-clockwise from +x, z up",
        "mean_step_m": round(float(steps.mean()), 4),
        "camera": config.camera.to_dict(),
        "lighting": config.lighting(scene.traversal).to_dict(),
        "lights_off": [int(k) for k in scene.lights_off],
        "offsets": {
            "lateral_m": q.lateral_offset if is_query else 0.0,
            "heading_amplitude_deg": q.heading_offset_deg if is_query else 0.0,
            "heading_period_m": q.heading_period_m if is_query else 0.0,
            "phase": q.phase if is_query else 0.0,
        },
        "moved_objects": list(scene.moved),
        "motion": motion_runs(scene.motion),
        "config": config.to_dict(),
    }


def motion_runs(kinds: np.ndarray) -> list[dict]:
    """What the robot does, as runs of frames: ``[{"kind": "stop", "first": 40, "last": 52}, ...]``."""
    kinds = np.asarray(kinds)
    starts = np.flatnonzero(np.concatenate([[True], kinds[1:] != kinds[:-1]]))
    ends = np.concatenate([starts[1:], [len(kinds)]]) - 1
    return [{"kind": KINDS[kinds[a]], "first": int(a), "last": int(b)} for a, b in zip(starts, ends)]


def motion_of(meta: dict) -> np.ndarray:
    """Per-frame motion kinds (strings) of a traversal's metadata (see :func:`motion_runs`)."""
    kinds = np.empty(int(meta["frames"]), dtype=object)
    for run in meta.get("motion", []):
        kinds[run["first"]:run["last"] + 1] = run["kind"]
    return kinds


def poses_csv(poses: np.ndarray) -> str:
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(POSES_HEADER)
    for i, pose in enumerate(poses):
        writer.writerow([image_name(i)] + [f"{v:.{d}f}" for v, d in zip(pose, POSE_DECIMALS)])
    return buffer.getvalue()


def read_poses(folder) -> tuple[list[str], np.ndarray]:
    """The image names and (N, 4) poses of a traversal folder's ``poses.csv``."""
    path = Path(folder) / "poses.csv"
    with open(path, newline="", encoding="utf-8") as f:
        rows = list(csv.reader(f))
    if not rows or tuple(rows[0]) != POSES_HEADER:
        raise ValueError(f"{path}: the header must be {','.join(POSES_HEADER)}")
    try:
        poses = np.array([[float(v) for v in row[1:]] for row in rows[1:]], dtype=float).reshape(-1, 4)
    except ValueError as exc:
        raise ValueError(f"{path}: {exc}") from None
    return [row[0] for row in rows[1:]], poses


def read_metadata(folder) -> dict:
    path = Path(folder) / "metadata.json"
    with open(path, encoding="utf-8") as f:
        return json.load(f)


def config_from_metadata(meta: dict) -> SynthConfig:
    """The :class:`SynthConfig` a dataset or traversal was rendered with."""
    if meta.get("generator_version") != GENERATOR_VERSION:
        raise ValueError(f"the data was made by generator version {meta.get('generator_version')}, "
                         f"this visilab renders version {GENERATOR_VERSION}")
    return SynthConfig.from_dict(meta["config"])


def render_poses(config: SynthConfig, traversal: str, poses) -> list[np.ndarray]:
    """Render ``traversal``'s scene of ``config`` from arbitrary poses (for re-rendering a stored frame)."""
    scene = build_scenes(config, (_traversal(traversal),))[traversal]
    with LibraryRenderer(scene, config.size) as renderer:
        return [renderer.render(p) for p in np.asarray(poses, float).reshape(-1, 4)]
