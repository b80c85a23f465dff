// The Chebyshev fit of the specular lobe against the exact antiderivative of cos^n.
#include "core/chebyshev.h"

#include <cmath>
#include <cstdio>
#include <numbers>

#include <gtest/gtest.h>

#include "core/reference.h"

namespace linea {
namespace {

constexpr double kHalfPi = std::numbers::pi / 2.0;

// Largest error of the fitted G over [0, pi/2] in units of 1/256 of the lobe's full width
// integral 2 G(pi/2), which is the largest value the difference G(x1) - G(x0) can take (the
// image-peak measure of DESIGN.md). `truncated` compares with the function the fit targets
// (cos^n cut off at thetaC); otherwise with the exact integral, tail included.
double fitError256(double n, const ChebSettings& s, bool truncated) {
  const ChebFit fit = fitSpecularLobe(n, s);
  const double full = 2.0 * cosPowerIntegral(n, kHalfPi);
  const double cut = truncated ? double(fit.thetaC) : kHalfPi;
  double worst = 0.0;
  double exact = 0.0;  // G(x), accumulated panel by panel
  const int samples = 400;
  for (int i = 0; i <= samples; ++i) {
    const double x = kHalfPi * i / samples;
    if (i > 0) {
      const double x0 = std::min(kHalfPi * (i - 1) / samples, cut), x1 = std::min(x, cut);
      exact += cosPowerIntegral(n, x0, x1);
    }
    const double approx = shared::chebAntiderivative(fit, float(x));
    worst = std::max(worst, std::abs(approx - exact));
  }
  return worst / full * 256.0;
}

TEST(Chebyshev, CutoffAngle) {
  EXPECT_NEAR(std::pow(std::cos(chebCutoffAngle(64.0, 1.0 / 256)), 64.0), 1.0 / 256, 1e-12);
  EXPECT_DOUBLE_EQ(chebCutoffAngle(0.0, 1.0 / 256), kHalfPi);
  EXPECT_LE(chebCutoffAngle(1.0, 1.0 / 256), kHalfPi);
}

TEST(Chebyshev, AntiderivativeIsOddAndSaturates) {
  const ChebFit fit = fitSpecularLobe(32.0, ChebSettings{});
  EXPECT_FLOAT_EQ(shared::chebAntiderivative(fit, 0.0f), 0.0f);
  EXPECT_FLOAT_EQ(shared::chebAntiderivative(fit, -0.1f), -shared::chebAntiderivative(fit, 0.1f));
  const float top = shared::chebAntiderivative(fit, fit.thetaC);
  EXPECT_FLOAT_EQ(shared::chebAntiderivative(fit, 1.5f), top);
  EXPECT_FLOAT_EQ(shared::chebAntiderivative(fit, 4.0f), top);
  EXPECT_NEAR(top, cosPowerIntegral(32.0, fit.thetaC), 1e-3 * top);
}

TEST(Chebyshev, DefaultFitWithinOne256th) {
  // Paper defaults (degree 6, eps 1/256), every shininess from 1 to 1e4.
  for (double n : {0.0, 0.5, 1.0}) EXPECT_LT(fitError256(n, ChebSettings{}, false), 1.0) << n;
  for (double n = 1.0; n <= 10000.0; n *= 1.25) {
    EXPECT_LT(fitError256(n, ChebSettings{}, false), 1.0) << "n = " << n;
  }
}

TEST(Chebyshev, ErrorTableFallsWithDegree) {
  const double shininess[] = {1, 2, 5, 10, 32, 64, 100, 256, 1000, 3000, 10000};
  std::printf("Chebyshev fit error of the specular antiderivative, units of 1/256 of the lobe\n");
  std::printf("integral (eps = 1/256; fit vs truncated target / vs exact integral)\n");
  std::printf("%7s", "n\\deg");
  for (int deg = 2; deg <= 12; ++deg) std::printf(" %13d", deg);
  std::printf("\n");
  for (double n : shininess) {
    std::printf("%7g", n);
    double previous = 1e30;
    double first = 0.0, last = 0.0;
    for (int deg = 2; deg <= 12; ++deg) {
      ChebSettings s;
      s.degree = deg;
      const double fitErr = fitError256(n, s, true);
      const double totalErr = fitError256(n, s, false);
      std::printf(" %6.3f/%6.3f", fitErr, totalErr);
      // Falls with the degree (interpolation of a smooth function converges); a rounding-level
      // floor of float evaluation is allowed.
      EXPECT_LE(fitErr, previous * 1.05 + 2e-3) << "n = " << n << " degree " << deg;
      previous = fitErr;
      if (deg == 2) first = fitErr;
      last = fitErr;
    }
    EXPECT_LT(last, first / 50.0) << "n = " << n;
    std::printf("\n");
  }
}

TEST(Chebyshev, BalancedEpsKeepsTheTotalErrorFalling) {
  // With eps = (1/256)^(D/6) the error against the exact integral (tail included) falls with
  // every degree; degree 6 is the paper's setting.
  EXPECT_DOUBLE_EQ(chebEpsForDegree(6), 1.0 / 256.0);
  for (double n : {1.0, 64.0, 10000.0}) {
    double previous = 1e30;
    for (int deg = 4; deg <= 12; ++deg) {
      ChebSettings s;
      s.degree = deg;
      s.eps = chebEpsForDegree(deg);
      const double e = fitError256(n, s, false);
      // Strictly falling down to the rounding floor of float evaluation (~1e-3 / 256).
      EXPECT_LT(e, std::max(previous, 1e-3)) << "n = " << n << " degree " << deg;
      previous = e;
    }
    EXPECT_LT(previous, 0.01) << n;
  }
}

// The cylinder model's specular goes through the fit at n + 1 (linear_light.glsl): its error
// against the quadrature of the cylinder integrand (src/core/reference) falls with the degree
// too, knobs as for the isotropic model. A long light at distance 1 from P, the lobe at thetaR
// from the perpendicular (0.5: mostly the G_{n+1} term; 1.3: the closed-form term weighs as
// much), in units of 1/256 of the whole lobe 2 G_n(pi/2) / d.
TEST(Chebyshev, CylinderErrorFallsWithDegree) {
  const glm::vec3 A(-50.0f, 1.0f, 0.0f), B(50.0f, 1.0f, 0.0f), N(0.0f, 1.0f, 0.0f);
  for (double thetaR : {0.5, 1.3}) {
    const glm::vec3 R(float(std::sin(thetaR)), float(std::cos(thetaR)), 0.0f);
    for (double n : {1.0, 64.0, 10000.0}) {
      const reference::Integrals ref =
          reference::linearLight(glm::dvec3(0.0), glm::dvec3(N), glm::dvec3(R), n, glm::dvec3(A),
                                 glm::dvec3(B), {{0.0, 1.0}}, 1e-11, Emission::cylinder);
      const double scale = 2.0 * cosPowerIntegral(n, kHalfPi);
      double previous = 1e30;
      for (int deg = 2; deg <= 12; deg += 2) {
        ChebSettings s;
        s.degree = deg;
        s.eps = chebEpsForDegree(deg);
        const ChebFit fit = fitSpecularLobe(n, Emission::cylinder, s);
        const float got = shared::linearLightUnshadowedModel(glm::vec3(0.0f), N, R, A, B,
                                                             shared::LINEA_EMISSION_CYLINDER, fit)
                              .y;
        const double e = std::abs(got - ref.specular) / scale * 256.0;
        std::printf("cylinder thetaR %.1f n %6g degree %2d: error %.5f/256\n", thetaR, n, deg, e);
        // Falling down to the rounding floor of the whole float evaluation (the lobe's angles,
        // |R_p|^n, 1 - cos; measured 0.006-0.011/256 at n = 10^4, degrees 10-12, where the fit
        // alone errs by ~1e-4/256).
        EXPECT_LT(e, std::max(previous, 0.02)) << "thetaR " << thetaR << " n " << n << " " << deg;
        if (deg == 6) {
          EXPECT_LT(e, 1.0) << "the paper's setting, n " << n;
        }
        previous = e;
      }
      EXPECT_LT(previous, 0.02) << n;
    }
  }
}

TEST(Chebyshev, RejectsBadSettings) {
  ChebSettings s;
  s.degree = 0;
  EXPECT_THROW(fitSpecularLobe(10, s), std::invalid_argument);
  s.degree = shared::LINEA_CHEB_MAX_DEGREE + 1;
  EXPECT_THROW(fitSpecularLobe(10, s), std::invalid_argument);
  s.degree = 6;
  s.eps = 0.0;
  EXPECT_THROW(fitSpecularLobe(10, s), std::invalid_argument);
}

TEST(Chebyshev, DistinctShininess) {
  auto v = distinctShininess({64, 32, 64, 1, 32});
  ASSERT_EQ(v.size(), 3u);
  EXPECT_EQ(v[0], 1);
  EXPECT_EQ(v[2], 64);
}

}  // namespace
}  // namespace linea
