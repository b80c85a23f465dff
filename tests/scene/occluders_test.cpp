// Occluders of a scene: closed solids are recognised, and leaving out the faces of a solid that
// turn their back on a light changes no shadow (against every occluder kept, on random scenes
// of boxes and tetrahedra around a linear light and a point light).
#include "scene/occluders.h"

#include <gtest/gtest.h>

#include <optional>
#include <random>

#include <glm/gtc/matrix_transform.hpp>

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

// The shading and the point light's visibility of a fragment against one set of buffers.
struct Shading {
  const LightBuffers& buffers;
  const std::vector<GpuLinearLight>& lights;
  vec4 linear(std::size_t l, const vec3& P, const vec3& N, const ChebFit& fit) const {
    const shared::ShadowBufferBinding bind(
        {lights.data(), buffers.occluders.data(), buffers.cells.data(), buffers.entries.data()});
    return shared::linearLightShadowed(P, N, N, lights[l], fit, true);
  }
  bool point(const vec3& O, const GpuPointLight& light) const {
    const shared::ShadowBufferBinding bind(
        {lights.data(), buffers.occluders.data(), buffers.cells.data(), buffers.entries.data()});
    int tested = 0;
    bool truncated = false;
    const bool visible = shared::pointLightVisible(O, light, tested, truncated);
    EXPECT_FALSE(truncated);
    return visible;
  }
};

// A receiver: on a random triangle of one of the scene's meshes (odd f), or on a floor below.
void randomReceiver(const Scene& scene, int f, std::mt19937& rng, vec3& P, vec3& N) {
  std::uniform_real_distribution<float> U(0.0f, 1.0f);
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

// A box mesh, turned any way, is recognised with its centre and edges; other solids are not.
TEST(Occluders, BoxesAreRecognised) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> U(0.0f, 1.0f);
  for (int k = 0; k < 50; ++k) {
    const vec3 h(0.01f + U(rng), 0.01f + U(rng), 0.01f + U(rng)), c(20.0f * U(rng) - 10.0f);
    const glm::mat3 turn(glm::rotate(glm::mat4(1.0f), 6.0f * U(rng),
                                     glm::normalize(vec3(U(rng), U(rng), U(rng)) + 0.01f)));
    Mesh m = meshOf(shapes::box(h));
    for (vec3& p : m.positions) p = c + turn * p;
    const std::optional<GpuOccluder> box = boxOf(m);
    ASSERT_TRUE(box.has_value()) << k;
    EXPECT_EQ(int(box->p0.w), shared::LINEA_OCCLUDER_BOX);
    EXPECT_LT(glm::length(vec3(box->p0) - c), 1e-5f * (10.0f + glm::length(h)));
    // Every corner of the mesh is a corner of the box.
    const vec3 e[3] = {vec3(box->p1), vec3(box->p2), shared::boxThirdEdge(*box)};
    for (const vec3& p : m.positions) {
      bool found = false;
      for (int i = 0; i < 8; ++i) {
        const vec3 q = vec3(box->p0) + (i & 1 ? e[0] : -e[0]) + (i & 2 ? e[1] : -e[1]) +
                       (i & 4 ? e[2] : -e[2]);
        found = found || glm::length(p - q) < 1e-5f * (10.0f + glm::length(h));
      }
      EXPECT_TRUE(found) << k;
    }
  }
  EXPECT_FALSE(boxOf(meshOf(shapes::sierpinskiTetrahedron(1))).has_value());
  Mesh sheared = meshOf(shapes::box(vec3(1.0f)));
  for (vec3& p : sheared.positions) p.x += 0.3f * p.y;
  EXPECT_FALSE(boxOf(sheared).has_value()) << "a parallelepiped is not a box";
  Mesh inverted = meshOf(shapes::box(vec3(1)));
  for (std::size_t i = 0; i < inverted.indices.size(); i += 3)
    std::swap(inverted.indices[i + 1], inverted.indices[i + 2]);
  EXPECT_FALSE(boxOf(inverted).has_value()) << "a box seen from inside (a room)";
  Scene scene;
  scene.materials.push_back(Material{});
  scene.meshes.push_back(meshOf(shapes::box(vec3(1))));
  scene.meshes.push_back(meshOf(shapes::sierpinskiTetrahedron(1)));
  EXPECT_EQ(gatherOccluders(scene, nullptr, true).size(), 1u + 4u);
  EXPECT_EQ(gatherOccluders(scene).size(), 12u + 4u);
}

// occluderCount counts what gatherOccluders gathers with boxes, without gathering: a box mesh
// once, a sphere once, every other mesh's triangles but those with no area, and nothing of a
// mesh that casts no shadow.
TEST(Occluders, TheirCountIsWhatIsGathered) {
  Scene scene;
  scene.materials.push_back(Material{});
  scene.meshes.push_back(meshOf(shapes::box(vec3(1))));
  scene.meshes.push_back(meshOf(shapes::box(vec3(0.5f)), vec3(3.0f)));
  scene.meshes.push_back(meshOf(shapes::sierpinskiTetrahedron(2)));
  Mesh flat = meshOf(shapes::box(vec3(1.0f)), vec3(-4.0f));
  for (vec3& p : flat.positions) p.y = -4.0f;  // a box squashed flat: no volume, not a box
  scene.meshes.push_back(flat);
  Mesh hidden = meshOf(shapes::sierpinskiTetrahedron(1));
  hidden.castsShadows = false;
  scene.meshes.push_back(hidden);
  scene.spheres.push_back({vec3(0, 5, 0), 1.0f});
  const std::size_t gathered = gatherOccluders(scene, nullptr, true).size();
  EXPECT_EQ(occluderCount(scene), gathered);
  // Two boxes, the tetrahedron's 16 triangles, the squashed box's top and bottom (4 triangles;
  // its sides have no area), one sphere.
  EXPECT_EQ(gathered, 2u + 16u + 4u + 1u);
  EXPECT_LT(occluderCount(scene), scene.triangleCount());
}

// Shading with boxes as one occluder each equals shading with their triangles, on random scenes
// of boxes (turned any way) around two linear lights and a point light.
TEST(Occluders, BoxesShadowAsTheirTriangles) {
  std::mt19937 rng(41);
  std::uniform_real_distribution<float> U(0.0f, 1.0f);
  const ChebFit fit = fitSpecularLobe(20.0f, {});
  long compared = 0, shadowed = 0, differ = 0;
  for (int trial = 0; trial < 4; ++trial) {
    Scene scene;
    scene.materials.push_back(Material{});
    for (int k = 0; k < 25; ++k) {
      const vec3 c(4.0f * U(rng) - 2.0f, 2.0f * U(rng), 4.0f * U(rng) - 2.0f);
      const glm::mat3 turn(glm::rotate(glm::mat4(1.0f), 6.0f * U(rng),
                                       glm::normalize(vec3(U(rng), U(rng), U(rng)) + 0.01f)));
      Mesh m = meshOf(
          shapes::box(vec3(0.05f + 0.3f * U(rng), 0.02f + 0.3f * U(rng), 0.05f + 0.3f * U(rng))));
      for (vec3& p : m.positions) p = c + turn * p;
      scene.meshes.push_back(m);
    }
    const vec3 a(-3.0f, 3.0f + U(rng), -1.0f + 2.0f * U(rng)), b(3.0f, 3.0f + U(rng), U(rng));
    const vec3 a2(-3.0f, 1.0f, 0.0f), b2(3.0f, 1.2f, 0.3f);
    const vec3 X(0.5f, 3.5f, 0.5f);
    LightBuffers tris, boxes;
    tris.occluders = gatherOccluders(scene);
    boxes.occluders = gatherOccluders(scene, nullptr, true);
    ASSERT_EQ(boxes.occluders.size(), scene.meshes.size());
    std::vector<GpuLinearLight> lt, lb;
    for (const auto& [p, q] : {std::pair{a, b}, std::pair{a2, b2}}) {
      lt.push_back(gpuLinearLight(p, q, vec3(1), appendLinearLightCells(tris, p, q, 36), 36));
      lb.push_back(gpuLinearLight(p, q, vec3(1), appendLinearLightCells(boxes, p, q, 36), 36));
    }
    lt.push_back(appendPointLightCells(tris, X, vec3(0, -1, 0), 1e-4f, 36));
    lb.push_back(appendPointLightCells(boxes, X, vec3(0, -1, 0), 1e-4f, 36));
    const GpuPointLight point{glm::vec4(X, 1), glm::vec4(1), glm::ivec4(2, 0, 0, 0)};
    for (int f = 0; f < 3000; ++f) {
      vec3 P, N;
      randomReceiver(scene, f, rng, P, N);
      // A point inside another box is never seen (the boxes overlap here): a box does not
      // shadow what lies inside it, where its triangles hide everything.
      bool inside = false;
      for (const GpuOccluder& o : boxes.occluders) {
        const vec3 e[3] = {vec3(o.p1), vec3(o.p2), shared::boxThirdEdge(o)};
        bool in = true;
        for (const vec3& x : e)
          in = in && std::abs(glm::dot(P - vec3(o.p0), x)) < 1.001f * glm::dot(x, x);
        inside = inside || in;
      }
      if (inside) continue;
      for (std::size_t l = 0; l < 2; ++l) {
        const vec4 rt = Shading{tris, lt}.linear(l, P, N, fit);
        const vec4 rb = Shading{boxes, lb}.linear(l, P, N, fit);
        if (rt.w > 0.0f || rb.w > 0.0f) continue;  // past the walks' bound: the order's
        ++compared;
        const vec4 open = shared::linearLightShadowed(P, N, N, lt[l], fit, false);
        shadowed += rt.x < 0.999f * open.x;
        // The box's corners are the mesh's up to float rounding: shadow edges move by as much.
        const float tol = 1e-4f * (1.0f + open.x);
        differ += std::abs(rb.x - rt.x) > tol || std::abs(rb.y - rt.y) > 1e-4f * (1.0f + open.y);
        ASSERT_NEAR(rb.x, rt.x, 1e-3f * (1.0f + open.x)) << "trial " << trial << " f " << f;
      }
      const vec3 O = shared::shadowOrigin(P, N, X, X);
      EXPECT_EQ((Shading{boxes, lb}.point(O, point)), (Shading{tris, lt}.point(O, point)))
          << "point light, trial " << trial << " f " << f;
    }
  }
  EXPECT_GT(compared, 10000);
  EXPECT_GT(shadowed, 1500);
  EXPECT_LE(differ, compared / 2000) << "fragments beyond 1e-4 of the triangles' value";
  std::printf("%ld fragments compared, %ld shadowed, %ld beyond 1e-4\n", compared, shadowed,
              differ);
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
      randomReceiver(scene, f, rng, P, N);
      for (std::size_t l = 0; l < 2; ++l) {
        const vec4 rf = Shading{full, lf}.linear(l, P, N, fit);
        const vec4 rc = Shading{culled, lc}.linear(l, P, N, fit);
        if (rf.w > 0.0f || rc.w > 0.0f) continue;  // past the walks' bound: the order's
        ++compared;
        const vec4 unshadowed = shared::linearLightShadowed(P, N, N, lf[l], fit, false);
        shadowed += rf.x < 0.999f * unshadowed.x;
        ASSERT_NEAR(rc.x, rf.x, 1e-5f * (1.0f + unshadowed.x)) << "trial " << trial << " f " << f;
        ASSERT_NEAR(rc.y, rf.y, 1e-5f * (1.0f + unshadowed.y)) << "trial " << trial << " f " << f;
      }
      const vec3 O = shared::shadowOrigin(P, N, X, X);
      ASSERT_EQ((Shading{culled, lc}.point(O, point)), (Shading{full, lf}.point(O, point)))
          << "point light, trial " << trial << " f " << f;
    }
  }
  EXPECT_GT(compared, 20000);
  EXPECT_GT(shadowed, 2000);
  EXPECT_LT(double(kept), 0.8 * double(all));  // the back faces were left out
}

}  // namespace
}  // namespace linea
