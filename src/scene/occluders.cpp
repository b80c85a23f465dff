#include "scene/occluders.h"

#include <array>
#include <cstring>
#include <unordered_map>

namespace linea {

namespace {

// Calls onMesh(mesh) for every mesh that casts shadows, then f(a, b, c) for each of its
// triangles with an area.
template <typename M, typename F>
void forEachShadowTriangle(const Scene& scene, const M& onMesh, const F& f) {
  for (const Mesh& m : scene.meshes) {
    if (!m.castsShadows) continue;
    onMesh(m);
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

// A directed edge by the bits of its end points' positions.
using EdgeKey = std::array<std::uint32_t, 6>;
struct EdgeHash {
  std::size_t operator()(const EdgeKey& k) const {
    std::size_t h = 1469598103934665603ull;
    for (std::uint32_t v : k) h = (h ^ v) * 1099511628211ull;
    return h;
  }
};

EdgeKey edgeKey(const glm::vec3& a, const glm::vec3& b) {
  EdgeKey k;
  std::memcpy(k.data(), &a, sizeof a);
  std::memcpy(k.data() + 3, &b, sizeof b);
  return k;
}

}  // namespace

bool isOutwardClosedSolid(const Mesh& m) {
  if (m.indices.size() < 12) return false;  // a solid needs four faces
  std::unordered_map<EdgeKey, int, EdgeHash> edges;
  edges.reserve(m.indices.size());
  double volume = 0.0;
  for (std::size_t i = 0; i + 2 < m.indices.size(); i += 3) {
    const glm::vec3* v[3] = {&m.positions[m.indices[i]], &m.positions[m.indices[i + 1]],
                             &m.positions[m.indices[i + 2]]};
    for (int e = 0; e < 3; ++e)
      if (++edges[edgeKey(*v[e], *v[(e + 1) % 3])] > 1) return false;
    volume += glm::dot(glm::dvec3(*v[0]), glm::cross(glm::dvec3(*v[1]), glm::dvec3(*v[2])));
  }
  for (const auto& [k, count] : edges) {
    const EdgeKey reverse = {k[3], k[4], k[5], k[0], k[1], k[2]};
    if (edges.find(reverse) == edges.end()) return false;
  }
  return volume > 0.0;
}

std::vector<GpuOccluder> gatherOccluders(const Scene& scene, std::vector<SolidBounds>* solids) {
  std::vector<GpuOccluder> out;
  int solid = -1;
  forEachShadowTriangle(
      scene,
      [&](const Mesh& m) {
        solid = -1;
        if (!solids || !isOutwardClosedSolid(m)) return;
        SolidBounds b{glm::vec3(1e30f), glm::vec3(-1e30f)};
        for (const glm::vec3& p : m.positions) {
          b.lo = glm::min(b.lo, p);
          b.hi = glm::max(b.hi, p);
        }
        solid = int(solids->size());
        solids->push_back(b);
      },
      [&](const glm::vec3& a, const glm::vec3& b, const glm::vec3& c) {
        out.push_back(triangleOccluder(a, b, c, solid));
      });
  for (const SphereOccluder& s : scene.spheres) out.push_back(sphereOccluder(s.center, s.radius));
  return out;
}

reference::Occluders referenceOccluders(const Scene& scene) {
  reference::Occluders out;
  forEachShadowTriangle(
      scene, [](const Mesh&) {},
      [&](const glm::vec3& a, const glm::vec3& b, const glm::vec3& c) {
        out.triangles.push_back({glm::dvec3(a), glm::dvec3(b), glm::dvec3(c)});
      });
  for (const SphereOccluder& s : scene.spheres)
    out.spheres.push_back({glm::dvec3(s.center), double(s.radius)});
  return out;
}

}  // namespace linea
