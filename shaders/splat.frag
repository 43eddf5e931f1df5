#version 330 core
// Texel (x, y) of the splat buffers is window pixel (x, y): colour, window depth (1 = empty),
// pick id. Depth is written so points and thick lines occlude each other correctly.
uniform sampler2D u_color;
uniform sampler2D u_depth;
uniform usampler2D u_id;
layout(location = 0) out vec4 out_color;
layout(location = 1) out uint out_id;
void main() {
  ivec2 pixel = ivec2(gl_FragCoord.xy);
  float depth = texelFetch(u_depth, pixel, 0).r;
  if (depth >= 1.0) discard;
  gl_FragDepth = depth;
  out_color = texelFetch(u_color, pixel, 0);
  out_id = texelFetch(u_id, pixel, 0).r;
}
