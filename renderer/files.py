"""Writing results without ever leaving half a file: temporary file, then rename."""
from __future__ import annotations

import os
import tempfile
from pathlib import Path

import cv2
import numpy as np

_UMASK = os.umask(0)
os.umask(_UMASK)


def write_atomically(path, data: bytes) -> None:
    """Write ``data`` to ``path`` through a temporary file in the same folder."""
    path = Path(path)
    descriptor, temporary = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        os.chmod(temporary, 0o666 & ~_UMASK)  # as open() would make it, not mkstemp's 0600
        with os.fdopen(descriptor, "wb") as handle:
            handle.write(data)
        os.replace(temporary, path)
    except BaseException:
        os.unlink(temporary)
        raise


def write_png(path, rgb: np.ndarray) -> None:
    """Save an (H, W, 3) uint8 RGB image, top row first."""
    ok, encoded = cv2.imencode(".png", np.ascontiguousarray(rgb[:, :, ::-1]))
    if not ok:
        raise OSError(f"could not encode {path} as PNG")
    write_atomically(path, encoded.tobytes())


def read_png(path) -> np.ndarray:
    """Load a PNG as (H, W, 3) uint8 RGB; a clear error for a missing or broken file."""
    image = cv2.imread(str(path), cv2.IMREAD_COLOR)
    if image is None:
        raise OSError(f"{path}: not a readable image")
    return image[:, :, ::-1]
