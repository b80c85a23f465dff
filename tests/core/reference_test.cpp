// The double-precision reference itself, checked against known integrals and against the
// paper's closed form of the diffuse integral (a third, independent formula).
#include "core/reference.h"

#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

namespace linea::reference {
namespace {

using glm::dvec3;

TEST(Reference, AdaptiveIntegralKnownValues) {
  EXPECT_NEAR(adaptiveIntegral([](double x) { return x * x * x; }, 0.0, 1.0, 1e-14), 0.25, 1e-13);
  const double d = 1e-4;
  EXPECT_NEAR(adaptiveIntegral([&](double x) { return d / (d * d + x * x); }, -1.0, 2.0, 1e-12),
              std::atan(2.0 / d) + std::atan(1.0 / d), 1e-9);
  EXPECT_NEAR(adaptiveIntegral([](double x) { return std::sqrt(x); }, 0.0, 1.0, 1e-12), 2.0 / 3.0,
              1e-10);
}

// Poulin & Amanatides 1990, section 3 (after Gradshteyn & Ryzhik): with l(t) = (A - P) + t v,
//   integral_0^1 (Dt + E) / (a t^2 + b t + c)^(3/2) dt
//     = 2 (D (b t + 2c) - E (2 a t + b)) / ((b^2 - 4ac) sqrt(a t^2 + b t + c)) |_0^1,
// D = N.v, E = N.(A - P), a = v.v, b = 2 (A - P).v, c = |A - P|^2; times |v| for dl = |v| dt.
double paperDiffuse(const dvec3& P, const dvec3& N, const dvec3& A, const dvec3& B) {
  const dvec3 v = B - A, q = A - P;
  const double D = glm::dot(N, v), E = glm::dot(N, q);
  const double a = glm::dot(v, v), b = 2.0 * glm::dot(q, v), c = glm::dot(q, q);
  auto F = [&](double t) {
    return 2.0 * (D * (b * t + 2.0 * c) - E * (2.0 * a * t + b)) /
           ((b * b - 4.0 * a * c) * std::sqrt(a * t * t + b * t + c));
  };
  return std::sqrt(a) * (F(1.0) - F(0.0));
}

TEST(Reference, DiffuseMatchesPaperClosedForm) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  int tested = 0;
  for (int i = 0; i < 2000; ++i) {
    const dvec3 P(U(rng), U(rng), U(rng));
    const dvec3 N = glm::normalize(dvec3(U(rng), U(rng), U(rng)));
    const dvec3 A = P + 3.0 * dvec3(U(rng), U(rng), U(rng));
    const dvec3 B = P + 3.0 * dvec3(U(rng), U(rng), U(rng));
    if (glm::dot(N, A - P) <= 0.05 || glm::dot(N, B - P) <= 0.05) continue;  // wholly above
    const double ref = linearLight(P, N, N, 1.0, A, B).diffuse;
    EXPECT_NEAR(ref, paperDiffuse(P, N, A, B), 1e-8 * ref);
    ++tested;
  }
  EXPECT_GT(tested, 200);
}

// The cylinder model (DESIGN.md section 2) for P facing the middle of a segment of half-length
// h at distance d, N towards the line: integral cos^2(theta) dtheta / d over |theta| < alpha =
// atan(h / d), that is alpha / d + h / (d^2 + h^2) (worked by hand, not the shader's form). On
// the line's extension the weight sin(phi) vanishes: the integrals are 0.
TEST(Reference, CylinderKnownValues) {
  for (double d : {1e-3, 0.1, 1.0, 30.0}) {
    for (double h : {1e-2, 0.5, 4.0}) {
      const Integrals r =
          linearLight(dvec3(0.0), dvec3(0, 1, 0), dvec3(0, 1, 0), 1.0, dvec3(-h, d, 0),
                      dvec3(h, d, 0), {{0.0, 1.0}}, 1e-11, Emission::cylinder);
      const double exact = std::atan(h / d) / d + h / (d * d + h * h);
      EXPECT_NEAR(r.diffuse, exact, 1e-9 * exact) << d << " " << h;
    }
  }
  const Integrals end =
      linearLight(dvec3(-1, 0, 0), glm::normalize(dvec3(1, 1, 0)), dvec3(1, 0, 0), 8.0, dvec3(0.0),
                  dvec3(1, 0, 0), {{0.0, 1.0}}, 1e-9, Emission::cylinder);
  EXPECT_EQ(end.diffuse, 0.0);
  EXPECT_EQ(end.specular, 0.0);
}

TEST(Reference, LimitOfManyPointLights) {
  // DESIGN.md: the linear light is the limit of N point lights of intensity L/N.
  const dvec3 P(0.1, 0.0, 0.2), N = glm::normalize(dvec3(0.2, 1.0, 0.1));
  const dvec3 V = glm::normalize(dvec3(0.3, 1.0, -0.4));
  const dvec3 R = 2.0 * glm::dot(N, V) * N - V;
  const dvec3 A(-1.0, 1.0, 0.3), B(1.5, 1.4, -0.2);
  const Integrals exact = linearLight(P, N, R, 20.0, A, B);
  const int n = 20000;
  Integrals sum;
  const double L = glm::length(B - A);
  for (int i = 0; i < n; ++i) {
    const Integrals p = pointLight(P, N, R, 20.0, A + (i + 0.5) / n * (B - A));
    sum.diffuse += p.diffuse * L / n;
    sum.specular += p.specular * L / n;
  }
  EXPECT_NEAR(sum.diffuse, exact.diffuse, 1e-6 * exact.diffuse);
  EXPECT_NEAR(sum.specular, exact.specular, 1e-5 * exact.specular);
}

// The specular integral against a brute-force sum in the light plane's angle (dl / r^2 =
// dtheta / d, midpoints), where the lobe of a high shininess is narrow: P close beside the
// segment (d down to 1e-4 L) with R pointing at it, n up to 10^4. The lobe then covers a tiny
// part of the segment next to the foot of the perpendicular.
TEST(Reference, NarrowSpecularLobesMatchBruteForce) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  auto unit = [&] {
    const dvec3 v(U(rng) - 0.5, U(rng) - 0.5, U(rng) - 0.5);
    return glm::normalize(v);
  };
  for (int i = 0; i < 150; ++i) {
    const dvec3 u = unit(), w = glm::normalize(glm::cross(u, unit()));
    const dvec3 A = -0.5 * u, B = 0.5 * u;
    const double d = std::pow(10.0, -4.0 + 3.0 * U(rng));
    const double foot = 0.8 * (U(rng) - 0.5);
    const dvec3 P = foot * u + d * w;
    const dvec3 N = glm::normalize(-w + 0.7 * unit());
    const double n = std::pow(10.0, 2.0 + 2.0 * U(rng));
    // R towards a point of the line at angle theta from the perpendicular, slightly out of the
    // light plane: anywhere, or (every other one) within 3 lobe widths beyond 45 or 76 degrees
    // (r = d sqrt(2) and sqrt(17) d, where the 1/r^2 peak has breakpoints).
    double theta = 3.0 * (U(rng) - 0.5);
    if (i % 2 == 1) {
      theta = std::atan(i % 4 == 1 ? 1.0 : 4.0) + 3.0 * U(rng) / std::sqrt(n);
      if (U(rng) < 0.5) theta = -theta;
    }
    const dvec3 X = (foot + d * std::tan(theta)) * u;
    const dvec3 R = glm::normalize(glm::normalize(X - P) + 0.003 * U(rng) * unit());
    // Brute force in theta, measured from the perpendicular towards u.
    const double th0 = std::atan2(-0.5 - foot, d), th1 = std::atan2(0.5 - foot, d);
    const int M = 200000;
    const double h = (th1 - th0) / M;
    double sum = 0.0;
    for (int k = 0; k < M; ++k) {
      const double th = th0 + (k + 0.5) * h;
      const dvec3 omega = std::cos(th) * -w + std::sin(th) * u;
      const double c = glm::dot(R, omega);
      if (glm::dot(N, omega) > 0.0 && c > 0.0) sum += std::pow(c, n);
    }
    const double brute = sum * h / d;
    // Tolerance: 1e-4 of the whole lobe's integral at this distance (the brute force's own
    // error where the horizon cuts the lobe is below that).
    const double lobe = 2.0 * std::sqrt(std::numbers::pi / (2.0 * n)) / d;
    EXPECT_NEAR(linearLight(P, N, R, n, A, B, {{0.0, 1.0}}, 1e-7).specular, brute, 1e-4 * lobe)
        << i << ": d " << d << ", n " << n;
  }
}

// A configuration of the extremes sweep (n = 5623, d = 3e-4 L, the lobe's peak 4.17 d beyond
// the foot, just past the breakpoint at 4 d) checked by the same brute force in Python and here.
TEST(Reference, NarrowLobeAtTheEndOfALongPiece) {
  const dvec3 P(0.183818426, -0.178454566, 0.106455601);
  const dvec3 N(0.292357304, 0.650339797, 0.701131483), V(-0.431358879, 0.821717769, -0.372437143);
  const dvec3 A(-0.331063208, 0.321555788, -0.192351314), B = -A;
  const dvec3 R = 2.0 * glm::dot(N, V) * N - V;
  EXPECT_NEAR(linearLight(P, N, R, 5623.41, A, B, {{0.0, 1.0}}, 1e-7).specular, 0.389027, 1e-4);
}

// Another (n = 1, L = 1e-4, d = 4e-8): the lobe's edge R.omega = 0 lies 12.8 d before the foot,
// at the end of a piece 2600 d long. Brute force in the angle: 8.184477e6; the closed form with
// the exact antiderivative in double: 8.184477e6.
TEST(Reference, LobeEdgeFarFromEveryBreakpoint) {
  const dvec3 P(8.73197665e-06, -6.58050207e-06, -5.00959705e-05);
  const dvec3 N(0.322092216, 0.486986576, 0.811850158), V(0.53871273, -0.766500952, 0.349663959);
  const dvec3 A(-9.22835082e-06, 6.90170199e-06, 5.27622964e-05), B = -A;
  const dvec3 R = 2.0 * glm::dot(N, V) * N - V;
  EXPECT_NEAR(linearLight(P, N, R, 1.0, A, B, {{0.0, 1.0}}, 1e-7).specular, 8.184477e6, 1e2);
}

TEST(Reference, VisibleIntervalsAdd) {
  const dvec3 P(0, 0, 0), N(0, 1, 0), R = glm::normalize(dvec3(0.2, 1, 0));
  const dvec3 A(-1, 1, 0), B(1, 1, 0);
  const Integrals all = linearLight(P, N, R, 8.0, A, B);
  const Integrals a = linearLight(P, N, R, 8.0, A, B, {{0.0, 0.3}});
  const Integrals b = linearLight(P, N, R, 8.0, A, B, {{0.3, 0.7}, {0.7, 1.0}});
  EXPECT_NEAR(a.diffuse + b.diffuse, all.diffuse, 1e-9 * all.diffuse);
  EXPECT_NEAR(a.specular + b.specular, all.specular, 1e-9 * all.specular);
}

}  // namespace
}  // namespace linea::reference
