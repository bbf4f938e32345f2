#version 330
// The GPU volume builder's input: the scene's object-space vertices, placed by u_model.
uniform mat4 u_model;
in vec3 in_position;
out vec3 v_world;

void main() {
    v_world = (u_model * vec4(in_position, 1.0)).xyz;
}
