#version 330 core
// Texel (x, y) of the splat buffers is window pixel (x, y): window depth (1 = empty) and
// (packed RGBA8 colour, pick id). Depth is written so points and thick lines occlude each
// other correctly.
uniform usampler2D u_color_id;
uniform sampler2D u_depth;
layout(location = 0) out vec4 out_color;
layout(location = 1) out uint out_id;
void main() {
  ivec2 pixel = ivec2(gl_FragCoord.xy);
  float depth = texelFetch(u_depth, pixel, 0).r;
  if (depth >= 1.0) discard;
  uvec2 color_id = texelFetch(u_color_id, pixel, 0).rg;
  uint c = color_id.r;
  out_color = vec4(float(c & 255u), float((c >> 8) & 255u), float((c >> 16) & 255u),
                   float(c >> 24)) / 255.0;
  gl_FragDepth = depth;
  out_id = color_id.g;
}
