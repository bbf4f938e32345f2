#version 330
uniform vec3 u_light;
uniform vec3 u_eye;
uniform int u_ambient_only;  // 1 in the ambient pass, 0 in the lit pass
in vec3 v_position;
in vec3 v_normal;
in vec4 v_color;
out vec4 f_color;

const float AMBIENT = 0.2;

void main() {
    vec3 base = v_color.rgb;
    // A checker on the room's walls and floor makes the shadows' shapes easy to read.
    vec3 cell = floor(v_position + 0.5);
    float checker = mod(cell.x + cell.y + cell.z, 2.0);
    base *= 1.0 - 0.18 * v_color.a * checker;

    vec3 ambient = AMBIENT * base;
    if (u_ambient_only == 1) {
        f_color = vec4(ambient, 1.0);
        return;
    }
    vec3 n = normalize(v_normal);
    vec3 to_light = u_light - v_position;
    vec3 l = normalize(to_light);
    float diffuse = max(dot(n, l), 0.0);
    vec3 h = normalize(l + normalize(u_eye - v_position));
    float specular = diffuse > 0.0 ? pow(max(dot(n, h), 0.0), 48.0) : 0.0;
    float attenuation = 1.0 / (1.0 + 0.008 * dot(to_light, to_light));
    f_color = vec4(ambient + attenuation * (0.9 * diffuse * base + 0.35 * vec3(specular)), 1.0);
}
