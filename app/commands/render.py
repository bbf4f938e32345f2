"""``visilab render``: one frame of the rendering lab, headless, to a PNG (and a dump)."""
from __future__ import annotations

import argparse
import os

from ...renderer import cube_faces
from ...renderer.camera import PRESETS
from ...renderer.options import OVERLAYS, PCF_KERNELS, TECHNIQUES, VOLUME_BUILDERS, Overlay, RenderOptions, Technique, VolumeBuilder
from . import arguments, render_instruments

# 2 * 1024^2 triangles a torus, 8.4 million in the scene: 14 s and 3.5 GB for one frame on a
# 2-core llvmpipe machine; 2048 would need about four times that.
MAX_PRECISION = 1024


def precision(text: str) -> int:
    value = arguments.positive_int(text)
    if value < 3:
        raise argparse.ArgumentTypeError(f"precision must be at least 3, got {value}")
    if value > MAX_PRECISION:
        raise argparse.ArgumentTypeError(f"at most {MAX_PRECISION} (2 x {MAX_PRECISION}^2 triangles a torus), got {value}")
    return value


def overlay_list(text: str) -> frozenset:
    names = sorted(part.strip() for part in text.split(",") if part.strip())
    try:
        return frozenset(Overlay.check(name, "overlay") for name in names)
    except ValueError as error:
        raise argparse.ArgumentTypeError(str(error)) from None


def add_scene_arguments(parser: argparse.ArgumentParser) -> None:
    """The options that choose what is rendered (shared with the benchmark and the window)."""
    parser.add_argument("--technique", choices=TECHNIQUES, default=Technique.ZFAIL, help="how shadows are counted (default zfail)")
    parser.add_argument("--no-caps", dest="caps", action="store_false", help="leave the volumes open (z-fail then fails)")
    parser.add_argument("--depth-clamp", action="store_true", help="clamp the volumes' far ends instead of an infinite far plane")
    parser.add_argument("--time", type=arguments.finite_float, default=0.0, metavar="T", help="animation time in seconds")
    parser.add_argument("--preset", choices=PRESETS, default="overview", help="camera preset (default overview)")
    parser.add_argument("--camera", type=arguments.vector3, metavar="X,Y,Z", help="eye position (overrides the preset)")
    parser.add_argument("--target", type=arguments.vector3, metavar="X,Y,Z", help="point looked at")
    parser.add_argument("--light", type=arguments.vector3, metavar="X,Y,Z", help="light position (default 0,3.2,0)")
    parser.add_argument("--precision", type=precision, default=24, metavar="N",
                        help="torus tessellation: 2*N*N triangles a torus (default 24)")
    parser.add_argument("--mesh", metavar="PATH.obj",
                        help="four copies of this Wavefront OBJ mesh replace the tori (welded, scaled to fit)")
    parser.add_argument("--single-sided", action="store_true",
                        help="keep an open mesh as it is: its volumes are then open and z-fail miscounts")
    parser.add_argument("--overlay", type=overlay_list, default=frozenset(), metavar="LIST",
                        help=f"comma-separated: {', '.join(OVERLAYS)}")
    parser.add_argument("--scissor", action="store_true",
                        help="draw each shadow volume only in the screen rectangle where it can shadow something "
                             "(the counts are the same; --overlay scissor shows the rectangles)")
    parser.add_argument("--volumes", choices=VOLUME_BUILDERS, default=VolumeBuilder.CPU,
                        help="who builds the shadow volumes: numpy on the CPU, or a geometry shader (default cpu)")
    shadow_map = parser.add_argument_group("shadow map (--technique shadowmap, --compare)")
    defaults = RenderOptions()
    shadow_map.add_argument("--shadowmap-size", type=arguments.bounded_int(cube_faces.MIN_SIZE, cube_faces.MAX_SIZE),
                            default=defaults.shadowmap_size, metavar="N",
                            help=f"texels a cube face ({cube_faces.MIN_SIZE}..{cube_faces.MAX_SIZE}, default {defaults.shadowmap_size})")
    shadow_map.add_argument("--bias", type=arguments.nonnegative_float, default=defaults.bias, metavar="B",
                            help=f"constant depth bias in metres (default {defaults.bias:g}; 0 shows shadow acne)")
    shadow_map.add_argument("--slope-bias", type=arguments.nonnegative_float, default=defaults.slope_bias, metavar="S",
                            help=f"slope-scaled bias in texels x tan(incidence) (default {defaults.slope_bias:g}; "
                                 "0 shows acne at grazing light)")
    shadow_map.add_argument("--map-room", action="store_true",
                            help="draw the room into the map too (by default only the casters: the room cannot shadow "
                                 "itself); its walls then show acne without bias")
    shadow_map.add_argument("--pcf", type=int, choices=PCF_KERNELS, default=defaults.pcf, metavar="K",
                            help=f"percentage-closer filtering over KxK texels: 1 (off), 3, 5 or 7 (default {defaults.pcf})")


def render_options(args):
    """The ``RenderOptions`` the shared scene options describe."""
    return RenderOptions(args.technique, args.caps, args.overlay, args.depth_clamp,
                         shadowmap_size=args.shadowmap_size, bias=args.bias, slope_bias=args.slope_bias, pcf=args.pcf,
                         map_room=args.map_room, volumes=args.volumes, scissor=args.scissor)


def register(commands) -> None:
    parser = commands.add_parser("render", help="render one frame of the rendering lab headless",
                                 description="Render one frame of the rendering lab headless (EGL) to a PNG, and optionally "
                                             "its buffers and matrices.")
    add_scene_arguments(parser)
    parser.add_argument("--size", type=arguments.size, default=(800, 600), metavar="WxH", help="image size (default 800x600)")
    parser.add_argument("--out", type=arguments.writable_file, required=True, help="PNG to write")
    parser.add_argument("--dump", type=arguments.writable_file, help="also write the frame's buffers and matrices (.npz)")
    parser.add_argument("--no-info", dest="info", action="store_false", help="leave out the on-image text")
    parser.add_argument("--compare", action="store_true",
                        help="shadow volumes (the --technique, z-fail if it is not one) beside the shadow map, "
                             "disagreements in magenta; the PNG is twice as wide")
    render_instruments.add_arguments(parser)
    parser.set_defaults(run=run)


def scene_and_camera(args):
    """The scene state and camera the shared scene options describe."""
    from ...renderer.camera import Camera, preset_camera
    from ...renderer.scene import Scene

    mesh = None
    if args.mesh:
        from ...renderer.obj import load_obj

        mesh = load_obj(args.mesh)
    scene = Scene(args.precision, mesh=mesh, mesh_name=os.path.basename(args.mesh or ""), single_sided=args.single_sided)
    state = scene.at(args.time, args.light)
    camera = preset_camera(args.preset, scene, state)
    if args.camera is not None or args.target is not None:
        camera = Camera(eye=args.camera or camera.eye, target=args.target or camera.target)
    return scene, state, camera


def check_outputs(args) -> None:
    """Refuse outputs that name one file, the mesh read, or a file in the --passes folder, before any work."""
    arguments.check_outputs({"--out": args.out, "--dump": args.dump}, [(args.mesh, f"the mesh {args.mesh}")] if args.mesh else [],
                            folders={"--passes": args.passes})


def run(args) -> int:
    from visilab.files import encode_image, write_files, write_png

    from ...renderer.annotate import compose
    from ...renderer.context import shared_context
    from ...renderer.dump import dump_bytes
    from ...renderer.shadow_renderer import ShadowRenderer

    if args.compare and args.dump:
        raise ValueError("--dump saves one frame: leave out --compare, or render each technique with --dump")
    check_outputs(args)
    render_instruments.check(args)
    _, state, camera = scene_and_camera(args)
    options = render_options(args)
    renderer = ShadowRenderer(shared_context(), args.size)
    if args.split:
        render_instruments.run_split(args, renderer, state, camera, options)
        renderer.release()
        return 0
    if args.compare:
        from ...renderer.compare import compare, compose_comparison

        comparison = compare(renderer, state, camera, options)
        write_png(args.out, compose_comparison(comparison, args.overlay, info=args.info))
        print(f"shadow volumes and shadow map disagree on {comparison.disagreement:.2%} of the geometry pixels")
        renderer.release()
        return 0
    files = {}
    if args.passes:
        frame, files = render_instruments.render_with_passes(args, renderer, state, camera, options)
        os.makedirs(args.passes, exist_ok=True)
    else:
        frame = renderer.render(state, camera, options)
    renderer.release()
    image = compose(frame, args.overlay, info=args.info)
    files[args.out] = encode_image(args.out, image)
    if args.dump:
        files[args.dump] = dump_bytes(frame, color=image)
    write_files(files)  # together: a failed dump (a full disk) leaves the old --out too
    return 0
