#version 330
// The GPU volume builder's input: the scene's world-space vertices, unchanged.
in vec3 in_position;
out vec3 v_world;

void main() {
    v_world = in_position;
}
