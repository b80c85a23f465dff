// A planar region (the faces of a mesh in one plane: a wall with its door and windows) cut into
// strips along a direction: what the faces of a modeller's triangulation (fans of long thin
// triangles) cover, as the fewest convex pieces a line along that direction crosses. Every light
// plane of a linear light contains its axis, so where a wall is parallel to the axis each light
// plane cuts it along a line parallel to the axis: one strip per stretch of wall that line
// crosses, one occluder to test where a fan had several (the hotel room's walls: measured in the
// commit that brought this in). CPU only.
#pragma once

#include <array>
#include <cstddef>
#include <vector>

#include <glm/glm.hpp>

#include "core/shared_math.h"

namespace linea {

// A convex piece of a planar region: `count` (3 or 4) corners in order around it.
struct PlanarPiece {
  std::array<glm::vec3, 4> corners;
  int count = 0;
};

// The union of `faces` (triangles and quads, types.glsl; all in the plane with unit normal n),
// cut into trapezoids with two sides along `along` (a direction in the plane, of any length):
// the region is swept across `along` from corner height to corner height, each height band's
// intervals are its trapezoids, and a trapezoid continues one of the band before where their
// common side matches and their other sides run on in one line. Wound as n says (anticlockwise
// seen from n's side), whatever each face's winding. Corners that are the faces' own keep their
// positions exactly; the others lie on the faces' edges. Where faces overlap so that their
// edges cross, the heights where they cross are swept too. Empty where the input gives nothing
// to cut (no face with an area, or a coordinate that is not finite), or where the crossings
// need more than a few sweeps.
std::vector<PlanarPiece> stripsAlong(const shared::GpuOccluder* faces, std::size_t count,
                                     const glm::dvec3& n, const glm::dvec3& along);

// The most faces a region is cut from (its sweep sorts the edges crossing each height band): a
// larger group keeps its faces.
inline constexpr std::size_t kMaxStripFaces = 4096;

// The direction to cut a plane with unit normal n along, of the light axes (unit vectors): the
// one nearest the plane's directions, if within kStripAxisTilt of it (|n . u| at most its sine),
// else none (a zero vector: a light plane then cuts the plane along lines through the point
// where the axis meets it, which no single direction serves).
inline constexpr double kStripAxisTilt = 0.5;  // sine of 30 degrees
glm::dvec3 stripDirection(const glm::dvec3& n, const std::vector<glm::dvec3>& axes);

}  // namespace linea
