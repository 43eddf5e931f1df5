#version 330 core
// Thick 3D segments, stage 1: world -> clip. Pairs of vertices form GL_LINES.
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec4 a_color;
layout(location = 2) in uint a_id;
uniform mat4 u_clip_from_world;
out vec4 v_color;
flat out uint v_id;
void main() {
  gl_Position = u_clip_from_world * vec4(a_position, 1.0);
  v_color = a_color;
  v_id = a_id;
}
