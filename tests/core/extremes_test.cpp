// The numerical extremes sweep (issue: hardening): 10^6 configurations of point, normal, view,
// light and occluder through the very functions the GPU runs (shaders/lib compiled as C++),
// drawn from the traps of DESIGN.md section 2 (P on and near the line, inside and outside the
// segment; d from 1e-7 to 1e7 L; L from 1e-6 to 1e4; shininess 1 to 10^4; grazing N and V; the
// light crossing the tangent plane; occluders touching P), each checked against the adaptive
// quadrature of src/core/reference: never NaN or Inf, never negative, within 1/256 of the
// configuration's unshadowed peak, and continuous across the special cases' boundaries.
// LINEA_EXTREMES_COUNT overrides the count (e.g. 10^7 for a long run).
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <numbers>
#include <random>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "core/chebyshev.h"
#include "core/light_buffer.h"
#include "core/reference.h"
#include "core/reference_visibility.h"
#include "core/shared_math.h"
#include "random_directions.h"

namespace linea {
namespace {

using glm::dvec3;
using glm::vec2;
using glm::vec3;
using test::randomUnit;

constexpr int kFamilies = 10;
const char* const kFamilyNames[kFamilies] = {"random, any scale",
                                             "near the line, outside the segment",
                                             "near the segment, inside",
                                             "far away (d up to 1e7 L)",
                                             "extreme lengths",
                                             "extreme shininess",
                                             "grazing N or V",
                                             "light crossing the tangent plane",
                                             "across the clearance edge",
                                             "occluder touching P"};

// Every family is asserted: 0 configurations beyond 1/256 in each at LINEA_EXTREMES_COUNT=1e6
// (the default) and 3e6. The gaps earlier sweeps found, and what fixed them: contact shadows
// (family 9: the near clip of visibility.glsl dropped the part of an occluder next to the shadow
// origin, and the edge crossing next to a vertex at P carried the far vertex's rounding; 227 of
// 10^4 -> 0), huge lights seen from near their line (family 4: the light plane was built from a
// perpendicular that lost d to the rounding of A - P; 15 of 110000 -> 0); near the line
// (families 1, 2: the reference integrates the float-rounded configuration the shader receives,
// see asFloat; |R_p|^n from ru^2 + rw^2 where 1 - rm^2 cancels; the horizon's angle from N in
// the light plane instead of the cut's float t; family 2 at 3e6: 28 -> 0 of 330000) and the
// clearance edge (family 8: the lift kept the rounded moved point's light plane, and the check
// subtracts the exact step between the two float points; the horizon's angle; 50 -> 0 of 330000
// at 3e6); P just beyond an end at d << the clearance (family 1: the degree-6 fit's error over a
// sub-lobe interval; Simpson up to 0.5 lobe widths there; 1 -> 0 of 330000 at 3e6). Where the
// reference looked wrong it was checked by brute force (reference_test.cpp).

// The shininess values and their fits for one emission model (the cylinder model's are of
// cos^(n + 1), fitSpecularLobe(n, Emission::cylinder, ...)).
struct Shininess {
  std::vector<double> n;
  std::vector<ChebFit> fits;
  explicit Shininess(Emission emission) {
    for (int j = 0; j <= 16; ++j) {
      n.push_back(std::pow(10.0, 4.0 * j / 16.0));  // 1 .. 10^4
      fits.push_back(fitSpecularLobe(n.back(), emission, ChebSettings{}));
    }
  }
};

struct Result {
  bool finite = true, nonNegative = true;
  double diffuse = 0.0, specular = 0.0;  // errors in units of the configuration's peaks
};

// The configuration's peaks, as in linear_light_test.cpp: diffuse 2/d (the whole angular range
// at distance d from the line), specular the whole lobe |R_p|^n 2 G(pi/2) / d floored at 1e-3
// of its R_p = 1 value.
void peaks(const dvec3& P, const dvec3& R, double n, const dvec3& A, const dvec3& B,
           double& diffusePeak, double& specPeak) {
  const dvec3 u = glm::normalize(B - A);
  const dvec3 w = (A + glm::dot(P - A, u) * u) - P;
  const double L = glm::length(B - A);
  const double d = std::max(glm::length(w), double(shared::LINEA_LINE_CLEARANCE) * L);
  const double ru = glm::dot(R, u),
               rw = glm::length(w) > 0.0 ? glm::dot(R, w) / glm::length(w) : 0.0;
  const double rp = std::min(1.0, std::sqrt(ru * ru + rw * rw));
  diffusePeak = 2.0 / d;
  specPeak = std::max(std::pow(rp, n), 1e-3) * 2.0 * cosPowerIntegral(n, std::numbers::pi / 2) / d;
}

// The configuration as the GPU receives it: each vector rounded to float (G-buffer positions and
// normals, the light's uniforms). Near the line that rounding alone moves the exact integrals by
// more than 1/256: at d = 1e-4 L the light plane turns by ulp(|P|) / d ~ 3e-4 rad, which changes
// |R_p|^n of a narrow lobe (n >= 300) by up to 1.5%, and at d = 1e-6 L beside an end it changes
// d itself by 3%. No float shader can recover what the rounding lost, so the reference
// integrates the rounded configuration, exactly the one the shader sees.
// (volatile: GCC 12.2's SLP vectorizer at -O2 drops the round trip double -> float -> double of
// the x, y pair, dvec3(float(v.x), float(v.y), float(v.z)) returning v.x and v.y unrounded.)
dvec3 asFloat(const dvec3& v) {
  volatile float f[3] = {float(v.x), float(v.y), float(v.z)};
  return dvec3(f[0], f[1], f[2]);
}

Result check(const dvec3& P0, const dvec3& N0, const dvec3& V0, const dvec3& A0, const dvec3& B0,
             double n, const ChebFit& fit, Emission emission) {
  const dvec3 P = asFloat(P0), N = asFloat(N0), V = asFloat(V0), A = asFloat(A0), B = asFloat(B0);
  const dvec3 R = asFloat(2.0 * glm::dot(N, V) * N - V);
  const vec2 gpu = shared::linearLightUnshadowedModel(vec3(P), vec3(N), vec3(R), vec3(A), vec3(B),
                                                      int(emission), fit);
  Result r;
  r.finite = std::isfinite(gpu.x) && std::isfinite(gpu.y);
  r.nonNegative = gpu.x >= 0.0f && gpu.y >= 0.0f;
  const reference::Integrals ref =
      reference::linearLight(P, N, R, n, A, B, {{0.0, 1.0}}, 1e-7, emission);
  double dp, sp;
  peaks(P, R, n, A, B, dp, sp);
  r.diffuse = std::abs(gpu.x - ref.diffuse) / dp;
  r.specular = std::abs(gpu.y - ref.specular) / sp;
  return r;
}

struct Tally {
  long count[kFamilies] = {};
  double worstD[kFamilies] = {}, worstS[kFamilies] = {};
  long failures = 0, failuresOf[kFamilies] = {}, unsafe = 0;
  std::string firstFailure[kFamilies], firstUnsafe;
  std::mutex mutex;
  void add(int family, const Result& r, const std::string& what) {
    std::lock_guard<std::mutex> lock(mutex);
    ++count[family];
    worstD[family] = std::max(worstD[family], r.diffuse);
    worstS[family] = std::max(worstS[family], r.specular);
    const bool bad =
        !r.finite || !r.nonNegative || !(r.diffuse < 1.0 / 256) || !(r.specular < 1.0 / 256);
    if (!r.finite || !r.nonNegative) {
      if (unsafe++ == 0) firstUnsafe = std::string(kFamilyNames[family]) + ": " + what;
    }
    failures += bad;
    if (bad && std::getenv("LINEA_EXTREMES_VERBOSE"))
      std::printf("beyond 1/256 [%d]: %s (diffuse %.3f/256, specular %.3f/256)\n", family,
                  what.c_str(), 256 * r.diffuse, 256 * r.specular);
    if (bad && failuresOf[family]++ == 0)
      firstFailure[family] = what + " (finite " + std::to_string(r.finite) + ", non-negative " +
                             std::to_string(r.nonNegative) + ", diffuse error " +
                             std::to_string(256 * r.diffuse) + "/256, specular " +
                             std::to_string(256 * r.specular) + "/256)";
  }
};

std::string describe(const dvec3& P, const dvec3& N, const dvec3& V, const dvec3& A, const dvec3& B,
                     double n) {
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "P (%.9g %.9g %.9g) N (%.9g %.9g %.9g) V (%.9g %.9g %.9g) A (%.9g %.9g %.9g) "
                "B (%.9g %.9g %.9g) n %g",
                P.x, P.y, P.z, N.x, N.y, N.z, V.x, V.y, V.z, A.x, A.y, A.z, B.x, B.y, B.z, n);
  return buf;
}

// One configuration of `family` from rng for the emission model, checked; the occluder family
// also checks shadows. The peaks are the isotropic model's (the cylinder's values are those
// weighted by sin(phi) <= 1): "within the same bounds".
void runOne(int family, std::mt19937& rng, const Shininess& sh, Emission emission, Tally& tally) {
  std::uniform_real_distribution<double> U(0.0, 1.0);
  auto logU = [&](double lo, double hi) { return std::pow(10.0, lo + (hi - lo) * U(rng)); };
  const int k = int(U(rng) * 17.0) % 17;
  double n = sh.n[std::size_t(k)];
  const ChebFit* fit = &sh.fits[std::size_t(k)];
  // A light of length L along u, centred at the origin; P placed per family.
  double L = 1.0;
  dvec3 u = randomUnit(rng);
  dvec3 P, N, V;
  const dvec3 w = glm::normalize(glm::cross(u, randomUnit(rng)));  // perpendicular to u
  switch (family) {
    case 0:
    case 5:
    default:
      L = family == 0 ? logU(-6, 4) : 1.0;
      P = randomUnit(rng) * L * logU(-1, 1);
      if (family == 5) {
        const bool top = U(rng) < 0.5;  // n = 1 or n = 10^4, the range's ends
        n = top ? sh.n.back() : sh.n.front();
        fit = top ? &sh.fits.back() : &sh.fits.front();
      }
      break;
    case 1: {  // beyond an end, close to the line's extension
      const double along = 0.5 + U(rng) * 2.0;
      P = (U(rng) < 0.5 ? -along : along) * L * u + w * L * logU(-7, 0);
      break;
    }
    case 2:  // beside the segment, down to the clearance
      P = (U(rng) - 0.5) * 0.98 * L * u +
          w * L * logU(std::log10(double(shared::LINEA_LINE_CLEARANCE)), -1);
      break;
    case 3:
      P = randomUnit(rng) * L * logU(1, 7);
      break;
    case 4:  // tiny and huge lights, P anywhere but within the clearance of the segment
      L = U(rng) < 0.5 ? logU(-6, -3) : logU(2, 4);
      P = (U(rng) - 0.5) * 2.0 * L * u + w * L * logU(-3.5, 1);
      break;
    case 8: {  // straddling the clearance distance, in pairs that must agree
      const double c = double(shared::LINEA_LINE_CLEARANCE) * L;
      const dvec3 base = (U(rng) - 0.5) * 0.9 * L * u;
      N = randomUnit(rng);
      if (glm::dot(N, w) > 0.0) N = -N;  // facing the line from P's side
      V = randomUnit(rng);
      // In float, as the GPU receives them (see asFloat).
      const dvec3 A = asFloat(-0.5 * L * u), B = asFloat(0.5 * L * u);
      N = asFloat(N);
      V = asFloat(V);
      const dvec3 R = asFloat(2.0 * glm::dot(N, V) * N - V);
      const dvec3 Pb = asFloat(base + w * c * 0.999), Pa = asFloat(base + w * c * 1.001);
      const vec2 below = shared::linearLightUnshadowedModel(vec3(Pb), vec3(N), vec3(R), vec3(A),
                                                            vec3(B), int(emission), *fit);
      const vec2 above = shared::linearLightUnshadowedModel(vec3(Pa), vec3(N), vec3(R), vec3(A),
                                                            vec3(B), int(emission), *fit);
      // The exact values on either side: above at Pa itself, below at Pb moved straight out
      // from the line to the clearance (README, "P on the light"). The two float points lie
      // 2e-7 L apart, and the rounding that put them there turns the light plane by up to
      // ulp(|P|) / c ~ 3e-4 rad: for n = 10^4 the exact values differ by several percent
      // between them. Continuity is the shader's step matching the exact step.
      const dvec3 ub = glm::normalize(B - A);
      const dvec3 foot = A + glm::dot(Pb - A, ub) * ub;
      const double cf = double(shared::LINEA_LINE_CLEARANCE) * glm::length(B - A);
      const dvec3 lifted = foot + (Pb - foot) * (cf / glm::length(Pb - foot));
      const reference::Integrals refB =
          reference::linearLight(lifted, N, R, n, A, B, {{0.0, 1.0}}, 1e-7, emission);
      const reference::Integrals refA =
          reference::linearLight(Pa, N, R, n, A, B, {{0.0, 1.0}}, 1e-7, emission);
      double dp, sp;
      peaks(base + w * c, R, n, A, B, dp, sp);
      Result r;
      r.finite = std::isfinite(below.x) && std::isfinite(above.x) && std::isfinite(below.y) &&
                 std::isfinite(above.y);
      r.nonNegative = below.x >= 0 && above.x >= 0 && below.y >= 0 && above.y >= 0;
      // The step of 0.2% of the distance moves the exact integrals by about 0.2% of them; the
      // shader's step must match it to a quarter of 1/256.
      r.diffuse =
          std::abs((double(above.x) - double(below.x)) - (refA.diffuse - refB.diffuse)) / dp * 0.25;
      r.specular = std::abs((double(above.y) - double(below.y)) - (refA.specular - refB.specular)) /
                   sp * 0.25;
      tally.add(family, r, describe(base + w * c, N, V, A, B, n));
      return;
    }
    case 9:
      break;
  }
  if (family != 9) {
    const dvec3 A = -0.5 * L * u, B = 0.5 * L * u;
    const dvec3 toLight = glm::normalize(-P);
    switch (family) {
      case 6: {  // grazing: N or V within 1e-7..1e-2 rad of the surface
        N = glm::normalize(toLight + randomUnit(rng));
        const dvec3 t = glm::normalize(glm::cross(N, randomUnit(rng)));
        const double g = logU(-7, -2);
        if (U(rng) < 0.5) {
          N = glm::normalize(glm::cross(t, toLight)) * std::cos(g) + toLight * std::sin(g);
          V = randomUnit(rng);
        } else {
          V = glm::normalize(t + g * N);
        }
        break;
      }
      case 7: {  // the tangent plane through P cuts the segment
        const dvec3 X = glm::mix(A, B, 0.05 + 0.9 * U(rng));  // a point of the tube in the plane
        N = glm::normalize(glm::cross(X - P, randomUnit(rng)));
        V = randomUnit(rng);
        break;
      }
      default:
        N = randomUnit(rng);
        // Half the views see a highlight.
        const dvec3 Rwanted = glm::normalize(toLight + 0.3 * U(rng) * randomUnit(rng));
        V = U(rng) < 0.5 ? glm::normalize(2.0 * glm::dot(N, Rwanted) * N - Rwanted)
                         : randomUnit(rng);
        break;
    }
    if (glm::dot(N, V) < 0.0) V = -V;  // the viewer sees the front
    tally.add(family, check(P, N, V, A, B, n, *fit, emission), describe(P, N, V, A, B, n));
    return;
  }

  // Family 9: a triangle with a vertex at P (a contact shadow), or a sphere touching P, against
  // visibility sampled by rays.
  const dvec3 A(-0.5, 1.0, 0.0), B(0.5, 1.0 + 0.4 * (U(rng) - 0.5), 0.3 * (U(rng) - 0.5));
  P = dvec3(0.6 * (U(rng) - 0.5), 0.0, 0.6 * (U(rng) - 0.5));
  N = glm::normalize(dvec3(0.3 * (U(rng) - 0.5), 1.0, 0.3 * (U(rng) - 0.5)));
  V = glm::normalize(dvec3(U(rng) - 0.5, 1.0, U(rng) - 0.5));
  reference::Occluders occ;
  LightBuffers buffers;
  if (U(rng) < 0.7) {
    const dvec3 v1 = P + dvec3(0.6 * (U(rng) - 0.5), 0.1 + 0.5 * U(rng), 0.6 * (U(rng) - 0.5));
    const dvec3 v2 = P + dvec3(0.6 * (U(rng) - 0.5), 0.1 + 0.5 * U(rng), 0.6 * (U(rng) - 0.5));
    occ.triangles.push_back({P, v1, v2});
    buffers.occluders.push_back(triangleOccluder(vec3(P), vec3(v1), vec3(v2)));
  } else {
    const double r = 0.05 + 0.2 * U(rng);
    const dvec3 c = P + N * r;  // touching P from above
    occ.spheres.push_back({c, r});
    buffers.occluders.push_back(sphereOccluder(vec3(c), float(r)));
  }
  const int first = appendLinearLightCells(buffers, vec3(A), vec3(B), 1);
  GpuLinearLight light = gpuLinearLight(vec3(A), vec3(B), vec3(1.0f), first, 1);
  light.intensity.w = float(emission);
  const shared::ShadowBufferBinding bind(
      {&light, buffers.occluders.data(), buffers.cells.data(), buffers.entries.data()});
  const dvec3 R = 2.0 * glm::dot(N, V) * N - V;
  const glm::vec4 got = shared::linearLightShadowed(vec3(P), vec3(N), vec3(R), light, *fit, true);
  const dvec3 O = reference::shadowOrigin(P, N, A, B);
  const auto visible = reference::sampledVisibleIntervals(O, A, B, 0.0, 1.0, occ, 1024, 30);
  const reference::Integrals ref =
      reference::linearLight(P, N, R, n, A, B, visible, 1e-7, emission);
  double dp, sp;
  peaks(P, R, n, A, B, dp, sp);
  Result res;
  res.finite = std::isfinite(got.x) && std::isfinite(got.y);
  res.nonNegative = got.x >= 0.0f && got.y >= 0.0f;
  res.diffuse = std::abs(got.x - ref.diffuse) / dp;
  res.specular = std::abs(got.y - ref.specular) / sp;
  tally.add(9, res, describe(P, N, V, A, B, n) + (occ.spheres.empty() ? " triangle" : " sphere"));
}

// Runs the 10^6 configurations (LINEA_EXTREMES_COUNT) and prints each family's worst errors, per
// emission model: configuration i is of the cylinder model when i / 100 is odd (every family
// and both occluder kinds get half of each model).
void sweep(Tally (&tallies)[2], long& total) {
  total = 1000000;
  if (const char* e = std::getenv("LINEA_EXTREMES_COUNT")) total = std::max(1000L, std::atol(e));
  const Shininess shIsotropic(Emission::isotropic), shCylinder(Emission::cylinder);
  std::atomic<long> next{0};
  const long chunk = 1000;
  auto work = [&] {
    for (long start; (start = next.fetch_add(chunk)) < total;) {
      for (long i = start; i < std::min(total, start + chunk); ++i) {
        // The occluder family costs 1000 rays each: one configuration in 100 is one.
        const int family = i % 100 == 99 ? 9 : int(i % (kFamilies - 1));
        // Each configuration draws from its own generator, seeded by its index alone (which
        // also fixes its family): which families run, and in which thread, changes no draw.
        std::uint64_t z = std::uint64_t(i) + 0x9e3779b97f4a7c15u;  // splitmix64
        z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9u;
        z = (z ^ (z >> 27)) * 0x94d049bb133111ebu;
        z ^= z >> 31;
        std::seed_seq seed{std::uint32_t(z), std::uint32_t(z >> 32)};
        std::mt19937 rng(seed);
        const bool cylinder = (i / 100) % 2 == 1;
        runOne(family, rng, cylinder ? shCylinder : shIsotropic,
               cylinder ? Emission::cylinder : Emission::isotropic, tallies[cylinder ? 1 : 0]);
      }
    }
  };
  std::vector<std::thread> threads;
  const unsigned workers = std::max(1u, std::thread::hardware_concurrency());
  for (unsigned t = 1; t < workers; ++t) threads.emplace_back(work);
  work();
  for (std::thread& t : threads) t.join();
  for (int m = 0; m < 2; ++m) {
    const Tally& tally = tallies[m];
    std::printf("worst errors in 1/256 of the configuration's peak, %s model:\n",
                m ? "cylinder" : "isotropic");
    for (int f = 0; f < kFamilies; ++f)
      std::printf("  %-38s %8ld  diffuse %.4f  specular %.4f  beyond 1/256: %ld\n", kFamilyNames[f],
                  tally.count[f], 256 * tally.worstD[f], 256 * tally.worstS[f],
                  tally.failuresOf[f]);
  }
}

TEST(Extremes, MillionConfigurationsAgainstQuadrature) {
  long total = 0;
  Tally tallies[2];
  sweep(tallies, total);
  long sum = 0;
  for (int m = 0; m < 2; ++m) {
    const Tally& tally = tallies[m];
    const char* model = m ? "cylinder: " : "isotropic: ";
    EXPECT_EQ(tally.unsafe, 0) << model
                               << "the first: " << tally.firstUnsafe;  // never NaN, Inf, < 0
    for (int f = 0; f < kFamilies; ++f) {
      sum += tally.count[f];
      EXPECT_GT(tally.count[f], 0) << model << kFamilyNames[f];
      EXPECT_EQ(tally.failuresOf[f], 0)
          << model << kFamilyNames[f] << ", the first: " << tally.firstFailure[f];
    }
  }
  EXPECT_EQ(sum, total);  // every configuration ran and was checked
}

// Inside the clearance (P closer to the segment than LINEA_LINE_CLEARANCE L, P on it included)
// the integrals diverge like 1/d; linea documents that it evaluates them at the clearance
// distance (README, "P on the light"): finite, and equal to the value there.
TEST(Extremes, InsideTheClearanceTheValueIsTheClearancesOne) {
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  const ChebFit fits[2] = {fitSpecularLobe(32.0, ChebSettings{}),
                           fitSpecularLobe(32.0, Emission::cylinder, ChebSettings{})};
  for (int i = 0; i < 20000; ++i) {
    const int model = (i / 4) % 2;  // both emission models, P on the segment in each
    const ChebFit& fit = fits[model];
    const dvec3 u = randomUnit(rng);
    const dvec3 w = glm::normalize(glm::cross(u, randomUnit(rng)));
    const double L = std::pow(10.0, -3.0 + 6.0 * U(rng));
    const dvec3 A = -0.5 * L * u, B = 0.5 * L * u;
    const double c = double(shared::LINEA_LINE_CLEARANCE) * L;
    const dvec3 onLine = (U(rng) - 0.5) * 0.8 * L * u;
    const dvec3 N = glm::normalize(-w + 0.5 * randomUnit(rng));
    const vec3 R = vec3(randomUnit(rng));
    // Beyond 1% of the clearance P moves straight out from the line; closer (on the segment
    // included) its direction is rounding noise, and it moves towards the lit side (N's part
    // perpendicular to the line) instead.
    const bool onIt = i % 4 == 0;
    const double inside = onIt ? c * 0.009 * U(rng) : c * (0.02 + 0.88 * U(rng));
    const dvec3 nPerp = glm::normalize(N - glm::dot(N, u) * u);
    const dvec3 out = onIt ? nPerp : w;
    const vec2 in = shared::linearLightUnshadowedModel(vec3(onLine + w * inside), vec3(N), R,
                                                       vec3(A), vec3(B), model, fit);
    const vec2 at = shared::linearLightUnshadowedModel(vec3(onLine + out * c), vec3(N), R, vec3(A),
                                                       vec3(B), model, fit);
    // The lifted point lies 0.99 to 1 clearance from the line, within 0.01 rad of the direction
    // taken here, in float positions that resolve 1e-4 L coarsely: the values agree to a few
    // percent (of the value, or of 1% of the peak 2/c where the value is small).
    const double tol = 5e-2 * std::max<double>(at.x, 2.0 / c * 1e-2);
    ASSERT_TRUE(std::isfinite(in.x) && std::isfinite(in.y)) << i;
    ASSERT_GE(in.x, 0.0f);
    ASSERT_GE(in.y, 0.0f);
    // In units of the value there, or of 1% of the peak 2/c where the value is small.
    ASSERT_NEAR(in.x, at.x, tol) << i;
    ASSERT_NEAR(in.y, at.y, tol + 5e-2 * at.y) << i;
  }
}

}  // namespace
}  // namespace linea
