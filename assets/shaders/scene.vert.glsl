#version 330
// The scene, a shape at a time: object-space vertices kept on the GPU, placed by
// u_model (a turn, a move and a uniform scale) and coloured by u_color.
uniform mat4 u_view_proj;
uniform mat4 u_model;
uniform vec4 u_color;  // rgb, and a = how strongly the floor/wall checker shows
in vec3 in_position;
in vec3 in_normal;
out vec3 v_position;
out vec3 v_normal;
out vec4 v_color;
// The ambient and the lit pass draw the same triangles with depth test EQUAL:
// their depths must match bit for bit.
invariant gl_Position;

void main() {
    vec4 world = u_model * vec4(in_position, 1.0);
    v_position = world.xyz;
    v_normal = mat3(u_model) * in_normal;  // a uniform scale: the direction is right, its length is not needed
    v_color = u_color;
    gl_Position = u_view_proj * world;
}
