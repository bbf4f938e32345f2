"""Hover help for every control: what the concept is, not what the widget does."""

RENDER_HELP = {
    "technique": (
        "How the shadow volumes are counted into the stencil buffer.\n"
        "z-pass: +1 for each volume face in front of the pixel that faces the eye, -1 for each that faces away;\n"
        "        breaks when the eye is inside a volume (the count starts at 1, not 0).\n"
        "z-fail (Carmack's reverse): count the faces behind the pixel instead, from infinity;\n"
        "        robust with the eye inside, but the volumes must be closed (capped).\n"
        "auto: z-pass per occluder unless its shadow may reach the near plane, as production engines do.\n"
        "none: no shadows, the reference for speed."
    ),
    "caps": (
        "Close each volume: the light-facing triangles as the near cap, the others pushed to infinity as the far cap.\n"
        "z-fail counts from infinity, so an open volume miscounts; z-pass never needs caps."
    ),
    "silhouettes": "The silhouette edges: between a triangle facing the light and one facing away. The volumes are extruded from them.",
    "volumes": "The shadow volumes drawn translucent: faces towards the eye warm, faces away cool.",
    "stencil": "The stencil count per pixel after the volume pass. 0 is lit; anything else is in shadow. Wrong counts show as negative.",
    "pause": "Stop the tori so one frame can be studied.",
    "step": "Advance one frame (1/30 s of animation), also while paused.",
    "speed": "How fast the animation runs; the scene is a pure function of time, so any frame can be reproduced.",
    "light": "Height of the point light. The volumes start at the silhouettes and go away from the light to infinity (w = 0).",
    "precision": "Tessellation of each torus (2 N^2 triangles). More triangles: smoother silhouettes, more volume faces to fill.",
    "overview": "A view of the whole room, from outside every shadow.",
    "inside": "The eye inside the green torus' shadow volume: compare z-pass (wrong everywhere) with z-fail.",
    "image": "Drag to orbit the camera, use the wheel to zoom.",
    "passes": "The passes of this frame, in order: what each draws, which buffers it writes, the depth and stencil tests.",
    "frame_time": "Milliseconds for the whole frame, the volumes built on the CPU and the GPU work finished.",
}
