// Reads one shininess slot of the Chebyshev table (layout: shaders/lib/types.glsl) into a
// ChebFit, in the shader's main code so that the shared functions stay pure.
ChebFit fetchChebFit(sampler1D table, int slot) {
  int base = slot * LINEA_CHEB_TABLE_STRIDE;
  ChebFit fit;
  fit.shininess = texelFetch(table, base, 0).r;
  fit.thetaC = texelFetch(table, base + 1, 0).r;
  fit.count = int(texelFetch(table, base + 2, 0).r);
  for (int k = 0; k < LINEA_CHEB_MAX_COEFFS; ++k) {
    fit.c[k] = k < fit.count ? texelFetch(table, base + 3 + k, 0).r : 0.0f;
  }
  return fit;
}
