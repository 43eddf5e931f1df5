#version 330 core
// Texel (x, y) of the splat texture is window pixel (x, y): (value, window depth bits), depth
// 1.0 = empty. The value is the packed RGBA8 colour in the colour pass and the pick id in the ID
// pass (only one attachment is drawn in each). Depth is written so points and thick lines
// occlude each other correctly.
uniform usampler2D u_splat;
layout(location = 0) out vec4 out_color;
layout(location = 1) out uint out_id;
void main() {
  uvec2 texel = texelFetch(u_splat, ivec2(gl_FragCoord.xy), 0).rg;
  float depth = uintBitsToFloat(texel.g);
  if (depth >= 1.0) discard;
  uint c = texel.r;
  out_color = vec4(float(c & 255u), float((c >> 8) & 255u), float((c >> 16) & 255u),
                   float(c >> 24)) / 255.0;
  out_id = c;
  gl_FragDepth = depth;
}
