#version 330 core
// Untextured geometry (triangles, points, 1-pixel lines): labels, overlay points, baselines.
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec4 a_color;
layout(location = 2) in uint a_id;
uniform mat4 u_clip_from_world;
uniform float u_point_size_px;
out vec4 v_color;
flat out uint v_id;
void main() {
  gl_Position = u_clip_from_world * vec4(a_position, 1.0);
  gl_PointSize = u_point_size_px;
  v_color = a_color;
  v_id = a_id;
}
