// The cell walk as the lighting pass's program for a scene without boxes whose polygons long
// along a light's axis are listed first compiles it (renderer.cpp, lightingVariant:
// LINEA_BOX_CELLS 0, LINEA_FIRST_CELLS 1; the hotel room's program). The rest of the C++ build
// compiles every kind; this unit has its own copy of the walk (shared_math.h gives each unit
// one) built with these defines, checked against every occluder's hidden interval subtracted in
// turn. (A program with LINEA_FIRST_CELLS 0, for cells that list nothing first, is checked
// against the reference in Renderer.EachMixOfOccluderKindsMatchesTheReference.)
#define LINEA_BOX_CELLS 0
#define LINEA_FIRST_CELLS 1

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "core/chebyshev.h"
#include "core/light_buffer.h"
#include "random_directions.h"
#include "random_scene.h"
#include "unbounded_visible.h"

namespace linea {
namespace {

using glm::vec2;
using glm::vec3;

// Fragments around random scenes' lights (the random scenes less their boxes, with quads half
// the light long added), shaded by this unit's walk and by brute force.
TEST(LightBufferPrograms, LongPolygonsWalkedFirstWithoutBoxesMatchBruteForce) {
  std::mt19937 rng(77);
  std::uniform_real_distribution<float> U(0.0f, 1.0f);
  const ChebFit fit = fitSpecularLobe(16.0f, {});
  long fragments = 0, shadowed = 0, listedFirst = 0, longPolygons = 0;
  for (int scene = 0; scene < 4; ++scene) {
    const test::RandomScene random = test::randomScene(rng);
    test::RandomScene s{random.a, random.b, {}};
    for (const GpuOccluder& o : random.occluders)
      if (shared::occluderKind(o) != shared::LINEA_OCCLUDER_BOX) s.occluders.push_back(o);
    for (int i = 0; i < 6; ++i) {
      const vec3 c = glm::mix(s.a, s.b, U(rng)) + vec3(test::randomUnit(rng)) * (1.5f * U(rng));
      const vec3 u = 0.25f * (s.b - s.a), v = vec3(test::randomUnit(rng)) * 0.3f;
      s.occluders.push_back(quadOccluder(c - u - v, c + u - v, c + u + v, c - u + v));
    }
    for (const GpuOccluder& o : s.occluders)
      longPolygons += test::axialLength(o, s.a, s.b) >= kLongAlongTheAxis;
    LightBuffers buffers;
    buffers.occluders = s.occluders;
    const int S = 24;
    const GpuLinearLight light =
        gpuLinearLight(s.a, s.b, vec3(1), appendLinearLightCells(buffers, s.a, s.b, S), S,
                       occluderScale(buffers.occluders));
    listedFirst += listsAnythingFirst(buffers, light.cells.x, S);
    const shared::ShadowBufferBinding bind(
        {&light, buffers.occluders.data(), buffers.cells.data(), buffers.entries.data()});
    for (int f = 0; f < 1000; ++f) {
      const vec3 P =
          glm::mix(s.a, s.b, -1.0f + 3.0f * U(rng)) + vec3(test::randomUnit(rng)) * (3.0f * U(rng));
      const vec3 N = glm::normalize(glm::normalize(glm::mix(s.a, s.b, U(rng)) - P) +
                                    0.8f * vec3(test::randomUnit(rng)));
      const vec3 R = vec3(test::randomUnit(rng));
      float t0, t1;
      vec3 O;
      shared::LightPlane lp;
      if (!test::fragmentLightPlane(P, N, s.a, s.b, t0, t1, O, lp)) continue;
      ++fragments;
      const test::BruteForceShading brute =
          test::shadeByBruteForce(P, N, R, s.a, s.b, s.occluders, fit, t0, t1, lp);
      shadowed += !brute.hides.empty();
      const glm::vec4 got = shared::linearLightShadowed(P, N, R, light, fit, true);
      ASSERT_EQ(got.w, 0.0f) << "within the walks' bound";
      ASSERT_EQ(got.x, brute.terms.x) << "scene " << scene << ", fragment " << f;
      ASSERT_EQ(got.y, brute.terms.y) << "scene " << scene << ", fragment " << f;
    }
  }
  EXPECT_GT(shadowed, fragments / 4);
  EXPECT_GT(longPolygons, 24) << "the scenes must have polygons long along the axis";
  EXPECT_EQ(listedFirst, 4) << "and every scene's cells list them first";
}

}  // namespace
}  // namespace linea
