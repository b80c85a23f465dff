// Tests of the lights' drawn tubes: the mesh is a closed cylinder of the right radius around
// the segment, facing out, and its radiance is I / (2 radius).
#include "scene/lamps.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <utility>

namespace linea {
namespace {

// Distance from X to the line through a and b.
float distanceToLine(glm::vec3 x, glm::vec3 a, glm::vec3 b) {
  const glm::vec3 u = glm::normalize(b - a);
  const glm::vec3 d = x - a;
  return glm::length(d - glm::dot(d, u) * u);
}

TEST(Lamps, DefaultRadiusIsAT8TubesProportion) {
  LinearLight l;
  l.a = {0, 0, 0};
  l.b = {1.5f, 0, 0};
  EXPECT_NEAR(lampRadius(l), 0.013f, 1e-6f);
  l.b = {0, 0, 1500.0f};  // millimetres: the same proportion
  EXPECT_NEAR(lampRadius(l), 13.0f, 1e-3f);
  l.radius = 2.0f;
  EXPECT_EQ(lampRadius(l), 2.0f);
}

TEST(Lamps, RadianceMatchesTheLineSeenBroadside) {
  LinearLight l;
  l.a = {0, 0, 0};
  l.b = {2, 0, 0};
  l.intensity = {4, 2, 1};
  l.radius = 0.05f;
  // Broadside, the tube covers 2r of the view per unit of length: radiance * 2r = I.
  const glm::vec3 L = lampRadiance(l) * (2.0f * l.radius);
  EXPECT_NEAR(L.x, 4.0f, 1e-5f);
  EXPECT_NEAR(L.y, 2.0f, 1e-5f);
  EXPECT_NEAR(L.z, 1.0f, 1e-5f);
}

// For lights along every axis and askew: every vertex of the side lies at the radius from the
// line and between the end planes, the caps at the end planes within the radius; normals are
// unit and outward; every triangle faces out (counter-clockwise from outside); every edge is
// shared by exactly two triangles in opposite directions (closed and consistently wound).
TEST(Lamps, ClosedCylinderFacingOut) {
  const std::pair<glm::vec3, glm::vec3> segments[] = {{{0, 0, 0}, {1, 0, 0}},
                                                      {{0, 0, 0}, {0, 2, 0}},
                                                      {{1, 1, 1}, {1, 1, -3}},
                                                      {{-1, 2, 3}, {4, -1, 0}},
                                                      {{5, 5, 5}, {5.1f, 5, 5}}};
  for (const auto& [a, b] : segments) {
    LinearLight l;
    l.a = a;
    l.b = b;
    l.radius = 0.1f * glm::length(b - a);
    const LampMesh m = lampMesh(l, 16);
    ASSERT_EQ(m.positions.size(), m.normals.size());
    ASSERT_EQ(m.indices.size() % 3, 0u);
    ASSERT_FALSE(m.indices.empty());
    const glm::vec3 axis = glm::normalize(b - a);
    const float length = glm::length(b - a);
    for (std::size_t i = 0; i < m.positions.size(); ++i) {
      const glm::vec3 p = m.positions[i];
      const float t = glm::dot(p - a, axis);
      EXPECT_GE(t, -1e-5f * length);
      EXPECT_LE(t, length * (1 + 1e-5f));
      EXPECT_LE(distanceToLine(p, a, b), l.radius * (1 + 1e-4f));
      EXPECT_NEAR(glm::length(m.normals[i]), 1.0f, 1e-5f);
    }
    std::map<std::pair<std::uint32_t, std::uint32_t>, int> edges;
    const glm::vec3 centre = 0.5f * (a + b);
    for (std::size_t k = 0; k < m.indices.size(); k += 3) {
      const std::uint32_t i0 = m.indices[k], i1 = m.indices[k + 1], i2 = m.indices[k + 2];
      const glm::vec3 p0 = m.positions[i0], p1 = m.positions[i1], p2 = m.positions[i2];
      const glm::vec3 face = glm::cross(p1 - p0, p2 - p0);
      ASSERT_GT(glm::length(face), 0.0f);
      // Outward: away from the segment's middle, and along the vertex normals.
      const glm::vec3 c = (p0 + p1 + p2) / 3.0f;
      EXPECT_GT(glm::dot(face, c - centre), 0.0f);
      EXPECT_GT(glm::dot(face, m.normals[i0] + m.normals[i1] + m.normals[i2]), 0.0f);
      for (auto [u, v] : {std::pair{i0, i1}, {i1, i2}, {i2, i0}}) ++edges[{u, v}];
    }
    // Side and caps share positions but not vertices (their normals differ): compare edges by
    // position.
    std::map<std::pair<std::tuple<float, float, float>, std::tuple<float, float, float>>, int>
        byPos;
    auto key = [&](std::uint32_t i) {
      const glm::vec3 p = m.positions[i];
      return std::tuple{p.x, p.y, p.z};
    };
    for (const auto& [e, n] : edges) byPos[{key(e.first), key(e.second)}] += n;
    for (const auto& [e, n] : byPos) {
      EXPECT_EQ(n, 1) << "an edge used twice in the same direction";
      const auto back = byPos.find({e.second, e.first});
      EXPECT_TRUE(back != byPos.end() && back->second == 1) << "an open edge";
    }
  }
}

TEST(Lamps, DegenerateLightsGiveNoMesh) {
  LinearLight l;
  l.a = l.b = {1, 2, 3};
  EXPECT_TRUE(lampMesh(l).indices.empty());
  EXPECT_EQ(lampRadiance(l), glm::vec3(0.0f));
}

}  // namespace
}  // namespace linea
