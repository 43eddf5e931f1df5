#version 330 core
// Lit, textured triangles (TexturedMesh): position, normal, (u, v, texture layer).
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec3 a_uvl;
uniform mat4 u_clip_from_world;
out vec3 v_world;
out vec3 v_normal;
out vec3 v_uvl;
void main() {
  gl_Position = u_clip_from_world * vec4(a_position, 1.0);
  v_world = a_position;
  v_normal = a_normal;
  v_uvl = a_uvl;
}
