"""The library floor as plain data: shelf rows, aisles, corridors, lights, landmarks and props.

No GL here. Every random choice comes from the ``numpy.random.Generator`` passed in,
so a seed fixes the whole floor.

World frame: metres, ``x`` across the aisles (east), ``y`` along them (north),
``z`` up; the floor is ``z = 0``. Shelf rows run along ``y``; aisle ``a`` lies
between row ``a`` and row ``a + 1``; a south and a north corridor cross all
aisles at their ends.
"""
from __future__ import annotations

from dataclasses import asdict, dataclass, field, fields, replace

import numpy as np

# Building scales with the shelves: here the default 4 x 5 x 5 takes 10 s with 2 frames,
# 8 x 8 x 6 37 s and 16 x 16 x 8 120 s; these bounds keep any knob's worst within minutes.
MAX_COUNTS = {"aisles": 12, "bays_per_row": 12, "shelf_levels": 8, "pool_size": 32}
MAX_METRES = 20.0


@dataclass(frozen=True)
class LibraryParams:
    """The knobs of the floor plan (all lengths in metres).

    Parameters
    ----------
    aisles : int
        Number of aisles, at least 2 (an even number makes the route's loop revisit
        aisle 0 in the direction it was first driven; an odd one, against it).
    bays_per_row : int
        Shelf bays along each row; the aisle length is ``bays_per_row * bay_width``.
    repetition : float in [0, 1]
        Probability that a shelf bay shows one of a small pool of bay textures that
        recur at the same place in every aisle (perceptual aliasing); otherwise the
        bay gets its own books.
    pool_size : int
        Number of bay textures in that shared pool.
    landmark_density : float in [0, 1]
        Probability that each landmark slot (a spot on the end walls, a corridor spot)
        holds a poster, window, clock, plant, cart...; the aisle signs are always there.
    aisle_signs : bool
        Hang a sign with the aisle number over both ends of each aisle.
    """

    aisles: int = 4
    bays_per_row: int = 5
    bay_width: float = 1.0
    aisle_width: float = 1.5
    shelf_depth: float = 0.6
    shelf_height: float = 2.0
    shelf_levels: int = 5
    corridor_width: float = 2.4
    ceiling_height: float = 3.0
    repetition: float = 0.75
    pool_size: int = 4
    landmark_density: float = 0.7
    aisle_signs: bool = True

    def __post_init__(self):
        _check(self.aisles >= 2, f"aisles must be at least 2 (the route loops through two), got {self.aisles}")
        _check(self.bays_per_row >= 1, f"bays_per_row must be at least 1, got {self.bays_per_row}")
        _check(self.shelf_levels >= 1, f"shelf_levels must be at least 1, got {self.shelf_levels}")
        _check(self.pool_size >= 1, f"pool_size must be at least 1, got {self.pool_size}")
        # Bounded before anything is built: a billion aisles sat at frame 0 for ever.
        for name, most in MAX_COUNTS.items():
            _check(getattr(self, name) <= most, f"{name} must be at most {most}, got {getattr(self, name)}")
        for name in ("bay_width", "aisle_width", "shelf_depth", "shelf_height", "corridor_width", "ceiling_height"):
            _check(0 < getattr(self, name) <= MAX_METRES, f"{name} must be in (0, {MAX_METRES}] m, got {getattr(self, name)}")
        _check(self.aisle_width >= 0.8, f"aisle_width must be at least 0.8 m for the robot, got {self.aisle_width}")
        _check(self.corridor_width >= 1.8, f"corridor_width must be at least 1.8 m, got {self.corridor_width}")
        _check(self.ceiling_height > self.shelf_height + 0.4,
               f"ceiling_height must clear the shelves by 0.4 m, got {self.ceiling_height}")
        for name in ("repetition", "landmark_density"):
            _check(0.0 <= getattr(self, name) <= 1.0, f"{name} must be in [0, 1], got {getattr(self, name)}")

    def to_dict(self) -> dict:
        return asdict(self)

    @classmethod
    def from_dict(cls, data: dict) -> LibraryParams:
        return cls(**_known(cls, data))


@dataclass(frozen=True)
class Rect:
    """An axis-aligned rectangle of floor, ``x0 <= x <= x1`` and ``y0 <= y <= y1``."""

    x0: float
    x1: float
    y0: float
    y1: float

    def contains(self, x, y, margin: float = 0.0):
        x, y = np.asarray(x), np.asarray(y)
        return (x >= self.x0 + margin) & (x <= self.x1 - margin) & (y >= self.y0 + margin) & (y <= self.y1 - margin)

    @property
    def centre(self) -> tuple[float, float]:
        return (self.x0 + self.x1) / 2, (self.y0 + self.y1) / 2


@dataclass(frozen=True)
class Bay:
    """One shelf bay face: ``facing`` is +1 (faces east, +x) or -1 (faces west).

    ``texture`` names its books: ``"pool-K"`` (shared between aisles) or ``"bay-N"`` (its own).
    """

    row: int
    facing: int
    index: int
    x: float
    y0: float
    y1: float
    texture: str


@dataclass(frozen=True)
class Landmark:
    """A flat textured panel: a sign, poster, window, clock, end-cap label.

    ``centre`` is its middle in metres, ``normal`` the horizontal direction it faces
    (a unit vector along x or y), ``width`` and ``height`` its size; ``double_sided``
    panels (hanging signs) show the same texture from both sides.
    """

    kind: str
    name: str
    centre: tuple[float, float, float]
    normal: tuple[float, float]
    width: float
    height: float
    texture: str
    double_sided: bool = False
    emissive: float = 0.0


FIXED_PROPS = ("desk", "lowshelf")  # never moved between traversals
LOWSHELF_TEXTURES = 3


@dataclass(frozen=True)
class Prop:
    """A movable box-shaped object standing on the floor (desk, plant, cart, bench, chair)."""

    kind: str
    name: str
    x: float
    y: float
    width: float  # along x
    depth: float  # along y
    height: float
    colour: tuple[float, float, float]
    texture: str = ""

    @property
    def footprint(self) -> Rect:
        return Rect(self.x - self.width / 2, self.x + self.width / 2, self.y - self.depth / 2, self.y + self.depth / 2)


@dataclass(frozen=True)
class Layout:
    """A whole library floor. Build it with :func:`build_layout`."""

    params: LibraryParams
    room: Rect
    shelves: tuple[Rect, ...]
    aisles: tuple[Rect, ...]
    corridors: tuple[Rect, ...]  # (south, north)
    bays: tuple[Bay, ...]
    lights: np.ndarray = field(compare=False)  # (L, 3) ceiling light centres
    landmarks: tuple[Landmark, ...] = ()
    props: tuple[Prop, ...] = ()

    @property
    def walkable(self) -> tuple[Rect, ...]:
        """The floor the robot may drive on: the aisles and the two corridors."""
        return self.aisles + self.corridors

    def is_free(self, x, y, margin: float = 0.0):
        """True where ``(x, y)`` lies in an aisle or corridor, at least ``margin`` from
        every shelf, prop and wall. Works on arrays."""
        x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
        inside = np.zeros(np.broadcast(x, y).shape, dtype=bool)
        for rect in self.walkable:
            inside |= rect.contains(x, y)
        inside &= self.room.contains(x, y, margin)
        for obstacle in self.shelves + tuple(p.footprint for p in self.props):
            grown = Rect(obstacle.x0 - margin, obstacle.x1 + margin, obstacle.y0 - margin, obstacle.y1 + margin)
            inside &= ~grown.contains(x, y)
        return inside

    def aisle_centre_x(self, aisle: int) -> float:
        return (self.aisles[aisle].x0 + self.aisles[aisle].x1) / 2


def build_layout(params: LibraryParams, rng: np.random.Generator) -> Layout:
    """Lay out a library floor from ``params``, drawing every random choice from ``rng``."""
    p = params
    corridor, length = p.corridor_width, p.bays_per_row * p.bay_width
    shelf_y0, shelf_y1 = corridor, corridor + length
    room_y1 = shelf_y1 + corridor

    # Rows: the two outer ones stand against the side walls and are single-sided (half depth).
    half = p.shelf_depth / 2
    shelves, x = [], 0.0
    for row in range(p.aisles + 1):
        depth = half if row in (0, p.aisles) else p.shelf_depth
        shelves.append(Rect(x, x + depth, shelf_y0, shelf_y1))
        x += depth + (p.aisle_width if row < p.aisles else 0.0)
    room = Rect(0.0, x, 0.0, room_y1)
    aisles = tuple(Rect(shelves[a].x1, shelves[a + 1].x0, shelf_y0, shelf_y1) for a in range(p.aisles))
    corridors = (Rect(0.0, room.x1, 0.0, shelf_y0), Rect(0.0, room.x1, shelf_y1, room_y1))

    # Bays: pool textures recur at the same (side, index) in every aisle, so walking down
    # aisle 1 looks much like walking down aisle 2.
    bays, unique = [], 0
    pool_of = rng.integers(0, p.pool_size, size=(2, p.bays_per_row))
    for a, aisle in enumerate(aisles):
        for facing, row, face_x in ((+1, a, aisle.x0), (-1, a + 1, aisle.x1)):
            side = 0 if facing > 0 else 1
            for j in range(p.bays_per_row):
                if rng.random() < p.repetition:
                    texture = f"pool-{pool_of[side, j]}"
                else:
                    texture, unique = f"bay-{unique}", unique + 1
                y0 = shelf_y0 + j * p.bay_width
                bays.append(Bay(row, facing, j, face_x, y0, y0 + p.bay_width, texture))

    # Ceiling lights: a line over each aisle and over each corridor, about every 2 m.
    lights = []
    z = p.ceiling_height - 0.02
    for a in range(p.aisles):
        cx = (aisles[a].x0 + aisles[a].x1) / 2
        count = max(1, int(round(length / 2.0)))
        for k in range(count):
            lights.append((cx, shelf_y0 + (k + 0.5) * length / count, z))
    for c in corridors:
        count = max(1, int(round(room.x1 / 2.5)))
        for k in range(count):
            lights.append(((k + 0.5) * room.x1 / count, (c.y0 + c.y1) / 2, z))

    landmarks = list(_signs(p, aisles, shelves, shelf_y0, shelf_y1)) if p.aisle_signs else []
    landmarks += _wall_landmarks(p, rng, room, aisles, shelves)
    props = _props(p, rng, room, aisles, shelves, corridors)
    return Layout(p, room, tuple(shelves), aisles, corridors, tuple(bays), np.array(lights, dtype=float),
                  tuple(landmarks), tuple(props))


MOVABLE_MARKS = ("poster", "board", "clock")  # wall landmarks that may be re-hung between visits


def move_props(layout: Layout, count: int, rng: np.random.Generator) -> tuple[Layout, list[str]]:
    """A copy of ``layout`` with ``count`` objects moved, as between two visits to a real
    library: props (plants, carts, benches, chairs) slid 0.6-1.6 m along their wall, or
    posters, notice boards and clocks re-hung 0.5-1.2 m along it; an object with no free
    spot is removed. Returns the new layout and the names of the objects that changed."""
    if count < 0:
        raise ValueError(f"moved objects must be zero or more, got {count}")
    candidates = [("prop", i) for i, p in enumerate(layout.props) if p.kind not in FIXED_PROPS]
    candidates += [("mark", j) for j, m in enumerate(layout.landmarks)
                   if m.kind in MOVABLE_MARKS and m.normal[0] == 0.0]  # on the end walls, slid along x
    picks = rng.choice(len(candidates), size=min(count, len(candidates)), replace=False) if candidates else []
    chosen = sorted(candidates[k] for k in np.asarray(picks, int).tolist())
    props, marks = list(layout.props), list(layout.landmarks)
    room = layout.room
    for what, i in chosen:
        if what == "prop":
            prop = props[i]
            for _ in range(20):
                moved = replace(prop, x=round(prop.x + float(rng.choice([-1, 1]) * rng.uniform(0.6, 1.6)), 3))
                fp = moved.footprint
                others = [q.footprint for k, q in enumerate(props) if k != i and q is not None]
                if fp.x0 > room.x0 + 0.05 and fp.x1 < room.x1 - 0.05 and not any(_overlap(fp, o) for o in others):
                    props[i] = moved
                    break
            else:
                props[i] = None
        else:
            mark = marks[i]
            for _ in range(20):
                x = round(mark.centre[0] + float(rng.choice([-1, 1]) * rng.uniform(0.5, 1.2)), 3)
                moved = replace(mark, centre=(x, *mark.centre[1:]))
                same_wall = [m for k, m in enumerate(marks) if k != i and m is not None and m.normal == mark.normal
                             and abs(m.centre[1] - mark.centre[1]) < 0.01]
                if x - mark.width / 2 > room.x0 + 0.1 and x + mark.width / 2 < room.x1 - 0.1 and not any(
                        _overlap(_wall_rect(moved), _wall_rect(m), 0.05) for m in same_wall):
                    marks[i] = moved
                    break
            else:
                marks[i] = None
    names = [(layout.props[i] if what == "prop" else layout.landmarks[i]).name for what, i in chosen]
    return replace(layout, props=tuple(p for p in props if p is not None),
                   landmarks=tuple(m for m in marks if m is not None)), names


def _wall_rect(mark: Landmark) -> Rect:
    """A wall landmark's extent on its wall: x across, z up (as a Rect's x and y)."""
    x, _, z = mark.centre
    return Rect(x - mark.width / 2, x + mark.width / 2, z - mark.height / 2, z + mark.height / 2)


# ---------------------------------------------------------------------------------------
def _signs(p, aisles, shelves, y0, y1):
    """A hanging double-sided sign over both ends of each aisle, and a label on every row end."""
    for a, aisle in enumerate(aisles):
        cx = (aisle.x0 + aisle.x1) / 2
        for end, y, ny in (("south", y0, -1.0), ("north", y1, 1.0)):
            yield Landmark("sign", f"sign-{a}-{end}", (cx, y, p.shelf_height + 0.45), (0.0, ny),
                           min(1.0, aisle.x1 - aisle.x0 - 0.2), 0.4, f"sign-{a}", double_sided=True)
    for r, row in enumerate(shelves):
        cx, w = (row.x0 + row.x1) / 2, row.x1 - row.x0
        for end, y, ny in (("south", y0, -1.0), ("north", y1, 1.0)):
            yield Landmark("endcap", f"endcap-{r}-{end}", (cx, y + ny * 0.002, 1.15), (0.0, ny),
                           w * 0.8, 0.5, f"endcap-{r}-{end}")


def _wall_landmarks(p, rng, room, aisles, shelves):
    """Posters, windows and clocks on the north and south walls, one slot per aisle end
    (what the camera sees ahead at the end of an aisle) and one per row end."""
    out, poster, window, board = [], 0, 0, 0
    slots = []
    for wall_y, normal in ((0.0, 1.0), (room.y1, -1.0)):
        wall = "south" if normal > 0 else "north"
        for a, aisle in enumerate(aisles):
            slots.append((wall, wall_y, normal, (aisle.x0 + aisle.x1) / 2, f"a{a}"))
        for r, row in enumerate(shelves):
            slots.append((wall, wall_y, normal, (row.x0 + row.x1) / 2, f"r{r}"))
    placed: dict[str, list[Rect]] = {"south": [], "north": []}
    for wall, wall_y, normal, x, slot in slots:
        if rng.random() >= p.landmark_density:
            continue
        kind = str(rng.choice(["poster", "window", "clock", "board"], p=[0.4, 0.3, 0.1, 0.2]))
        if kind == "poster":
            w = float(rng.uniform(0.5, 0.8))
            w, h, z = w, round(w * 1.4, 3), 1.55
        else:
            w, h, z = {"window": (1.1, 1.6, 1.75), "board": (1.2, 0.8, 1.6), "clock": (0.4, 0.4, 2.3)}[kind]
        x = float(np.clip(x, w / 2 + 0.1, room.x1 - w / 2 - 0.1))  # keep clear of the corners
        extent = Rect(x - w / 2, x + w / 2, z - h / 2, z + h / 2)
        if any(_overlap(extent, other, 0.1) for other in placed[wall]):
            continue  # the neighbouring slot's landmark is in the way
        placed[wall].append(extent)
        y = wall_y + normal * 0.003
        if kind == "poster":
            out.append(Landmark("poster", f"poster-{wall}-{slot}", (x, y, z), (0.0, normal), w, h, f"poster-{poster}"))
            poster += 1
        elif kind == "window":
            out.append(Landmark("window", f"window-{wall}-{slot}", (x, y, z), (0.0, normal), w, h,
                                f"window-{window}", emissive=1.0))
            window += 1
        elif kind == "board":
            out.append(Landmark("board", f"board-{wall}-{slot}", (x, y, z), (0.0, normal), w, h, f"board-{board}"))
            board += 1
        else:
            out.append(Landmark("clock", f"clock-{wall}-{slot}", (x, y, z), (0.0, normal), w, h, "clock"))
    # High windows on the side walls, seen over the shelves.
    for wall_x, normal in ((0.0, 1.0), (room.x1, -1.0)):
        for k in range(p.bays_per_row):
            if rng.random() < p.landmark_density:
                y = aisles[0].y0 + (k + 0.5) * p.bay_width
                out.append(Landmark("window", f"window-side-{'w' if normal > 0 else 'e'}{k}",
                                    (wall_x + normal * 0.003, y, 2.55), (normal, 0.0), 0.8, 0.6,
                                    f"window-{window}", emissive=1.0))
                window += 1
    # The side walls at the ends of the corridors, which the camera faces all along them:
    # a door under an EXIT sign, or a poster, notice board or window.
    corridors_y = (p.corridor_width / 2, room.y1 - p.corridor_width / 2)
    for wall_x, normal in ((0.0, 1.0), (room.x1, -1.0)):
        side = "w" if normal > 0 else "e"
        for c, y in zip(("south", "north"), corridors_y):
            if rng.random() >= min(1.0, 2 * p.landmark_density):
                continue
            x = wall_x + normal * 0.003
            kind = str(rng.choice(["door", "poster", "board", "window"], p=[0.4, 0.25, 0.2, 0.15]))
            name = f"{kind}-{side}-{c}"
            if kind == "door":
                out.append(Landmark("door", name, (x, y, 1.05), (normal, 0.0), 1.0, 2.1, "door"))
                out.append(Landmark("exit", f"exit-{side}-{c}", (x, y, 2.35), (normal, 0.0), 0.5, 0.2, "exit"))
            elif kind == "poster":
                w = float(rng.uniform(0.6, 0.9))
                out.append(Landmark("poster", name, (x, y, 1.55), (normal, 0.0), w, round(w * 1.4, 3),
                                    f"poster-{poster}"))
                poster += 1
            elif kind == "board":
                out.append(Landmark("board", name, (x, y, 1.6), (normal, 0.0), 1.4, 0.9, f"board-{board}"))
                board += 1
            else:
                out.append(Landmark("window", name, (x, y, 1.75), (normal, 0.0), 1.1, 1.6, f"window-{window}",
                                    emissive=1.0))
                window += 1
    return out


def _props(p, rng, room, aisles, shelves, corridors):
    """The circulation desk, plants, book carts, benches and chairs along the end walls."""
    props = []
    south, north = corridors
    # The desk: in the south corridor against the wall, on a seeded side.
    lo, hi = max(1.1, room.x1 * 0.55), room.x1 - 1.1
    desk_x = float(rng.uniform(lo, max(lo, hi)))
    if hi >= lo:  # a floor too narrow for it has no desk
        props.append(Prop("desk", "desk", round(desk_x, 3), 0.4, 2.0, 0.7, 0.95, (0.45, 0.3, 0.2)))
    for wall, y_wall, sign in (("south", south.y0, 1.0), ("north", north.y1, -1.0)):
        x = 0.5
        while x < room.x1 - 0.5:
            if rng.random() < p.landmark_density * 0.8:
                kind = str(rng.choice(["plant", "cart", "bench", "chair", "lowshelf"],
                                      p=[0.25, 0.2, 0.1, 0.15, 0.3]))
                w, d, h, colour = {
                    "plant": (0.45, 0.45, 1.3, (0.15, 0.45, 0.15)),
                    "cart": (0.9, 0.45, 1.0, (0.35, 0.35, 0.4)),
                    "bench": (1.2, 0.4, 0.45, (0.55, 0.35, 0.2)),
                    "chair": (0.5, 0.5, 0.9, tuple(float(c) for c in rng.uniform(0.15, 0.7, 3))),
                    "lowshelf": (float(rng.choice([1.0, 1.5, 2.0])), 0.35, 1.05, (0.59, 0.42, 0.27)),
                }[kind]
                fp = Rect(x, x + w, y_wall + sign * 0.05, y_wall + sign * (0.05 + d))
                fp = Rect(fp.x0, fp.x1, min(fp.y0, fp.y1), max(fp.y0, fp.y1))
                if fp.x1 < room.x1 - 0.05 and not any(_overlap(fp, q.footprint, 0.1) for q in props):
                    cx, cy = (fp.x0 + fp.x1) / 2, (fp.y0 + fp.y1) / 2
                    texture = {"cart": "cart", "lowshelf": f"low-{int(rng.integers(LOWSHELF_TEXTURES))}"}.get(kind, "")
                    props.append(Prop(kind, f"{kind}-{wall}-{len(props)}", round(cx, 3), round(cy, 3), w, d, h,
                                      tuple(round(float(c), 3) for c in colour), texture))
                x += w + float(rng.uniform(0.3, 1.5))
            else:
                x += float(rng.uniform(0.6, 1.6))
    return props


def _overlap(a: Rect, b: Rect, gap: float = 0.0) -> bool:
    return a.x0 < b.x1 + gap and b.x0 < a.x1 + gap and a.y0 < b.y1 + gap and b.y0 < a.y1 + gap


def _check(condition: bool, message: str) -> None:
    if not condition:
        raise ValueError(message)


def _known(cls, data: dict) -> dict:
    names = {f.name for f in fields(cls)}
    unknown = set(data) - names
    if unknown:
        raise ValueError(f"unknown {cls.__name__} fields: {', '.join(sorted(unknown))}")
    return dict(data)
