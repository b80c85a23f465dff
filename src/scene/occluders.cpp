#include "scene/occluders.h"

namespace linea {

namespace {

template <typename F>
void forEachShadowTriangle(const Scene& scene, const F& f) {
  for (const Mesh& m : scene.meshes) {
    if (!m.castsShadows) continue;
    for (std::size_t i = 0; i + 2 < m.indices.size(); i += 3) {
      const glm::vec3& a = m.positions[m.indices[i]];
      const glm::vec3& b = m.positions[m.indices[i + 1]];
      const glm::vec3& c = m.positions[m.indices[i + 2]];
      const glm::dvec3 n = glm::cross(glm::dvec3(b) - glm::dvec3(a), glm::dvec3(c) - glm::dvec3(a));
      if (!(glm::dot(n, n) > 0.0)) continue;
      f(a, b, c);
    }
  }
}

}  // namespace

std::vector<GpuOccluder> gatherOccluders(const Scene& scene) {
  std::vector<GpuOccluder> out;
  forEachShadowTriangle(scene, [&](const glm::vec3& a, const glm::vec3& b, const glm::vec3& c) {
    out.push_back(triangleOccluder(a, b, c));
  });
  for (const SphereOccluder& s : scene.spheres) out.push_back(sphereOccluder(s.center, s.radius));
  return out;
}

reference::Occluders referenceOccluders(const Scene& scene) {
  reference::Occluders out;
  forEachShadowTriangle(scene, [&](const glm::vec3& a, const glm::vec3& b, const glm::vec3& c) {
    out.triangles.push_back({glm::dvec3(a), glm::dvec3(b), glm::dvec3(c)});
  });
  for (const SphereOccluder& s : scene.spheres)
    out.spheres.push_back({glm::dvec3(s.center), double(s.radius)});
  return out;
}

}  // namespace linea
