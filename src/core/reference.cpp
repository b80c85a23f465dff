#include "core/reference.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace linea::reference {

using glm::dvec3;

namespace {

// Parameters where the integrands change fast or have kinks: the tangent-plane crossing, the
// foot of the perpendicular from P (peak of 1/r^2, with its width d on either side), the
// direction closest to R (peak of the specular lobe) and the lobe's widths around it. Without
// the widths a narrow lobe (n = 10^4 is 0.01 rad wide) next to the foot covers ~1e-4 L of the
// line, and half of it sits at the end of a piece whose Gauss-Kronrod nodes all miss it: the
// error estimate is zero there and the adaptive scheme never looks (it lost half the lobe).
std::vector<double> breakpoints(const dvec3& P, const dvec3& N, const dvec3& R, double n,
                                const dvec3& A, const dvec3& B) {
  const dvec3 ab = B - A;
  const double L = glm::length(ab);
  const dvec3 u = ab / L;
  std::vector<double> t = {0.0, 1.0};
  const double h0 = glm::dot(N, A - P), h1 = glm::dot(N, B - P);
  if ((h0 < 0.0) != (h1 < 0.0)) t.push_back(h0 / (h0 - h1));
  const double foot = glm::dot(P - A, u);  // arc length of the foot point from A
  const dvec3 w = (A + foot * u) - P;      // from P to the line
  const double d = glm::length(w);
  // The 1/r^2 peak's widths, graded by 4 out to the segment's length: a feature at a scale of
  // d (the lobe's edge where R.omega = 0, say) never sits at the end of a piece thousands of
  // times longer, where every Gauss-Kronrod node would miss it.
  t.push_back(foot / L);
  for (double k = 1.0; k * d < 2.0 * L && k < 1e30; k *= 4.0) {
    t.push_back((foot + k * d) / L);
    t.push_back((foot - k * d) / L);
  }
  if (d > 0.0) {
    const double rw = glm::dot(R, w / d), ru = glm::dot(R, u);
    if (rw > 0.0) t.push_back((foot + d * ru / rw) / L);
    // The lobe cos^n ~ exp(-n theta^2 / 2) has width 1/sqrt(n) in the light plane's angle
    // theta (dl / r^2 = dtheta / d); cut at 1, 4, 16 and 64 widths on either side of its peak.
    const double thetaR = std::atan2(ru, rw), width = 1.0 / std::sqrt(n + 1.0);
    // And the lobe's edges (R.omega = 0), a kink for small n.
    for (double k : {-64.0, -16.0, -4.0, -1.0, 1.0, 4.0, 16.0, 64.0}) {
      const double theta = thetaR + k * width;
      if (std::abs(theta) < 0.5 * std::numbers::pi) t.push_back((foot + d * std::tan(theta)) / L);
    }
    for (double edge : {thetaR - 0.5 * std::numbers::pi, thetaR + 0.5 * std::numbers::pi})
      if (std::abs(edge) < 0.5 * std::numbers::pi) t.push_back((foot + d * std::tan(edge)) / L);
  }
  for (double& x : t) x = std::clamp(x, 0.0, 1.0);
  std::sort(t.begin(), t.end());
  t.erase(std::unique(t.begin(), t.end()), t.end());
  return t;
}

template <typename F>
double integrateOver(const F& f, const std::vector<double>& cuts, const std::vector<Interval>& vis,
                     double relTol) {
  // First pass for the scale of the result, then the adaptive pass to relTol of it.
  auto pass = [&](double absTolPerPiece) {
    double total = 0.0;
    for (const Interval& iv : vis) {
      double lo = std::clamp(iv.first, 0.0, 1.0), hi = std::clamp(iv.second, 0.0, 1.0);
      if (!(hi > lo)) continue;
      double a = lo;
      for (double c : cuts) {
        if (c <= a) continue;
        double b = std::min(c, hi);
        total += adaptiveIntegral(f, a, b, absTolPerPiece);
        a = b;
        if (a >= hi) break;
      }
      if (a < hi) total += adaptiveIntegral(f, a, hi, absTolPerPiece);
    }
    return total;
  };
  const double rough = pass(1e300);
  if (rough == 0.0) return pass(1e-300);
  return pass(std::abs(rough) * relTol / 16.0);
}

}  // namespace

Integrals linearLight(const dvec3& P, const dvec3& N, const dvec3& R, double n, const dvec3& A,
                      const dvec3& B, const std::vector<Interval>& visible, double relTol,
                      Emission emission) {
  Integrals out;
  const dvec3 ab = B - A;
  const double L = glm::length(ab);
  if (!(L > 0.0)) return out;
  const auto cuts = breakpoints(P, N, R, n, A, B);
  const dvec3 axis = ab / L;
  const bool cylinder = emission == Emission::cylinder;
  // The emitted intensity towards P per unit of I: 1, or sin(phi) = |l x axis| / r (l from P to
  // the element, so -l is the emitted direction; the sine is the same).
  auto weight = [&](const dvec3& l, double r) {
    return cylinder ? glm::length(glm::cross(l, axis)) / r : 1.0;
  };
  auto diffuse = [&](double t) {
    const dvec3 l = A + t * ab - P;
    const double r2 = glm::dot(l, l);
    const double r = std::sqrt(r2);
    const double c = glm::dot(N, l) / r;
    return c > 0.0 ? L * c * weight(l, r) / r2 : 0.0;
  };
  auto specular = [&](double t) {
    const dvec3 l = A + t * ab - P;
    const double r2 = glm::dot(l, l);
    const double r = std::sqrt(r2);
    if (!(glm::dot(N, l) > 0.0)) return 0.0;
    const double c = glm::dot(R, l) / r;
    return c > 0.0 ? L * std::pow(c, n) * weight(l, r) / r2 : 0.0;
  };
  out.diffuse = integrateOver(diffuse, cuts, visible, relTol);
  out.specular = integrateOver(specular, cuts, visible, relTol);
  return out;
}

Integrals pointLight(const dvec3& P, const dvec3& N, const dvec3& R, double n, const dvec3& X) {
  Integrals out;
  const dvec3 l = X - P;
  const double r2 = glm::dot(l, l);
  if (!(r2 > 0.0)) return out;
  const dvec3 w = l / std::sqrt(r2);
  const double c = glm::dot(N, w);
  if (!(c > 0.0)) return out;
  out.diffuse = c / r2;
  const double s = glm::dot(R, w);
  out.specular = s > 0.0 ? std::pow(s, n) / r2 : 0.0;
  return out;
}

}  // namespace linea::reference
