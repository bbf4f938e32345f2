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
- A long NAME is cut in the temporary's name (with a hash of it), which stays under 255 bytes.
- A temporary file is locked (``flock``) for as long as its writer lives, so the next
  write to the same target can tell the ones a killed run left behind, and removes them.
"""
from __future__ import annotations

import contextlib
import glob
import hashlib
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
        descriptor, tmp = tempfile.mkstemp(prefix=temporary_prefix(name), suffix=suffix + ".tmp", dir=folder)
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


def temporary_prefix(name: str) -> str:
    """``.NAME.``, the start of a temporary's name beside NAME; a long NAME is cut and given a
    hash of itself, so that the temporary's name stays within the 255 bytes a file system allows."""
    if len(name.encode()) <= 200:
        return f".{name}."
    digest = hashlib.blake2b(name.encode(), digest_size=8).hexdigest()
    return f".{name.encode()[:120].decode(errors='ignore')}~{digest}."


def remove_stale_temporaries(target) -> list[str]:
    """Remove the temporaries of ``target`` that no live writer holds; return their paths."""
    folder, name = os.path.split(os.fspath(target))
    return _remove_unlocked(os.path.join(glob.escape(folder), glob.escape(temporary_prefix(name)) + "*.tmp"), os.unlink)


def _remove_unlocked(pattern: str, remove) -> list[str]:
    """``remove`` every path matching ``pattern`` that no live process holds ``flock``-ed; return them."""
    if fcntl is None:
        return []
    removed = []
    for leftover in glob.glob(pattern):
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
                remove(leftover)
                removed.append(leftover)
        finally:
            os.close(descriptor)
    return removed


FOLDER_MODE = 0o777 & ~_UMASK  # what mkdir would give; mkdtemp's 0700 would hide a dataset from others


@contextlib.contextmanager
def building_folder(out):
    """Yield a new hidden folder beside ``out`` (``.NAME.partial-XXXXXXXX``) to build ``out`` in.

    The folder is locked (``flock``) while its builder lives; the ones a killed builder left
    beside ``out`` are removed first. On an exception the folder is removed. Renaming it
    into place is the caller's last step inside the block.
    """
    parent, prefix = os.path.dirname(os.path.abspath(out)), temporary_prefix(os.path.basename(os.path.abspath(out)))
    _remove_unlocked(os.path.join(glob.escape(parent), glob.escape(prefix + "partial-") + "*"), shutil.rmtree)
    try:
        folder = tempfile.mkdtemp(prefix=prefix + "partial-", dir=parent)
    except OSError as exc:
        raise _naming(os.fspath(out), exc) from None
    descriptor = os.open(folder, os.O_RDONLY)
    try:
        if fcntl is not None:
            fcntl.flock(descriptor, fcntl.LOCK_EX)
        os.chmod(folder, FOLDER_MODE)
        yield Path(folder)
    except BaseException:
        shutil.rmtree(folder, ignore_errors=True)
        raise
    finally:
        os.close(descriptor)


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


def write_files(files: dict) -> None:
    """Write every ``{path: bytes}`` atomically, together: each to its temporary first, and
    only when all are written are they renamed into place, so that a failure (a full disk)
    leaves every old file as it was."""
    with contextlib.ExitStack() as stack:
        for path, data in files.items():
            tmp = stack.enter_context(atomic_path(path))
            with open(tmp, "wb") as handle:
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


def encode_image(path, rgb: np.ndarray, suffix: str = ".png") -> bytes:
    """The bytes of an (H, W, 3) uint8 RGB image encoded as ``suffix`` (``path`` names it in errors)."""
    import cv2  # here: the writer itself needs no OpenCV

    ok, encoded = cv2.imencode(suffix, np.ascontiguousarray(rgb[:, :, ::-1]))
    if not ok:
        raise OSError(f"could not encode {path} as {suffix[1:].upper()}")
    return encoded.tobytes()


def _write_encoded(path, rgb: np.ndarray, suffix: str) -> None:
    write_bytes(path, encode_image(path, rgb, suffix))


def read_limited(path, limit: int, what: str = "a file") -> bytes:
    """The bytes of the regular file ``path``, at most ``limit`` of them (``what`` names it: "an image").

    Refused with one line naming the file (``ValueError``): a device or a FIFO, which may
    never end or never answer (``/dev/zero``), and a file over ``limit`` bytes; ``OSError``
    when it cannot be read.
    """
    shown = os.fspath(path)
    try:
        info = os.stat(shown)
        if stat.S_ISDIR(info.st_mode):
            raise ValueError(f"{shown}: a folder, not {what}")
        if not stat.S_ISREG(info.st_mode):
            raise ValueError(f"{shown}: not a regular file (a device or a pipe), not read as {what}")
        if info.st_size > limit:
            raise ValueError(f"{shown}: {info.st_size:,} bytes, over the limit of {limit:,} for {what}")
        with open(shown, "rb") as handle:
            # read(n) allocates n bytes first: ask for the file's own size (one more shows growth)
            data = handle.read(min(limit, info.st_size) + 1)
    except OSError as exc:
        raise OSError(f"{shown}: cannot read: {exc.strerror or exc}") from None
    if len(data) > limit:  # it grew while read
        raise ValueError(f"{shown}: over the limit of {limit:,} bytes for {what}")
    return data


# Any camera's photo (50 megapixels is 8660x5770), an 8192x8192 render; decoded as BGR it is
# 200 MB. A 32000x32000 PNG of 3 MB took 74 s and 15 GB through the localisation pipeline.
MAX_IMAGE_PIXELS = 1 << 26
MAX_IMAGE_BYTES = 1 << 30


def image_pixels(data: bytes) -> int | None:
    """The pixel count an encoded image's header states, without decoding it; None for a
    format Pillow does not know (OpenCV may still decode it, under its own limit)."""
    import io
    import re
    import warnings

    from PIL import Image, UnidentifiedImageError

    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", Image.DecompressionBombWarning)
            with Image.open(io.BytesIO(data)) as image:
                return image.size[0] * image.size[1]
    except Image.DecompressionBombError as exc:  # over Pillow's own limit; its message states the count
        return int(re.search(r"\d+", str(exc)).group())
    except (UnidentifiedImageError, OSError, ValueError, SyntaxError):
        return None


def read_image(path) -> np.ndarray:
    """Read an image as uint8 BGR (H, W, 3).

    Raises ``OSError`` naming the file when it cannot be read, ``ValueError`` when it is
    not an image OpenCV decodes (corrupt, another format, over its pixel limit or
    visilab's, ``MAX_IMAGE_PIXELS``, which is checked from the header before decoding).
    """
    import cv2

    path = os.fspath(path)
    data = np.frombuffer(read_limited(path, MAX_IMAGE_BYTES, "an image"), np.uint8)
    pixels = image_pixels(data.tobytes()) if data.size else None
    if pixels is not None and pixels > MAX_IMAGE_PIXELS:
        raise ValueError(f"{path}: not a readable image ({pixels:,} pixels, over visilab's limit of "
                         f"{MAX_IMAGE_PIXELS:,}), not decoded")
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
