"""The library as triangles: plain numpy arrays built from a :class:`~.layout.Layout`, no GL.

Every surface is a grid of quads (fine enough for per-vertex lighting), emitted as
counter-clockwise triangles seen from the side it faces.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .layout import Layout

UP = np.array((0.0, 0.0, 1.0))
WOOD_ALBEDO = (0.59, 0.42, 0.27)
CELL = 0.25  # metres: the largest quad edge, for smooth per-vertex lighting


@dataclass
class Mesh:
    """Triangle soup, three vertices per triangle.

    positions, normals : ndarray of shape (V, 3)
    uv : ndarray of shape (V, 2)
    layer : ndarray of shape (V,), the texture layer, or -1 for plain colour
    albedo : ndarray of shape (V, 3), multiplies the texture
    emissive : ndarray of shape (V,), light emitted (0 for most surfaces)
    light_id : ndarray of shape (V,), the ceiling light a panel belongs to, else -1
    """

    positions: np.ndarray
    normals: np.ndarray
    uv: np.ndarray
    layer: np.ndarray
    albedo: np.ndarray
    emissive: np.ndarray
    light_id: np.ndarray


class MeshBuilder:
    def __init__(self):
        self._parts: list[tuple] = []

    def quad(self, origin, right, up, layer=-1, uv=(0.0, 0.0, 1.0, 1.0), albedo=(1.0, 1.0, 1.0), emissive=0.0,
             light_id=-1, cell=CELL):
        """A rectangle ``origin + a * right + b * up`` for a, b in [0, 1], facing
        ``right x up``; ``uv`` = (u0, v0, u1, v1) at its corners."""
        origin, right, up = (np.asarray(v, float) for v in (origin, right, up))
        nu = max(1, int(np.ceil(np.linalg.norm(right) / cell))) if cell else 1
        nv = max(1, int(np.ceil(np.linalg.norm(up) / cell))) if cell else 1
        a = np.linspace(0.0, 1.0, nu + 1)
        b = np.linspace(0.0, 1.0, nv + 1)
        aa, bb = np.meshgrid(a, b, indexing="ij")
        grid = origin + aa[..., None] * right + bb[..., None] * up  # (nu+1, nv+1, 3)
        u = uv[0] + aa * (uv[2] - uv[0])
        v = uv[1] + bb * (uv[3] - uv[1])
        corners = [(0, 0), (1, 0), (1, 1), (0, 0), (1, 1), (0, 1)]
        pos = np.stack([grid[i:nu + i, j:nv + j] for i, j in corners], axis=2).reshape(-1, 3)
        tex = np.stack([np.stack([u[i:nu + i, j:nv + j], v[i:nu + i, j:nv + j]], -1) for i, j in corners],
                       axis=2).reshape(-1, 2)
        normal = np.cross(right, up)
        normal /= np.linalg.norm(normal)
        self._parts.append((pos, normal, tex, layer, albedo, emissive, light_id))

    def panel(self, centre, normal, width, height, **kw):
        """An upright rectangle centred at ``centre`` facing the horizontal ``normal``."""
        n = np.array((normal[0], normal[1], 0.0))
        right = np.cross(UP, n) * width
        up = UP * height
        origin = np.asarray(centre, float) - right / 2 - up / 2
        self.quad(origin, right, up, **kw)

    def box(self, lo, hi, albedo, bottom=False, skip=(), layer_sides=None, shade=True):
        """An axis-aligned box, outward faces; ``skip`` names faces to leave out
        (``"-x" "+x" "-y" "+y" "+z"``); ``layer_sides`` textures the faces along x
        (``"-y" "+y"``) and y (``"-x" "+x"``) with one layer."""
        (x0, y0, z0), (x1, y1, z1) = lo, hi
        dx, dy, dz = x1 - x0, y1 - y0, z1 - z0
        faces = {
            "+z": ((x0, y0, z1), (dx, 0, 0), (0, dy, 0)),
            "-x": ((x0, y1, z0), (0, -dy, 0), (0, 0, dz)),
            "+x": ((x1, y0, z0), (0, dy, 0), (0, 0, dz)),
            "-y": ((x0, y0, z0), (dx, 0, 0), (0, 0, dz)),
            "+y": ((x1, y1, z0), (-dx, 0, 0), (0, 0, dz)),
        }
        if bottom:
            faces["-z"] = ((x0, y1, z0), (dx, 0, 0), (0, -dy, 0))
        for name, (o, r, u) in faces.items():
            if name in skip:
                continue
            factor = 1.0 if not shade else {"+z": 1.0, "-x": 0.9, "+x": 0.9, "-y": 0.95, "+y": 0.95, "-z": 0.8}[name]
            colour = tuple(c * factor for c in albedo)
            if layer_sides is not None and name != "+z" and name != "-z":
                self.quad(o, r, u, layer=layer_sides, albedo=(factor,) * 3)
            else:
                self.quad(o, r, u, albedo=colour)

    def build(self) -> Mesh:
        counts = [len(p[0]) for p in self._parts]

        def column(index, width):
            return np.concatenate([np.broadcast_to(np.asarray(p[index], np.float64), (n, width)) if width > 1
                                   else np.full(n, p[index], np.float64) for p, n in zip(self._parts, counts)])

        return Mesh(
            positions=np.concatenate([p[0] for p in self._parts]),
            normals=column(1, 3),
            uv=np.concatenate([p[2] for p in self._parts]),
            layer=column(3, 1),
            albedo=column(4, 3),
            emissive=column(5, 1),
            light_id=column(6, 1),
        )


def library_mesh(layout: Layout, layers: dict[str, int]) -> Mesh:
    """All the library's surfaces: floor, ceiling, walls, shelves and their books,
    light panels, landmarks and props. ``layers`` maps texture names to layer indices."""
    p, room = layout.params, layout.room
    m = MeshBuilder()
    W, D, H = room.x1, room.y1, p.ceiling_height
    m.quad((0, 0, 0), (W, 0, 0), (0, D, 0), layer=layers["floor"], uv=(0, 0, W, D))
    m.quad((0, D, H), (W, 0, 0), (0, -D, 0), layer=layers["ceiling"], uv=(0, D / 1.2, W / 1.2, 0))
    wall = dict(layer=layers["wall"], cell=0.5)
    m.panel((W / 2, 0, H / 2), (0, 1), W, H, uv=(0, 0, W, 1), **wall)  # south wall, facing north
    m.panel((W / 2, D, H / 2), (0, -1), W, H, uv=(0, 0, W, 1), **wall)  # north wall
    m.panel((0, D / 2, H / 2), (1, 0), D, H, uv=(0, 0, D, 1), **wall)  # west wall, facing east
    m.panel((W, D / 2, H / 2), (-1, 0), D, H, uv=(0, 0, D, 1), **wall)  # east wall

    # Shelf rows: wooden carcass (top and ends), the bays' books on the aisle faces.
    for row in layout.shelves:
        # The long faces are the bays below (or stand against a side wall).
        m.box((row.x0, row.y0, 0.0), (row.x1, row.y1, p.shelf_height), WOOD_ALBEDO, skip=("-x", "+x"))
    for bay in layout.bays:
        n = (float(bay.facing), 0.0)
        centre = (bay.x, (bay.y0 + bay.y1) / 2, p.shelf_height / 2)
        m.panel(centre, n, bay.y1 - bay.y0, p.shelf_height, layer=layers[bay.texture])

    # Ceiling light panels (emissive; their brightness comes from the lighting).
    for k, (x, y, z) in enumerate(layout.lights):
        m.quad((x - 0.6, y + 0.15, z), (1.2, 0, 0), (0, -0.3, 0), emissive=1.0, light_id=k, albedo=(0, 0, 0),
               cell=0)
        m.box((x - 0.65, y - 0.2, z - 0.005), (x + 0.65, y + 0.2, z + 0.02), (0.8, 0.8, 0.8), skip=("+z",))

    for mark in layout.landmarks:
        layer = layers[mark.texture]
        kw = dict(layer=layer, emissive=mark.emissive, cell=0.5)
        m.panel(mark.centre, mark.normal, mark.width, mark.height, **kw)
        if mark.double_sided:
            back = (-mark.normal[0], -mark.normal[1])
            c = np.asarray(mark.centre) + 0.02 * np.array((*back, 0.0))
            m.panel(c, back, mark.width, mark.height, **kw)
            # A bottom edge and two hangers up to the ceiling, between the two faces.
            x, y, z = mark.centre
            half, ya, yb = mark.width / 2, min(y, c[1]), max(y, c[1])
            m.box((x - half, ya, z - mark.height / 2 - 0.01), (x + half, yb, z - mark.height / 2), (0.2, 0.2, 0.2),
                  bottom=True)
            for hx in (x - half * 0.8, x + half * 0.8):
                m.box((hx - 0.006, ya + 0.004, z + mark.height / 2), (hx + 0.006, yb - 0.004, H), (0.3, 0.3, 0.3))
        elif mark.kind == "window":
            _window_sill(m, mark)

    for prop in layout.props:
        _prop(m, prop, layers, south=prop.y < room.y1 / 2)
    return m.build()


def _window_sill(m: MeshBuilder, mark) -> None:
    """A white sill standing 12 cm out of the wall under a window."""
    x, y, z = mark.centre
    nx, ny = mark.normal
    half, bottom = mark.width / 2 + 0.05, z - mark.height / 2
    if ny:
        lo, hi = (x - half, y, bottom - 0.04), (x + half, y + ny * 0.12, bottom)
    else:
        lo, hi = (x, y - half, bottom - 0.04), (x + nx * 0.12, y + half, bottom)
    m.box(np.minimum(lo, hi), np.maximum(lo, hi), (0.9, 0.9, 0.88))


def _prop(m: MeshBuilder, prop, layers, south: bool) -> None:
    """``south``: the prop stands against the south wall (its front faces +y)."""
    fp = prop.footprint
    c = prop.colour
    if prop.kind == "desk":
        m.box((fp.x0, fp.y0, 0), (fp.x1, fp.y1, prop.height - 0.04), c)
        m.box((fp.x0 - 0.03, fp.y0 - 0.03, prop.height - 0.04), (fp.x1 + 0.03, fp.y1 + 0.03, prop.height),
              (0.85, 0.82, 0.75), bottom=True)
        mx = prop.x - 0.4
        m.box((mx - 0.25, prop.y - 0.05, prop.height), (mx + 0.25, prop.y + 0.0, prop.height + 0.35), (0.1, 0.1, 0.12))
        m.box((mx - 0.05, prop.y, prop.height), (mx + 0.05, prop.y + 0.12, prop.height + 0.1), (0.2, 0.2, 0.2))
        m.box((prop.x + 0.3, prop.y - 0.1, prop.height), (prop.x + 0.65, prop.y + 0.15, prop.height + 0.06),
              (0.7, 0.2, 0.2))
    elif prop.kind == "plant":
        r = prop.width / 2
        m.box((prop.x - r * 0.7, prop.y - r * 0.7, 0), (prop.x + r * 0.7, prop.y + r * 0.7, 0.4), (0.62, 0.33, 0.2))
        # Foliage: a stable cluster of green boxes, sized from the prop's own numbers.
        rng = np.random.default_rng(int(abs(prop.x * 1000) + abs(prop.y * 7919)))
        for _ in range(9):
            cx, cy = prop.x + rng.uniform(-r, r) * 0.8, prop.y + rng.uniform(-r, r) * 0.8
            cz = rng.uniform(0.55, prop.height - 0.15)
            s = rng.uniform(0.12, 0.22)
            g = rng.uniform(0.7, 1.2)
            m.box((cx - s, cy - s, cz - s), (cx + s, cy + s, cz + s), (0.12 * g, 0.42 * g, 0.13 * g), bottom=True)
    elif prop.kind == "cart":
        m.box((fp.x0, fp.y0, 0.12), (fp.x1, fp.y1, prop.height), c, layer_sides=layers["cart"])
        for wx in (fp.x0 + 0.05, fp.x1 - 0.1):
            m.box((wx, fp.y0 + 0.05, 0), (wx + 0.05, fp.y1 - 0.05, 0.12), (0.1, 0.1, 0.1))
    elif prop.kind == "lowshelf":
        front = "+y" if south else "-y"  # the side facing away from its wall
        m.box((fp.x0, fp.y0, 0), (fp.x1, fp.y1, prop.height), c, skip=(front,))
        if front == "+y":
            m.quad((fp.x1, fp.y1, 0), (-prop.width, 0, 0), (0, 0, prop.height), layer=layers[prop.texture],
                   uv=(0, 0, 1, 1))
        else:
            m.quad((fp.x0, fp.y0, 0), (prop.width, 0, 0), (0, 0, prop.height), layer=layers[prop.texture],
                   uv=(0, 0, 1, 1))
    elif prop.kind == "chair":
        m.box((fp.x0, fp.y0, 0.42), (fp.x1, fp.y1, 0.48), c, bottom=True)
        for lx, ly in ((fp.x0, fp.y0), (fp.x1 - 0.04, fp.y0), (fp.x0, fp.y1 - 0.04), (fp.x1 - 0.04, fp.y1 - 0.04)):
            m.box((lx, ly, 0), (lx + 0.04, ly + 0.04, 0.42), (0.2, 0.2, 0.2))
        wall_side = fp.y0 if south else fp.y1 - 0.05
        m.box((fp.x0, wall_side, 0.48), (fp.x1, wall_side + 0.05, prop.height), c)
    else:  # bench
        m.box((fp.x0, fp.y0, 0.38), (fp.x1, fp.y1, prop.height), c, bottom=True)
        for lx in (fp.x0 + 0.05, fp.x1 - 0.1):
            m.box((lx, fp.y0 + 0.05, 0), (lx + 0.05, fp.y1 - 0.05, 0.38), (0.15, 0.15, 0.15))
