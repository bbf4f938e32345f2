"""The six faces of an omnidirectional shadow map, as plain numpy (no GL).

A point light sees all around, so its depth map is a cube: six 90-degree views.
visilab stores the six faces as tiles of one 2D depth texture (3 columns, 2 rows)
instead of a GL cube texture, because ModernGL 5.x cannot attach one face of a cube
map to a framebuffer (that would take raw GL, which the design keeps to the stencil
module), and an atlas is drawn with six viewports into one framebuffer. Each tile
is rendered a few texels wider than 90 degrees (``border``) so that PCF taps near
a cube edge still read the face they belong to. The atlas itself is the "unfolded
cube" the overlay shows, rearranged as a cross.

The lookup turns a texel's window depth back into the distance along the face's
axis and compares that with the point's own; the bias is then a distance in
metres, the same on every face and at every range.
"""
from __future__ import annotations

import numpy as np

from .transforms import look_at, perspective

# Face order, direction the face looks along, its up vector (any fixed choice works:
# the lookup uses the very same matrices), and its tile (column, row) in the atlas.
FACES = ("+x", "-x", "+y", "-y", "+z", "-z")
_DIRECTIONS = np.array([[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1]], float)
_UPS = np.array([[0, 1, 0], [0, 1, 0], [0, 0, -1], [0, 0, 1], [0, 1, 0], [0, 1, 0]], float)
COLUMNS = 3  # tiles a row of the atlas: 3 x 2
TILES = tuple((face % COLUMNS, face // COLUMNS) for face in range(6))
NEAR = 0.02
FAR = 100.0
MIN_SIZE, MAX_SIZE = 16, 4096
NOTHING = 1.0e6  # the distance linear_depth gives where a face saw nothing (beyond FAR)


def border_texels(size: int) -> int:
    """Texels of each tile beyond the 90-degree face: room for a 7x7 PCF kernel."""
    return 4 if size >= 64 else 1


def check_size(size: int) -> int:
    if not MIN_SIZE <= size <= MAX_SIZE:
        raise ValueError(f"shadow map size must be in {MIN_SIZE}..{MAX_SIZE} texels a face, got {size}")
    return size


def face_fov_degrees(size: int) -> float:
    """Field of view of a tile: 90 degrees over its inner ``size - 2 * border`` texels."""
    inner = size - 2 * border_texels(size)
    return float(np.degrees(2 * np.arctan(size / inner)))


def face_view_projections(light, size: int) -> np.ndarray:
    """``proj @ view`` of each face, shape (6, 4, 4), float64 (column vectors)."""
    light = np.asarray(light, float)
    proj = perspective(face_fov_degrees(size), 1.0, NEAR, FAR)
    return np.stack([proj @ look_at(light, light + d, up) for d, up in zip(_DIRECTIONS, _UPS)])


def frustum_planes(view_projections: np.ndarray) -> np.ndarray:
    """The six planes of each face's view, shape (faces, 6, 4): ``plane @ (p, 1) >= 0``
    inside, normals of unit length (Gribb & Hartmann: the matrix' last row plus or
    minus each of the others)."""
    m = np.asarray(view_projections, float)
    planes = np.concatenate([m[:, 3:4] + m[:, :3], m[:, 3:4] - m[:, :3]], axis=1)
    return planes / np.linalg.norm(planes[..., :3], axis=-1, keepdims=True)


def faces_seeing_spheres(planes: np.ndarray, centres: np.ndarray, radii: np.ndarray) -> np.ndarray:
    """Which faces' views each sphere may reach, shape (faces, N) bool: False only for a
    sphere wholly outside one of the face's ``frustum_planes``, so a caster need not be
    drawn into that face's tile (conservative: a sphere near a frustum corner may be
    drawn for nothing)."""
    centres = np.column_stack([np.asarray(centres, float), np.ones(len(centres))])
    return np.all(planes @ centres.T >= -np.asarray(radii, float), axis=1)


def focal(size: int) -> float:
    """The faces' projection scale ``1 / tan(fov / 2)``: the inner share of a tile."""
    return (size - 2 * border_texels(size)) / size


def face_axes(light, size: int) -> tuple[np.ndarray, np.ndarray]:
    """Right and up axes of each face's camera, shape (6, 3) each (rows of its view)."""
    light = np.asarray(light, float)
    views = [look_at(light, light + d, up) for d, up in zip(_DIRECTIONS, _UPS)]
    return np.array([v[0, :3] for v in views]), np.array([v[1, :3] for v in views])


def glsl_face_coords() -> str:
    """A GLSL macro ``FACE_COORDS(d, a, tile, st)``: the face of direction ``d`` (``a`` its
    absolute value) by its major axis, its tile's (column, row) in the atlas, and ``d``
    on that face's right and up axes.

    The axes are the rows of :func:`face_axes` (the same for every light position) and
    the tiles those of ``TILES``, written in as constants, so the lookup needs no uniform
    arrays and no integer division (which llvmpipe does lane by lane)."""
    right, up = face_axes((0.0, 0.0, 0.0), MIN_SIZE)

    def vec(v):
        return f"vec{len(v)}(" + ", ".join(f"{c:.1f}" for c in np.round(v)) + ")"

    def pick(k):
        return f"{{ tile = {vec(TILES[k])}; st = vec2(dot(d, {vec(right[k])}), dot(d, {vec(up[k])})); }}"

    return ("#define FACE_COORDS(d, a, tile, st) "
            f"if (a.x >= a.y && a.x >= a.z) {{ if (d.x >= 0.0) {pick(0)} else {pick(1)} }} "
            f"else if (a.y >= a.z) {{ if (d.y >= 0.0) {pick(2)} else {pick(3)} }} "
            f"else {{ if (d.z >= 0.0) {pick(4)} else {pick(5)} }}\n")


def linear_depth(window: np.ndarray) -> np.ndarray:
    """Window depth of a face's projection back to the distance along its axis (metres)."""
    # 2FN / (F + N - ndc (F - N)) with ndc = 2w - 1, written as FN / (F (1 - w) + N w):
    # 1 - w is exact in float32 near the far plane, so float32 keeps ~1e-7 relative and
    # takes half the time of float64 over a whole atlas.
    window = np.asarray(window, np.float32)
    distance = (FAR * NEAR) / (FAR * (1.0 - window) + NEAR * window)
    distance[window >= 1.0] = NOTHING
    return distance


def major_face(directions: np.ndarray) -> np.ndarray:
    """Index into ``FACES`` of the face each direction (N, 3) from the light falls in."""
    directions = np.asarray(directions, float)
    axis = np.argmax(np.abs(directions), axis=1)
    negative = directions[np.arange(len(directions)), axis] < 0
    return 2 * axis + negative


def atlas_shape(size: int) -> tuple[int, int]:
    """(width, height) of the atlas in texels."""
    return COLUMNS * size, (6 // COLUMNS) * size


def tile_viewport(face: int, size: int) -> tuple[int, int, int, int]:
    """GL viewport ``(x, y, w, h)`` of a face's tile (GL rows: bottom first)."""
    column, row = TILES[face]
    return column * size, row * size, size, size


def unfold_cross(atlas: np.ndarray, size: int) -> np.ndarray:
    """The six faces' inner 90-degree parts laid out as a cross, shape (3n, 4n).

    ``atlas`` is (2 * size, 3 * size) as GL stores it (bottom row first); the result
    is top row first, for display, with NaN where the cross has no face::

            +y
        +x  +z  -x  -z
            -y

    Each face is shown as seen from the light looking along its axis (right-handed:
    looking along +z, -x is on the right), so neighbouring tiles meet along the cube
    edge they share.
    """
    border = border_texels(size)
    inner = size - 2 * border
    cross = np.full((3 * inner, 4 * inner), np.nan, np.float32)
    places = {"+y": (0, 1), "+x": (1, 0), "+z": (1, 1), "-x": (1, 2), "-z": (1, 3), "-y": (2, 1)}
    for face, name in enumerate(FACES):
        column, row = TILES[face]
        tile = atlas[row * size + border:(row + 1) * size - border, column * size + border:(column + 1) * size - border]
        r, c = places[name]
        cross[r * inner:(r + 1) * inner, c * inner:(c + 1) * inner] = np.flipud(tile)
    return cross
