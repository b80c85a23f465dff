// Specular antiderivative G(x) = integral_0^x max(0, cos t)^n dt through a Chebyshev fit
// (Poulin & Amanatides 1990, section 4.1). The fit approximates cos^n on [0, thetaC], where
// cos^n(thetaC) = eps, and is stored as the Chebyshev coefficients of its antiderivative in
// y = 2 x / thetaC - 1 (src/core/chebyshev.cpp computes them; the renderer keeps one fit per
// shininess value present in the scene). G is odd and constant beyond thetaC.

// Clenshaw summation of sum_k c[k] T_k(y), y in [-1, 1].
float chebEvaluate(ChebFit fit, float y) {
  float b1 = 0.0f;
  float b2 = 0.0f;
  for (int k = fit.count - 1; k >= 1; --k) {
    float b0 = fit.c[k] + 2.0f * y * b1 - b2;
    b2 = b1;
    b1 = b0;
  }
  return fit.c[0] + y * b1 - b2;
}

// G(x) for any x in (-3pi/2, 3pi/2): odd, saturating at +-G(thetaC).
float chebAntiderivative(ChebFit fit, float x) {
  float ax = min(abs(x), fit.thetaC);
  float y = 2.0f * ax / fit.thetaC - 1.0f;
  float g = chebEvaluate(fit, y);
  return x < 0.0f ? -g : g;
}
