// Tests of the tessellated shapes against their analytic areas and volumes, and of the ear
// clipper against random concave polygons.
#include "scene/shapes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

namespace linea::shapes {
namespace {

constexpr double kPi = std::numbers::pi;

glm::dvec3 corner(const MeshData& m, std::size_t t, int k) {
  return glm::dvec3(m.positions[m.indices[3 * t + std::size_t(k)]]);
}

double area(const MeshData& m) {
  double a = 0.0;
  for (std::size_t t = 0; t < m.triangleCount(); ++t)
    a += 0.5 * glm::length(glm::cross(corner(m, t, 1) - corner(m, t, 0),
                                      corner(m, t, 2) - corner(m, t, 0)));
  return a;
}

// Signed volume by the divergence theorem: positive when the faces wind outward.
double volume(const MeshData& m) {
  double v = 0.0;
  for (std::size_t t = 0; t < m.triangleCount(); ++t)
    v += glm::dot(corner(m, t, 0), glm::cross(corner(m, t, 1), corner(m, t, 2))) / 6.0;
  return v;
}

// Unit normals, one per vertex, on the front side of each triangle's winding.
void expectConsistent(const MeshData& m, double minDot = 0.0) {
  ASSERT_EQ(m.positions.size(), m.normals.size());
  ASSERT_EQ(m.indices.size() % 3, 0u);
  for (std::uint32_t i : m.indices) ASSERT_LT(i, m.positions.size());
  for (const glm::vec3& n : m.normals) EXPECT_NEAR(glm::length(n), 1.0f, 1e-5f);
  for (std::size_t t = 0; t < m.triangleCount(); ++t) {
    const glm::dvec3 face =
        glm::cross(corner(m, t, 1) - corner(m, t, 0), corner(m, t, 2) - corner(m, t, 0));
    ASSERT_GT(glm::length(face), 0.0) << "degenerate triangle " << t;
    for (int k = 0; k < 3; ++k)
      EXPECT_GT(
          glm::dot(glm::normalize(face), glm::dvec3(m.normals[m.indices[3 * t + std::size_t(k)]])),
          minDot)
          << "triangle " << t << " winds against its normals";
  }
}

TEST(Shapes, BoxIsClosedAndOutward) {
  const MeshData m = box({1.0f, 2.0f, 3.0f});
  expectConsistent(m, 0.9999);
  EXPECT_EQ(m.triangleCount(), 12u);
  EXPECT_NEAR(volume(m), 48.0, 1e-9);
  EXPECT_NEAR(area(m), 2.0 * (8.0 + 24.0 + 12.0), 1e-9);
}

TEST(Shapes, SphereConvergesToItsVolume) {
  const MeshData coarse = uvSphere(16, 8), fine = uvSphere(64, 32);
  expectConsistent(coarse);
  expectConsistent(fine);
  for (const glm::vec3& p : fine.positions) EXPECT_NEAR(glm::length(p), 1.0f, 1e-6f);
  const double exact = 4.0 / 3.0 * kPi;
  EXPECT_LT(volume(fine), exact);  // inscribed
  EXPECT_NEAR(volume(fine), exact, 0.01 * exact);
  EXPECT_LT(exact - volume(fine), exact - volume(coarse));
}

TEST(Shapes, DiskSquareAndConeAreas) {
  const MeshData d = disk(256);
  expectConsistent(d, 0.9999);
  EXPECT_NEAR(area(d), kPi, 1e-3);
  for (const glm::vec3& n : d.normals) EXPECT_GT(n.y, 0.9999f);
  const MeshData s = square();
  expectConsistent(s, 0.9999);
  EXPECT_NEAR(area(s), 4.0, 1e-9);
  // Lateral area of a frustum: pi (r0 + r1) slant.
  const MeshData c = cone(1.0f, 0.5f, 2.0f, 256);
  expectConsistent(c);
  EXPECT_NEAR(area(c), kPi * 1.5 * std::sqrt(4.0 + 0.25), 1e-3 * area(c));
}

TEST(Shapes, BezierPatchOfAPlaneIsThePlane) {
  // Control points on a uniform grid of the plane y = 0.5 x: the patch is that plane.
  std::array<glm::vec3, 16> cp;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) {
      const float x = float(c) / 3.0f, z = -float(r) / 3.0f;
      cp[std::size_t(r * 4 + c)] = {x, 0.5f * x, z};
    }
  const MeshData m = bezierPatch(cp, 8);
  expectConsistent(m, 0.9999);
  EXPECT_EQ(m.triangleCount(), 2u * 64u);
  for (const glm::vec3& p : m.positions) EXPECT_NEAR(p.y, 0.5f * p.x, 1e-6f);
  EXPECT_NEAR(area(m), std::sqrt(1.25), 1e-5);
  const glm::vec3 n = glm::normalize(glm::vec3(-0.5f, 1.0f, 0.0f));
  for (const glm::vec3& v : m.normals) EXPECT_GT(glm::dot(v, n), 0.99999f);
}

TEST(Shapes, SierpinskiTetrahedron) {
  for (int level = 1; level <= 5; ++level) {
    const MeshData m = sierpinskiTetrahedron(level);
    expectConsistent(m, 0.9999);
    EXPECT_EQ(m.triangleCount(), std::size_t(1) << (2 * level)) << "level " << level;
    // Each level replaces a tetrahedron by 4 half-size copies, each of a quarter of its area:
    // the total stays that of the regular tetrahedron of circumradius 1 (edge sqrt(8/3)).
    EXPECT_NEAR(area(m), std::sqrt(3.0) * 8.0 / 3.0, 1e-5 * area(m));
    for (const glm::vec3& p : m.positions) EXPECT_LE(glm::length(p), 1.0f + 1e-5f);
  }
}

// Random star-shaped polygons (concave, corners sorted by angle around the origin) in a random
// plane: the ear clipper must give n - 2 triangles, facing the front, covering exactly the area.
TEST(Shapes, EarClippingOfRandomConcavePolygons) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 3 + int(u(rng) * 60);
    const glm::dvec3 normal =
        glm::normalize(glm::dvec3(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5) + glm::dvec3(1e-3));
    const glm::dvec3 t = glm::normalize(
        glm::cross(normal, std::abs(normal.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0)));
    const glm::dvec3 b = glm::cross(normal, t);
    std::vector<glm::dvec3> poly;
    double exact = 0.0;
    std::vector<double> radius(static_cast<std::size_t>(n));
    for (double& r : radius) r = 0.2 + u(rng);
    for (int k = 0; k < n; ++k) {
      const double a = 2.0 * kPi * k / n;
      poly.push_back(radius[std::size_t(k)] * (std::cos(a) * t + std::sin(a) * b));
    }
    for (int k = 0; k < n; ++k)
      exact +=
          0.5 * radius[std::size_t(k)] * radius[std::size_t((k + 1) % n)] * std::sin(2.0 * kPi / n);
    const std::vector<std::uint32_t> tris = triangulatePolygon(poly, normal);
    ASSERT_EQ(tris.size(), 3u * std::size_t(n - 2)) << "trial " << trial;
    double sum = 0.0;
    for (std::size_t i = 0; i < tris.size(); i += 3) {
      const glm::dvec3 f =
          glm::cross(poly[tris[i + 1]] - poly[tris[i]], poly[tris[i + 2]] - poly[tris[i]]);
      EXPECT_GT(glm::dot(f, normal), 0.0) << "trial " << trial;
      sum += 0.5 * glm::length(f);
    }
    EXPECT_NEAR(sum, exact, 1e-9 * exact) << "trial " << trial << ", " << n << " corners";
  }
}

TEST(Shapes, EarClippingRejectsDegeneratePolygons) {
  EXPECT_TRUE(triangulatePolygon({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}, {0, 0, 1}).empty());
  EXPECT_TRUE(triangulatePolygon({{0, 0, 0}, {1, 0, 0}}, {0, 0, 1}).empty());
}

}  // namespace
}  // namespace linea::shapes
