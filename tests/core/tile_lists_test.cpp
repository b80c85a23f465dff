// Screen tiles' occluder lists (src/core/tile_lists) against brute force: on random scenes and
// random position images, every occluder that hides part of a fragment's light is in its tile's
// lists, and shading from the tile's lists is identical to shading from the fragment's own cells.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <iterator>
#include <limits>
#include <random>
#include <set>
#include <tuple>

#include <gtest/gtest.h>

#include "core/chebyshev.h"
#include "core/light_buffer.h"
#include "core/shared_math.h"
#include "core/tile_lists.h"
#include "random_directions.h"
#include "random_scene.h"

namespace linea {
namespace {

using glm::vec2;
using glm::vec3;
using glm::vec4;

vec3 randomUnit(std::mt19937& rng) {
  return vec3(test::randomUnit(rng));
}

// Positions as a G-buffer holds them (rows from the bottom, w = 0 where nothing was drawn): in
// each block of 4 x 4 pixels a small patch somewhere around the light, or one point, or every
// pixel anywhere (depth discontinuities, tiles around the axis); some pixels uncovered.
std::vector<vec4> randomPositions(std::mt19937& rng, const test::RandomScene& s, int w, int h) {
  std::uniform_real_distribution<float> U(0.0f, 1.0f);
  std::vector<vec4> image(std::size_t(w) * std::size_t(h), vec4(0.0f));
  for (int by = 0; by < h; by += 4) {
    for (int bx = 0; bx < w; bx += 4) {
      const float kind = U(rng);
      const vec3 centre =
          glm::mix(s.a, s.b, -1.0f + 3.0f * U(rng)) + randomUnit(rng) * (3.0f * U(rng));
      const vec3 du = randomUnit(rng) * 0.02f, dv = randomUnit(rng) * 0.02f;
      for (int y = by; y < std::min(h, by + 4); ++y)
        for (int x = bx; x < std::min(w, bx + 4); ++x) {
          if (U(rng) < 0.05f) continue;  // background
          // Anywhere; all at one point (the tightest bounds: the cone test must hold exactly);
          // a small patch.
          const vec3 p = kind < 0.2f ? glm::mix(s.a, s.b, -1.0f + 3.0f * U(rng)) +
                                           randomUnit(rng) * (3.0f * U(rng))
                         : kind < 0.4f ? centre
                                       : centre + float(x - bx) * du + float(y - by) * dv;
          image[std::size_t(y) * std::size_t(w) + std::size_t(x)] = vec4(p, 1.0f);
        }
    }
  }
  return image;
}

// What every fragment-light of the image needs of its tile's lists (buildTileLists over
// `buffers`, whose cells hold `lights`): each occluder that hides part of its light (brute force,
// hiddenByOccluder over all of them) is listed, and its shading from the tile's list is that of
// its own cells, bit for bit (past the walks' bound aside). Normals point roughly at the segment
// a-b.
struct TileCounts {
  long fragments = 0, hiding = 0, listed = 0, tested = 0, testedOwn = 0, overflowed = 0;
};
void printCounts(const TileCounts& n) {
  std::printf(
      "%ld fragment-lights, %ld shadowed, %ld overflowed; listed per tile %.1f; tested "
      "%.1f (own cells %.1f)\n",
      n.fragments, n.hiding, n.overflowed, double(n.listed) / double(n.fragments),
      double(n.tested) / double(n.fragments), double(n.testedOwn) / double(n.fragments));
}

void checkTiles(const std::vector<GpuOccluder>& occluders, const LightBuffers& buffers,
                const std::vector<GpuLinearLight>& lights,
                const std::vector<std::pair<vec3, vec3>>& segments, const std::vector<vec4>& image,
                int w, int h, int tileSize, vec3 sa, vec3 sb, std::mt19937& rng, TileCounts& n) {
  std::uniform_real_distribution<float> U(0.0f, 1.0f);
  const ChebFit fit = fitSpecularLobe(16.0f, {});
  const TileLists tiles =
      buildTileLists(buffers, lights, int(lights.size()), {image.data(), w, h}, tileSize);
  ASSERT_EQ(tiles.tilesX, (w + tileSize - 1) / tileSize);
  ASSERT_EQ(tiles.tilesY, (h + tileSize - 1) / tileSize);
  ASSERT_EQ(tiles.cells.size(), std::size_t(tiles.tilesX * tiles.tilesY) * lights.size());
  // The lighting pass's buffers: the light buffer's cells and entries, then the tiles'.
  std::vector<GpuCell> cells = buffers.cells;
  std::vector<GpuCellEntry> entries = buffers.entries;
  for (GpuCell c : tiles.cells) {
    ASSERT_LE(std::size_t(c.first) + c.count, tiles.entries.size());
    c.first += unsigned(buffers.entries.size());
    cells.push_back(c);
  }
  entries.insert(entries.end(), tiles.entries.begin(), tiles.entries.end());
  const shared::ShadowBufferBinding bind(
      {lights.data(), occluders.data(), cells.data(), entries.data()});
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const vec4 px = image[std::size_t(y) * std::size_t(w) + std::size_t(x)];
      if (px.w == 0.0f) continue;
      const vec3 P(px);
      const vec3 N =
          glm::normalize(glm::normalize(glm::mix(sa, sb, U(rng)) - P) + 0.8f * randomUnit(rng));
      const vec3 R = randomUnit(rng);
      for (std::size_t k = 0; k < lights.size(); ++k) {
        const auto& [a, b] = segments[k];
        float t0, t1;
        vec3 O;
        shared::LightPlane lp;
        if (!test::fragmentLightPlane(P, N, a, b, t0, t1, O, lp)) continue;
        ++n.fragments;
        std::set<unsigned> hides;
        for (std::size_t i = 0; i < occluders.size(); ++i) {
          const vec2 hidden = shared::hiddenByOccluder(lp, occluders[i]);
          if (hidden.x < hidden.y && hidden.y > t0 && hidden.x < t1) hides.insert(unsigned(i));
        }
        n.hiding += !hides.empty();
        const std::size_t cell = tiles.cellOf(x / tileSize, y / tileSize, int(k));
        std::set<unsigned> inList;
        const GpuCell c = tiles.cells[cell];
        for (unsigned e = c.first; e < c.first + c.count; ++e) {
          inList.insert(tiles.entries[e].occluder & shared::LINEA_ENTRY_INDEX);
          if (e > c.first) {
            ASSERT_LE(tiles.entries[e - 1].axisDistance, tiles.entries[e].axisDistance);
          }
        }
        n.listed += c.count;
        for (unsigned i : hides)
          ASSERT_TRUE(inList.count(i))
              << "occluder " << i << " missed for light " << k << " at pixel " << x << "," << y;
        const vec4 own = shared::linearLightShadowed(P, N, R, lights[k], fit, true);
        const vec4 got = shared::linearLightShadowedIn(P, N, R, lights[k], fit, true,
                                                       int(buffers.cells.size() + cell), -1);
        n.tested += long(got.z);
        n.testedOwn += long(own.z);
        // Past the walks' bound a set keeps what the order of its cuts leaves (types.glsl).
        if (std::fmod(own.w, 2.0f) > 0.5f || std::fmod(got.w, 2.0f) > 0.5f) {
          ++n.overflowed;
          continue;
        }
        ASSERT_EQ(got.w, own.w) << "truncation differs at " << x << "," << y;
        ASSERT_EQ(got.x, own.x) << "light " << k << " at " << x << "," << y;
        ASSERT_EQ(got.y, own.y) << "light " << k << " at " << x << "," << y;
      }
    }
  }
}

// A unit light at the origin (scene % 4 == 0) or 10^2, 10^3, 10^4 from it, pointing anywhere.
std::pair<vec3, vec3> unitLightFarOut(std::mt19937& rng, int scene) {
  const vec3 offset =
      randomUnit(rng) * (scene % 4 == 0 ? 0.0f : std::pow(10.0f, float(scene % 4) + 1.0f));
  return {offset, offset + randomUnit(rng)};
}

// The 4 x 4 block of pixels from (bx, by) of a w-wide image: a patch spanned by du and dv from
// `even` at pixels whose x + y is even, from `odd` at the others (two depths where they differ).
void fillPatch(std::vector<vec4>& image, int w, int bx, int by, vec3 even, vec3 odd, vec3 du,
               vec3 dv) {
  for (int y = by; y < by + 4; ++y)
    for (int x = bx; x < bx + 4; ++x)
      image[std::size_t(y) * std::size_t(w) + std::size_t(x)] =
          vec4(((x + y) % 2 ? odd : even) + float(x - bx) * du + float(y - by) * dv, 1.0f);
}

// checkTiles for the occluders lit by the one light a-b (72 sectors), in 4-pixel tiles.
void checkOneLight(const std::vector<GpuOccluder>& occluders, const std::vector<vec4>& image, int w,
                   int h, vec3 a, vec3 b, std::mt19937& rng, TileCounts& counts) {
  LightBuffers buffers;
  buffers.occluders = occluders;
  const std::vector<GpuLinearLight> lights = {
      gpuLinearLight(a, b, vec3(1), appendLinearLightCells(buffers, a, b, 72), 72)};
  checkTiles(occluders, buffers, lights, {{a, b}}, image, w, h, 4, a, b, rng, counts);
}

TEST(TileLists, ListEveryOccluderThatHidesAndShadeAsTheFragmentsOwnCells) {
  std::mt19937 rng(77);
  std::uniform_real_distribution<float> U(0.0f, 1.0f);
  const int sectorCounts[] = {1, 8, 72};
  const int w = 37, h = 29;  // not a multiple of any tile size
  TileCounts counts;
  for (int scene = 0; scene < 8; ++scene) {
    test::RandomScene s = test::randomScene(rng);
    // Boxes whose edges are a little off orthogonal, as boxOf accepts them from a mesh: a
    // parallelepiped, wider along an edge than that edge alone.
    for (int i = 0; i < 5; ++i) {
      const vec3 c = glm::mix(s.a, s.b, -0.5f + 2.0f * U(rng)) + randomUnit(rng) * (2.0f * U(rng));
      const vec3 x = randomUnit(rng);
      const vec3 y = glm::normalize(glm::cross(x, randomUnit(rng)));
      const vec3 e0 = x * (0.05f + 0.4f * U(rng)), e1 = (y + 0.05f * x) * (0.05f + 0.4f * U(rng));
      s.occluders.push_back(
          boxOccluder(c, e0, e1, glm::normalize(glm::cross(e0, e1)) * (0.02f + 0.3f * U(rng))));
    }
    // And boxes along the world's axes, some of them negated (as a room's furniture mostly is:
    // the lists take such a box's extents along its axes apart).
    for (int i = 0; i < 5; ++i) {
      const vec3 c = glm::mix(s.a, s.b, -0.5f + 2.0f * U(rng)) + randomUnit(rng) * (2.0f * U(rng));
      const int j = i % 3;
      vec3 x(0.0f), y(0.0f);
      x[j] = i % 2 ? -1.0f : 1.0f;
      y[(j + 1) % 3] = i < 3 ? 1.0f : -1.0f;
      const vec3 e0 = x * (0.05f + 0.4f * U(rng)), e1 = y * (0.05f + 0.4f * U(rng));
      s.occluders.push_back(
          boxOccluder(c, e0, e1, glm::normalize(glm::cross(e0, e1)) * (0.02f + 0.3f * U(rng))));
    }
    LightBuffers buffers;
    buffers.occluders = s.occluders;
    // The scene's light at each sector count, and a second light across it (so that a mix-up
    // of the lights' lists shows).
    std::vector<GpuLinearLight> lights;
    std::vector<std::pair<vec3, vec3>> segments;
    // Each with an end slab width of its own (endSlabWidth's range): the lists gather the
    // light's cells by its record's width.
    const float endSlabs[] = {1.0f / 64.0f, 2.0f, 1.0f / 8.0f, kDefaultEndSlab};
    for (std::size_t k = 0; k < std::size(sectorCounts); ++k) {
      const int S = sectorCounts[k];
      const float endSlab = endSlabs[k % std::size(endSlabs)];
      lights.push_back(gpuLinearLight(s.a, s.b, vec3(1),
                                      appendLinearLightCells(buffers, s.a, s.b, S, endSlab), S,
                                      std::numeric_limits<float>::infinity(), endSlab));
      segments.emplace_back(s.a, s.b);
    }
    const vec3 mid = 0.5f * (s.a + s.b), across = 0.5f * glm::length(s.b - s.a) * randomUnit(rng);
    lights.push_back(gpuLinearLight(mid - across, mid + across, vec3(1),
                                    appendLinearLightCells(buffers, mid - across, mid + across, 72),
                                    72));
    segments.emplace_back(mid - across, mid + across);
    const std::vector<vec4> image = randomPositions(rng, s, w, h);
    // Groups of 4 x 4 tiles, of 2 x 2, and of one (16: the cells walked per tile), their cone
    // tests made for the group's tiles at once (tilesWithinCone); and of up to 8 x 8 (2): the
    // cone tests of a group of more than 32 tiles are made tile by tile (withinCone).
    const int tileSizes[] = {4, 8, 16, 2};
    const int tileSize = tileSizes[scene % 4];
    checkTiles(s.occluders, buffers, lights, segments, image, w, h, tileSize, s.a, s.b, rng,
               counts);
  }
  printCounts(counts);
  EXPECT_GT(counts.hiding, counts.fragments / 4);
  EXPECT_LT(counts.overflowed, counts.fragments / 100);
}

// One light a-b and what it shadows: a position image (as checkTiles takes it) and occluders.
struct LightScene {
  vec3 a, b;
  std::vector<vec4> image;
  std::vector<GpuOccluder> occluders;
};

// `scenes` scenes of w x h pixels, each made by make(rng, scene, s) (its image cleared, its light
// and occluders make's) and checked by checkOneLight; then at least 1 / hidingShare of the
// fragment-lights shadowed and under 1% past the walks' bound.
template <class Make>
void checkLightScenes(std::uint32_t seed, int scenes, int w, int h, long hidingShare, Make make) {
  std::mt19937 rng(seed);
  TileCounts counts;
  for (int scene = 0; scene < scenes; ++scene) {
    LightScene s;
    s.image.assign(std::size_t(w) * std::size_t(h), vec4(0.0f));
    make(rng, scene, s);
    checkOneLight(s.occluders, s.image, w, h, s.a, s.b, rng, counts);
  }
  printCounts(counts);
  EXPECT_GT(counts.hiding, counts.fragments / hidingShare);
  EXPECT_LT(counts.overflowed, counts.fragments / 100);
}

// Fragments beyond an end of the light (where the tiles' cone test has a near side:
// groupTriangleFloor, TileCone::reachLo), with small spheres on the segments from the light's
// nearer end to them, some of them almost at the fragment, and the scene moved far from the
// origin: every sphere that hides anything is listed, and the shading is each pixel's own.
TEST(TileLists, NearSidesBeyondTheLightsEndsKeepWhatHides) {
  const int w = 24, h = 16;
  checkLightScenes(31, 8, w, h, 4, [&](std::mt19937& rng, int scene, LightScene& s) {
    std::uniform_real_distribution<float> U(0.0f, 1.0f);
    std::tie(s.a, s.b) = unitLightFarOut(rng, scene);
    const vec3 a = s.a, axis = s.b - s.a;
    // Each 4 x 4 block a small patch past B (or before A), from just past the end to five
    // lengths beyond, up to three lengths from the axis.
    for (int by = 0; by < h; by += 4)
      for (int bx = 0; bx < w; bx += 4) {
        const bool pastB = U(rng) < 0.5f;
        const float t = pastB ? 1.05f + 5.0f * U(rng) : -0.05f - 5.0f * U(rng);
        vec3 across = glm::normalize(glm::cross(axis, randomUnit(rng)));
        const vec3 centre = a + t * axis + across * (0.1f + 3.0f * U(rng));
        const vec3 du = randomUnit(rng) * 0.03f, dv = randomUnit(rng) * 0.03f;
        fillPatch(s.image, w, bx, by, centre, centre, du, dv);
      }
    // Spheres on segments from points of the light near its nearer end to the pixels, from a
    // tenth of the way to nearly all of it.
    for (int i = 0; i < 120; ++i) {
      const vec3 P(s.image[std::size_t(rng() % s.image.size())]);
      const bool pastB = glm::dot(P - a, axis) > 0.0f;
      const vec3 X = a + (pastB ? 1.0f - 0.3f * U(rng) : 0.3f * U(rng)) * axis;
      const float f = i % 3 == 0 ? 0.9f + 0.099f * U(rng) : 0.1f + 0.8f * U(rng);
      s.occluders.push_back(sphereOccluder(X + f * (P - X), 0.003f + 0.02f * U(rng)));
    }
  });
}

// Spheres that graze the light plane through the axis and a pixel's P, within a hair either side
// (hair(P, f) at most, f the point's place between the light and P), at points of its light
// triangle; the fragment's apex O lies off P (the lift and the shadow offset), so its plane
// turns a little from P's and cuts some of them. Pixels in patches at two depths per tile (a
// tile's wedge wider than a pixel's plane), from nearest to nearest + spread from the axis, in a
// 16 x 16 image.
template <class Hair>
void grazingSpheres(std::mt19937& rng, LightScene& s, float nearest, float spread, Hair hair) {
  std::uniform_real_distribution<float> U(0.0f, 1.0f);
  const int w = 16, h = 16;
  const vec3 a = s.a, axis = s.b - s.a;
  for (int by = 0; by < h; by += 4)
    for (int bx = 0; bx < w; bx += 4) {
      vec3 centre[2];
      for (vec3& c : centre)
        c = a + (-0.5f + 2.0f * U(rng)) * axis +
            glm::normalize(glm::cross(axis, randomUnit(rng))) * (nearest + spread * U(rng));
      const vec3 du = randomUnit(rng) * 0.02f, dv = randomUnit(rng) * 0.02f;
      fillPatch(s.image, w, bx, by, centre[0], centre[1], du, dv);
    }
  for (int i = 0; i < 200; ++i) {
    const vec3 P(s.image[std::size_t(rng() % s.image.size())]);
    const vec3 X = a + U(rng) * axis;
    const float f = 0.1f + 0.9f * U(rng);
    const vec3 n = glm::normalize(glm::cross(axis, P - a));
    const float r = 0.001f + 0.01f * U(rng);
    const float off = (-1.0f + 2.0f * U(rng)) * hair(P, f);
    s.occluders.push_back(sphereOccluder(X + f * (P - X) + (i % 2 ? n : -n) * (r + off), r));
  }
}

// Each pixel's own cone and light plane (the last of a tile's tests) against spheres within
// 2e-5 of the scene's scale of its plane, scenes up to 10^4 from the origin: every sphere that
// hides anything is listed, and the shading is each pixel's own. Fails with the plane's slack 0.
TEST(TileLists, WhatGrazesAPixelsLightPlaneIsKept) {
  checkLightScenes(57, 8, 16, 16, 4, [](std::mt19937& rng, int scene, LightScene& s) {
    std::tie(s.a, s.b) = unitLightFarOut(rng, scene);
    grazingSpheres(rng, s, 0.2f, 2.0f, [](vec3 P, float) {
      return 2e-5f * (1.0f + std::max({std::abs(P.x), std::abs(P.y), std::abs(P.z)}));
    });
  });
}

// The same for a short light seen from afar, where the shadow offset rather than the clearance
// sets the pad: spheres within 1.2 times the offset's turn of each pixel's plane. Fails with the
// plane's slack at the wedge's alone, a tenth of it, or the pixel's axial spread left out.
TEST(TileLists, WhatGrazesAPixelsLightPlaneFarFromAShortLightIsKept) {
  checkLightScenes(93, 16, 16, 16, 8, [](std::mt19937& rng, int scene, LightScene& s) {
    std::tie(s.a, s.b) = unitLightFarOut(rng, scene % 4 < 2 ? 0 : scene);
    s.b = s.a + (s.b - s.a) * (scene % 2 ? 0.02f : 0.2f);
    const vec3 mid = 0.5f * (s.a + s.b);
    // The shadow offset's length (shadowOffset's scale times the bias), scaled by f.
    grazingSpheres(rng, s, 0.05f, 3.0f, [mid](vec3 P, float f) {
      return 1.2f * f * 1e-5f *
             (std::max({std::abs(P.x), std::abs(P.y), std::abs(P.z)}) + glm::length(mid - P));
    });
  });
}

// Pixels near the light's axis beyond its ends (3e-4 to 3e-2 of its length from it, some lifted
// off the line), small spheres between them and the light near its ends and middle: every
// sphere that hides anything is listed, and the shading is each pixel's own. (A helper's probe:
// it found the light plane's frame tilted there, lightPlaneFromShadow, which made spheres
// beyond the axis hide the whole light from some pixels, and so the tiles' walk differ from
// the pixel's own, which passed those spheres by.)
TEST(TileLists, PixelsNearTheAxisBeyondAnEndShadeAsTheirOwnCells) {
  const int w = 16, h = 16;
  checkLightScenes(92, 16, w, h, 8, [&](std::mt19937& rng, int scene, LightScene& s) {
    std::uniform_real_distribution<float> U(0.0f, 1.0f);
    std::tie(s.a, s.b) = unitLightFarOut(rng, scene % 8 < 4 ? 0 : scene);
    const vec3 a = s.a, axis = s.b - s.a;
    for (int by = 0; by < h; by += 4)
      for (int bx = 0; bx < w; bx += 4) {
        const float t = scene % 2 ? 1.02f + 2.0f * U(rng) : -0.03f - 2.0f * U(rng);
        for (int y = by; y < by + 4; ++y)
          for (int x = bx; x < bx + 4; ++x) {
            const float d =
                std::pow(10.0f, -3.5f + 2.0f * U(rng)) *
                (1.0f + std::max({std::abs(a.x), std::abs(a.y), std::abs(a.z)}) * 1e-3f);
            const vec3 radial = glm::normalize(glm::cross(axis, randomUnit(rng)));
            s.image[std::size_t(y) * std::size_t(w) + std::size_t(x)] =
                vec4(a + (t + 0.01f * U(rng)) * axis + radial * d, 1.0f);
          }
      }
    for (int i = 0; i < 200; ++i) {
      const vec3 P(s.image[std::size_t(rng() % s.image.size())]);
      const float tx = i % 3 == 0 ? 0.0f : (i % 3 == 1 ? 1.0f : U(rng));
      const vec3 X = a + tx * axis;
      const float f = 0.5f + 0.5f * U(rng);
      const vec3 C = X + f * (P - X);
      const float dist = glm::length(glm::cross(P - a, glm::normalize(axis)));
      s.occluders.push_back(sphereOccluder(C, std::max(1e-7f, dist * (0.01f + 0.2f * U(rng)))));
    }
  });
}

// Parallelograms whose first three corners lie well off each pixel's light plane and whose fourth
// crosses it inside the pixel's light triangle (pixels on patches in planes through the axis):
// the plane test reads a quad's fourth corner.
TEST(TileLists, AQuadsFourthCornerAcrossAPixelsLightPlaneIsKept) {
  const int w = 16, h = 16;
  checkLightScenes(91, 8, w, h, 4, [&](std::mt19937& rng, int scene, LightScene& s) {
    std::uniform_real_distribution<float> U(0.0f, 1.0f);
    std::tie(s.a, s.b) = unitLightFarOut(rng, scene);
    const vec3 a = s.a, axis = s.b - s.a, u = glm::normalize(axis);
    for (int by = 0; by < h; by += 4)
      for (int bx = 0; bx < w; bx += 4) {
        const vec3 radial = glm::normalize(glm::cross(axis, randomUnit(rng)));
        const vec3 c = a + (-0.5f + 2.0f * U(rng)) * axis + radial * (0.3f + 2.0f * U(rng));
        fillPatch(s.image, w, bx, by, c, c, u * 0.03f, radial * 0.03f);
      }
    for (int i = 0; i < 100; ++i) {
      const vec3 P(s.image[std::size_t(rng() % s.image.size())]);
      const vec3 X = a + U(rng) * axis;
      const vec3 T = X + (0.2f + 0.6f * U(rng)) * (P - X);
      const vec3 n = (i % 2 ? -1.0f : 1.0f) * glm::normalize(glm::cross(axis, P - a));
      const vec3 radial = glm::normalize(P - X);
      const float side = 0.02f + 0.05f * U(rng), lift = 0.005f + 0.01f * U(rng);
      // v3 below the plane by lift, the others above it by as much: a parallelogram v0 v1 v2 v3.
      const vec3 v3 = T - n * lift;
      const vec3 p = u * side + n * (2.0f * lift), q = radial * side + n * (2.0f * lift);
      s.occluders.push_back(quadOccluder(v3 + p, v3 + p + q, v3 + q, v3));
    }
  });
}

// With the G-buffer's normals, a tile whose pixels lie on a triangle's plane, facing the light
// above it, does not list that triangle (a floor's); the shading is still that of each pixel's
// own cells, bit for bit. Pixels whose normals face away (their shadow origins below the
// floor) keep it, as do tiles given no normals, and boxes (a table whose top pixels lie on) stay.
// A floor of 2 (half-size) by 2 triangles: is it left out of the tiles on it (expected when not
// too large for the fragment's rounding near O to be certain), and is the shading exact.
void checkSurfaceLeftOut(float half, bool leftOut) {
  const ChebFit fit = fitSpecularLobe(16.0f, {});
  LightBuffers buffers;
  const vec3 f[4] = {{-half, 0, -half}, {half, 0, -half}, {half, 0, half}, {-half, 0, half}};
  buffers.occluders.push_back(triangleOccluder(f[0], f[2], f[1]));
  buffers.occluders.push_back(triangleOccluder(f[0], f[3], f[2]));
  // A table top whose top face the right half of the image lies on, and a card above the floor.
  buffers.occluders.push_back(boxOccluder({2.0f, 0.5f, 0}, {1.5f, 0, 0}, {0, 0.5f, 0}, {0, 0, 2}));
  buffers.occluders.push_back(triangleOccluder({-1, 1, -0.5f}, {-0.5f, 1, 0.5f}, {-1.5f, 1, 0.5f}));
  const vec3 a(-2, 2.5f, 0), b(2, 2.6f, 0.5f);
  const std::vector<GpuLinearLight> lights = {
      gpuLinearLight(a, b, vec3(1), appendLinearLightCells(buffers, a, b, 72), 72)};
  const int w = 32, h = 24;
  std::vector<vec4> positions(std::size_t(w) * h), up(positions.size()), down(positions.size());
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const float px = -3.5f + 7.0f * float(x) / float(w - 1),
                  pz = -2.0f + 4.0f * float(y) / float(h - 1);
      const float py = px >= 0.75f ? 1.0f : 0.0f;  // on the table's top, else on the floor
      const std::size_t k = std::size_t(y) * w + std::size_t(x);
      positions[k] = vec4(px, py, pz, 1.0f);
      up[k] = vec4(0, 1, 0, 0);
      down[k] = vec4(0, -1, 0, 0);
    }
  auto listsSurface = [&](const TileLists& tiles, int tx, int ty) {
    const GpuCell c = tiles.cells[tiles.cellOf(tx, ty, 0)];
    bool floor = false, table = false;
    for (unsigned e = c.first; e < c.first + c.count; ++e) {
      const unsigned o = tiles.entries[e].occluder & shared::LINEA_ENTRY_INDEX;
      floor = floor || o <= 1;
      table = table || o == 2;
    }
    return std::make_pair(floor, table);
  };
  const TileLists plain = buildTileLists(buffers, lights, 1, {positions.data(), w, h}, 4);
  const TileLists facingUp =
      buildTileLists(buffers, lights, 1, {positions.data(), w, h, up.data()}, 4);
  const TileLists facingDown =
      buildTileLists(buffers, lights, 1, {positions.data(), w, h, down.data()}, 4);
  int floorTiles = 0, tableTiles = 0;
  for (int ty = 0; ty < facingUp.tilesY; ++ty)
    for (int tx = 0; tx < facingUp.tilesX; ++tx) {
      const bool onTable = (tx * 4) * 7.0f / float(w - 1) - 3.5f >= 0.75f;
      const bool onFloor = (tx * 4 + 3) * 7.0f / float(w - 1) - 3.5f < 0.75f;
      if (onFloor && !onTable) {
        ++floorTiles;
        EXPECT_TRUE(listsSurface(plain, tx, ty).first) << tx << "," << ty;
        EXPECT_EQ(listsSurface(facingUp, tx, ty).first, !leftOut) << tx << "," << ty;
        EXPECT_TRUE(listsSurface(facingDown, tx, ty).first) << tx << "," << ty;
      }
      if (onTable && !onFloor) {
        ++tableTiles;
        EXPECT_TRUE(listsSurface(plain, tx, ty).second) << tx << "," << ty;
        EXPECT_TRUE(listsSurface(facingDown, tx, ty).second) << tx << "," << ty;
      }
    }
  EXPECT_GT(floorTiles, 10);
  EXPECT_GT(tableTiles, 10);
  // The shading from the lists left without the surface is each pixel's own.
  std::vector<GpuCell> cells = buffers.cells;
  std::vector<GpuCellEntry> entries = buffers.entries;
  for (GpuCell c : facingUp.cells) {
    c.first += unsigned(buffers.entries.size());
    cells.push_back(c);
  }
  entries.insert(entries.end(), facingUp.entries.begin(), facingUp.entries.end());
  const shared::ShadowBufferBinding bind(
      {lights.data(), buffers.occluders.data(), cells.data(), entries.data()});
  int shadowed = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const vec3 P(positions[std::size_t(y) * w + std::size_t(x)]);
      const vec3 N(0, 1, 0), R = glm::normalize(vec3(0.3f, 1, 0.2f));
      const std::size_t cell = facingUp.cellOf(x / 4, y / 4, 0);
      const vec4 own = shared::linearLightShadowed(P, N, R, lights[0], fit, true);
      const vec4 open = shared::linearLightShadowed(P, N, R, lights[0], fit, false);
      const vec4 got = shared::linearLightShadowedIn(P, N, R, lights[0], fit, true,
                                                     int(buffers.cells.size() + cell), -1);
      shadowed += own.x < 0.99f * open.x;
      ASSERT_EQ(got.x, own.x) << x << "," << y << ", floor " << half;
      ASSERT_EQ(got.y, own.y) << x << "," << y << ", floor " << half;
    }
  EXPECT_GT(shadowed, 20) << "the card and the table must shadow the floor";
}

TEST(TileLists, TheSurfaceATilesPixelsLieOnIsLeftOut) {
  checkSurfaceLeftOut(6.0f, true);
  // A floor of a kilometre: its far corners' rounding near O is beyond what the bias clears
  // (a review found own-cell walks shadowed by such a floor, through rounding, where the tile
  // had left it out): kept, and the shading exact.
  checkSurfaceLeftOut(1000.0f, false);
}

// The cone tests of a group's tiles made at once (tilesWithinCone, eight tiles to a lane) give
// the lists that each tile's own cone test (withinCone) gives, bit for bit: the same float
// operations in the same order. (The test above would pass a lane test looser than the tile's
// own; this one fails it.)
TEST(TileLists, TheGroupsLanesListWhatEachTilesOwnConeTestLists) {
  std::mt19937 rng(31);
  const int w = 37, h = 29;
  std::size_t entries = 0;
  for (int scene = 0; scene < 6; ++scene) {
    const test::RandomScene s = test::randomScene(rng);
    LightBuffers buffers;
    buffers.occluders = s.occluders;
    const int S = scene % 2 ? 72 : 8;
    const std::vector<GpuLinearLight> lights = {
        gpuLinearLight(s.a, s.b, vec3(1), appendLinearLightCells(buffers, s.a, s.b, S), S)};
    const std::vector<vec4> image = randomPositions(rng, s, w, h);
    for (const int tileSize : {4, 8, 16}) {
      TileLists lanes, own;
      buildTileLists(buffers, lights, 1, {image.data(), w, h}, tileSize, lanes);
      buildTileLists(buffers, lights, 1, {image.data(), w, h}, tileSize, own, /*laneTiles=*/0);
      ASSERT_EQ(lanes.cells.size(), own.cells.size());
      for (std::size_t i = 0; i < own.cells.size(); ++i) {
        EXPECT_EQ(lanes.cells[i].first, own.cells[i].first) << "cell " << i;
        EXPECT_EQ(lanes.cells[i].count, own.cells[i].count) << "cell " << i;
      }
      ASSERT_EQ(lanes.entries.size(), own.entries.size());
      EXPECT_EQ(std::memcmp(lanes.entries.data(), own.entries.data(),
                            own.entries.size() * sizeof(GpuCellEntry)),
                0);
      entries += own.entries.size();
    }
  }
  EXPECT_GT(entries, 1000u);  // the lists hold something to compare
}

TEST(TileLists, EmptyTilesListNothingAndTheGridCoversTheImage) {
  std::mt19937 rng(5);
  const test::RandomScene s = test::randomScene(rng);
  LightBuffers buffers;
  buffers.occluders = s.occluders;
  const std::vector<GpuLinearLight> lights = {
      gpuLinearLight(s.a, s.b, vec3(1), appendLinearLightCells(buffers, s.a, s.b, 72), 72)};
  const std::vector<vec4> nothing(10 * 7, vec4(0.0f));
  const TileLists tiles = buildTileLists(buffers, lights, 1, {nothing.data(), 10, 7}, 4);
  EXPECT_EQ(tiles.tilesX, 3);
  EXPECT_EQ(tiles.tilesY, 2);
  ASSERT_EQ(tiles.cells.size(), 6u);
  for (const GpuCell& c : tiles.cells) EXPECT_EQ(c.count, 0u);
  EXPECT_TRUE(tiles.entries.empty());
  // No linear light: no cells at all.
  EXPECT_TRUE(buildTileLists(buffers, lights, 0, {nothing.data(), 10, 7}, 4).cells.empty());
}

// The tiles' cone tests bound each fragment's (outsideLightTriangle, light_buffer.glsl): for
// every apex tO in [tOLo, tOHi] and every visible span [lo, hi] within [0, 1], the group's reach
// is at least the fragment's (lightTriangleReach) and its near side's weight, where positive, at
// most the fragment's (lightTriangleFloor), to float rounding, far below the slack the tests add.
TEST(TileLists, TheGroupsConeBoundsEachFragmentsCone) {
  std::mt19937 rng(12);
  std::uniform_real_distribution<float> U(0.0f, 1.0f);
  int floors = 0;
  for (int trial = 0; trial < 200000; ++trial) {
    // Apexes beyond either end, around it or within the light; extents anywhere near.
    const float where = U(rng);
    const float base = where < 0.4f   ? 1.0f + 4.0f * U(rng)
                       : where < 0.8f ? -4.0f * U(rng)
                                      : -0.5f + 2.0f * U(rng);
    const float tOLo = base, tOHi = base + 0.3f * U(rng) * U(rng);
    const float tO = tOLo + (tOHi - tOLo) * U(rng);
    float lo = U(rng), hi = U(rng);
    if (lo > hi) std::swap(lo, hi);
    if (trial % 4 == 0) lo = 0.0f, hi = 1.0f;
    float ta = -5.0f + 11.0f * U(rng), tb = ta + 2.0f * U(rng) * U(rng);
    const shared::LightCone cone = shared::lightConeOf(tO, lo, hi);
    const float reach = shared::lightTriangleReach(cone, ta, tb);
    const float groupReach = shared::groupTriangleReach(tOLo, tOHi, 0.0f, 1.0f, ta, tb);
    // (Where the apex lies within [0, 1] but beyond the span's end, the fragment's bound is 1
    // past its apex, looser than its triangle, which the group's follows.)
    if ((tO >= lo && tO <= hi) || tO > 1.0f || tO < 0.0f) {
      ASSERT_GE(groupReach, reach - 1e-5f * (1.0f + reach))
          << "tO " << tO << " in [" << tOLo << ", " << tOHi << "], span [" << lo << ", " << hi
          << "], extent [" << ta << ", " << tb << "]";
    }
    const float floor = shared::lightTriangleFloor(cone, ta, tb);
    const float groupFloor = shared::groupTriangleFloor(tOLo, tOHi, ta, tb);
    // Where it is positive (a weight of 0 or less rules nothing out).
    if (groupFloor > 0.0f) {
      ASSERT_LE(groupFloor, floor + 1e-5f * (1.0f + std::abs(floor)))
          << "tO " << tO << " in [" << tOLo << ", " << tOHi << "], span [" << lo << ", " << hi
          << "], extent [" << ta << ", " << tb << "]";
    }
    floors += groupFloor > 0.0f;
  }
  // The near side's bound is not vacuous: it is positive wherever an extent lies between the
  // light and every apex.
  EXPECT_GT(floors, 20000);
}

TEST(TileLists, DefaultTileSizeFollowsTheSectorsAndTheRasteriser) {
  EXPECT_EQ(defaultTileSize(1, true), kDefaultTileSize);
  EXPECT_EQ(defaultTileSize(72, true), kDefaultTileSize);
  EXPECT_EQ(defaultTileSize(144, true), 0);
  EXPECT_EQ(defaultTileSize(720, true), 0);
  // A GPU walks each pixel's own cells until a compute pass builds the lists.
  EXPECT_EQ(defaultTileSize(72, false), 0);
}

}  // namespace
}  // namespace linea
