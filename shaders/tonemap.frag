#version 450 core
// Tonemap pass: exposure, the ACES filmic curve (Narkowicz 2015 fit), sRGB encoding.
layout(binding = 0) uniform sampler2D beauty;
uniform float exposure;

layout(location = 0) out vec4 outColor;

vec3 acesFilm(vec3 x) {
  return clamp((x * (2.51 * x + 0.03)) / (x * (2.43 * x + 0.59) + 0.14), 0.0, 1.0);
}

vec3 srgbEncode(vec3 c) {
  return mix(c * 12.92, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, step(vec3(0.0031308), c));
}

void main() {
  vec3 c = texelFetch(beauty, ivec2(gl_FragCoord.xy), 0).rgb * exposure;
  c = max(c, vec3(0.0));
  outColor = vec4(srgbEncode(acesFilm(c)), 1.0);
}
