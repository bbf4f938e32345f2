"""Draws the rendering lab's frame on the shared context: the GL side of the lab.

The volume frame is the thesis' one: an ambient pass that lays down depth, the
shadow volumes counted into the stencil with colour and depth writes off, then the
lit pass where the stencil is 0. The shadow-map frame draws the scene six times
from the light into the map, then once from the eye, and writes the map's verdict
into the colour's alpha. Which passes run is decided by ``visilab.renderer.passes``;
each technique (``visilab.renderer.techniques``) prepares its frame and draws its
kinds of pass; this module runs the list and reads the frame back.
"""
from __future__ import annotations

import functools
import time
from collections.abc import Callable
from dataclasses import dataclass, field

import moderngl
import numpy as np

from . import gl_stencil, shaders
from .buffers import BufferPool
from .camera import Camera
from .mesh import uv_sphere
from .options import Overlay, Readback, RenderOptions, Technique, gets_caps
from .passes import Draws, Pass, Target
from .scene import SceneState
from .scene_buffer import SceneBuffer
from .shadow_map import ShadowMap
from .shadow_volume import ShadowVolume
from .techniques import FrameWork, ShadowMapTechnique, VolumeTechnique, choose_methods, set_flat, volume_scissors

__all__ = ["Frame", "FrameStats", "RenderOptions", "ShadowRenderer"]

BACKGROUND = (0.02, 0.02, 0.03, 1.0)
SILHOUETTE_COLOR = (1.0, 1.0, 0.3, 1.0)
LIGHT_COLOR = (1.0, 0.95, 0.7, 1.0)


@dataclass
class FrameStats:
    """The work a frame took: what the GUI's info line and the benchmark report.

    triangles : triangles of the scene (casters and room)
    silhouette_edges : silhouette edges the volumes were extruded from (0 without volumes)
    volume_triangles : triangles of every volume, sides and caps
    methods : occluder name -> the counting method it used ("zpass" or "zfail"; empty without volumes)
    build_ms : milliseconds of CPU work before drawing (silhouettes and volumes, when the CPU builds them)
    frame_ms : milliseconds of the whole frame, its GPU work finished
    """

    triangles: int
    silhouette_edges: int
    volume_triangles: int
    methods: dict
    build_ms: float
    frame_ms: float


@dataclass
class Frame:
    """One rendered frame; every image array top row first."""

    color: np.ndarray | None  # (H, W, 3) uint8; None when nothing was read back
    depth: np.ndarray | None  # (H, W) float32 window depth
    stencil: np.ndarray | None  # (H, W) uint8, as left by the volume pass
    view: np.ndarray  # (4, 4)
    proj: np.ndarray  # (4, 4)
    light: np.ndarray  # (3,)
    state: SceneState = field(repr=False)  # what was drawn (the casters' triangles are read from it when asked)
    technique: Technique
    caps: bool  # some volume was capped
    passes: list[Pass]
    stats: FrameStats
    volumes: list[ShadowVolume] = field(repr=False, default_factory=list)  # the CPU-built volumes
    shadow_map: np.ndarray | None = field(repr=False, default=None)  # (3n, 4n) float32 unfolded cube, if asked
    options: RenderOptions | None = None
    light_share: np.ndarray | None = field(repr=False, default=None)  # (H, W) uint8, shadowmap: 255 lit, 0 shadowed
    mesh_health: str = ""  # the casters' mesh, as SceneState reports it
    scissors: list | None = None  # per occluder, its volume's scissor rectangle (x, y, w, h from the bottom left)

    @functools.cached_property
    def occluders(self) -> np.ndarray:
        """(M, 3, 3) world-space caster triangles (made when asked: 1.5 s for four 1M-triangle meshes)."""
        return self.state.occluder_triangles()

    @property
    def shadow(self) -> np.ndarray:
        """(H, W) bool: geometry pixels in shadow. Volumes: the lit pass refused them
        (stencil count not 0). Shadow map: most of their PCF taps were shadowed."""
        if self.technique == Technique.SHADOWMAP:
            return (self.depth < 1.0) & (self.light_share < 128)
        return (self.depth < 1.0) & (self.stencil != 0)


class ShadowRenderer:
    """Offscreen renderer of the lab's frame at a fixed size.

    ``render`` runs a frame's passes in order, handing each to the drawer of its kind:
    the technique's (scene, volumes, shadow-map faces) or the renderer's own (the
    silhouettes and the light's marker, drawn the same way by every technique).
    """

    def __init__(self, ctx: moderngl.Context, size: tuple[int, int]):
        self.ctx = ctx
        self.size = size
        self.target = gl_stencil.StencilFramebuffer(ctx, size)
        self.pool = BufferPool(ctx)
        self.scene_program = shaders.scene_program(ctx)
        self.flat_program = shaders.flat_program(ctx)
        self.scene_buffer = SceneBuffer(self.pool, self.scene_program)
        self.volume_technique = VolumeTechnique(ctx, self.pool, self.scene_buffer, self.flat_program)
        self.shadow_map_technique = ShadowMapTechnique(ctx, self.pool)
        # Each technique name to what makes its frame (none: the volume frame without volumes).
        self._technique_of = {**dict.fromkeys(Technique, self.volume_technique),
                              Technique.SHADOWMAP: self.shadow_map_technique}
        own = {Draws.SILHOUETTES: self._draw_silhouettes, Draws.LIGHT: self._draw_light}
        self._drawers = {technique: {**own, **technique.drawers}
                         for technique in (self.volume_technique, self.shadow_map_technique)}
        marker = uv_sphere(0.12, 8)
        self._marker = np.column_stack([marker.positions, np.ones(len(marker.positions))])[marker.triangles.reshape(-1)]

    @property
    def shadow_map(self) -> ShadowMap | None:
        """The shadow map of the last shadow-map frame (None before the first)."""
        return self.shadow_map_technique.map

    def technique_for(self, options: RenderOptions) -> VolumeTechnique | ShadowMapTechnique:
        return self._technique_of[options.technique]

    # -- the frame -----------------------------------------------------------------------
    def render(self, state: SceneState, camera: Camera, options: RenderOptions = RenderOptions(),
               read: Readback = Readback.ALL, after_pass: Callable[[Pass], None] | None = None) -> Frame:
        """Render one frame and read back what ``read`` names (a :class:`Readback`): ``all``
        buffers, the ``color`` only, the colour and ``stencil`` (the heat map's), or ``none``
        (the benchmark: the GPU work is finished but nothing is copied back).

        ``after_pass(pass)`` is called after each pass is drawn, the frame's buffers as that
        pass left them (``visilab.renderer.steps`` reads them there)."""
        read = Readback.check(read, "read-back")
        started = time.perf_counter()
        # The GUI's or another lab's framebuffer is given back at the end (ModernGL's scopes
        # restore whatever was bound last, so it must never be ours once we are gone).
        caller_framebuffer = self.ctx.fbo
        if not isinstance(caller_framebuffer, moderngl.Framebuffer):  # none yet, or released since (ModernGL
            caller_framebuffer = gl_stencil.default_framebuffer(self.ctx)  # swaps in an InvalidObject)
        width, height = self.size
        aspect = width / height
        view, proj = camera.view(), camera.projection(aspect, options.depth_clamp)
        view_proj = (proj @ view).astype(np.float32)
        technique = self.technique_for(options)
        work = FrameWork(state, camera, options, view_proj, choose_methods(options.technique, state, camera, aspect),
                         size=self.size)
        technique.build(work)
        build_ms = (time.perf_counter() - started) * 1e3

        passes = technique.passes(work)
        work.scene_draws = self.scene_buffer.draws(state)  # uploads the shapes when they change
        work.scene = self.scene_buffer.array
        technique.prepare(work)
        if Overlay.SCISSOR in options.overlays and work.methods and work.scissors is None:
            work.scissors = volume_scissors(state, camera, view_proj, self.size, options.depth_clamp)
        self.target.clear(BACKGROUND)
        self.scene_program["u_view_proj"].write(view_proj.T.copy())
        self.scene_program["u_light"].value = tuple(state.light)
        self.scene_program["u_eye"].value = tuple(camera.eye)
        self.flat_program["u_view_proj"].write(view_proj.T.copy())
        drawers = self._drawers[technique]
        for state_pass in passes:
            if state_pass.target == Target.FRAME:  # a shadow-map face aims the map at its tile first
                gl_stencil.apply(self.ctx, self.target.fbo, state_pass)
            drawers[state_pass.draws](state_pass, work)
            if after_pass is not None:
                after_pass(state_pass)
        gl_stencil.reset(self.ctx)

        # No pass after the volumes writes depth or stencil, so both read back as the
        # volume pass left them. The one flip to top-row-first happens here.
        color = depth = stencil = light_share = None
        if read == Readback.NONE:
            self.ctx.finish()
        else:
            color, light_share = technique.read_color(self.target)
        if read == Readback.ALL:
            depth, stencil = self.read_depth_stencil()
        elif read == Readback.STENCIL:
            stencil = np.flipud(self.target.read_stencil())
        shadow_map = technique.shadow_map_image(work)
        caller_framebuffer.use()
        frame_ms = (time.perf_counter() - started) * 1e3
        counts = technique.counts(work)
        stats = FrameStats(triangles=state.triangle_count, silhouette_edges=counts.silhouette_edges,
                           volume_triangles=counts.volume_triangles, methods=work.methods, build_ms=build_ms,
                           frame_ms=frame_ms)
        return Frame(color=color, depth=depth, stencil=stencil, view=view, proj=proj, light=state.light.copy(),
                     state=state, technique=options.technique,
                     caps=any(gets_caps(method, options.caps) for method in work.methods.values()),
                     passes=passes, stats=stats, volumes=work.volumes, shadow_map=shadow_map, options=options,
                     light_share=light_share, mesh_health=state.mesh_health, scissors=work.scissors)

    def read_depth_stencil(self) -> tuple[np.ndarray, np.ndarray]:
        """The depth (float32 window depth) and stencil (uint8) buffers as they stand, top row first."""
        return np.flipud(self.target.read_depth()), np.flipud(self.target.read_stencil())

    # -- what every technique draws alike -----------------------------------------------------
    def _draw_silhouettes(self, state_pass: Pass, work: FrameWork) -> None:
        state, segments = work.state, []
        for occluder, volume in zip(state.occluders, work.volumes or [None] * len(state.occluders)):
            if volume is None:  # no volumes built on the CPU: find the silhouettes all the same
                volume = occluder.shadow_volume(state.light, caps=False)
            segments.append(occluder.to_world(occluder.shape.positions[volume.silhouette.reshape(-1)]))
        points = np.concatenate(segments)
        set_flat(self.flat_program, 2e-4, SILHOUETTE_COLOR)
        vao = self.pool.upload("silhouettes", np.column_stack([points, np.ones(len(points))]), self.flat_program, "4f",
                               ("in_position",))
        vao.render(moderngl.LINES, vertices=len(points))

    def _draw_light(self, state_pass: Pass, work: FrameWork) -> None:
        set_flat(self.flat_program, 0.0, LIGHT_COLOR)
        vao = self.pool.upload("light", self._marker + np.r_[work.state.light, 0.0], self.flat_program, "4f",
                               ("in_position",))
        vao.render(moderngl.TRIANGLES, vertices=len(self._marker))

    def release(self) -> None:
        self.volume_technique.release()
        self.shadow_map_technique.release()
        self.pool.release()
        self.scene_program.release()
        self.flat_program.release()
        self.target.release()
