#version 330
uniform vec3 u_light;
uniform vec3 u_eye;
uniform int u_ambient_only;  // 1 in the ambient pass, 0 in the lit pass
in vec3 v_position;
in vec3 v_normal;
in vec4 v_color;
out vec4 f_color;

#include "lighting.glsl"

void main() {
    vec3 base = surface_color(v_color, v_position);
    vec3 ambient = AMBIENT * base;
    if (u_ambient_only == 1) {
        f_color = vec4(ambient, 1.0);
        return;
    }
    f_color = vec4(ambient + direct_light(base, v_position, v_normal, u_light, u_eye), 1.0);
}
