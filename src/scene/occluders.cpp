#include "scene/occluders.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <unordered_map>

namespace linea {

namespace {

// Calls onMesh(mesh) for every mesh that casts shadows, then, unless it returned true (the mesh
// was taken as a whole), f(a, b, c) for each of its triangles with an area.
template <typename M, typename F>
void forEachShadowTriangle(const Scene& scene, const M& onMesh, const F& f) {
  for (const Mesh& m : scene.meshes) {
    if (!m.castsShadows) continue;
    if (onMesh(m)) continue;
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

std::optional<GpuOccluder> boxOf(const Mesh& m) {
  if (m.indices.size() != 36 || !isOutwardClosedSolid(m)) return std::nullopt;
  std::vector<glm::dvec3> corners;
  double coordinateScale = 0.0;
  for (std::uint32_t i : m.indices) {
    const glm::dvec3 p(m.positions[i]);
    coordinateScale = std::max({coordinateScale, std::abs(p.x), std::abs(p.y), std::abs(p.z)});
    bool known = false;
    for (const glm::dvec3& q : corners) known = known || q == p;
    if (known) continue;
    if (corners.size() == 8) return std::nullopt;
    corners.push_back(p);
  }
  if (corners.size() != 8) return std::nullopt;
  // Three edges from corner 0, mutually orthogonal, whose sums reach every other corner.
  const glm::dvec3 p0 = corners[0];
  for (std::size_t a = 1; a < 8; ++a)
    for (std::size_t b = a + 1; b < 8; ++b)
      for (std::size_t c = b + 1; c < 8; ++c) {
        glm::dvec3 d[3] = {corners[a] - p0, corners[b] - p0, corners[c] - p0};
        const double size = glm::length(d[0] + d[1] + d[2]);
        // What float positions can resolve: their rounding, and a millionth of the box.
        const double tol = 1e-6 * (coordinateScale + size);
        bool orthogonal = true;
        for (int i = 0; i < 3; ++i)
          orthogonal = orthogonal && glm::length(d[i]) > 100.0 * tol &&
                       std::abs(glm::dot(d[i], d[(i + 1) % 3])) <=
                           tol * (glm::length(d[i]) + glm::length(d[(i + 1) % 3]));
        if (!orthogonal) continue;
        bool all = true;
        for (int k = 0; k < 8 && all; ++k) {
          const glm::dvec3 q = p0 + (k & 1 ? d[0] : glm::dvec3(0)) +
                               (k & 2 ? d[1] : glm::dvec3(0)) + (k & 4 ? d[2] : glm::dvec3(0));
          bool found = false;
          for (const glm::dvec3& r : corners) found = found || glm::length(r - q) <= tol;
          all = found;
        }
        if (!all) continue;
        if (glm::dot(glm::cross(d[0], d[1]), d[2]) < 0.0) std::swap(d[0], d[1]);
        const glm::dvec3 centre = p0 + 0.5 * (d[0] + d[1] + d[2]);
        return boxOccluder(glm::vec3(centre), glm::vec3(0.5 * d[0]), glm::vec3(0.5 * d[1]),
                           glm::vec3(0.5 * d[2]));
      }
  return std::nullopt;
}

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

std::vector<GpuOccluder> gatherOccluders(const Scene& scene, std::vector<SolidBounds>* solids,
                                         bool boxes) {
  std::vector<GpuOccluder> out;
  int solid = -1;
  forEachShadowTriangle(
      scene,
      [&](const Mesh& m) {
        solid = -1;
        if (boxes) {
          if (const std::optional<GpuOccluder> box = boxOf(m)) {
            out.push_back(*box);
            return true;
          }
        }
        if (!solids || !isOutwardClosedSolid(m)) return false;
        SolidBounds b{glm::vec3(1e30f), glm::vec3(-1e30f)};
        for (const glm::vec3& p : m.positions) {
          b.lo = glm::min(b.lo, p);
          b.hi = glm::max(b.hi, p);
        }
        solid = int(solids->size());
        solids->push_back(b);
        return false;
      },
      [&](const glm::vec3& a, const glm::vec3& b, const glm::vec3& c) {
        out.push_back(triangleOccluder(a, b, c, solid));
      });
  for (const SphereOccluder& s : scene.spheres) out.push_back(sphereOccluder(s.center, s.radius));
  return out;
}

std::size_t occluderCount(const Scene& scene) {
  std::size_t n = scene.spheres.size();
  forEachShadowTriangle(
      scene,
      [&](const Mesh& m) {
        if (!boxOf(m)) return false;
        ++n;
        return true;
      },
      [&](const glm::vec3&, const glm::vec3&, const glm::vec3&) { ++n; });
  return n;
}

reference::Occluders referenceOccluders(const Scene& scene) {
  reference::Occluders out;
  forEachShadowTriangle(
      scene, [](const Mesh&) { return false; },
      [&](const glm::vec3& a, const glm::vec3& b, const glm::vec3& c) {
        out.triangles.push_back({glm::dvec3(a), glm::dvec3(b), glm::dvec3(c)});
      });
  for (const SphereOccluder& s : scene.spheres)
    out.spheres.push_back({glm::dvec3(s.center), double(s.radius)});
  return out;
}

}  // namespace linea
