"""``visilab probe``: what the eye ray to one pixel of a frame crosses, and what each method counts."""
from __future__ import annotations

import json

from . import arguments
from .render import add_scene_arguments, render_options, scene_and_camera


def register(commands) -> None:
    parser = commands.add_parser("probe", help="probe one pixel: the shadow-volume faces its eye ray crosses",
                                 description="Probe one pixel of a frame (the render command's options): every "
                                             "shadow-volume face on its eye ray in order, the stencil counts z-pass and "
                                             "z-fail leave there, the frame's verdict and the CPU ray cast's.")
    add_scene_arguments(parser)
    parser.add_argument("--size", type=arguments.size, default=(800, 600), metavar="WxH", help="frame size (default 800x600)")
    parser.add_argument("--x", type=arguments.whole_number, required=True, help="pixel column, from the left")
    parser.add_argument("--y", type=arguments.whole_number, required=True, help="pixel row, from the top")
    parser.add_argument("--json", action="store_true", help="print the answer as JSON")
    parser.set_defaults(run=run)


def run(args) -> int:
    from ...renderer.context import shared_context
    from ...renderer.probe import VolumeProbe, describe
    from ...renderer.shadow_renderer import ShadowRenderer

    _, state, camera = scene_and_camera(args)
    options = render_options(args)
    probe = VolumeProbe(state, camera, args.size, caps=options.caps, depth_clamp=options.depth_clamp)
    probe.ndc(args.x, args.y)  # a pixel off the frame is refused before rendering
    renderer = ShadowRenderer(shared_context(), args.size)
    frame = renderer.render(state, camera, options)
    renderer.release()
    answer = probe.at(args.x, args.y, frame_shadow=bool(frame.shadow[args.y, args.x]))
    print(json.dumps(answer.as_dict(), indent=2) if args.json else describe(answer, options.technique, options.caps))
    return 0
