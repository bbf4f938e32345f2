"""Render a synthetic-library scene offscreen on visilab's shared ModernGL context.

The only GL module of the synthetic dataset. Buffers and textures are made once per
scene; each frame is one draw call into an offscreen framebuffer, read back as an
(H, W, 3) uint8 RGB array, top row first.
"""
from __future__ import annotations

import math

import moderngl
import numpy as np

from ...assets import read_text
from ...renderer.context import shared_context
from .scene import Scene

NEAR, FAR = 0.05, 60.0
LAYER_COLUMN = 5  # of a vertex: position (3), uv (2), layer, colour (3)
ANISOTROPY = 8.0


def view_matrix(pose) -> np.ndarray:
    """World to camera for a pose ``(x, y, z, heading_deg)``: the camera looks along the
    heading, horizontally, with +z up. Row-major (4, 4) float64."""
    x, y, z, heading = (float(v) for v in pose)
    h = math.radians(heading)
    f = np.array((math.cos(h), math.sin(h), 0.0))
    up = np.array((0.0, 0.0, 1.0))
    s = np.cross(f, up)
    u = np.cross(s, f)
    eye = np.array((x, y, z))
    m = np.eye(4)
    m[0, :3], m[1, :3], m[2, :3] = s, u, -f
    m[:3, 3] = -m[:3, :3] @ eye
    return m


def projection_matrix(hfov_deg: float, width: int, height: int, near: float = NEAR, far: float = FAR) -> np.ndarray:
    """OpenGL perspective projection from a horizontal field of view. Row-major (4, 4)."""
    aspect = width / height
    fy = 1.0 / (math.tan(math.radians(hfov_deg) / 2) / aspect)
    m = np.zeros((4, 4))
    m[0, 0], m[1, 1] = fy / aspect, fy
    m[2, 2], m[2, 3] = (far + near) / (near - far), 2 * far * near / (near - far)
    m[3, 2] = -1.0
    return m


class LibraryRenderer:
    """Offscreen renderer of one :class:`~.scene.Scene`.

    Parameters
    ----------
    scene : Scene
    size : (width, height)
    ctx : moderngl.Context, optional
        Defaults to :func:`visilab.renderer.context.shared_context`.
    """

    def __init__(self, scene: Scene, size: tuple[int, int], ctx: moderngl.Context | None = None):
        self.ctx = ctx or shared_context()
        self.size = (int(size[0]), int(size[1]))
        self.hfov_deg = scene.hfov_deg
        ctx = self.ctx
        self.program = ctx.program(vertex_shader=read_text("shaders/library.vert.glsl"),
                                   fragment_shader=read_text("shaders/library.frag.glsl"))
        vertices, self._sharp_from = _stretched_last(scene)
        self.vbo = ctx.buffer(vertices.tobytes())
        self.vao = ctx.vertex_array(self.program, [(self.vbo, "3f 2f 1f 3f", "in_position", "in_uv", "in_layer",
                                                    "in_colour")])
        layers = np.ascontiguousarray(scene.layers[:, ::-1])  # GL wants the bottom row first
        n, h, w, _ = layers.shape
        self.textures = ctx.texture_array((w, h, n), 3, layers.tobytes())
        self.textures.build_mipmaps()
        # Anisotropic filtering for the stretched layers alone (signs stay legible): under
        # llvmpipe it made the whole render 5x as long when every fragment had it, even in a
        # branch (both sides run), so the stretched layers are a second draw with their sampler.
        sharp = max(1.0, min(ANISOTROPY, ctx.max_anisotropy))  # 1 = off where unsupported
        self.samplers = [ctx.sampler(texture=self.textures, filter=(moderngl.LINEAR_MIPMAP_LINEAR, moderngl.LINEAR),
                                     anisotropy=anisotropy) for anisotropy in (1.0, sharp)]
        self.program["u_textures"] = 0
        self._attachments = (ctx.renderbuffer(self.size, 4), ctx.depth_renderbuffer(self.size))
        self.fbo = ctx.framebuffer(color_attachments=[self._attachments[0]], depth_attachment=self._attachments[1])
        self.scope = ctx.scope(self.fbo, enable=moderngl.DEPTH_TEST | moderngl.CULL_FACE)
        self._projection = projection_matrix(self.hfov_deg, *self.size)

    def render(self, pose) -> np.ndarray:
        """The view from ``pose`` = (x, y, z, heading_deg): (H, W, 3) uint8 RGB, top row first."""
        mvp = (self._projection @ view_matrix(pose)).astype("f4")
        self.program["u_mvp"].write(mvp.T.tobytes())  # GL reads matrices column by column
        with self.scope:
            self.ctx.front_face = "ccw"
            self.ctx.cull_face = "back"
            self.fbo.clear(0.0, 0.0, 0.0, 1.0, depth=1.0)
            ranges = ((0, self._sharp_from), (self._sharp_from, self.vao.vertices - self._sharp_from))
            for sampler, (first, count) in zip(self.samplers, ranges, strict=True):
                if count:
                    sampler.use(0)
                    self.vao.render(moderngl.TRIANGLES, vertices=count, first=first)
            data = self.fbo.read(components=3, alignment=1)
        w, h = self.size
        return np.frombuffer(data, np.uint8).reshape(h, w, 3)[::-1].copy()

    def release(self) -> None:
        for obj in (*self.samplers, self.scope, self.vao, self.vbo, self.textures, self.program, self.fbo, *self._attachments):
            obj.release()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.release()


def _stretched_last(scene: Scene) -> tuple[np.ndarray, int]:
    """The scene's vertices with the triangles of stretched layers moved last (order kept
    otherwise), and the index of the first such vertex."""
    triangles = np.asarray(scene.vertices, np.float32).reshape(-1, 3, scene.vertices.shape[1])
    layer = triangles[:, 0, LAYER_COLUMN].astype(int)
    stretched = (layer >= 0) & scene.stretched[np.maximum(layer, 0)]
    order = np.argsort(stretched, kind="stable")
    return np.ascontiguousarray(triangles[order].reshape(-1, scene.vertices.shape[1])), 3 * int((~stretched).sum())
