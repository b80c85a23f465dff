#version 450 core
// G-buffer pass: world position, shading normal, the Phong material and emission per pixel.
in vec3 vWorld;
in vec3 vNormal;
in vec2 vUv;

uniform vec3 kd;
uniform vec3 ks;
uniform vec3 emission;
uniform float shininessSlot;
uniform int hasBaseColorTexture;
uniform int doubleSided;
layout(binding = 0) uniform sampler2D baseColor;
// The draw's first triangle in the scene's numbering (src/scene/occluders.h, ReceiverGroups),
// -1 where the lighting pass needs none.
uniform int firstTriangle;

layout(location = 0) out vec4 gPosition;  // xyz world position, w = 2 + the triangle's number
                                          // (exact below 2^24), 1 for none, 0 where nothing
                                          // is drawn
layout(location = 1) out vec4 gNormal;    // xyz unit world normal, w = shininess slot
                                          // (-1: emission only, a light's tube)
layout(location = 2) out vec4 gDiffuse;   // rgb kd
layout(location = 3) out vec4 gSpecular;  // rgb ks
layout(location = 4) out vec4 gEmission;  // rgb emitted radiance

// The largest finite half float: the emission target is RGBA16F, where more would be Inf (and
// the tonemap's curve would turn Inf into NaN).
const float LINEA_HALF_MAX = 65504.0;

void main() {
  // The face normal, for interpolated normals that cancel. Derivatives are taken here, where
  // every fragment of the quad runs (inside a branch that not all of them take, they would be
  // undefined).
  vec3 faceNormal = cross(dFdx(vWorld), dFdy(vWorld));
  vec3 n = vNormal;
  float len2 = dot(n, n);
  n = len2 > 1e-20 ? n * inversesqrt(len2) : normalize(faceNormal);
  if (doubleSided != 0 && !gl_FrontFacing) n = -n;
  vec3 albedo = kd;
  if (hasBaseColorTexture != 0) albedo *= texture(baseColor, vUv).rgb;
  gPosition = vec4(vWorld, firstTriangle >= 0 ? float(2 + firstTriangle + gl_PrimitiveID) : 1.0);
  gNormal = vec4(n, shininessSlot);
  gDiffuse = vec4(albedo, 1.0);
  gSpecular = vec4(ks, 1.0);
  gEmission = vec4(clamp(emission, 0.0, LINEA_HALF_MAX), 1.0);
}
