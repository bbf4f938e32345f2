"""The point light's shadow map on the GPU: one depth texture holding six cube faces.

Why an atlas and not ``ctx.depth_texture_cube``: ModernGL cannot attach one face of
a cube texture to a framebuffer (it would take raw GL outside the stencil module);
six viewports into one depth texture need nothing but ModernGL. The faces are drawn
depth only (no colour attachment, an empty fragment stage), the cheapest thing a
rasteriser can do, which matters on llvmpipe. The bias is a distance in metres
along the face's axis; the lookup turns the biased distance into the face's window
depth and lets the texture unit compare (and, for PCF, filter) it. The
face geometry (matrices, tiles, the unfolded cross) is in ``visilab.renderer.cube_faces``.
"""
from __future__ import annotations

import moderngl
import numpy as np

from ..assets import read_text
from . import cube_faces


class ShadowMap:
    """A shadow-map atlas of ``size`` x ``size`` texels a face, reallocated on resize."""

    def __init__(self, ctx: moderngl.Context, size: int):
        self.ctx = ctx
        self.program = ctx.program(vertex_shader=read_text("shaders/shadow_depth.vert.glsl"),
                                   fragment_shader=read_text("shaders/shadow_depth.frag.glsl"))
        self.size = 0
        self.texture = self.fbo = None
        self.resize(size)

    def resize(self, size: int) -> None:
        cube_faces.check_size(size)
        if size == self.size:
            return
        self._release_targets()
        self.texture = self.ctx.depth_texture(cube_faces.atlas_shape(size))
        self.texture.repeat_x = self.texture.repeat_y = False
        self.fbo = self.ctx.framebuffer(depth_attachment=self.texture)
        # The lookup's samplers compare in the texture unit (GL_LEQUAL): nearest is one
        # texel's verdict, linear a bilinear 2x2 PCF per tap.
        self.samplers = {
            name: self.ctx.sampler(texture=self.texture, filter=(mode, mode), compare_func="<=",
                                   repeat_x=False, repeat_y=False)
            for name, mode in (("nearest", moderngl.NEAREST), ("linear", moderngl.LINEAR))}
        self.size = size

    def clear(self) -> None:
        self.fbo.viewport = (0, 0, *cube_faces.atlas_shape(self.size))
        self.fbo.depth_mask = True
        self.fbo.use()
        self.fbo.clear(depth=1.0)

    def select_face(self, face: int, view_projections: np.ndarray) -> None:
        """Aim the framebuffer at ``face``'s tile (before ``gl_stencil.apply`` calls ``use``)."""
        self.fbo.viewport = cube_faces.tile_viewport(face, self.size)
        self.program["u_view_proj"].write(view_projections[face].T.astype(np.float32).copy())

    def read(self) -> np.ndarray:
        """Distances along each face's axis, (2 * size, 3 * size) float32, bottom row first
        (as GL stores it); ``cube_faces.NOTHING`` where the face saw nothing."""
        width, height = cube_faces.atlas_shape(self.size)
        window = np.frombuffer(self.texture.read(), np.float32).reshape(height, width)
        return cube_faces.linear_depth(window)

    def bind(self, pcf: int, location: int = 0) -> None:
        """Bind the map for the lookup, with the sampler that kernel needs."""
        self.samplers["nearest" if pcf == 1 else "linear"].use(location)

    def unbind(self, location: int = 0) -> None:
        self.samplers["nearest"].clear(location)

    def _release_targets(self) -> None:
        for sampler in getattr(self, "samplers", {}).values():
            sampler.release()
        for thing in (self.fbo, self.texture):
            if thing is not None:
                thing.release()

    def release(self) -> None:
        self._release_targets()
        self.program.release()
