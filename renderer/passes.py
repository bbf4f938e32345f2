"""The passes of a frame (shadow volumes or shadow map) as plain data.

Each pass is a frozen value: what it draws, which writes are on, the depth test,
culling and the stencil test and operations per face. A frame is a list of passes.
The GL module applies them; the GUI shows them as "what is the GPU doing now"; the
tests check them without a GL context. Every field is checked when a pass is made
(as vispy's gloo checks its presets), so a misspelt name fails there, saying which.
"""
from __future__ import annotations

import functools
from dataclasses import dataclass

from .options import COUNTING_METHODS, TECHNIQUES, VOLUME_TECHNIQUES, Choice, Overlay, Technique

__all__ = ["CUBE_FACES", "TECHNIQUES", "VOLUME_TECHNIQUES", "Cull", "DepthFunc", "Draws", "Pass", "Shading", "StencilFunc",
           "StencilOp", "StencilOps", "Target", "frame_passes", "shadow_map_passes", "volume_pass"]

CUBE_FACES = ("+x", "-x", "+y", "-y", "+z", "-z")  # the order of renderer.cube_faces.FACES


class Draws(Choice):
    """What a pass draws: the renderer hands each pass to the drawer of this kind."""

    SCENE = "scene"
    VOLUMES = "volumes"  # counted into the stencil; the pass names its counting method
    SHADOW_MAP_FACE = "shadowmap_face"  # one cube face of the map; the pass names the face
    SILHOUETTES = "silhouettes"
    VOLUME_OVERLAY = "volume_overlay"
    LIGHT = "light"


class Target(Choice):
    """Where a pass draws: the frame, or the shadow map's atlas."""

    FRAME = "frame"
    SHADOW_MAP = "shadow map"


class DepthFunc(Choice):
    """The depth test of a pass."""

    LESS = "less"
    LEQUAL = "lequal"
    EQUAL = "equal"
    ALWAYS = "always"


class Cull(Choice):
    """Which faces a pass culls (none: both are drawn)."""

    BACK = "back"
    FRONT = "front"
    NONE = "none"


class StencilFunc(Choice):
    """The stencil test of a pass (``glStencilFunc``)."""

    ALWAYS = "always"
    EQUAL = "equal"
    NOTEQUAL = "notequal"
    LESS = "less"
    LEQUAL = "lequal"
    GREATER = "greater"


class StencilOp(Choice):
    """What the stencil test does to the count (``glStencilOp``); the wrapping ones count volumes."""

    KEEP = "keep"
    ZERO = "zero"
    REPLACE = "replace"
    INCR = "incr"
    DECR = "decr"
    INCR_WRAP = "incr_wrap"
    DECR_WRAP = "decr_wrap"
    INVERT = "invert"


class Shading(Choice):
    """How the scene's fragments are coloured in a pass."""

    LIT = "lit"
    AMBIENT = "ambient"
    FLAT = "flat"
    DEPTH = "depth"  # shadow-map faces
    SHADOWMAP = "shadowmap"  # lit, scaled by the map's verdict


def _check_fields(value, checks: dict[str, tuple[type[Choice], str]]) -> None:
    """Replace each named string field of the frozen ``value`` by its checked member."""
    for field, (choice, what) in checks.items():
        object.__setattr__(value, field, choice.check(getattr(value, field), what))


@dataclass(frozen=True)
class StencilOps:
    """``glStencilOp(fail, zfail, zpass)`` for one face orientation."""

    stencil_fail: StencilOp = StencilOp.KEEP
    depth_fail: StencilOp = StencilOp.KEEP
    depth_pass: StencilOp = StencilOp.KEEP

    def __post_init__(self):
        _check_fields(self, {name: (StencilOp, "stencil op") for name in ("stencil_fail", "depth_fail", "depth_pass")})

    def __str__(self) -> str:
        changes = [f"{when} {op}" for when, op in (("stencil fail", self.stencil_fail), ("depth fail", self.depth_fail),
                                                   ("depth pass", self.depth_pass)) if op != "keep"]
        return ", ".join(changes) or "keep"


KEEP = StencilOps()


@dataclass(frozen=True)
class Pass:
    """One pass of a frame: the GL state it runs with and what it draws.

    ``method`` (z-pass or z-fail) belongs to a ``volumes`` pass and ``face`` (0..5, in
    ``CUBE_FACES`` order) to a ``shadowmap_face`` pass, and only to them.
    """

    name: str
    draws: Draws
    purpose: str
    target: Target = Target.FRAME
    color_write: bool = True
    depth_write: bool = True
    depth_func: DepthFunc = DepthFunc.LESS
    cull: Cull = Cull.BACK
    stencil_func: StencilFunc | None = None  # None: stencil test off
    stencil_ref: int = 0
    front: StencilOps = KEEP
    back: StencilOps = KEEP
    blend: bool = False
    depth_clamp: bool = False
    shading: Shading = Shading.LIT
    method: Technique | None = None
    face: int | None = None

    def __post_init__(self):
        if not (isinstance(self.name, str) and self.name):
            raise ValueError(f"a pass needs a name, got {self.name!r}")
        try:
            self._check()
        except ValueError as error:
            raise ValueError(f"pass {self.name!r}: {error}") from None

    def _check(self) -> None:
        _check_fields(self, {"draws": (Draws, "draws"), "target": (Target, "target"), "depth_func": (DepthFunc, "depth_func"),
                             "cull": (Cull, "cull"), "shading": (Shading, "shading")})
        if self.stencil_func is not None:
            _check_fields(self, {"stencil_func": (StencilFunc, "stencil_func")})
        for name in ("color_write", "depth_write", "blend", "depth_clamp"):
            if not isinstance(getattr(self, name), bool):
                raise ValueError(f"{name} must be True or False, got {getattr(self, name)!r}")
        if not (isinstance(self.stencil_ref, int) and 0 <= self.stencil_ref <= 255):
            raise ValueError(f"stencil_ref must be an integer in 0..255, got {self.stencil_ref!r}")
        for name in ("front", "back"):
            if not isinstance(getattr(self, name), StencilOps):
                raise ValueError(f"{name} must be StencilOps, got {getattr(self, name)!r}")
        if (self.draws == Draws.VOLUMES) != (self.method is not None):
            raise ValueError("a volumes pass, and only one, names its counting method")
        if self.method is not None and self.method not in COUNTING_METHODS:
            raise ValueError(f"unknown counting method {self.method!r}: use {', '.join(COUNTING_METHODS)}")
        if self.method is not None:
            object.__setattr__(self, "method", Technique(self.method))
        if (self.draws == Draws.SHADOW_MAP_FACE) != (self.face is not None):
            raise ValueError("a shadowmap_face pass, and only one, names its face")
        if self.face is not None and self.face not in range(len(CUBE_FACES)):
            raise ValueError(f"face must be 0..{len(CUBE_FACES) - 1}, got {self.face!r}")
        if (self.draws == Draws.SHADOW_MAP_FACE) != (self.target == Target.SHADOW_MAP):
            raise ValueError("the shadow map's faces, and only they, draw into the shadow map")

    @property
    def label(self) -> str:
        """What the pass draws, as the passes table shows it."""
        if self.method is not None:
            return f"{self.draws}, {self.method}"
        if self.face is not None:
            return f"{self.draws}:{self.face}"
        return str(self.draws)

    def stencil_summary(self) -> str:
        if self.stencil_func is None:
            return "off"
        test = "always" if self.stencil_func == "always" else f"{self.stencil_func} {self.stencil_ref}"
        if self.front == self.back == KEEP:
            return f"test {test}"
        return f"test {test}; front: {self.front}; back: {self.back}"


ZPASS_OPS = (StencilOps(depth_pass=StencilOp.INCR_WRAP), StencilOps(depth_pass=StencilOp.DECR_WRAP))
ZFAIL_OPS = (StencilOps(depth_fail=StencilOp.DECR_WRAP), StencilOps(depth_fail=StencilOp.INCR_WRAP))


def volume_pass(method: str, depth_clamp: bool) -> Pass:
    """Count volume crossings into the stencil, both faces in one draw (two-sided stencil)."""
    front, back = ZPASS_OPS if method == Technique.ZPASS else ZFAIL_OPS
    purpose = (
        "z-pass: count the volume faces in front of each pixel: +1 entering (front), -1 leaving (back)"
        if method == Technique.ZPASS
        else "z-fail (Carmack's reverse): count the faces behind each pixel, from infinity: +1 back, -1 front"
    )
    return Pass(
        name=f"volumes ({method})", draws=Draws.VOLUMES, method=method, purpose=purpose,
        color_write=False, depth_write=False, depth_func=DepthFunc.LESS, cull=Cull.NONE,
        stencil_func=StencilFunc.ALWAYS, front=front, back=back, depth_clamp=depth_clamp, shading=Shading.FLAT,
    )


def frame_passes(technique: str, methods_used: set[str], overlays: frozenset[str] = frozenset(),
                 depth_clamp: bool = False, map_room: bool = False, map_front_faces_only: bool = False) -> list[Pass]:
    """The passes of one frame.

    ``methods_used`` is the set of counting methods some occluder uses this frame
    (``{"zpass"}``, ``{"zfail"}`` or both for ``auto``); ``map_room`` and
    ``map_front_faces_only`` are :func:`shadow_map_passes`'.
    """
    return list(_frame_passes(Technique.check(technique, "technique"), frozenset(methods_used), frozenset(overlays),
                              depth_clamp, map_room, map_front_faces_only))


@functools.lru_cache(maxsize=256)
def _frame_passes(technique: Technique, methods_used: frozenset, overlays: frozenset, depth_clamp: bool, map_room: bool,
                  map_front_faces_only: bool) -> tuple[Pass, ...]:
    # Made once per combination: checking each pass costs ~0.2 ms a frame otherwise.
    if technique == Technique.NONE:
        passes = [Pass("lit scene", Draws.SCENE, "draw the scene fully lit, no shadows")]
    elif technique == Technique.SHADOWMAP:
        passes = shadow_map_passes(map_room, map_front_faces_only)
    else:
        passes = [Pass("ambient", Draws.SCENE, "lay down depth and the ambient colour everywhere", shading=Shading.AMBIENT)]
        passes += [volume_pass(method, depth_clamp) for method in COUNTING_METHODS if method in methods_used]
        passes.append(Pass(
            "lit", Draws.SCENE, "add diffuse and specular light where the stencil count is 0 (outside every volume)",
            depth_write=False, depth_func=DepthFunc.EQUAL, stencil_func=StencilFunc.EQUAL, stencil_ref=0,
        ))
    if Overlay.VOLUMES in overlays and technique in VOLUME_TECHNIQUES:
        passes.append(Pass("volume overlay", Draws.VOLUME_OVERLAY,
                           "show the volumes translucent: front faces warm, back faces cool",
                           depth_write=False, cull=Cull.NONE, blend=True, shading=Shading.FLAT))
    if Overlay.SILHOUETTES in overlays:
        passes.append(Pass("silhouettes", Draws.SILHOUETTES, "draw the silhouette edges the volumes are extruded from",
                           depth_write=False, depth_func=DepthFunc.LEQUAL, shading=Shading.FLAT))
    passes.append(Pass("light", Draws.LIGHT, "mark the point light", depth_write=False, shading=Shading.FLAT))
    return tuple(passes)


# (map_room, front_faces_only) -> a face pass's purpose: whole sentences, one a case, so that the
# window can translate each (the face's name is in the pass's own name).
FACE_PURPOSES = {
    (False, False): "from the light through this cube face: keep the depth of the nearest caster in the face's tile "
                    "(both sides: an open caster's back faces occlude too)",
    (False, True): "from the light through this cube face: keep the depth of the nearest caster in the face's tile "
                   "(front faces: the nearest surface of a closed caster is one)",
    (True, False): "from the light through this cube face: keep the depth of the nearest surface in the face's tile "
                   "(both sides: an open caster's back faces occlude too)",
    (True, True): "from the light through this cube face: keep the depth of the nearest surface in the face's tile "
                  "(front faces: the nearest surface of a closed caster is one)",
}


def shadow_map_passes(map_room: bool = False, front_faces_only: bool = False) -> list[Pass]:
    """Shadow mapping for a point light: six depth-only views from the light, then the eye's.

    The faces draw the casters only, unless ``map_room``: the room is convex around the
    light, so it can never shadow anything in it, and leaving it out of the map saves
    most of the map's fill (and its walls' acne; ``map_room`` puts both back).

    ``front_faces_only`` culls the back faces in the map: from a light outside every
    caster, the first surface of a closed caster along any ray is a front face, so the
    back faces cannot change the map, and they are half its fill. Open casters, or a
    light inside one, need both sides.

    The lit pass also writes the share of light the map lets through into the colour's
    alpha; that is read back as the frame's shadow mask (the map's verdict, not the
    stencil's, which this technique leaves at 0).
    """
    faces = [Pass(f"shadow map {name}", Draws.SHADOW_MAP_FACE, FACE_PURPOSES[map_room, front_faces_only],
                  target=Target.SHADOW_MAP, color_write=False, cull=Cull.BACK if front_faces_only else Cull.NONE,
                  shading=Shading.DEPTH, face=k)
             for k, name in enumerate(CUBE_FACES)]
    return faces + [
        Pass("lit (shadow map)", Draws.SCENE,
             "ambient everywhere; diffuse and specular scaled by the share of PCF taps the map lights (a tap lights "
             "the point when it is no farther from the light than the map's depth plus the bias); alpha keeps that share",
             shading=Shading.SHADOWMAP),
    ]
