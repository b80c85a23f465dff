// The per-fragment functions of shaders/lib (compiled as C++) against the double-precision
// adaptive quadrature of src/core/reference: random configurations and the numerical traps of
// DESIGN.md section 2.
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "core/chebyshev.h"
#include "core/reference.h"
#include "core/shared_math.h"
#include "random_directions.h"

namespace linea {
namespace {

using glm::dvec3;
using glm::vec2;
using glm::vec3;

struct Config {
  dvec3 P, N, V, A, B;
  double n;
};

// The shared function under test for either emission model; fit as linearLightFrameOf takes it
// (fitSpecularLobe(n, emission, ...)).
vec2 unshadowed(const vec3& P, const vec3& N, const vec3& R, const vec3& A, const vec3& B,
                Emission emission, const ChebFit& fit) {
  return shared::linearLightUnshadowedModel(P, N, R, A, B, int(emission), fit);
}

struct Errors {
  double diffuse = 0.0;   // |gpu - ref| / diffuse peak of the configuration
  double specular = 0.0;  // |gpu - ref| / specular peak of the configuration
};

// The scale the errors are measured against, standing in for DESIGN.md's "image peak" for a
// single configuration: diffuse by the largest value any normal could see at distance d from
// the line (2/d, the whole angular range), specular by the whole lobe |R_p|^n 2 G(pi/2) / d
// (floored at 1e-3 of the R_p = 1 value, so that an invisible highlight is not a scale). The
// cylinder model's values are the isotropic ones weighted by sin(phi) <= 1: the same scale.
Errors compare(const Config& c, const ChebFit& fit, vec3* outGpu = nullptr,
               Emission emission = Emission::isotropic) {
  const dvec3 R = 2.0 * glm::dot(c.N, c.V) * c.N - c.V;
  const vec3 gpu =
      vec3(unshadowed(vec3(c.P), vec3(c.N), vec3(R), vec3(c.A), vec3(c.B), emission, fit), 0.0f);
  if (outGpu) *outGpu = gpu;
  const reference::Integrals ref =
      reference::linearLight(c.P, c.N, R, c.n, c.A, c.B, {{0.0, 1.0}}, 1e-9, emission);
  const dvec3 u = glm::normalize(c.B - c.A);
  const dvec3 w = (c.A + glm::dot(c.P - c.A, u) * u) - c.P;
  const double d = glm::length(w);
  const double ru = glm::dot(R, u), rw = glm::dot(R, w / d);
  const double rp = std::min(1.0, std::sqrt(ru * ru + rw * rw));
  const double diffusePeak = 2.0 / d;
  const double lobe = 2.0 * cosPowerIntegral(c.n, std::numbers::pi / 2) / d;
  const double specPeak = std::max(std::pow(rp, c.n), 1e-3) * lobe;
  Errors e;
  e.diffuse = std::abs(gpu.x - ref.diffuse) / diffusePeak;
  e.specular = specPeak > 0.0 ? std::abs(gpu.y - ref.specular) / specPeak : std::abs(gpu.y);
  EXPECT_TRUE(std::isfinite(gpu.x) && std::isfinite(gpu.y));
  EXPECT_GE(gpu.x, 0.0f);
  EXPECT_GE(gpu.y, 0.0f);
  return e;
}

using test::randomUnit;

const char* modelName(const ::testing::TestParamInfo<Emission>& info) {
  return emissionName(info.param);
}

// Every test below runs for both emission models.
class LinearLight : public ::testing::TestWithParam<Emission> {};

TEST_P(LinearLight, RandomConfigurationsAgainstQuadrature) {
  const Emission emission = GetParam();
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  const double shininess[] = {1, 4, 16, 64, 256, 1024, 10000};
  std::vector<ChebFit> fits;
  for (double n : shininess) fits.push_back(fitSpecularLobe(n, emission, ChebSettings{}));
  double worstD = 0.0, worstS = 0.0, sumD = 0.0, sumS = 0.0;
  const int count = 10000;
  for (int i = 0; i < count; ++i) {
    Config c;
    const int k = i % 7;
    c.n = shininess[k];
    const double L = std::pow(10.0, -1.0 + 2.0 * U(rng));  // 0.1 .. 10
    const dvec3 mid = randomUnit(rng) * std::pow(10.0, -1.0 + 2.0 * U(rng));
    const dvec3 u = randomUnit(rng);
    c.A = mid - 0.5 * L * u;
    c.B = mid + 0.5 * L * u;
    c.P = dvec3(0.0);
    c.N = randomUnit(rng);
    // Bias the view so that a good share of the configurations see a highlight.
    const dvec3 toLight = glm::normalize(mid - c.P);
    dvec3 Rwanted = glm::normalize(toLight + 0.3 * U(rng) * randomUnit(rng));
    c.V = U(rng) < 0.5 ? glm::normalize(2.0 * glm::dot(c.N, Rwanted) * c.N - Rwanted)
                       : randomUnit(rng);
    const Errors e = compare(c, fits[k], nullptr, emission);
    worstD = std::max(worstD, e.diffuse);
    worstS = std::max(worstS, e.specular);
    sumD += e.diffuse;
    sumS += e.specular;
    ASSERT_LT(e.diffuse, 1.0 / 256) << "configuration " << i;
    ASSERT_LT(e.specular, 1.0 / 256) << "configuration " << i << " n " << c.n;
  }
  std::printf(
      "10^4 random configurations (%s), errors in 1/256 of the configuration's peak:\n"
      "  diffuse max %.4f mean %.6f; specular max %.4f mean %.6f\n",
      emissionName(emission), worstD * 256, sumD / count * 256, worstS * 256, sumS / count * 256);
}

// The closed-form diffuse is exact: it must agree to float precision, not just to 1/256.
TEST_P(LinearLight, DiffuseIsExactToFloatPrecision) {
  const Emission emission = GetParam();
  std::mt19937 rng(5);
  const ChebFit fit = fitSpecularLobe(8, emission, ChebSettings{});
  for (int i = 0; i < 2000; ++i) {
    Config c{
        dvec3(0.0), randomUnit(rng), randomUnit(rng), randomUnit(rng) * 2.0, randomUnit(rng) * 2.0,
        8.0};
    vec3 gpu;
    compare(c, fit, &gpu, emission);
    const dvec3 R = 2.0 * glm::dot(c.N, c.V) * c.N - c.V;
    const double ref =
        reference::linearLight(c.P, c.N, R, c.n, c.A, c.B, {{0.0, 1.0}}, 1e-9, emission).diffuse;
    EXPECT_NEAR(gpu.x, ref, 2e-4 * ref + 1e-6) << i;
  }
}

INSTANTIATE_TEST_SUITE_P(Models, LinearLight,
                         ::testing::Values(Emission::isotropic, Emission::cylinder), modelName);

// The traps of DESIGN.md section 2, for both emission models.
class Traps : public ::testing::TestWithParam<Emission> {
 protected:
  Emission emission = GetParam();
  ChebFit fitOf(double n) const { return fitSpecularLobe(n, emission, ChebSettings{}); }
  ChebFit fit64 = fitOf(64);
  vec2 eval(const vec3& P, const vec3& N, const vec3& R, const vec3& A, const vec3& B,
            const ChebFit& fit) const {
    return unshadowed(P, N, R, A, B, emission, fit);
  }
  void check(const Config& c, const ChebFit& fit, const char* what) {
    const Errors e = compare(c, fit, nullptr, emission);
    EXPECT_LT(e.diffuse, 1.0 / 256) << what;
    EXPECT_LT(e.specular, 1.0 / 256) << what;
  }
};
INSTANTIATE_TEST_SUITE_P(Models, Traps, ::testing::Values(Emission::isotropic, Emission::cylinder),
                         modelName);

TEST_P(Traps, PointNearTheLineOutsideTheSegment) {
  // d from 1e-7 L up: beyond the end of the tube, looking along it.
  for (double d = 1e-7; d < 1.0; d *= 10.0) {
    Config c{dvec3(-0.5, d, 0.0),
             glm::normalize(dvec3(1.0, 0.2, 0.0)),
             glm::normalize(dvec3(-1.0, 0.3, 0.1)),
             dvec3(0.0),
             dvec3(1.0, 0.0, 0.0),
             64.0};
    check(c, fit64, "near the line, outside");
  }
}

TEST_P(Traps, PointNearTheSegmentInterior) {
  // Beside the tube, closer and closer (down to the clearance of 1e-4 L).
  for (double d = 1e-4; d < 1.0; d *= 3.0) {
    Config c{dvec3(0.3, -d, 0.0), dvec3(0.0, 1.0, 0.0), glm::normalize(dvec3(0.1, 1.0, 0.2)),
             dvec3(0.0),          dvec3(1.0, 0.0, 0.0), 64.0};
    check(c, fit64, "beside the segment");
  }
}

TEST_P(Traps, PointOnTheSegmentIsFiniteAndDocumented) {
  // The integrals diverge like 1/d on the segment; linea evaluates at the clearance distance.
  const dvec3 A(0.0), B(2.0, 0.0, 0.0);
  const float L = 2.0f;
  const vec3 N(0.0f, 1.0f, 0.0f), R = glm::normalize(vec3(0.1f, 1.0f, 0.0f));
  const vec2 on = eval(vec3(0.7f, 0.0f, 0.0f), N, R, vec3(A), vec3(B), fit64);
  const float clearance = shared::LINEA_LINE_CLEARANCE * L;
  const vec2 atClearance = eval(vec3(0.7f, -clearance, 0.0f) * 0.0f + vec3(0.7f, clearance, 0.0f),
                                N, R, vec3(A), vec3(B), fit64);
  EXPECT_TRUE(std::isfinite(on.x) && std::isfinite(on.y));
  EXPECT_NEAR(on.x, atClearance.x, 1e-3f * atClearance.x);
  EXPECT_NEAR(on.y, atClearance.y, 1e-3f * atClearance.y + 1e-3f);
  // An end point: finite too.
  const vec2 end = eval(vec3(0.0f), N, R, vec3(A), vec3(B), fit64);
  EXPECT_TRUE(std::isfinite(end.x) && std::isfinite(end.y));
}

TEST_P(Traps, FarAwayAndExtremeLengths) {
  for (double scale : {1e3, 1e5, 1e7}) {
    Config c{dvec3(0.2, -scale, 0.1),
             dvec3(0.0, 1.0, 0.0),
             glm::normalize(dvec3(0.0, 1.0, 0.01)),
             dvec3(0.0),
             dvec3(1.0, 0.0, 0.0),
             64.0};
    check(c, fit64, "far");
  }
  for (double L : {1e-6, 1e-3, 1e2, 1e4}) {
    Config c{
        dvec3(0.2, -1.0, 0.1),     dvec3(0.0, 1.0, 0.0),     glm::normalize(dvec3(0.05, 1.0, 0.01)),
        dvec3(-0.5 * L, 0.0, 0.0), dvec3(0.5 * L, 0.0, 0.0), 64.0};
    check(c, fit64, "length");
  }
}

TEST_P(Traps, NearTheLineFarFromTheOrigin) {
  // A point 0.5 mm from the tube's line at coordinates of 3e4, where a float's step is 2-4 mm
  // (a review's case: the tangent plane's cut fell on the point itself, and the diffuse term
  // came out 0 / 0), then the same tube and normal farther from the line: finite and not
  // negative at every distance; within 1/256 from about 30 float steps of the coordinates on
  // (nearer, the float pipeline's rounding of the frame reaches several percent: README,
  // Conventions and limits).
  const dvec3 P(-6159.99414, 5656.02393, 28809.6953), N(0.388370782, -0.87262094, 0.296143115);
  const dvec3 A(-6159.99121, 5656.06055, 28809.6816), B(-6160.0791, 5654.87988, 28810.1074);
  const dvec3 V = glm::normalize(dvec3(0.3, 0.2, 1.0));
  const dvec3 u = glm::normalize(B - A);
  const dvec3 w = glm::normalize((A + glm::dot(P - A, u) * u) - P);
  for (double d : {0.0, 1e-3, 1e-2, 0.1, 0.3}) {
    // Moved away from the line along the perpendicular (rounded to float, as a G-buffer holds P).
    const Config c{dvec3(vec3(P - d * w)), N, V, A, B, 64.0};
    const vec2 got =
        eval(vec3(c.P), vec3(N), vec3(2.0 * glm::dot(N, V) * N - V), vec3(A), vec3(B), fit64);
    EXPECT_TRUE(std::isfinite(got.x) && std::isfinite(got.y)) << d;
    EXPECT_GE(got.x, 0.0f) << d;
    EXPECT_GE(got.y, 0.0f) << d;
    if (d >= 0.1) check(c, fit64, "near the line, far from the origin");
  }
}

TEST_P(Traps, ShininessRange) {
  for (double n : {1.0, 2.0, 10.0, 100.0, 1000.0, 10000.0}) {
    const ChebFit fit = fitOf(n);
    for (double x : {-0.3, 0.0, 0.05, 0.4}) {
      Config c{dvec3(x, -1.0, 0.0),   dvec3(0.0, 1.0, 0.0), glm::normalize(dvec3(0.0, 1.0, 0.0)),
               dvec3(-0.5, 0.0, 0.0), dvec3(0.5, 0.0, 0.0), n};
      check(c, fit, "shininess");
    }
  }
}

TEST_P(Traps, LightCrossingTheTangentPlane) {
  for (double tilt : {-0.9, -0.3, 0.0, 0.3, 0.9}) {
    Config c{dvec3(0.0),
             glm::normalize(dvec3(tilt, 1.0, 0.0)),
             glm::normalize(dvec3(0.4, 1.0, 0.1)),
             dvec3(-2.0, 0.5, 0.1),
             dvec3(2.0, -0.5, 0.1),
             64.0};
    check(c, fit64, "crossing");
  }
}

TEST_P(Traps, GrazingDirections) {
  // N nearly in the light plane's perpendicular, R and V grazing the surface.
  for (double g : {1e-6, 1e-4, 1e-2}) {
    Config n{dvec3(0.0),
             glm::normalize(dvec3(0.0, g, 1.0)),
             glm::normalize(dvec3(0.3, 1.0, 0.2)),
             dvec3(-1.0, 1.0, 0.0),
             dvec3(1.0, 1.0, 0.0),
             64.0};
    check(n, fit64, "grazing N");
    Config v{dvec3(0.0),
             dvec3(0.0, 1.0, 0.0),
             glm::normalize(dvec3(1.0, g, 0.0)),
             dvec3(-1.0, 1.0, 0.0),
             dvec3(1.0, 1.0, 0.0),
             64.0};
    check(v, fit64, "grazing V");
  }
}

TEST_P(Traps, NormalPerpendicularToTheLightPlane) {
  // Light plane through P and the line y = 1, z = 0 is z = 0; N along z: |N_p| = 0.
  const vec2 r = eval(vec3(0.0f), vec3(0.0f, 0.0f, 1.0f), vec3(0.0f, 0.0f, 1.0f),
                      vec3(-1.0f, 1.0f, 0.0f), vec3(1.0f, 1.0f, 0.0f), fit64);
  EXPECT_EQ(r.x, 0.0f);
  EXPECT_EQ(r.y, 0.0f);
}

TEST_P(Traps, DegenerateLights) {
  const vec2 zero = eval(vec3(0.0f), vec3(0.0f, 1.0f, 0.0f), vec3(0.0f, 1.0f, 0.0f),
                         vec3(0.0f, 1.0f, 0.0f), vec3(0.0f, 1.0f, 0.0f), fit64);
  EXPECT_EQ(zero.x, 0.0f);
  EXPECT_EQ(zero.y, 0.0f);
  const vec2 below = eval(vec3(0.0f), vec3(0.0f, 1.0f, 0.0f), vec3(0.0f, 1.0f, 0.0f),
                          vec3(-1, -1, 0), vec3(1, -1, 0), fit64);
  EXPECT_EQ(below.x, 0.0f);
  EXPECT_EQ(below.y, 0.0f);
}

TEST_P(Traps, ContinuousAcrossTheSimpsonSwitch) {
  // Move away from the light so that its angular width crosses the Simpson threshold.
  float previous = -1.0f;
  for (double dist = 5.0; dist < 50.0; dist *= 1.01) {
    const vec2 r =
        eval(vec3(0.0f, -float(dist), 0.0f), vec3(0.0f, 1.0f, 0.0f), vec3(0.0f, 1.0f, 0.0f),
             vec3(-0.5f, 0.0f, 0.0f), vec3(0.5f, 0.0f, 0.0f), fit64);
    const float scaled = r.y * float(dist);  // ~ constant * 1/dist
    if (previous > 0.0f) {
      EXPECT_NEAR(scaled, previous, 0.03f * previous);
    }
    previous = scaled;
  }
}

// The cylinder model on the line's extension: sin(phi) = 0 there, so both integrals vanish, and
// beside it they grow like d (the diffuse's leading terms, ~1/d each, cancel in the plain closed
// form: here they must not), agreeing with the quadrature all the way down.
TEST(Cylinder, OnAndNearTheLinesExtension) {
  const ChebFit fit = fitSpecularLobe(64, Emission::cylinder, ChebSettings{});
  const vec3 A(0.0f), B(1.0f, 0.0f, 0.0f);
  const vec3 N = glm::normalize(vec3(1.0f, 0.3f, 0.1f));
  const vec3 R = glm::normalize(vec3(1.0f, 0.02f, 0.0f));  // looking along the tube
  const vec2 on = unshadowed(vec3(-0.5f, 0.0f, 0.0f), N, R, A, B, Emission::cylinder, fit);
  // 0 to float precision: d is floored at 1e-30 there, and the values scale with d.
  EXPECT_LT(on.x, 1e-20f);
  EXPECT_LT(on.y, 1e-20f);
  EXPECT_GE(on.x, 0.0f);
  EXPECT_GE(on.y, 0.0f);
  const vec2 iso = unshadowed(vec3(-0.5f, 0.0f, 0.0f), N, R, A, B, Emission::isotropic,
                              fitSpecularLobe(64, ChebSettings{}));
  EXPECT_GT(iso.x, 0.1f);  // the isotropic tube is bright seen end-on
  for (double d = 1e-7; d < 1e-2; d *= 10.0) {
    const dvec3 P(-0.5, d, 0.0);
    const vec2 g = unshadowed(vec3(P), N, R, A, B, Emission::cylinder, fit);
    const reference::Integrals r = reference::linearLight(
        P, dvec3(N), dvec3(R), 64.0, dvec3(A), dvec3(B), {{0.0, 1.0}}, 1e-10, Emission::cylinder);
    // Relative to the value itself (not just to the peak): the cancellation would show here.
    EXPECT_NEAR(g.x, r.diffuse, 1e-3 * r.diffuse) << "d " << d;
    EXPECT_NEAR(g.y, r.specular, 1e-2 * r.specular + 1e-12) << "d " << d;
    EXPECT_GT(g.x, 0.0f);
  }
}

// Broadside and short, the tube is the isotropic light (sin(phi) ~ 1 over it); in general it is
// never brighter (sin(phi) <= 1).
TEST(Cylinder, BroadsideEqualsIsotropicAndNeverExceedsIt) {
  const ChebFit iso = fitSpecularLobe(16, ChebSettings{});
  const ChebFit cyl = fitSpecularLobe(16, Emission::cylinder, ChebSettings{});
  const vec3 N(0.0f, 1.0f, 0.0f), R = glm::normalize(vec3(0.0f, 1.0f, 0.01f));
  const vec3 A(-5e-3f, 1.0f, 0.0f), B(5e-3f, 1.0f, 0.0f);
  const vec2 a = unshadowed(vec3(0.0f), N, R, A, B, Emission::isotropic, iso);
  const vec2 b = unshadowed(vec3(0.0f), N, R, A, B, Emission::cylinder, cyl);
  EXPECT_NEAR(b.x, a.x, 1e-4f * a.x);
  EXPECT_NEAR(b.y, a.y, 1e-3f * a.y);
  std::mt19937 rng(8);
  for (int i = 0; i < 2000; ++i) {
    const vec3 P = vec3(randomUnit(rng)) * 0.5f, Nr = vec3(randomUnit(rng));
    const vec3 Rr = vec3(randomUnit(rng)), Ar = vec3(randomUnit(rng)), Br = vec3(randomUnit(rng));
    const vec2 x = unshadowed(P, Nr, Rr, Ar, Br, Emission::isotropic, iso);
    const vec2 y = unshadowed(P, Nr, Rr, Ar, Br, Emission::cylinder, cyl);
    EXPECT_LE(y.x, x.x * 1.0001f + 1e-6f) << i;
    EXPECT_LE(y.y, x.y * 1.01f + 1e-3f * (x.y + 1.0f)) << i;
  }
}

// points:N for a cylinder light: N point lights at the pieces' midpoints, each weighted by
// sin(phi) about the tube's axis (cylinderWeight, as the lighting pass does it), converge to
// the analytic integral (midpoint rule: the error falls like 1/N^2).
TEST(Cylinder, PointLightsConvergeToTheIntegral) {
  std::mt19937 rng(17);
  double previous = 1e30;
  for (int count : {4, 16, 64, 256}) {
    double worst = 0.0;
    std::mt19937 draw(rng);
    for (int i = 0; i < 200; ++i) {
      const dvec3 N = randomUnit(draw), A = randomUnit(draw) * 1.5, B = randomUnit(draw) * 1.5;
      const dvec3 R = randomUnit(draw), P(0.0);
      const double L = glm::length(B - A);
      const double d = glm::length(glm::cross(P - A, B - A)) / L;
      if (d < 0.3) continue;  // the midpoint rule needs pieces shorter than the distance
      const vec3 axis = vec3(glm::normalize(B - A));
      glm::dvec2 sum(0.0);
      for (int k = 0; k < count; ++k) {
        const vec3 X = vec3(glm::mix(A, B, (k + 0.5) / count));
        const vec2 t = shared::pointLightTerms(vec3(P), vec3(N), vec3(R), X, 4.0f) *
                       shared::cylinderWeight(vec3(P), X, axis);
        sum += glm::dvec2(t) * (L / count);
      }
      const reference::Integrals r =
          reference::linearLight(P, N, R, 4.0, A, B, {{0.0, 1.0}}, 1e-9, Emission::cylinder);
      worst = std::max(worst, std::abs(sum.x - r.diffuse) * d / 2.0);  // in units of 2/d
    }
    std::printf("points:%d against the cylinder integral: worst %.5f of 2/d\n", count, worst);
    EXPECT_LT(worst, previous);
    previous = worst;
  }
  EXPECT_LT(previous, 1.0 / 256);
}

TEST(PointLight, CylinderWeightIsSinPhi) {
  std::mt19937 rng(3);
  for (int i = 0; i < 1000; ++i) {
    const dvec3 P = randomUnit(rng), X = randomUnit(rng) * 3.0, axis = randomUnit(rng);
    const double phi = std::acos(std::clamp(glm::dot(glm::normalize(X - P), axis), -1.0, 1.0));
    EXPECT_NEAR(shared::cylinderWeight(vec3(P), vec3(X), vec3(axis)), std::sin(phi), 1e-5) << i;
  }
}

TEST(PointLight, AgainstReference) {
  std::mt19937 rng(11);
  for (int i = 0; i < 1000; ++i) {
    const dvec3 N = randomUnit(rng), V = randomUnit(rng), X = randomUnit(rng) * 2.0;
    const dvec3 R = 2.0 * glm::dot(N, V) * N - V;
    const vec2 g = shared::pointLightTerms(vec3(0.0f), vec3(N), vec3(R), vec3(X), 16.0f);
    const reference::Integrals r = reference::pointLight(dvec3(0.0), N, R, 16.0, X);
    EXPECT_NEAR(g.x, r.diffuse, 1e-5 * (1.0 + r.diffuse));
    EXPECT_NEAR(g.y, r.specular, 1e-4 * (1.0 + r.specular));
  }
}

}  // namespace
}  // namespace linea
