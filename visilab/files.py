"""Writing files whole or not at all: the one writer every part of visilab uses.

- A regular file, or one that does not exist yet, is written to a hidden temporary
  file beside it (``.NAME.XXXXXXXX.tmp``) and renamed over it in one step: a reader
  sees the old file or the new one, never half of either.
- What is not a regular file is written through, never replaced: a device
  (``/dev/null``, ``/dev/full``), a FIFO, and, for a symlink, the file it points to (that
  file is replaced as above; the link stays a link).
- Refused with one line naming the file: a folder; an existing file that may not be
  written (``0444``: as ``cp`` without ``-f``, visilab does not override a file's own
  permission, even as root); and any failure on the way, such as a full disk
  (``cannot write PATH: No space left on device``).
- A temporary file is locked (``flock``) for as long as its writer lives, so the next
  write to the same target can tell the ones a killed run left behind, and removes them.
"""
from __future__ import annotations

import contextlib
import glob
import os
import shutil
import stat
import tempfile
from pathlib import Path

try:
    import fcntl
except ImportError:  # Windows: no flock, so leftovers are not told from live writers and are kept
    fcntl = None

import numpy as np

IMAGE_SUFFIXES = (".png", ".jpg", ".jpeg")  # what write_image writes, by the name's suffix
_UMASK = os.umask(0)
os.umask(_UMASK)
FILE_MODE = 0o666 & ~_UMASK  # what open() would give; mkstemp's own 0600 would hide results from others


def _stat(path: str):
    """``os.stat`` through links (``/proc``'s magic ones too, as ``/dev/stdout`` is), or None."""
    try:
        return os.stat(path)
    except FileNotFoundError:
        return None


def check_writable(path) -> None:
    """Raise ``OSError`` (one line naming ``path``) unless ``path`` can be written as a file."""
    shown = os.fspath(path)
    info = _stat(shown)
    if info is not None and stat.S_ISDIR(info.st_mode):
        raise OSError(f"cannot write {shown}: it is a folder")
    if info is not None and (not info.st_mode & 0o222 or not os.access(shown, os.W_OK)):
        raise OSError(f"cannot write {shown}: it is read-only (make it writable, or remove it, first)")
    if info is None or stat.S_ISREG(info.st_mode):  # written beside the file (a link's target), then renamed
        folder = os.path.dirname(os.path.realpath(shown))
        if not os.path.isdir(folder):
            raise OSError(f"cannot write {shown}: folder {folder} does not exist")
        if not os.access(folder, os.W_OK):
            raise OSError(f"cannot write {shown}: folder {folder} is not writable")


@contextlib.contextmanager
def atomic_path(path, suffix: str = ""):
    """Yield a temporary path to write; on success it becomes ``path`` (see the module's rules).

    On an exception the temporary file is removed and ``path`` is left as it was.
    ``suffix`` keeps an extension that a writer insists on (``np.savez`` adds ``.npz``).
    """
    shown = os.fspath(path)
    check_writable(shown)
    info = _stat(shown)
    through = info is not None and not stat.S_ISREG(info.st_mode)  # a device, a FIFO: written into
    target = os.path.realpath(shown)  # a link's target is what is replaced
    folder = tempfile.gettempdir() if through else os.path.dirname(target)
    name = os.path.basename(target)
    if not through:
        remove_stale_temporaries(target)
    try:
        descriptor, tmp = tempfile.mkstemp(prefix=f".{name}.", suffix=suffix + ".tmp", dir=folder)
    except OSError as exc:
        raise _naming(shown, exc) from None
    try:
        if fcntl is not None:
            fcntl.flock(descriptor, fcntl.LOCK_EX)
        os.fchmod(descriptor, FILE_MODE)
        yield tmp
        if through:
            with open(tmp, "rb") as source, open(shown, "wb") as sink:
                shutil.copyfileobj(source, sink)
        else:
            os.replace(tmp, target)
    except OSError as exc:
        raise _naming(shown, exc) from None
    finally:
        os.close(descriptor)
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)


def remove_stale_temporaries(target) -> list[str]:
    """Remove the temporaries of ``target`` that no live writer holds; return their paths."""
    if fcntl is None:
        return []
    folder, name = os.path.split(os.fspath(target))
    removed = []
    for leftover in glob.glob(os.path.join(glob.escape(folder), glob.escape(f".{name}.") + "*.tmp")):
        try:
            descriptor = os.open(leftover, os.O_RDONLY)
        except OSError:  # gone already, or not ours to read
            continue
        try:
            fcntl.flock(descriptor, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:  # a live writer holds it
            continue
        else:
            with contextlib.suppress(FileNotFoundError):
                os.unlink(leftover)
                removed.append(leftover)
        finally:
            os.close(descriptor)
    return removed


def _naming(shown: str, exc: OSError) -> OSError:
    """``exc`` as one line that names the file (a full disk otherwise says only errno 28)."""
    if str(exc).startswith("cannot write "):
        return exc
    return OSError(f"cannot write {shown}: {exc.strerror or exc}")


def digest_file(digest, path) -> None:
    """Feed the bytes of the file ``path`` to ``digest`` (a hashlib object), a megabyte at a time."""
    with open(path, "rb") as handle:
        for block in iter(lambda: handle.read(1 << 20), b""):
            digest.update(block)


def write_bytes(path, data: bytes) -> None:
    """Write ``data`` to ``path`` atomically."""
    with atomic_path(path) as tmp, open(tmp, "wb") as handle:
        handle.write(data)


def write_text(path, text: str) -> None:
    """Write ``text`` (UTF-8, newlines as given) to ``path`` atomically."""
    with atomic_path(path) as tmp, open(tmp, "w", encoding="utf-8", newline="") as handle:
        handle.write(text)


def write_png(path, rgb: np.ndarray) -> None:
    """Save an (H, W, 3) uint8 RGB image, top row first, as PNG whatever the name."""
    _write_encoded(path, rgb, ".png")


def write_image(path, rgb: np.ndarray) -> None:
    """Save an (H, W, 3) uint8 RGB image as PNG or JPEG, by the suffix of ``path``."""
    suffix = Path(path).suffix.lower()
    if suffix not in IMAGE_SUFFIXES:
        raise ValueError(f"{path}: a picture is saved as {', '.join(IMAGE_SUFFIXES)}")
    _write_encoded(path, rgb, suffix)



def _write_encoded(path, rgb: np.ndarray, suffix: str) -> None:
    import cv2  # here: the writer itself needs no OpenCV

    ok, encoded = cv2.imencode(suffix, np.ascontiguousarray(rgb[:, :, ::-1]))
    if not ok:
        raise OSError(f"could not encode {path} as {suffix[1:].upper()}")
    write_bytes(path, encoded.tobytes())


def read_image(path) -> np.ndarray:
    """Read an image as uint8 BGR (H, W, 3).

    Raises ``OSError`` naming the file when it cannot be read, ``ValueError`` when it is
    not an image OpenCV decodes (corrupt, another format, or over its pixel limit).
    """
    import cv2

    path = os.fspath(path)
    try:
        data = np.fromfile(path, dtype=np.uint8)
    except OSError as exc:
        raise OSError(f"{path}: cannot read: {exc.strerror or exc}") from None
    try:
        image = cv2.imdecode(data, cv2.IMREAD_COLOR) if data.size else None
    except cv2.error as exc:  # OpenCV refuses by assertion, e.g. CV_IO_MAX_IMAGE_PIXELS (2^30)
        why = ("over OpenCV's limit of 2^30 pixels" if "CV_IO_MAX_IMAGE_PIXELS" in str(exc)
               else f"OpenCV: {str(exc).strip().splitlines()[-1]}")
        raise ValueError(f"{path}: not a readable image ({why})") from None
    if image is None:
        raise ValueError(f"{path}: not a readable image (corrupt or unsupported format)")
    return image


def read_png(path) -> np.ndarray:
    """Load an image as (H, W, 3) uint8 RGB; a clear error for a missing or broken file."""
    return read_image(path)[:, :, ::-1]
