#version 450 core
// Tonemap pass: exposure, the filmic curve, sRGB encoding (tonemap_curve.glsl).
#include "tonemap_curve.glsl"

layout(binding = 0) uniform sampler2D beauty;
uniform float exposure;

layout(location = 0) out vec4 outColor;

void main() {
  vec3 c = texelFetch(beauty, ivec2(gl_FragCoord.xy), 0).rgb * exposure;
  c = max(c, vec3(0.0));
  outColor = vec4(srgbEncode(acesFilm(c)), 1.0);
}
