// Random occluder scenes around a linear light, for the light buffer and grid tests.
#pragma once

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <glm/glm.hpp>

#include "core/light_buffer.h"
#include "core/shared_math.h"
#include "random_directions.h"

namespace linea::test {

struct RandomScene {
  glm::vec3 a, b;
  std::vector<GpuOccluder> occluders;
};

// Occluders of every kind the cells must handle: small and large triangles, triangles through
// the axis and across the region boundaries, spheres around the axis and far from it, boxes.
inline RandomScene randomScene(std::mt19937& rng) {
  std::uniform_real_distribution<float> U(0.0f, 1.0f);
  RandomScene s;
  const glm::vec3 mid = glm::vec3(randomUnit(rng)) * 2.0f * U(rng);
  const glm::vec3 u = glm::vec3(randomUnit(rng));
  const float L = 0.5f + 3.0f * U(rng);
  s.a = mid - 0.5f * L * u;
  s.b = mid + 0.5f * L * u;
  for (int i = 0; i < 120; ++i) {
    const float t = -0.5f + 2.0f * U(rng);
    const glm::vec3 c = glm::mix(s.a, s.b, t) + glm::vec3(randomUnit(rng)) * (3.0f * U(rng));
    const float size = i % 10 == 0 ? 8.0f * U(rng) : 0.6f * U(rng);
    s.occluders.push_back(triangleOccluder(c + size * glm::vec3(randomUnit(rng)),
                                           c + size * glm::vec3(randomUnit(rng)),
                                           c + size * glm::vec3(randomUnit(rng))));
  }
  for (int i = 0; i < 15; ++i) {
    const float t = -0.5f + 2.0f * U(rng);
    const glm::vec3 c = glm::mix(s.a, s.b, t) + glm::vec3(randomUnit(rng)) * (2.5f * U(rng));
    s.occluders.push_back(sphereOccluder(c, 0.05f + 0.5f * U(rng)));
  }
  // Boxes of any orientation, some around the axis or across the region boundaries.
  for (int i = 0; i < 15; ++i) {
    const float t = -0.5f + 2.0f * U(rng);
    const glm::vec3 c = glm::mix(s.a, s.b, t) + glm::vec3(randomUnit(rng)) * (2.5f * U(rng));
    const glm::vec3 x = glm::vec3(randomUnit(rng));
    const glm::vec3 y = glm::normalize(glm::cross(x, glm::vec3(randomUnit(rng))));
    const float size = i % 5 == 0 ? 2.0f : 0.4f;
    s.occluders.push_back(boxOccluder(c, x * (size * (0.05f + U(rng))),
                                      y * (size * (0.05f + U(rng))),
                                      glm::cross(x, y) * (size * (0.05f + U(rng)))));
  }
  return s;
}

// A triangle's or quad's extent along a->b (t: 0 at A, 1 at B), as the cells measure it to list
// it first (kLongAlongTheAxis); 0 for a sphere or a box.
inline double axialLength(const GpuOccluder& o, const glm::vec3& a, const glm::vec3& b) {
  glm::dvec3 corners[4];
  const int n = polygonCorners(o, corners);
  const glm::dvec3 A(a), ab = glm::dvec3(b) - A;
  double lo = INFINITY, hi = -INFINITY;
  for (int k = 0; k < n; ++k) {
    const double t = glm::dot(corners[k] - A, ab) / glm::dot(ab, ab);
    lo = std::min(lo, t);
    hi = std::max(hi, t);
  }
  return n > 0 ? hi - lo : 0.0;
}

// A fragment's light plane as linearLightShadowed makes it (its shadow origin O, the tangent
// plane's cut [t0, t1]); false where the light is below the tangent plane or O lies on the
// light's line.
inline bool fragmentLightPlane(const glm::vec3& P, const glm::vec3& N, const glm::vec3& a,
                               const glm::vec3& b, float& t0, float& t1, glm::vec3& O,
                               shared::LightPlane& lp) {
  const glm::vec3 Q = shared::liftOffLightLine(P, N, a, b);
  if (!shared::tangentPlaneCut(Q, N, a, b, t0, t1)) return false;
  const glm::vec3 offset = shared::shadowOffset(Q, N, a, b);
  O = Q + offset;
  return shared::lightPlaneFromShadow(Q, offset, a, b, t0, t1, lp);
}

}  // namespace linea::test
