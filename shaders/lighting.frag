#version 450 core
// Lighting pass: every linear light (analytic, with the visible intervals of its light buffer:
// shaders/lib/light_buffer.glsl) and every point light (with a shadow ray), summed per pixel
// from the G-buffer.
#include "lib/prelude.glsl"
#include "lib/types.glsl"
#include "lib/safe_math.glsl"
#include "cheb_table.glsl"
#include "lib/chebyshev.glsl"
#include "lib/linear_light.glsl"
#include "lib/visibility.glsl"

layout(binding = 0) uniform sampler2D gPosition;
layout(binding = 1) uniform sampler2D gNormal;
layout(binding = 2) uniform sampler2D gDiffuse;
layout(binding = 3) uniform sampler2D gSpecular;
layout(binding = 4) uniform sampler2D gEmission;

layout(std430, binding = LINEA_SSBO_LINEAR_LIGHTS) readonly buffer LinearLights {
  GpuLinearLight linearLights[];
};
layout(std430, binding = LINEA_SSBO_POINT_LIGHTS) readonly buffer PointLights {
  GpuPointLight pointLights[];
};
layout(std430, binding = LINEA_SSBO_OCCLUDERS) readonly buffer Occluders {
  GpuOccluder occluders[];
};
layout(std430, binding = LINEA_SSBO_CELLS) readonly buffer Cells {
  GpuCell cells[];
};
layout(std430, binding = LINEA_SSBO_CELL_ENTRIES) readonly buffer CellEntries {
  GpuCellEntry cellEntries[];
};

#ifndef LINEA_TEXEL_BUFFERS
#define LINEA_TEXEL_BUFFERS 0
#endif
// The buffers as light_buffer.glsl reads them: occluders, cells and entries through buffer
// textures viewing the same storage (the renderer's texelBuffers: one gather per fetch where
// llvmpipe loads a storage buffer lane by lane), else from the storage buffers.
GpuLinearLight linearLightAt(int i) { return linearLights[i]; }
#if LINEA_TEXEL_BUFFERS
layout(binding = LINEA_TEXTURE_UNIT_OCCLUDERS) uniform usamplerBuffer occluderTexels;
layout(binding = LINEA_TEXTURE_UNIT_CELLS) uniform usamplerBuffer cellTexels;
layout(binding = LINEA_TEXTURE_UNIT_ENTRIES) uniform usamplerBuffer entryTexels;
GpuOccluder occluderAt(int i) {
  GpuOccluder o;
  o.p0 = uintBitsToFloat(texelFetch(occluderTexels, 3 * i));
  o.p1 = uintBitsToFloat(texelFetch(occluderTexels, 3 * i + 1));
  o.p2 = uintBitsToFloat(texelFetch(occluderTexels, 3 * i + 2));
  return o;
}
GpuCell cellAt(int i) {
  uvec2 v = texelFetch(cellTexels, i).xy;
  return GpuCell(v.x, v.y);
}
GpuCellEntry cellEntryAt(int i) {
  uvec4 v = texelFetch(entryTexels, i);
  return GpuCellEntry(v.x, uintBitsToFloat(v.y), v.z, v.w);
}
#else
GpuOccluder occluderAt(int i) { return occluders[i]; }
GpuCell cellAt(int i) { return cells[i]; }
GpuCellEntry cellEntryAt(int i) { return cellEntries[i]; }
#endif
// The receiver groups (types.glsl), two RGBA32UI texels each, and each triangle's (R32I).
#if LINEA_RECEIVER_GROUPS
layout(binding = LINEA_TEXTURE_UNIT_RECEIVER_GROUPS) uniform usamplerBuffer receiverGroupTexels;
layout(binding = LINEA_TEXTURE_UNIT_TRIANGLE_GROUPS) uniform isamplerBuffer triangleGroupTexels;
GpuReceiverGroup receiverGroupAt(int i) {
  uvec4 a = texelFetch(receiverGroupTexels, 2 * i);
  uvec4 b = texelFetch(receiverGroupTexels, 2 * i + 1);
  return GpuReceiverGroup(uintBitsToFloat(a), b.x, b.y, uintBitsToFloat(b.z),
                          uintBitsToFloat(b.w));
}
#endif
#include "lib/light_buffer.glsl"

uniform vec3 eyeWorld;
uniform int linearLightCount;
uniform int pointLightCount;
uniform int cylinderFitOffset;  // table slot of the n + 1 fits (0: no cylinder light)
// The screen tiles' occluder lists (src/core/tile_lists.h), where LINEA_LINEAR_WALK says so:
// the cell of tile (tx, ty) and light i at tileCellBase + lights (tilesX ty + tx) + i.
uniform int tileCellBase;
uniform int tileSize;
uniform int tilesX;
// Variants, one program each (src/gpu/renderer.cpp defines them): what stays the same over a
// frame is a constant here, so that the compiler drops the paths the frame never takes rather
// than keep registers for all of them.
#ifndef LINEA_SHADOWS
#define LINEA_SHADOWS 1  // walk the light buffers (0: every light reaches its tangent plane)
#endif
#ifndef LINEA_VISIBLE_FRACTION
#define LINEA_VISIBLE_FRACTION 0  // compute outStats.w (otherwise 1)
#endif
const bool shadows = LINEA_SHADOWS != 0;
const bool visibleFraction = LINEA_VISIBLE_FRACTION != 0;

#ifndef LINEA_AOV_OUTPUTS
#define LINEA_AOV_OUTPUTS 1  // write outDiffuse and outSpecular (--aov, linea view's debug views)
#endif
#ifndef LINEA_STATS_OUTPUT
#define LINEA_STATS_OUTPUT 1  // write outStats (the counts of --json and linea render's notes)
#endif
const bool statsOutput = LINEA_STATS_OUTPUT != 0;

// The outputs a variant does not write are not declared: each counts against the program's
// output resources (GL_MAX_COMBINED_SHADER_OUTPUT_RESOURCES, 8 at the least, with the 5 storage
// buffers), and the renderer leaves their targets unattached (GL_NONE).
#if LINEA_AOV_OUTPUTS
layout(location = 0) out vec4 outDiffuse;
layout(location = 1) out vec4 outSpecular;
#endif
layout(location = 2) out vec4 outBeauty;
#if LINEA_STATS_OUTPUT
layout(location = 3) out vec4 outStats;  // x: occluders tested, y: 1 past a light's walk bound,
                                         // z: 1 if a walk was cut at LINEA_MAX_LIGHT_ENTRIES,
                                         // w: visible fraction of the first light's diffuse
                                         //    (linea view's debug view, with visibleFraction;
                                         //    1 where it is unlit or not asked for)
#endif

void writeOutputs(vec3 diffuse, vec3 specular, vec4 beauty, vec4 stats) {
#if LINEA_AOV_OUTPUTS
  outDiffuse = vec4(diffuse, beauty.w);
  outSpecular = vec4(specular, beauty.w);
#endif
  outBeauty = beauty;
#if LINEA_STATS_OUTPUT
  outStats = stats;
#endif
}

// No NaN or Inf reaches a pixel, nor a denormal: llvmpipe's threads differ in whether they
// flush denormals, so the same pixel came out as 1.3e-39 or 0 from one run to the next.
vec3 finiteOrZero(vec3 v) {
  if (any(isnan(v)) || any(isinf(v))) return vec3(0.0);
  return mix(v, vec3(0.0), lessThan(abs(v), vec3(1.17549435e-38)));
}

void main() {
  ivec2 px = ivec2(gl_FragCoord.xy);
  vec4 position = texelFetch(gPosition, px, 0);
  if (position.w == 0.0) {
    writeOutputs(vec3(0.0), vec3(0.0), vec4(0.0), vec4(0.0));
    return;
  }
  vec4 normalSlot = texelFetch(gNormal, px, 0);
  // A light's tube (slot -1): emission only, nothing to shade.
  if (normalSlot.w < 0.0) {
    writeOutputs(vec3(0.0), vec3(0.0), vec4(texelFetch(gEmission, px, 0).rgb, 1.0),
                 vec4(0.0, 0.0, 0.0, 1.0));
    return;
  }
  vec3 P = position.xyz;
  vec3 N = normalSlot.xyz;
  // The receiver group of the pixel's triangle (gbuffer.frag writes w = 2 + its number, 1 for
  // none): read per pixel here rather than per fragment drawn there.
#if LINEA_RECEIVER_GROUPS
  int triangle = int(position.w) - 2;
  int receiver = triangle >= 0 ? texelFetch(triangleGroupTexels, triangle).x : -1;
#else
  int receiver = -1;
#endif
  // The shininess slot; each light reads its fit where it is used (a fit held through the
  // light loops, and the cylinder model's beside it, cost registers).
  int slot = int(normalSlot.w + 0.5);
  vec3 V = safeNormalize(eyeWorld - P);
  vec3 R = safeNormalize(reflectView(N, V));

  vec3 diffuse = vec3(0.0);
  vec3 specular = vec3(0.0);
  int tested = 0;
  bool overflowed = false;
  bool truncated = false;
  // The first light's diffuse term with and without shadows (for points:N, over the points that
  // stand for it: those walking cell record 0).
  float firstVisible = 0.0;
  float firstUnshadowed = 0.0;
#if (LINEA_LINEAR_WALK & 2) != 0
  ivec2 tile = px / tileSize;
  int tileCells = tileCellBase + linearLightCount * (tilesX * tile.y + tile.x);
#else
  int tileCells = -1;
#endif
  for (int i = 0; i < linearLightCount; ++i) {
    GpuLinearLight light = linearLights[i];
    // Cylinder lights integrate cos^(n + 1) (linear_light.glsl).
    ChebFit lightFit = fetchChebFit(
        chebTable, emissionOf(light) == LINEA_EMISSION_CYLINDER ? slot + cylinderFitOffset : slot);
    vec4 terms = linearLightShadowedIn(P, N, R, light, lightFit, shadows,
                                       tileCells >= 0 ? tileCells + i : -1, receiver);
    if (i == 0) {
      firstVisible = terms.x;
      firstUnshadowed = shadows && visibleFraction
                            ? linearLightShadowed(P, N, R, light, lightFit, false).x
                            : terms.x;
    }
    diffuse += terms.x * light.intensity.rgb;
    specular += terms.y * light.intensity.rgb;
    tested += int(terms.z);
    overflowed = overflowed || mod(terms.w, 2.0) > 0.5;
    truncated = truncated || terms.w > 1.5;
  }
  ChebFit pointFit = fetchChebFit(chebTable, slot);
  for (int i = 0; i < pointLightCount; ++i) {
    GpuPointLight light = pointLights[i];
    vec2 terms = pointLightTerms(P, N, R, light.position.xyz, pointFit.shininess);
    if (light.intensity.w > 0.5) {  // a points:N stand-in of a cylinder light
      GpuLinearLight tube = linearLights[light.shadow.x];
      terms *= cylinderWeight(P, light.position.xyz, tube.u.xyz);
    }
    bool first = visibleFraction && linearLightCount == 0 && light.shadow.x == 0;
    if (first) firstUnshadowed += terms.x;
    // A shadow ray only where the light is above the horizon.
    if (shadows && terms.x > 0.0) {
      vec3 X = light.position.xyz;
      if (!pointLightVisible(shadowOrigin(P, N, X, X), light, tested, truncated))
        terms = vec2(0.0);
    }
    if (first) firstVisible += terms.x;
    diffuse += terms.x * light.intensity.rgb;
    specular += terms.y * light.intensity.rgb;
  }
  // The materials are read only now, so that they hold no registers through the light loops.
  vec3 kd = texelFetch(gDiffuse, px, 0).rgb;
  vec3 ks = texelFetch(gSpecular, px, 0).rgb;
  diffuse = finiteOrZero(kd * diffuse);
  specular = finiteOrZero(ks * specular);
  vec3 emission = texelFetch(gEmission, px, 0).rgb;
  // Without the view the fraction is 1 by definition, not firstVisible / firstUnshadowed
  // computed (which kept both in registers through every light loop).
  float fraction = visibleFraction && firstUnshadowed > 0.0
                       ? clamp(firstVisible / firstUnshadowed, 0.0, 1.0)
                       : 1.0;
  writeOutputs(diffuse, specular, vec4(diffuse + specular + emission, 1.0),
               vec4(float(tested), overflowed ? 1.0 : 0.0, truncated ? 1.0 : 0.0,
                    finiteOrZero(vec3(fraction)).x));
}
