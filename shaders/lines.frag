#version 330 core
// Thick 3D segments, stage 3. Colour pass: the segment's colour. ID pass: the pick id with the
// endpoint part in bits 26-27 (1: within u_endpoint_px of the start, 2: of the end).
layout(location = 0) out vec4 out_color;
layout(location = 1) out uint out_id;
#if LINELOC_PICK
uniform float u_endpoint_px;
flat in uint g_id;
noperspective in float g_along_px;
flat in float g_length_px;
flat in int g_ends;
void main() {
  out_color = vec4(0.0);
  uint part = 0u;
  if (u_endpoint_px > 0.0) {
    if ((g_ends & 1) != 0 && g_along_px < u_endpoint_px) {
      part = 1u;
    } else if ((g_ends & 2) != 0 && g_along_px > g_length_px - u_endpoint_px) {
      part = 2u;
    }
  }
  out_id = g_id == 0u ? 0u : (g_id | (part << 26));
}
#else
flat in vec4 g_color;
void main() {
  out_color = g_color;
  out_id = 0u;
}
#endif
