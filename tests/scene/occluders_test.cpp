// Occluders of a scene: closed solids are recognised, and leaving out the faces of a solid that
// turn their back on a light changes no shadow (against every occluder kept, on random scenes
// of boxes and tetrahedra around a linear light and a point light).
#include "scene/occluders.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstring>
#include <optional>
#include <random>
#include <set>

#include <glm/gtc/matrix_transform.hpp>

#include "core/chebyshev.h"
#include "core/shared_math.h"
#include "core/tile_lists.h"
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
  const std::vector<GpuReceiverGroup>* groups = nullptr;  // for linearOn
  vec4 linear(std::size_t l, const vec3& P, const vec3& N, const ChebFit& fit) const {
    const shared::ShadowBufferBinding bind(
        {lights.data(), buffers.occluders.data(), buffers.cells.data(), buffers.entries.data()});
    return shared::linearLightShadowed(P, N, N, lights[l], fit, true);
  }
  // The same for a fragment on a triangle of receiver group `receiver` (-1: none).
  vec4 linearOn(int receiver, std::size_t l, const vec3& P, const vec3& N,
                const ChebFit& fit) const {
    const shared::ShadowBufferBinding bind({lights.data(), buffers.occluders.data(),
                                            buffers.cells.data(), buffers.entries.data(),
                                            groups ? groups->data() : nullptr});
    return shared::linearLightShadowedIn(P, N, N, lights[l], fit, true, -1, receiver);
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

// The lights of the shading tests, with their cells in `buffers`: linear lights a->b and a2->b2
// (records 0 and 1) and a point light at X, whose shadow rays walk record 2's cells.
std::vector<GpuLinearLight> lightsOf(LightBuffers& buffers, const vec3& a, const vec3& b,
                                     const vec3& a2, const vec3& b2, const vec3& X) {
  std::vector<GpuLinearLight> lights;
  for (const auto& [p, q] : {std::pair{a, b}, std::pair{a2, b2}})
    lights.push_back(gpuLinearLight(p, q, vec3(1), appendLinearLightCells(buffers, p, q, 36), 36,
                                    occluderScale(buffers.occluders)));
  lights.push_back(appendPointLightCells(buffers, X, vec3(0, -1, 0), 1e-4f, 36));
  return lights;
}

// Linear light l's shading of P with each of two sets of buffers over the same lights, and
// without shadows; not `valid` past the walks' bound in either (what is kept then depends on the
// order of the cuts).
struct ShadedTwice {
  vec4 first, second, open;
  bool valid;
};
ShadedTwice shadeTwice(const Shading& first, const Shading& second, std::size_t l, const vec3& P,
                       const vec3& N, const ChebFit& fit) {
  ShadedTwice r;
  r.first = first.linear(l, P, N, fit);
  r.second = second.linear(l, P, N, fit);
  r.open = shared::linearLightShadowed(P, N, N, first.lights[l], fit, false);
  r.valid = r.first.w == 0.0f && r.second.w == 0.0f;
  return r;
}

GpuPointLight pointLightAt(const vec3& X) {
  return {glm::vec4(X, 1), glm::vec4(1), glm::ivec4(2, 0, 0, 0)};
}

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

// The mesh less its triangles whose normal points along `n` (a box's face, an opening).
Mesh without(Mesh m, const vec3& n) {
  std::vector<std::uint32_t> kept;
  for (std::size_t i = 0; i < m.indices.size(); i += 3) {
    const vec3 p0 = m.positions[m.indices[i]], p1 = m.positions[m.indices[i + 1]],
               p2 = m.positions[m.indices[i + 2]];
    if (glm::dot(glm::normalize(glm::cross(p1 - p0, p2 - p0)), n) > 0.99f) continue;
    kept.insert(kept.end(), m.indices.begin() + long(i), m.indices.begin() + long(i) + 3);
  }
  m.indices = kept;
  return m;
}

// Meshes closed but for planar openings are solids with a cap for each opening: its plane
// (outward normal), centre and radius hold the opening's loop. Not where an opening is not
// planar, where the mesh reaches past an opening's plane, where the mesh is wound inwards,
// where openings touch, or past kMaxSolidCaps of them.
TEST(Occluders, OpenSolidsAreRecognisedWithTheirOpenings) {
  auto near = [](const vec3& x, const vec3& y) { return glm::length(x - y) < 1e-5f; };
  {
    const std::optional<SolidBounds> tube = solidOf(meshOf(shapes::cone(0.5f, 0.25f, 2.0f, 32)));
    ASSERT_TRUE(tube);
    ASSERT_EQ(tube->caps.size(), 2u);
    const SolidCap& bottom = tube->caps[0].centre.y < 1.0f ? tube->caps[0] : tube->caps[1];
    const SolidCap& top = &bottom == &tube->caps[0] ? tube->caps[1] : tube->caps[0];
    EXPECT_TRUE(near(bottom.centre, vec3(0))) << bottom.centre.y;
    EXPECT_TRUE(near(bottom.normal, vec3(0, -1, 0)));
    EXPECT_NEAR(bottom.radius, 0.5f, 1e-5f);
    EXPECT_TRUE(near(top.centre, vec3(0, 2, 0)));
    EXPECT_TRUE(near(top.normal, vec3(0, 1, 0)));
    EXPECT_NEAR(top.radius, 0.25f, 1e-5f);
    EXPECT_LT(top.thickness, 1e-6f);
    EXPECT_TRUE(near(tube->lo, vec3(-0.5f, 0, -0.5f)));
    EXPECT_TRUE(near(tube->hi, vec3(0.5f, 2, 0.5f)));
    EXPECT_FALSE(isOutwardClosedSolid(meshOf(shapes::cone(0.5f, 0.25f, 2.0f, 32))));
  }
  {
    // A box without its lid: one opening, facing up, the lid's square in it.
    const std::optional<SolidBounds> tray =
        solidOf(without(meshOf(shapes::box(vec3(1, 0.5f, 2))), vec3(0, 1, 0)));
    ASSERT_TRUE(tray);
    ASSERT_EQ(tray->caps.size(), 1u);
    EXPECT_TRUE(near(tray->caps[0].centre, vec3(0, 0.5f, 0)));
    EXPECT_TRUE(near(tray->caps[0].normal, vec3(0, 1, 0)));
    EXPECT_NEAR(tray->caps[0].radius, std::sqrt(5.0f), 1e-5f);
    // A box with its lid is closed: no caps.
    const std::optional<SolidBounds> closed = solidOf(meshOf(shapes::box(vec3(1, 0.5f, 2))));
    ASSERT_TRUE(closed);
    EXPECT_TRUE(closed->caps.empty());
    // Without two opposite faces (a square tube) two openings; without two faces that share an
    // edge, one opening that is not planar.
    const std::optional<SolidBounds> squareTube =
        solidOf(without(without(meshOf(shapes::box(vec3(1))), vec3(0, 1, 0)), vec3(0, -1, 0)));
    ASSERT_TRUE(squareTube);
    EXPECT_EQ(squareTube->caps.size(), 2u);
    EXPECT_FALSE(
        solidOf(without(without(meshOf(shapes::box(vec3(1))), vec3(0, 1, 0)), vec3(1, 0, 0))));
  }
  // Wound inwards (a room seen from inside, without its ceiling): no solid.
  Mesh inverted = without(meshOf(shapes::box(vec3(1))), vec3(0, 1, 0));
  for (std::size_t i = 0; i < inverted.indices.size(); i += 3)
    std::swap(inverted.indices[i + 1], inverted.indices[i + 2]);
  EXPECT_FALSE(solidOf(inverted));
  // A rim point lifted off its opening's plane, or the far rim reaching past the near rim's
  // plane (a tube folded back on itself): no solid.
  {
    Mesh bent = meshOf(shapes::cone(0.5f, 0.5f, 1.0f, 16));
    for (vec3& p : bent.positions)
      if (p.y > 0.5f && p.x > 0.45f) p.y += 0.05f;
    EXPECT_FALSE(solidOf(bent));
    Mesh folded = meshOf(shapes::cone(0.5f, 0.2f, 1.0f, 16));
    for (vec3& p : folded.positions)
      if (p.y > 0.5f) p.y = -0.5f;  // the narrow rim below the wide one
    EXPECT_FALSE(solidOf(folded));
  }
  // A tube whose seam does not close (its two columns a float step apart): its seam is open, and
  // the loop around the openings and the seam is not planar.
  {
    Mesh seam = meshOf(shapes::cone(0.5f, 0.5f, 1.0f, 16));
    for (std::size_t i = 0; i < seam.positions.size(); ++i)
      if (i % 17 == 16) seam.positions[i].z = std::nextafter(seam.positions[i].z, 1.0f);
    EXPECT_FALSE(solidOf(seam));
  }
  // A tray whose floor is a pyramid: below the rim a solid; its apex above the rim (in front of
  // the opening's plane, the volume still positive) none.
  auto tray = [](float apex) {
    Mesh m;
    m.positions = {{-1, -0.5f, -1}, {1, -0.5f, -1}, {1, -0.5f, 1}, {-1, -0.5f, 1}, {-1, 0.5f, -1},
                   {1, 0.5f, -1},   {1, 0.5f, 1},   {-1, 0.5f, 1}, {0, apex, 0}};
    for (std::uint32_t i = 0; i < 4; ++i) {
      const std::uint32_t j = (i + 1) % 4;
      m.indices.insert(m.indices.end(), {i, 4 + j, j, i, 4 + i, 4 + j, 8, i, j});
    }
    return m;
  };
  {
    const std::optional<SolidBounds> low = solidOf(tray(0.3f));
    ASSERT_TRUE(low);
    ASSERT_EQ(low->caps.size(), 1u);
    EXPECT_TRUE(near(low->caps[0].normal, vec3(0, 1, 0)));
    EXPECT_FALSE(solidOf(tray(0.7f)));
  }
  // Openings that touch: an octahedron less two faces that share a corner; less one, a solid.
  auto octahedronLess = [](const std::vector<int>& faces) {
    Mesh m;
    m.positions = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    int f = 0;
    for (std::uint32_t x : {0u, 1u})
      for (std::uint32_t y : {2u, 3u})
        for (std::uint32_t z : {4u, 5u}) {
          // Wound outwards: (x, y, z) when the octant's signs multiply to +1.
          const bool even = (x == 0) == (y == 2) ? z == 4 : z == 5;
          if (std::find(faces.begin(), faces.end(), f++) != faces.end()) continue;
          if (even)
            m.indices.insert(m.indices.end(), {x, y, z});
          else
            m.indices.insert(m.indices.end(), {x, z, y});
        }
    return m;
  };
  {
    ASSERT_TRUE(solidOf(octahedronLess({})));
    EXPECT_TRUE(solidOf(octahedronLess({}))->caps.empty());
    const std::optional<SolidBounds> one = solidOf(octahedronLess({0}));
    ASSERT_TRUE(one);
    EXPECT_EQ(one->caps.size(), 1u);
    EXPECT_FALSE(solidOf(octahedronLess({0, 3})));  // (+x, +y, +z) and (+x, -y, -z): corner +x
  }
  // A part wound inwards makes no solid, though the mesh's volume is positive: an outward box
  // with an inside-out box apart from it (rays would cross the small one's faces in the other
  // order). Two outward boxes are one solid.
  {
    auto twoBoxes = [](bool inward) {
      Mesh m = meshOf(shapes::box(vec3(1)), vec3(3, 0, 0));
      const Mesh small = meshOf(shapes::box(vec3(0.2f)));
      const auto base = std::uint32_t(m.positions.size());
      m.positions.insert(m.positions.end(), small.positions.begin(), small.positions.end());
      for (std::size_t i = 0; i < small.indices.size(); i += 3)
        for (int k : {0, inward ? 2 : 1, inward ? 1 : 2})
          m.indices.push_back(base + small.indices[i + std::size_t(k)]);
      return m;
    };
    EXPECT_TRUE(isOutwardClosedSolid(twoBoxes(false)));
    EXPECT_FALSE(solidOf(twoBoxes(true)));
  }
  // Many openings: a closed 32-sided prism (a tube with its ends) less every other side, one
  // opening each: up to kMaxSolidCaps a solid. Less two sides that meet: no solid (the
  // openings touch).
  auto prismLess = [](const std::vector<int>& sides) {
    Mesh m = meshOf(shapes::cone(1.0f, 1.0f, 1.0f, 32));
    const auto bottom = std::uint32_t(m.positions.size()), row = 33u;
    m.positions.push_back(vec3(0, 0, 0));
    m.positions.push_back(vec3(0, 1, 0));
    for (std::uint32_t i = 0; i < 32; ++i) {
      m.indices.insert(m.indices.end(), {bottom, i + 1, i});
      m.indices.insert(m.indices.end(), {bottom + 1, row + i, row + i + 1});
    }
    std::vector<std::uint32_t> kept;
    for (std::size_t t = 0; t < m.indices.size() / 3; ++t)
      if (t >= 64 || std::find(sides.begin(), sides.end(), int(t / 2)) == sides.end())
        kept.insert(kept.end(), m.indices.begin() + long(3 * t),
                    m.indices.begin() + long(3 * t + 3));
    m.indices = kept;
    return m;
  };
  {
    const std::optional<SolidBounds> closed = solidOf(prismLess({}));
    ASSERT_TRUE(closed);
    EXPECT_TRUE(closed->caps.empty());
  }
  std::vector<int> sides;
  for (int k = 0; k < kMaxSolidCaps; ++k) sides.push_back(2 * k);
  const std::optional<SolidBounds> most = solidOf(prismLess(sides));
  ASSERT_TRUE(most);
  EXPECT_EQ(most->caps.size(), std::size_t(kMaxSolidCaps));
  for (const SolidCap& cap : most->caps) EXPECT_NEAR(glm::length(cap.normal), 1.0f, 1e-6f);
  sides.push_back(2 * kMaxSolidCaps);
  EXPECT_FALSE(solidOf(prismLess(sides)));
  EXPECT_FALSE(solidOf(prismLess({0, 1})));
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

// occluderCount counts what gatherOccluders gathers with boxes and quads: a box mesh once, a
// sphere once, every other mesh's triangles but those with no area (two to a quad where they
// pair), and nothing of a mesh that casts no shadow.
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
  const std::size_t gathered = gatherOccluders(scene, nullptr, true, true).size();
  EXPECT_EQ(occluderCount(scene), gathered);
  // Two boxes, the tetrahedron's 16 triangles (its four parts meet at corners only: no pair), the
  // squashed box's top and bottom (4 triangles over one square, wound both ways, its sides have
  // no area: 3 occluders, a triangle of the top and one of the bottom paired across an edge of
  // the square, in the mesh's order), one sphere.
  EXPECT_EQ(gathered, 2u + 16u + 3u + 1u);
  EXPECT_EQ(gatherOccluders(scene, nullptr, true).size(), 2u + 16u + 4u + 1u);
  EXPECT_LT(occluderCount(scene), scene.triangleCount());
}

// A scene of one mesh made of the given triangles.
Scene sceneOfTriangles(const std::vector<std::array<vec3, 3>>& triangles) {
  Scene scene;
  scene.materials.push_back(Material{});
  Mesh m;
  for (const auto& t : triangles)
    for (const vec3& p : t) {
      m.indices.push_back(std::uint32_t(m.positions.size()));
      m.positions.push_back(p);
      m.normals.push_back(vec3(0, 0, 1));
    }
  scene.meshes.push_back(m);
  return scene;
}

// Whether p is within tol of one of the mesh's positions.
bool nearAPosition(const Mesh& m, const glm::dvec3& p, double tol) {
  for (const vec3& q : m.positions)
    if (glm::length(glm::dvec3(q) - p) <= tol) return true;
  return false;
}

// Two triangles of a mesh that share an edge become one quad where their union is planar and
// strictly convex: the quad's corners are the triangles' (its fourth fitted into the plane of
// the first three), wound as the first triangle, and of the mesh's solid where it has one.
TEST(Occluders, TrianglePairsBecomeQuads) {
  const vec3 a(0, 0, 0), b(2, 0, 0), c(2, 1, 0), d(0, 1, 0);
  {
    const std::vector<GpuOccluder> o =
        gatherOccluders(sceneOfTriangles({{a, b, c}, {a, c, d}}), nullptr, false, true);
    ASSERT_EQ(o.size(), 1u);
    ASSERT_EQ(shared::occluderKind(o[0]), shared::LINEA_OCCLUDER_QUAD);
    glm::dvec3 q[4];
    ASSERT_EQ(polygonCorners(o[0], q), 4);
    // The corners go around the square (every edge one of its sides) ...
    for (int k = 0; k < 4; ++k)
      EXPECT_NEAR(glm::length(q[(k + 1) % 4] - q[k]), k % 2 ? 1.0 : 2.0, 1e-6) << k;
    // ... in the triangles' winding (their normal +z).
    EXPECT_GT(glm::cross(q[1] - q[0], q[2] - q[0]).z, 0.0);
    EXPECT_EQ(occluderSolid(o[0]), -1);
    // Without quads, the two triangles.
    EXPECT_EQ(gatherOccluders(sceneOfTriangles({{a, b, c}, {a, c, d}})).size(), 2u);
  }
  // A chevron: the union of (A, B, D) and (B, C, D) is concave at B.
  const vec3 A(0, 0, 0), B(1, 0.5f, 0), C(2, 0, 0), D(1, 2, 0);
  EXPECT_EQ(gatherOccluders(sceneOfTriangles({{A, B, D}, {B, C, D}}), nullptr, false, true).size(),
            2u);
  // Folded along the diagonal by a thousandth of the square: not planar.
  const vec3 lifted(0, 1, 1e-3f);
  EXPECT_EQ(
      gatherOccluders(sceneOfTriangles({{a, b, c}, {a, c, lifted}}), nullptr, false, true).size(),
      2u);
  // One triangle twice, wound both ways (a two-sided sheet): no quad of the pair.
  EXPECT_EQ(gatherOccluders(sceneOfTriangles({{a, b, c}, {a, c, b}}), nullptr, false, true).size(),
            2u);
  // Cylinders and cones (open, 32 sides of two triangles each): one quad per side, whose fourth
  // corner is the mesh's within float rounding; rotated and moved off the origin as a scene's.
  const glm::mat3 turn(glm::rotate(glm::mat4(1.0f), 0.7f, glm::normalize(vec3(1, 2, 3))));
  for (const float top : {1.0f, 0.4f}) {
    Scene scene;
    scene.materials.push_back(Material{});
    Mesh m = meshOf(shapes::cone(1.0f, top, 3.0f, 32));
    for (vec3& p : m.positions) p = vec3(5, 2, -7) + turn * p;
    scene.meshes.push_back(m);
    const std::vector<GpuOccluder> o = gatherOccluders(scene, nullptr, false, true);
    ASSERT_EQ(o.size(), 32u) << top;
    for (const GpuOccluder& q : o) {
      ASSERT_EQ(shared::occluderKind(q), shared::LINEA_OCCLUDER_QUAD);
      glm::dvec3 corner[4];
      ASSERT_EQ(polygonCorners(q, corner), 4);
      for (const glm::dvec3& p : corner) EXPECT_TRUE(nearAPosition(m, p, 1e-5)) << top;
    }
  }
  // A closed mesh that is no box (a box with boxes off stands for one): six quads of solid 0.
  {
    Scene scene;
    scene.materials.push_back(Material{});
    scene.meshes.push_back(meshOf(shapes::box(vec3(1, 2, 3))));
    std::vector<SolidBounds> solids;
    const std::vector<GpuOccluder> o = gatherOccluders(scene, &solids, false, true);
    ASSERT_EQ(solids.size(), 1u);
    ASSERT_EQ(o.size(), 6u);
    for (const GpuOccluder& q : o) {
      EXPECT_EQ(shared::occluderKind(q), shared::LINEA_OCCLUDER_QUAD);
      EXPECT_EQ(occluderSolid(q), 0);
      // Wound outwards, as the mesh: the normal points away from the centre.
      const vec3 n = glm::cross(vec3(q.p1) - vec3(q.p0), vec3(q.p2) - vec3(q.p0));
      EXPECT_GT(glm::dot(n, vec3(q.p0)), 0.0f);
    }
    EXPECT_EQ(gatherOccluders(scene, nullptr, true, true).size(), 1u);  // as a box
  }
  // The solid index shares p0.w with the kind, exactly up to kMaxSolids; past it, no solid.
  const vec3 e(0, 0, 1);
  for (const GpuOccluder& o :
       {triangleOccluder(a, b, c, kMaxSolids - 1), quadOccluder(a, b, c, d, kMaxSolids - 1)}) {
    EXPECT_EQ(occluderSolid(o), kMaxSolids - 1);
    EXPECT_TRUE(shared::occluderKind(o) == shared::LINEA_OCCLUDER_TRIANGLE ||
                shared::occluderKind(o) == shared::LINEA_OCCLUDER_QUAD);
  }
  EXPECT_EQ(shared::occluderKind(quadOccluder(a, b, c, d, kMaxSolids)),
            shared::LINEA_OCCLUDER_QUAD);
  EXPECT_EQ(occluderSolid(quadOccluder(a, b, c, d, kMaxSolids)), -1);
  EXPECT_EQ(occluderSolid(triangleOccluder(a, b, c + e, -1)), -1);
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
    const std::vector<GpuLinearLight> lt = lightsOf(tris, a, b, a2, b2, X);
    const std::vector<GpuLinearLight> lb = lightsOf(boxes, a, b, a2, b2, X);
    const GpuPointLight point = pointLightAt(X);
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
        const ShadedTwice r = shadeTwice({tris, lt}, {boxes, lb}, l, P, N, fit);
        if (!r.valid) continue;
        ++compared;
        const vec4 &rt = r.first, &rb = r.second, &open = r.open;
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

// Shading with a mesh's triangle pairs as quads equals shading with its triangles, on random
// scenes of open cylinders and cones (turned any way; trapezoid and rectangle sides), box meshes
// (as solids: their back faces left out, with boxes off) and Sierpinski pyramids (no pairs) around
// two linear lights and a point light. The quads' fourth corners are the meshes' up to float
// rounding, which moves shadow edges by as much; where O lies within that of a face (a smooth
// cylinder's neighbouring faces seen at grazing angles) a fragment's value moves by more.
TEST(Occluders, QuadsShadowAsTheirTriangles) {
  std::mt19937 rng(43);
  std::uniform_real_distribution<float> U(0.0f, 1.0f);
  const ChebFit fit = fitSpecularLobe(20.0f, {});
  long compared = 0, shadowed = 0, differ = 0;
  std::size_t quads = 0;
  for (int trial = 0; trial < 4; ++trial) {
    Scene scene;
    scene.materials.push_back(Material{});
    for (int k = 0; k < 24; ++k) {
      const vec3 c(4.0f * U(rng) - 2.0f, 2.0f * U(rng), 4.0f * U(rng) - 2.0f);
      const glm::mat3 turn(glm::rotate(glm::mat4(1.0f), 6.0f * U(rng),
                                       glm::normalize(vec3(U(rng), U(rng), U(rng)) + 0.01f)));
      const float r = 0.05f + 0.2f * U(rng);
      Mesh m = k % 4 == 3   ? meshOf(shapes::sierpinskiTetrahedron(2), vec3(0.0f), 0.4f)
               : k % 4 == 2 ? meshOf(shapes::box(vec3(r, 0.5f * r + 0.02f, 1.5f * r)))
                            : meshOf(shapes::cone(r, k % 4 ? r : 0.3f * r, 0.3f + U(rng), 16));
      for (vec3& p : m.positions) p = c + turn * p;
      scene.meshes.push_back(m);
    }
    const vec3 a(-3.0f, 3.0f + U(rng), -1.0f + 2.0f * U(rng)), b(3.0f, 3.0f + U(rng), U(rng));
    const vec3 a2(-3.0f, 1.0f, 0.0f), b2(3.0f, 1.2f, 0.3f);
    const vec3 X(0.5f, 3.5f, 0.5f);
    LightBuffers tris, paired;
    tris.occluders = gatherOccluders(scene);
    paired.occluders = gatherOccluders(scene, &paired.solids, false, true);
    // The box meshes and the pyramids, closed; the tubes and cones, open at both ends.
    ASSERT_EQ(paired.solids.size(), 24u);
    EXPECT_EQ(std::count_if(paired.solids.begin(), paired.solids.end(),
                            [](const SolidBounds& solid) { return solid.caps.size() == 2; }),
              12);
    for (const GpuOccluder& o : paired.occluders)
      quads += shared::occluderKind(o) == shared::LINEA_OCCLUDER_QUAD;
    const std::vector<GpuLinearLight> lt = lightsOf(tris, a, b, a2, b2, X);
    const std::vector<GpuLinearLight> lq = lightsOf(paired, a, b, a2, b2, X);
    const GpuPointLight point = pointLightAt(X);
    long pointsDiffer = 0, points = 0;
    for (int f = 0; f < 3000; ++f) {
      vec3 P, N;
      randomReceiver(scene, f, rng, P, N);
      for (std::size_t l = 0; l < 2; ++l) {
        const ShadedTwice r = shadeTwice({tris, lt}, {paired, lq}, l, P, N, fit);
        if (!r.valid) continue;
        ++compared;
        const vec4 &rt = r.first, &rq = r.second, &open = r.open;
        shadowed += rt.x < 0.999f * open.x;
        const float tol = 1e-4f * (1.0f + open.x);
        differ += std::abs(rq.x - rt.x) > tol || std::abs(rq.y - rt.y) > 1e-4f * (1.0f + open.y);
        ASSERT_NEAR(rq.x, rt.x, 1e-3f * (1.0f + open.x)) << "trial " << trial << " f " << f;
        ASSERT_NEAR(rq.y, rt.y, 1e-3f * (1.0f + open.y)) << "trial " << trial << " f " << f;
      }
      // A shadow ray through a quad's diagonal meets one of its triangles or the other: the
      // same answer but where the ray grazes the fitted corner's rounding.
      const vec3 O = shared::shadowOrigin(P, N, X, X);
      ++points;
      pointsDiffer += Shading{paired, lq}.point(O, point) != Shading{tris, lt}.point(O, point);
    }
    EXPECT_LE(pointsDiffer, points / 1000) << "point light, trial " << trial;
  }
  EXPECT_GT(quads, 300u);
  EXPECT_GT(compared, 10000);
  EXPECT_GT(shadowed, 1500);
  EXPECT_LE(differ, compared / 2000) << "fragments beyond 1e-4 of the triangles' value";
  std::printf("%zu quads; %ld fragments compared, %ld shadowed, %ld beyond 1e-4\n", quads, compared,
              shadowed, differ);
}

// A floor of n x n squares (two triangles each) at height y, facing +Y.
Mesh tiledFloor(int n, float half, float y) {
  shapes::MeshData d;
  const float step = 2.0f * half / float(n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const float x = -half + step * float(i), z = -half + step * float(j);
      d.addConvexPolygon({{x, y, z + step}, {x + step, y, z + step}, {x + step, y, z}, {x, y, z}});
    }
  return meshOf(d);
}

// The heights n.x - d of a group's plane at x, in double from its float plane.
double heightAbove(const GpuReceiverGroup& g, const glm::dvec3& x) {
  return glm::dot(glm::dvec3(glm::vec3(g.plane)), x) - double(g.plane.w);
}

// The corners of an occluder of any kind but a sphere (a box's 8).
std::vector<glm::dvec3> occluderCorners(const GpuOccluder& o) {
  glm::dvec3 c[4];
  const int n = polygonCorners(o, c);
  if (n > 0) return {c, c + n};
  EXPECT_EQ(shared::occluderKind(o), shared::LINEA_OCCLUDER_BOX);
  const glm::dvec3 m(vec3(o.p0)), e0(vec3(o.p1)), e1(vec3(o.p2)), e2(shared::boxThirdEdge(o));
  std::vector<glm::dvec3> out;
  for (int i = 0; i < 8; ++i)
    out.push_back(m + (i & 1 ? e0 : -e0) + (i & 2 ? e1 : -e1) + (i & 4 ? e2 : -e2));
  return out;
}

TEST(Occluders, ReceiverGroupsHoldTheirPlanes) {
  // Turned off the axes, so that a plane's faces agree only up to rounding.
  const glm::mat3 turn(glm::rotate(glm::mat4(1.0f), 0.7f, glm::normalize(vec3(1, 2, 3))));
  const vec3 shift(12.5f, -3.0f, 40.0f);
  Scene scene;
  scene.materials.push_back(Material{});
  scene.meshes.push_back(tiledFloor(12, 3.0f, 0.0f));
  scene.meshes.push_back(meshOf(shapes::box(vec3(0.3f, 0.2f, 0.5f)), vec3(1, 0.2f, 0)));
  scene.meshes.push_back(meshOf(shapes::cone(0.2f, 0.2f, 1.0f, 16), vec3(-1, 0, 0)));
  scene.meshes.push_back(meshOf(shapes::sierpinskiTetrahedron(2), vec3(0, 0.5f, 1), 0.4f));
  scene.meshes.push_back(meshOf(shapes::box(vec3(0.1f)), vec3(0, 2, 0)));
  scene.meshes.back().castsShadows = false;
  for (Mesh& m : scene.meshes)
    for (vec3& p : m.positions) p = shift + turn * p;
  ReceiverGroups rg;
  std::vector<SolidBounds> solids;
  const std::vector<GpuOccluder> occluders = gatherOccluders(scene, &solids, true, true, &rg);
  // The same occluders as without the groups, in another order.
  std::vector<GpuOccluder> plain = gatherOccluders(scene, nullptr, true, true);
  for (GpuOccluder& o : plain) o.p0.w = float(shared::occluderKind(o));  // no solids there
  std::vector<GpuOccluder> mine = occluders;
  for (GpuOccluder& o : mine) o.p0.w = float(shared::occluderKind(o));
  const auto bytesLess = [](const GpuOccluder& a, const GpuOccluder& b) {
    return std::memcmp(&a, &b, sizeof a) < 0;
  };
  std::sort(plain.begin(), plain.end(), bytesLess);
  std::sort(mine.begin(), mine.end(), bytesLess);
  ASSERT_EQ(mine.size(), plain.size());
  for (std::size_t i = 0; i < mine.size(); ++i)
    ASSERT_EQ(std::memcmp(&mine[i], &plain[i], sizeof mine[i]), 0) << i;

  std::size_t triangles = 0;
  for (const Mesh& m : scene.meshes) triangles += m.indices.size() / 3;
  ASSERT_EQ(rg.ofTriangle.size(), triangles);
  // Every member of every group lies within its band, which is thin; a group has two or more.
  for (const GpuReceiverGroup& g : rg.groups) {
    ASSERT_LE(g.first + g.count, occluders.size());
    ASSERT_GE(g.count, 2u);
    EXPECT_NEAR(glm::length(vec3(g.plane)), 1.0f, 1e-6f);
    for (std::uint32_t k = g.first; k < g.first + g.count; ++k)
      for (const glm::dvec3& c : occluderCorners(occluders[k])) {
        EXPECT_GE(heightAbove(g, c), double(g.lo)) << "occluder " << k;
        EXPECT_LE(heightAbove(g, c), double(g.hi)) << "occluder " << k;
      }
    EXPECT_LT(g.hi - g.lo, 1e-4f);
  }
  // A triangle of a group lies in its plane; the floor's triangles and quads make one group, the
  // pyramid's small faces several (the planes of its large faces, and those parallel to them
  // that hold two or more); the box (one occluder) and the mesh that casts no shadow have none,
  // the cylinder's sides none where a side is one quad (turned, some sides' two triangles do not
  // pair: then they are a group).
  std::size_t t = 0;
  std::set<int> floorGroups, tetrahedronGroups;
  for (std::size_t k = 0; k < scene.meshes.size(); ++k) {
    const Mesh& m = scene.meshes[k];
    for (std::size_t i = 0; i + 2 < m.indices.size(); i += 3, ++t) {
      const int g = rg.ofTriangle[t];
      if (k == 0) {
        ASSERT_GE(g, 0) << "mesh " << k << " triangle " << i / 3;
      }
      if (k == 1 || k == 4) {
        EXPECT_EQ(g, -1) << "mesh " << k << " triangle " << i / 3;
      }
      if (g < 0) continue;
      const GpuReceiverGroup& group = rg.groups[std::size_t(g)];
      const glm::dvec3 p[3] = {glm::dvec3(m.positions[m.indices[i]]),
                               glm::dvec3(m.positions[m.indices[i + 1]]),
                               glm::dvec3(m.positions[m.indices[i + 2]])};
      const glm::dvec3 n = glm::normalize(glm::cross(p[1] - p[0], p[2] - p[0]));
      EXPECT_GT(glm::dot(n, glm::dvec3(vec3(group.plane))), 1.0 - 1e-6);
      for (const glm::dvec3& c : p) EXPECT_NEAR(heightAbove(group, c), 0.0, 1e-4);
      if (k == 0) floorGroups.insert(g);
      if (k == 3) tetrahedronGroups.insert(g);
    }
  }
  ASSERT_EQ(floorGroups.size(), 1u);
  EXPECT_GE(tetrahedronGroups.size(), 4u);
  Scene floorOnly;
  floorOnly.meshes.push_back(scene.meshes[0]);
  EXPECT_EQ(rg.groups[std::size_t(*floorGroups.begin())].count,
            gatherOccluders(floorOnly, nullptr, true, true).size());
}

// The number of each mesh's first triangle in the scene's numbering (ReceiverGroups::ofTriangle).
std::vector<std::size_t> firstTriangles(const Scene& scene) {
  std::vector<std::size_t> first;
  std::size_t total = 0;
  for (const Mesh& m : scene.meshes) first.push_back(total), total += m.indices.size() / 3;
  return first;
}

// A random point of a random triangle of m (the triangle's number written to t), with the
// triangle's normal.
vec3 randomPointOn(const Mesh& m, std::mt19937& rng, vec3& N, std::size_t& t) {
  std::uniform_real_distribution<float> U(0.0f, 1.0f);
  t = std::size_t(U(rng) * float(m.indices.size() / 3)) % (m.indices.size() / 3);
  const vec3 p0 = m.positions[m.indices[3 * t]], p1 = m.positions[m.indices[3 * t + 1]],
             p2 = m.positions[m.indices[3 * t + 2]];
  float u = U(rng), v = U(rng);
  if (u + v > 1.0f) u = 1.0f - u, v = 1.0f - v;
  N = glm::normalize(glm::cross(p1 - p0, p2 - p0));
  return p0 + u * (p1 - p0) + v * (p2 - p0);
}

TEST(Occluders, ReceiverGroupsChangeNoShadow) {
  std::mt19937 rng(47);
  std::uniform_real_distribution<float> U(0.0f, 1.0f);
  const ChebFit fit = fitSpecularLobe(20.0f, {});
  long compared = 0, shadowed = 0, skippedAway = 0, wrongSkips = 0;
  long testedWith = 0, testedWithout = 0, withGroup = 0;
  for (int trial = 0; trial < 4; ++trial) {
    Scene scene;
    scene.materials.push_back(Material{});
    scene.meshes.push_back(tiledFloor(10, 3.0f, -0.5f));
    for (int k = 0; k < 20; ++k) {
      const vec3 c(4.0f * U(rng) - 2.0f, 2.0f * U(rng) - 0.3f, 4.0f * U(rng) - 2.0f);
      const float r = 0.1f + 0.25f * U(rng);
      Mesh m = k % 3 == 2   ? meshOf(shapes::sierpinskiTetrahedron(2), vec3(0.0f), 0.5f)
               : k % 3 == 1 ? meshOf(shapes::box(vec3(r, 0.5f * r + 0.02f, 1.5f * r)))
                            : meshOf(shapes::cone(r, r, 0.3f + U(rng), 12));
      const glm::mat3 turn(glm::rotate(glm::mat4(1.0f), 6.0f * U(rng),
                                       glm::normalize(vec3(U(rng), U(rng), U(rng)) + 0.01f)));
      for (vec3& p : m.positions) p = c + turn * p;
      scene.meshes.push_back(m);
    }
    const vec3 a(-3.0f, 3.0f + U(rng), -1.0f + 2.0f * U(rng)), b(3.0f, 3.0f + U(rng), U(rng));
    const vec3 a2(-3.0f, 0.5f, 0.0f), b2(3.0f, 0.8f, 0.3f);  // among the occluders
    LightBuffers buffers;
    ReceiverGroups rg;
    buffers.occluders = gatherOccluders(scene, &buffers.solids, true, true, &rg);
    const std::vector<GpuLinearLight> lights = lightsOf(buffers, a, b, a2, b2, vec3(0, 4, 0));
    const Shading shading{buffers, lights, &rg.groups};
    // A wrong group for the negative control: every fragment skips it, whatever its plane.
    std::vector<GpuReceiverGroup> forced = rg.groups;
    for (GpuReceiverGroup& g : forced) g.lo = g.hi = 1e30f;
    const Shading forcing{buffers, lights, &forced};
    const std::vector<std::size_t> firstTriangle = firstTriangles(scene);
    for (int f = 0; f < 3000; ++f) {
      // A point of a random triangle; its normal either way (a two-sided surface's back).
      const std::size_t k = f % 3 ? 0 : 1 + std::size_t(U(rng) * 20.0f) % 20;
      std::size_t t;
      vec3 N;
      const vec3 P = randomPointOn(scene.meshes[k], rng, N, t);
      if (f % 7 == 3) N = -N;
      const int group = rg.ofTriangle[firstTriangle[k] + t];  // -1 off the floor and pyramids
      withGroup += group >= 0;
      // Another group, forced to be skipped.
      const int other = int((std::size_t(group + 1) + std::size_t(f)) % rg.groups.size());
      for (std::size_t l = 0; l < 2; ++l) {
        const vec4 with = shading.linearOn(group, l, P, N, fit);
        const vec4 without = shading.linearOn(-1, l, P, N, fit);
        const vec4 open = shared::linearLightShadowed(P, N, N, lights[l], fit, false);
        if (with.w != 0.0f || without.w != 0.0f) continue;  // past the walks' bound
        ++compared;
        shadowed += without.x < 0.999f * open.x;
        testedWith += long(with.z);
        testedWithout += long(without.z);
        ASSERT_NEAR(with.x, without.x, 1e-5f * (1.0f + open.x)) << "trial " << trial << " f " << f;
        ASSERT_NEAR(with.y, without.y, 1e-5f * (1.0f + open.y)) << "trial " << trial << " f " << f;
        const vec4 wrong = forcing.linearOn(other, l, P, N, fit);
        skippedAway += wrong.z < without.z;
        wrongSkips += std::abs(wrong.x - without.x) > 1e-3f * (1.0f + open.x);
      }
    }
  }
  EXPECT_GT(compared, 20000);
  EXPECT_GT(shadowed, 3000);
  EXPECT_GT(withGroup, 7000);
  // The groups spare tests (the floor's own quads, a pyramid's own plane)...
  EXPECT_LT(double(testedWith), 0.9 * double(testedWithout));
  // ... and skipping a group the light triangle does not clear shows in the shadows.
  EXPECT_GT(skippedAway, 1000);
  EXPECT_GT(wrongSkips, 100);
  std::printf(
      "%ld fragments compared, %ld shadowed; tested %ld with groups, %ld without; a "
      "wrong skip changed %ld\n",
      compared, shadowed, testedWith, testedWithout, wrongSkips);
}

// A wall w x h (in x and y, facing +z) with a window [x0, x1] x [y0, y1], as a modeller
// triangulates it: the frame around the window in 8 long triangles (4 quads once paired).
shapes::MeshData wallWithAWindow(float w, float h, float x0, float x1, float y0, float y1) {
  shapes::MeshData d;
  const vec3 outer[4] = {{0, 0, 0}, {w, 0, 0}, {w, h, 0}, {0, h, 0}};
  const vec3 inner[4] = {{x0, y0, 0}, {x1, y0, 0}, {x1, y1, 0}, {x0, y1, 0}};
  for (int k = 0; k < 4; ++k) {
    d.addConvexPolygon({outer[k], outer[(k + 1) % 4], inner[(k + 1) % 4]});
    d.addConvexPolygon({outer[k], inner[(k + 1) % 4], inner[k]});
  }
  return d;
}

// A wall along a light is cut into strips along its axis (plane_strips.h): 4 around its window,
// each with its corners at two heights; a light at right angles to it leaves its faces (the
// frame's 8 triangles paired into 4 quads, two of them with corners at four heights).
TEST(Occluders, WallsAlongALightAreCutIntoStrips) {
  for (const bool alongTheWall : {true, false}) {
    Mesh m = meshOf(wallWithAWindow(4.0f, 2.5f, 1.0f, 2.0f, 0.8f, 2.0f),
                    vec3(7000.0f, 100.0f, -4000.0f), 1000.0f);
    Scene scene;
    scene.materials.push_back(Material{});
    scene.meshes.push_back(m);
    LinearLight light;
    light.a = vec3(7000.0f, 2000.0f, -3000.0f);
    light.b = light.a + (alongTheWall ? vec3(3000.0f, 0.0f, 0.0f) : vec3(0.0f, 0.0f, 3000.0f));
    scene.linearLights.push_back(light);
    std::vector<SolidBounds> solids;
    ReceiverGroups receivers;
    const std::vector<GpuOccluder> occluders =
        gatherOccluders(scene, &solids, true, true, &receivers);
    ASSERT_EQ(receivers.groups.size(), 1u);
    const GpuReceiverGroup& g = receivers.groups[0];
    EXPECT_EQ(g.count, 4u);
    EXPECT_EQ(occluders.size(), std::size_t(g.count));
    EXPECT_EQ(occluderCount(scene), occluders.size());
    for (const std::int32_t t : receivers.ofTriangle) EXPECT_EQ(t, 0);
    EXPECT_LE(g.lo, 0.0f);
    EXPECT_GE(g.hi, 0.0f);
    int moreHeights = 0;
    for (const GpuOccluder& o : occluders) {
      glm::dvec3 c[4];
      const int k = polygonCorners(o, c);
      std::vector<double> heights;
      for (int i = 0; i < k; ++i) heights.push_back(std::round(c[i].y));
      std::sort(heights.begin(), heights.end());
      heights.erase(std::unique(heights.begin(), heights.end()), heights.end());
      moreHeights += heights.size() > 2;
    }
    EXPECT_EQ(moreHeights, alongTheWall ? 0 : 2);
  }
}

// A wall whose corner is doubled a float step or so apart (a modeller's sliver), fanned from the
// opposite corner, with a tube in its plane's directions at angles to its edges: every quad,
// paired or a strip, rebuilds its fourth corner with weights of at most 4 (a quad begun from a
// short side was fitted with weights of 1e4 and more, and let the light through the wall), and
// the strips shadow as the faces do.
TEST(Occluders, QuadsAreFittedFromTheirLongSides) {
  const ChebFit fit = fitSpecularLobe(20.0f, {});
  for (const float degrees : {0.0f, 30.0f, 60.0f, 75.0f}) {
    Mesh m;
    std::vector<vec3> ring = {vec3(4.0f - 2e-5f, 0, 0), vec3(4.0f, 2e-5f, 0)};
    for (int j = 1; j <= 10; ++j) ring.push_back(vec3(4.0f, 0.25f * float(j), 0));
    for (int i = 15; i >= 0; --i) ring.push_back(vec3(0.25f * float(i), 2.5f, 0));
    for (std::size_t k = 0; k + 1 < ring.size(); ++k)
      for (const vec3& p : {vec3(0.0f), ring[k], ring[k + 1]}) {
        m.indices.push_back(std::uint32_t(m.positions.size()));
        m.positions.push_back(p);
        m.normals.push_back(vec3(0, 0, 1));
      }
    Scene scene;
    scene.materials.push_back(Material{});
    scene.meshes.push_back(m);
    const float t = glm::radians(degrees);
    const vec3 dir(std::cos(t), std::sin(t), 0.0f);
    LinearLight light;
    light.a = vec3(2.0f, 1.25f, 1.5f) - 1.5f * dir;
    light.b = light.a + 3.0f * dir;
    scene.linearLights.push_back(light);
    Scene noLights = scene;
    noLights.linearLights.clear();
    LightBuffers faces, strips;
    ReceiverGroups facesGroups, stripsGroups;
    faces.occluders = gatherOccluders(noLights, &faces.solids, true, true, &facesGroups);
    strips.occluders = gatherOccluders(scene, &strips.solids, true, true, &stripsGroups);
    for (const LightBuffers* b : {&faces, &strips})
      for (const GpuOccluder& o : b->occluders)
        if (shared::occluderKind(o) == shared::LINEA_OCCLUDER_QUAD) {
          EXPECT_LE(std::abs(o.p1.w), 4.0f) << degrees << " degrees";
          EXPECT_LE(std::abs(o.p2.w), 4.0f) << degrees << " degrees";
        }
    const std::vector<GpuLinearLight> lf = {gpuLinearLight(
        light.a, light.b, vec3(1), appendLinearLightCells(faces, light.a, light.b, 36), 36)};
    const std::vector<GpuLinearLight> ls = {gpuLinearLight(
        light.a, light.b, vec3(1), appendLinearLightCells(strips, light.a, light.b, 36), 36)};
    std::mt19937 rng(1);
    std::uniform_real_distribution<float> U(0.0f, 1.0f);
    long compared = 0, shadowed = 0;
    for (int i = 0; i < 20000; ++i) {
      const vec3 P(-1.0f + 6.0f * U(rng), -0.5f + 3.5f * U(rng), -0.3f - 0.7f * U(rng));
      const vec3 N(0, 0, 1);
      const vec4 rf = Shading{faces, lf}.linear(0, P, N, fit);
      const vec4 rs = Shading{strips, ls}.linear(0, P, N, fit);
      const vec4 open = shared::linearLightShadowed(P, N, N, lf[0], fit, false);
      if (rf.w != 0.0f || rs.w != 0.0f) continue;
      ++compared;
      shadowed += rf.x < 0.999f * open.x;
      ASSERT_NEAR(rs.x, rf.x, 1e-3f * (1e-6f + open.x))
          << degrees << " degrees, P " << P.x << " " << P.y << " " << P.z;
    }
    EXPECT_GT(compared, 15000);
    EXPECT_GT(shadowed, 5000);
  }
}

// Walls cut into strips along the lights' axes (plane_strips.h) shadow as their faces do, with
// their receiver groups too (a fragment on the wall's own triangles skips its strips).
TEST(Occluders, StripsShadowAsTheirFaces) {
  std::mt19937 rng(53);
  std::uniform_real_distribution<float> U(0.0f, 1.0f);
  const ChebFit fit = fitSpecularLobe(20.0f, {});
  long compared = 0, shadowed = 0, differ = 0, testedFaces = 0, testedStrips = 0;
  std::size_t facesCount = 0, stripsCount = 0;
  for (int trial = 0; trial < 4; ++trial) {
    Scene scene;
    scene.materials.push_back(Material{});
    scene.meshes.push_back(tiledFloor(6, 3.0f, -0.5f));
    for (int k = 0; k < 8; ++k) {
      const float w = 1.0f + U(rng), h = 1.0f + U(rng);
      const float x0 = 0.1f + 0.3f * U(rng) * w, x1 = x0 + (0.2f + 0.4f * U(rng)) * w;
      const float y0 = 0.1f + 0.3f * U(rng) * h, y1 = y0 + (0.2f + 0.4f * U(rng)) * h;
      Mesh m = meshOf(wallWithAWindow(w, h, x0, x1, y0, y1));
      // Most along the lights (x), some across them; each either way round.
      const float angle = (k % 4 == 3 ? 1.5707963f : 0.0f) + (k % 2 ? 3.1415927f : 0.0f);
      const glm::mat3 turn(glm::rotate(glm::mat4(1.0f), angle, vec3(0, 1, 0)));
      const vec3 c(4.0f * U(rng) - 2.5f, -0.5f, 4.0f * U(rng) - 2.0f);
      for (vec3& p : m.positions) p = c + turn * p;
      scene.meshes.push_back(m);
    }
    const vec3 a(-3.0f, 2.6f + U(rng), -1.0f + 2.0f * U(rng)), b(3.0f, a.y, a.z);
    const vec3 a2(-3.0f, 0.5f, 0.0f), b2(3.0f, 0.5f, 0.0f);  // among the walls
    for (const auto& [p, q] : {std::pair{a, b}, std::pair{a2, b2}}) {
      LinearLight light;
      light.a = p;
      light.b = q;
      scene.linearLights.push_back(light);
    }
    LightBuffers faces, strips;
    ReceiverGroups facesGroups, stripsGroups;
    Scene noLights = scene;
    noLights.linearLights.clear();  // no axis to cut along: the faces kept
    faces.occluders = gatherOccluders(noLights, &faces.solids, true, true, &facesGroups);
    strips.occluders = gatherOccluders(scene, &strips.solids, true, true, &stripsGroups);
    facesCount += faces.occluders.size();
    stripsCount += strips.occluders.size();
    ASSERT_EQ(facesGroups.ofTriangle, stripsGroups.ofTriangle);
    const vec3 X(0.5f, 3.5f, 0.5f);
    const std::vector<GpuLinearLight> lf = lightsOf(faces, a, b, a2, b2, X);
    const std::vector<GpuLinearLight> ls = lightsOf(strips, a, b, a2, b2, X);
    const Shading withFaces{faces, lf, &facesGroups.groups};
    const Shading withStrips{strips, ls, &stripsGroups.groups};
    const std::vector<std::size_t> firstTriangle = firstTriangles(scene);
    for (int f = 0; f < 3000; ++f) {
      // A point of a random triangle of the floor or a wall; its normal either way.
      const std::size_t k = f % 2 ? 0 : 1 + std::size_t(U(rng) * 8.0f) % 8;
      std::size_t t;
      vec3 N;
      const vec3 P = randomPointOn(scene.meshes[k], rng, N, t);
      if (f % 4 == 2) N = -N;
      const int group = stripsGroups.ofTriangle[firstTriangle[k] + t];
      for (std::size_t l = 0; l < 2; ++l) {
        const vec4 rf = withFaces.linearOn(group, l, P, N, fit);
        const vec4 rs = withStrips.linearOn(group, l, P, N, fit);
        const vec4 open = shared::linearLightShadowed(P, N, N, lf[l], fit, false);
        if (rf.w != 0.0f || rs.w != 0.0f) continue;  // past the walks' bound
        ++compared;
        shadowed += rf.x < 0.999f * open.x;
        testedFaces += long(rf.z);
        testedStrips += long(rs.z);
        differ += std::abs(rs.x - rf.x) > 1e-4f * (1.0f + open.x) ||
                  std::abs(rs.y - rf.y) > 1e-4f * (1.0f + open.y);
        ASSERT_NEAR(rs.x, rf.x, 1e-3f * (1.0f + open.x)) << "trial " << trial << " f " << f;
        ASSERT_NEAR(rs.y, rf.y, 1e-3f * (1.0f + open.y)) << "trial " << trial << " f " << f;
      }
    }
  }
  EXPECT_GT(compared, 15000);
  EXPECT_GT(shadowed, 3000);
  EXPECT_LE(differ, compared / 2000) << "fragments beyond 1e-4 of the faces' value";
  // The walls along the lights are cut (the floor and those across the lights are not) ...
  EXPECT_LT(stripsCount, facesCount);
  // ... and their strips spare tests.
  EXPECT_LT(double(testedStrips), 0.95 * double(testedFaces));
  std::printf(
      "occluders %zu as faces, %zu with strips; %ld fragments compared, %ld shadowed, %ld "
      "beyond 1e-4; tested %ld with faces, %ld with strips\n",
      facesCount, stripsCount, compared, shadowed, differ, testedFaces, testedStrips);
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
    const std::vector<GpuLinearLight> lf = lightsOf(full, a, b, a2, b2, X);
    const std::vector<GpuLinearLight> lc = lightsOf(culled, a, b, a2, b2, X);
    kept += culled.entries.size();
    all += full.entries.size();
    const GpuPointLight point = pointLightAt(X);
    for (int f = 0; f < 3000; ++f) {
      // Receivers on the solids' surfaces and on a floor.
      vec3 P, N;
      randomReceiver(scene, f, rng, P, N);
      for (std::size_t l = 0; l < 2; ++l) {
        const ShadedTwice r = shadeTwice({full, lf}, {culled, lc}, l, P, N, fit);
        if (!r.valid) continue;
        ++compared;
        const vec4 &rf = r.first, &rc = r.second, &unshadowed = r.open;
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

// The screen tiles' lists leave out the faces of solids that no point of a tile faces, where
// no light triangle of the tile reaches an opening (tile_lists.cpp, SolidFacing): the shading
// through them is each fragment's own walk over every face, on random scenes of open tubes and
// cones (some beside the light, as a desk lamp's arm; one around a light), trays (boxes without
// their lids) and closed boxes (one around a light), with receivers on their surfaces from either
// side (inside the tubes too) and on a floor.
TEST(Occluders, FacesNoPointOfATileFacesChangeNoShadow) {
  std::mt19937 rng(59);
  std::uniform_real_distribution<float> U(0.0f, 1.0f);
  const ChebFit fit = fitSpecularLobe(20.0f, {});
  long compared = 0, shadowed = 0, beyond = 0;
  double worst = 0.0;
  std::size_t listed = 0, listedAll = 0;
  for (int trial = 0; trial < 4; ++trial) {
    Scene scene;
    scene.materials.push_back(Material{});
    const vec3 a(-2.0f, 2.5f + U(rng), -0.5f + U(rng)), b(2.0f, 2.5f + U(rng), U(rng));
    const vec3 a2(-2.0f, 0.8f, 0.0f), b2(2.0f, 1.0f, 0.3f);
    for (int k = 0; k < 24; ++k) {
      const glm::mat3 turn(glm::rotate(glm::mat4(1.0f), 6.0f * U(rng),
                                       glm::normalize(vec3(U(rng), U(rng), U(rng)) + 0.01f)));
      const float r = 0.03f + 0.15f * U(rng);
      Mesh m = k % 4 == 3   ? meshOf(shapes::box(vec3(r, 0.5f * r + 0.02f, 1.5f * r)))
               : k % 4 == 2 ? without(meshOf(shapes::box(vec3(1.5f * r, r, r))), vec3(0, 1, 0))
                            : meshOf(shapes::cone(r, k % 4 ? r : 0.5f * r, 0.3f + U(rng), 16));
      // Beside the upper light (a lamp's arm), or anywhere between the lights and the floor.
      const vec3 c = k < 4 ? glm::mix(a, b, U(rng)) + vec3(0.0f, 0.05f + 0.1f * U(rng), 0.1f)
                           : vec3(4.0f * U(rng) - 2.0f, 2.0f * U(rng), 4.0f * U(rng) - 2.0f);
      for (vec3& p : m.positions) p = c + turn * p;
      scene.meshes.push_back(m);
    }
    // A tube around the lower light's middle: the light runs through it.
    {
      Mesh m = meshOf(shapes::cone(0.15f, 0.15f, 0.8f, 16));
      const vec3 axis = glm::normalize(b2 - a2), mid = 0.5f * (a2 + b2) - 0.4f * axis;
      const vec3 side = glm::normalize(glm::cross(axis, vec3(0, 0, 1))),
                 front = glm::cross(side, axis);
      for (vec3& p : m.positions) p = mid + p.x * side + p.y * axis + p.z * front;
      scene.meshes.push_back(m);
    }
    // A closed box the lower light runs through (its cells keep all its faces; the tiles
    // outside it leave out those turned away).
    scene.meshes.push_back(meshOf(shapes::box(vec3(0.2f, 0.1f, 0.15f)), glm::mix(a2, b2, 0.85f)));
    scene.meshes.push_back(meshOf(shapes::square(), vec3(0, -0.5f, 0), 6.0f));  // the floor
    LightBuffers full, culled;
    full.occluders = gatherOccluders(scene, nullptr, false, true);
    culled.occluders = gatherOccluders(scene, &culled.solids, false, true);
    ASSERT_EQ(culled.solids.size(), scene.meshes.size() - 1);
    std::vector<GpuLinearLight> lf, lc;
    for (const auto& [p, q] : {std::pair{a, b}, std::pair{a2, b2}}) {
      lf.push_back(gpuLinearLight(p, q, vec3(1), appendLinearLightCells(full, p, q, 36), 36));
      lc.push_back(gpuLinearLight(p, q, vec3(1), appendLinearLightCells(culled, p, q, 36), 36));
    }
    // The G-buffer: in each block of 4 x 4 pixels a small patch on a receiver (from either
    // side of a mesh's surface, or on the floor), or scattered points (tiles across depths).
    const int w = 48, h = 36;
    std::vector<vec4> positions(std::size_t(w * h), vec4(0.0f)), normals(positions.size());
    for (int by = 0; by < h; by += 4)
      for (int bx = 0; bx < w; bx += 4) {
        vec3 P, N;
        randomReceiver(scene, int(U(rng) * 1000.0f), rng, P, N);
        if (U(rng) < 0.3f) N = -N;
        const bool scattered = U(rng) < 0.15f;
        const vec3 du = 0.004f * glm::normalize(glm::cross(N, vec3(0.3f, 0.5f, 0.8f))),
                   dv = glm::cross(N, du);
        for (int y = by; y < by + 4; ++y)
          for (int x = bx; x < bx + 4; ++x) {
            vec3 p = P + float(x - bx) * du + float(y - by) * dv, n = N;
            if (scattered) randomReceiver(scene, int(U(rng) * 1000.0f), rng, p, n);
            positions[std::size_t(y * w + x)] = vec4(p, 1.0f);
            normals[std::size_t(y * w + x)] = vec4(n, 0.0f);
          }
      }
    const PositionImage image{positions.data(), w, h, normals.data()};
    const TileLists tiles = buildTileLists(culled, lc, 2, image, 4);
    LightBuffers noSolids = culled;
    noSolids.solids.clear();  // the same cells, no face left out by the tiles
    const TileLists allFaces = buildTileLists(noSolids, lc, 2, image, 4);
    listed += tiles.entries.size();
    listedAll += allFaces.entries.size();
    std::vector<GpuCell> cells = culled.cells;
    std::vector<GpuCellEntry> entries = culled.entries;
    for (GpuCell c : tiles.cells) {
      c.first += unsigned(culled.entries.size());
      cells.push_back(c);
    }
    entries.insert(entries.end(), tiles.entries.begin(), tiles.entries.end());
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const vec3 P(positions[std::size_t(y * w + x)]), N(normals[std::size_t(y * w + x)]);
        for (std::size_t l = 0; l < 2; ++l) {
          const vec4 own = Shading{full, lf}.linear(l, P, N, fit);
          const vec4 open = shared::linearLightShadowed(P, N, N, lf[l], fit, false);
          vec4 got;
          {
            const shared::ShadowBufferBinding bind(
                {lc.data(), culled.occluders.data(), cells.data(), entries.data()});
            got = shared::linearLightShadowedIn(
                P, N, N, lc[l], fit, true,
                int(culled.cells.size() + tiles.cellOf(x / 4, y / 4, int(l))), -1);
          }
          if (own.w != 0.0f || got.w != 0.0f) continue;  // past the walks' bound
          ++compared;
          shadowed += own.x < 0.999f * open.x;
          const double d = std::max(std::abs(got.x - own.x) / (1.0f + open.x),
                                    std::abs(got.y - own.y) / (1.0f + open.y));
          worst = std::max(worst, d);
          beyond += d > 1e-5;
          ASSERT_LT(d, 1e-3) << "trial " << trial << " pixel " << x << "," << y << " light " << l;
        }
      }
  }
  std::printf(
      "%ld fragment-lights compared, %ld shadowed, %ld beyond 1e-5 (worst %.2g); tile "
      "lists %zu entries, %zu with every face\n",
      compared, shadowed, beyond, worst, listed, listedAll);
  EXPECT_GT(compared, 10000);
  EXPECT_GT(shadowed, compared / 5);
  EXPECT_LT(beyond, compared / 1000);
  EXPECT_LT(double(listed), 0.95 * double(listedAll));  // faces were left out
}

}  // namespace
}  // namespace linea
