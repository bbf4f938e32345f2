"""The passes of a frame (shadow volumes or shadow map) as plain data.

Each pass is a frozen value: what it draws, which writes are on, the depth test,
culling and the stencil test and operations per face. A frame is a list of passes.
The GL module applies them; the GUI shows them as "what is the GPU doing now"; the
tests check them without a GL context.
"""
from __future__ import annotations

from dataclasses import dataclass

VOLUME_TECHNIQUES = ("zpass", "zfail", "auto")
TECHNIQUES = (*VOLUME_TECHNIQUES, "none", "shadowmap")
CUBE_FACES = ("+x", "-x", "+y", "-y", "+z", "-z")  # the order of renderer.cube_faces.FACES


@dataclass(frozen=True)
class StencilOps:
    """``glStencilOp(fail, zfail, zpass)`` for one face orientation."""

    stencil_fail: str = "keep"
    depth_fail: str = "keep"
    depth_pass: str = "keep"

    def __str__(self) -> str:
        changes = [f"{when} {op}" for when, op in (("stencil fail", self.stencil_fail), ("depth fail", self.depth_fail),
                                                   ("depth pass", self.depth_pass)) if op != "keep"]
        return ", ".join(changes) or "keep"


KEEP = StencilOps()


@dataclass(frozen=True)
class Pass:
    name: str
    draws: str  # "scene", "volumes:zpass", "volumes:zfail", "shadowmap_face:K", "silhouettes", "volume_overlay", "light"
    purpose: str
    target: str = "frame"  # frame, shadow map
    color_write: bool = True
    depth_write: bool = True
    depth_func: str = "less"  # less, lequal, equal, always
    cull: str = "back"  # back, front, none
    stencil_func: str | None = None  # None: stencil test off; else always, equal, notequal
    stencil_ref: int = 0
    front: StencilOps = KEEP
    back: StencilOps = KEEP
    blend: bool = False
    depth_clamp: bool = False
    shading: str = "lit"  # lit, ambient, flat, depth (shadow-map faces), shadowmap

    def stencil_summary(self) -> str:
        if self.stencil_func is None:
            return "off"
        test = "always" if self.stencil_func == "always" else f"{self.stencil_func} {self.stencil_ref}"
        if self.front == self.back == KEEP:
            return f"test {test}"
        return f"test {test}; front: {self.front}; back: {self.back}"


ZPASS_OPS = (StencilOps(depth_pass="incr_wrap"), StencilOps(depth_pass="decr_wrap"))
ZFAIL_OPS = (StencilOps(depth_fail="decr_wrap"), StencilOps(depth_fail="incr_wrap"))


def volume_pass(method: str, depth_clamp: bool) -> Pass:
    """Count volume crossings into the stencil, both faces in one draw (two-sided stencil)."""
    front, back = ZPASS_OPS if method == "zpass" else ZFAIL_OPS
    purpose = (
        "z-pass: count the volume faces in front of each pixel: +1 entering (front), -1 leaving (back)"
        if method == "zpass"
        else "z-fail (Carmack's reverse): count the faces behind each pixel, from infinity: +1 back, -1 front"
    )
    return Pass(
        name=f"volumes ({method})", draws=f"volumes:{method}", purpose=purpose,
        color_write=False, depth_write=False, depth_func="less", cull="none",
        stencil_func="always", front=front, back=back, depth_clamp=depth_clamp, shading="flat",
    )


def frame_passes(technique: str, methods_used: set[str], overlays: frozenset[str] = frozenset(),
                 depth_clamp: bool = False, map_room: bool = False, map_front_faces_only: bool = False) -> list[Pass]:
    """The passes of one frame.

    ``methods_used`` is the set of counting methods some occluder uses this frame
    (``{"zpass"}``, ``{"zfail"}`` or both for ``auto``); ``map_room`` and
    ``map_front_faces_only`` are :func:`shadow_map_passes`'.
    """
    if technique not in TECHNIQUES:
        raise ValueError(f"unknown technique {technique!r}: use {', '.join(TECHNIQUES)}")
    if technique == "none":
        passes = [Pass("lit scene", "scene", "draw the scene fully lit, no shadows")]
    elif technique == "shadowmap":
        passes = shadow_map_passes(map_room, map_front_faces_only)
    else:
        passes = [Pass("ambient", "scene", "lay down depth and the ambient colour everywhere", shading="ambient")]
        passes += [volume_pass(method, depth_clamp) for method in ("zpass", "zfail") if method in methods_used]
        passes.append(Pass(
            "lit", "scene", "add diffuse and specular light where the stencil count is 0 (outside every volume)",
            depth_write=False, depth_func="equal", stencil_func="equal", stencil_ref=0,
        ))
    if "volumes" in overlays and technique in VOLUME_TECHNIQUES:
        passes.append(Pass("volume overlay", "volume_overlay", "show the volumes translucent: front faces warm, back faces cool",
                           depth_write=False, cull="none", blend=True, shading="flat"))
    if "silhouettes" in overlays:
        passes.append(Pass("silhouettes", "silhouettes", "draw the silhouette edges the volumes are extruded from",
                           depth_write=False, depth_func="lequal", shading="flat"))
    passes.append(Pass("light", "light", "mark the point light", depth_write=False, shading="flat"))
    return passes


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
    faces = [Pass(f"shadow map {name}", f"shadowmap_face:{k}",
                  f"from the light looking along {name}: keep the depth of the nearest "
                  f"{'surface' if map_room else 'caster'} in that face's tile"
                  + (" (front faces: the nearest surface of a closed caster is one)" if front_faces_only
                     else " (both sides: an open caster's back faces occlude too)"),
                  target="shadow map", color_write=False, cull="back" if front_faces_only else "none", shading="depth")
             for k, name in enumerate(CUBE_FACES)]
    return faces + [
        Pass("lit (shadow map)", "scene",
             "ambient everywhere; diffuse and specular scaled by the share of PCF taps the map lights (a tap lights "
             "the point when it is no farther from the light than the map's depth plus the bias); alpha keeps that share",
             shading="shadowmap"),
    ]
