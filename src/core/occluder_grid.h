// The paper's alternative to the linear light buffer (Poulin & Amanatides 1990, section 4.2 and
// Table II): a uniform 3D grid of the occluders, through which each fragment scan-converts its
// light triangle (P, A(t0), B(t1)) and tests the occluders of every voxel the triangle touches,
// each once. CPU only; `linea bench` compares it with the light buffer by occluders tested per
// fragment and by time.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "core/shared_math.h"

namespace linea {

struct OccluderGrid {
  int resolution = 0;  // voxels along each axis
  glm::vec3 lo{0.0f}, voxelSize{1.0f};
  std::vector<std::uint32_t> first;  // per voxel (x fastest), into `items`; size voxels + 1
  std::vector<std::uint32_t> items;  // occluder indices
  std::size_t bytes() const { return (first.size() + items.size()) * sizeof(std::uint32_t); }
};

// Every occluder is listed in each voxel that its bounding box overlaps (conservative).
// resolution >= 1.
OccluderGrid buildOccluderGrid(const std::vector<shared::GpuOccluder>& occluders, int resolution);

// Whether the triangle (a, b, c) and the axis-aligned box [lo, hi] overlap (separating axes:
// the box's 3 normals, the triangle's normal and the 9 edge cross products).
bool triangleOverlapsBox(const glm::vec3& a, const glm::vec3& b, const glm::vec3& c,
                         const glm::vec3& lo, const glm::vec3& hi);

struct GridShadow {
  std::vector<glm::vec2> pieces;  // the visible pieces of [t0, t1], as linearLightShadowed
                                  // finds them (in windows when a visible set fills)
  bool overflowed = false;        // past LINEA_MAX_SHADOW_WALKS walks: the rest was dropped
  int tested = 0;                 // distinct occluders tested, in each walk
  int voxels = 0;                 // voxels the light triangles touched
};

// The visible part of the light A-B from fragment (P, N) found through the grid. `stamp` holds
// one int per occluder (zeroed at first) and `pass` must grow with every call: a mailbox, so
// that an occluder listed in many voxels is tested once in a walk.
GridShadow gridShadow(const OccluderGrid& grid, const std::vector<shared::GpuOccluder>& occluders,
                      const glm::vec3& P, const glm::vec3& N, const glm::vec3& A,
                      const glm::vec3& B, std::vector<int>& stamp, int pass);

}  // namespace linea
