#version 330 core
// A texture layer (or plain white when the layer is negative) times the baked light.
uniform sampler2DArray u_textures;
in vec2 v_uv;
flat in float v_layer;
in vec3 v_colour;
out vec4 f_colour;
void main() {
    vec3 albedo = v_layer < 0.0 ? vec3(1.0) : texture(u_textures, vec3(v_uv, v_layer)).rgb;
    f_colour = vec4(clamp(albedo * v_colour, 0.0, 1.0), 1.0);
}
