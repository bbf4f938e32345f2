#version 330
// A textured rectangle in window pixels (top-left origin), for text and pictures over the frame.
uniform vec2 u_viewport;
uniform vec4 u_rect;  // x, y, width, height in pixels
in vec2 in_corner;    // (0,0) .. (1,1)
out vec2 v_uv;

void main() {
    vec2 pixel = u_rect.xy + in_corner * u_rect.zw;
    gl_Position = vec4(pixel.x / u_viewport.x * 2.0 - 1.0, 1.0 - pixel.y / u_viewport.y * 2.0, 0.0, 1.0);
    v_uv = in_corner;
}
