"""Per-frame descriptors kept in the cache, so that training a folder again with other
parameters (words, theta_GIST, calibration, seed) reads them instead of computing them.

An entry is keyed by every image's bytes, the extractor's settings and whether GIST was
asked for; anything else changes nothing that is stored. It holds what
:func:`visilab.localization.pipeline.extract_frames` returns.
"""
from __future__ import annotations

import dataclasses
import hashlib
import os
import warnings
from pathlib import Path

import numpy as np

from visilab.files import digest_file
from visilab.npz import read_npz

from .features import FeatureExtractor
from .gist import DESCRIPTOR_SIZE, IMAGE_SIZE
from .synthetic.cache import CacheWarning, ensure_cached, invalidate

FORMAT = 2  # 2: descriptors that are whole numbers in 0..255 stored as bytes
FILE = "frames.npz"


def frames_key(paths, extractor: FeatureExtractor, with_gist: bool) -> dict:
    """What the cached frames of ``paths`` depend on."""
    digest = hashlib.blake2b(digest_size=16)
    for path in paths:
        digest.update(os.path.basename(os.fspath(path)).encode() + b"\0")
        try:
            digest_file(digest, path)
        except OSError:  # reading it is the extraction's to refuse (or skip), with its own message
            digest.update(b"\0unreadable\0")
    return {"format": FORMAT, "images": digest.hexdigest(), "count": len(paths),
            "extractor": dataclasses.asdict(extractor), "gist": bool(with_gist), "gist_size": IMAGE_SIZE}


def cached_frames(paths, extractor: FeatureExtractor, with_gist: bool, extract, *, skip_bad: bool = False):
    """The frames of image files ``paths``: from the cache, or ``extract(paths)`` once and kept.

    ``skip_bad`` is part of what is computed (the skipped files' messages are kept too)."""

    paths = [Path(p) for p in paths]
    key = frames_key(paths, extractor, with_gist) | {"skip_bad": bool(skip_bad)}
    made = {}

    def build(into: Path) -> None:
        made["frames"] = frames = extract(paths)
        counts = np.array([len(d) for d in frames.descriptors], np.int64)
        # As extracted: bytes for SIFT and ORB (compact_descriptors), float32 for SURF.
        kept = [d for d in frames.descriptors if len(d)]
        stacked = np.concatenate(kept) if kept else np.empty((0, extractor.dimension), np.uint8)
        np.savez(into / FILE, names=np.array(frames.names, dtype=str), counts=counts,
                 descriptors=stacked, skipped=np.array(frames.skipped, dtype=str),
                 gist=frames.gist if frames.gist is not None else np.empty((0, DESCRIPTOR_SIZE), np.float32))

    name = f"frames-{hashlib.blake2b(repr(sorted(key.items())).encode(), digest_size=12).hexdigest()}"
    entry = ensure_cached(name, build, key)
    if "frames" in made:
        return made["frames"]
    try:
        return _stored_frames(entry / FILE, with_gist)
    except ValueError as exc:  # a file corrupt inside, its size intact: built once more
        warnings.warn(f"cache entry {entry}: {exc}; rebuilding the entry", CacheWarning, stacklevel=2)
        invalidate(entry)
    entry = ensure_cached(name, build, key)
    return made["frames"] if "frames" in made else _stored_frames(entry / FILE, with_gist)


def _stored_frames(path: Path, with_gist: bool):
    """The frames a cache entry holds, checked (``ValueError`` naming ``path`` when they do not add up)."""
    from .pipeline import Frames

    try:
        stored = read_npz(path, ("names", "counts", "descriptors", "skipped", "gist"), what="visilab frame cache")
    except OSError as exc:
        raise ValueError(str(exc)) from None
    names, counts = [str(n) for n in stored["names"].reshape(-1)], stored["counts"]
    if (counts.ndim != 1 or counts.dtype.kind not in "iu" or len(names) != len(counts) or (counts < 0).any()
            or int(counts.sum()) != len(stored["descriptors"])):
        raise ValueError(f"{path}: the cached frames do not add up")
    descriptors = np.split(stored["descriptors"], np.cumsum(counts)[:-1]) if len(counts) else []
    gist = stored["gist"] if with_gist else None
    if gist is not None and len(gist) != len(names):
        raise ValueError(f"{path}: {len(gist)} GIST rows for {len(names)} frames")
    return Frames(names, list(descriptors), gist, [str(s) for s in stored["skipped"].reshape(-1)])
