// Chebyshev fits of cos^n for the specular integral (Poulin & Amanatides 1990, section 4.1).
// Built on the CPU, in double precision, once per shininess value present in a scene.
#pragma once

#include <vector>

#include "core/emission.h"
#include "core/shared_math.h"

namespace linea {

using shared::ChebFit;

struct ChebSettings {
  int degree = 6;            // degree of the polynomial fitted to cos^n (paper: 6)
  double eps = 1.0 / 256.0;  // cut-off: cos^n(thetaC) = eps (paper: 1/256)
};

// The cut-off that balances a degree: (1/256)^(D/6), the paper's 1/256 at degree 6. A higher
// degree fits a narrower window well, so the truncated tail shrinks with the fit error and the
// total error keeps falling as the degree rises (with a fixed eps it stalls at eps's tail).
double chebEpsForDegree(int degree);

// Cut-off angle thetaC where cos^n = eps, at most pi/2 (n = 0 gives pi/2).
double chebCutoffAngle(double n, double eps);

// Fit of cos^n on [0, thetaC] by interpolation at the Chebyshev nodes, returned as the
// coefficients of its antiderivative (with G(0) = 0), ready for chebAntiderivative().
ChebFit fitSpecularLobe(double shininess, const ChebSettings& settings);

// The fit that linear_light.glsl's integrals take for a light of the emission model: of cos^n
// (isotropic), of cos^(n + 1) (cylinder: its specular integrand is cos^n times cos(theta),
// integrated as cos(thetaR) G_{n+1} plus a closed form).
ChebFit fitSpecularLobe(double shininess, Emission emission, const ChebSettings& settings);

// Exact G(x) = integral_0^x cos^n for 0 <= x <= pi/2, by composite Gauss-Legendre quadrature in
// double; used to measure the fit, not by the renderer.
double cosPowerIntegral(double n, double x);
double cosPowerIntegral(double n, double a, double b);  // over [a, b]

// The fits packed as the GPU's 1D table (layout in shaders/lib/types.glsl): per slot,
// shininess, thetaC, count, then LINEA_CHEB_MAX_COEFFS coefficients.
std::vector<float> packChebTable(const std::vector<ChebFit>& fits);

// The shininess values of a scene, each once, in a stable order (sorted ascending).
std::vector<float> distinctShininess(const std::vector<float>& values);

}  // namespace linea
