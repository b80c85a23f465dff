#include "core/occluder_grid.h"

#include <algorithm>
#include <cmath>

#include "core/light_buffer.h"

namespace linea {

using glm::vec3;
using shared::GpuOccluder;

namespace {

// The voxel index range [i0, i1] (per axis, clamped) that the box [lo, hi] overlaps.
void voxelRange(const OccluderGrid& g, const vec3& lo, const vec3& hi, glm::ivec3& i0,
                glm::ivec3& i1) {
  const vec3 a = (lo - g.lo) / g.voxelSize, b = (hi - g.lo) / g.voxelSize;
  i0 = glm::clamp(glm::ivec3(glm::floor(a)), glm::ivec3(0), glm::ivec3(g.resolution - 1));
  i1 = glm::clamp(glm::ivec3(glm::floor(b)), glm::ivec3(0), glm::ivec3(g.resolution - 1));
}

// Whether the projections of the triangle and of the box (centred on the origin, half extents
// h) onto `axis` are disjoint.
bool separated(const vec3& axis, const vec3& a, const vec3& b, const vec3& c, const vec3& h) {
  const float pa = glm::dot(a, axis), pb = glm::dot(b, axis), pc = glm::dot(c, axis);
  const float r = h.x * std::abs(axis.x) + h.y * std::abs(axis.y) + h.z * std::abs(axis.z);
  return std::min({pa, pb, pc}) > r || std::max({pa, pb, pc}) < -r;
}

}  // namespace

bool triangleOverlapsBox(const vec3& a0, const vec3& b0, const vec3& c0, const vec3& lo,
                         const vec3& hi) {
  const vec3 centre = 0.5f * (lo + hi), h = 0.5f * (hi - lo);
  const vec3 a = a0 - centre, b = b0 - centre, c = c0 - centre;
  // The box's normals: the bounding boxes must overlap.
  for (int k = 0; k < 3; ++k)
    if (std::min({a[k], b[k], c[k]}) > h[k] || std::max({a[k], b[k], c[k]}) < -h[k]) return false;
  const vec3 e[3] = {b - a, c - b, a - c};
  if (separated(glm::cross(e[0], e[1]), a, b, c, h)) return false;
  for (const vec3& edge : e)
    for (int k = 0; k < 3; ++k) {
      vec3 unit(0.0f);
      unit[k] = 1.0f;
      const vec3 axis = glm::cross(unit, edge);
      if (glm::dot(axis, axis) > 0.0f && separated(axis, a, b, c, h)) return false;
    }
  return true;
}

OccluderGrid buildOccluderGrid(const std::vector<GpuOccluder>& occluders, int resolution) {
  OccluderGrid g;
  g.resolution = std::max(resolution, 1);
  vec3 lo(1e30f), hi(-1e30f);
  for (const GpuOccluder& o : occluders) {
    vec3 l, h;
    occluderBounds(o, l, h);
    lo = glm::min(lo, l);
    hi = glm::max(hi, h);
  }
  if (occluders.empty()) lo = hi = vec3(0.0f);
  // A little margin so that nothing lies exactly on the far faces.
  const vec3 pad = 1e-4f * glm::max(hi - lo, vec3(1e-6f)) + vec3(1e-6f);
  g.lo = lo - pad;
  g.voxelSize = (hi + pad - g.lo) / float(g.resolution);
  const std::size_t voxels = std::size_t(g.resolution) * g.resolution * g.resolution;
  std::vector<std::uint32_t> count(voxels + 1, 0);
  auto forEachVoxel = [&](const GpuOccluder& o, auto&& f) {
    vec3 l, h;
    occluderBounds(o, l, h);
    glm::ivec3 i0, i1;
    voxelRange(g, l, h, i0, i1);
    for (int z = i0.z; z <= i1.z; ++z)
      for (int y = i0.y; y <= i1.y; ++y)
        for (int x = i0.x; x <= i1.x; ++x)
          f(std::size_t(x) + std::size_t(g.resolution) *
                                 (std::size_t(y) + std::size_t(g.resolution) * std::size_t(z)));
  };
  for (const GpuOccluder& o : occluders) forEachVoxel(o, [&](std::size_t v) { ++count[v + 1]; });
  for (std::size_t v = 0; v < voxels; ++v) count[v + 1] += count[v];
  g.first = count;
  g.items.resize(count[voxels]);
  for (std::uint32_t i = 0; i < occluders.size(); ++i)
    forEachVoxel(occluders[i], [&](std::size_t v) { g.items[count[v]++] = i; });
  return g;
}

GridShadow gridShadow(const OccluderGrid& g, const std::vector<GpuOccluder>& occluders,
                      const vec3& P, const vec3& N, const vec3& A, const vec3& B,
                      std::vector<int>& stamp, int pass) {
  GridShadow r;
  if (!(glm::length(B - A) > 0.0f)) return r;
  const vec3 Q = shared::liftOffLightLine(P, N, A, B);
  float t0, t1;
  if (!shared::tangentPlaneCut(Q, N, A, B, t0, t1)) return r;
  const vec3 offset = shared::shadowOffset(Q, N, A, B);
  const vec3 O = Q + offset;
  shared::LightPlane lp;
  if (!shared::lightPlaneFromShadow(Q, offset, A, B, t0, t1, lp)) {
    r.pieces.emplace_back(t0, t1);
    return r;
  }
  // In windows, as linearLightShadowedIn: a set that fills ends early, exact up to there, and
  // the rest of the light is walked again.
  float from = t0;
  for (int walk = 0; walk < shared::LINEA_MAX_SHADOW_WALKS; ++walk) {
    shared::VisibleSet vs = shared::visibleSetOf(from, t1);
    lp.t0 = from;
    const int mark = pass * shared::LINEA_MAX_SHADOW_WALKS + walk;
    // Scan-convert the light triangle: every voxel of its bounding box that it overlaps.
    const vec3 a = glm::mix(A, B, from), b = glm::mix(A, B, t1);
    glm::ivec3 i0, i1;
    voxelRange(g, glm::min(glm::min(O, a), b), glm::max(glm::max(O, a), b), i0, i1);
    for (int z = i0.z; z <= i1.z && vs.count > 0; ++z)
      for (int y = i0.y; y <= i1.y && vs.count > 0; ++y)
        for (int x = i0.x; x <= i1.x && vs.count > 0; ++x) {
          const vec3 vlo = g.lo + vec3(x, y, z) * g.voxelSize;
          if (!triangleOverlapsBox(O, a, b, vlo - 1e-4f * g.voxelSize, vlo + 1.0001f * g.voxelSize))
            continue;
          ++r.voxels;
          const std::size_t v =
              std::size_t(x) + std::size_t(g.resolution) *
                                   (std::size_t(y) + std::size_t(g.resolution) * std::size_t(z));
          for (std::uint32_t k = g.first[v]; k < g.first[v + 1]; ++k) {
            const std::uint32_t i = g.items[k];
            if (stamp[i] == mark) continue;
            stamp[i] = mark;
            ++r.tested;
            const glm::vec2 h = shared::hiddenByOccluder(lp, occluders[i]);
            if (h.x < h.y) {
              shared::subtractHidden(vs, h.x, h.y);
              if (vs.count == 0) break;
            }
          }
        }
    for (int k = 0; k < vs.count; ++k) r.pieces.emplace_back(vs.lo[k], vs.hi[k]);
    if (!vs.overflowed) break;
    r.overflowed = walk + 1 == shared::LINEA_MAX_SHADOW_WALKS;
    from = shared::windowEnd(vs, t1);
  }
  return r;
}

}  // namespace linea
