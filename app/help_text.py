"""Hover help for every control: what the concept is, not what the widget does.

Each text is a msgid (marked ``N_`` for extraction), translated where it is shown
(:func:`visilab.app.widgets.with_help`); a tuple holds paragraphs translated one by one.
"""
from .i18n import N_

RENDER_HELP = {
    "technique": N_(
        "How the shadow volumes are counted into the stencil buffer.\n"
        "z-pass: +1 for each volume face in front of the pixel that faces the eye, -1 for each that faces away;\n"
        "        breaks when the eye is inside a volume (the count starts at 1, not 0).\n"
        "z-fail (Carmack's reverse): count the faces behind the pixel instead, from infinity;\n"
        "        robust with the eye inside, but the volumes must be closed (capped).\n"
        "auto: z-pass per occluder unless its shadow may reach the near plane, as production engines do.\n"
        "none: no shadows, the reference for speed.\n"
        "shadow map: render the distances from the light into a cube map, then compare each pixel's own distance\n"
        "        with it; no geometry work, but resolution-bound (aliasing) and needing a bias (acne vs peter-panning)."
    ),
    "gpu_volumes": N_("Build the volumes in a geometry shader over TRIANGLES_ADJACENCY: each triangle sees its three\n"
                      "neighbours, so it can find its silhouette edges and extrude them on the GPU, with no CPU work a frame."),
    "compare": N_("Render the same frame by a second technique beside the first (left: the technique chosen above,\n"
                  "right: this one); pixels where their shadows disagree in magenta. z-pass beside z-fail with the\n"
                  "eye inside shows where z-pass miscounts; shadow map beside z-fail shows aliasing and acne."),
    "pass_view": N_("Stop the picture after one pass of the frame and show its colour, depth or stencil buffer as that\n"
                    "pass left them (the stencil as the heat map): ambient lays down depth, the volumes count into the\n"
                    "stencil without touching colour, lit adds light only where the stencil is 0. The pass shown is\n"
                    "marked >> in the passes table."),
    "map_size": N_("Texels along a side of each cube face: fewer make blocky, aliased shadow edges."),
    "bias": N_("Constant depth bias: too little and lit surfaces shadow themselves (acne, stripes);\n"
               "too much and shadows detach from their casters (peter-panning)."),
    "slope_bias": N_("Bias that grows with the angle between the surface and the light, where acne is worst."),
    "pcf": N_("Percentage-closer filtering: average the map test over a k x k block of texels for softer, less aliased edges."),
    "mesh": N_("The shadow casters: the four tori, or a shipped mesh (a closed house, a knot, an open box)\n"
               "following their motion. Open meshes show why z-fail needs closed volumes."),
    "shadowmap": N_("The shadow map itself, as an unfolded cube of distances from the light."),
    "scissor_volumes": N_("Draw each volume only inside its scissor rectangle: the screen bound of the part of the\n"
                          "volume inside the room, the only place it can shadow something (Doom 3 did this). The counts\n"
                          "are the same; the fill is less. Here, on a CPU rasteriser, it saves about as much as it costs."),
    "scissor": N_("Each volume's scissor rectangle, dashed: outside it the volume cannot change a count."),
    "caps": N_(
        "Close each volume: the light-facing triangles as the near cap, the others pushed to infinity as the far cap.\n"
        "z-fail counts from infinity, so an open volume miscounts; z-pass never needs caps."
    ),
    "silhouettes": N_("The silhouette edges: between a triangle facing the light and one facing away. The volumes are extruded from them."),
    "volumes": N_("The shadow volumes drawn translucent: faces towards the eye warm, faces away cool."),
    "stencil": N_("The stencil count per pixel after the volume pass. 0 is lit; anything else is in shadow.\n"
                  "Wrong counts show as negative."),
    "pause": N_("Stop the tori so one frame can be studied."),
    "step": N_("Advance one frame (1/30 s of animation), also while paused."),
    "speed": N_("How fast the animation runs; the scene is a pure function of time, so any frame can be reproduced."),
    "light": N_("Height of the point light. The volumes start at the silhouettes and go away from the light to infinity (w = 0)."),
    "precision": N_("Tessellation of each torus (2 N^2 triangles). More triangles: smoother silhouettes, more volume faces to fill."),
    "overview": N_("A view of the whole room, from outside every shadow."),
    "inside": N_("The eye inside the green torus' shadow volume: compare z-pass (wrong everywhere) with z-fail."),
    "image": N_("Drag to orbit the camera, use the wheel to zoom. Click a pixel (without moving) to probe it: every\n"
                "shadow-volume face the eye ray crosses, in order, before or behind the surface, the counts z-pass and\n"
                "z-fail leave there, and what the ray cast to the light says."),
    "passes": N_("The passes of this frame, in order: what each draws, which buffers it writes, the depth and stencil tests."),
    "save_picture": N_("Save the picture alone (no controls) as a PNG in the folder visilab was started from."),
    "record": N_("Record the picture as it changes (at most 10 s, 15 frames a second), then stop: an animated GIF\n"
                 "for a slide, in the folder visilab was started from."),
    "frame_time": N_("Milliseconds for the whole frame, the volumes built on the CPU and the GPU work finished."),
    "depth_clamp": N_("Where the volumes end. Off: the projection's far plane is at infinity, so the far cap (pushed to\n"
                      "w = 0) is never clipped. On: a far plane at 200 m with GL's depth clamp, which keeps the\n"
                      "clipped far cap's depths at 1 instead; both count the same."),
    "map_room": N_("Draw the room into the shadow map too, not only the casters: the walls then show acne."),
    "time": N_("The animation's time in seconds: the scene is a pure function of it."),
    "camera": N_("Where the eye is: a preset, or where the drag and the wheel took it."),
    "overlays": N_("What is drawn over the frame to show how it was made."),
}

PRECISION_RECALL = N_("precision = TP / (TP + FP): of the answers accepted, the share that is right.\n"
                      "recall = TP / (queries whose place is in the map): of what could be found, the share found.")

LOCALIZE_HELP = {
    "source": N_("Where the map and query traversals come from: the built-in synthetic library (exact ground truth),\n"
                 "or a folder holding map/ and query/ traversals (README: Traversal format)."),
    "method": N_("FAB-MAP: every map frame is a place and builds the vocabulary and the Chow-Liu tree.\n"
                 "FAB-MAP*: only distinct frames (GIST distance to the previous frame above theta_GIST) do;\n"
                 "repeated views no longer split the probability between near-identical places."),
    "theta_fabmap": N_("theta_FABMAP: a query is accepted as a known place when its best place's probability reaches this.\n"
                       "Below it the query counts as 'not in the map' (a false negative if it was)."),
    "theta_gist": N_("theta_GIST: FAB-MAP* keeps frame i when the GIST distance between frames i and i-1 exceeds this.\n"
                     "Move it to see which frames would be kept; retrain to use it."),
    "retrain": N_("Train FAB-MAP* again with the theta_GIST of the slider (in the background)."),
    "step": N_("Step through the query run, one frame at a time, or play it."),
    "play_rate": N_("Queries a second while playing: slow to read each answer, fast to watch the whole run."),
    "images": N_("Left: the query frame. Right: the map frame of the place the method chose."),
    "bars": N_("p(L_i | Z): the five most probable places, named by their map frame, green when that place is right\n"
               "and red when not, and the new place (grey: not in the map). They sum to at most 1."),
    "route": N_("The route from above: the map traversal (grey line), the query's true position (blue diamond), the chosen\n"
                "place (green circle when within the tolerance, red cross when not)."),
    "gist": N_("GIST distance between consecutive map frames (grey), theta_GIST (red line), the frames FAB-MAP* keeps\n"
               "(green dots) and those it drops as repeats of the frame before (red crosses)."),
    # A tuple: paragraphs translated one by one (the precision/recall definitions are shared).
    "pr": (N_("Precision against recall as theta_FABMAP sweeps from 1 down to 0, one colour a method; the dot on each\n"
              "curve is its current theta_FABMAP."), PRECISION_RECALL),
    "table": (N_("Recall / precision at the paper's thresholds (its Table 2), for both methods on this data."),
              PRECISION_RECALL),
    "matches": N_("Every answer of the method: across, the query frame; up, the map frame of the place it chose.\n"
                  "Blue squares: the correct places. Green dots: accepted and right. Red crosses: accepted and wrong.\n"
                  "Orange rings: rejected though right (missed). Faint red crosses: rejected and wrong.\n"
                  "The vertical line is the query being stepped through."),
    "tree": N_("The Chow-Liu tree of the chosen method: its strongest edges, each word shown by a patch of a map image\n"
               "where it occurs, with the mutual information on the edge (visilab tree draws the same)."),
    "explain": N_("Why this place: the visual words of the query and of the chosen place drawn on both images (shared\n"
                  "words joined), and the words that moved the decision most, each with its contribution to\n"
                  "log p(Z | best) - log p(Z | reference) and its Chow-Liu parent (reference: the new place)."),
    "save_picture": N_("Save the query and the chosen place side by side as a PNG in the folder visilab was started from."),
    "record": N_("Record each query shown (play or step through the run), then stop: an animated GIF for a slide,\n"
                 "in the folder visilab was started from."),
    "probability": N_("p = p(L_best | Z): the method's probability that the query was taken at the chosen place, given the\n"
                      "words seen; the new place's probability is that it was taken somewhere not in the map. Honest\n"
                      "probabilities mean: of all answers with p near 0.8, about 80% are right (the evaluation tab's\n"
                      "reliability diagram draws that, and the expected calibration error sums how far off it is)."),
    "reliability": N_("The reliability diagram: the answers binned by p (0-0.1, 0.1-0.2, ...); each bar is the share of\n"
                      "that bin's answers that are right. On the grey diagonal p means what it says. The expected\n"
                      "calibration error is the count-weighted mean gap between each bin's mean p and its share right."),
    "verdicts": N_("TP (true positive): accepted (p >= theta_FABMAP) and right. FP (false positive): accepted but wrong.\n"
                   "FN (false negative): rejected though the query's place is in the map. TN (true negative): rejected, and\n"
                   "the place is not in the map. Right means within the tolerance of the query's true position (poses.csv)\n"
                   "or listed for it in matches.csv."),
}

LESSON_HELP = {
    "save_lesson": N_("Save every setting of both labs as they are now (technique, camera, time, overlays, mesh, shadow map;\n"
                      "dataset, method, thresholds, query, tab) as a lesson file in the folder visilab was started from;\n"
                      "open it again with visilab gui --lesson FILE. visilab lessons lists the shipped ones."),
    "add_to_lecture": N_("Add both labs as they are now as the next step of the lecture being written: a lecture file\n"
                         "in the folder visilab was started from (made at the first add). Open it with\n"
                         "visilab gui --lecture FILE, then Page Down / Page Up (a presenter's clicker) to move through it."),
    "previous_lesson": N_("The lecture's previous lesson. Key: Page Up or Left."),
    "next_lesson": N_("The lecture's next lesson. Key: Page Down or Right (a presenter's clicker)."),
    "keys": N_("Every key of the study app. Key: F1 or ?"),
}
