// The linear light buffer (src/core/light_buffer) against brute force: on random scenes, every
// occluder that hides part of a fragment's light is among those the fragment's cells give it,
// and the shaded result is bit-identical to testing every occluder, for any sector count.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <random>
#include <set>

#include <gtest/gtest.h>

#include "core/chebyshev.h"
#include "core/light_buffer.h"
#include "core/shared_math.h"
#include "random_directions.h"
#include "random_scene.h"
#include "unbounded_visible.h"

namespace linea {
namespace {

using glm::vec2;
using glm::vec3;

vec3 randomUnit(std::mt19937& rng) {
  return vec3(test::randomUnit(rng));
}
using test::RandomScene;
using test::randomScene;

TEST(LightBuffer, CellsListEveryOccluderThatHidesAndShadingIsIdenticalToBruteForce) {
  std::mt19937 rng(2024);
  std::uniform_real_distribution<float> U(0.0f, 1.0f);
  const ChebFit fit = fitSpecularLobe(16.0f, {});
  const int sectorCounts[] = {1, 3, 24, 720};
  // Each with its own end slab width (endSlabWidth's range and the default): the cells and the
  // walk must agree on any.
  const float endSlabs[] = {kDefaultEndSlab, 1.0f / 64.0f, 1.0f / 8.0f, 2.0f};
  long fragments = 0, hiding = 0, manyPieces = 0;
  long tested[4] = {0, 0, 0, 0};
  long passedByArc = 0;
  for (int scene = 0; scene < 6; ++scene) {
    const RandomScene s = randomScene(rng);
    LightBuffers buffers;
    buffers.occluders = s.occluders;
    std::vector<GpuLinearLight> lights;
    for (int k = 0; k < 4; ++k)
      lights.push_back(
          gpuLinearLight(s.a, s.b, vec3(1),
                         appendLinearLightCells(buffers, s.a, s.b, sectorCounts[k], endSlabs[k]),
                         sectorCounts[k], occluderScale(buffers.occluders), endSlabs[k]));
    const shared::ShadowBufferBinding bind(
        {lights.data(), buffers.occluders.data(), buffers.cells.data(), buffers.entries.data()});
    for (int f = 0; f < 1500; ++f) {
      // Fragments around the light, before A and after B included.
      const vec3 P = glm::mix(s.a, s.b, -1.0f + 3.0f * U(rng)) + randomUnit(rng) * (3.0f * U(rng));
      const vec3 N =
          glm::normalize(glm::normalize(glm::mix(s.a, s.b, U(rng)) - P) + 0.8f * randomUnit(rng));
      const vec3 R = randomUnit(rng);
      // Brute force, as the shader would do it with every occluder in one list.
      float t0, t1;
      vec3 O;
      shared::LightPlane lp;
      if (!test::fragmentLightPlane(P, N, s.a, s.b, t0, t1, O, lp)) continue;
      ++fragments;
      // With no bound on the pieces: the walks that take a light in windows when its visible
      // set fills give exactly these (VisibleSet.WalkedInWindowsItIsTheUnboundedSubtraction).
      const test::BruteForceShading bf =
          test::shadeByBruteForce(P, N, R, s.a, s.b, s.occluders, fit, t0, t1, lp);
      const std::vector<unsigned>& hides = bf.hides;
      const vec2 brute = bf.terms;
      hiding += !hides.empty();
      manyPieces += bf.pieces >= std::size_t(shared::LINEA_MAX_VISIBLE);

      for (std::size_t k = 0; k < lights.size(); ++k) {
        const GpuLinearLight& light = lights[k];
        // Every occluder that hides must be reached by the walk of the fragment's cells.
        int region;
        float axisDistance;
        float within;
        const int sector = shared::lightSectorOf(light, O, region, axisDistance, within);
        const float reach = axisDistance * (1.0f + shared::LINEA_REACH_MARGIN);
        const unsigned arc = shared::sectorArcOf(light, O, within, axisDistance);
        // The slabs the light triangle spans (types.glsl), each walked to the fragment's reach.
        const float tO = shared::axialPosition(light, O);
        std::set<unsigned> reached;
        const float w = light.e2.w;
        for (int slab = shared::slabOf(std::min(tO, t0), w);
             slab <= shared::slabOf(std::max(tO, t1), w); ++slab) {
          for (int kind = 0; kind < 2; ++kind) {  // the others, those walked first
            const GpuCell c = buffers.cells[std::size_t(
                light.cells.x + shared::LINEA_SLABS * (kind * light.cells.y + sector) + slab)];
            for (unsigned e = c.first; e < c.first + c.count; ++e) {
              if (buffers.entries[e].axisDistance > reach) break;
              reached.insert(buffers.entries[e].occluder);
              passedByArc += shared::outsideSectorArc(buffers.entries[e], arc, reach);
            }
          }
        }
        (void)region;
        for (unsigned i : hides)
          ASSERT_TRUE(reached.count(i))
              << "occluder " << i << " missed with S = " << sectorCounts[k] << ", fragment " << f;
        const glm::vec4 got = shared::linearLightShadowed(P, N, R, light, fit, true);
        tested[k] += long(got.z);
        ASSERT_EQ(got.w, 0.0f) << "within the walks' bound, not truncated";
        ASSERT_EQ(got.x, brute.x) << "S = " << sectorCounts[k] << ", fragment " << f;
        ASSERT_EQ(got.y, brute.y) << "S = " << sectorCounts[k] << ", fragment " << f;
      }
    }
  }
  std::printf(
      "%ld fragments, %ld shadowed, %ld with more pieces than a set holds; occluders tested per "
      "fragment "
      "(of 150): S=1 %.1f, S=3 %.1f, S=24 %.1f, S=720 %.1f\n",
      fragments, hiding, manyPieces, double(tested[0]) / fragments, double(tested[1]) / fragments,
      double(tested[2]) / fragments, double(tested[3]) / fragments);
  EXPECT_GT(hiding, fragments / 4);
  EXPECT_GT(manyPieces, 50) << "the walks again after a set fills must be exercised";
  EXPECT_LT(tested[3], tested[0]) << "more sectors must test fewer occluders";
  // The sectors' arcs must pass entries by, else the shading above did not exercise them.
  EXPECT_GT(passedByArc, fragments);
}

// Whether the linear light a->b's cells list o with those walked first: a box, or a triangle or
// quad at least kLongAlongTheAxis of the light long along its axis.
bool walkedFirst(const GpuOccluder& o, const vec3& a, const vec3& b) {
  if (shared::occluderKind(o) == shared::LINEA_OCCLUDER_BOX) return true;
  return test::axialLength(o, a, b) >= kLongAlongTheAxis;
}

TEST(LightBuffer, SortedByDistanceAndSizedAsListed) {
  std::mt19937 rng(9);
  const RandomScene s = randomScene(rng);
  LightBuffers buffers;
  buffers.occluders = s.occluders;
  const int first = appendLinearLightCells(buffers, s.a, s.b, 36);
  EXPECT_EQ(first, 0);
  int longPolygons = 0;
  // Per sector 20 slab cells of triangles and spheres, 20 of boxes and long polygons (walked
  // first), and a mask cell.
  ASSERT_EQ(buffers.cells.size(), 36u * 41u);
  std::size_t total = 0;
  for (std::size_t i = 0; i < 2u * 36u * 20u; ++i) {
    const GpuCell& c = buffers.cells[i];
    EXPECT_EQ(c.first, total);
    total += c.count;
    const bool boxes = i >= 36u * 20u;  // and long polygons: the cells walked first
    for (unsigned e = c.first; e < c.first + c.count; ++e) {
      if (e > c.first) {
        EXPECT_LE(buffers.entries[e - 1].axisDistance, buffers.entries[e].axisDistance);
      }
      const GpuOccluder& o = buffers.occluders[buffers.entries[e].occluder];
      EXPECT_EQ(walkedFirst(o, s.a, s.b), boxes) << "cell " << i << ", entry " << e;
      longPolygons += boxes && shared::occluderKind(o) != shared::LINEA_OCCLUDER_BOX;
    }
    // The sector's masks say whether the slab lists anything.
    const std::size_t j = i % (36u * 20u);
    const GpuCell& mask = buffers.cells[2u * 36u * 20u + j / 20u];
    EXPECT_EQ(((boxes ? mask.count : mask.first) >> (j % 20u)) & 1u, c.count > 0 ? 1u : 0u)
        << "cell " << i;
  }
  EXPECT_EQ(total, buffers.entries.size());
  EXPECT_GT(longPolygons, 0) << "the scene must have polygons long along the axis";
  EXPECT_TRUE(listsAnythingFirst(buffers, first, 36));
  EXPECT_EQ(buffers.bytes(),
            buffers.occluders.size() * 48 + buffers.cells.size() * 8 + buffers.entries.size() * 16);
  // A point light's virtual segment appends its own cells after the linear light's.
  const GpuLinearLight virtualLight = appendPointLightCells(buffers, s.a, vec3(0, 1, 0), 1e-3f, 24);
  EXPECT_EQ(virtualLight.cells.x, 36 * 41);
  EXPECT_EQ(virtualLight.cells.y, 24);
  EXPECT_EQ(buffers.cells.size(), 36u * 41u + 24u * 41u);
  // Its t measures the short segment: every polygon is listed with the others, those long along
  // the linear light's axis too.
  for (std::size_t i = 36u * 41u + 24u * 20u; i < 36u * 41u + 2u * 24u * 20u; ++i) {
    const GpuCell& c = buffers.cells[i];
    for (unsigned e = c.first; e < c.first + c.count; ++e)
      EXPECT_EQ(shared::occluderKind(buffers.occluders[buffers.entries[e].occluder]),
                shared::LINEA_OCCLUDER_BOX);
  }
  int longThere = 0;
  for (std::size_t i = 36u * 41u; i < 36u * 41u + 24u * 20u; ++i) {
    const GpuCell& c = buffers.cells[i];
    for (unsigned e = c.first; e < c.first + c.count; ++e) {
      const GpuOccluder& o = buffers.occluders[buffers.entries[e].occluder];
      longThere +=
          shared::occluderKind(o) != shared::LINEA_OCCLUDER_BOX && walkedFirst(o, s.a, s.b);
    }
  }
  EXPECT_GT(longThere, 0);
}

// Passing entries by for their arcs gives what walking them all gives, bit for bit, where the
// exact tests' rounding is largest: a triangle a thousand times the light's length along its
// axis, nearly in a plane through the axis, its corners a turn of at most 3e-4 radians from the
// fragments' (a review's case). Its corners' heights over the light plane come from V - O, off
// by more than the fragment's own coordinates allow for; the light's occluderScale covers them
// (without it, tens of these fragments came out lit where the walk of all entries found the
// light hidden by a crossing that rounding made).
TEST(LightBuffer, ArcsPassByOnlyWhatTheExactTestsPassBy) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> U(0.0f, 1.0f);
  const ChebFit fit = fitSpecularLobe(16.0f, {});
  long fragments = 0, differ = 0, differWithoutScale = 0, passedBy = 0;
  for (int scene = 0; scene < 40; ++scene) {
    const vec3 u = glm::normalize(vec3(U(rng) - 0.5f, U(rng) - 0.5f, U(rng) - 0.5f));
    const vec3 mid(U(rng), U(rng), U(rng));
    const vec3 a = mid - 0.5f * u, b = mid + 0.5f * u;
    vec3 e1, e2;
    lightAxisFrame(a, b, e1, e2);
    const float phi = 6.2831853f * U(rng);
    auto at = [&](float t, float d, float angle) {
      return a + t * (b - a) + d * (std::cos(angle) * e1 + std::sin(angle) * e2);
    };
    const float T = 1000.0f;
    LightBuffers buffers;
    buffers.occluders = {
        triangleOccluder(at(-T, 0.6f, phi), at(T, 0.6f, phi), at(0.5f, 1.5f, phi))};
    const int S = scene % 2 == 0 ? 720 : 72;
    const int first = appendLinearLightCells(buffers, a, b, S);
    const GpuLinearLight light =
        gpuLinearLight(a, b, vec3(1), first, S, occluderScale(buffers.occluders));
    GpuLinearLight withoutScale = light;
    withoutScale.e1.w = 0.0f;
    std::vector<GpuCellEntry> whole = buffers.entries;
    for (GpuCellEntry& e : whole)
      e.farAndArc = (e.farAndArc & kAxisDistanceMaxBits) | kWholeSectorArc;
    for (int f = 0; f < 400; ++f) {
      const vec3 P = at(U(rng), 2.0f, phi + 3e-4f * (2.0f * U(rng) - 1.0f));
      const vec3 N = glm::normalize(glm::mix(a, b, U(rng)) - P);
      auto shade = [&](const GpuLinearLight& l, const std::vector<GpuCellEntry>& entries) {
        const shared::ShadowBufferBinding bind(
            {&l, buffers.occluders.data(), buffers.cells.data(), entries.data()});
        return shared::linearLightShadowed(P, N, N, l, fit, true);
      };
      const glm::vec4 all = shade(light, whole), arcs = shade(light, buffers.entries),
                      unscaled = shade(withoutScale, buffers.entries);
      ++fragments;
      differ += arcs.x != all.x || arcs.y != all.y;
      differWithoutScale += unscaled.x != all.x || unscaled.y != all.y;
      passedBy += long(all.z - unscaled.z);
    }
  }
  EXPECT_EQ(differ, 0) << "of " << fragments << " fragments";
  // The case is one the scale is needed for: without it arcs pass the triangle by.
  EXPECT_GT(differWithoutScale, 0);
  EXPECT_GT(passedBy, 0);
}

// A point of an occluder, at random: on a triangle or quad, in a sphere or a box.
glm::dvec3 randomPointOf(const GpuOccluder& o, std::mt19937& rng) {
  std::uniform_real_distribution<double> U(0.0, 1.0);
  const int kind = shared::occluderKind(o);
  if (kind == shared::LINEA_OCCLUDER_SPHERE)
    return glm::dvec3(vec3(o.p0)) +
           double(o.p1.x) * std::cbrt(U(rng)) * glm::dvec3(test::randomUnit(rng));
  if (kind == shared::LINEA_OCCLUDER_BOX) {
    const glm::dvec3 e[3] = {glm::dvec3(vec3(o.p1)), glm::dvec3(vec3(o.p2)),
                             glm::dvec3(shared::boxThirdEdge(o))};
    glm::dvec3 p(vec3(o.p0));
    for (const glm::dvec3& ek : e) p += (2.0 * U(rng) - 1.0) * ek;
    return p;
  }
  glm::dvec3 c[4];
  const int n = polygonCorners(o, c);
  // A triangle of the fan from corner 0 (a quad is convex), then a point in it.
  const int k = n == 4 && U(rng) < 0.5 ? 2 : 1;
  double u = U(rng), v = U(rng);
  if (u + v > 1.0) u = 1.0 - u, v = 1.0 - v;
  return c[0] + u * (c[k] - c[0]) + v * (c[k + 1] - c[0]);
}

// Every point of an occluder lies within occluderScale of the origin in each coordinate, and
// within the arc and below the far bound of its entry in the cell that holds it (sector and slab
// by the point's own angle and axial position, in double): the bins are what the walk passes
// entries by (outsideSectorArc), so a bin left out would let light through. And the arcs are
// narrow: many entries span part of their sector.
TEST(LightBuffer, ArcsHoldTheOccludersAnglesInTheirCells) {
  std::mt19937 rng(41);
  long points = 0, narrow = 0, entriesSeen = 0;
  for (int scene = 0; scene < 4; ++scene) {
    const RandomScene s = randomScene(rng);
    for (const int S : {1, 7, 720}) {
      LightBuffers buffers;
      buffers.occluders = s.occluders;
      const int first = appendLinearLightCells(buffers, s.a, s.b, S);
      const float scale = occluderScale(buffers.occluders);
      vec3 e1, e2;
      lightAxisFrame(s.a, s.b, e1, e2);
      const glm::dvec3 A(s.a), ab = glm::dvec3(s.b) - A;
      const double pi = double(shared::LINEA_PI);
      for (std::uint32_t i = 0; i < buffers.occluders.size(); ++i) {
        const int kind = walkedFirst(buffers.occluders[i], s.a, s.b) ? 1 : 0;
        for (int n = 0; n < 200; ++n) {
          const glm::dvec3 point = randomPointOf(buffers.occluders[i], rng);
          // occluderScale bounds every point's coordinates.
          ASSERT_LE(std::max({std::abs(point.x), std::abs(point.y), std::abs(point.z)}),
                    double(scale));
          const glm::dvec3 r = point - A;
          const double x = glm::dot(r, glm::dvec3(e1)), y = glm::dot(r, glm::dvec3(e2));
          const double d = std::hypot(x, y);
          if (d < 1e-3) continue;  // at the axis, where every angle is its own
          const double t = glm::dot(r, ab) / glm::dot(ab, ab);
          const double place = (std::atan2(y, x) + pi) * (S / (2.0 * pi));
          const int sector = std::clamp(int(std::floor(place)), 0, S - 1);
          const double bin = (place - sector) * shared::LINEA_SECTOR_BINS;
          const int slab = shared::slabOf(float(t), kDefaultEndSlab);
          const GpuCell& c =
              buffers.cells[std::size_t(first + shared::LINEA_SLABS * (kind * S + sector) + slab)];
          const GpuCellEntry* entry = nullptr;
          for (unsigned k = c.first; k < c.first + c.count; ++k)
            if (buffers.entries[k].occluder == i) entry = &buffers.entries[k];
          // A face of a solid the light's cells leave out has no entry: the random scene's
          // occluders are of no solid, so every one is listed.
          ASSERT_NE(entry, nullptr) << "occluder " << i << " not in its cell, S = " << S;
          const glm::ivec2 arc = shared::entryArc(*entry);
          ++points;
          ASSERT_GE(bin, double(arc.x) - 1e-6) << "occluder " << i << ", S = " << S;
          ASSERT_LE(bin, double(arc.y + 1) + 1e-6) << "occluder " << i << ", S = " << S;
          ASSERT_GE(double(shared::entryAxisDistanceMax(*entry)), d * (1.0 - 1e-6));
          if (S == 720) {
            ++entriesSeen;
            narrow += arc.y - arc.x + 1 < shared::LINEA_SECTOR_BINS;
          }
        }
      }
    }
  }
  EXPECT_GT(points, 100000);
  std::printf("%ld points; S = 720: %ld of %ld in a part of their sector's bins\n", points, narrow,
              entriesSeen);
  EXPECT_GT(narrow, entriesSeen / 40) << "arcs must be narrower than their sectors";
}

// The fragment's bins (sectorArcOf) hold the place within its sector of its angle computed in
// double, and that padded by the angle's rounding, at lights and points far from the origin
// (millimetre rooms) and near the axis and far from it: the walk passes an entry by only beyond
// that pad, which is a small part of the sector for most of them at a room's distances.
TEST(LightBuffer, SectorPlaceIsWithinItsPad) {
  std::mt19937 rng(43);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  long small = 0, all = 0;
  for (int i = 0; i < 200000; ++i) {
    const double scale = std::pow(10.0, 4.0 * U(rng));
    const vec3 mid = vec3(test::randomUnit(rng) * (scale * 10.0 * U(rng)));
    const vec3 u = vec3(test::randomUnit(rng));
    const float L = float(scale * (0.1 + U(rng)));
    const vec3 a = mid - 0.5f * L * u, b = mid + 0.5f * L * u;
    const int S = std::array<int, 4>{1, 72, 1440, 4096}[std::size_t(i % 4)];
    const GpuLinearLight light = gpuLinearLight(a, b, vec3(1), 0, S, 0.0f);
    const vec3 X = glm::mix(a, b, float(-1.0 + 3.0 * U(rng))) +
                   vec3(test::randomUnit(rng) * (double(L) * std::pow(10.0, -5.0 + 6.0 * U(rng))));
    int region;
    float axisDistance, within;
    const int sector = shared::lightSectorOf(light, X, region, axisDistance, within);
    const unsigned arc = shared::sectorArcOf(light, X, within, axisDistance);
    const int lo = int(arc & 0xFFFFu) - 1, hi = int(arc >> 16u) - 1;
    const glm::dvec3 r = glm::dvec3(X) - glm::dvec3(a);
    const double x = glm::dot(r, glm::dvec3(vec3(light.e1))),
                 y = glm::dot(r, glm::dvec3(vec3(light.e2)));
    const double pi = double(shared::LINEA_PI);
    double exact =
        ((std::atan2(y, x) + pi) * (S / (2.0 * pi)) - sector) * shared::LINEA_SECTOR_BINS;
    // A turn away where the angle is at +-pi.
    const double turn = S * double(shared::LINEA_SECTOR_BINS);
    if (exact - within > 0.5 * turn) exact -= turn;
    if (exact - within < -0.5 * turn) exact += turn;
    // The bins must hold the exact place, with room for the exact tests' rounding: the angle's
    // error that sectorArcOf allows for is more than its error here.
    const double margin =
        2e-6 * std::max({double(shared::maxAbsComponent(X)), double(shared::maxAbsComponent(a)),
                         double(shared::maxAbsComponent(b))});
    const double perBin = 2.0 * M_PI / (S * double(shared::LINEA_SECTOR_BINS));
    const double pad =
        (2.0 * double(shared::LINEA_ATAN2_ERROR) + margin / double(axisDistance)) / perBin;
    ASSERT_LE(double(lo), std::max(-1.0, std::floor(exact - pad)))
        << "S = " << S << ", X at " << axisDistance << " from the axis";
    ASSERT_GE(double(hi), std::min(double(shared::LINEA_SECTOR_BINS), std::floor(exact + pad)))
        << "S = " << S << ", X at " << axisDistance << " from the axis";
    // Where a room's fragments are: a sector at most as fine as the default's, at least a
    // hundredth of the light's length from its axis.
    if (S <= 1440 && axisDistance >= 0.01f * L) {
      ++all;
      small += hi - lo < shared::LINEA_SECTOR_BINS / 16;
    }
  }
  std::printf("pads under a 16th of the sector: %ld of %ld\n", small, all);
  EXPECT_GT(small, all / 2) << "the pad must be a small part of the sector";
}

// Shadow rays of point lights against their cells agree with testing every occluder.
TEST(LightBuffer, PointLightShadowRaysMatchBruteForce) {
  std::mt19937 rng(77);
  std::uniform_real_distribution<float> U(0.0f, 1.0f);
  const RandomScene s = randomScene(rng);
  LightBuffers buffers;
  buffers.occluders = s.occluders;
  std::vector<GpuLinearLight> lights = {
      gpuLinearLight(s.a, s.b, vec3(1), appendLinearLightCells(buffers, s.a, s.b, 24), 24)};
  const vec3 X = glm::mix(s.a, s.b, 0.3f);
  // The point light's own cells, along an axis across the scene's light (any axis will do).
  lights.push_back(appendPointLightCells(buffers, X, randomUnit(rng), 1e-4f, 36));
  const shared::ShadowBufferBinding bind(
      {lights.data(), buffers.occluders.data(), buffers.cells.data(), buffers.entries.data()});
  const GpuPointLight fromLinear{glm::vec4(X, 1), glm::vec4(1), glm::ivec4(0, 0, 0, 0)};
  const GpuPointLight standalone{glm::vec4(X, 1), glm::vec4(1), glm::ivec4(1, 0, 0, 0)};
  int blocked = 0;
  long testedOwn = 0, unblockedRays = 0;
  for (int f = 0; f < 5000; ++f) {
    const vec3 O = glm::mix(s.a, s.b, -1.0f + 3.0f * U(rng)) + randomUnit(rng) * (3.0f * U(rng));
    bool brute = false;
    for (const GpuOccluder& o : s.occluders) brute |= shared::segmentHitsOccluder(O, X, o);
    int tested = 0;
    bool truncated = false;
    ASSERT_EQ(shared::pointLightVisible(O, fromLinear, tested, truncated), !brute);
    tested = 0;
    ASSERT_EQ(shared::pointLightVisible(O, standalone, tested, truncated), !brute);
    ASSERT_FALSE(truncated);
    if (!brute) {
      testedOwn += tested;
      ++unblockedRays;
    }
    blocked += brute;
  }
  EXPECT_GT(blocked, 500);
  // An unblocked ray tests a small part of the occluders: those of one sector, near enough.
  EXPECT_LT(double(testedOwn) / double(unblockedRays), 0.25 * double(s.occluders.size()));
}

}  // namespace
}  // namespace linea

namespace linea {
namespace {

// The light record carries what every fragment derives from A and B (LightAxis, derived once on
// the CPU so that a GPU holds it in scalar registers). Shading through the record is what
// shading from the bare end points gives, bit for bit, for both emission models, near the
// segment (the clearance lift) and far from it.
TEST(LightBuffer, TheRecordsAxisShadesAsTheEndPointsDo) {
  std::mt19937 rng(77);
  std::uniform_real_distribution<float> U(0.0f, 1.0f);
  const ChebFit fit = fitSpecularLobe(40.0f, {});
  long compared = 0, lit = 0;
  for (int l = 0; l < 200; ++l) {
    const vec3 a = (U(rng) - 0.5f) * 40.0f * randomUnit(rng);
    const vec3 b = a + (0.01f + 20.0f * U(rng) * U(rng)) * randomUnit(rng);
    GpuLinearLight light = gpuLinearLight(a, b, vec3(1), 0, 1);
    const shared::LightAxis bare = shared::lightAxisOf(a, b);
    ASSERT_EQ(vec3(light.ab), b - a);
    ASSERT_EQ(light.u.w, bare.L);
    for (int emission = 0; emission < 2; ++emission) {
      light.intensity.w = float(emission);
      for (int f = 0; f < 50; ++f) {
        // Some points within the clearance of the segment, the others around it.
        const float reach = f % 5 == 0 ? 1e-4f * bare.L * U(rng) : 5.0f * U(rng);
        const vec3 P = glm::mix(a, b, -0.5f + 2.0f * U(rng)) + reach * randomUnit(rng);
        const vec3 N =
            glm::normalize(glm::normalize(glm::mix(a, b, U(rng)) - P) + 0.8f * randomUnit(rng));
        const vec3 R = randomUnit(rng);
        const glm::vec4 viaRecord = shared::linearLightShadowed(P, N, R, light, fit, false);
        const vec2 viaEnds = shared::linearLightUnshadowedModel(P, N, R, a, b, emission, fit);
        ASSERT_EQ(viaRecord.x, viaEnds.x) << "light " << l << " point " << f;
        ASSERT_EQ(viaRecord.y, viaEnds.y) << "light " << l << " point " << f;
        ++compared;
        lit += viaEnds.x > 0.0f;
      }
    }
  }
  EXPECT_GT(lit, compared / 4) << "the points must see the light";
}

// slabOf and slabEdge agree for every end slab width endSlabWidth gives: every t lies in its
// slab, and the slabs are ordered along the axis.
TEST(LightBuffer, SlabsPartitionTheAxis) {
  for (const float w : {1.0f / 64.0f, 1.0f / 16.0f, 0.125f, kDefaultEndSlab, 1.0f, 2.0f}) {
    for (int k = 0; k < shared::LINEA_SLABS; ++k)
      EXPECT_LT(shared::slabEdge(k, w), shared::slabEdge(k + 1, w)) << k << ", w = " << w;
    EXPECT_EQ(shared::slabEdge(shared::LINEA_SLABS_BEFORE, w), 0.0f);
    EXPECT_EQ(shared::slabEdge(shared::LINEA_SLABS_BEFORE + shared::LINEA_SLABS_CENTRE, w), 1.0f);
    EXPECT_EQ(shared::slabEdge(shared::LINEA_SLABS_BEFORE - 1, w), -w);
    EXPECT_EQ(shared::slabEdge(shared::LINEA_SLABS_BEFORE + shared::LINEA_SLABS_CENTRE + 1, w),
              1.0f + w);
    // Out to twice the last finite edge, 1 + 64 w.
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> U(-128.0f * w - 2.0f, 128.0f * w + 2.0f);
    for (int i = 0; i < 50000; ++i) {
      const float t = i % 3 == 0 ? U(rng) : (i % 3 == 1 ? U(rng) / 20.0f : U(rng) / 200.0f);
      const int k = shared::slabOf(t, w);
      ASSERT_GE(k, 0);
      ASSERT_LT(k, shared::LINEA_SLABS);
      ASSERT_LE(shared::slabEdge(k, w), t) << t << ", w = " << w;
      ASSERT_LE(t, shared::slabEdge(k + 1, w)) << t << ", w = " << w;
    }
    // An edge belongs to both slabs it bounds (they are closed): either answer is right.
    for (int k = 1; k < shared::LINEA_SLABS; ++k) {
      const int got = shared::slabOf(shared::slabEdge(k, w), w);
      EXPECT_TRUE(got == k || got == k - 1) << "edge " << k << " in slab " << got << ", w = " << w;
    }
  }
}

// The end slabs' width follows how far the occluders reach beyond the light's ends: a room as
// long as its tube (the hotel room's 0.46 of a length) gets narrow ones, a hall lit by short tubes
// (the cafeteria's 11) wide ones, within [1/64, 2]; the default where nothing lies beyond an end,
// or nothing is known. occluderBounds holds every occluder's points, polygons by their corners.
TEST(LightBuffer, EndSlabsFollowTheOccludersReach) {
  const vec3 a(0.0f), b(2.0f, 0.0f, 0.0f);  // t = x / 2
  auto width = [&](float x0, float x1) {
    return endSlabWidth(vec3(x0, -1.0f, -1.0f), vec3(x1, 1.0f, 1.0f), a, b);
  };
  EXPECT_EQ(width(-0.9f, 2.4f), 0.125f);               // reach 0.45: 0.45 / 4 is nearest 1/8
  EXPECT_EQ(width(-1.0f, 24.0f), 2.0f);                // reach 11
  EXPECT_EQ(width(-2.0f, 10.0f), 1.0f);                // reach 4
  EXPECT_EQ(width(-2.0f, 3.0f), 0.25f);                // reach 1 (before A)
  EXPECT_EQ(width(-1e4f, 2.0f), 2.0f);                 // clamped above
  EXPECT_EQ(width(0.0f, 2.0f + 1e-3f), 1.0f / 64.0f);  // clamped below
  EXPECT_EQ(width(0.5f, 1.5f), kDefaultEndSlab);       // nothing beyond either end
  EXPECT_EQ(endSlabWidth(vec3(-9.0f), vec3(9.0f), a, a), kDefaultEndSlab);  // no light length
  EXPECT_EQ(endSlabWidth(vec3(-INFINITY), vec3(9.0f), a, b), kDefaultEndSlab);
  // A width that is no positive number is the default in the record as in the cells.
  for (const float bad : {NAN, 0.0f, -1.0f, INFINITY}) {
    LightBuffers buffers;
    buffers.occluders = {triangleOccluder(vec3(3, -1, -1), vec3(3, 1, -1), vec3(3, 0, 1))};
    const int first = appendLinearLightCells(buffers, a, b, 8, bad);
    LightBuffers plain;
    plain.occluders = buffers.occluders;
    appendLinearLightCells(plain, a, b, 8);
    EXPECT_EQ(gpuLinearLight(a, b, vec3(1), first, 8, 1.0f, bad).e2.w, kDefaultEndSlab);
    ASSERT_EQ(buffers.entries.size(), plain.entries.size());
    for (std::size_t k = 0; k < buffers.cells.size(); ++k)
      EXPECT_EQ(buffers.cells[k].count, plain.cells[k].count) << bad << ", cell " << k;
  }

  // A triangle is bounded by its corners (not by its extent about its first), a box by its
  // corners, a sphere by its radius; a NaN occluder is left out; no occluder, no bounds.
  vec3 lo(7.0f), hi(7.0f);
  EXPECT_FALSE(occluderBounds(std::vector<GpuOccluder>{}, lo, hi));
  EXPECT_EQ(lo, vec3(7.0f));
  const std::vector<GpuOccluder> occluders = {
      triangleOccluder(vec3(0, 0, 0), vec3(4, 0, 0), vec3(0, 3, 0)),
      boxOccluder(vec3(10, 0, 0), vec3(1, 0, 0), vec3(0, 2, 0), vec3(0, 0, 3)),
      sphereOccluder(vec3(0, 0, -5), 0.5f), triangleOccluder(vec3(NAN), vec3(1e9f), vec3(-1e9f))};
  ASSERT_TRUE(occluderBounds(occluders, lo, hi));
  EXPECT_EQ(lo, vec3(-0.5f, -2.0f, -5.5f));
  EXPECT_EQ(hi, vec3(11.0f, 3.0f, 3.0f));
}

// An entry's axial extent, two half floats: what the shaders read back (unpackHalf2x16) holds
// the extent packed, within a half's rounding, at every scale from subnormal to past the
// largest half (then infinite); the CPU's reading (unpackAxialExtent) is the shaders' bit for
// bit, and widerAxialExtent is the packing of the union.
TEST(LightBuffer, PackedAxialExtentsHoldTheExtent) {
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  auto draw = [&] {
    const double magnitude = std::pow(10.0, -9.0 + 15.0 * U(rng));  // 1e-9 .. 1e6
    return U(rng) < 0.5 ? -magnitude : magnitude;
  };
  auto read = [](std::uint32_t packed) {
    return shared::entryAxialExtent(GpuCellEntry{0u, 0.0f, packed, 0u});
  };
  for (int i = 0; i < 200000; ++i) {
    double lo = i % 97 == 0 ? 0.0 : draw(), hi = draw();
    if (lo > hi) std::swap(lo, hi);
    const std::uint32_t packed = packAxialExtent(lo, hi);
    const vec2 t = read(packed);
    ASSERT_LE(double(t.x), lo) << lo;
    ASSERT_GE(double(t.y), hi) << hi;
    // Within a half's relative rounding (2^-10), or its least subnormal (2^-24) near 0; past
    // the largest half (65504), the end towards 0 is that half and the other infinite.
    if (std::abs(lo) < 65504.0) {
      ASSERT_LE(lo - double(t.x), std::abs(lo) * 0x1p-10 + 0x1p-24) << lo;
    } else {
      ASSERT_EQ(t.x, lo > 0.0 ? 65504.0f : -std::numeric_limits<float>::infinity()) << lo;
    }
    if (std::abs(hi) < 65504.0) {
      ASSERT_LE(double(t.y) - hi, std::abs(hi) * 0x1p-10 + 0x1p-24) << hi;
    } else {
      ASSERT_EQ(t.y, hi > 0.0 ? std::numeric_limits<float>::infinity() : -65504.0f) << hi;
    }
    const vec2 cpu = unpackAxialExtent(packed);
    ASSERT_EQ(cpu.x, t.x);
    ASSERT_EQ(cpu.y, t.y);
    double lo2 = draw(), hi2 = draw();
    if (lo2 > hi2) std::swap(lo2, hi2);
    const std::uint32_t other = packAxialExtent(lo2, hi2);
    const vec2 u = read(other);
    const std::uint32_t wider = widerAxialExtent(packed, other);
    ASSERT_EQ(read(wider).x, std::min(t.x, u.x));
    ASSERT_EQ(read(wider).y, std::max(t.y, u.y));
  }
  // What is no extent reads back as all of the axis.
  for (const vec2 bad : {vec2(std::nanf(""), 1.0f), vec2(0.0f, std::nanf("")), vec2(2.0f, 1.0f)}) {
    const vec2 t = read(packAxialExtent(bad.x, bad.y));
    EXPECT_EQ(t.x, -std::numeric_limits<float>::infinity());
    EXPECT_EQ(t.y, std::numeric_limits<float>::infinity());
  }
}

// The far bound packed in 16 bits (packAxisDistanceMax) reads back (entryAxisDistanceMax) as at
// least its value and within 8 bits of mantissa above it, from subnormals to beyond float's
// range; zero (either sign) as zero, NaN and negatives as infinity (rules nothing out).
TEST(LightBuffer, FarBoundReadsBackAtLeastItsValue) {
  auto read = [](double d) {
    return double(shared::entryAxisDistanceMax(GpuCellEntry{0u, 0.0f, 0u, packAxisDistanceMax(d)}));
  };
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  for (int i = 0; i < 100000; ++i) {
    const double d = std::pow(10.0, -40.0 + 79.0 * U(rng));
    const double r = read(d);
    ASSERT_GE(r, d) << d;
    if (d >= 1e-37 && d <= 3e38) {
      ASSERT_LE(r, d * (1.0 + 1.0 / 64.0)) << d;
    }
  }
  EXPECT_EQ(read(0.0), 0.0);
  EXPECT_EQ(read(-0.0), 0.0);
  EXPECT_EQ(read(1e300), INFINITY);
  EXPECT_EQ(read(INFINITY), INFINITY);
  EXPECT_EQ(read(std::nan("")), INFINITY);
  EXPECT_EQ(read(-1.0), INFINITY);
}

// The light triangle's cone test with its near side (outsideLightTriangle), against points: in
// the half-plane of the axis (t) and the distance from it (d), the light triangle is the
// triangle (lo, 0), (hi, 0), (tO, r), and an entry bounds its occluder's part by [tLo, tHi] x
// [axisDistance, axisDistanceMax]. Wherever the test says the entry misses the triangle, no point
// of that box lies inside it (corners, edges and random points). The near side must rule out
// entries the cone test alone keeps, most where the apex lies beyond an end of the light.
TEST(LightBuffer, LightTriangleTestRulesOutOnlyWhatMissesTheTriangle) {
  std::mt19937 rng(8);
  std::uniform_real_distribution<float> U(0.0f, 1.0f);
  long outside = 0, byNearSide = 0;
  for (int i = 0; i < 200000; ++i) {
    const float lo = -0.5f + U(rng), hi = lo + 1.5f * U(rng);
    const float tO = -3.0f + 7.0f * U(rng), r = 0.01f + 3.0f * U(rng);
    const float ta = -4.0f + 9.0f * U(rng), tb = ta + 2.0f * U(rng) * U(rng);
    const float d0 = r * 1.2f * U(rng), d1 = d0 + r * U(rng) * U(rng);
    GpuCellEntry e{0u, d0, packAxialExtent(ta, tb), packAxisDistanceMax(d1) | kWholeSectorArc};
    const vec2 t = shared::entryAxialExtent(e);
    // The bound as read back: at least d1, and within its rounding (8 bits of mantissa).
    const float d1Read = shared::entryAxisDistanceMax(e);
    ASSERT_GE(d1Read, d1);
    ASSERT_LE(d1Read, d1 * (1.0f + 1.0f / 128.0f));
    const float reach = r * (1.0f + shared::LINEA_REACH_MARGIN);
    if (!shared::outsideLightTriangle(e, tO, lo, hi, reach)) continue;
    ++outside;
    const bool cone = e.axisDistance > reach * (shared::lightTriangleReach(tO, lo, hi, t.x, t.y) +
                                                shared::LINEA_CONE_SLACK);
    byNearSide += !cone;
    // Inside the triangle by more than rounding: on the inner side of all three edges.
    auto inside = [&](double pt, double pd) {
      auto side = [](double ax, double ay, double bx, double by, double px, double py) {
        return (bx - ax) * (py - ay) - (by - ay) * (px - ax);
      };
      const double s0 = side(lo, 0, hi, 0, pt, pd), s1 = side(hi, 0, tO, r, pt, pd),
                   s2 = side(tO, r, lo, 0, pt, pd);
      const double eps = 1e-6 * (1.0 + std::abs(tO) + r) * (1.0 + std::abs(pt) + r);
      return (s0 > eps && s1 > eps && s2 > eps) || (s0 < -eps && s1 < -eps && s2 < -eps);
    };
    for (int k = 0; k < 64; ++k) {
      const double ft = k < 4 ? double(k & 1) : (k < 16 ? (k - 4) / 11.0 : double(U(rng)));
      const double fd = k < 4 ? double(k >> 1) : (k < 16 ? double(k & 1) : double(U(rng)));
      const double pt = double(t.x) + ft * (double(t.y) - double(t.x));
      const double pd = double(d0) + fd * (double(d1Read) - double(d0));
      ASSERT_FALSE(inside(pt, pd))
          << "entry t [" << t.x << ", " << t.y << "] d [" << d0 << ", " << d1Read
          << "], triangle lo " << lo << " hi " << hi << " O (" << tO << ", " << r << ")";
    }
  }
  EXPECT_GT(outside, 50000);
  EXPECT_GT(byNearSide, outside / 10) << "the near side must rule out what the cone keeps";
}

// The cone made once per run of entries (LightCone) rules out what the divisions it replaces
// rule out, up to their rounding, and where O's run from an end is too short for a reciprocal,
// nothing on that side: never a NaN, whatever the extent (all of the axis included).
TEST(LightBuffer, LightConeMatchesTheDivisionsAndStaysFinite) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<float> U(0.0f, 1.0f);
  for (int i = 0; i < 100000; ++i) {
    const float lo = -0.5f + U(rng), hi = lo + 1.5f * U(rng);
    const float tO = -3.0f + 7.0f * U(rng);
    const float ta = -4.0f + 9.0f * U(rng), tb = ta + 2.0f * U(rng);
    const shared::LightCone c = shared::lightConeOf(tO, lo, hi);
    // The peak as the division form writes it.
    const float t = std::clamp(tO, ta, tb);
    float alpha = 1.0f;
    if (tO > lo) alpha = std::min(alpha, (t - lo) / (tO - lo));
    if (hi > tO) alpha = std::min(alpha, (hi - t) / (hi - tO));
    alpha = std::max(alpha, 0.0f);
    ASSERT_NEAR(shared::lightTriangleReach(c, ta, tb), alpha, 1e-6f * (1.0f + alpha));
    const float floorWeight =
        tO > hi ? (hi - ta) / (hi - tO) : (tO < lo ? (tb - lo) / (tO - lo) : 0.0f);
    ASSERT_NEAR(shared::lightTriangleFloor(c, ta, tb), floorWeight,
                1e-6f * (1.0f + std::abs(floorWeight)));
  }
  // Runs from 0 (a point light's cone, lo = hi) down to the smallest subnormal: under the
  // threshold a side rules nothing out; its reciprocal would be infinite (1 / 1e-45) and meet a
  // zero (an extent ending at the light's end) in a NaN.
  const float inf = std::numeric_limits<float>::infinity();
  for (const float run : {0.0f, 1e-45f, -1e-45f, 1e-38f, -1e-38f, 1e-31f, 1e-20f, -0.25f, 0.25f}) {
    const shared::LightCone c = shared::lightConeOf(run, 0.0f, 0.0f);
    for (const vec2 t : {vec2(0.0f, 0.0f), vec2(-inf, inf), vec2(-1.0f, 1.0f), vec2(0.6f, inf),
                         vec2(-inf, -0.6f), vec2(run, run)}) {
      const float peak = shared::lightTriangleReach(c, t.x, t.y);
      const float near = shared::lightTriangleFloor(c, t.x, t.y);
      EXPECT_FALSE(std::isnan(peak) || std::isnan(near)) << run << " " << t.x << " " << t.y;
      EXPECT_GE(peak, 0.0f);
      EXPECT_LE(peak, 1.0f);
    }
    // At O's own axial position the peak is 1 (to rounding, which the cone's slack covers).
    EXPECT_NEAR(shared::lightTriangleReach(c, run, run), 1.0f, 1e-6f) << run;
    // An entry around O's axial position, between the axis and O: the segment from O to the
    // light's end crosses it, so it is kept.
    const float reach = 2.0f;
    const GpuCellEntry e{0u, 0.5f * reach, packAxialExtent(-1.0, 1.0),
                         packAxisDistanceMax(0.9f * reach) | kWholeSectorArc};
    EXPECT_FALSE(shared::outsideLightTriangle(e, c, reach)) << run;
  }
}

}  // namespace
}  // namespace linea

namespace linea {
namespace {

// Building several lights at once (in parallel) gives the cells of appending them one by one.
TEST(LightBuffer, ParallelBuildEqualsSequential) {
  std::mt19937 rng(12);
  const RandomScene s = randomScene(rng);
  std::vector<LightSegment> lights;
  for (int i = 0; i < 7; ++i) {
    const vec3 mid = randomUnit(rng);
    const vec3 u = randomUnit(rng);
    lights.push_back({mid - u, mid + 0.5f * u});
  }
  LightBuffers one, all;
  one.occluders = all.occluders = s.occluders;
  std::vector<int> firstOne;
  for (const LightSegment& l : lights)
    firstOne.push_back(appendLinearLightCells(one, l.a, l.b, 24));
  EXPECT_EQ(appendLinearLightCells(all, lights, 24), firstOne);
  ASSERT_EQ(all.cells.size(), one.cells.size());
  ASSERT_EQ(all.entries.size(), one.entries.size());
  for (std::size_t i = 0; i < one.cells.size(); ++i) {
    ASSERT_EQ(all.cells[i].first, one.cells[i].first);
    ASSERT_EQ(all.cells[i].count, one.cells[i].count);
  }
  for (std::size_t i = 0; i < one.entries.size(); ++i) {
    ASSERT_EQ(all.entries[i].occluder, one.entries[i].occluder);
    ASSERT_EQ(all.entries[i].axisDistance, one.entries[i].axisDistance);
    ASSERT_EQ(all.entries[i].axialExtent, one.entries[i].axialExtent);
    ASSERT_EQ(all.entries[i].farAndArc, one.entries[i].farAndArc);
  }
}

}  // namespace
}  // namespace linea

namespace linea {
namespace {

// More entries than LINEA_MAX_LIGHT_ENTRIES in one cell, or spread over cells each shorter than
// it: the walk stops at the bound (the work per pixel and light is bounded whatever the scene),
// says so in w (bit 2), and the result stays finite; a fragment whose cells are short is
// unaffected.
void checkBoundedWalk(float xFrom, float xWidth) {
  LightBuffers buffers;
  const int n = shared::LINEA_MAX_LIGHT_ENTRIES + 5000;
  // Tiny triangles on the far side of the tube from the fragment (they hide nothing), all
  // beside the tube: S = 1, in the slabs of t in [xFrom, xFrom + xWidth].
  for (int i = 0; i < n; ++i) {
    const float x = xFrom + xWidth * float(i) / float(n), z = -0.5f;
    buffers.occluders.push_back(
        triangleOccluder({x, 0.5f, z}, {x + 1e-4f, 0.5f, z}, {x, 0.5f + 1e-4f, z}));
  }
  const vec3 A(0.0f, 1.0f, 0.0f), B(1.0f, 1.0f, 0.0f);
  const GpuLinearLight light =
      gpuLinearLight(A, B, vec3(1), appendLinearLightCells(buffers, A, B, 1), 1);
  unsigned longest = 0;
  for (const GpuCell& c : buffers.cells) longest = std::max(longest, c.count);
  std::printf("%d entries from t = %.2f to %.2f, the longest cell %u\n", n, xFrom, xFrom + xWidth,
              longest);
  if (xWidth > 0.25f)
    EXPECT_LT(longest, unsigned(shared::LINEA_MAX_LIGHT_ENTRIES)) << "cells under the bound";
  else
    EXPECT_GT(longest, unsigned(shared::LINEA_MAX_LIGHT_ENTRIES)) << "one cell over it";
  const shared::ShadowBufferBinding bind(
      {&light, buffers.occluders.data(), buffers.cells.data(), buffers.entries.data()});
  const ChebFit fit = fitSpecularLobe(8.0f, {});
  // Below the tube and beside the occluders: its cells hold them all.
  const glm::vec4 far =
      shared::linearLightShadowed({0.5f, 0.0f, 1.0f}, {0, 1, 0}, {0, 1, 0}, light, fit, true);
  EXPECT_TRUE(std::isfinite(far.x) && std::isfinite(far.y));
  EXPECT_GT(far.w, 1.5f) << "the cut walk must be flagged";
  EXPECT_LE(far.z, float(shared::LINEA_MAX_LIGHT_ENTRIES));
  // Nothing was hiding: the value is the unshadowed one.
  const glm::vec4 open =
      shared::linearLightShadowed({0.5f, 0.0f, 1.0f}, {0, 1, 0}, {0, 1, 0}, light, fit, false);
  EXPECT_NEAR(far.x, open.x, 1e-6f * open.x);
  // A fragment close under the tube: its reach (its distance to the axis) excludes them all.
  const glm::vec4 near =
      shared::linearLightShadowed({0.5f, 0.9f, -0.05f}, {0, 1, 0}, {0, 1, 0}, light, fit, true);
  EXPECT_LT(near.w, 1.5f);
}

TEST(LightBuffer, WalkOfAnOverlongCellIsBoundedAndFlagged) {
  checkBoundedWalk(0.3f, 0.15f);  // one slab: t in [0.25, 0.5]
}

TEST(LightBuffer, WalkOfManyCellsIsBoundedAsOne) {
  checkBoundedWalk(0.3f, 0.4f);  // the two slabs beside the fragment, each under the bound
}

// The sector count where none is named: the paper's 72 for rooms of a few thousand occluders,
// more for large scenes, in steps of 72 that never shrink as the scene grows, bounded.
TEST(LightBuffer, DefaultSectorsGrowWithTheSceneAndStayBounded) {
  EXPECT_EQ(defaultSectors(0), 72);
  EXPECT_EQ(defaultSectors(391), 72);      // the cafeteria's occluders
  EXPECT_EQ(defaultSectors(2038), 72);     // the library's
  EXPECT_EQ(defaultSectors(7383), 144);    // the SPD balls
  EXPECT_EQ(defaultSectors(16384), 288);   // a level-6 Sierpinski tetrahedron
  EXPECT_EQ(defaultSectors(99029), 1440);  // the hotel room
  EXPECT_EQ(defaultSectors(std::size_t(1) << 40), 1440);
  int previous = 0;
  for (std::size_t n = 0; n < 2000000; n += 997) {
    const int s = defaultSectors(n);
    EXPECT_EQ(s % 72, 0) << n;
    EXPECT_GE(s, previous) << n;
    EXPECT_LE(s, 1440) << n;
    previous = s;
  }
}

}  // namespace
}  // namespace linea
