#version 330
// Homogeneous positions: w = 0 puts a shadow volume's far vertices at infinity.
uniform mat4 u_view_proj;
uniform float u_depth_bias;  // pulls silhouette lines in front of the surface they lie on
in vec4 in_position;

void main() {
    gl_Position = u_view_proj * in_position;
    gl_Position.z -= u_depth_bias * gl_Position.w;
}
