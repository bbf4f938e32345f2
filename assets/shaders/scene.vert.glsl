#version 330
// World-space geometry of the scene (the tori are moved on the CPU each frame).
uniform mat4 u_view_proj;
in vec3 in_position;
in vec3 in_normal;
in vec4 in_color;  // rgb, and a = how strongly the floor/wall checker shows
out vec3 v_position;
out vec3 v_normal;
out vec4 v_color;
// The ambient and the lit pass draw the same triangles with depth test EQUAL:
// their depths must match bit for bit.
invariant gl_Position;

void main() {
    v_position = in_position;
    v_normal = in_normal;
    v_color = in_color;
    gl_Position = u_view_proj * vec4(in_position, 1.0);
}
