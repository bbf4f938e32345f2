#version 330
uniform vec4 u_front_color;
uniform vec4 u_back_color;
out vec4 f_color;

void main() {
    f_color = gl_FrontFacing ? u_front_color : u_back_color;
}
