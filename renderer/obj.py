"""A small Wavefront OBJ reader and writer for the lab's meshes.

Reads what a triangle-mesh caster needs: ``v`` lines and ``f`` lines (polygons
split into fans; ``v``, ``v/vt``, ``v//vn`` and ``v/vt/vn`` forms; negative indices
count back from the last vertex). Texture coordinates, normals, groups, materials
and smoothing are accepted and ignored: normals are recomputed after welding.
Vertices at the same position are welded into one, so a mesh exported with split
corners still has its connectivity. A UTF-8 byte order mark is skipped. Refused, as a
``ValueError`` naming the file (and the line): any other statement or malformed line,
more than :data:`MAX_TRIANGLES` triangles (counted before any array is made), and
coordinates so large that centring and scaling them overflows.
"""
from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np

from .mesh import Mesh

IGNORED = {"vt", "vn", "vp", "o", "g", "s", "usemtl", "mtllib", "l", "p", "cstype", "deg", "curv", "surf", "parm",
           "end", "bevel", "c_interp", "d_interp", "lod", "shadow_obj", "trace_obj", "mg"}
WELD_TOLERANCE = 1e-6  # of the mesh's size: positions closer than this are one vertex, at any scale
# As many as the finest torus the command line allows (--precision 1024: 2 x 1024^2); four
# copies of such a mesh are 8.4 million triangles, about 14 s and 3.5 GB a frame here.
MAX_TRIANGLES = 2 * 1024**2
# Far beyond any real model, and small enough that edge cross products (areas, normals)
# and the scaling to fit stay finite in float64.
MAX_EXTENT = 1e100
# MAX_TRIANGLES faces and half as many vertices at 40 bytes a line, with room to spare: a
# device (/dev/zero) or a larger file is refused before it is read.
MAX_OBJ_BYTES = 256 * 1024**2
SHIPPED_MESHES = ("house", "knot", "open_box")  # assets/meshes/NAME.obj, made by tools/make_meshes.py


def shipped_mesh_path(name: str):
    """Path of one of the lab's own meshes (for a GUI's mesh choice)."""
    from ..assets import path as asset_path

    if name not in SHIPPED_MESHES:
        raise ValueError(f"unknown shipped mesh {name!r}: use {', '.join(SHIPPED_MESHES)}")
    return asset_path(f"meshes/{name}.obj")


def load_obj(path) -> Mesh:
    """Read ``path`` as a triangle mesh with welded positions and area-weighted normals."""
    from visilab.files import read_limited

    path = Path(path)
    if not path.exists():
        raise ValueError(f"{path}: no such mesh file")
    try:
        text = read_limited(path, MAX_OBJ_BYTES, "a mesh").decode("utf-8-sig", errors="strict")
    except UnicodeDecodeError:
        raise ValueError(f"{path}: not a text OBJ file (not UTF-8)") from None
    except OSError as exc:
        raise ValueError(str(exc)) from None
    return parse_obj(text, str(path))


def parse_obj(text: str, name: str = "<obj>") -> Mesh:
    simple = _parse_simple(text)
    positions, triangles = simple if simple is not None else _parse_lines(text, name)
    if not len(triangles):
        raise ValueError(f"{name}: no faces (is it an OBJ mesh?)")
    with np.errstate(over="ignore"):  # an overflow is inf, refused just below
        extent = float((positions.max(axis=0) - positions.min(axis=0)).max())
    if not extent <= MAX_EXTENT:
        raise ValueError(f"{name}: coordinates too large to centre and scale (the mesh spans {extent:.3g}, "
                         f"the limit is {MAX_EXTENT:g}); scale it down before exporting it")
    return mesh_from_triangles(positions, triangles, name)


def _parse_simple(text: str) -> tuple[np.ndarray, np.ndarray] | None:
    """The common file at numpy's speed, every line at once: ``v`` lines of three numbers,
    ``f`` lines of three or more indices (any index form, negative ones too), comments,
    blank lines and ignored statements.

    None for anything else, or anything wrong: the line-by-line reader then reads it, and
    names the line of a mistake. (A million triangles: 0.9 s here, against 3.5 s for a
    Python loop over the lines and 13.5 s for the line reader.)"""
    raw = text.encode() + b"\n"
    if _other_line_breaks(raw):
        return None
    data = np.frombuffer(raw, np.uint8)
    space = _spaces(data)
    newlines = np.flatnonzero(data == 10)
    starts = np.r_[0, newlines[:-1] + 1]  # one a line; the last newline is the one added
    first, spaced = data[starts], space[np.minimum(starts + 1, len(data) - 1)]
    is_vertex, is_face = (first == ord("v")) & spaced, (first == ord("f")) & spaced
    token_start = ~space
    token_start[1:] &= space[:-1]
    tokens = np.diff(np.searchsorted(np.flatnonzero(token_start), np.r_[starts, len(data)]))  # fields a line
    second = data[np.minimum(starts + 1, len(data) - 1)]
    vertex_data = (first == ord("v")) & np.isin(second, list(b"tnp")) & space[np.minimum(starts + 2, len(data) - 1)]
    other = ~(is_vertex | is_face | vertex_data | (first == ord("#")) | (tokens == 0))
    for line in np.flatnonzero(other):  # indented comments, and statements to ignore
        keyword = raw[starts[line]:newlines[line]].split(None, 1)[0].decode()
        if not keyword.startswith("#") and keyword not in IGNORED:
            return None
    face_sizes = tokens[is_face] - 1
    if np.any(tokens[is_vertex] != 4) or np.any(face_sizes < 3) or np.sum(face_sizes - 2) > MAX_TRIANGLES:
        return None
    vertex_text, face_text = (_fields(data, starts, newlines, lines) for lines in (is_vertex, is_face))
    if vertex_text is None or face_text is None:
        return None
    positions, indices = _numbers(vertex_text, np.float64), _corner_indices(face_text)
    if positions is None or indices is None or indices.size != face_sizes.sum() or not np.isfinite(positions).all():
        return None
    # An index counts the vertices defined before its face (a negative one back from the last).
    defined = np.repeat(np.cumsum(is_vertex)[is_face], face_sizes)
    indices = np.where(indices > 0, indices - 1, defined + indices)
    if np.any(indices < 0) or np.any(indices >= defined):
        return None
    return positions.reshape(-1, 3), _fans(indices, face_sizes)


def _other_line_breaks(raw: bytes) -> bool:
    r"""Whether the text ends a line anywhere but at "\n": the line reader cuts lines with
    ``str.splitlines``, which also cuts at a lone "\r", "\v", "\f", "\x1c"-"\x1e" and at
    U+0085, U+2028 and U+2029. (Byte searches: 0.03 s for 37 MB.)"""
    if any(code in raw for code in (b"\x0b", b"\x0c", b"\x1c", b"\x1d", b"\x1e")):
        return True
    if b"\r" in raw and raw.count(b"\r") != raw.count(b"\r\n"):
        return True
    return not raw.isascii() and any(brk.encode() in raw for brk in ("\x85", "\u2028", "\u2029"))


def _spaces(data: np.ndarray) -> np.ndarray:
    """Where the bytes are ASCII white space (tab, newline, vertical tab, form feed, return, space)."""
    return (data == 32) | ((data >= 9) & (data <= 13))


def _fields(data: np.ndarray, starts: np.ndarray, newlines: np.ndarray, lines: np.ndarray) -> np.ndarray | None:
    """The bytes of the chosen ``lines`` without their one-letter keyword; None if one has a comment."""
    keep = np.repeat(lines, newlines - starts + 1)
    keep[starts[lines]] = False
    chosen = data[keep]
    return None if np.any(chosen == ord("#")) else chosen


def _numbers(text: np.ndarray, dtype) -> np.ndarray | None:
    """The white-space separated numbers of ``text`` (bytes); None where one is not a ``dtype``."""
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # older numpy warns where a field is not a number
        try:
            return np.fromstring(text.tobytes(), dtype=dtype, sep=" ")
        except (ValueError, DeprecationWarning):
            return None


def _corner_indices(text: np.ndarray) -> np.ndarray | None:
    """The vertex index of every corner of ``text``'s faces, in order (``7``, ``7/3``, ``7//2``
    and ``7/3/2`` alike): each field is cut at its first slash."""
    slashes = np.flatnonzero(text == ord("/"))
    if len(slashes):
        spaces = np.flatnonzero(_spaces(text))  # the text ends in a newline: every field ends before one
        ends = np.searchsorted(spaces, slashes)  # the white space after each slash
        first = np.r_[True, ends[1:] != ends[:-1]]  # a field's first slash
        cut = np.zeros(len(text) + 1, np.int8)
        cut[slashes[first]] = 1
        cut[spaces[ends[first]]] = -1
        text = text[np.cumsum(cut[:-1], dtype=np.int8) == 0]
    return _numbers(text, np.int64)


def _fans(indices: np.ndarray, sizes: np.ndarray) -> np.ndarray:
    """Each polygon of ``sizes`` corners (its ``indices`` in a row) as a fan of triangles."""
    fans = sizes - 2
    first = np.repeat(np.cumsum(sizes) - sizes, fans)  # each triangle's polygon's first corner
    corner = np.arange(fans.sum()) - np.repeat(np.cumsum(fans) - fans, fans) + 1
    return np.stack([indices[first], indices[first + corner], indices[first + corner + 1]], axis=1)


def _parse_lines(text: str, name: str) -> tuple[np.ndarray, np.ndarray]:
    """Every statement, line by line, each checked; a mistake is refused naming its line."""
    positions: list[tuple[float, float, float]] = []
    faces: list[list[int]] = []
    n_triangles = 0  # counted as read, so a huge file is refused before it fills memory
    for number, raw in enumerate(text.splitlines(), start=1):
        line = raw.split("#", 1)[0].strip()
        if not line:
            continue
        keyword, *fields = line.split()
        where = f"{name}:{number}"
        if keyword == "v":
            if len(fields) not in (3, 4, 6, 7):  # x y z [w] or x y z r g b
                raise ValueError(f"{where}: a vertex needs 3 coordinates, got {len(fields)}")
            try:
                vertex = tuple(float(f) for f in fields[:3])
            except ValueError:
                raise ValueError(f"{where}: vertex coordinates must be numbers, got {' '.join(fields[:3])!r}") from None
            if not all(np.isfinite(vertex)):
                raise ValueError(f"{where}: vertex coordinates must be finite")
            positions.append(vertex)
        elif keyword == "f":
            if len(fields) < 3:
                raise ValueError(f"{where}: a face needs at least 3 vertices, got {len(fields)}")
            faces.append([_vertex_index(f, len(positions), where) for f in fields])
            n_triangles += len(fields) - 2
            if n_triangles > MAX_TRIANGLES:
                raise ValueError(f"{where}: more than the limit of {MAX_TRIANGLES} triangles")
        elif keyword not in IGNORED:
            raise ValueError(f"{where}: unknown OBJ statement {keyword!r}")
    triangles = np.array([[face[0], face[i], face[i + 1]] for face in faces for i in range(1, len(face) - 1)],
                         np.int64).reshape(-1, 3)
    return np.array(positions, np.float64).reshape(-1, 3), triangles


def _vertex_index(field: str, count: int, where: str) -> int:
    text = field.split("/", 1)[0]
    try:
        index = int(text)
    except ValueError:
        raise ValueError(f"{where}: face vertex {field!r} is not an index") from None
    if index == 0 or index > count or index < -count:
        raise ValueError(f"{where}: face vertex {index} does not exist (the file has {count} vertices so far)")
    return index - 1 if index > 0 else count + index


def mesh_from_triangles(positions: np.ndarray, triangles: np.ndarray, name: str = "mesh") -> Mesh:
    """Weld positions closer than ``WELD_TOLERANCE`` of the mesh's size, drop triangles that
    collapse and vertices no face uses, and compute smooth normals."""
    low = positions.min(axis=0)
    step = WELD_TOLERANCE * (float(np.ptp(positions, axis=0).max()) or 1.0)
    cells, inverse = _welded(np.round((positions - low) / step))
    unique = low + cells * step
    triangles = inverse[triangles]
    degenerate = (triangles[:, 0] == triangles[:, 1]) | (triangles[:, 1] == triangles[:, 2]) | (triangles[:, 0] == triangles[:, 2])
    triangles = triangles[~degenerate]
    if not len(triangles):
        raise ValueError(f"{name}: every face is degenerate")
    used = np.zeros(len(unique), bool)
    used[triangles] = True
    triangles = (np.cumsum(used) - 1)[triangles]
    unique = unique[used]
    normals = vertex_normals((unique - low) / step, triangles)  # in weld steps: a tiny mesh's normals do not vanish
    return Mesh(unique, normals, triangles.astype(np.int64))


def _welded(positions: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The distinct rows of ``positions`` in lexicographic order, and each row's index among
    them (``np.unique(axis=0)``'s answer, by one lexsort: a third of its time)."""
    order = np.lexsort(positions.T[::-1])
    ordered = positions[order]
    new = np.r_[True, np.any(ordered[1:] != ordered[:-1], axis=1)]
    inverse = np.empty(len(positions), np.int64)
    inverse[order] = np.cumsum(new) - 1
    return ordered[new], inverse


def vertex_normals(positions: np.ndarray, triangles: np.ndarray) -> np.ndarray:
    """Area-weighted vertex normals, unit length (a vertex on no face gets +y)."""
    p0, p1, p2 = (positions[triangles[:, k]] for k in range(3))
    face = np.cross(p1 - p0, p2 - p0)
    corners = triangles.reshape(-1)
    normals = np.column_stack([np.bincount(corners, np.repeat(face[:, axis], 3), len(positions)) for axis in range(3)])
    length = np.linalg.norm(normals, axis=1, keepdims=True)
    return np.where(length > 1e-12, normals / np.maximum(length, 1e-12), [0.0, 1.0, 0.0])


def write_obj(path, mesh: Mesh, comment: str = "") -> None:
    """Write positions and triangles (1-based), with an optional comment header."""
    lines = [f"# {line}" for line in comment.splitlines()]
    lines += [f"v {x:.6f} {y:.6f} {z:.6f}" for x, y, z in mesh.positions]
    lines += [f"f {a + 1} {b + 1} {c + 1}" for a, b, c in mesh.triangles]
    Path(path).write_text("\n".join(lines) + "\n", encoding="utf-8")
