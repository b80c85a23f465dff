// Occluders of a scene: closed solids are recognised, and leaving out the faces of a solid that
// turn their back on a light changes no shadow (against every occluder kept, on random scenes
// of boxes and tetrahedra around a linear light and a point light).
#include "scene/occluders.h"

#include <gtest/gtest.h>

#include <random>

#include "core/chebyshev.h"
#include "core/shared_math.h"
#include "scene/shapes.h"

namespace linea {
namespace {

using glm::vec3;
using glm::vec4;

Mesh meshOf(const shapes::MeshData& d, const vec3& offset = vec3(0.0f), float scale = 1.0f) {
  Mesh m;
  for (const vec3& p : d.positions) m.positions.push_back(offset + scale * p);
  m.normals = d.normals;
  m.indices = d.indices;
  return m;
}

TEST(Occluders, ClosedSolidsAreRecognised) {
  EXPECT_TRUE(isOutwardClosedSolid(meshOf(shapes::box(vec3(1, 2, 3)))));
  EXPECT_TRUE(isOutwardClosedSolid(meshOf(shapes::sierpinskiTetrahedron(3))));
  Mesh open = meshOf(shapes::box(vec3(1)));
  open.indices.resize(open.indices.size() - 3);  // one triangle missing
  EXPECT_FALSE(isOutwardClosedSolid(open));
  Mesh inverted = meshOf(shapes::box(vec3(1)));
  for (std::size_t i = 0; i < inverted.indices.size(); i += 3)
    std::swap(inverted.indices[i + 1], inverted.indices[i + 2]);
  EXPECT_FALSE(isOutwardClosedSolid(inverted));  // wound inwards: a room seen from inside
  EXPECT_FALSE(isOutwardClosedSolid(meshOf(shapes::square())));
  Mesh doubled = meshOf(shapes::box(vec3(1)));  // two coincident boxes share every edge 4 times
  const auto n = std::uint32_t(doubled.positions.size());
  const auto indices = doubled.indices;
  doubled.positions.insert(doubled.positions.end(), doubled.positions.begin(),
                           doubled.positions.end());
  for (std::uint32_t i : indices) doubled.indices.push_back(i + n);
  EXPECT_FALSE(isOutwardClosedSolid(doubled));
}

TEST(Occluders, BackFacesOfSolidsChangeNoShadow) {
  std::mt19937 rng(31);
  std::uniform_real_distribution<float> U(0.0f, 1.0f);
  const ChebFit fit = fitSpecularLobe(20.0f, {});
  long compared = 0, shadowed = 0;
  std::size_t kept = 0, all = 0;
  for (int trial = 0; trial < 6; ++trial) {
    Scene scene;
    scene.materials.push_back(Material{});
    for (int k = 0; k < 25; ++k) {
      const vec3 c(4.0f * U(rng) - 2.0f, 2.0f * U(rng), 4.0f * U(rng) - 2.0f);
      scene.meshes.push_back(k % 3 ? meshOf(shapes::box(vec3(0.1f + 0.3f * U(rng))), c)
                                   : meshOf(shapes::sierpinskiTetrahedron(2), c, 0.4f));
    }
    // Lights outside every solid: above the boxes, and one through the middle of the scene (it
    // may cross some boxes' bounds, which then keep all their faces).
    const vec3 a(-3.0f, 3.0f + U(rng), -1.0f + 2.0f * U(rng)), b(3.0f, 3.0f + U(rng), U(rng));
    const vec3 a2(-3.0f, 1.0f, 0.0f), b2(3.0f, 1.2f, 0.3f);
    const vec3 X(0.5f, 3.5f, 0.5f);
    LightBuffers full, culled;
    full.occluders = gatherOccluders(scene);
    culled.occluders = gatherOccluders(scene, &culled.solids);
    ASSERT_EQ(culled.solids.size(), scene.meshes.size());
    std::vector<GpuLinearLight> lf, lc;
    for (const auto& [p, q] : {std::pair{a, b}, std::pair{a2, b2}}) {
      lf.push_back(gpuLinearLight(p, q, vec3(1), appendLinearLightCells(full, p, q, 36), 36));
      lc.push_back(gpuLinearLight(p, q, vec3(1), appendLinearLightCells(culled, p, q, 36), 36));
    }
    lf.push_back(appendPointLightCells(full, X, vec3(0, -1, 0), 1e-4f, 36));
    lc.push_back(appendPointLightCells(culled, X, vec3(0, -1, 0), 1e-4f, 36));
    kept += culled.entries.size();
    all += full.entries.size();
    const GpuPointLight point{glm::vec4(X, 1), glm::vec4(1), glm::ivec4(2, 0, 0, 0)};
    for (int f = 0; f < 3000; ++f) {
      // Receivers on the solids' surfaces and on a floor.
      vec3 P, N;
      if (f % 2) {
        const Mesh& m = scene.meshes[std::size_t(f / 2) % scene.meshes.size()];
        const std::size_t t = std::size_t(U(rng) * float(m.indices.size() / 3)) * 3;
        const vec3 p0 = m.positions[m.indices[t]], p1 = m.positions[m.indices[t + 1]],
                   p2 = m.positions[m.indices[t + 2]];
        float u = U(rng), v = U(rng);
        if (u + v > 1.0f) u = 1.0f - u, v = 1.0f - v;
        P = p0 + u * (p1 - p0) + v * (p2 - p0);
        N = glm::normalize(glm::cross(p1 - p0, p2 - p0));
      } else {
        P = vec3(6.0f * U(rng) - 3.0f, -0.5f, 6.0f * U(rng) - 3.0f);
        N = vec3(0, 1, 0);
      }
      for (std::size_t l = 0; l < 2; ++l) {
        vec4 rf, rc;
        {
          const shared::ShadowBufferBinding bind(
              {lf.data(), full.occluders.data(), full.cells.data(), full.entries.data()});
          rf = shared::linearLightShadowed(P, N, N, lf[l], fit, true);
        }
        {
          const shared::ShadowBufferBinding bind(
              {lc.data(), culled.occluders.data(), culled.cells.data(), culled.entries.data()});
          rc = shared::linearLightShadowed(P, N, N, lc[l], fit, true);
        }
        if (rf.w > 0.0f || rc.w > 0.0f) continue;  // an overflowed set depends on the order
        ++compared;
        const vec4 unshadowed = shared::linearLightShadowed(P, N, N, lf[l], fit, false);
        shadowed += rf.x < 0.999f * unshadowed.x;
        ASSERT_NEAR(rc.x, rf.x, 1e-5f * (1.0f + unshadowed.x)) << "trial " << trial << " f " << f;
        ASSERT_NEAR(rc.y, rf.y, 1e-5f * (1.0f + unshadowed.y)) << "trial " << trial << " f " << f;
      }
      const vec3 O = shared::shadowOrigin(P, N, X, X);
      int tested = 0;
      bool vf, vc;
      {
        const shared::ShadowBufferBinding bind(
            {lf.data(), full.occluders.data(), full.cells.data(), full.entries.data()});
        vf = shared::pointLightVisible(O, point, tested);
      }
      {
        const shared::ShadowBufferBinding bind(
            {lc.data(), culled.occluders.data(), culled.cells.data(), culled.entries.data()});
        vc = shared::pointLightVisible(O, point, tested);
      }
      ASSERT_EQ(vc, vf) << "point light, trial " << trial << " f " << f;
    }
  }
  EXPECT_GT(compared, 20000);
  EXPECT_GT(shadowed, 2000);
  EXPECT_LT(double(kept), 0.8 * double(all));  // the back faces were left out
}

}  // namespace
}  // namespace linea
