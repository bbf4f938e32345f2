"""Reading an ``.npz`` archive without trusting it: models and cache entries come from disk.

Sizes are checked from the zip's and the ``.npy`` headers before anything is inflated, so a
member that inflates to gigabytes (a 4 MB file took 33 s and 4.3 GB in ``np.load``) or a
header that claims a huge shape is refused in a moment; members not asked for are never
inflated; object arrays (pickles) are refused unread. Every failure is one ``ValueError``
line naming the file.
"""
from __future__ import annotations

import math
import os
import tokenize
import zipfile
import zlib

import numpy as np

# Far above any model or cache entry visilab writes (the built-in study's largest member is
# under 10 MB), far below what would exhaust a laptop.
MAX_ARCHIVE_BYTES = 1 << 30
# What a corrupt member raises somewhere between the zip and the .npy header (a damaged
# header is parsed by tokenize and ast: TokenError, SyntaxError).
_CORRUPT = (zipfile.BadZipFile, zlib.error, EOFError, ValueError, KeyError, TypeError, SyntaxError,
            tokenize.TokenError, NotImplementedError, OverflowError, RuntimeError)


def read_npz(path, names, optional=(), what: str = "archive", limit: int | None = None) -> dict:
    """The arrays ``names`` (each required) and those of ``optional`` that are there, which
    together may inflate to at most ``limit`` bytes (default ``MAX_ARCHIVE_BYTES``).

    Raises ``ValueError`` (one line naming ``path`` and ``what`` it should be) for anything
    wrong inside the file, ``OSError`` when it cannot be read.
    """
    shown, limit = os.fspath(path), MAX_ARCHIVE_BYTES if limit is None else limit
    try:
        with zipfile.ZipFile(shown) as archive:
            members = {info.filename.removesuffix(".npy"): info for info in archive.infolist()}
            missing = [name for name in names if name not in members]
            if missing:
                raise ValueError(f"missing {', '.join(missing)}")
            wanted = [*names, *(name for name in optional if name in members)]
            inflated = sum(members[name].file_size for name in wanted)
            if inflated > limit:
                raise ValueError(f"its arrays would inflate to {inflated:,} bytes, over the limit of {limit:,}")
            arrays = {}
            for name in wanted:
                with archive.open(members[name]) as member:
                    arrays[name] = _read_array(member, members[name].file_size, name)
    except FileNotFoundError as exc:
        raise OSError(f"{shown}: cannot read: {exc.strerror}") from None
    except IsADirectoryError:
        raise ValueError(f"{shown}: a folder, not {what}") from None
    except MemoryError:
        raise ValueError(f"{shown}: not a readable {what} (an array too large for memory)") from None
    except _CORRUPT as exc:
        raise ValueError(f"{shown}: not a readable {what} ({str(exc).strip() or type(exc).__name__})") from None
    except OSError as exc:
        raise OSError(f"{shown}: cannot read: {exc.strerror or exc}") from None
    return arrays


def _read_array(member, size: int, name: str) -> np.ndarray:
    """One ``.npy`` member, its header checked against the ``size`` the zip states."""
    version = np.lib.format.read_magic(member)
    read_header = np.lib.format.read_array_header_1_0 if version == (1, 0) else np.lib.format.read_array_header_2_0
    shape, fortran, dtype = read_header(member)
    if dtype.hasobject:
        raise ValueError(f"{name} holds Python objects, which are not read")
    count = math.prod(shape)
    if count * dtype.itemsize > size or count > size:
        raise ValueError(f"{name} claims shape {shape} of {dtype}, more than its {size:,} bytes hold")
    data = member.read(count * dtype.itemsize)
    if len(data) != count * dtype.itemsize:
        raise ValueError(f"{name} is cut short")
    return np.frombuffer(data, dtype).reshape(shape, order="F" if fortran else "C").copy()
