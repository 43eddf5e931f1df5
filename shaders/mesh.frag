#version 330 core
// albedo * (ambient + sum power |n.l| / (1 + 0.15 d^2)) * exposure, gamma 1/2.2; id 0.
uniform sampler2DArray u_textures;
uniform vec3 u_lights[8];
uniform int u_light_count;
uniform float u_light_power;
uniform float u_ambient;
uniform float u_exposure;
uniform vec3 u_eye;
in vec3 v_world;
in vec3 v_normal;
in vec3 v_uvl;
layout(location = 0) out vec4 out_color;
layout(location = 1) out uint out_id;
void main() {
  vec3 n = normalize(v_normal);
  if (dot(n, u_eye - v_world) < 0.0) n = -n;  // either side is lit
  float light = u_ambient;
  for (int i = 0; i < u_light_count; ++i) {
    vec3 to_light = u_lights[i] - v_world;
    float d2 = dot(to_light, to_light);
    light += u_light_power * max(dot(n, to_light * inversesqrt(d2)), 0.0) / (1.0 + 0.15 * d2);
  }
  float albedo = texture(u_textures, v_uvl).r;
  float radiance = clamp(albedo * light * u_exposure, 0.0, 1.0);
  out_color = vec4(vec3(pow(radiance, 1.0 / 2.2)), 1.0);
  out_id = 0u;
}
