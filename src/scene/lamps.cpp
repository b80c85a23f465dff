#include "scene/lamps.h"

#include <cmath>

namespace linea {

float lampRadius(const LinearLight& light) {
  if (light.radius > 0.0f && std::isfinite(light.radius)) return light.radius;
  return kDefaultLampRadiusPerLength * glm::length(light.b - light.a);
}

glm::vec3 lampRadiance(const LinearLight& light) {
  const float r = lampRadius(light);
  return r > 0.0f ? light.intensity / (2.0f * r) : glm::vec3(0.0f);
}

LampMesh lampMesh(const LinearLight& light, int segments) {
  LampMesh m;
  const glm::vec3 a = light.a, b = light.b;
  const float length = glm::length(b - a);
  const float r = lampRadius(light);
  if (!(length > 0.0f) || !(r > 0.0f) || segments < 3) return m;
  // A right-handed frame (e1, e2, axis): e1 x e2 = axis.
  const glm::vec3 axis = (b - a) / length;
  const glm::vec3 helper = std::abs(axis.x) < 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0);
  const glm::vec3 e1 = glm::normalize(glm::cross(axis, helper));
  const glm::vec3 e2 = glm::cross(axis, e1);
  auto around = [&](int i) {
    const float phi = 2.0f * 3.14159265358979f * float(i % segments) / float(segments);
    return std::cos(phi) * e1 + std::sin(phi) * e2;
  };
  // The side: rings at A and at B, smooth normals.
  for (int end = 0; end < 2; ++end)
    for (int i = 0; i < segments; ++i) {
      m.positions.push_back((end ? b : a) + r * around(i));
      m.normals.push_back(around(i));
    }
  const auto n = std::uint32_t(segments);
  for (std::uint32_t i = 0; i < n; ++i) {
    const std::uint32_t j = (i + 1) % n;
    // Counter-clockwise seen from outside: (a_i, a_j, b_j) and (a_i, b_j, b_i), as
    // (a_j - a_i) x (b_j - a_i) points away from the axis when e1 x e2 = axis.
    m.indices.insert(m.indices.end(), {i, j, n + j, i, n + j, n + i});
  }
  // The caps: a centre and a ring each, flat normals -axis at A and +axis at B.
  for (int end = 0; end < 2; ++end) {
    const glm::vec3 c = end ? b : a;
    const glm::vec3 normal = end ? axis : -axis;
    const auto centre = std::uint32_t(m.positions.size());
    m.positions.push_back(c);
    m.normals.push_back(normal);
    for (int i = 0; i < segments; ++i) {
      m.positions.push_back(c + r * around(i));
      m.normals.push_back(normal);
    }
    for (std::uint32_t i = 0; i < n; ++i) {
      const std::uint32_t p = centre + 1 + i, q = centre + 1 + (i + 1) % n;
      if (end)
        m.indices.insert(m.indices.end(), {centre, p, q});
      else
        m.indices.insert(m.indices.end(), {centre, q, p});
    }
  }
  return m;
}

}  // namespace linea
