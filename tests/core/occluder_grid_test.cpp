// The uniform occluder grid of Table II (src/core/occluder_grid) against brute force: the
// triangle-box test against point sampling, and the visible set found through the grid against
// testing every occluder, for every grid resolution the bench uses.
#include "core/occluder_grid.h"

#include <gtest/gtest.h>

#include <random>

#include "random_scene.h"
#include "unbounded_visible.h"

namespace linea {
namespace {

using glm::vec3;

// A triangle and a box overlap when some point of the triangle lies in the box: sample the
// triangle densely and compare (the sampling can miss a sliver, never invent an overlap).
TEST(OccluderGrid, TriangleBoxOverlapAgreesWithSampling) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> U(-1.0f, 1.0f);
  int overlaps = 0, disagreements = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const vec3 a(2 * U(rng), 2 * U(rng), 2 * U(rng)), b(2 * U(rng), 2 * U(rng), 2 * U(rng)),
        c(2 * U(rng), 2 * U(rng), 2 * U(rng));
    const vec3 lo(U(rng) - 0.3f, U(rng) - 0.3f, U(rng) - 0.3f);
    const vec3 hi = lo + vec3(0.6f);
    bool sampled = false;
    const int n = 60;
    for (int i = 0; i <= n && !sampled; ++i)
      for (int j = 0; i + j <= n && !sampled; ++j) {
        const vec3 p = a + (b - a) * (float(i) / n) + (c - a) * (float(j) / n);
        sampled = glm::all(glm::greaterThanEqual(p, lo)) && glm::all(glm::lessThanEqual(p, hi));
      }
    const bool sat = triangleOverlapsBox(a, b, c, lo, hi);
    EXPECT_TRUE(sat || !sampled) << "trial " << trial << ": a sampled point lies in the box";
    disagreements += sat != sampled;
    overlaps += sat;
  }
  EXPECT_GT(overlaps, 300);
  EXPECT_LT(disagreements, 30);  // slivers the sampling misses
}

TEST(OccluderGrid, ListsEveryOccluderOncePerVoxelOfItsBounds) {
  std::mt19937 rng(8);
  const test::RandomScene s = test::randomScene(rng);
  const OccluderGrid g = buildOccluderGrid(s.occluders, 10);
  ASSERT_EQ(g.first.size(), 1001u);
  EXPECT_EQ(g.first.back(), g.items.size());
  std::vector<int> seen(s.occluders.size(), 0);
  for (std::uint32_t i : g.items) ++seen[i];
  for (int k : seen) EXPECT_GE(k, 1);
}

// Through the grid, a fragment's visible pieces are those testing every occluder gives: the same
// intervals (the same occluders hide, subtracted in another order, in windows where a set
// fills), for resolutions 1 to 50.
TEST(OccluderGrid, VisibleSetsMatchBruteForce) {
  std::mt19937 rng(99);
  std::uniform_real_distribution<float> U(0.0f, 1.0f);
  long fragments = 0, shadowed = 0, manyPieces = 0, testedFine = 0, testedCoarse = 0;
  for (int scene = 0; scene < 4; ++scene) {
    const test::RandomScene s = test::randomScene(rng);
    std::vector<int> stamp(s.occluders.size(), 0);
    int pass = 0;
    for (int res : {1, 5, 25, 50}) {
      const OccluderGrid g = buildOccluderGrid(s.occluders, res);
      std::mt19937 frag(scene);
      for (int f = 0; f < 400; ++f) {
        const vec3 P = glm::mix(s.a, s.b, -1.0f + 3.0f * U(frag)) +
                       vec3(test::randomUnit(frag)) * (3.0f * U(frag));
        const vec3 N = glm::normalize(glm::normalize(glm::mix(s.a, s.b, U(frag)) - P) +
                                      0.8f * vec3(test::randomUnit(frag)));
        const GridShadow gs = gridShadow(g, s.occluders, P, N, s.a, s.b, stamp, ++pass);
        // Brute force.
        const vec3 Q = shared::liftOffLightLine(P, N, s.a, s.b);
        float t0, t1;
        if (!shared::tangentPlaneCut(Q, N, s.a, s.b, t0, t1)) {
          EXPECT_TRUE(gs.pieces.empty());
          continue;
        }
        const vec3 offset = shared::shadowOffset(Q, N, s.a, s.b);
        shared::LightPlane lp;
        if (!shared::lightPlaneFromShadow(Q, offset, s.a, s.b, t0, t1, lp)) continue;
        std::vector<glm::vec2> hidden;
        for (const auto& o : s.occluders) {
          const glm::vec2 h = shared::hiddenByOccluder(lp, o);
          if (h.x < h.y) hidden.push_back(h);
        }
        const std::vector<glm::vec2> pieces = test::subtractUnbounded(t0, t1, hidden);
        ++fragments;
        shadowed += pieces != std::vector<glm::vec2>{{t0, t1}};
        manyPieces += pieces.size() >= std::size_t(shared::LINEA_MAX_VISIBLE);
        ASSERT_FALSE(gs.overflowed);
        ASSERT_EQ(gs.pieces, pieces)
            << "scene " << scene << ", resolution " << res << ", fragment " << f;
        (res == 50 ? testedFine : testedCoarse) += res == 1 || res == 50 ? gs.tested : 0;
      }
    }
  }
  EXPECT_GT(fragments, 3000);
  EXPECT_GT(shadowed, 500);
  EXPECT_GT(manyPieces, 20) << "walks again after a set fills must be exercised";
  // A fine grid tests fewer occluders than one voxel holding all.
  EXPECT_LT(testedFine, testedCoarse);
}

}  // namespace
}  // namespace linea
