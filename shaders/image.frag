#version 330 core
uniform sampler2D u_image;
uniform int u_grey;  // 1: a one-channel image, shown as grey
in vec2 v_uv;
layout(location = 0) out vec4 out_color;
layout(location = 1) out uint out_id;
void main() {
  vec4 texel = texture(u_image, v_uv);
  out_color = u_grey != 0 ? vec4(texel.rrr, 1.0) : vec4(texel.rgb, 1.0);
  out_id = 0u;
}
