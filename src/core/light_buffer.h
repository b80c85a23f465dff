// The linear light buffer of DESIGN.md section 3, built on the CPU (no GL): for each light, the
// space around its axis cut into S angular sectors times three regions along it (before A,
// between A and B, after B), each region cut into slabs along the axis; every occluder is listed
// in each cell its extent touches, with its distance to the axis and its axial extent there,
// and each cell's list is sorted by that distance. Point lights use the cells of a short virtual
// segment through them. Layouts: shaders/lib/types.glsl; traversal: shaders/lib/light_buffer.glsl.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

#include <glm/glm.hpp>

#include "core/shared_math.h"

namespace linea {

using shared::GpuCell;
using shared::GpuCellEntry;
using shared::GpuLinearLight;
using shared::GpuOccluder;
using shared::GpuPointLight;
using shared::GpuReceiverGroup;

// Angular padding of every occluder's extent around the axis, in radians: covers the rounding
// of the fragment's angle on the GPU (float) down to a distance of about 1e-4 of the light's
// length from the axis.
inline constexpr double kSectorAnglePad = 1e-3;

// The sector count S where the user names none, for a scene of n occluders (its triangles, quads,
// boxes and spheres: occluderCount): 72 round(n / 4096), at least 72 and at most 1440, so that a
// sector holds about as many occluders in every scene. A fragment's walk pays for the entries it
// visits in its sector's cells (since the near-side test, more than for those it tests), and
// they shrink as 1 / S, while the build and the buffer grow with S. Measured at 320x240 on
// llvmpipe, lighting pass: the hotel room (99k triangles) 130 ms at S = 360, 112-116 at 720, 105
// at 1440 (its rebuild 27 -> 51 ms); the Cornell box (16k triangles) 45-51 ms at 144, 37-41 at
// 288, and since its triangles pair into quads (11,906 occluders) 32-39 at 216, 34-36 at 288; the
// SPD balls (7383 spheres) 168-176 ms at 72, 128-136 at 144; the SPD gears (37k) 817-857 ms at
// 216, 769-831 at 648. Up to 6143 occluders (the cafeteria's 391, the library's 2038) S stays
// 72, where a software rasteriser uses screen tiles' lists (tile_lists.h).
int defaultSectors(std::size_t occluders);
// Padding of the region boundaries, in units of the light's parameter t.
inline constexpr double kRegionPad = 1e-4;

// An axial extent [lo, hi] as GpuCellEntry holds it (types.glsl): two half floats, lo rounded
// down and hi up, so that the extent read back (entryAxialExtent) contains [lo, hi].
std::uint32_t packAxialExtent(double lo, double hi);
// A half float's value (not a NaN: packAxialExtent makes none): its exponent and mantissa bits
// moved into a float's place, which is the value divided by 2^112 for normal and subnormal
// halves alike (so the product is exact); an all-ones exponent is infinity.
inline float halfToFloat(std::uint32_t h) {
  const std::uint32_t magnitude = h & 0x7FFFu;
  const std::uint32_t bits = magnitude << 13u;
  float f;
  std::memcpy(&f, &bits, sizeof f);
  f = magnitude >= 0x7C00u ? std::numeric_limits<float>::infinity() : f * 0x1p112f;
  return (h & 0x8000u) ? -f : f;
}
// The extent read back, as the shaders' entryAxialExtent reads it (exactly), without glm's
// general conversion: the tile lists read one per entry they visit.
inline glm::vec2 unpackAxialExtent(std::uint32_t packed) {
  return {halfToFloat(packed & 0xFFFFu), halfToFloat(packed >> 16u)};
}
// The smallest packed extent that holds both.
std::uint32_t widerAxialExtent(std::uint32_t x, std::uint32_t y);

// GpuCellEntry::farAndArc (types.glsl): the upper bound d of distance to the axis as the low 16
// bits, the top half of its float's bits rounded up (entryAxisDistanceMax reads it back exactly,
// at least d; NaN or negative: infinity); the bins [lo, hi] of the sector as the high 16.
std::uint32_t packAxisDistanceMax(double d);
inline constexpr std::uint32_t packSectorArc(int lo, int hi) {
  return std::uint32_t(lo) << 16u | std::uint32_t(hi) << 24u;
}
inline constexpr std::uint32_t kWholeSectorArc = packSectorArc(0, shared::LINEA_SECTOR_BINS - 1);
inline constexpr std::uint32_t kAxisDistanceMaxBits = 0xFFFFu;

GpuOccluder triangleOccluder(const glm::vec3& v0, const glm::vec3& v1, const glm::vec3& v2,
                             int solid = -1);
// The quad v0 v1 v2 v3 (in order around it, convex, planar: v3 is then v2 + a (v1 - v0) + b
// (v2 - v0), a and b fitted by least squares; types.glsl).
GpuOccluder quadOccluder(const glm::vec3& v0, const glm::vec3& v1, const glm::vec3& v2,
                         const glm::vec3& v3, int solid = -1);
// The solids a triangle or quad can name (p0.w holds kind + 8 (solid + 1), exact in a float up to
// 2^24): a larger index makes it of no solid (its faces are then all kept, as an open mesh's).
inline constexpr int kMaxSolids = (1 << 24) / shared::LINEA_OCCLUDER_SOLID_STEP - 1;
// The solid (SolidBounds) a triangle or quad belongs to, -1 for none.
int occluderSolid(const GpuOccluder& o);
// The corners of a triangle (3) or quad (4) in double precision, the quad's fourth as
// quadFourthCorner makes it (visibility.glsl). Returns their count, 0 for other kinds.
int polygonCorners(const GpuOccluder& o, glm::dvec3 corners[4]);
GpuOccluder sphereOccluder(const glm::vec3& center, float radius);
// A box with centre c and orthogonal half-edge vectors e0, e1, e2 (right-handed: e2 along
// e0 x e1; types.glsl).
GpuOccluder boxOccluder(const glm::vec3& c, const glm::vec3& e0, const glm::vec3& e1,
                        const glm::vec3& e2);

// The unit vectors e1, e2 perpendicular to B - A from which sectors are measured.
void lightAxisFrame(const glm::vec3& a, const glm::vec3& b, glm::vec3& e1, glm::vec3& e2);

// The largest |coordinate| of any point of the occluders (a box's corners, a sphere's extent):
// the scale of the exact tests' rounding that a fragment's walk allows for where it passes
// entries by for their sector arcs (sectorArcOf, light_buffer.glsl).
float occluderScale(const std::vector<GpuOccluder>& occluders);

// The box lo..hi around every point of the occluder: a polygon's corners, a box's corners, a
// sphere's extent.
void occluderBounds(const GpuOccluder& o, glm::vec3& lo, glm::vec3& hi);
// The same around every point of the occluders (occluders with NaN or infinite bounds left out).
// False, and lo..hi untouched, where there is no such point.
bool occluderBounds(const std::vector<GpuOccluder>& occluders, glm::vec3& lo, glm::vec3& hi);

// The width in t of the slabs next to a light's ends (types.glsl: the end slabs' edges lie at w,
// 2 w, 4 w, ... 64 w beyond A and B) where nothing is known of the scene.
inline constexpr float kDefaultEndSlab = 0.25f;
// The width the cells and the record take for a given one: kDefaultEndSlab for a width that is
// no positive finite number (a NaN would have the builder and the walk put t in other slabs).
inline float usableEndSlab(float w) {
  return w > 0.0f && w <= 1024.0f ? w : kDefaultEndSlab;
}
// The end slab width for the light a->b over occluders within lo..hi: a power of two, the one
// nearest (in log2) a quarter of how far the occluders reach beyond the light's ends (the larger
// overhang of the two, at the box's corners, in the light's lengths), within [1/64, 2];
// kDefaultEndSlab where they reach nowhere beyond them. A fragment's walk visits in its own slab
// everything within its reach, past its apex along the axis too, so the slab should be narrow
// where fragments lie just past an end (a room as long as its tubes) and wide where most lie far
// beyond them (a hall lit by short tubes), where the light triangle spans many slabs and each
// costs a cell. With w so chosen the occluders beyond an end fill about its first three slabs.
// Measured (llvmpipe, 320x240, lighting pass, every pixel walking its own cells): the hotel room
// (reach 0.46) 53.4 ms at 0.25, 50.7 at 1/8, 50.0 at 1/16; the cafeteria (reach 11.2) 234 ms at
// 0.25, 223 at 0.5, 208-211 at 1, 195-198 at 2, 192-199 at 4; the library (10.7) 364, 344-352,
// 328-356, 314-324, 320-326.
float endSlabWidth(const glm::vec3& lo, const glm::vec3& hi, const glm::vec3& a,
                   const glm::vec3& b);
// The same over the occluders' bounds (occluderBounds), kDefaultEndSlab where they have none.
float endSlabWidth(const std::vector<GpuOccluder>& occluders, const glm::vec3& a,
                   const glm::vec3& b);

// The GPU record of a linear light whose cells start at firstCell (appendLinearLightCells, with
// end slabs `endSlab` wide), over occluders of occluderScale `scale` (infinite: not known, and no
// entry is passed by for its arc); its e1.w holds the larger of `scale` and its ends'
// |coordinates|, its e2.w the end slab width.
GpuLinearLight gpuLinearLight(const glm::vec3& a, const glm::vec3& b, const glm::vec3& intensity,
                              int firstCell, int sectors,
                              float scale = std::numeric_limits<float>::infinity(),
                              float endSlab = kDefaultEndSlab);

// An opening of a solid that is closed but for holes (an open tube, a lampshade, a box without
// its lid): the planar polygon its boundary loop bounds, which closes the solid. The loop lies
// within `thickness` of the plane through `centre` with unit outward `normal`, and within
// `radius` of centre along that plane; the rest of the mesh lies behind the plane (solidOf,
// scene/occluders.h), so the closed surface does not cross itself at the opening.
struct SolidCap {
  glm::vec3 centre{0.0f};
  glm::vec3 normal{0.0f, 0.0f, 1.0f};
  float radius = 0.0f, thickness = 0.0f;
};

// A solid that is a convex prism (prismOf, scene/prisms.h: a cylinder's tessellation, a bar, a
// pen): n lateral faces, each one quad occluder, round a ring, every lateral edge parallel to
// the others, and the rest of the solid (caps or openings) in its two end planes. A quad between
// two lateral edges (a chord) lies inside it and cuts it in two: a ray from a point outside that
// crosses a face on one side facing the point enters the prism there and leaves that side
// through the chord, unless through an end or at a light inside it. So where no ray to the light
// reaches an end, a chord hides what the faces facing every such point between its edges hide,
// and a tile's list may stand it for them (tile_lists.cpp, PrismChords): one or two tests for a
// dozen.
struct SolidPrism {
  std::vector<std::uint32_t> faces;  // face k (an occluder) joins lateral edges k and k + 1 mod n
  std::vector<glm::vec3> edges;      // edge k from edges[2 k] (end 0) to edges[2 k + 1] (end 1)
  SolidCap ends[2];                  // disks holding the end polygons (as SolidCap's openings)
  // Set by appendPrismChords: chord (k, k + 2^p), p = 1..chordSteps (2^p <= n / 2), is the
  // occluder at firstChord + n (p - 1) + k; chordSteps 0: none made.
  std::uint32_t firstChord = 0;
  int chordSteps = 0;
};

// The bounds of a solid: a closed, outward-wound mesh, or one that is closed but for openings
// (`caps`), wound outwards with them. Its triangles and quads carry the solid's index in p0.w
// (occluderSolid; types.glsl). A shadow ray from outside that crosses a closed surface enters it
// through a face with O in front and leaves it through a face with the light in front. So for a
// closed solid whose bounds the light stays clear of, a face with the whole light behind its
// plane can never be where a ray leaves, and the light's cells leave it out
// (cellsKeepOnlyLitFaces); a solid with openings keeps its faces there (a ray may leave through
// an opening), and the tile lists leave out the faces no fragment of a tile faces where no light
// triangle of the tile reaches an opening (tile_lists.cpp).
struct SolidBounds {
  glm::vec3 lo, hi;
  std::vector<SolidCap> caps;  // none for a closed mesh
  SolidPrism prism;            // no faces: not a prism
};

// Whether light a->b's cells keep only the solid's faces with some of the light in front of
// their planes: a closed solid whose bounds (padded for rounding) the light stays clear of.
bool cellsKeepOnlyLitFaces(const SolidBounds& solid, const glm::dvec3& a, const glm::dvec3& b);

// Every light's cells and entries, over one shared occluder array.
struct LightBuffers {
  std::vector<GpuOccluder> occluders;
  std::vector<SolidBounds> solids;
  // The last `chords` occluders are prisms' chords (appendPrismChords): listed in no light's
  // cells, only in screen tiles' lists.
  std::size_t chords = 0;
  std::vector<GpuCell> cells;
  std::vector<GpuCellEntry> entries;

  std::size_t bytes() const {
    return occluders.size() * sizeof(GpuOccluder) + cells.size() * sizeof(GpuCell) +
           entries.size() * sizeof(GpuCellEntry);
  }
};

// Appends the chords of every prism among the solids (SolidPrism) to the occluders, as quads of
// no solid, and counts them in `chords`: for a prism of n faces, n log2(n / 2) of them, each
// between lateral edges k and k + 2^p (two of them, overlapping, span any run of up to n / 2
// faces). Once; none where there are no prisms. No light's cells list them, whether built
// before or after.
void appendPrismChords(LightBuffers& buffers);

// The entry of a triangle or quad over all of a light's axis, as a screen tile's list holds it
// (no arc: kWholeSectorArc): its least and largest distance to the axis (rounded down and up)
// and its padded axial extent, as the cells make them.
GpuCellEntry wholeAxisEntry(const GpuOccluder& polygon, std::uint32_t index,
                            const GpuLinearLight& light);

// Appends the S x 20 cells (sectors x slabs, types.glsl) and the S mask cells of the linear light
// a->b (frame from lightAxisFrame) and their entries, with end slabs `endSlab` wide; returns the
// index of its first cell. sectors >= 1.
int appendLinearLightCells(LightBuffers& buffers, const glm::vec3& a, const glm::vec3& b,
                           int sectors, float endSlab = kDefaultEndSlab);

// A triangle or quad whose extent along a linear light's axis is at least this fraction of the
// light's length is listed with the boxes, in the cells a walk visits first (types.glsl): such
// a polygon hides much of the light from wherever it is seen, so the light triangle shrinks
// soonest and an umbra ends the walk soonest, as the boxes do (the hotel room's walls beside its
// tubes: measured in the commit that brought it in).
inline constexpr double kLongAlongTheAxis = 0.1;

// Several lights' cells at once, built in parallel (one light per thread); the same cells as
// appending them one by one, in order. Returns each light's first cell.
struct LightSegment {
  glm::vec3 a, b;
  // A point light's virtual segment (pointLightSegment): it lists no polygon with the boxes for
  // its length along the axis (kLongAlongTheAxis), since its t measures the segment, not the
  // occluders.
  bool point = false;
  float endSlab = kDefaultEndSlab;  // the end slabs' width (endSlabWidth; types.glsl)
};
std::vector<int> appendLinearLightCells(LightBuffers& buffers,
                                        const std::vector<LightSegment>& lights, int sectors);

// Whether the light whose cells start at firstCell (appendLinearLightCells, with `sectors`)
// lists anything in the cells walked first (its sectors' masks, types.glsl): a lighting pass
// must then walk them (LINEA_FIRST_CELLS).
bool listsAnythingFirst(const LightBuffers& buffers, int firstCell, int sectors);

// A point light's shadow cells: those of a short virtual segment through x along `axis`
// (2 * halfLength long; halfLength > 0). A shadow ray from O ends at x, on the axis, so every
// point of it lies in O's sector and no farther from the axis than O: the linear light's
// traversal (pointLightVisible) walks it unchanged, S times fewer occluders than one list of
// all. pointLightSegment is the segment; appendPointLightCells appends its cells and returns
// the virtual light's record, which is never shaded.
LightSegment pointLightSegment(const glm::vec3& x, const glm::vec3& axis, float halfLength);
GpuLinearLight appendPointLightCells(LightBuffers& buffers, const glm::vec3& x,
                                     const glm::vec3& axis, float halfLength, int sectors);

}  // namespace linea
