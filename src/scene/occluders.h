// The occluders of a scene (DESIGN.md section 3): every triangle of every mesh that casts
// shadows, and the exact spheres. CPU only.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "core/light_buffer.h"
#include "core/reference_visibility.h"
#include "scene/scene.h"

namespace linea {

// For the GPU's light buffers; triangles with no area are left out (they hide nothing). With
// `boxes`, a mesh that is a box (boxOf) is one box occluder instead of its 12 triangles; with
// `quads`, two triangles of a mesh that share an edge and make a planar convex quadrilateral are
// one quad occluder (types.glsl), found greedily in the mesh's order. When
// `solids` is given, the other meshes that are solids (solidOf: closed and wound outwards, or so
// but for planar openings) are recorded there and their triangles and quads marked with the
// solid's index (light_buffer.h, SolidBounds), so that each light's cells and each screen tile's
// list can leave out the faces that turn their back on it; a solid that is a convex prism has its
// ring of faces recorded too (SolidBounds::prism, prismOf), for the tiles' chords.
// With `receivers`, the receiver groups (GpuReceiverGroup, types.glsl) are made too: each mesh's
// triangles and quads ordered by plane, each plane's run of two or more one group; see
// ReceiverGroups.
struct ReceiverGroups;
std::vector<GpuOccluder> gatherOccluders(const Scene& scene,
                                         std::vector<SolidBounds>* solids = nullptr,
                                         bool boxes = false, bool quads = false,
                                         ReceiverGroups* receivers = nullptr);

// The receiver groups of gatherOccluders' occluders, and the group of every triangle of the
// scene's meshes, numbered mesh by mesh in the scene's order (as the renderer draws them), -1
// for none (a mesh that casts no shadow, a box, a face alone in its plane, a triangle with no
// area, a sphere's stand-in). A fragment on a triangle of group g need not test g's occluders
// wherever its light triangle clears g's band (receiverSkip, light_buffer.glsl): they lie in its
// own plane.
struct ReceiverGroups {
  std::vector<GpuReceiverGroup> groups;
  std::vector<std::int32_t> ofTriangle;
};

// The box occluder a mesh stands for: a closed, outward-wound mesh of 12 triangles over 8
// corners that are c +- e0 +- e1 +- e2 with orthogonal e0, e1, e2, up to what float positions
// resolve (a millionth of the largest coordinate and of the box's size). A box is tested as one
// convex solid (visibility.glsl, hiddenByBox) rather than as its faces.
std::optional<GpuOccluder> boxOf(const Mesh& mesh);

// The solid a mesh is (SolidBounds), as gatherOccluders decides: a surface whose every edge, by
// position, two triangles share in opposite directions, but for edges of one triangle only that
// form at most kMaxSolidCaps simple loops, each planar (within a thousandth of its radius) with
// every other point of the mesh behind its plane: an opening, which its planar polygon closes;
// and wound outwards, each of its parts (triangles joined across the edges they share, with
// their openings' polygons) closing a positive volume. Nothing for any other mesh (a hollow
// shell, whose cavity is wound inwards, included).
inline constexpr int kMaxSolidCaps = 8;
std::optional<SolidBounds> solidOf(const Mesh& mesh);

// Whether the mesh is a closed surface wound outwards: a solid with no openings.
bool isOutwardClosedSolid(const Mesh& mesh);

// How many occluders the GPU's light buffers hold for the scene (gatherOccluders with boxes and
// quads): what the sector count is chosen by (defaultSectors).
std::size_t occluderCount(const Scene& scene);

// The same occluders in double precision for the ray-sampled reference.
reference::Occluders referenceOccluders(const Scene& scene);

}  // namespace linea
