#version 330 core
// Thick 3D segments, stage 2: each line becomes a screen-aligned quad u_width_px wide with
// square caps, after clipping against the near plane (z >= -w in clip space).
// LINELOC_PICK (defined by the C++ ProgramSpec): 0 for the colour pass (flat colour only, the
// leanest setup for llvmpipe), 1 for the ID pass (pick id and the distance along the segment).
layout(lines) in;
layout(triangle_strip, max_vertices = 4) out;
uniform vec2 u_viewport_px;
uniform float u_width_px;
in vec4 v_color[];
flat in uint v_id[];
#if LINELOC_PICK
flat out uint g_id;
noperspective out float g_along_px;  // distance from the start endpoint, pixels
flat out float g_length_px;
flat out int g_ends;  // bit 0: start endpoint on screen, bit 1: end endpoint on screen
#else
flat out vec4 g_color;
#endif

// Outputs are undefined after EmitVertex, so every vertex sets all of them.
int ends = 3;
float length_px = 0.0;

void Emit(vec4 clip, vec2 offset_px, float along) {
  vec2 ndc = clip.xy / clip.w + offset_px * 2.0 / u_viewport_px;
  gl_Position = vec4(ndc * clip.w, clip.z, clip.w);
#if LINELOC_PICK
  g_id = v_id[0];
  g_along_px = along;
  g_length_px = length_px;
  g_ends = ends;
#else
  g_color = v_color[0];
#endif
  EmitVertex();
}

void main() {
  vec4 p0 = gl_in[0].gl_Position;
  vec4 p1 = gl_in[1].gl_Position;
  float d0 = p0.z + p0.w;
  float d1 = p1.z + p1.w;
  if (d0 < 0.0 && d1 < 0.0) return;
  if (d0 < 0.0) {
    p0 = mix(p0, p1, d0 / (d0 - d1));
    ends = 2;
  } else if (d1 < 0.0) {
    p1 = mix(p0, p1, d0 / (d0 - d1));
    ends = 1;
  }
  vec2 s0 = (p0.xy / p0.w * 0.5 + 0.5) * u_viewport_px;
  vec2 s1 = (p1.xy / p1.w * 0.5 + 0.5) * u_viewport_px;
  float len = length(s1 - s0);
  vec2 dir = len > 1e-6 ? (s1 - s0) / len : vec2(1.0, 0.0);
  vec2 normal = vec2(-dir.y, dir.x);
  float half_width = 0.5 * u_width_px;
  length_px = len;
  Emit(p0, -dir * half_width + normal * half_width, -half_width);
  Emit(p0, -dir * half_width - normal * half_width, -half_width);
  Emit(p1, dir * half_width + normal * half_width, len + half_width);
  Emit(p1, dir * half_width - normal * half_width, len + half_width);
  EndPrimitive();
}
