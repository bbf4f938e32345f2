"""The renderer's GLSL programs, and the shadow-map lookup's variants made by defines.

The lookup is one source compiled per (PCF kernel, gather): its kernel radius, the
atlas layout and the cube faces' coordinates are written in as ``#define`` lines
after ``#version``, so each variant's loops unroll to its kernel.
"""
from __future__ import annotations

import moderngl

from ..assets import read_shader, read_text
from . import cube_faces


def scene_program(ctx: moderngl.Context) -> moderngl.Program:
    """The lit scene (ambient only when ``u_ambient_only``)."""
    return ctx.program(vertex_shader=read_text("shaders/scene.vert.glsl"),
                       fragment_shader=read_shader("scene.frag.glsl"))


def flat_program(ctx: moderngl.Context) -> moderngl.Program:
    """One colour a face orientation, for volumes, silhouettes and the light's marker."""
    return ctx.program(vertex_shader=read_text("shaders/flat.vert.glsl"),
                       fragment_shader=read_text("shaders/flat.frag.glsl"))


def volume_program(ctx: moderngl.Context) -> moderngl.Program:
    """Shadow volumes extruded by a geometry shader from ``TRIANGLES_ADJACENCY``."""
    return ctx.program(vertex_shader=read_text("shaders/volume.vert.glsl"),
                       geometry_shader=read_text("shaders/volume.geom.glsl"),
                       fragment_shader=read_text("shaders/flat.frag.glsl"))


def shadow_map_source(pcf: int, gather: bool) -> str:
    """The lookup's fragment shader for a ``pcf`` x ``pcf`` kernel, read by ``textureGather`` or not."""
    defines = (("#extension GL_ARB_gpu_shader5 : require\n" if gather else "")
               + f"#define PCF_RADIUS {(pcf - 1) // 2}\n#define GATHER {int(gather)}\n"
               f"#define ATLAS_COLUMNS {cube_faces.COLUMNS}\n"
               f"#define MAP_NEAR {cube_faces.NEAR!r}\n#define MAP_FAR {cube_faces.FAR!r}\n{cube_faces.glsl_face_coords()}")
    return read_shader("scene_shadowmap.frag.glsl").replace("#version 330\n", "#version 330\n" + defines, 1)


class ShadowMapPrograms:
    """The lookup's programs, compiled once per variant on first use."""

    def __init__(self, ctx: moderngl.Context):
        self.ctx = ctx
        self._programs: dict[tuple[int, bool], moderngl.Program] = {}

    def uses_gather(self, pcf: int, size: int) -> bool:
        # A compared textureGather (GL 4.0, or GL_ARB_gpu_shader5) reads a PCF kernel's
        # texels for about a quarter of what bilinear taps cost on llvmpipe; it is used
        # where the kernel stays inside the tile's border (the taps clamp to the tile).
        return (pcf > 1 and cube_faces.border_texels(size) > (pcf - 1) // 2
                and (self.ctx.version_code >= 400 or "GL_ARB_gpu_shader5" in self.ctx.extensions))

    def get(self, pcf: int, size: int) -> moderngl.Program:
        """The program for a ``pcf`` kernel on a map of ``size`` texels a face."""
        key = pcf, self.uses_gather(pcf, size)
        if key not in self._programs:
            self._programs[key] = self.ctx.program(vertex_shader=read_text("shaders/scene.vert.glsl"),
                                                   fragment_shader=shadow_map_source(*key))
        return self._programs[key]

    def release(self) -> None:
        for program in self._programs.values():
            program.release()
        self._programs.clear()
