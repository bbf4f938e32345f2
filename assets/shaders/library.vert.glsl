#version 330 core
// Synthetic library: positions in metres, lighting baked per vertex on the CPU.
uniform mat4 u_mvp;
in vec3 in_position;
in vec2 in_uv;
in float in_layer;
in vec3 in_colour;
out vec2 v_uv;
flat out float v_layer;
out vec3 v_colour;
void main() {
    gl_Position = u_mvp * vec4(in_position, 1.0);
    v_uv = in_uv;
    v_layer = in_layer;
    v_colour = in_colour;
}
