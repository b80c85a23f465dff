#include "scene/prisms.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <utility>

namespace linea {

namespace {

using glm::dvec3;

// A position's bits: the mesh's corners are shared where these are.
using Key = std::array<std::uint32_t, 3>;
Key keyOf(const glm::vec3& p) {
  Key k;
  std::memcpy(k.data(), &p, sizeof p);
  return k;
}

// An edge's ends, either way round.
using EdgeKey = std::pair<Key, Key>;
EdgeKey edgeKeyOf(const glm::vec3& a, const glm::vec3& b) {
  const Key x = keyOf(a), y = keyOf(b);
  return x < y ? EdgeKey{x, y} : EdgeKey{y, x};
}

// A quad occluder with its corners as the mesh holds them: the first three are the occluder's,
// the fourth its second triangle's (the occluder holds it fitted).
struct Quad {
  std::uint32_t occluder;
  glm::vec3 v[4];
  EdgeKey edge(int k) const { return edgeKeyOf(v[k % 4], v[(k + 1) % 4]); }
};

constexpr int kMinFaces = 6, kMaxFaces = 64;

// The ring of lateral faces from quads[start], whose lateral edges are its edges `first` and
// first + 2: faces and edges in order (face k joins edges k and k + 1), or false.
bool walkRing(const std::vector<Quad>& quads, const std::map<EdgeKey, std::array<int, 2>>& byEdge,
              int start, int first, std::vector<int>& faces,
              std::vector<std::pair<glm::vec3, glm::vec3>>& edges) {
  faces.assign(1, start);
  edges.clear();
  const Quad& q0 = quads[std::size_t(start)];
  edges.emplace_back(q0.v[first], q0.v[(first + 1) % 4]);
  edges.emplace_back(q0.v[(first + 2) % 4], q0.v[(first + 3) % 4]);
  const EdgeKey startEdge = q0.edge(first);
  int current = start;
  EdgeKey across = q0.edge(first + 2);
  for (;;) {
    const auto it = byEdge.find(across);
    if (it == byEdge.end()) return false;
    const int next = it->second[0] == current ? it->second[1] : it->second[0];
    if (next < 0) return false;
    if (next == start) return across == startEdge && int(faces.size()) >= kMinFaces;
    if (int(faces.size()) == kMaxFaces) return false;
    const Quad& q = quads[std::size_t(next)];
    int k = 0;
    while (k < 4 && q.edge(k) != across) ++k;
    if (k == 4) return false;
    faces.push_back(next);
    edges.emplace_back(q.v[(k + 2) % 4], q.v[(k + 3) % 4]);
    current = next;
    across = q.edge(k + 2);
  }
}

}  // namespace

std::optional<SolidPrism> prismOf(const std::vector<std::array<glm::vec3, 3>>& triangles,
                                  const std::vector<std::uint32_t>& occluderOf,
                                  const std::vector<GpuOccluder>& occluders, std::size_t begin) {
  // A ring of at most 64 faces, two triangles each, and its ends' fans: at most 4 x 64 triangles
  // (bounding the search below).
  if (begin > occluders.size() || occluders.size() - begin < std::size_t(kMinFaces) ||
      occluderOf.size() != triangles.size() || triangles.size() > std::size_t(4 * kMaxFaces))
    return std::nullopt;
  const std::size_t count = occluders.size() - begin;
  // Each occluder's triangles.
  std::vector<std::array<int, 2>> ofOccluder(count, {-1, -1});
  std::vector<int> made(count, 0);
  for (std::size_t i = 0; i < triangles.size(); ++i) {
    if (occluderOf[i] < begin || occluderOf[i] - begin >= count) return std::nullopt;
    const std::size_t o = occluderOf[i] - begin;
    if (made[o] < 2) ofOccluder[o][std::size_t(made[o])] = int(i);
    ++made[o];
  }
  std::vector<Quad> quads;
  for (std::size_t o = 0; o < count; ++o) {
    const GpuOccluder& oc = occluders[begin + o];
    if (shared::occluderKind(oc) != shared::LINEA_OCCLUDER_QUAD || made[o] != 2) continue;
    Quad q{std::uint32_t(begin + o), {glm::vec3(oc.p0), glm::vec3(oc.p1), glm::vec3(oc.p2), {}}};
    bool found = false;
    for (int t : ofOccluder[o])
      for (const glm::vec3& c : triangles[std::size_t(t)])
        if (!found && keyOf(c) != keyOf(q.v[0]) && keyOf(c) != keyOf(q.v[1]) &&
            keyOf(c) != keyOf(q.v[2])) {
          q.v[3] = c;
          found = true;
        }
    if (found) quads.push_back(q);
  }
  if (quads.size() < std::size_t(kMinFaces)) return std::nullopt;
  std::map<EdgeKey, std::array<int, 2>> byEdge;
  for (std::size_t i = 0; i < quads.size(); ++i)
    for (int k = 0; k < 4; ++k) {
      auto [it, fresh] = byEdge.try_emplace(quads[i].edge(k), std::array<int, 2>{-1, -1});
      if (it->second[0] < 0)
        it->second[0] = int(i);
      else if (it->second[1] < 0)
        it->second[1] = int(i);
      else
        return std::nullopt;  // an edge of three quads
    }

  // The mesh's corners, their scale and size.
  std::vector<dvec3> corners;
  dvec3 lo(INFINITY), hi(-INFINITY);
  double scale = 0.0;
  for (const auto& t : triangles)
    for (const glm::vec3& c : t) {
      corners.emplace_back(c);
      lo = glm::min(lo, dvec3(c));
      hi = glm::max(hi, dvec3(c));
      scale =
          std::max({scale, std::abs(double(c.x)), std::abs(double(c.y)), std::abs(double(c.z))});
    }
  const double size = glm::length(hi - lo);
  const double tol = 1e-5 * size + 1e-6 * scale;

  std::vector<int> faces;
  std::vector<std::pair<glm::vec3, glm::vec3>> edges;
  for (int attempt = 0; attempt < 2 * int(quads.size()); ++attempt) {
    if (!walkRing(quads, byEdge, attempt / 2, attempt % 2, faces, edges)) continue;
    const int n = int(faces.size());
    // Each lateral edge from end 0 to end 1, along the first's direction.
    const dvec3 h = glm::normalize(dvec3(edges[0].second) - dvec3(edges[0].first));
    bool parallel = true;
    for (auto& [a, b] : edges) {
      if (glm::dot(dvec3(b) - dvec3(a), h) < 0.0) std::swap(a, b);
      const dvec3 d = dvec3(b) - dvec3(a);
      const double length = glm::length(d);
      // Within 1e-5 in angle, or what rounding of the ends' coordinates turns a short edge by.
      parallel = parallel && length > 0.0 && glm::length(glm::cross(d, h)) <= 1e-5 * length + tol;
    }
    if (!parallel) continue;
    // Convex: every corner behind every lateral face's plane (outwards, as a solid's faces are).
    bool convex = true;
    for (int k = 0; k < n && convex; ++k) {
      const GpuOccluder& f = occluders[quads[std::size_t(faces[std::size_t(k)])].occluder];
      const dvec3 p0(glm::vec3(f.p0));
      const dvec3 normal = glm::cross(dvec3(glm::vec3(f.p1)) - p0, dvec3(glm::vec3(f.p2)) - p0);
      const double length = glm::length(normal);
      if (!(length > 0.0)) convex = false;
      for (const dvec3& c : corners) convex = convex && glm::dot(normal, c - p0) <= tol * length;
    }
    if (!convex) continue;
    // The end planes, and their disks.
    SolidPrism p;
    dvec3 centre[2], normal[2];
    bool planar = true;
    for (int e = 0; e < 2; ++e) {
      dvec3 c(0.0), area(0.0);
      auto at = [&](int k) {
        const auto& edge = edges[std::size_t(k % n)];
        return dvec3(e == 0 ? edge.first : edge.second);
      };
      for (int k = 0; k < n; ++k) c += at(k);
      c /= double(n);
      for (int k = 0; k < n; ++k) area += glm::cross(at(k) - c, at(k + 1) - c);
      const double length = glm::length(area);
      if (!(length > 0.0)) {
        planar = false;
        break;
      }
      const dvec3 m = area / length;
      double radius = 0.0, thickness = 0.0;
      for (int k = 0; k < n; ++k) {
        radius = std::max(radius, glm::length(at(k) - c));
        thickness = std::max(thickness, std::abs(glm::dot(at(k) - c, m)));
      }
      planar = planar && thickness <= tol;
      centre[e] = c;
      normal[e] = m;
      p.ends[e] = SolidCap{glm::vec3(c), glm::vec3(m), float(radius * (1.0 + 1e-5) + 1e-6 * scale),
                           float(thickness + tol)};
    }
    if (!planar) continue;
    auto onAnEnd = [&](const dvec3& x) {
      for (int e = 0; e < 2; ++e)
        if (std::abs(glm::dot(x - centre[e], normal[e])) <= tol) return e;
      return -1;
    };
    // The rest of the mesh in the end planes: every corner off the lateral edges, and every
    // occluder but the lateral faces (with a quad's fitted corner).
    std::vector<Key> lateral;
    for (const auto& [a, b] : edges) {
      lateral.push_back(keyOf(a));
      lateral.push_back(keyOf(b));
    }
    std::sort(lateral.begin(), lateral.end());
    bool ends = true;
    for (const auto& t : triangles)
      for (const glm::vec3& c : t)
        if (!std::binary_search(lateral.begin(), lateral.end(), keyOf(c)))
          ends = ends && onAnEnd(dvec3(c)) >= 0;
    std::vector<char> isFace(count, 0);
    for (int f : faces) isFace[quads[std::size_t(f)].occluder - begin] = 1;
    for (std::size_t o = 0; o < count && ends; ++o) {
      if (isFace[o]) continue;
      dvec3 c[4];
      const int m = polygonCorners(occluders[begin + o], c);
      if (m == 0) {
        ends = false;
        break;
      }
      const int e = onAnEnd(c[0]);
      for (int k = 0; k < m; ++k) ends = ends && e >= 0 && onAnEnd(c[k]) == e;
    }
    if (!ends) continue;
    for (int k = 0; k < n; ++k) {
      p.faces.push_back(quads[std::size_t(faces[std::size_t(k)])].occluder);
      p.edges.push_back(edges[std::size_t(k)].first);
      p.edges.push_back(edges[std::size_t(k)].second);
    }
    return p;
  }
  return std::nullopt;
}

}  // namespace linea
