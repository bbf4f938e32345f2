"""Everything that fixes a synthetic dataset: the seed, the sizes and all the knobs.

A :class:`SynthConfig` round-trips through ``to_dict`` / ``from_dict`` (that is what
``metadata.json`` stores), so a dataset can be re-rendered from its metadata.
"""
from __future__ import annotations

from dataclasses import asdict, dataclass, field

import numpy as np

from .layout import LibraryParams, _check, _known
from .lighting import DAY, EVENING, Lighting
from .motion import MotionParams
from .route import CameraParams

GENERATOR_VERSION = 3  # bump whenever the same config would render different images
TRAVERSALS = ("map", "query")


@dataclass(frozen=True)
class QueryParams:
    """How the query run differs from the map run (besides its lighting).

    Parameters
    ----------
    lateral_offset : float
        Metres to the left of the map run's line (negative: right).
    heading_offset_deg : float
        Amplitude of the heading difference, ``A * sin(2 pi s / heading_period_m)``.
    heading_period_m : float
        Route length over which that heading difference swings once both ways.
    moved_objects : int
        Props (plants, carts, chairs, benches) slid along their wall or removed.
    phase : float in [0, 1)
        Query frames lie this fraction of a step after the map frames.
    """

    lateral_offset: float = 0.2
    heading_offset_deg: float = 6.0
    heading_period_m: float = 6.0
    moved_objects: int = 3
    phase: float = 0.5

    def __post_init__(self):
        _check(abs(self.lateral_offset) <= 0.5, f"lateral offset must be within 0.5 m, got {self.lateral_offset}")
        _check(abs(self.heading_offset_deg) <= 45, f"heading offset must be within 45 degrees, got {self.heading_offset_deg}")
        _check(self.heading_period_m > 0, f"heading period must be positive, got {self.heading_period_m}")
        _check(self.moved_objects >= 0, f"moved objects must be zero or more, got {self.moved_objects}")
        _check(0.0 <= self.phase < 1.0, f"phase must be in [0, 1), got {self.phase}")

    def to_dict(self) -> dict:
        return asdict(self)

    @classmethod
    def from_dict(cls, data: dict) -> QueryParams:
        return cls(**_known(cls, data))


@dataclass(frozen=True)
class SynthConfig:
    """A whole synthetic dataset: two traversals of one library."""

    seed: int = 0
    frames: int = 500
    size: tuple[int, int] = (320, 240)
    library: LibraryParams = field(default_factory=LibraryParams)
    camera: CameraParams = field(default_factory=CameraParams)
    query: QueryParams = field(default_factory=QueryParams)
    motion: MotionParams = field(default_factory=MotionParams)
    map_lighting: Lighting = DAY
    query_lighting: Lighting = EVENING

    def __post_init__(self):
        _check(isinstance(self.seed, int) and 0 <= self.seed < 2**63, f"seed must be a whole number >= 0, got {self.seed!r}")
        _check(isinstance(self.frames, int) and self.frames >= 2, f"frames must be at least 2, got {self.frames!r}")
        w, h = self.size
        _check(0 < int(w) <= 8192 and 0 < int(h) <= 8192, f"size sides must be in 1..8192, got {self.size}")
        object.__setattr__(self, "size", (int(w), int(h)))

    def lighting(self, traversal: str) -> Lighting:
        return {"map": self.map_lighting, "query": self.query_lighting}[_traversal(traversal)]

    def to_dict(self) -> dict:
        return {
            "seed": self.seed,
            "frames": self.frames,
            "size": list(self.size),
            "library": self.library.to_dict(),
            "camera": self.camera.to_dict(),
            "query": self.query.to_dict(),
            "motion": self.motion.to_dict(),
            "map_lighting": self.map_lighting.to_dict(),
            "query_lighting": self.query_lighting.to_dict(),
        }

    @classmethod
    def from_dict(cls, data: dict) -> SynthConfig:
        data = _known(cls, data)
        return cls(
            seed=int(data.get("seed", 0)),
            frames=int(data.get("frames", 500)),
            size=tuple(data.get("size", (320, 240))),
            library=LibraryParams.from_dict(data.get("library", {})),
            camera=CameraParams.from_dict(data.get("camera", {})),
            query=QueryParams.from_dict(data.get("query", {})),
            motion=MotionParams.from_dict(data.get("motion", {})),
            map_lighting=Lighting.from_dict(data["map_lighting"]) if "map_lighting" in data else DAY,
            query_lighting=Lighting.from_dict(data["query_lighting"]) if "query_lighting" in data else EVENING,
        )

    def streams(self) -> dict[str, np.random.Generator]:
        """Independent random streams, one per part, so that a knob of one part does not
        reshuffle the others."""
        names = ("layout", "textures", "moves", "map_lights", "query_lights", "map_motion", "query_motion")
        children = np.random.SeedSequence(self.seed).spawn(len(names))
        return {name: np.random.default_rng(child) for name, child in zip(names, children)}


def _traversal(name: str) -> str:
    if name not in TRAVERSALS:
        raise ValueError(f"traversal must be 'map' or 'query', got {name!r}")
    return name


def with_overrides(config: SynthConfig, overrides: dict[str, str]) -> SynthConfig:
    """``config`` with knobs set from text, e.g. ``{"library.aisles": "6", "query.lateral_offset": "0.3"}``.

    Each value is converted to the type of the knob it replaces; a wrong name or value
    is a ``ValueError`` naming it.
    """
    data = config.to_dict()
    for dotted, text in overrides.items():
        *parents, leaf = dotted.split(".")
        node = data
        for part in parents:
            if not isinstance(node.get(part), dict):
                raise ValueError(f"unknown knob {dotted!r}: {part!r} is not a section ({', '.join(_sections(data))})")
            node = node[part]
        if leaf not in node or isinstance(node[leaf], dict):
            known = ", ".join(sorted(k for k, v in node.items() if not isinstance(v, dict)))
            raise ValueError(f"unknown knob {dotted!r} (known here: {known})")
        node[leaf] = _convert(dotted, text, node[leaf])
    try:
        return SynthConfig.from_dict(data)
    except TypeError as exc:
        raise ValueError(f"bad knob value: {exc}") from None


def _sections(data: dict) -> list[str]:
    return [k for k, v in data.items() if isinstance(v, dict)]


def _convert(name: str, text: str, like):
    try:
        if isinstance(like, bool):
            if text.lower() not in ("true", "false", "1", "0", "yes", "no"):
                raise ValueError(text)
            return text.lower() in ("true", "1", "yes")
        if isinstance(like, int):
            return int(text)
        if isinstance(like, float):
            value = float(text)
            if not abs(value) < float("inf"):
                raise ValueError(text)
            return value
        if isinstance(like, list):
            values = [type(like[0])(v) for v in text.split(",")]
            if len(values) != len(like):
                raise ValueError(text)
            return values
        return text
    except ValueError:
        raise ValueError(f"knob {name!r} wants a value like {like!r}, got {text!r}") from None
