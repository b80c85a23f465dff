#version 450 core
// Display pass of linea view: the renderer's targets on the window, as the picture (view 0) or
// as one of the debug views (src/gpu/display.h lists them in this order).
#include "tonemap_curve.glsl"

layout(binding = 0) uniform sampler2D ldr;
layout(binding = 1) uniform sampler2D gPosition;
layout(binding = 2) uniform sampler2D gNormal;
layout(binding = 3) uniform sampler2D gKd;
layout(binding = 4) uniform sampler2D lDiffuse;
layout(binding = 5) uniform sampler2D lSpecular;
layout(binding = 6) uniform sampler2D lStats;
layout(binding = 7) uniform sampler2D lBeauty;
layout(binding = 8) uniform sampler2D otherBeauty;  // the difference view's second method

uniform int view;
uniform float exposure;
uniform vec3 boundsLo;
uniform vec3 boundsInvExtent;
uniform float heatMax;         // occluders tested that map to the top of the heat scale
uniform float differenceGain;  // the difference view's scale on exposed radiance
uniform vec2 sourceScale;      // renderer pixels per window pixel (--render-scale)

layout(location = 0) out vec4 outColor;

// A perceptually ordered heat scale: black, blue, magenta, orange, yellow, white.
vec3 heat(float t) {
  t = clamp(t, 0.0, 1.0);
  vec3 c0 = vec3(0.0, 0.0, 0.0), c1 = vec3(0.1, 0.1, 0.7), c2 = vec3(0.8, 0.1, 0.6);
  vec3 c3 = vec3(1.0, 0.5, 0.0), c4 = vec3(1.0, 1.0, 0.2), c5 = vec3(1.0, 1.0, 1.0);
  float s = t * 5.0;
  if (s < 1.0) return mix(c0, c1, s);
  if (s < 2.0) return mix(c1, c2, s - 1.0);
  if (s < 3.0) return mix(c2, c3, s - 2.0);
  if (s < 4.0) return mix(c3, c4, s - 3.0);
  return mix(c4, c5, s - 4.0);
}

vec3 exposed(vec3 radiance) { return srgbEncode(acesFilm(max(radiance * exposure, vec3(0.0)))); }

void main() {
  // Nearest-pixel upscaling of the renderer's smaller images.
  ivec2 px = min(ivec2(floor(gl_FragCoord.xy * sourceScale)), textureSize(ldr, 0) - 1);
  bool covered = texelFetch(gPosition, px, 0).w != 0.0;
  vec3 c = vec3(0.0);
  if (view == 0) {
    c = texelFetch(ldr, px, 0).rgb;
  } else if (!covered) {
    c = vec3(0.0);
  } else if (view == 1) {
    c = clamp((texelFetch(gPosition, px, 0).xyz - boundsLo) * boundsInvExtent, 0.0, 1.0);
  } else if (view == 2) {
    c = texelFetch(gNormal, px, 0).xyz * 0.5 + 0.5;
  } else if (view == 3) {
    c = srgbEncode(clamp(texelFetch(gKd, px, 0).rgb, 0.0, 1.0));
  } else if (view == 4) {
    c = vec3(srgbEncode(vec3(texelFetch(lStats, px, 0).w)));
  } else if (view == 5) {
    c = exposed(texelFetch(lDiffuse, px, 0).rgb);
  } else if (view == 6) {
    c = exposed(texelFetch(lSpecular, px, 0).rgb);
  } else if (view == 7) {
    c = heat(texelFetch(lStats, px, 0).x / max(heatMax, 1.0));
  } else if (view == 8) {
    vec3 d = abs(texelFetch(lBeauty, px, 0).rgb - texelFetch(otherBeauty, px, 0).rgb);
    c = heat(max(d.r, max(d.g, d.b)) * exposure * differenceGain);
  }
  outColor = vec4(c, 1.0);
}
