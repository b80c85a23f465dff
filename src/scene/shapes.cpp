#include "scene/shapes.h"

#include <cmath>
#include <numbers>

namespace linea::shapes {

namespace {

constexpr float kPi = std::numbers::pi_v<float>;

std::uint32_t vertexCount(const MeshData& m) {
  return std::uint32_t(m.positions.size());
}

void addFlatTriangle(MeshData& m, const glm::vec3& a, const glm::vec3& b, const glm::vec3& c) {
  const glm::vec3 n = glm::normalize(glm::cross(b - a, c - a));
  const std::uint32_t base = vertexCount(m);
  for (const glm::vec3& p : {a, b, c}) {
    m.positions.push_back(p);
    m.normals.push_back(n);
  }
  m.indices.insert(m.indices.end(), {base, base + 1, base + 2});
}

}  // namespace

void MeshData::append(const MeshData& other, const glm::vec3& offset, float scale) {
  const std::uint32_t base = vertexCount(*this);
  for (const glm::vec3& p : other.positions) positions.push_back(offset + scale * p);
  normals.insert(normals.end(), other.normals.begin(), other.normals.end());
  for (std::uint32_t i : other.indices) indices.push_back(base + i);
}

void MeshData::addConvexPolygon(const std::vector<glm::vec3>& corners) {
  if (corners.size() < 3) return;
  const glm::vec3 n = glm::normalize(glm::cross(corners[1] - corners[0], corners[2] - corners[0]));
  const std::uint32_t base = vertexCount(*this);
  for (const glm::vec3& p : corners) {
    positions.push_back(p);
    normals.push_back(n);
  }
  for (std::uint32_t k = 1; k + 1 < corners.size(); ++k)
    indices.insert(indices.end(), {base, base + k, base + k + 1});
}

MeshData box(const glm::vec3& h) {
  MeshData m;
  for (int axis = 0; axis < 3; ++axis)
    for (int side = 0; side < 2; ++side) {
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      const float s = side ? 1.0f : -1.0f;
      std::vector<glm::vec3> q(4);
      const float us[4] = {-1, 1, 1, -1}, vs[4] = {-1, -1, 1, 1};
      for (int k = 0; k < 4; ++k) {
        q[std::size_t(k)][axis] = s * h[axis];
        q[std::size_t(k)][u] = us[k] * h[u];
        q[std::size_t(k)][v] = vs[k] * h[v];
      }
      // (u, v) runs counter-clockwise seen from +axis; reverse it for the -axis face.
      if (!side) std::swap(q[1], q[3]);
      m.addConvexPolygon(q);
    }
  return m;
}

MeshData uvSphere(int segments, int rings) {
  MeshData m;
  for (int j = 0; j <= rings; ++j)
    for (int i = 0; i <= segments; ++i) {
      const float th = kPi * float(j) / float(rings), ph = 2.0f * kPi * float(i) / float(segments);
      const glm::vec3 n(std::sin(th) * std::cos(ph), std::cos(th), -std::sin(th) * std::sin(ph));
      m.positions.push_back(n);
      m.normals.push_back(n);
    }
  auto at = [&](int i, int j) { return std::uint32_t(j * (segments + 1) + i); };
  for (int j = 0; j < rings; ++j)
    for (int i = 0; i < segments; ++i) {
      // Skip the degenerate triangles at the poles.
      if (j > 0) m.indices.insert(m.indices.end(), {at(i, j), at(i, j + 1), at(i + 1, j)});
      if (j + 1 < rings)
        m.indices.insert(m.indices.end(), {at(i + 1, j), at(i, j + 1), at(i + 1, j + 1)});
    }
  return m;
}

MeshData disk(int segments) {
  MeshData m;
  m.positions.push_back(glm::vec3(0.0f));
  m.normals.push_back(glm::vec3(0, 1, 0));
  for (int i = 0; i < segments; ++i) {
    const float ph = 2.0f * kPi * float(i) / float(segments);
    m.positions.push_back(glm::vec3(std::cos(ph), 0.0f, -std::sin(ph)));
    m.normals.push_back(glm::vec3(0, 1, 0));
  }
  for (int i = 0; i < segments; ++i)
    m.indices.insert(m.indices.end(),
                     {0u, std::uint32_t(1 + i), std::uint32_t(1 + (i + 1) % segments)});
  return m;
}

MeshData square() {
  MeshData m;
  m.addConvexPolygon({{-1, 0, 1}, {1, 0, 1}, {1, 0, -1}, {-1, 0, -1}});
  return m;
}

MeshData cone(float r0, float r1, float h, int segments) {
  MeshData m;
  // The surface's normal leans towards the narrow end by atan((r0 - r1) / h).
  const float slope = (r0 - r1) / h;
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i <= segments; ++i) {
      // The seam's two columns at the same angle, bit for bit (sin 2 pi is not 0 in float):
      // an edge there is then one edge of two triangles, as a closed surface needs.
      const float ph = i == segments ? 0.0f : 2.0f * kPi * float(i) / float(segments);
      const glm::vec3 dir(std::cos(ph), 0.0f, -std::sin(ph));
      m.positions.push_back((j ? r1 : r0) * dir + glm::vec3(0, j ? h : 0.0f, 0));
      m.normals.push_back(glm::normalize(dir + glm::vec3(0, slope, 0)));
    }
  const auto row = std::uint32_t(segments + 1);
  for (std::uint32_t i = 0; i < std::uint32_t(segments); ++i)
    m.indices.insert(m.indices.end(), {i, i + 1, row + i, i + 1, row + i + 1, row + i});
  return m;
}

MeshData bezierPatch(const std::array<glm::vec3, 16>& cp, int n) {
  auto bern = [](float t, int i) {
    const float s = 1.0f - t;
    switch (i) {
      case 0:
        return s * s * s;
      case 1:
        return 3.0f * t * s * s;
      case 2:
        return 3.0f * t * t * s;
      default:
        return t * t * t;
    }
  };
  auto dbern = [](float t, int i) {
    const float s = 1.0f - t;
    switch (i) {
      case 0:
        return -3.0f * s * s;
      case 1:
        return 3.0f * s * s - 6.0f * t * s;
      case 2:
        return 6.0f * t * s - 3.0f * t * t;
      default:
        return 3.0f * t * t;
    }
  };
  MeshData m;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      const float u = float(i) / float(n), v = float(j) / float(n);
      glm::vec3 p(0.0f), du(0.0f), dv(0.0f);
      for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) {
          const glm::vec3& q = cp[std::size_t(r * 4 + c)];
          p += bern(v, r) * bern(u, c) * q;
          du += bern(v, r) * dbern(u, c) * q;
          dv += dbern(v, r) * bern(u, c) * q;
        }
      m.positions.push_back(p);
      m.normals.push_back(glm::normalize(glm::cross(du, dv)));
    }
  auto at = [&](int i, int j) { return std::uint32_t(j * (n + 1) + i); };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i)
      m.indices.insert(m.indices.end(), {at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j),
                                         at(i + 1, j + 1), at(i, j + 1)});
  return m;
}

MeshData sierpinskiTetrahedron(int level) {
  // Corners of a regular tetrahedron of circumradius 1, one vertex up.
  const float a = std::sqrt(8.0f / 9.0f), b = std::sqrt(2.0f / 9.0f), c = std::sqrt(2.0f / 3.0f);
  const glm::vec3 v[4] = {{0, 1, 0}, {a, -1.0f / 3, 0}, {-b, -1.0f / 3, c}, {-b, -1.0f / 3, -c}};
  struct Tet {
    glm::vec3 p[4];
  };
  std::vector<Tet> tets = {{{v[0], v[1], v[2], v[3]}}};
  for (int l = 1; l < level; ++l) {
    std::vector<Tet> next;
    for (const Tet& t : tets)
      for (int k = 0; k < 4; ++k) {
        Tet s;
        for (int i = 0; i < 4; ++i) s.p[i] = 0.5f * (t.p[k] + t.p[i]);
        next.push_back(s);
      }
    tets.swap(next);
  }
  MeshData m;
  for (const Tet& t : tets) {
    const glm::vec3 centre = 0.25f * (t.p[0] + t.p[1] + t.p[2] + t.p[3]);
    const int faces[4][3] = {{0, 1, 2}, {0, 2, 3}, {0, 3, 1}, {1, 3, 2}};
    for (const auto& f : faces) {
      glm::vec3 x = t.p[f[0]], y = t.p[f[1]], z = t.p[f[2]];
      if (glm::dot(glm::cross(y - x, z - x), x - centre) < 0.0f) std::swap(y, z);
      addFlatTriangle(m, x, y, z);
    }
  }
  return m;
}

std::vector<std::uint32_t> triangulatePolygon(const std::vector<glm::dvec3>& corners,
                                              const glm::dvec3& normal) {
  std::vector<std::uint32_t> out;
  const std::size_t n = corners.size();
  if (n < 3) return out;
  // Project onto the plane of the two axes other than the normal's largest.
  const glm::dvec3 an = glm::abs(normal);
  const int drop = an.x >= an.y && an.x >= an.z ? 0 : (an.y >= an.z ? 1 : 2);
  const int ax = (drop + 1) % 3, ay = (drop + 2) % 3;
  const double sign = normal[drop] >= 0.0 ? 1.0 : -1.0;  // keeps counter-clockwise positive
  std::vector<glm::dvec2> p(n);
  for (std::size_t i = 0; i < n; ++i) p[i] = {corners[i][ax], sign * corners[i][ay]};
  auto cross = [](const glm::dvec2& o, const glm::dvec2& a, const glm::dvec2& b) {
    return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
  };
  double area = 0.0;
  for (std::size_t i = 0; i < n; ++i) area += cross({0, 0}, p[i], p[(i + 1) % n]);
  if (area == 0.0) return out;
  const double orient = area > 0.0 ? 1.0 : -1.0;
  std::vector<std::uint32_t> ring(n);
  for (std::size_t i = 0; i < n; ++i) ring[i] = std::uint32_t(i);
  // Ear clipping: O(n^2), fine for the polygons of real files (the SPD gears have 144 sides).
  std::size_t guard = 0;
  while (ring.size() > 3 && guard++ < 4 * n * n) {
    bool clipped = false;
    for (std::size_t k = 0; k < ring.size(); ++k) {
      const std::uint32_t i0 = ring[(k + ring.size() - 1) % ring.size()], i1 = ring[k],
                          i2 = ring[(k + 1) % ring.size()];
      if (orient * cross(p[i0], p[i1], p[i2]) <= 0.0) continue;  // reflex or flat corner
      bool empty = true;
      for (std::uint32_t j : ring) {
        if (j == i0 || j == i1 || j == i2) continue;
        if (orient * cross(p[i0], p[i1], p[j]) >= 0.0 &&
            orient * cross(p[i1], p[i2], p[j]) >= 0.0 &&
            orient * cross(p[i2], p[i0], p[j]) >= 0.0) {
          empty = false;
          break;
        }
      }
      if (!empty) continue;
      out.insert(out.end(), {i0, i1, i2});
      ring.erase(ring.begin() + std::ptrdiff_t(k));
      clipped = true;
      break;
    }
    if (!clipped) {
      // Only collinear corners are left (or the polygon self-intersects): drop one.
      ring.erase(ring.begin());
    }
  }
  if (ring.size() == 3 && orient * cross(p[ring[0]], p[ring[1]], p[ring[2]]) > 0.0)
    out.insert(out.end(), {ring[0], ring[1], ring[2]});
  // Front side counter-clockwise about `normal`: flip when the projection's ring was clockwise.
  if (orient < 0.0)
    for (std::size_t t = 0; t + 2 < out.size(); t += 3) std::swap(out[t + 1], out[t + 2]);
  return out;
}

}  // namespace linea::shapes
