// The analytic visibility of shaders/lib/visibility.glsl (compiled as C++) against visibility
// sampled by shadow rays in double precision (src/core/reference_visibility), and the visible
// set's defined behaviour.
#include <algorithm>
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "core/chebyshev.h"
#include "core/light_buffer.h"
#include "core/reference.h"
#include "core/reference_visibility.h"
#include "core/shared_math.h"
#include "random_directions.h"
#include "unbounded_visible.h"

namespace linea {
namespace {

using glm::dvec3;
using glm::vec2;
using glm::vec3;

using test::randomUnit;

TEST(VisibleSet, SubtractionSplitsTrimsAndEmpties) {
  shared::VisibleSet vs = shared::visibleSetOf(0.1f, 0.9f);
  shared::subtractHidden(vs, 0.3f, 0.4f);  // split
  ASSERT_EQ(vs.count, 2);
  EXPECT_FLOAT_EQ(vs.hi[0], 0.3f);
  EXPECT_FLOAT_EQ(vs.lo[1], 0.4f);
  shared::subtractHidden(vs, 0.0f, 0.2f);  // trim the first from the left
  EXPECT_FLOAT_EQ(vs.lo[0], 0.2f);
  shared::subtractHidden(vs, 0.25f, 0.25f);  // empty interval: no change
  EXPECT_EQ(vs.count, 2);
  shared::subtractHidden(vs, 0.35f, 0.95f);  // removes the second, trims the first
  ASSERT_EQ(vs.count, 1);
  EXPECT_FLOAT_EQ(vs.lo[0], 0.2f);
  EXPECT_FLOAT_EQ(vs.hi[0], 0.3f);
  shared::subtractHidden(vs, 0.2f, 0.3f);
  EXPECT_EQ(vs.count, 0);
  EXPECT_FALSE(vs.overflowed);
  EXPECT_EQ(shared::visibleSetOf(0.5f, 0.5f).count, 0);
}

TEST(VisibleSet, AFullSetEndsAtItsLastPieceAndStaysExactBeforeIt) {
  const int M = shared::LINEA_MAX_VISIBLE;
  shared::VisibleSet vs = shared::visibleSetOf(0.0f, 1.0f);
  // M - 2 thin cuts at k / M leave M - 1 intervals, as many as the set holds between cuts.
  for (int k = 1; k <= M - 2; ++k) {
    const float c = float(k) / float(M);
    shared::subtractHidden(vs, c - 0.001f, c + 0.001f);
  }
  ASSERT_EQ(vs.count, M - 1);
  EXPECT_FALSE(vs.overflowed);
  EXPECT_EQ(shared::windowEnd(vs, 1.0f), 1.0f);
  const float lastLo = float(M - 2) / float(M) + 0.001f;
  EXPECT_FLOAT_EQ(vs.lo[M - 2], lastLo);
  // A split of the last interval gives up its right part: the set ends at 0.91.
  shared::subtractHidden(vs, 0.9f, 0.91f);
  EXPECT_TRUE(vs.overflowed);
  ASSERT_EQ(vs.count, M - 1);
  EXPECT_FLOAT_EQ(vs.lo[M - 2], lastLo);
  EXPECT_FLOAT_EQ(vs.hi[M - 2], 0.9f);
  EXPECT_FLOAT_EQ(shared::windowEnd(vs, 1.0f), 0.91f);
  // A split of the first gives up the last interval: the set ends where that began.
  shared::subtractHidden(vs, 0.01f, 0.02f);
  ASSERT_EQ(vs.count, M - 1);
  EXPECT_FLOAT_EQ(vs.hi[0], 0.01f);
  EXPECT_FLOAT_EQ(vs.lo[1], 0.02f);
  EXPECT_FLOAT_EQ(shared::windowEnd(vs, 1.0f), lastLo);
  EXPECT_FLOAT_EQ(vs.hi[M - 2], lastLo - 0.002f);
  // A cut beyond the end changes nothing.
  shared::subtractHidden(vs, 0.95f, 0.97f);
  EXPECT_FLOAT_EQ(shared::windowEnd(vs, 1.0f), lastLo);
  ASSERT_EQ(vs.count, M - 1);
  EXPECT_FLOAT_EQ(vs.hi[M - 2], lastLo - 0.002f);
  // Over [0, end] the set is what an unbounded subtraction leaves: end less M - 2 cuts of 0.002
  // (the last of them ends at end) and 0.01-0.02.
  EXPECT_NEAR(shared::visibleLength(vs), lastLo - float(M - 2) * 0.002f - 0.01f, 1e-6f);
}

// A light taken in windows as linearLightShadowed takes it (each walk subtracts every cut, in
// an order of its own, clamped to the window, and the next starts where a set that filled
// ended) gives exactly the pieces of an unbounded subtraction, whatever the orders.
TEST(VisibleSet, WalkedInWindowsItIsTheUnboundedSubtraction) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> U(0.0f, 1.0f);
  int filled = 0, mostWalks = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    std::vector<vec2> cuts;
    const int n = 1 + trial % 16;
    for (int k = 0; k < n; ++k) {
      const float a = -0.1f + 1.2f * U(rng), w = (trial % 3 == 0 ? 0.3f : 0.05f) * U(rng);
      cuts.emplace_back(a, a + w);
    }
    // Some cuts touch others' ends exactly, and some leave slivers.
    if (n > 2) cuts[1] = vec2(cuts[0].y, cuts[0].y + 0.01f);
    if (n > 3) cuts[2] = vec2(cuts[0].x - 0.01f, cuts[0].x - 1e-6f);
    const std::vector<vec2> expected = test::subtractUnbounded(0.0f, 1.0f, cuts);
    std::vector<vec2> walked;
    float from = 0.0f;
    int walks = 0;
    for (;;) {
      ++walks;
      ASSERT_LE(walks, 64) << "trial " << trial;
      std::shuffle(cuts.begin(), cuts.end(), rng);
      shared::VisibleSet vs = shared::visibleSetOf(from, 1.0f);
      for (const vec2& c : cuts)
        shared::subtractHidden(vs, std::max(c.x, from), std::min(c.y, 1.0f));
      for (const vec2& p : test::piecesOf(vs)) {
        ASSERT_GE(p.x, from);
        ASSERT_LE(p.y, shared::windowEnd(vs, 1.0f));
        walked.push_back(p);
      }
      if (!vs.overflowed) break;
      ASSERT_GT(shared::windowEnd(vs, 1.0f), from) << "a walk must make progress";
      from = shared::windowEnd(vs, 1.0f);
    }
    filled += walks > 1;
    mostWalks = std::max(mostWalks, walks);
    ASSERT_EQ(walked, expected) << "trial " << trial << ", " << n << " cuts, " << walks << " walks";
  }
  std::printf("%d of 3000 trials filled a set; at most %d walks\n", filled, mostWalks);
  EXPECT_GT(filled, 500);
  EXPECT_GE(mostWalks, 4);
}

// The distance from P to the line through A and B.
double distanceToLine(const dvec3& P, const dvec3& A, const dvec3& B) {
  const dvec3 u = glm::normalize(B - A), d = P - A;
  return glm::length(d - glm::dot(d, u) * u);
}

// A random configuration: a fragment O (its normal faces the light), a light A->B, and an
// occluder placed near a random point of the light triangle, so that most of them cut it.
struct Shadowing {
  dvec3 O, N, A, B;
  double t0, t1;
  shared::GpuOccluder occluder;
  reference::Occluders asReference;
};

enum class Kind { triangle, sphere, box };

// A box's 12 triangles, outward (the reference sees the box as the mesh it stands for).
void addBoxTriangles(const shared::GpuOccluder& box, reference::Occluders& out) {
  const dvec3 c(vec3(box.p0)),
      e[3] = {dvec3(vec3(box.p1)), dvec3(vec3(box.p2)), dvec3(shared::boxThirdEdge(box))};
  auto corner = [&](int i) {
    return c + (i & 1 ? e[0] : -e[0]) + (i & 2 ? e[1] : -e[1]) + (i & 4 ? e[2] : -e[2]);
  };
  // Each face as two triangles; the winding does not matter to a shadow ray.
  const int faces[6][4] = {{0, 2, 6, 4}, {1, 5, 7, 3}, {0, 4, 5, 1},
                           {2, 3, 7, 6}, {0, 1, 3, 2}, {4, 6, 7, 5}};
  for (const auto& f : faces) {
    out.triangles.push_back({corner(f[0]), corner(f[1]), corner(f[2])});
    out.triangles.push_back({corner(f[0]), corner(f[2]), corner(f[3])});
  }
}

// A box of random size and orientation centred on C, O outside it.
shared::GpuOccluder randomBox(std::mt19937& rng, dvec3 C, double size, const dvec3& O) {
  std::uniform_real_distribution<double> U(0.0, 1.0);
  for (int attempt = 0;; ++attempt) {
    // O next to C is inside every box there: move the box away.
    if (attempt == 50) C = O + 3.0 * size * randomUnit(rng);
    const dvec3 a = randomUnit(rng);
    const dvec3 b = glm::normalize(glm::cross(a, randomUnit(rng)));
    const dvec3 c = glm::cross(a, b);
    const shared::GpuOccluder box =
        boxOccluder(vec3(C), vec3(a * size * (0.05 + U(rng))), vec3(b * size * (0.05 + U(rng))),
                    vec3(c * size * (0.05 + U(rng))));
    // O inside the box would not be shadowed by it, where its triangles hide everything.
    bool inside = true;
    const vec3 e[3] = {vec3(box.p1), vec3(box.p2), shared::boxThirdEdge(box)};
    for (const vec3& x : e)
      inside = inside && std::abs(glm::dot(vec3(O - C), x)) <= 1.01f * glm::dot(x, x);
    if (!inside) return box;
  }
}

// nearAxis: O within 1e-3 to 3e-2 of the light's length from its line (1e3 float steps of the
// coordinates and more: nearer, the float inputs themselves leave the interval a few percent
// uncertain, README "Conventions and limits"), 0.02 to 3 lengths
// beyond an end (where the light plane's frame is made from nearly equal vectors), and the
// occluder's size comparable to the light triangle's width where it lies.
Shadowing randomShadowing(std::mt19937& rng, Kind kind, bool nearAxis = false) {
  std::uniform_real_distribution<double> U(0.0, 1.0);
  Shadowing s;
  for (;;) {
    s.O = dvec3(0.0);
    dvec3 mid = randomUnit(rng) * (0.5 + 3.0 * U(rng));
    const dvec3 u = randomUnit(rng);
    const double L = 0.2 + 4.0 * U(rng);
    if (nearAxis) {
      const dvec3 across = glm::normalize(glm::cross(u, randomUnit(rng)));
      const double beyond = (0.02 + 3.0 * U(rng)) * L, off = std::pow(10.0, -3.0 + 1.5 * U(rng));
      mid = across * (off * L) + (U(rng) < 0.5 ? 1.0 : -1.0) * (beyond + 0.5 * L) * u;
    }
    // As the shader receives them, in float (near the axis the rounding of A and B moves the
    // line by a percent of O's distance from it).
    s.A = dvec3(vec3(mid - 0.5 * L * u));
    s.B = dvec3(vec3(mid + 0.5 * L * u));
    s.N = glm::normalize(glm::normalize(mid) + 0.9 * randomUnit(rng));
    float t0, t1;
    if (!shared::tangentPlaneCut(vec3(s.O), vec3(s.N), vec3(s.A), vec3(s.B), t0, t1)) continue;
    s.t0 = t0;
    s.t1 = t1;
    break;
  }
  // A point inside the light triangle, and a size comparable to its distance from O.
  const double t = s.t0 + (s.t1 - s.t0) * U(rng);
  const dvec3 X = s.A + t * (s.B - s.A);
  const double f = 0.15 + 0.8 * U(rng);
  const dvec3 C = s.O + f * (X - s.O);
  const double size = nearAxis ? distanceToLine(s.O, s.A, s.B) * (1.0 - f) * (0.05 + U(rng))
                               : glm::length(C - s.O) * (0.05 + 0.5 * U(rng));
  if (kind == Kind::box) {
    s.occluder = randomBox(rng, C + 0.5 * size * randomUnit(rng), size, s.O);
    addBoxTriangles(s.occluder, s.asReference);
  } else if (kind == Kind::sphere) {
    const float r = float(size);
    s.occluder = sphereOccluder(vec3(C + 0.5 * size * randomUnit(rng)), r);
    s.asReference.spheres.push_back({dvec3(vec3(s.occluder.p0)), double(r)});
  } else {
    vec3 v[3];
    for (vec3& x : v) x = vec3(C + size * randomUnit(rng));
    s.occluder = triangleOccluder(v[0], v[1], v[2]);
    s.asReference.triangles.push_back({dvec3(v[0]), dvec3(v[1]), dvec3(v[2])});
  }
  return s;
}

// 4096 shadow rays per configuration: every ray whose parameter is farther than a small band
// from the analytic interval's ends agrees with it, and the hidden lengths agree.
void checkHiddenIntervalsAgainstRays(Kind kind, bool nearAxis = false) {
  std::mt19937 rng((kind == Kind::sphere ? 11 : kind == Kind::box ? 17 : 5) + (nearAxis ? 100 : 0));
  int cutting = 0, mismatches = 0;
  double worstLength = 0.0;
  const int configs = 1500, rays = 4096;
  for (int c = 0; c < configs; ++c) {
    const Shadowing s = randomShadowing(rng, kind, nearAxis);
    shared::LightPlane lp;
    ASSERT_TRUE(
        shared::lightPlaneOf(vec3(s.O), vec3(s.A), vec3(s.B), float(s.t0), float(s.t1), lp));
    const vec2 h = shared::hiddenByOccluder(lp, s.occluder);
    const bool empty = !(h.x < h.y);
    if (!empty) ++cutting;
    int hiddenRays = 0;
    // Near the axis beyond an end a ray to t passes the occluder at a height y ~ d x / (s0 + t L)
    // over a strip d thin: a float step of the coordinates (1e-3 of d at the nearest) moves the
    // interval's ends by up to a percent of the window there.
    const double band = (nearAxis ? 1e-2 : 2e-4) * (s.t1 - s.t0) + 1e-5;
    for (int k = 0; k < rays; ++k) {
      const double t = s.t0 + (s.t1 - s.t0) * (k + 0.5) / rays;
      const bool blocked = reference::segmentBlocked(s.O, s.A + t * (s.B - s.A), s.asReference);
      hiddenRays += blocked;
      const bool analytic = !empty && t > h.x && t < h.y;
      const bool nearEnd = !empty && (std::abs(t - h.x) < band || std::abs(t - h.y) < band);
      // (Near the axis an occluder within a float step of the light plane can hide a sliver
      // the float test misses: up to a few tenths of a percent of the window there, which the
      // hidden length's bound below covers.)
      if (blocked != analytic && !nearEnd && !(nearAxis && empty)) ++mismatches;
    }
    const double analyticLength = empty ? 0.0 : double(h.y - h.x);
    const double sampledLength = (s.t1 - s.t0) * hiddenRays / rays;
    worstLength = std::max(worstLength, std::abs(analyticLength - sampledLength) / (s.t1 - s.t0));
  }
  EXPECT_EQ(mismatches, 0);
  EXPECT_LT(worstLength, nearAxis ? 1e-2 : 3.0 / rays);
  EXPECT_GT(cutting, configs / 3) << "the configurations must exercise shadows";
  std::printf(
      "%s%s: %d of %d configurations cut the light triangle; worst hidden-length "
      "difference %.2e of the window\n",
      kind == Kind::sphere ? "spheres"
      : kind == Kind::box  ? "boxes"
                           : "triangles",
      nearAxis ? " near the axis beyond an end" : "", cutting, configs, worstLength);
}

TEST(HiddenInterval, TrianglesAgreeWithSampledRays) {
  checkHiddenIntervalsAgainstRays(Kind::triangle);
}
TEST(HiddenInterval, SpheresAgreeWithSampledRays) {
  checkHiddenIntervalsAgainstRays(Kind::sphere);
}
// A box is one occluder (hiddenByBox); the reference samples rays against its 12 triangles.
TEST(HiddenInterval, BoxesAgreeWithSampledRays) {
  checkHiddenIntervalsAgainstRays(Kind::box);
}
// O near the light's line beyond an end: the light plane's frame there is made from nearly equal
// vectors (lightPlaneFromShadow), and a tilt of it moved a sphere beyond the axis into the
// light triangle, hiding all of the light.
TEST(HiddenInterval, NearTheAxisBeyondAnEndTrianglesAgreeWithSampledRays) {
  checkHiddenIntervalsAgainstRays(Kind::triangle, true);
}
TEST(HiddenInterval, NearTheAxisBeyondAnEndSpheresAgreeWithSampledRays) {
  checkHiddenIntervalsAgainstRays(Kind::sphere, true);
}
TEST(HiddenInterval, NearTheAxisBeyondAnEndBoxesAgreeWithSampledRays) {
  checkHiddenIntervalsAgainstRays(Kind::box, true);
}

// The walk's cheap test (meetsLightPlane) passes every occluder that the exact test finds
// hiding something, and rules out many that miss the light plane: random configurations,
// each also with the occluder moved across the plane to within rounding of touching it.
TEST(HiddenInterval, OccludersThePlaneMissesHideNothing) {
  for (Kind kind : {Kind::triangle, Kind::sphere, Kind::box}) {
    std::mt19937 rng(kind == Kind::sphere ? 23 : kind == Kind::box ? 29 : 31);
    std::uniform_real_distribution<double> U(-1.0, 1.0);
    int missed = 0, hiding = 0, cases = 0;
    for (int c = 0; c < 1500; ++c) {
      const Shadowing s = randomShadowing(rng, kind);
      shared::LightPlane lp;
      ASSERT_TRUE(
          shared::lightPlaneOf(vec3(s.O), vec3(s.A), vec3(s.B), float(s.t0), float(s.t1), lp));
      // The occluder's half-extent across the plane, then shifts that leave it just cutting,
      // just missing, or anywhere near.
      shared::GpuOccluder o = s.occluder;
      const float height = glm::dot(vec3(o.p0), lp.m);
      float extent = 0.0f;
      if (kind == Kind::sphere) extent = o.p1.x;
      if (kind == Kind::box)
        extent = std::abs(glm::dot(vec3(o.p1), lp.m)) + std::abs(glm::dot(vec3(o.p2), lp.m)) +
                 std::abs(glm::dot(shared::boxThirdEdge(o), lp.m));
      if (kind == Kind::triangle)
        extent = std::max({std::abs(glm::dot(vec3(o.p1), lp.m) - height),
                           std::abs(glm::dot(vec3(o.p2), lp.m) - height)});
      for (float shift : {0.0f, -height + extent * 1.001f, -height - extent * 1.001f,
                          -height + extent * 0.9999f, -height + float(U(rng)) * 2.0f * extent}) {
        shared::GpuOccluder moved = o;
        const vec3 d = shift * lp.m;
        moved.p0 += glm::vec4(d, 0.0f);
        if (kind == Kind::triangle) {
          moved.p1 += glm::vec4(d, 0.0f);
          moved.p2 += glm::vec4(d, 0.0f);
        }
        ++cases;
        bool hides = false;
        for (int piece = 0; piece < shared::occluderPieces(moved); ++piece) {
          const vec2 h = shared::hiddenByPiece(lp, moved, piece);
          hides = hides || h.x < h.y;
        }
        hiding += hides;
        if (!shared::meetsLightPlane(lp, moved)) {
          ++missed;
          EXPECT_FALSE(hides) << "configuration " << c << ", shift " << shift;
        }
      }
    }
    EXPECT_GT(missed, cases / 5) << "the test must rule out occluders, kind " << int(kind);
    EXPECT_GT(hiding, cases / 5) << "the configurations must exercise shadows, kind " << int(kind);
  }
}

// Thin boxes almost parallel to the light plane and near O, where the rounding of a face's
// corners is a float step of the edges' lengths, not of the box's extent across the plane: one
// that a review found (the slack once scaled with that extent, and the box was ruled out while
// its faces hid a sliver), and random ones. None is ruled out while a face hides anything.
TEST(HiddenInterval, ThinBoxesBesideThePlaneAreRuledOutOnlyWhenTheyHideNothing) {
  auto check = [](const vec3& O, const vec3& A, const vec3& B, const shared::GpuOccluder& box,
                  int& ruledOut) {
    shared::LightPlane lp;
    if (!shared::lightPlaneOf(O, A, B, 0.0f, 1.0f, lp)) return true;
    bool hides = false;
    for (int piece = 0; piece < 3; ++piece) {
      const vec2 h = shared::hiddenByPiece(lp, box, piece);
      hides = hides || h.x < h.y;
    }
    const bool meets = shared::meetsLightPlane(lp, box);
    ruledOut += !meets;
    return meets || !hides;
  };
  int ruledOut = 0;
  {
    const vec3 e0(0.0906668082f, 0.598418355f, 1.02752841f);
    const vec3 e1(-0.472255647f, -0.352477193f, 0.246948615f);
    const shared::GpuOccluder box = boxOccluder({3.98693895f, -5.56422758f, -3.44607615f}, e0, e1,
                                                1.77414739e-4f * glm::cross(e0, e1));
    EXPECT_TRUE(check({3.99181843f, -5.56300163f, -3.45288324f},
                      {4.39712334f, -3.83341479f, -0.774714947f},
                      {6.97206068f, -2.6989615f, -3.71686101f}, box, ruledOut));
  }
  std::mt19937 rng(41);
  std::uniform_real_distribution<float> U(-1.0f, 1.0f);
  int failures = 0;
  const int tries = 200000;
  for (int k = 0; k < tries; ++k) {
    const vec3 O = 8.0f * vec3(U(rng), U(rng), U(rng));
    const vec3 A = O + 4.0f * vec3(randomUnit(rng)), B = O + 4.0f * vec3(randomUnit(rng));
    shared::LightPlane lp;
    if (!shared::lightPlaneOf(O, A, B, 0.0f, 1.0f, lp)) continue;
    // Edges within a few thousandths of the plane, a thickness of 1e-5 to 1e-3, the centre
    // near O and within a few edge-rounding steps of touching the plane.
    const vec3 e0 = (0.2f + U(rng) * 0.19f) * glm::normalize(lp.u + 0.003f * U(rng) * lp.m);
    const vec3 e1 = (0.2f + U(rng) * 0.19f) * glm::normalize(lp.e2 + 0.003f * U(rng) * lp.m);
    const float thickness = std::pow(10.0f, -4.0f + U(rng));
    const vec3 e2 = thickness * glm::normalize(glm::cross(e0, e1));
    const float extent =
        std::abs(glm::dot(e0, lp.m)) + std::abs(glm::dot(e1, lp.m)) + std::abs(glm::dot(e2, lp.m));
    // Half of them clear of the plane by up to a tenth of their extent (ruled out).
    const float clear = k % 2 == 0 ? 1e-5f * U(rng) : 0.002f + 0.1f * std::abs(U(rng));
    const vec3 c =
        O + 0.5f * U(rng) * (lp.u + lp.e2) + (extent * (1.0f + clear) + 2e-7f * U(rng)) * lp.m;
    failures += !check(O, A, B, boxOccluder(c, e0, e1, e2), ruledOut);
  }
  EXPECT_EQ(failures, 0);
  EXPECT_GT(ruledOut, tries / 4) << "the test must rule out boxes";
}

// Shadow rays against a box (segmentHitsBox) agree with rays against its triangles, and O
// inside a box is not shadowed by it.
TEST(ShadowRay, BoxesAgreeWithTheirTriangles) {
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  int hits = 0, mismatches = 0;
  for (int c = 0; c < 20000; ++c) {
    const dvec3 O = 2.0 * randomUnit(rng) * U(rng), X = 2.0 * randomUnit(rng) * U(rng);
    const shared::GpuOccluder box = randomBox(rng, randomUnit(rng) * U(rng), 1.0, O);
    reference::Occluders tris;
    addBoxTriangles(box, tris);
    const bool got = shared::segmentHitsOccluder(vec3(O), vec3(X), box);
    // Rays that graze an edge or end at a face may go either way in float.
    const double margin = 1e-4;
    bool nearBoundary = false;
    for (double d : {-margin, margin}) {
      const dvec3 X2 = X + d * glm::normalize(X - O + dvec3(1e-9));
      nearBoundary = nearBoundary || reference::segmentBlocked(O, X2, tris) !=
                                         reference::segmentBlocked(O, X, tris);
    }
    const bool expected = reference::segmentBlocked(O, X, tris);
    hits += expected;
    if (got != expected && !nearBoundary) ++mismatches;
  }
  EXPECT_LE(mismatches, 2);  // grazing edges, which the end-point jitter does not catch
  EXPECT_GT(hits, 2000);
  const shared::GpuOccluder unit =
      boxOccluder(vec3(0), vec3(1, 0, 0), vec3(0, 1, 0), vec3(0, 0, 1));
  EXPECT_FALSE(shared::segmentHitsOccluder(vec3(0.5f), vec3(5.0f), unit));  // from inside
  EXPECT_TRUE(shared::segmentHitsOccluder(vec3(-5.0f), vec3(5.0f), unit));
  shared::LightPlane lp;
  ASSERT_TRUE(shared::lightPlaneOf(vec3(0.2f), vec3(-1, 3, 0), vec3(1, 3, 0), 0.0f, 1.0f, lp));
  const vec2 h = shared::hiddenByOccluder(lp, unit);
  EXPECT_FALSE(h.x < h.y) << "O inside the box";
}

TEST(HiddenInterval, DegenerateAndFarOccludersHideNothing) {
  shared::LightPlane lp;
  ASSERT_TRUE(shared::lightPlaneOf(vec3(0), vec3(-1, 2, 0), vec3(1, 2, 0), 0.0f, 1.0f, lp));
  auto hides = [&](const shared::GpuOccluder& o) {
    const vec2 h = shared::hiddenByOccluder(lp, o);
    return h.x < h.y;
  };
  // Behind the light, below O, beside the light plane, and a sphere around O.
  EXPECT_FALSE(hides(triangleOccluder(vec3(-1, 3, -1), vec3(1, 3, -1), vec3(0, 3, 1))));
  EXPECT_FALSE(hides(triangleOccluder(vec3(-1, -1, -1), vec3(1, -1, -1), vec3(0, -1, 1))));
  EXPECT_FALSE(hides(triangleOccluder(vec3(-1, 1, 1), vec3(1, 1, 1), vec3(0, 1, 2))));
  EXPECT_FALSE(hides(sphereOccluder(vec3(0, 0.1f, 0), 1.0f)));
  // A degenerate triangle (a point) and one edge-on in the plane.
  EXPECT_FALSE(hides(triangleOccluder(vec3(0, 1, 0), vec3(0, 1, 0), vec3(0, 1, 0))));
  // Between O and the light: hides the middle.
  const vec2 h = shared::hiddenByOccluder(
      lp, triangleOccluder(vec3(-0.1f, 1, -1), vec3(0.1f, 1, -1), vec3(0, 1, 1)));
  EXPECT_NEAR(h.x, 0.45f, 1e-3f);
  EXPECT_NEAR(h.y, 0.55f, 1e-3f);
  // A sphere crossing the light's line: hides from its tangents to its far crossing.
  const vec2 hs = shared::hiddenByOccluder(lp, sphereOccluder(vec3(0, 2, 0), 0.2f));
  EXPECT_NEAR(hs.x, 0.4f, 1e-3f);  // the line's crossings at x = -0.2 and 0.2
  EXPECT_NEAR(hs.y, 0.6f, 1e-3f);
}

// A comb of bars between the fragments and the light: every bar hides its own interval, so the
// visible set has more pieces than it holds (LINEA_MAX_VISIBLE) and the light is taken in
// windows (linearLightShadowedIn). Bars are pairs of triangles (every other one a box if asked),
// against quadrature over ray-sampled visibility, for `fragments` random fragments. Returns the
// worst diffuse and specular errors (relative to the unshadowed values) and the fragments that said
// their set overflowed.
struct CombResult {
  double worstDiffuse = 0.0, worstSpecular = 0.0;
  int overflowed = 0, truncated = 0, fragments = 0;
  double brightest = -1.0;  // the most of (analytic - exact) / unshadowed diffuse
};

CombResult shadeUnderAComb(int bars, bool boxes, int fragments, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  const dvec3 A(-1.0, 2.0, 0.0), B(1.0, 2.0, 0.0);
  LightBuffers buffers;
  reference::Occluders ref;
  // Bars at half height across the light's plane, x in (-0.5, 0.5): from below each hides
  // a separate part of the tube.
  const double halfWidth = 0.25 / bars;
  for (int k = 0; k < bars; ++k) {
    const double x = -0.5 + (k + 0.5) / bars;
    if (boxes && k % 2 == 0) {
      const shared::GpuOccluder box =
          boxOccluder(vec3(float(x), 1.0f, 0.0f), vec3(float(halfWidth), 0, 0), vec3(0, 0.02f, 0),
                      vec3(0, 0, 0.6f));
      buffers.occluders.push_back(box);
      addBoxTriangles(box, ref);
    } else {
      const vec3 v[4] = {
          vec3(float(x - halfWidth), 1.0f, -0.6f), vec3(float(x + halfWidth), 1.0f, -0.6f),
          vec3(float(x + halfWidth), 1.0f, 0.6f), vec3(float(x - halfWidth), 1.0f, 0.6f)};
      buffers.occluders.push_back(triangleOccluder(v[0], v[1], v[2]));
      buffers.occluders.push_back(triangleOccluder(v[0], v[2], v[3]));
      ref.triangles.push_back({dvec3(v[0]), dvec3(v[1]), dvec3(v[2])});
      ref.triangles.push_back({dvec3(v[0]), dvec3(v[2]), dvec3(v[3])});
    }
  }
  const int first = appendLinearLightCells(buffers, vec3(A), vec3(B), 16);
  const GpuLinearLight light = gpuLinearLight(vec3(A), vec3(B), vec3(1), first, 16);
  const shared::ShadowBufferBinding bind(
      {&light, buffers.occluders.data(), buffers.cells.data(), buffers.entries.data()});
  const ChebFit fit = fitSpecularLobe(32.0f, {});
  CombResult r;
  for (int f = 0; f < fragments; ++f) {
    const dvec3 P(0.3 * (U(rng) - 0.5), 0.0, 0.4 * (U(rng) - 0.5));
    const dvec3 N = glm::normalize(dvec3(0, 1, 0) + 0.3 * randomUnit(rng));
    const dvec3 R = glm::normalize(dvec3(0, 1, 0) + 0.5 * randomUnit(rng));
    const glm::vec4 got = shared::linearLightShadowed(vec3(P), vec3(N), vec3(R), light, fit, true);
    float t0, t1;
    if (!shared::tangentPlaneCut(vec3(P), vec3(N), vec3(A), vec3(B), t0, t1)) continue;
    const dvec3 O = reference::shadowOrigin(P, N, A, B);
    const auto visible = reference::sampledVisibleIntervals(O, A, B, t0, t1, ref, 4096);
    const reference::Integrals exact = reference::linearLight(P, N, R, 32.0, A, B, visible, 1e-9);
    const reference::Integrals open = reference::linearLight(P, N, R, 32.0, A, B);
    ++r.fragments;
    r.overflowed += std::fmod(got.w, 2.0f) > 0.5f;
    r.truncated += got.w > 1.5f;
    r.worstDiffuse = std::max(r.worstDiffuse, std::abs(got.x - exact.diffuse) / open.diffuse);
    r.worstSpecular =
        std::max(r.worstSpecular, std::abs(got.y - exact.specular) / std::max(open.specular, 1e-3));
    r.brightest = std::max(r.brightest, (got.x - exact.diffuse) / open.diffuse);
  }
  return r;
}

TEST(LinearLightShadowed, ExactBeyondTheVisibleSetsCapacity) {
  for (int bars : {12, 40}) {
    const CombResult r = shadeUnderAComb(bars, true, 40, 23u + unsigned(bars));
    std::printf("%d bars: worst diffuse %.2e, specular %.2e of the unshadowed values\n", bars,
                r.worstDiffuse, r.worstSpecular);
    EXPECT_GT(r.fragments, 30);  // of 40: the others' tangent planes cut the light away
    EXPECT_EQ(r.overflowed, 0) << bars << " bars";
    EXPECT_EQ(r.truncated, 0) << bars << " bars";
    EXPECT_LT(r.worstDiffuse, 1.0 / 256) << bars << " bars";
    EXPECT_LT(r.worstSpecular, 1.0 / 256) << bars << " bars";
  }
}

// Past LINEA_MAX_SHADOW_WALKS windows a fragment keeps what its last set holds: it says so and
// is never brighter than exact.
TEST(LinearLightShadowed, PastTheWalkBoundItSaysSoAndIsNeverBrighter) {
  // 150 bars: more pieces than 32 walks of 3 take, fewer entries than LINEA_MAX_LIGHT_ENTRIES.
  const CombResult r = shadeUnderAComb(150, false, 8, 29u);
  EXPECT_EQ(r.truncated, 0);
  EXPECT_GT(r.overflowed, r.fragments / 2);
  EXPECT_LE(r.brightest, 1.0 / 256);
  EXPECT_GT(r.worstDiffuse, 1.0 / 256) << "what the bound drops must show";
}

// 400 bars: the walks again spend LINEA_MAX_LIGHT_ENTRIES before they end (or reach their own
// bound); the rest of the light is then dropped (a walk with nothing left to test would find it
// lit): flagged, never brighter.
TEST(LinearLightShadowed, PastTheEntryBoundItSaysSoAndIsNeverBrighter) {
  const CombResult r = shadeUnderAComb(400, false, 8, 31u);
  EXPECT_GT(r.truncated, 0);
  EXPECT_GE(r.truncated + r.overflowed, r.fragments) << "each cut short by one bound or the other";
  EXPECT_LE(r.brightest, 1.0 / 256);
}

// Shadowed integrals over the analytic visible set against the reference's quadrature over
// ray-sampled visible intervals, with several occluders per configuration.
TEST(LinearLightShadowed, AgreesWithQuadratureOverRaySampledVisibility) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  const ChebFit fit = fitSpecularLobe(32.0f, {});
  double worstDiffuse = 0.0, worstSpecular = 0.0;
  int shadowed = 0;
  for (int c = 0; c < 400; ++c) {
    const Shadowing s = randomShadowing(rng, c % 3 == 2 ? Kind::box : Kind::triangle);
    LightBuffers buffers;
    buffers.occluders.push_back(s.occluder);
    reference::Occluders ref = s.asReference;
    // Three more occluders in the same light triangle.
    for (int k = 0; k < 3; ++k) {
      const double t = s.t0 + (s.t1 - s.t0) * U(rng);
      const dvec3 X = s.A + t * (s.B - s.A);
      const dvec3 C = s.O + (0.2 + 0.7 * U(rng)) * (X - s.O);
      const double size = glm::length(C - s.O) * (0.05 + 0.3 * U(rng));
      if (k == 1) {
        buffers.occluders.push_back(sphereOccluder(vec3(C), float(size)));
        ref.spheres.push_back({dvec3(vec3(C)), double(float(size))});
      } else {
        vec3 v[3];
        for (vec3& x : v) x = vec3(C + size * randomUnit(rng));
        buffers.occluders.push_back(triangleOccluder(v[0], v[1], v[2]));
        ref.triangles.push_back({dvec3(v[0]), dvec3(v[1]), dvec3(v[2])});
      }
    }
    const int first = appendLinearLightCells(buffers, vec3(s.A), vec3(s.B), 16);
    const GpuLinearLight light = gpuLinearLight(vec3(s.A), vec3(s.B), vec3(1), first, 16);
    const shared::ShadowBufferBinding bind(
        {&light, buffers.occluders.data(), buffers.cells.data(), buffers.entries.data()});
    const dvec3 V = randomUnit(rng);
    const dvec3 R = glm::normalize(2.0 * glm::dot(s.N, V) * s.N - V);
    // The fragment sits at P; its shadow origin is P lifted by the bias, as in the renderer.
    const dvec3 P = s.O;
    const glm::vec4 gpu =
        shared::linearLightShadowed(vec3(P), vec3(s.N), vec3(R), light, fit, true);
    const dvec3 O = reference::shadowOrigin(P, s.N, s.A, s.B);
    const auto visible = reference::sampledVisibleIntervals(O, s.A, s.B, s.t0, s.t1, ref);
    const reference::Integrals exact =
        reference::linearLight(P, s.N, R, 32.0, s.A, s.B, visible, 1e-9);
    const reference::Integrals open = reference::linearLight(P, s.N, R, 32.0, s.A, s.B);
    if (exact.diffuse < 0.99 * open.diffuse) ++shadowed;
    // Relative to the unshadowed values (the scale of the image around this fragment).
    worstDiffuse = std::max(worstDiffuse, std::abs(gpu.x - exact.diffuse) / open.diffuse);
    // Specular relative to the whole lobe seen at this distance, as in linear_light_test: the
    // Chebyshev fit's cut-off tail (eps of the peak) is part of the model, not of shadows.
    const dvec3 u = glm::normalize(s.B - s.A);
    const dvec3 w = (s.A + glm::dot(P - s.A, u) * u) - P;
    const double d = glm::length(w);
    const double ru = glm::dot(R, u), rw = glm::dot(R, w / d);
    const double rp = std::min(1.0, std::sqrt(ru * ru + rw * rw));
    const double lobe =
        std::max(std::pow(rp, 32.0), 1e-3) * 2.0 * cosPowerIntegral(32.0, 1.5707963) / d;
    worstSpecular = std::max(worstSpecular, std::abs(gpu.y - exact.specular) / lobe);
    ASSERT_TRUE(std::isfinite(gpu.x) && std::isfinite(gpu.y));
    ASSERT_GE(gpu.x, 0.0f);
    ASSERT_GE(gpu.y, 0.0f);
  }
  std::printf(
      "shadowed configurations: %d of 400; worst diffuse %.2e of the unshadowed "
      "value, specular %.2e of the lobe\n",
      shadowed, worstDiffuse, worstSpecular);
  EXPECT_GT(shadowed, 200);
  EXPECT_LT(worstDiffuse, 1.0 / 256);
  EXPECT_LT(worstSpecular, 1.0 / 256);
}

}  // namespace
}  // namespace linea
