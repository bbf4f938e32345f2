#version 330
// One face of the point light's shadow map: world-space geometry seen from the light.
// Depth only: the fragment stage does nothing, so the rasteriser writes depth alone.
uniform mat4 u_view_proj;
in vec3 in_position;

void main() {
    gl_Position = u_view_proj * vec4(in_position, 1.0);
}
