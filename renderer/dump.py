"""The ``--dump`` file: one .npz with everything needed to check a frame offline."""
from __future__ import annotations

import io
import zipfile

import numpy as np

from visilab.files import write_bytes

from .shadow_renderer import Frame

DUMP_FIELDS = ("color", "depth", "stencil", "shadow", "view", "proj", "light", "occluders", "technique", "caps")


def write_dump(path, frame: Frame, color: np.ndarray | None = None) -> None:
    """Write ``frame`` (and the picture actually saved, if given as ``color``) to ``path``."""
    write_bytes(path, dump_bytes(frame, color))


def dump_bytes(frame: Frame, color: np.ndarray | None = None) -> bytes:
    """The bytes of the dump file of ``frame`` (see :func:`write_dump`)."""
    buffer = io.BytesIO()
    np.savez_compressed(
        buffer,
        color=np.ascontiguousarray(frame.color if color is None else color, dtype=np.uint8),
        depth=frame.depth.astype(np.float32),
        stencil=frame.stencil.astype(np.uint8),
        shadow=frame.shadow,
        view=frame.view.astype(np.float64),
        proj=frame.proj.astype(np.float64),
        light=np.asarray(frame.light, np.float64),
        occluders=frame.occluders.astype(np.float64),
        technique=np.array(frame.technique),
        caps=np.array(bool(frame.caps)),
    )
    return buffer.getvalue()


def load_dump(path) -> dict:
    """Read a dump back, checking every field's presence, dtype and shape."""
    try:
        with np.load(path, allow_pickle=False) as data:
            fields = {name: data[name] for name in data.files}
    except (OSError, ValueError, zipfile.BadZipFile) as exc:
        raise ValueError(f"{path}: not a visilab frame dump ({exc})") from None
    missing = [name for name in DUMP_FIELDS if name not in fields]
    if missing:
        raise ValueError(f"{path}: missing fields {', '.join(missing)}")
    height, width = fields["depth"].shape if fields["depth"].ndim == 2 else (-1, -1)
    expected = {
        "color": ((height, width, 3), np.uint8), "depth": ((height, width), np.float32),
        "stencil": ((height, width), np.uint8), "shadow": ((height, width), np.bool_),
        "view": ((4, 4), np.float64), "proj": ((4, 4), np.float64), "light": ((3,), np.float64),
    }
    for name, (shape, dtype) in expected.items():
        if fields[name].shape != shape or fields[name].dtype != dtype:
            raise ValueError(f"{path}: {name} should be {dtype.__name__}{shape}, "
                             f"got {fields[name].dtype}{fields[name].shape}")
    if fields["occluders"].ndim != 3 or fields["occluders"].shape[1:] != (3, 3):
        raise ValueError(f"{path}: occluders should have shape (M, 3, 3), got {fields['occluders'].shape}")
    fields["technique"], fields["caps"] = str(fields["technique"]), bool(fields["caps"])
    return fields
