#version 330
// The lit pass of the shadow-map technique. The lighting is scene.frag.glsl's; the
// alpha channel keeps the share of light the map lets through (1 lit, 0 shadowed),
// which is read back as the frame's shadow mask. PCF_RADIUS is set when the program
// is built (one program per kernel), so the taps' loop unrolls.
// The depth comparison is the texture unit's own (sampler2DShadow, GL_LEQUAL): with
// nearest filtering one tap is one texel's verdict (PCF off); with linear filtering
// each tap is already a bilinear 2x2 PCF, so a KxK kernel takes (K - 1)^2 taps at
// half-texel offsets instead of K^2 fetches. Where the GL has textureGather with a
// compare (GATHER set when the program is built: GL 4.0 / ARB_gpu_shader5), the same
// kernel, the same weights, is read as ((K + 1) / 2)^2 gathers of 2x2 verdicts each,
// weighted here: 4 gathers instead of 4 bilinear taps for 3x3 (9 instead of 16 for
// 5x5), but a gather skips the filtering, and on llvmpipe costs about a quarter.
uniform vec3 u_light;
uniform vec3 u_eye;
uniform sampler2DShadow u_map; // depth atlas: six tiles of u_map_size texels, ATLAS_COLUMNS a row
// FACE_COORDS(d, a, tile, st) is set when the program is built: it picks the face of
// direction d (a = abs(d)), gives its tile (column, row) in the atlas and projects d on
// that face's right and up axes, with the axes and tiles written in as constants (they
// do not depend on the light), which saves llvmpipe the per-pixel indexing of uniform
// arrays and integer division.
uniform float u_focal;         // the faces' projection scale: 1 / tan(half field of view)
uniform int u_map_size;        // texels a tile side
uniform float u_bias;          // constant bias, metres
uniform float u_slope_scale;   // slope bias x a texel's size at unit distance x (1 + PCF radius)
in vec3 v_position;
in vec3 v_normal;
in vec4 v_color;
out vec4 f_color;

#include "lighting.glsl"

// Every division and root here runs per pixel, and on llvmpipe they are a good part
// of this pass: the faces' near and far planes are constants (MAP_NEAR, MAP_FAR, set
// when the program is built), so the window depth takes one division.
const float DEPTH_OFFSET = 0.5 * (MAP_FAR + MAP_NEAR) / (MAP_FAR - MAP_NEAR) + 0.5;
const float DEPTH_SCALE = MAP_FAR * MAP_NEAR / (MAP_FAR - MAP_NEAR);
const float MAX_TANGENT = 19.975;  // tan(acos(0.05)): the slope bias stops growing at 87 degrees

// The window depth a face's projection gives a point at this distance along its axis.
float window_depth(float distance) {
    return DEPTH_OFFSET - DEPTH_SCALE / distance;
}

// Share of the PCF taps around this point that the map says are shadowed.
float shadow_factor() {
    vec3 d = v_position - u_light;
    vec3 a = abs(d);
    vec2 tile, st;
    FACE_COORDS(d, a, tile, st)
    float major = max(a.x, max(a.y, a.z));
    st *= u_focal / major;

    // Slope-scaled bias: where the light grazes a surface one texel spans a long run
    // of distances. The shading normal stands for the surface's slope (the triangle's
    // own, from dFdx/dFdy, costs a third of this pass on llvmpipe).
    // tan(incidence) = |d x n| / |d . n| = sqrt(|d|^2 |n|^2 - (d . n)^2) / |d . n|: one root, one division.
    float dn = abs(dot(d, v_normal));
    float tangent = min(sqrt(max(dot(d, d) * dot(v_normal, v_normal) - dn * dn, 0.0)) / max(dn, 1e-9), MAX_TANGENT);
    float receiver = major * (1.0 - u_slope_scale * tangent) - u_bias;
    float reference = window_depth(max(receiver, MAP_NEAR));

#if PCF_RADIUS == 0
    // |st| < u_focal < 1: the texel is inside the tile's 90-degree part, no clamp needed.
    return 1.0 - texture(u_map, vec3((tile + 0.5 + 0.5 * st) / vec2(ATLAS_COLUMNS, 6 / ATLAS_COLUMNS), reference));
#else
    vec2 origin = tile * float(u_map_size);
    vec2 atlas = vec2(ATLAS_COLUMNS * u_map_size, (6 / ATLAS_COLUMNS) * u_map_size);
    vec2 texel = origin + (st * 0.5 + 0.5) * float(u_map_size);  // continuous, in atlas texels
#if GATHER
    // The (K - 1)^2 bilinear taps at texel +- 0.5 .. +- (R - 0.5) weigh the K texels of
    // each axis around floor(texel) by (1 - f, 1, ..., 1, f) / (K - 1), f = fract(texel).
    // Gather i of an axis reads its columns floor(texel) - R + 2i and the next: taken
    // at that pair's shared edge, so no rounding can shift it a texel. GATHER is only set
    // where the tiles' border is wider than R: the texels weighed are then all in the tile.
    vec2 base = floor(texel);
    vec2 f = texel - base;
    float lit = 0.0;
    for (int j = 0; j <= PCF_RADIUS; ++j) {
        vec2 wy = vec2(j == 0 ? 1.0 - f.y : 1.0, j == PCF_RADIUS ? 0.0 : 1.0);  // rows base.y - R + 2j and + 1
        if (j == PCF_RADIUS) wy.x = f.y;
        for (int i = 0; i <= PCF_RADIUS; ++i) {
            vec2 wx = vec2(i == 0 ? 1.0 - f.x : 1.0, i == PCF_RADIUS ? 0.0 : 1.0);
            if (i == PCF_RADIUS) wx.x = f.x;
            vec2 edge = base + vec2(float(2 * i - PCF_RADIUS + 1), float(2 * j - PCF_RADIUS + 1));
            // x: (left, top), y: (right, top), z: (right, bottom), w: (left, bottom)
            vec4 g = textureGather(u_map, edge / atlas, reference);
            lit += wy.y * dot(g.xy, wx) + wy.x * dot(g.wz, wx);
        }
    }
    return 1.0 - lit / float(4 * PCF_RADIUS * PCF_RADIUS);
#else
    vec2 lowest = origin + 0.5, highest = origin + float(u_map_size) - 0.5;
    float lit = 0.0;
    for (int dy = 0; dy < 2 * PCF_RADIUS; ++dy) {
        for (int dx = 0; dx < 2 * PCF_RADIUS; ++dx) {
            vec2 tap = texel + vec2(float(dx - PCF_RADIUS) + 0.5, float(dy - PCF_RADIUS) + 0.5);
            lit += texture(u_map, vec3(clamp(tap, lowest, highest) / atlas, reference));
        }
    }
    return 1.0 - lit / float(4 * PCF_RADIUS * PCF_RADIUS);
#endif
#endif
}

void main() {
    float shadow = shadow_factor();
    vec3 base = surface_color(v_color, v_position);
    vec3 light = direct_light(base, v_position, v_normal, u_light, u_eye);
    f_color = vec4(AMBIENT * base + (1.0 - shadow) * light, 1.0 - shadow);
}
