#version 330 core
// The camera image over the whole viewport; texel row 0 is the image's top row, so image pixel
// (u, v) covers NDC x = 2 (u + 0.5) / W - 1, y = 1 - 2 (v + 0.5) / H like every overlay.
out vec2 v_uv;
void main() {
  vec2 corner = vec2(float(gl_VertexID & 1), float((gl_VertexID >> 1) & 1));
  v_uv = vec2(corner.x, 1.0 - corner.y);
  gl_Position = vec4(corner * 2.0 - 1.0, 0.0, 1.0);
}
