#version 450 core
// Test harness: evaluates the shared per-fragment functions on the GPU for a list of
// configurations, so that tests compare the GPU against the C++ build of the same text.
#include "lib/prelude.glsl"
#include "lib/types.glsl"
#include "lib/safe_math.glsl"
#include "cheb_table.glsl"
#include "lib/chebyshev.glsl"
#include "lib/linear_light.glsl"

layout(local_size_x = 64) in;

struct EvalInput {
  vec4 P;  // w: index of the fit (for the cylinder model, of the n + 1 fit)
  vec4 N;  // w: emission model (LINEA_EMISSION_*)
  vec4 R;
  vec4 A;
  vec4 B;
};

layout(std430, binding = 0) readonly buffer Inputs { EvalInput inputs[]; };
layout(std430, binding = 1) writeonly buffer Outputs { vec4 outputs[]; };
uniform int count;


void main() {
  int i = int(gl_GlobalInvocationID.x);
  if (i >= count) return;
  EvalInput e = inputs[i];
  ChebFit fit = fetchChebFit(chebTable, int(e.P.w));
  int emission = int(e.N.w);
  vec2 lin = linearLightUnshadowedModel(e.P.xyz, e.N.xyz, e.R.xyz, e.A.xyz, e.B.xyz, emission, fit);
  vec2 pt = pointLightTerms(e.P.xyz, e.N.xyz, e.R.xyz, e.A.xyz, fit.shininess);
  // A cylinder light's points:N stand-in at A, weighted about the tube's axis.
  if (emission == LINEA_EMISSION_CYLINDER)
    pt *= cylinderWeight(e.P.xyz, e.A.xyz, normalize(e.B.xyz - e.A.xyz));
  outputs[i] = vec4(lin, pt);
}
