#version 330 core
// Thick 3D segments, stage 3: colour, and the pick id with the endpoint part in bits 26-27
// (1: within u_endpoint_px of the start, 2: of the end).
uniform float u_endpoint_px;
in vec4 g_color;
flat in uint g_id;
noperspective in float g_along_px;
flat in float g_length_px;
flat in int g_ends;
layout(location = 0) out vec4 out_color;
layout(location = 1) out uint out_id;
void main() {
  out_color = g_color;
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
