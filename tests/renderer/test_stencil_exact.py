"""Tiny framebuffers, exact answers: the GL stencil counts against a numpy oracle."""
import numpy as np
import pytest

from visilab import assets
from visilab.renderer import gl_stencil
from visilab.renderer.passes import Pass, volume_pass

SIZE = 8
SCENE_PASS = Pass("depth", "scene", "lay down depth", color_write=False, cull="none")
# Quads in clip space, edges on pixel boundaries: (x0, x1, y0, y1, ndc z, front facing?)
QUADS = [
    (-1.0, 0.5, -1.0, 1.0, -0.2, True),
    (-1.0, 1.0, -1.0, 0.5, 0.4, False),
    (-0.5, 0.25, -0.75, 0.75, -0.9, True),
    (0.0, 1.0, 0.0, 1.0, -0.95, False),  # in front of everything, leaving: negative counts in z-pass
]


def scene_depth():
    """Window depth per pixel (bottom row first): 0.5 on the left half, 0.2 on the right."""
    depth = np.full((SIZE, SIZE), 0.5)
    depth[:, SIZE // 2:] = 0.2
    return depth


def covered(x0, x1, y0, y1):
    centres = -1 + (np.arange(SIZE) + 0.5) * 2 / SIZE
    return (centres[:, None] > y0) & (centres[:, None] < y1) & (centres[None, :] > x0) & (centres[None, :] < x1)


def oracle(method):
    count = np.zeros((SIZE, SIZE), int)
    depth = scene_depth()
    for x0, x1, y0, y1, z, front in QUADS:
        inside = covered(x0, x1, y0, y1)
        passes = (z + 1) / 2 < depth
        if method == "zpass":
            count += inside * passes * (1 if front else -1)
        else:
            count += inside * ~passes * (-1 if front else 1)
    return (count % 256).astype(np.uint8)


def quad(x0, x1, y0, y1, z, front):
    corners = [(x0, y0), (x1, y0), (x1, y1), (x0, y1)]
    order = [0, 1, 2, 0, 2, 3] if front else [0, 2, 1, 0, 3, 2]
    return np.array([[*corners[i], z, 1.0] for i in order], np.float32)


@pytest.fixture
def tiny(ctx):
    target = gl_stencil.StencilFramebuffer(ctx, (SIZE, SIZE))
    program = ctx.program(vertex_shader=assets.read_text("shaders/flat.vert.glsl"),
                          fragment_shader=assets.read_text("shaders/flat.frag.glsl"))
    program["u_view_proj"].write(np.eye(4, dtype=np.float32))
    program["u_depth_bias"].value = 0.0
    buffers = []

    def draw(vertices):
        buffer = ctx.buffer(np.ascontiguousarray(vertices))
        buffers.append(buffer)
        ctx.vertex_array(program, [(buffer, "4f", "in_position")]).render()

    yield target, draw
    gl_stencil.reset(ctx)
    for buffer in buffers:
        buffer.release()
    program.release()
    target.release()


def lay_down_depth(ctx, target, draw):
    target.clear()
    gl_stencil.apply(ctx, target.fbo, SCENE_PASS)
    draw(np.concatenate([quad(-1, 0, -1, 1, 0.0, True), quad(0, 1, -1, 1, -0.6, True)]))


def test_depth_is_laid_down_as_the_oracle_assumes(ctx, tiny):
    target, draw = tiny
    lay_down_depth(ctx, target, draw)
    assert np.allclose(target.read_depth(), scene_depth(), atol=1e-6)
    assert np.all(target.read_stencil() == 0)


@pytest.mark.parametrize("method", ["zpass", "zfail"])
def test_two_sided_stencil_counts_match_the_oracle_exactly(ctx, tiny, method):
    target, draw = tiny
    lay_down_depth(ctx, target, draw)
    gl_stencil.apply(ctx, target.fbo, volume_pass(method, depth_clamp=False))
    draw(np.concatenate([quad(*q) for q in QUADS]))
    stencil = target.read_stencil()
    expected = oracle(method)
    assert len(np.unique(expected)) >= 3  # the case exercises several counts, wrap-around included for z-pass
    np.testing.assert_array_equal(stencil, expected)
    assert np.allclose(target.read_depth(), scene_depth(), atol=1e-6)  # the volume pass wrote no depth


def test_clear_resets_the_stencil_that_fbo_clear_leaves(ctx, tiny):
    target, draw = tiny
    lay_down_depth(ctx, target, draw)
    gl_stencil.apply(ctx, target.fbo, volume_pass("zfail", depth_clamp=False))
    draw(quad(-1, 1, -1, 1, 0.9, False))
    assert np.all(target.read_stencil() == 1)
    target.clear()
    assert np.all(target.read_stencil() == 0)


def test_depth_clamp_keeps_geometry_beyond_the_far_plane(ctx, tiny):
    target, draw = tiny
    beyond_far = quad(-1, 1, -1, 1, 1.5, False)  # z > w: clipped away without depth clamp
    for clamp, expected in ((False, 0), (True, 1)):
        lay_down_depth(ctx, target, draw)
        gl_stencil.apply(ctx, target.fbo, volume_pass("zfail", depth_clamp=clamp))
        draw(beyond_far)
        assert np.all(target.read_stencil() == expected)
