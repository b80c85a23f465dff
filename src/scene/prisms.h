// Convex prisms among a scene's solids (SolidPrism, core/light_buffer.h): a cylinder's
// tessellation, a bar, a pen. CPU only.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "core/light_buffer.h"

namespace linea {

// The prism a solid mesh's occluders make, if they make one: `triangles` are the mesh's (its
// positions as stored), occluderOf[i] the index in `occluders` of triangle i's occluder
// (appendMeshOccluders, scene/occluders.cpp), the mesh's occluders from `begin` on. A prism has
// 6 to 64 lateral faces, each one quad occluder of two of the triangles, joined round a ring
// across lateral edges whose directions agree (within 1e-5 in angle, or what rounding of a short
// edge's ends turns it by); every corner of the mesh lies behind each lateral face's plane (the
// hull's faces: a convex solid), and every corner off the lateral edges, and every other occluder,
// within rounding of one of the two end planes. Nothing for any other mesh.
std::optional<SolidPrism> prismOf(const std::vector<std::array<glm::vec3, 3>>& triangles,
                                  const std::vector<std::uint32_t>& occluderOf,
                                  const std::vector<GpuOccluder>& occluders, std::size_t begin);

}  // namespace linea
