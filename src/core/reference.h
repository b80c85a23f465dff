// Double-precision reference for the lighting model of DESIGN.md section 2. It is deliberately a
// different method from shaders/lib: adaptive Gauss-Kronrod quadrature of the integrands along
// the segment, with no closed form, no Chebyshev fit and no cut-off angle.
#pragma once

#include <utility>
#include <vector>

#include <glm/glm.hpp>

#include "core/emission.h"

namespace linea::reference {

struct Integrals {
  double diffuse = 0.0;   // integral of max(0, N.omega) / r^2 dl over the visible segment
  double specular = 0.0;  // integral of [N.omega > 0] max(0, R.omega)^n / r^2 dl
};

using Interval = std::pair<double, double>;  // a range of t in [0, 1] along A->B

// Integrals of the linear light A->B seen from P (unit normal N, unit reflected view R, Phong
// exponent n), over the given visible parameter intervals (all of the segment by default).
// relTol is the requested relative accuracy of each integral. For the cylinder model both
// integrands are weighted by sin(phi) = |omega x (B - A)| / L, evaluated as such at every node.
Integrals linearLight(const glm::dvec3& P, const glm::dvec3& N, const glm::dvec3& R, double n,
                      const glm::dvec3& A, const glm::dvec3& B,
                      const std::vector<Interval>& visible = {{0.0, 1.0}}, double relTol = 1e-9,
                      Emission emission = Emission::isotropic);

// A point light at X (no quadrature needed): max(0, N.omega) / r^2 and its specular term.
Integrals pointLight(const glm::dvec3& P, const glm::dvec3& N, const glm::dvec3& R, double n,
                     const glm::dvec3& X);

// Adaptive Gauss-Kronrod (7-15) integral of f on [a, b] to the given absolute tolerance, with
// at most maxPieces sub-intervals.
template <typename F>
double adaptiveIntegral(const F& f, double a, double b, double absTol, int maxPieces = 400);

}  // namespace linea::reference

#include "core/reference_impl.h"
