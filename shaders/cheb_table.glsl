// The Chebyshev table (a 1D R32F texture; layout: shaders/lib/types.glsl) and how a shader reads
// it. Include it before lib/chebyshev.glsl: the Chebyshev evaluation then reads each number of
// a fit where it uses it (the macros below), and a fragment holds only the fit's table position
// in registers.
layout(binding = LINEA_TEXTURE_UNIT_CHEB) uniform sampler1D chebTable;

#define LINEA_CHEB_COEFFICIENT(fit, k) texelFetch(chebTable, (fit).tableBase + 3 + (k), 0).r
#define LINEA_CHEB_COUNT(fit) int(texelFetch(chebTable, (fit).tableBase + 2, 0).r)
#define LINEA_CHEB_THETA_C(fit) texelFetch(chebTable, (fit).tableBase + 1, 0).r
#define LINEA_CHEB_SHININESS(fit) texelFetch(chebTable, (fit).tableBase, 0).r

// One shininess slot as a ChebFit, for the shared functions. Its coefficients stay in the
// table (c[] is not filled: reading them here too would let the compiler merge the macros'
// reads into these and keep all of them in registers after all).
ChebFit fetchChebFit(sampler1D table, int slot) {
  ChebFit fit;
  fit.tableBase = slot * LINEA_CHEB_TABLE_STRIDE;
  fit.shininess = texelFetch(table, fit.tableBase, 0).r;
  fit.thetaC = texelFetch(table, fit.tableBase + 1, 0).r;
  fit.count = int(texelFetch(table, fit.tableBase + 2, 0).r);
  return fit;
}
