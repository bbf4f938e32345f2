#version 330
// One face of the point light's shadow map: the scene seen from the light.
// Depth only: the fragment stage does nothing, so the rasteriser writes depth alone.
uniform mat4 u_view_proj;
uniform mat4 u_model;
in vec3 in_position;

void main() {
    gl_Position = u_view_proj * (u_model * vec4(in_position, 1.0));
}
