"""Draws the rendering lab's frame on the shared context: the GL side of the lab.

The volume frame is the thesis' one: an ambient pass that lays down depth, the
shadow volumes counted into the stencil with colour and depth writes off, then the
lit pass where the stencil is 0. The shadow-map frame draws the scene six times
from the light into the map, then once from the eye, and writes the map's verdict
into the stencil. Which passes run is decided by ``visilab.renderer.passes``; this module
only builds GPU buffers and executes the list.
"""
from __future__ import annotations

import time
from dataclasses import dataclass, field

import moderngl
import numpy as np

from visilab import assets
from visilab.renderer import cube_faces, gl_stencil
from visilab.renderer.camera import Camera
from visilab.renderer.culling import near_clip_volume_planes, near_plane_corners, needs_zfail
from visilab.renderer.mesh import uv_sphere
from visilab.renderer.passes import Pass, frame_passes
from visilab.renderer.scene import SceneState
from visilab.renderer.shadow_map import ShadowMap
from visilab.renderer.shadow_volume import NEAR_CAP_OFFSET, ShadowVolume, adjacency_indices, build_shadow_volume

OVERLAYS = ("silhouettes", "volumes", "stencil", "shadowmap")
VOLUME_BUILDERS = ("cpu", "gpu")
PCF_KERNELS = (1, 3, 5, 7)
BACKGROUND = (0.02, 0.02, 0.03, 1.0)
ROOM_COLOR = (0.78, 0.76, 0.72, 1.0)  # alpha 1: the room shows the checker
VOLUME_FRONT = (1.0, 0.75, 0.2, 0.16)
VOLUME_BACK = (0.25, 0.55, 1.0, 0.16)
SILHOUETTE_COLOR = (1.0, 1.0, 0.3, 1.0)
LIGHT_COLOR = (1.0, 0.95, 0.7, 1.0)


@dataclass(frozen=True)
class RenderOptions:
    """What a frame shows and how its shadows are made.

    shadowmap_size : texels a cube face of the shadow map (16..4096)
    bias : constant depth bias of the shadow-map test, metres
    slope_bias : slope-scaled bias, in texel sizes times tan(angle of incidence)
    pcf : side of the PCF kernel in texels (1: off, 3, 5 or 7)
    map_room : draw the room into the shadow map too (only the casters otherwise: the
        room, convex around the light, cannot shadow itself; with it, its walls show acne)
    volumes : who builds the shadow volumes, "cpu" (numpy) or "gpu" (geometry shader)
    """

    technique: str = "zfail"
    caps: bool = True
    overlays: frozenset = frozenset()
    depth_clamp: bool = False
    shadowmap_size: int = 512
    bias: float = 0.01
    slope_bias: float = 0.7
    pcf: int = 1
    map_room: bool = False
    volumes: str = "cpu"

    def __post_init__(self):
        unknown = set(self.overlays) - set(OVERLAYS)
        if unknown:
            raise ValueError(f"unknown overlay {sorted(unknown)[0]!r}: use {', '.join(OVERLAYS)}")
        cube_faces.check_size(self.shadowmap_size)
        if self.pcf not in PCF_KERNELS:
            raise ValueError(f"PCF kernel must be one of {', '.join(map(str, PCF_KERNELS))} texels, got {self.pcf}")
        if self.volumes not in VOLUME_BUILDERS:
            raise ValueError(f"unknown volume builder {self.volumes!r}: use cpu or gpu")
        if not (abs(self.bias) < float("inf") and abs(self.slope_bias) < float("inf")):
            raise ValueError("the shadow-map biases must be finite numbers")


@dataclass
class FrameStats:
    triangles: int
    silhouette_edges: int
    volume_triangles: int
    methods: dict  # occluder name -> "zpass" / "zfail"
    build_ms: float  # silhouettes and volumes on the CPU
    frame_ms: float  # the whole frame, GPU work finished


@dataclass
class Frame:
    """One rendered frame; every image array top row first."""

    color: np.ndarray  # (H, W, 3) uint8
    depth: np.ndarray | None  # (H, W) float32 window depth
    stencil: np.ndarray | None  # (H, W) uint8, as left by the volume pass
    view: np.ndarray  # (4, 4)
    proj: np.ndarray  # (4, 4)
    light: np.ndarray  # (3,)
    occluders: np.ndarray  # (M, 3, 3) world-space caster triangles
    technique: str
    caps: bool
    passes: list[Pass]
    stats: FrameStats
    volumes: list[ShadowVolume] = field(repr=False, default_factory=list)
    shadow_map: np.ndarray | None = field(repr=False, default=None)  # (3n, 4n) float32 unfolded cube, if asked
    options: RenderOptions | None = None
    light_share: np.ndarray | None = field(repr=False, default=None)  # (H, W) uint8, shadowmap: 255 lit, 0 shadowed
    mesh_health: str = ""  # the casters' mesh, as SceneState reports it

    @property
    def shadow(self) -> np.ndarray:
        """(H, W) bool: geometry pixels in shadow. Volumes: the lit pass refused them
        (stencil count not 0). Shadow map: most of their PCF taps were shadowed."""
        if self.technique == "shadowmap":
            return (self.depth < 1.0) & (self.light_share < 128)
        return (self.depth < 1.0) & (self.stencil != 0)


def choose_methods(technique: str, state: SceneState, camera: Camera, aspect: float) -> dict:
    """Counting method per occluder: fixed for zpass/zfail, per occluder for auto.

    auto also takes z-fail for a two-sided shell: z-pass leaves out the near cap,
    which is right only where the cap is hidden inside a solid caster; a shell of no
    thickness shows its back, and the cap (nudged away from the light) lies in front
    of it."""
    if technique in ("zpass", "zfail"):
        return {o.name: technique for o in state.occluders}
    if technique in ("none", "shadowmap"):
        return {}
    corners = near_plane_corners(camera.view(), camera.fov_y, aspect, camera.near)
    planes = near_clip_volume_planes(corners, state.light)
    return {o.name: "zfail" if o.shell or needs_zfail(o.centre, o.bounding_radius, planes) else "zpass"
            for o in state.occluders}


def map_front_faces_only(state: SceneState) -> bool:
    """Whether the shadow map may cull back faces (``passes.shadow_map_passes``): every
    caster closed (a two-sided shell is) and the light outside each one's bounding sphere."""
    return all(o.connectivity.closed and np.linalg.norm(state.light - o.centre) > o.bounding_radius
               for o in state.occluders)


class ShadowRenderer:
    """Offscreen renderer of the lab's frame at a fixed size."""

    def __init__(self, ctx: moderngl.Context, size: tuple[int, int]):
        self.ctx = ctx
        self.size = size
        self.target = gl_stencil.StencilFramebuffer(ctx, size)
        self.scene_program = ctx.program(vertex_shader=assets.read_text("shaders/scene.vert.glsl"),
                                         fragment_shader=assets.read_shader("scene.frag.glsl"))
        self.flat_program = ctx.program(vertex_shader=assets.read_text("shaders/flat.vert.glsl"),
                                        fragment_shader=assets.read_text("shaders/flat.frag.glsl"))
        self._gpu_program = ctx.program(vertex_shader=assets.read_text("shaders/volume.vert.glsl"),
                                        geometry_shader=assets.read_text("shaders/volume.geom.glsl"),
                                        fragment_shader=assets.read_text("shaders/flat.frag.glsl"))
        self._primitives = ctx.query(primitives=True)
        self._adjacency = None  # (topology key, kept meshes, index buffer, ranges)
        self.shadow_map: ShadowMap | None = None  # made on first use
        self._shadowmap_programs: dict[tuple, moderngl.Program] = {}  # one per (PCF kernel, gather)
        self._faces_cache = None  # ((light, size), the faces' matrices)
        self._scene_arrays: dict[int, tuple] = {}  # program glo -> (buffer, vertex array) over the scene
        self._buffers: dict[str, moderngl.Buffer] = {}
        self._arrays: dict[str, moderngl.VertexArray] = {}
        marker = uv_sphere(0.12, 8)
        self._marker = np.column_stack([marker.positions, np.ones(len(marker.positions))])[marker.triangles.reshape(-1)]

    # -- buffers -------------------------------------------------------------------------
    def _upload(self, name: str, data: np.ndarray, program, layout: str, attributes: tuple, index: np.ndarray | None = None):
        """Write ``data`` to a reusable buffer, growing it (and its vertex array) when needed."""
        data = np.ascontiguousarray(data, dtype=np.float32)
        buffer = self._buffers.get(name)
        index_name = name + "/index"
        grow = buffer is None or buffer.size < data.nbytes
        if index is not None:
            index = np.ascontiguousarray(index, dtype=np.uint32)
            index_buffer = self._buffers.get(index_name)
            grow = grow or index_buffer is None or index_buffer.size < index.nbytes
        if grow:
            for key in (name, index_name):
                if key in self._buffers:
                    self._buffers.pop(key).release()
            if name in self._arrays:
                self._arrays.pop(name).release()
            buffer = self._buffers[name] = self.ctx.buffer(reserve=max(data.nbytes, 16) * 2, dynamic=True)
            index_buffer = None
            if index is not None:
                index_buffer = self._buffers[index_name] = self.ctx.buffer(reserve=max(index.nbytes, 16) * 2, dynamic=True)
            self._arrays[name] = self.ctx.vertex_array(program, [(buffer, layout, *attributes)], index_buffer=index_buffer,
                                                       index_element_size=4)
        buffer.write(data)
        if index is not None:
            self._buffers[index_name].write(index)
        return self._arrays[name]

    def _upload_scene(self, state: SceneState) -> tuple[moderngl.VertexArray, int]:
        # The casters first: drawn before the room, early depth rejects the room behind them.
        parts, indices, base = [], [], 0
        for mesh, rgba in [(o.mesh, (*o.color, 0.0)) for o in state.occluders] + [(state.room, ROOM_COLOR)]:
            colors = np.broadcast_to(np.asarray(rgba, np.float64), (len(mesh.positions), 4))
            parts.append(np.column_stack([mesh.positions, mesh.normals, colors]))
            indices.append(mesh.triangles + base)
            base += len(mesh.positions)
        index = np.concatenate(indices).reshape(-1)
        vao = self._upload("scene", np.concatenate(parts), self.scene_program, "3f 3f 4f",
                           ("in_position", "in_normal", "in_color"), index)
        return vao, len(index)

    def _upload_volumes(self, volumes: list[ShadowVolume]):
        vertices, indices, ranges, base, first = [], [], [], 0, 0
        for volume in volumes:
            vertices.append(volume.vertices)
            indices.append(volume.triangles.reshape(-1) + base)
            ranges.append((first, 3 * volume.side_triangles, 3 * len(volume.triangles)))
            base += len(volume.vertices)
            first += 3 * len(volume.triangles)
        vao = self._upload("volumes", np.concatenate(vertices), self.flat_program, "4f", ("in_position",),
                           np.concatenate(indices))
        return vao, ranges

    # -- the frame -----------------------------------------------------------------------
    def render(self, state: SceneState, camera: Camera, options: RenderOptions = RenderOptions(),
               read: str = "all") -> Frame:
        """Render one frame and read back ``all`` buffers, the ``color`` only, or ``none``
        (the benchmark: the GPU work is finished but nothing is copied back)."""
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

        methods = choose_methods(options.technique, state, camera, aspect)
        volumes = []
        gpu_volumes = bool(methods) and options.volumes == "gpu"
        if methods and not gpu_volumes:
            for occluder in state.occluders:
                capped = options.caps and methods[occluder.name] == "zfail"  # z-pass needs no caps
                volumes.append(build_shadow_volume(occluder.mesh.positions, occluder.mesh.triangles,
                                                   occluder.connectivity, state.light, caps=capped))
        build_ms = (time.perf_counter() - started) * 1e3

        passes = frame_passes(options.technique, set(methods.values()), frozenset(options.overlays), options.depth_clamp,
                              map_room=options.map_room,
                              map_front_faces_only=options.technique == "shadowmap" and map_front_faces_only(state))
        scene_vao, scene_count = self._upload_scene(state)
        volume_vao, volume_ranges = self._upload_volumes(volumes) if volumes else (None, [])
        if gpu_volumes:
            volume_vao, volume_ranges = self._gpu_volume_array(state)
            self._gpu_program["u_view_proj"].write(view_proj.T.copy())
            self._gpu_program["u_light"].value = tuple(state.light)
            self._gpu_program["u_offset"].value = NEAR_CAP_OFFSET
        gpu_triangles = 0

        if options.technique == "shadowmap":
            face_view_proj, face_planes = self._prepare_shadow_map(state, options)
            map_draws = self._shadow_map_draws(state, face_planes, options.map_room)
        self.target.clear(BACKGROUND)
        self.scene_program["u_view_proj"].write(view_proj.T.copy())
        self.scene_program["u_light"].value = tuple(state.light)
        self.scene_program["u_eye"].value = tuple(camera.eye)
        self.flat_program["u_view_proj"].write(view_proj.T.copy())
        for state_pass in passes:
            if state_pass.target == "shadow map":
                face = int(state_pass.draws.split(":")[1])
                self.shadow_map.select_face(face, face_view_proj)
                gl_stencil.apply(self.ctx, self.shadow_map.fbo, state_pass)
                depth_only = self._scene_arrays_for(self.shadow_map.program)
                for first, count in map_draws[face]:
                    depth_only.render(moderngl.TRIANGLES, vertices=count, first=first)
                continue
            gl_stencil.apply(self.ctx, self.target.fbo, state_pass)
            if state_pass.draws == "scene" and state_pass.shading == "shadowmap":
                program = self._shadowmap_program(options.pcf, options.shadowmap_size)
                program["u_view_proj"].write(view_proj.T.copy())
                program["u_eye"].value = tuple(camera.eye)
                self.shadow_map.bind(options.pcf, 0)
                self._scene_arrays_for(program).render(moderngl.TRIANGLES, vertices=scene_count)
                self.shadow_map.unbind(0)
            elif state_pass.draws == "scene":
                self.scene_program["u_ambient_only"].value = int(state_pass.shading == "ambient")
                scene_vao.render(moderngl.TRIANGLES, vertices=scene_count)
            elif state_pass.draws.startswith("volumes:") and gpu_volumes:
                wanted = state_pass.draws.split(":")[1]
                with self._primitives:
                    self._draw_gpu_volumes(volume_vao, volume_ranges, state, methods, options.caps, (0, 0, 0, 0), wanted=wanted)
                gpu_triangles += self._primitives.primitives
            elif state_pass.draws.startswith("volumes:"):
                wanted = state_pass.draws.split(":")[1]
                self._set_flat(0.0, (0, 0, 0, 0))
                for (first, sides, total), occluder in zip(volume_ranges, state.occluders):
                    if methods[occluder.name] == wanted:
                        volume_vao.render(moderngl.TRIANGLES, vertices=total if wanted == "zfail" else sides, first=first)
            elif state_pass.draws == "volume_overlay" and gpu_volumes:
                self._draw_gpu_volumes(volume_vao, volume_ranges, state, methods, options.caps, VOLUME_FRONT, VOLUME_BACK)
            elif state_pass.draws == "volume_overlay":
                self._set_flat(0.0, VOLUME_FRONT, VOLUME_BACK)
                volume_vao.render(moderngl.TRIANGLES, vertices=volume_ranges[-1][0] + volume_ranges[-1][2])
            elif state_pass.draws == "silhouettes":
                self._draw_silhouettes(state, volumes)
            elif state_pass.draws == "light":
                self._set_flat(0.0, LIGHT_COLOR)
                vao = self._upload("light", self._marker + np.r_[state.light, 0.0], self.flat_program, "4f", ("in_position",))
                vao.render(moderngl.TRIANGLES, vertices=len(self._marker))
        gl_stencil.reset(self.ctx)

        # No pass after the volumes writes depth or stencil, so both read back as the
        # volume pass left them. The one flip to top-row-first happens here.
        color = depth = stencil = light_share = None
        if read == "none":
            self.ctx.finish()
        elif options.technique == "shadowmap":
            rgba = np.flipud(self.target.read_rgba())
            color, light_share = np.ascontiguousarray(rgba[..., :3]), np.ascontiguousarray(rgba[..., 3])
        else:
            color = np.flipud(self.target.read_color())
        if read == "all":
            depth = np.flipud(self.target.read_depth())
            stencil = np.flipud(self.target.read_stencil())
        shadow_map = None
        if "shadowmap" in options.overlays and options.technique == "shadowmap":
            shadow_map = cube_faces.unfold_cross(self.shadow_map.read(), self.shadow_map.size)
        caller_framebuffer.use()
        frame_ms = (time.perf_counter() - started) * 1e3
        if gpu_volumes:
            # The GPU reports the triangles it made; every triangle of a capped mesh
            # is a cap, near or far, so the rest are sides, two a silhouette edge.
            capped = options.caps and "zfail" in methods.values()
            caps = sum(o.mesh.triangle_count for o in state.occluders if options.caps and methods[o.name] == "zfail")
            silhouette_edges, volume_triangles = (gpu_triangles - caps) // 2, gpu_triangles
        else:
            capped = any(v.near_cap_triangles for v in volumes)
            silhouette_edges = sum(len(v.silhouette) for v in volumes)
            volume_triangles = sum(len(v.triangles) for v in volumes)
        stats = FrameStats(
            triangles=state.triangle_count, silhouette_edges=silhouette_edges, volume_triangles=volume_triangles,
            methods=methods, build_ms=build_ms, frame_ms=frame_ms,
        )
        return Frame(color, depth, stencil, view, proj, state.light.copy(), state.occluder_triangles(),
                     options.technique, capped, passes, stats, volumes,
                     shadow_map, options, light_share, state.mesh_health)

    # -- GPU volumes ---------------------------------------------------------------------
    def _gpu_volume_array(self, state: SceneState):
        """The scene's vertices read as ``TRIANGLES_ADJACENCY`` over each occluder's mesh.

        The adjacency index depends on the meshes' topology only, so it is made once and
        kept while the scene's meshes stay the same; each frame only the vertices (which
        the scene pass uploads anyway) change: no per-frame CPU work for the volumes.
        """
        key = tuple((id(o.mesh.triangles), len(o.mesh.positions)) for o in state.occluders)
        if self._adjacency is None or self._adjacency[0] != key:
            if self._adjacency is not None:
                self._adjacency[2].release()
            indices, ranges, base, first = [], [], 0, 0  # the casters' vertices come first
            for occluder in state.occluders:
                index = adjacency_indices(occluder.mesh.triangles, occluder.connectivity).reshape(-1) + base
                indices.append(index)
                ranges.append((first, len(index)))
                base += len(occluder.mesh.positions)
                first += len(index)
            buffer = self.ctx.buffer(np.concatenate(indices).astype(np.uint32))
            kept = [o.mesh.triangles for o in state.occluders]  # keeps the ids in the key unique
            self._adjacency = (key, kept, buffer, ranges)
        scene_buffer = self._buffers["scene"]
        cached = self._scene_arrays.get("gpu volumes")
        if cached is None or cached[0] is not scene_buffer or cached[2] is not self._adjacency[2]:
            if cached is not None:
                cached[1].release()
            vao = self.ctx.vertex_array(self._gpu_program, [(scene_buffer, "3f 28x", "in_position")],
                                        index_buffer=self._adjacency[2], index_element_size=4)
            self._scene_arrays["gpu volumes"] = (scene_buffer, vao, self._adjacency[2])
        return self._scene_arrays["gpu volumes"][1], self._adjacency[3]

    def _draw_gpu_volumes(self, vao, ranges, state, methods, caps, front, back=None, wanted=None) -> None:
        self._gpu_program["u_front_color"].value = front
        self._gpu_program["u_back_color"].value = back or front
        for (first, count), occluder in zip(ranges, state.occluders):
            method = methods[occluder.name]
            if wanted is None or method == wanted:
                self._gpu_program["u_caps"].value = int(caps and method == "zfail")
                vao.render(moderngl.TRIANGLES_ADJACENCY, vertices=count, first=first)

    # -- the shadow map ------------------------------------------------------------------
    def _shadowmap_program(self, pcf: int, size: int) -> moderngl.Program:
        # A compared textureGather (GL 4.0, or GL_ARB_gpu_shader5) reads a PCF kernel's
        # texels for about a quarter of what bilinear taps cost on llvmpipe; it is used
        # where the kernel stays inside the tile's border (the taps clamp to the tile).
        gather = (pcf > 1 and cube_faces.border_texels(size) > (pcf - 1) // 2
                  and (self.ctx.version_code >= 400 or "GL_ARB_gpu_shader5" in self.ctx.extensions))
        program = self._shadowmap_programs.get((pcf, gather))
        if program is None:
            source = assets.read_shader("scene_shadowmap.frag.glsl").replace(
                "#version 330\n", "#version 330\n" + ("#extension GL_ARB_gpu_shader5 : require\n" if gather else "") +
                f"#define PCF_RADIUS {(pcf - 1) // 2}\n#define GATHER {int(gather)}\n"
                f"#define ATLAS_COLUMNS {cube_faces.COLUMNS}\n"
                f"#define MAP_NEAR {cube_faces.NEAR!r}\n#define MAP_FAR {cube_faces.FAR!r}\n{cube_faces.glsl_face_coords()}", 1)
            program = self._shadowmap_programs[pcf, gather] = self.ctx.program(
                vertex_shader=assets.read_text("shaders/scene.vert.glsl"), fragment_shader=source)
        return program

    def _prepare_shadow_map(self, state: SceneState, options: RenderOptions) -> tuple[np.ndarray, np.ndarray]:
        """Make (or resize) the map and set the lookup's uniforms; returns the faces' matrices
        and their frustum planes."""
        if self.shadow_map is None:
            self.shadow_map = ShadowMap(self.ctx, options.shadowmap_size)
        self.shadow_map.resize(options.shadowmap_size)
        size = self.shadow_map.size
        key = (tuple(state.light), size)
        if self._faces_cache is None or self._faces_cache[0] != key:  # the light rarely moves
            matrices = cube_faces.face_view_projections(state.light, size)
            self._faces_cache = (key, matrices, cube_faces.frustum_planes(matrices))
        _, face_view_proj, face_planes = self._faces_cache
        # The slope bias counts texels (a texel spans 2 / inner texels at unit distance),
        # more of them for a wider PCF kernel.
        slope_scale = options.slope_bias * 2.0 / (size - 2 * cube_faces.border_texels(size)) * ((options.pcf + 1) // 2)
        program = self._shadowmap_program(options.pcf, options.shadowmap_size)
        uniforms = {"u_light": tuple(state.light), "u_map": 0, "u_focal": cube_faces.focal(size), "u_map_size": size,
                    "u_bias": options.bias, "u_slope_scale": slope_scale}
        for name, value in uniforms.items():
            if name in program:  # a kernel's program may not use them all
                program[name].value = value
        self.shadow_map.clear()
        return face_view_proj, face_planes

    @staticmethod
    def _shadow_map_draws(state: SceneState, face_planes: np.ndarray, map_room: bool) -> list[list[tuple[int, int]]]:
        """Per face, the (first index, index count) ranges of the scene to draw into its tile:
        the room if asked, and each caster whose bounding sphere reaches the face's view
        (a caster beside the light is in one to three faces of six)."""
        ranges, first = [], 0
        for occluder in state.occluders:
            ranges.append((first, 3 * occluder.mesh.triangle_count))
            first += 3 * occluder.mesh.triangle_count
        seen = cube_faces.faces_seeing_spheres(face_planes, np.array([o.centre for o in state.occluders]),
                                               np.array([o.bounding_radius for o in state.occluders]))
        room = [(first, 3 * state.room.triangle_count)] if map_room else []  # the room's indices come last
        return [room + [r for r, visible in zip(ranges, seen[face]) if visible] for face in range(len(face_planes))]

    def _scene_arrays_for(self, program: moderngl.Program) -> moderngl.VertexArray:
        """A vertex array over the scene's current buffers for another program than the scene's."""
        buffer = self._buffers["scene"]
        cached = self._scene_arrays.get(program.glo)
        if cached is None or cached[0] is not buffer:
            if cached is not None:
                cached[1].release()
            layout = (("3f 3f 4f", "in_position", "in_normal", "in_color") if program.get("in_normal", None) is not None
                      else ("3f 28x", "in_position"))
            vao = self.ctx.vertex_array(program, [(buffer, *layout)], index_buffer=self._buffers["scene/index"],
                                        index_element_size=4)
            cached = self._scene_arrays[program.glo] = (buffer, vao)
        return cached[1]

    # -- measurements for the benchmark ----------------------------------------------------
    def volume_fill(self, state: SceneState, camera: Camera, options: RenderOptions) -> int:
        """Fragments the volume pass(es) of this frame rasterise (depth test off: all of them).

        The fill rate is what shadow volumes cost: their sides and caps are large and
        drawn into every pixel they cover, whatever is in front. 0 for none/shadowmap.
        """
        aspect = self.size[0] / self.size[1]
        methods = choose_methods(options.technique, state, camera, aspect)
        if not methods:
            return 0
        view_proj = (camera.projection(aspect, options.depth_clamp) @ camera.view()).astype(np.float32)
        volumes = [build_shadow_volume(o.mesh.positions, o.mesh.triangles, o.connectivity, state.light,
                                       caps=options.caps and methods[o.name] == "zfail") for o in state.occluders]
        vao, ranges = self._upload_volumes(volumes)
        self.target.clear(BACKGROUND)
        gl_stencil.apply(self.ctx, self.target.fbo, Pass("fill", "volumes", "count the volumes' fragments",
                                                         color_write=False, depth_write=False, depth_func="always",
                                                         cull="none", depth_clamp=options.depth_clamp))
        self.flat_program["u_view_proj"].write(view_proj.T.copy())
        self._set_flat(0.0, (0, 0, 0, 0))
        query = self.ctx.query(samples=True)
        with query:
            for (first, sides, total), occluder in zip(ranges, state.occluders):
                vao.render(moderngl.TRIANGLES, vertices=total if methods[occluder.name] == "zfail" else sides, first=first)
        gl_stencil.reset(self.ctx)
        return int(query.samples)

    def gpu_volume_build_ms(self, state: SceneState, caps: bool = True) -> float:
        """Milliseconds the geometry shader takes to build every occluder's volume with
        the rasteriser off (the building alone, no fill): wall time to ``ctx.finish()``;
        llvmpipe's time queries answer 0 or 2**32 ns here, so they are not used."""
        self._upload_scene(state)
        vao, ranges = self._gpu_volume_array(state)
        self.target.fbo.use()  # a complete framebuffer, though nothing reaches it
        self._gpu_program["u_view_proj"].write(np.eye(4, dtype=np.float32).tobytes())
        self._gpu_program["u_light"].value = tuple(state.light)
        self._gpu_program["u_offset"].value = NEAR_CAP_OFFSET
        self.ctx.enable_only(moderngl.RASTERIZER_DISCARD)
        self.ctx.finish()
        started = time.perf_counter()
        self._draw_gpu_volumes(vao, ranges, state, {o.name: "zfail" if caps else "zpass" for o in state.occluders},
                               caps, (0, 0, 0, 0))
        self.ctx.finish()
        wall_ms = (time.perf_counter() - started) * 1e3
        self.ctx.enable_only(moderngl.NOTHING)
        return wall_ms

    def _set_flat(self, depth_bias: float, front, back=None) -> None:
        self.flat_program["u_depth_bias"].value = depth_bias
        self.flat_program["u_front_color"].value = front
        self.flat_program["u_back_color"].value = back or front

    def _draw_silhouettes(self, state: SceneState, volumes: list[ShadowVolume]) -> None:
        segments = []
        for occluder, volume in zip(state.occluders, volumes or [None] * len(state.occluders)):
            if volume is None:  # technique "none": show the silhouettes all the same
                volume = build_shadow_volume(occluder.mesh.positions, occluder.mesh.triangles, occluder.connectivity,
                                             state.light, caps=False)
            segments.append(occluder.mesh.positions[volume.silhouette.reshape(-1)])
        points = np.concatenate(segments)
        self._set_flat(2e-4, SILHOUETTE_COLOR)
        vao = self._upload("silhouettes", np.column_stack([points, np.ones(len(points))]), self.flat_program, "4f",
                           ("in_position",))
        vao.render(moderngl.LINES, vertices=len(points))

    def release(self) -> None:
        for cached in self._scene_arrays.values():
            cached[1].release()
        if self._adjacency is not None:
            self._adjacency[2].release()
        self._gpu_program.release()
        for program in self._shadowmap_programs.values():
            program.release()
        if self.shadow_map is not None:
            self.shadow_map.release()
        for vao in self._arrays.values():
            vao.release()
        for buffer in self._buffers.values():
            buffer.release()
        self.scene_program.release()
        self.flat_program.release()
        self.target.release()
