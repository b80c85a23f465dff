// Specular antiderivative G(x) = integral_0^x max(0, cos t)^n dt through a Chebyshev fit
// (Poulin & Amanatides 1990, section 4.1). The fit approximates cos^n on [0, thetaC], where
// cos^n(thetaC) = eps, and is stored as the Chebyshev coefficients of its antiderivative in
// y = 2 x / thetaC - 1 (src/core/chebyshev.cpp computes them; the renderer keeps one fit per
// shininess value present in the scene). G is odd and constant beyond thetaC.

// How the fit's numbers are read: from the ChebFit by default. The lighting pass defines these
// as reads of the Chebyshev table (cheb_table.glsl) at fit.tableBase, where they are used: held
// in registers, 20 numbers per fit through every light loop cost a fragment ~20 VGPRs, and
// their dynamic indexing c[k] compiled to chains of selects. The values are the same either way.
#ifndef LINEA_CHEB_COEFFICIENT
#define LINEA_CHEB_COEFFICIENT(fit, k) (fit).c[k]
#define LINEA_CHEB_COUNT(fit) (fit).count
#define LINEA_CHEB_THETA_C(fit) (fit).thetaC
#define LINEA_CHEB_SHININESS(fit) (fit).shininess
#endif

// Clenshaw summation of sum_k c[k] T_k(y), y in [-1, 1].
float chebEvaluate(ChebFit fit, float y) {
  float b1 = 0.0f;
  float b2 = 0.0f;
  for (int k = LINEA_CHEB_COUNT(fit) - 1; k >= 1; --k) {
    float b0 = LINEA_CHEB_COEFFICIENT(fit, k) + 2.0f * y * b1 - b2;
    b2 = b1;
    b1 = b0;
  }
  return LINEA_CHEB_COEFFICIENT(fit, 0) + y * b1 - b2;
}

// G(x) for any x in (-3pi/2, 3pi/2): odd, saturating at +-G(thetaC).
float chebAntiderivative(ChebFit fit, float x) {
  float thetaC = LINEA_CHEB_THETA_C(fit);
  float ax = min(abs(x), thetaC);
  float y = 2.0f * ax / thetaC - 1.0f;
  float g = chebEvaluate(fit, y);
  return x < 0.0f ? -g : g;
}
