"""Run by test_shared_texture on the test display: a SharedTexture beside the textures the
built-in library leaves alive (a texture array, a depth texture of the picture's size, an
RGBA texture of its size), then one whose GL texture is never found.

Prints one JSON line: what the window showed, the GL state around the search, and how
often the search ran."""
import json
import sys

import dearpygui.dearpygui as dpg
import numpy as np
from OpenGL.raw.GL.VERSION.GL_1_3 import GL_TEXTURE0, glActiveTexture

from visilab.app import shared_texture
from visilab.app.shared_texture import SEARCH_FRAMES, SharedTexture
from visilab.renderer import gl_stencil
from visilab.renderer.context import create_context

SIZE = (64, 48)
VIEWPORT = (320, 200)


def on_screen(image) -> list[int]:
    """The colour the window shows at the middle of ``image``."""
    x, y = dpg.get_item_rect_min(image)
    screen = gl_stencil.read_screen(VIEWPORT)[::-1]  # top row first
    return screen[int(y) + SIZE[1] // 2, int(x) + SIZE[0] // 2].tolist()


def texture_binding() -> int:
    """The 2D texture bound to unit 0 (ModernGL writes a texture through a unit of its own)."""
    glActiveTexture(GL_TEXTURE0)
    bound = np.zeros(1, np.int32)
    gl_stencil.GL.glGetIntegerv(gl_stencil.GL.GL_TEXTURE_BINDING_2D, bound)
    return int(bound[0])


def frames(ctx, texture, picture, count) -> bool:
    """Show ``picture`` for ``count`` frames; whether each show gave back the 2D binding and the framebuffer."""
    mine = ctx.texture((4, 4), 4)
    kept = True
    for _ in range(count):
        mine.use(0)
        ctx.screen.use()
        texture.show(picture)
        kept &= texture_binding() == mine.glo and ctx.fbo is ctx.screen
        dpg.render_dearpygui_frame()  # binds its own textures
    mine.release()
    return kept


def main() -> int:
    dpg.create_context()
    dpg.create_viewport(width=VIEWPORT[0], height=VIEWPORT[1])
    dpg.setup_dearpygui()
    dpg.show_viewport()
    dpg.render_dearpygui_frame()
    ctx = create_context("attach")
    width, height = SIZE
    report = {}
    with dpg.texture_registry() as registry:
        found = SharedTexture(registry, SIZE, ctx)
    # Made between the probes, as the built-in library's renderer makes them while the GUI
    # runs: the search meets them, and must pass over them.
    alive = [ctx.texture_array((width, height, 2), 4), ctx.depth_texture(SIZE), ctx.texture(SIZE, 4)]
    with dpg.window(pos=(0, 0), width=VIEWPORT[0], height=VIEWPORT[1], no_title_bar=True):
        image = dpg.add_image(found.tag, width=width, height=height)
    red = np.zeros((height, width, 3), np.uint8)
    red[..., 0] = 255
    report["state_kept"] = frames(ctx, found, red, SEARCH_FRAMES + 1)
    report["found"] = found._gl is not None
    report["found_shows"] = on_screen(image)
    report["error"] = ctx.error

    searches = []

    def nothing_new(first, stop):  # as if Dear PyGui had given its texture a name from before the first probe
        searches.append(stop)
        return []

    shared_texture.gl_stencil.live_textures = nothing_new
    with dpg.texture_registry() as registry:
        lost = SharedTexture(registry, SIZE, ctx)
    dpg.configure_item(image, texture_tag=lost.tag)
    green = np.zeros((height, width, 3), np.uint8)
    green[..., 1] = 255
    static = lost.tag
    report["lost_state_kept"] = frames(ctx, lost, green, 2 * SEARCH_FRAMES)
    report["lost_searches"] = len(searches)
    report["lost_moved"] = lost.tag != static and dpg.get_item_configuration(image)["texture_tag"] == lost.tag
    report["lost_shows"] = on_screen(image)
    report["lost_error"] = ctx.error
    print(json.dumps(report))
    for texture in (found, lost, *alive):
        texture.release()
    dpg.destroy_context()
    return 0


if __name__ == "__main__":
    sys.exit(main())
