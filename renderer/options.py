"""The names a frame is chosen by (technique, volume builder, overlays, what is read back and
which buffer the pass view shows) and ``RenderOptions``.

Each set of names is one ``StrEnum``, defined here only: the command line takes its
choices from it, and :meth:`Choice.check` is the one place a name is validated.
The members are strings, so ``"zfail" == Technique.ZFAIL``.
"""
from __future__ import annotations

from dataclasses import dataclass
from enum import StrEnum

from . import cube_faces


class Choice(StrEnum):
    """A closed set of names; ``repr`` is the name's own, as argparse shows choices."""

    def __repr__(self) -> str:
        return repr(self.value)

    @classmethod
    def check(cls, value, what: str) -> Choice:
        """``value`` as a member, or a ValueError naming ``what`` and the names allowed."""
        try:
            return cls(value)
        except ValueError:
            raise ValueError(f"unknown {what} {value!r}: use {', '.join(cls)}") from None


class Technique(Choice):
    """How the frame's shadows are made."""

    ZPASS = "zpass"
    ZFAIL = "zfail"
    AUTO = "auto"  # z-pass or z-fail per occluder
    NONE = "none"
    SHADOWMAP = "shadowmap"


class VolumeBuilder(Choice):
    """Who builds the shadow volumes: numpy on the CPU, or a geometry shader."""

    CPU = "cpu"
    GPU = "gpu"


class Overlay(Choice):
    """What may be drawn over the frame to show how it was made."""

    SILHOUETTES = "silhouettes"
    VOLUMES = "volumes"
    STENCIL = "stencil"
    SHADOWMAP = "shadowmap"
    SCISSOR = "scissor"  # each volume's scissor rectangle (renderer.scissor)


class Readback(Choice):
    """What ``ShadowRenderer.render`` copies back from the GPU into the frame.

    Buffers are named as GL, ModernGL and ``Frame`` name them ("color"); the prose says colour.
    """

    ALL = "all"  # color, depth and stencil
    COLOR = "color"
    STENCIL = "stencil"  # color and stencil (the heat map's)
    NONE = "none"  # nothing: the GPU work is finished, nothing copied (the benchmark)


class PassBuffer(Choice):
    """Which buffer the pass view shows, as the pass left it."""

    COLOR = "color"
    DEPTH = "depth"
    STENCIL = "stencil"


TECHNIQUES = tuple(Technique)
VOLUME_TECHNIQUES = (Technique.ZPASS, Technique.ZFAIL, Technique.AUTO)
COUNTING_METHODS = (Technique.ZPASS, Technique.ZFAIL)  # what auto chooses between, per occluder
OVERLAYS = tuple(Overlay)
VOLUME_BUILDERS = tuple(VolumeBuilder)
PCF_KERNELS = (1, 3, 5, 7)


def gets_caps(method: str, caps: bool) -> bool:
    """Whether an occluder counted by ``method`` has capped volumes when ``caps`` is asked:
    z-fail counts from infinity and needs both caps; z-pass never reaches them."""
    return caps and method == Technique.ZFAIL


@dataclass(frozen=True)
class RenderOptions:
    """What a frame shows and how its shadows are made; checked when made.

    technique : a :class:`Technique` name
    caps : cap the z-fail volumes (without caps z-fail miscounts: the lesson of capping)
    overlays : a set of :class:`Overlay` names
    depth_clamp : clamp the volumes' far ends instead of an infinite far plane
    shadowmap_size : texels a cube face of the shadow map (16..4096)
    bias : constant depth bias of the shadow-map test, metres
    slope_bias : slope-scaled bias, in texel sizes times tan(angle of incidence)
    pcf : side of the PCF kernel in texels (1: off, 3, 5 or 7)
    map_room : draw the room into the shadow map too (only the casters otherwise: the
        room, convex around the light, cannot shadow itself; with it, its walls show acne)
    volumes : who builds the shadow volumes, a :class:`VolumeBuilder` name
    scissor : clip each volume's fill to the screen rectangle where it can shadow
        something (``visilab.renderer.scissor``); the counts are the same either way.
        Off by default: on this CPU rasteriser the rectangles' 2.7 ms cost what the
        20% less fill saves (``visilab bench render``)
    """

    technique: Technique = Technique.ZFAIL
    caps: bool = True
    overlays: frozenset = frozenset()
    depth_clamp: bool = False
    shadowmap_size: int = 512
    bias: float = 0.01
    slope_bias: float = 0.7
    pcf: int = 1
    map_room: bool = False
    volumes: VolumeBuilder = VolumeBuilder.CPU
    scissor: bool = False

    def __post_init__(self):
        # Frozen: the checked names replace the given strings through object.__setattr__.
        object.__setattr__(self, "technique", Technique.check(self.technique, "technique"))
        object.__setattr__(self, "overlays", frozenset(Overlay.check(name, "overlay") for name in sorted(self.overlays)))
        object.__setattr__(self, "volumes", VolumeBuilder.check(self.volumes, "volume builder"))
        cube_faces.check_size(self.shadowmap_size)
        if self.pcf not in PCF_KERNELS:
            raise ValueError(f"PCF kernel must be one of {', '.join(map(str, PCF_KERNELS))} texels, got {self.pcf}")
        if not (abs(self.bias) < float("inf") and abs(self.slope_bias) < float("inf")):
            raise ValueError("the shadow-map biases must be finite numbers")
