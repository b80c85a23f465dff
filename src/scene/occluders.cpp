#include "scene/occluders.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>

#include <glm/gtx/component_wise.hpp>

#include "scene/plane_strips.h"
#include "scene/prisms.h"

namespace linea {

namespace {

// Calls onMesh(mesh) for every mesh that casts shadows, then, unless it returned true (the mesh
// was taken as a whole), f(a, b, c, i) for each of its triangles with an area (i: the triangle's
// number in the mesh).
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
      f(a, b, c, static_cast<std::uint32_t>(i / 3));
    }
  }
}

// A position's bits: points are the same where these are (a mesh's edges, its openings' loops).
using PointKey = std::array<std::uint32_t, 3>;
PointKey keyOf(const glm::vec3& p) {
  PointKey k;
  std::memcpy(k.data(), &p, sizeof p);
  return k;
}

// A mesh's directed edges by the bits of their end points' positions: edge 3 t + e of triangle t
// runs from its corner e to corner e + 1 (corners(t) gives the three). An open-addressed table
// of edge numbers, probed linearly, whose keys are read back from the corners: a
// std::unordered_map's node per edge made the hotel room's 97k-triangle mesh take 250 ms to pair.
template <typename Corners>
class EdgeTable {
 public:
  static constexpr std::uint32_t kNone = ~0u;

  EdgeTable(std::size_t triangles, Corners corners) : corners_(corners) {
    std::size_t size = 16;
    while (size < 6 * triangles) size *= 2;  // at most half full
    slots_.assign(size, kNone);
  }
  // Inserts edge `edge` unless one with its end points is in; returns that one, or `edge`.
  std::uint32_t insert(std::uint32_t edge) {
    const auto [a, b] = ends(edge);
    for (std::size_t i = slotOf(a, b);; i = (i + 1) & (slots_.size() - 1)) {
      if (slots_[i] == kNone) return slots_[i] = edge;
      if (same(slots_[i], a, b)) return slots_[i];
    }
  }
  // The edge from a to b, kNone where there is none.
  std::uint32_t find(const glm::vec3& a, const glm::vec3& b) const {
    for (std::size_t i = slotOf(a, b);; i = (i + 1) & (slots_.size() - 1)) {
      if (slots_[i] == kNone || same(slots_[i], a, b)) return slots_[i];
    }
  }
  std::pair<glm::vec3, glm::vec3> ends(std::uint32_t edge) const {
    const std::array<glm::vec3, 3> c = corners_(edge / 3);
    return {c[edge % 3], c[(edge + 1) % 3]};
  }

 private:
  static std::array<std::uint32_t, 6> bits(const glm::vec3& a, const glm::vec3& b) {
    const PointKey x = keyOf(a), y = keyOf(b);
    return {x[0], x[1], x[2], y[0], y[1], y[2]};
  }
  std::size_t slotOf(const glm::vec3& a, const glm::vec3& b) const {
    // FNV-1a over the words, then MurmurHash3's finaliser: the low bits index the table, and
    // positions in whole units (millimetres) leave the low bits of every word zero.
    std::uint64_t h = 1469598103934665603ull;
    for (std::uint32_t v : bits(a, b)) h = (h ^ v) * 1099511628211ull;
    h ^= h >> 33;
    h *= 0xff51afd7ed558ccdull;
    h ^= h >> 33;
    return std::size_t(h) & (slots_.size() - 1);
  }
  bool same(std::uint32_t edge, const glm::vec3& a, const glm::vec3& b) const {
    const auto [x, y] = ends(edge);
    return bits(x, y) == bits(a, b);
  }
  Corners corners_;
  std::vector<std::uint32_t> slots_;
};

// The largest weights a quad occluder's fourth corner is fitted with (rebuildsItsCorner).
constexpr float kMaxQuadWeight = 4.0f;

// Whether a quad occluder stands for the corners it was made of: its fourth corner rebuilt from
// the fitted weights (v2 + a (v1 - v0) + b (v2 - v0), types.glsl) within two millionths of its
// size of `corner`, with weights of at most kMaxQuadWeight. The shaders rebuild it in float
// relative to the fragment, where larger weights (a quad begun from a short side) multiply the
// rounding of the corners they weigh into cracks the light leaks through; a degenerate fit
// (weights 0) rebuilds the third corner.
bool rebuildsItsCorner(const GpuOccluder& quad, const glm::vec3& corner, double size) {
  const float a = quad.p1.w, b = quad.p2.w;
  if (!(std::abs(a) <= kMaxQuadWeight && std::abs(b) <= kMaxQuadWeight)) return false;
  const glm::dvec3 v0(glm::vec3(quad.p0)), v1(glm::vec3(quad.p1)), v2(glm::vec3(quad.p2));
  const glm::dvec3 v3 = v2 + double(a) * (v1 - v0) + double(b) * (v2 - v0);
  return glm::length(v3 - glm::dvec3(corner)) <= 2e-6 * size;
}

// Appends a mesh's triangles as occluders, with `quads` those that pair into quads: a triangle
// and its neighbour across an edge (the same edge, run the other way) whose union is a planar,
// strictly convex quadrilateral, taken greedily in the mesh's order. The quad holds the first
// triangle's corners as they are (its winding, hence its normal, too) and the neighbour's far
// corner fitted into their plane (quadOccluder); a corner farther from that plane than a
// millionth of the quad's size keeps the pair apart (what it would move is below what float
// positions resolve at that size), as does a quad that does not rebuild that corner from its
// weights (rebuildsItsCorner). A quad hides what its two triangles hide: one test and one
// interval (a convex set) where there were two, and no rounding crack along its diagonal.
// occluderOf[i] is set to the index in `out` of triangle i's occluder.
void appendMeshOccluders(const std::vector<std::array<glm::vec3, 3>>& triangles, int solid,
                         bool quads, std::vector<GpuOccluder>& out,
                         std::vector<std::uint32_t>& occluderOf) {
  occluderOf.assign(triangles.size(), 0);
  if (!quads) {
    for (std::size_t i = 0; i < triangles.size(); ++i) {
      occluderOf[i] = static_cast<std::uint32_t>(out.size());
      out.push_back(triangleOccluder(triangles[i][0], triangles[i][1], triangles[i][2], solid));
    }
    return;
  }
  EdgeTable byEdge(triangles.size(), [&](std::uint32_t t) { return triangles[t]; });
  for (std::uint32_t edge = 0; edge < 3 * triangles.size(); ++edge) byEdge.insert(edge);  // first
  std::vector<char> used(triangles.size(), 0);
  for (std::uint32_t i = 0; i < triangles.size(); ++i) {
    if (used[i]) continue;
    const auto& t = triangles[i];
    const glm::dvec3 n =
        glm::cross(glm::dvec3(t[1]) - glm::dvec3(t[0]), glm::dvec3(t[2]) - glm::dvec3(t[0]));
    bool paired = false;
    for (int e = 0; e < 3 && !paired; ++e) {
      const std::uint32_t reverse = byEdge.find(t[(e + 1) % 3], t[e]);
      if (reverse == byEdge.kNone || reverse / 3 == i || used[reverse / 3]) continue;
      const std::uint32_t neighbour = reverse / 3;
      const auto& u = triangles[neighbour];
      // u's corner off the shared edge: the one that is neither end.
      int far = 0;
      while (far < 2 && (u[far] == t[e] || u[far] == t[(e + 1) % 3])) ++far;
      // The quad in t's winding: t's corners from the edge's far end, then u's far corner.
      const glm::vec3 q[4] = {t[(e + 1) % 3], t[(e + 2) % 3], t[e], u[far]};
      double size = 0.0;
      for (int k = 0; k < 4; ++k)
        size = std::max(size, glm::length(glm::dvec3(q[(k + 1) % 4]) - glm::dvec3(q[k])));
      const double nl = glm::length(n);
      if (!(std::abs(glm::dot(glm::dvec3(q[3]) - glm::dvec3(q[0]), n)) <= 1e-6 * size * nl))
        continue;
      bool convex = true;
      for (int k = 0; k < 4 && convex; ++k) {
        const glm::dvec3 a(q[k]), b(q[(k + 1) % 4]), c(q[(k + 2) % 4]);
        convex = glm::dot(glm::cross(b - a, c - b), n) > 0.0;
      }
      if (!convex) continue;
      const GpuOccluder quad = quadOccluder(q[0], q[1], q[2], q[3], solid);
      if (!rebuildsItsCorner(quad, q[3], size)) continue;
      occluderOf[i] = occluderOf[neighbour] = static_cast<std::uint32_t>(out.size());
      out.push_back(quad);
      used[i] = used[neighbour] = 1;
      paired = true;
    }
    if (!paired) {
      occluderOf[i] = static_cast<std::uint32_t>(out.size());
      out.push_back(triangleOccluder(t[0], t[1], t[2], solid));
    }
  }
}

// The band [lo, hi] of heights n.x - d over `points`, computed in double from the float plane
// and widened by what float rounding moves the shaders' corners (a quad's fourth) and a float's
// rounding of the band itself.
void bandOver(const glm::vec4& plane, const glm::dvec3* points, int count, float& lo, float& hi) {
  const glm::dvec3 n = glm::dvec3(glm::vec3(plane));
  const double d = plane.w;
  double a = INFINITY, b = -INFINITY, scale = std::abs(d);
  for (int k = 0; k < count; ++k) {
    const double h = glm::dot(n, points[k]) - d;
    a = std::min(a, h);
    b = std::max(b, h);
    scale = std::max({scale, std::abs(points[k].x), std::abs(points[k].y), std::abs(points[k].z)});
  }
  const double pad = 2.5e-7 * (std::abs(d) + 2.0 * scale);
  lo = std::nextafter(float(a - pad), -INFINITY);
  hi = std::nextafter(float(b + pad), INFINITY);
}

// The unit plane of a triangle or quad (its first three corners), as floats.
// Not finite where the corners are not, or make no area.
glm::vec4 planeOf(const glm::dvec3 corners[3]) {
  const glm::dvec3 n = glm::cross(corners[1] - corners[0], corners[2] - corners[0]);
  const double len = glm::length(n);
  if (!(len > 0.0)) return glm::vec4(NAN);
  const glm::vec3 unit(n / len);
  return glm::vec4(unit, float(glm::dot(glm::dvec3(unit), corners[0])));
}

bool finitePlane(const glm::vec4& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z) && std::isfinite(p.w);
}

// Orders a mesh's triangles and quads, out[begin, end), by their planes, and makes one receiver
// group of each run of two or more in one plane: buckets of nearby planes (normals and offsets to
// 2^-10 of the unit and of the mesh's coordinates), in which each face joins the first plane of the
// bucket that its corners lie within a millionth of those coordinates of (or starts one). What a
// modeller's flat floor or wall is, rounding and node transforms aside; the band is then
// measured over the members, so that a loose or a tight choice is exact alike. occluderOf
// (indices of out) follows the move; groupOf gets each occluder's group, in the new order.
void groupByPlane(std::vector<GpuOccluder>& out, std::size_t begin,
                  std::vector<std::uint32_t>& occluderOf, std::vector<GpuReceiverGroup>& groups,
                  std::vector<std::int32_t>& groupOf) {
  const std::size_t count = out.size() - begin;
  struct Keyed {
    std::array<long long, 5> key;  // bucket (4), then the plane within it
    std::uint32_t index;           // in out
  };
  std::vector<Keyed> keyed(count);
  std::vector<glm::vec4> planes(count);
  std::vector<std::array<glm::dvec3, 4>> corners(count);
  std::vector<int> cornerCount(count);
  double scale = 0.0;
  for (std::size_t k = 0; k < count; ++k) {
    cornerCount[k] = polygonCorners(out[begin + k], corners[k].data());
    for (int q = 0; q < cornerCount[k]; ++q)
      scale = std::max(
          {scale, std::abs(corners[k][q].x), std::abs(corners[k][q].y), std::abs(corners[k][q].z)});
    planes[k] = planeOf(corners[k].data());
  }
  scale = std::max(scale, 1e-30);
  const double tolerance = 1e-6 * scale;
  constexpr long long kNoPlane = std::numeric_limits<long long>::max();
  constexpr double kSteps = 1024.0;
  for (std::size_t k = 0; k < count; ++k) {
    const glm::vec4& p = planes[k];
    keyed[k].index = static_cast<std::uint32_t>(begin + k);
    keyed[k].key = {kNoPlane, kNoPlane, kNoPlane, kNoPlane, 0};
    if (finitePlane(p))
      keyed[k].key = {std::llround(p.x * kSteps), std::llround(p.y * kSteps),
                      std::llround(p.z * kSteps), std::llround(p.w / scale * kSteps), 0};
  }
  const auto byKey = [](const Keyed& a, const Keyed& b) { return a.key < b.key; };
  std::stable_sort(keyed.begin(), keyed.end(), byKey);
  const auto bucketOf = [](const Keyed& k) {
    return std::array{k.key[0], k.key[1], k.key[2], k.key[3]};
  };
  for (std::size_t run = 0; run < count;) {
    std::size_t next = run + 1;
    while (next < count && bucketOf(keyed[next]) == bucketOf(keyed[run])) ++next;
    if (keyed[run].key[0] != kNoPlane) {
      std::vector<std::size_t> leads;  // each plane's first face (of out, less begin)
      for (std::size_t k = run; k < next; ++k) {
        const std::size_t f = keyed[k].index - begin;
        std::size_t s = 0;
        for (; s < leads.size(); ++s) {
          const glm::dvec3 n = glm::dvec3(glm::vec3(planes[leads[s]]));
          const double d = planes[leads[s]].w;
          bool within = true;
          for (int q = 0; q < cornerCount[f] && within; ++q)
            within = std::abs(glm::dot(n, corners[f][q]) - d) <= tolerance;
          if (within) break;
        }
        if (s == leads.size()) leads.push_back(f);
        keyed[k].key[4] = static_cast<long long>(s);
      }
    }
    run = next;
  }
  std::stable_sort(keyed.begin(), keyed.end(), byKey);
  std::vector<GpuOccluder> sorted(count);
  std::vector<std::uint32_t> movedTo(count);
  for (std::size_t k = 0; k < count; ++k) {
    sorted[k] = out[keyed[k].index];
    movedTo[keyed[k].index - begin] = static_cast<std::uint32_t>(begin + k);
  }
  std::copy(sorted.begin(), sorted.end(), out.begin() + std::ptrdiff_t(begin));
  for (std::uint32_t& o : occluderOf) o = movedTo[o - begin];
  groupOf.assign(count, -1);
  std::vector<glm::dvec3> points;
  for (std::size_t run = 0; run < count;) {
    std::size_t next = run + 1;
    while (next < count && keyed[next].key == keyed[run].key) ++next;
    if (keyed[run].key[0] == kNoPlane) break;  // the last run: no plane, no group
    // A face alone in its plane: what a group would spare is the fragment's own face, which
    // measured nothing against the group's reading per light (the hotel room: 10.98 tests per
    // pixel and light without such groups, 10.93 with).
    if (next - run < 2) {
      run = next;
      continue;
    }
    GpuReceiverGroup g;
    g.plane = planes[keyed[run].index - begin];
    g.first = static_cast<std::uint32_t>(begin + run);
    g.count = static_cast<std::uint32_t>(next - run);
    points.clear();
    for (std::size_t k = run; k < next; ++k) {
      const std::size_t f = keyed[k].index - begin;
      points.insert(points.end(), corners[f].begin(), corners[f].begin() + cornerCount[f]);
    }
    bandOver(g.plane, points.data(), int(points.size()), g.lo, g.hi);
    for (std::size_t k = run; k < next; ++k) groupOf[k] = int(groups.size());
    groups.push_back(g);
    run = next;
  }
}

// The occluders of a strip (PlanarPiece): a quad where it rebuilds its fourth corner
// (rebuildsItsCorner), else two triangles; triangles with no area are left out.
void appendPiece(const PlanarPiece& piece, std::vector<GpuOccluder>& out) {
  const auto& c = piece.corners;
  const auto triangle = [&](const glm::vec3& x, const glm::vec3& y, const glm::vec3& z) {
    const glm::dvec3 n = glm::cross(glm::dvec3(y) - glm::dvec3(x), glm::dvec3(z) - glm::dvec3(x));
    if (glm::dot(n, n) > 0.0) out.push_back(triangleOccluder(x, y, z));
  };
  if (piece.count == 3) {
    triangle(c[0], c[1], c[2]);
    return;
  }
  double size = 0.0;
  for (int k = 0; k < 4; ++k)
    size = std::max(size, glm::length(glm::dvec3(c[(k + 1) % 4]) - glm::dvec3(c[k])));
  const GpuOccluder quad = quadOccluder(c[0], c[1], c[2], c[3]);
  if (rebuildsItsCorner(quad, c[3], size)) {
    out.push_back(quad);
    return;
  }
  triangle(c[0], c[1], c[2]);
  triangle(c[0], c[2], c[3]);
}

// Cuts each of a mesh's receiver groups (groups[firstGroup, ...), runs of out from begin on) that
// lies along a light's axis into strips along it (stripsAlong), where that takes no more
// occluders than the group's faces: a light plane cuts such a plane along a line parallel to
// the axis, which then crosses one strip per stretch of the region where it crossed each face
// of a fan. The groups are renumbered to their strips, and their bands measured over them.
void cutGroupsIntoStrips(std::vector<GpuOccluder>& out, std::size_t begin,
                         std::vector<GpuReceiverGroup>& groups, std::size_t firstGroup,
                         const std::vector<glm::dvec3>& axes) {
  if (axes.empty() || firstGroup == groups.size()) return;
  std::vector<GpuOccluder> tail;
  std::vector<GpuOccluder> strips;
  std::size_t at = begin;
  for (std::size_t g = firstGroup; g < groups.size(); ++g) {
    GpuReceiverGroup& group = groups[g];
    tail.insert(tail.end(), out.begin() + std::ptrdiff_t(at),
                out.begin() + std::ptrdiff_t(group.first));
    at = group.first + group.count;
    const glm::dvec3 n = glm::normalize(glm::dvec3(glm::vec3(group.plane)));
    const glm::dvec3 along = stripDirection(n, axes);
    strips.clear();
    if (glm::dot(along, along) > 0.0 && group.count <= kMaxStripFaces)
      for (const PlanarPiece& p : stripsAlong(out.data() + group.first, group.count, n, along))
        appendPiece(p, strips);
    const std::uint32_t first = static_cast<std::uint32_t>(begin + tail.size());
    if (strips.empty() || strips.size() > group.count) {
      tail.insert(tail.end(), out.begin() + std::ptrdiff_t(group.first),
                  out.begin() + std::ptrdiff_t(at));
    } else {
      tail.insert(tail.end(), strips.begin(), strips.end());
      group.count = static_cast<std::uint32_t>(strips.size());
      std::vector<glm::dvec3> points;
      for (const GpuOccluder& o : strips) {
        glm::dvec3 c[4];
        const int k = polygonCorners(o, c);
        points.insert(points.end(), c, c + k);
      }
      bandOver(group.plane, points.data(), int(points.size()), group.lo, group.hi);
    }
    group.first = first;
  }
  tail.insert(tail.end(), out.begin() + std::ptrdiff_t(at), out.end());
  out.resize(begin);
  out.insert(out.end(), tail.begin(), tail.end());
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

namespace {

// The opening a boundary loop bounds (its points in order; the mesh's edges run from each to the
// next), with every point of the mesh that is not on the loop behind its plane; nothing
// otherwise. `volume` gains the polygon's part of the closed surface's (six times the volume):
// the fan from the centre, wound against the loop.
std::optional<SolidCap> capOf(const std::vector<glm::dvec3>& loop, const Mesh& m,
                              const std::vector<PointKey>& onLoop, double& volume) {
  if (loop.size() < 3) return std::nullopt;
  glm::dvec3 c(0.0);
  for (const glm::dvec3& p : loop) c += p;
  c /= double(loop.size());
  glm::dvec3 area(0.0);
  double fan = 0.0;
  for (std::size_t i = 0; i < loop.size(); ++i) {
    const glm::dvec3& a = loop[i];
    const glm::dvec3& b = loop[(i + 1) % loop.size()];
    area += glm::cross(b - c, a - c);
    fan += glm::dot(c, glm::cross(b, a));
  }
  const double length = glm::length(area);
  if (!(length > 0.0)) return std::nullopt;
  const glm::dvec3 n = area / length;
  double radius = 0.0, thickness = 0.0, scale = 0.0;
  for (const glm::dvec3& p : loop) {
    const double h = glm::dot(p - c, n);
    thickness = std::max(thickness, std::abs(h));
    radius = std::max(radius, glm::length(p - c - h * n));
    scale = std::max(scale, glm::compMax(glm::abs(p)));
  }
  if (!(thickness <= 1e-3 * radius)) return std::nullopt;
  // The rest of the mesh behind the plane, clear of the loop's slab and of rounding.
  const double behind = thickness + 1e-6 * (scale + radius);
  for (std::uint32_t i : m.indices) {
    const glm::dvec3 p(m.positions[i]);
    if (glm::dot(p - c, n) < -behind) continue;
    if (!std::binary_search(onLoop.begin(), onLoop.end(), keyOf(m.positions[i])))
      return std::nullopt;
  }
  volume += fan;
  // Widened by float's rounding of what they are stored in.
  const float grow = 1.0f + 1e-6f;
  return SolidCap{glm::vec3(c), glm::vec3(n), float(radius) * grow + 1e-7f * float(scale),
                  float(thickness) * grow + 1e-7f * float(scale)};
}

}  // namespace

std::optional<SolidBounds> solidOf(const Mesh& m) {
  if (m.indices.size() < 12) return std::nullopt;  // a solid needs four faces
  const std::size_t triangles = m.indices.size() / 3;
  EdgeTable edges(triangles, [&](std::uint32_t t) {
    return std::array<glm::vec3, 3>{m.positions[m.indices[3 * t]],
                                    m.positions[m.indices[3 * t + 1]],
                                    m.positions[m.indices[3 * t + 2]]};
  });
  for (std::uint32_t t = 0; t < triangles; ++t)
    for (std::uint32_t e = 0; e < 3; ++e)
      if (edges.insert(3 * t + e) != 3 * t + e) return std::nullopt;  // a directed edge twice
  // The mesh's parts: triangles joined across the edges they share (union-find with path
  // halving). Each part must close a positive volume of its own: a part wound inwards inside
  // another's bounds (an inside-out box in a mesh whose total volume is positive) would have
  // rays cross its faces in the other order than the rules assume (SolidBounds).
  std::vector<std::uint32_t> part(triangles);
  for (std::uint32_t t = 0; t < triangles; ++t) part[t] = t;
  auto root = [&](std::uint32_t t) {
    while (part[t] != t) t = part[t] = part[part[t]];
    return t;
  };
  // The edges with no neighbour across them, by their start.
  std::vector<std::pair<PointKey, std::uint32_t>> boundary;
  for (std::uint32_t edge = 0; edge < 3 * triangles; ++edge) {
    const auto [a, b] = edges.ends(edge);
    const std::uint32_t reverse = edges.find(b, a);
    if (reverse == edges.kNone) {
      boundary.emplace_back(keyOf(a), edge);
      continue;
    }
    const std::uint32_t x = root(edge / 3), y = root(reverse / 3);
    if (x != y) part[x] = y;
  }
  std::vector<double> volume(triangles, 0.0);  // six times each part's, at its root
  for (std::uint32_t t = 0; t < triangles; ++t) {
    const auto [a, b] = edges.ends(3 * t);
    const glm::vec3 c = edges.ends(3 * t + 2).first;
    volume[root(t)] += glm::dot(glm::dvec3(a), glm::cross(glm::dvec3(b), glm::dvec3(c)));
  }
  SolidBounds solid{glm::vec3(std::numeric_limits<float>::max()),
                    glm::vec3(-std::numeric_limits<float>::max()),
                    {}};
  for (std::uint32_t i : m.indices) {
    solid.lo = glm::min(solid.lo, m.positions[i]);
    solid.hi = glm::max(solid.hi, m.positions[i]);
  }
  if (!boundary.empty()) {
    std::sort(boundary.begin(), boundary.end());
    for (std::size_t i = 1; i < boundary.size(); ++i)
      if (boundary[i].first == boundary[i - 1].first) return std::nullopt;  // loops that touch
    // The loops: from each edge not yet taken, the edge that starts where it ends, until the
    // first again; each within one part.
    std::vector<char> taken(boundary.size(), 0);
    std::vector<glm::dvec3> loop;
    std::vector<PointKey> onLoop;
    for (std::size_t first = 0; first < boundary.size(); ++first) {
      if (taken[first]) continue;
      if (solid.caps.size() == std::size_t(kMaxSolidCaps)) return std::nullopt;
      loop.clear();
      onLoop.clear();
      const std::uint32_t loopPart = root(boundary[first].second / 3);
      for (std::size_t e = first;;) {
        taken[e] = 1;
        if (root(boundary[e].second / 3) != loopPart) return std::nullopt;
        const auto [a, b] = edges.ends(boundary[e].second);
        loop.emplace_back(a);
        onLoop.push_back(boundary[e].first);
        const PointKey end = keyOf(b);
        const auto next = std::lower_bound(boundary.begin(), boundary.end(), end,
                                           [](const std::pair<PointKey, std::uint32_t>& x,
                                              const PointKey& k) { return x.first < k; });
        if (next == boundary.end() || next->first != end) return std::nullopt;  // no way on
        e = std::size_t(next - boundary.begin());
        if (e == first) break;
        if (taken[e]) return std::nullopt;  // into another loop: not simple
      }
      std::sort(onLoop.begin(), onLoop.end());
      const std::optional<SolidCap> cap = capOf(loop, m, onLoop, volume[loopPart]);
      if (!cap) return std::nullopt;
      solid.caps.push_back(*cap);
    }
  }
  for (std::uint32_t t = 0; t < triangles; ++t)
    if (part[t] == t && !(volume[t] > 0.0)) return std::nullopt;
  return solid;
}

bool isOutwardClosedSolid(const Mesh& m) {
  const std::optional<SolidBounds> solid = solidOf(m);
  return solid && solid->caps.empty();
}

std::vector<GpuOccluder> gatherOccluders(const Scene& scene, std::vector<SolidBounds>* solids,
                                         bool boxes, bool quads, ReceiverGroups* receivers) {
  std::vector<GpuOccluder> out;
  int solid = -1;
  // The first triangle of each mesh in the scene's numbering (the renderer's draw order).
  std::vector<std::size_t> firstTriangle(scene.meshes.size() + 1, 0);
  for (std::size_t k = 0; k < scene.meshes.size(); ++k)
    firstTriangle[k + 1] = firstTriangle[k] + scene.meshes[k].indices.size() / 3;
  if (receivers) {
    receivers->groups.clear();
    receivers->ofTriangle.assign(firstTriangle.back(), -1);
  }
  std::vector<std::array<glm::vec3, 3>> mesh;  // the current mesh's triangles
  std::vector<std::uint32_t> meshTriangle;     // their numbers in the mesh
  std::size_t meshFirst = 0;                   // the current mesh's first triangle
  std::vector<std::uint32_t> occluderOf;
  std::vector<std::int32_t> groupOf;
  // The directions strips run along (cutGroupsIntoStrips): the linear lights' axes.
  std::vector<glm::dvec3> axes;
  if (quads)
    for (const LinearLight& l : scene.linearLights) {
      const glm::dvec3 ab = glm::dvec3(l.b) - glm::dvec3(l.a);
      if (glm::dot(ab, ab) > 0.0) axes.push_back(glm::normalize(ab));
    }
  auto flush = [&] {
    const std::size_t begin = out.size();
    appendMeshOccluders(mesh, solid, quads, out, occluderOf);
    if (receivers && !mesh.empty()) {
      const std::size_t firstGroup = receivers->groups.size();
      groupByPlane(out, begin, occluderOf, receivers->groups, groupOf);
      for (std::size_t i = 0; i < mesh.size(); ++i)
        receivers->ofTriangle[meshFirst + meshTriangle[i]] = groupOf[occluderOf[i] - begin];
      // A solid's faces stay as they are: which of them a light's cells keep depends on them.
      if (solid < 0) cutGroupsIntoStrips(out, begin, receivers->groups, firstGroup, axes);
    }
    // A solid that is a convex prism (its faces where groupByPlane put them): the tiles' lists
    // may stand chords for its faces.
    if (solids && solid >= 0 && quads)
      if (std::optional<SolidPrism> p = prismOf(mesh, occluderOf, out, begin))
        (*solids)[std::size_t(solid)].prism = std::move(*p);
    mesh.clear();
    meshTriangle.clear();
  };
  forEachShadowTriangle(
      scene,
      [&](const Mesh& m) {
        flush();
        solid = -1;
        meshFirst = firstTriangle[std::size_t(&m - scene.meshes.data())];
        if (boxes) {
          if (const std::optional<GpuOccluder> box = boxOf(m)) {
            out.push_back(*box);
            return true;
          }
        }
        // Past kMaxSolids a closed mesh keeps all its faces (as an open one does).
        if (!solids || solids->size() >= std::size_t(kMaxSolids)) return false;
        std::optional<SolidBounds> b = solidOf(m);
        if (!b) return false;
        solid = int(solids->size());
        solids->push_back(std::move(*b));
        return false;
      },
      [&](const glm::vec3& a, const glm::vec3& b, const glm::vec3& c, std::uint32_t i) {
        mesh.push_back({a, b, c});
        meshTriangle.push_back(i);
      });
  flush();
  for (const SphereOccluder& s : scene.spheres) out.push_back(sphereOccluder(s.center, s.radius));
  return out;
}

std::size_t occluderCount(const Scene& scene) {
  // With the solids and groups the renderer gathers, so that the strips are counted as drawn.
  std::vector<SolidBounds> solids;
  ReceiverGroups receivers;
  return gatherOccluders(scene, &solids, /*boxes=*/true, /*quads=*/true, &receivers).size();
}

reference::Occluders referenceOccluders(const Scene& scene) {
  reference::Occluders out;
  forEachShadowTriangle(
      scene, [](const Mesh&) { return false; },
      [&](const glm::vec3& a, const glm::vec3& b, const glm::vec3& c, std::uint32_t) {
        out.triangles.push_back({glm::dvec3(a), glm::dvec3(b), glm::dvec3(c)});
      });
  for (const SphereOccluder& s : scene.spheres)
    out.spheres.push_back({glm::dvec3(s.center), double(s.radius)});
  return out;
}

}  // namespace linea
