"""Small synthetic traversals for tests that must not depend on the shared data."""
from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np


def scene(seed: int, size=(160, 120)) -> np.ndarray:
    """A textured colour image (random rectangles and circles): plenty of SIFT keypoints."""
    rng = np.random.default_rng(seed)
    w, h = size
    image = np.full((h, w, 3), 128, dtype=np.uint8)
    for _ in range(40):
        colour = tuple(int(c) for c in rng.integers(0, 256, 3))
        x, y = int(rng.integers(0, w)), int(rng.integers(0, h))
        if rng.random() < 0.5:
            cv2.rectangle(image, (x, y), (x + int(rng.integers(5, 30)), y + int(rng.integers(5, 30))), colour, -1)
        else:
            cv2.circle(image, (x, y), int(rng.integers(3, 15)), colour, -1)
    return image


def write_traversal(folder: Path, seeds, names=None, truth: str | None = None, positions=None, matches=None) -> Path:
    """Write images (and a poses.csv or matches.csv) into ``folder``."""
    folder.mkdir(parents=True, exist_ok=True)
    names = names or [f"{i}.png" for i in range(len(seeds))]
    for name, seed in zip(names, seeds):
        cv2.imwrite(str(folder / name), scene(seed))
    if truth == "poses":
        rows = ["image,x,y"] + [f"{n},{x},{y}" for n, (x, y) in zip(names, positions)]
        (folder / "poses.csv").write_text("\n".join(rows) + "\n")
    elif truth == "matches":
        rows = ["query_image,map_image"] + [f"{q},{m}" for q, m in matches]
        (folder / "matches.csv").write_text("\n".join(rows) + "\n")
    return folder
