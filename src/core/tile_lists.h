// Occluder lists shared by a screen tile (no GL): for each tile of tileSize x tileSize pixels and
// each linear light, the occluders that any of the tile's light triangles can meet, gathered
// once from the light's cells with bounds that hold for every fragment of the tile. The
// lighting pass then walks the tile's short list (boxes, triangles and spheres, sorted by
// distance to the axis) instead of its own sector's cells: the same per-fragment tests
// on a superset of what its own walk would test, so the same image (but where a convex prism's
// faces that every fragment of the tile faces are stood for by a chord inside it, which hides
// what they do, up to float rounding of their crossings: SolidPrism; and past the bound on a
// fragment's walks, LINEA_MAX_SHADOW_WALKS, where what is kept depends on the order of the cuts;
// and the walk's bound, LINEA_MAX_LIGHT_ENTRIES, counts a tile's list as a fragment's cells);
// every fragment of a tile walks the same list (what a SIMD rasteriser and a GPU's waves want),
// and a tile that nothing can shadow walks none. With the G-buffer's normals, what the tile's
// pixels lie on is left out too (it shadows none of them). Traversal: linearLightShadowedIn
// (shaders/lib/light_buffer.glsl).
#pragma once

#include <cstddef>
#include <vector>

#include <glm/glm.hpp>

#include "core/light_buffer.h"

namespace linea {

// What a tile's fragments need of the G-buffer: their positions, rows from the bottom (as GL
// reads them back), w = 0 where nothing was drawn; and, where given, their normals as the
// lighting pass reads them (w < 0: a tube, not shaded), from which a tile's shadow origins are
// known to lie above its own surface (an occluder that surface belongs to is then left out).
struct PositionImage {
  const glm::vec4* pixels = nullptr;
  int width = 0, height = 0;
  const glm::vec4* normals = nullptr;
};

struct TileLists {
  int tileSize = 16;
  int tilesX = 0, tilesY = 0;
  int lights = 0;
  // One cell per tile and light, at lights (tilesX ty + tx) + light. Their `first` indexes
  // `entries`.
  std::vector<GpuCell> cells;
  std::vector<GpuCellEntry> entries;

  std::size_t cellOf(int tx, int ty, int light) const {
    return std::size_t(lights) * (std::size_t(tilesX) * std::size_t(ty) + std::size_t(tx)) +
           std::size_t(light);
  }
};

// The tile edge in pixels where the user names none, for a scene lit with S sectors on a
// software rasteriser or not: 4 on a software rasteriser at S <= 72, else none (0: each pixel
// walks its own cells). A tile's list costs its length for every pixel of it, and the length
// is what the tile's wedge of angles around the axis reaches; a pixel's own walk reaches its
// sector. At 320x240 a 4-pixel tile spans a few degrees: less than a sector of 72 (5 degrees),
// more than one of 360. Measured on llvmpipe (320x240, lighting plus the lists' CPU time,
// `linea bench --suites rooms`): the cafeteria (S = 72) 505 -> 249 + 40 ms, the desk 84 -> 63 +
// 11 ms; the hotel room (S = 360) lights faster with lists (314 -> 269 ms) but builds them in
// 500 ms. A GPU gets none: the lists are built on the CPU from the positions read back, which
// stalls a GPU's pipeline and grows with the image (the cafeteria at 1920x1080 would take the
// CPU about a second); there they are for a compute pass to build.
int defaultTileSize(int sectors, bool softwareRasteriser);
inline constexpr int kDefaultTileSize = 4;

// The lists of the first `linearLights` records of `lights` (those with cells in `buffers`),
// for the image's tiles. tileSize >= 1.
TileLists buildTileLists(const LightBuffers& buffers, const std::vector<GpuLinearLight>& lights,
                         int linearLights, const PositionImage& image, int tileSize);
// The same into `out`, whose memory is reused (a walkthrough builds them every frame). A group
// of tiles of at most laneTiles tiles has their cone tests made at once, eight to a lane (the
// same answers as each tile's own: laneTiles is a parameter so that a test can build the lists
// both ways; at most kConeLaneTiles).
inline constexpr int kConeLaneTiles = 32;
void buildTileLists(const LightBuffers& buffers, const std::vector<GpuLinearLight>& lights,
                    int linearLights, const PositionImage& image, int tileSize, TileLists& out,
                    int laneTiles = kConeLaneTiles);

// The box around what a tile's shadow origins O can be for the light a->b: the tile's points
// lo..hi grown by the most that the lift off the light's line and the shadow offset move one
// (liftOffLightLine, shadowOffset), with rounding to spare.
// Returns that most, the pad.
float growForShadowOrigins(glm::vec3& lo, glm::vec3& hi, const glm::vec3& a, const glm::vec3& b);

}  // namespace linea
