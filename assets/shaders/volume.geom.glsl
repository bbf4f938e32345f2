#version 330
// Shadow volumes built on the GPU: the same construction as
// renderer/shadow_volume.py, per triangle, with its three neighbours given by
// GL_TRIANGLES_ADJACENCY (vertices 0, 2, 4 are the triangle, 1, 3, 5 the far vertex
// of the triangle across edges 0-2, 2-4, 4-0).
//   lit triangle (a*Lx + b*Ly + c*Lz + d > 0): near cap (if u_caps), and a side quad
//     for each edge whose neighbour is unlit, wound b, a, a_inf, b_inf;
//   unlit triangle: far cap at infinity (if u_caps).
// Finite vertices are nudged u_offset metres away from the light; infinite ones
// are the direction from the light through the nudged vertex, with w = 0.
layout(triangles_adjacency) in;
layout(triangle_strip, max_vertices = 15) out;

uniform mat4 u_view_proj;
uniform vec3 u_light;
uniform int u_caps;
uniform float u_offset;
in vec3 v_world[];

bool lit(vec3 p0, vec3 p1, vec3 p2) {
    return dot(cross(p1 - p0, p2 - p0), u_light - p0) > 0.0;
}

vec3 nudged(vec3 p) {
    return p + u_offset * normalize(p - u_light);
}

void emit(vec3 p, float w) {
    gl_Position = u_view_proj * vec4(w > 0.0 ? p : p - u_light, w);
    EmitVertex();
}

void main() {
    vec3 v[3] = vec3[3](v_world[0], v_world[2], v_world[4]);
    vec3 across[3] = vec3[3](v_world[1], v_world[3], v_world[5]);
    if (lit(v[0], v[1], v[2])) {
        vec3 near[3] = vec3[3](nudged(v[0]), nudged(v[1]), nudged(v[2]));
        if (u_caps == 1) {
            emit(near[0], 1.0); emit(near[1], 1.0); emit(near[2], 1.0);
            EndPrimitive();
        }
        for (int k = 0; k < 3; ++k) {
            int j = (k + 1) % 3;
            // The neighbour across v[k] -> v[j] runs the edge the other way: (v[j], v[k], across[k]).
            if (!lit(v[j], v[k], across[k])) {
                emit(near[j], 1.0); emit(near[k], 1.0); emit(near[j], 0.0); emit(near[k], 0.0);
                EndPrimitive();
            }
        }
    } else if (u_caps == 1) {
        emit(nudged(v[0]), 0.0); emit(nudged(v[1]), 0.0); emit(nudged(v[2]), 0.0);
        EndPrimitive();
    }
}
