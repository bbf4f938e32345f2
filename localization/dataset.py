"""Traversals on disk: a folder of images plus optional ground truth.

Format (see README, "Traversal format"):

- images ``*.png``, ``*.jpg``, ``*.jpeg``, ``*.bmp`` (any case) directly in the folder,
  ordered by natural sort of their file names (``2.jpg`` before ``10.jpg``);
- ``poses.csv``: header ``image,x,y`` plus optional ``z`` and ``heading`` (degrees)
  columns, one row per image, metres; or
- ``matches.csv``: header ``query_image,map_image``; one row per correct map image of a
  query (several rows for several correct images); a row with an empty ``map_image``
  says the query's place is not in the map. Every image of the folder needs a row.
- anything else (``metadata.json``, sub-folders) is ignored.
"""
from __future__ import annotations

import csv
import io
import math
import os
import re
import warnings
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from visilab.files import read_image  # one reader for every image, named in this module's API

__all__ = ["Traversal", "load_traversal", "read_image", "natural_key", "IMAGE_SUFFIXES", "BrokenLinkWarning"]

IMAGE_SUFFIXES = (".png", ".jpg", ".jpeg", ".bmp")


class BrokenLinkWarning(UserWarning):
    """An image name in a traversal folder is a link to nothing, so it is left out."""


def natural_key(name: str):
    """Sort key that orders digit runs by value: ``2.jpg`` < ``10.jpg``."""
    return [(0, int(part), "") if part.isdigit() else (1, 0, part.lower())
            for part in re.split(r"(\d+)", name) if part]


@dataclass
class Traversal:
    """One traversal: its images in order and what is known about them.

    Attributes
    ----------
    folder : Path
    names : list of str
        Image file names relative to ``folder``, in natural order.
    positions : ndarray of shape (N, 3) or None
        x, y, z in metres (z = 0 when the column is absent), from ``poses.csv``.
    headings : ndarray of shape (N,) or None
        Degrees, when ``poses.csv`` has a ``heading`` column.
    matches : dict of str to frozenset of str, or None
        From ``matches.csv``: image name -> names of the correct map images (empty when
        its place is not in the map).
    """

    folder: Path
    names: list[str]
    positions: np.ndarray | None = None
    headings: np.ndarray | None = None
    matches: dict[str, frozenset[str]] | None = field(default=None)

    @property
    def paths(self) -> list[Path]:
        return [self.folder / n for n in self.names]

    def path(self, index: int) -> Path:
        """Frame ``index``'s file (``paths[index]`` without building them all)."""
        return self.folder / self.names[index]

    @property
    def has_truth(self) -> bool:
        return self.positions is not None or self.matches is not None

    def __len__(self) -> int:
        return len(self.names)


def load_traversal(folder) -> Traversal:
    """Read and validate a traversal folder.

    Raises
    ------
    ValueError
        Naming the file (and row) for: no images, both or malformed truth files,
        duplicate or unknown rows, non-finite values, images without truth.
    OSError
        When the folder cannot be read.
    """
    folder = Path(folder)
    if not folder.is_dir():
        raise OSError(f"{folder}: not a folder")
    entries = [e for e in os.scandir(folder) if e.name.lower().endswith(IMAGE_SUFFIXES)]
    names = sorted((e.name for e in entries if e.is_file()), key=natural_key)
    for entry in entries:
        if entry.is_symlink() and not os.path.exists(entry.path):  # a user would otherwise miss a frame unawares
            warnings.warn(f"{entry.path}: a broken link, not read (it points to {os.readlink(entry.path)})",
                          BrokenLinkWarning, stacklevel=2)
    if not names:
        raise ValueError(f"{folder}: no images (.png, .jpg, .jpeg, .bmp) in this folder")
    poses, matches = folder / "poses.csv", folder / "matches.csv"
    if poses.exists() and matches.exists():
        raise ValueError(f"{folder}: has both poses.csv and matches.csv; keep one")
    traversal = Traversal(folder=folder, names=names)
    if poses.exists():
        traversal.positions, traversal.headings = _read_poses(poses, names)
    elif matches.exists():
        traversal.matches = _read_matches(matches, names)
    return traversal


def _rows(path: Path, required: list[str], optional: list[str]):
    try:
        text = path.read_text(encoding="utf-8-sig")
    except OSError as exc:
        raise OSError(f"{path}: cannot read: {exc.strerror or exc}") from None
    except UnicodeDecodeError as exc:
        raise ValueError(f"{path}: not UTF-8 text (byte {exc.start}); save it as UTF-8 CSV") from None
    with io.StringIO(text, newline="") as fh:
        reader = csv.reader(fh)
        header = next(reader, None)
        if header is None:
            raise ValueError(f"{path}: empty file; expected the header {','.join(required)}")
        header = [h.strip() for h in header]
        missing = [c for c in required if c not in header]
        unknown = [c for c in header if c not in required + optional]
        if missing or unknown or len(set(header)) != len(header):
            raise ValueError(
                f"{path}: header must be {','.join(required)}"
                + (f" with optional {','.join(optional)}" if optional else "")
                + f", got {','.join(header)}"
            )
        for line, row in enumerate(reader, start=2):
            if not row or all(not c.strip() for c in row):
                continue
            if len(row) != len(header):
                raise ValueError(f"{path}, row {line}: expected {len(header)} values, got {len(row)}")
            yield line, dict(zip(header, (c.strip() for c in row)))


def _read_poses(path: Path, names: list[str]):
    known = set(names)
    pos, head = {}, {}
    has_heading = False
    for line, row in _rows(path, ["image", "x", "y"], ["z", "heading"]):
        image = row["image"]
        if image not in known:
            raise ValueError(f"{path}, row {line}: image {image!r} is not in {path.parent}")
        if image in pos:
            raise ValueError(f"{path}, row {line}: duplicate row for image {image!r}")
        values = []
        for col in ("x", "y", "z"):
            text = row[col] if col in row else "0"
            try:
                v = float(text)
            except ValueError:
                raise ValueError(f"{path}, row {line}: {col} = {text!r} is not a number") from None
            if not math.isfinite(v):
                raise ValueError(f"{path}, row {line}: {col} = {text!r} is not finite")
            values.append(v)
        pos[image] = values
        if "heading" in row:
            has_heading = True
            try:
                h = float(row["heading"])
            except ValueError:
                raise ValueError(f"{path}, row {line}: heading = {row['heading']!r} is not a number") from None
            if not math.isfinite(h):
                raise ValueError(f"{path}, row {line}: heading = {row['heading']!r} is not finite")
            head[image] = h
    missing = [n for n in names if n not in pos]
    if missing:
        raise ValueError(f"{path}: no pose for {len(missing)} image(s), first {missing[0]!r}")
    positions = np.array([pos[n] for n in names], dtype=np.float64)
    headings = np.array([head[n] for n in names]) if has_heading else None
    return positions, headings


def _read_matches(path: Path, names: list[str]):
    known = set(names)
    result: dict[str, set[str]] = {}
    seen = set()
    for line, row in _rows(path, ["query_image", "map_image"], []):
        query, target = row["query_image"], row["map_image"]
        if query not in known:
            raise ValueError(f"{path}, row {line}: query image {query!r} is not in {path.parent}")
        if (query, target) in seen:
            raise ValueError(f"{path}, row {line}: duplicate row {query},{target}")
        seen.add((query, target))
        targets = result.setdefault(query, set())
        if target:
            targets.add(target)
    missing = [n for n in names if n not in result]
    if missing:
        raise ValueError(
            f"{path}: no row for {len(missing)} image(s), first {missing[0]!r} "
            "(give it a row with an empty map_image if its place is not in the map)"
        )
    return {q: frozenset(t) for q, t in result.items()}
