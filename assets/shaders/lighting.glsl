// The lab's lighting, shared by the lit passes (scene.frag.glsl, scene_shadowmap.frag.glsl).
const float AMBIENT = 0.2;

// The surface colour; a checker on the room's walls and floor (colour.a is its
// strength) makes the shadows' shapes easy to read.
vec3 surface_color(vec4 color, vec3 position) {
    vec3 cell = floor(position + 0.5);
    float checker = mod(cell.x + cell.y + cell.z, 2.0);
    return color.rgb * (1.0 - 0.18 * color.a * checker);
}

// Diffuse and specular light from the point light, attenuated; the ambient term is not in it.
vec3 direct_light(vec3 base, vec3 position, vec3 normal, vec3 light, vec3 eye) {
    vec3 n = normalize(normal);
    vec3 to_light = light - position;
    vec3 l = normalize(to_light);
    float diffuse = max(dot(n, l), 0.0);
    vec3 h = normalize(l + normalize(eye - position));
    float specular = diffuse > 0.0 ? pow(max(dot(n, h), 0.0), 48.0) : 0.0;
    float attenuation = 1.0 / (1.0 + 0.008 * dot(to_light, to_light));
    return attenuation * (0.9 * diffuse * base + 0.35 * vec3(specular));
}
