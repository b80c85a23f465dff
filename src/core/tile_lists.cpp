#include "core/tile_lists.h"

#include <algorithm>
#include <atomic>
#include <bit>
#include <cmath>
#include <cstring>
#include <iterator>
#include <limits>
#include <thread>

namespace linea {
namespace {

using shared::LINEA_CONE_SLACK;
using shared::LINEA_LINE_CLEARANCE;
using shared::LINEA_REACH_MARGIN;
using shared::LINEA_SHADOW_BIAS;
using shared::LINEA_SLABS;

constexpr double kPi = 3.14159265358979323846;
// The width in pixels of the groups of tiles whose lists come from the cells (buildTileLists).
constexpr int kGroupPixels = 16;

// The least diagonal of a tile's box, in its reach, for its list to be tried against each pixel
// (keepWhatSomePixelNeeds): a tile whose pixels lie closer together has their cones and planes
// about its own. Measured (lists' build, steady state; entries): with every tile, the library
// 71.2 ms (237,439), the desk 5.1 (40,363), the cafeteria 29.3 (69,067); at 0.1, 65.8 (259,867),
// 4.4 (40,418), 27.4 (72,010); at 0.2, 64.2 (289,431), 4.3 (40,910), 26.5 (78,332).
constexpr double kPixelTestSpread = 0.1;

struct Box {
  glm::vec3 lo{std::numeric_limits<float>::max()};
  glm::vec3 hi{-std::numeric_limits<float>::max()};
  bool empty() const { return lo.x > hi.x; }
};

// Bounds of a group of apexes O (a tile's, or one pixel's as rounding may move it) that the cone
// test reads (withinCone): their axial range and their largest distance to the axis (with margin).
struct ApexRange {
  float tOLo = 0.0f, tOHi = 0.0f;
  float reach = 0.0f;
  // A bound from below of every apex's reach (its distance to the axis with margin, as the
  // fragment makes it): of a box's distance to the axis, at least its centre's less its
  // half-diagonal.
  float reachLo = 0.0f;
};

// What the tile's fragments share for one light: the apexes' bounds and the sectors they fall in.
struct TileCone : ApexRange {
  int firstSector = 0, sectors = 0;  // sectors firstSector.. (mod S)
  // The wedge of the angles the apexes span (narrower than whole sectors): inside where the
  // offset from A has dot >= 0 with both normals. Only when it spans less than pi.
  bool wedge = false;
  glm::dvec3 a, nLo, nHi;
  double slack = 0.0;  // of the wedge test, in length
  glm::dvec3 lo, hi;   // the box of the apexes (growForShadowOrigins)
  double pad = 0.0;    // how far that grew the box of the tile's points: |O - P| at most
  // Every light triangle of the tile lies in the hull of the box lo..hi and the light's ends.
  glm::dvec3 lightA, lightB;
  double lightLength = 0.0;
  glm::dvec3 lightMid;  // (lightA + lightB) / 2
  double scale = 0.0;   // of the hull's coordinates, for the margin of the plane tests
  // Unit normals of the light triangle's two sloping sides at the box's centre (in its light
  // plane, across A -> centre and centre -> B); none where the centre is on the axis.
  bool roof = false;
  glm::dvec3 roofA, roofB;
  glm::dvec3 lightPlane;            // the unit normal of the light plane through the box's centre
  glm::dvec2 roofAHull, roofBHull;  // the hull's extents along them
  glm::dvec3 hullLo, hullHi;        // the hull's box: of lo..hi and the light's ends
};

glm::dvec2 hullExtent(const TileCone& c, const glm::dvec3& n);

// The slack of a test against a half-plane through the light's axis, in length: what the
// fragment's float tests against its light plane can err by (A the light's end, ab2 its length
// squared).
double wedgeSlack(const glm::dvec3& A, double ab2) {
  return 1e-4 * std::sqrt(ab2) + 1e-6 * glm::length(A);
}

// The cone of the tile whose points lie in lo..hi; with sectors, also the sectors to walk; with
// roof, the roof's planes (separatedAlongTheRoof, capApart): a tile's filter tests them only
// against solids' openings and prisms' ends, and making them where a scene has neither cost the
// library's lists 1 ms in 58.
TileCone tileCone(const GpuLinearLight& light, glm::vec3 lo, glm::vec3 hi, bool sectors,
                  bool roof = true) {
  const glm::vec3 a(light.a), b(light.b);
  const float pad = growForShadowOrigins(lo, hi, a, b);
  const glm::dvec3 A(a), ab(glm::dvec3(b) - A), e1(light.e1), e2(light.e2);
  const double ab2 = glm::dot(ab, ab);
  const glm::dvec3 centre = 0.5 * (glm::dvec3(lo) + glm::dvec3(hi)) - A;
  const double cx = glm::dot(centre, e1), cy = glm::dot(centre, e2);
  TileCone c;
  c.lo = glm::dvec3(lo);
  c.hi = glm::dvec3(hi);
  c.pad = double(pad);
  c.lightA = glm::dvec3(a);
  c.lightB = glm::dvec3(b);
  c.lightLength = glm::length(c.lightB - c.lightA);
  c.lightMid = 0.5 * (c.lightA + c.lightB);
  for (const glm::dvec3& p : {c.lo, c.hi, c.lightA, c.lightB})
    c.scale = std::max(c.scale, std::max(std::abs(p.x), std::max(std::abs(p.y), std::abs(p.z))));
  c.hullLo = glm::min(c.lo, glm::min(c.lightA, c.lightB));
  c.hullHi = glm::max(c.hi, glm::max(c.lightA, c.lightB));
  if (roof) {
    const glm::dvec3 B(b), M = 0.5 * (c.lo + c.hi);
    const glm::dvec3 n = glm::cross(B - A, M - A);
    if (glm::dot(n, n) > 0.0) {
      c.roof = true;
      c.lightPlane = glm::normalize(n);
      // Unit, as extentAlong takes them; normal to A -> M and to M -> B in the light plane
      // (which way each points does not matter: apart tests both sides).
      c.roofA = glm::normalize(glm::cross(n, M - A));
      c.roofB = glm::normalize(glm::cross(B - M, n));
      c.roofAHull = hullExtent(c, c.roofA);
      c.roofBHull = hullExtent(c, c.roofB);
    }
  }
  double tLo = std::numeric_limits<double>::max(), tHi = -tLo, reach2 = 0.0;
  // The box's projection onto the plane across the axis is the hull of its corners' (distance
  // to the axis and t are convex and linear: their extremes are at corners). The hull misses the
  // axis when every corner lies on the centre's side of the line across it; then the angles it
  // spans are the corners' around the centre's (ordered by their tangents, all within pi / 2),
  // else every sector.
  bool everySector = !(cx * cx + cy * cy > 0.0);
  double tanLo = 0.0, tanHi = 0.0;
  glm::dvec2 pLo(cx, cy), pHi(cx, cy);
  for (int k = 0; k < 8; ++k) {
    const glm::dvec3 p =
        glm::dvec3(k & 1 ? hi.x : lo.x, k & 2 ? hi.y : lo.y, k & 4 ? hi.z : lo.z) - A;
    const double x = glm::dot(p, e1), y = glm::dot(p, e2), t = glm::dot(p, ab) / ab2;
    tLo = std::min(tLo, t);
    tHi = std::max(tHi, t);
    reach2 = std::max(reach2, x * x + y * y);
    const double along = cx * x + cy * y;
    if (!(along > 0.0)) {
      everySector = true;
      continue;
    }
    const double tangent = (cx * y - cy * x) / along;
    if (tangent < tanLo) tanLo = tangent, pLo = {x, y};
    if (tangent > tanHi) tanHi = tangent, pHi = {x, y};
  }
  c.tOLo = float(tLo);
  c.tOHi = float(tHi);
  c.reach = float(std::sqrt(reach2) * (1.0 + LINEA_REACH_MARGIN));
  {
    const double along = glm::dot(centre, ab) / ab2;
    const double near = glm::length(centre - along * ab) - glm::length(0.5 * (c.hi - c.lo));
    // The fragment's float distance errs by a few float steps of |O - A| (not of the distance):
    // what covers that is the room the box was grown by beyond the apexes
    // (growForShadowOrigins: the clearance's term, 1% of the bias's, 4e-6 of the extent), as for
    // tOLo and tOHi; the factor below only rounds the float conversion down.
    c.reachLo = float(std::max(0.0, near) * (1.0 - 1e-5) * (1.0 + LINEA_REACH_MARGIN));
  }
  const int S = light.cells.y;
  c.sectors = S;
  if (everySector) return c;
  // A light triangle lies in the half-plane from the axis through its apex, so only what
  // reaches into the wedge between the extreme corners' half-planes can meet one; the normals
  // point inside.
  c.wedge = true;
  c.a = A;
  c.nLo = (-pLo.y * e1 + pLo.x * e2) / glm::length(pLo);
  c.nHi = (pHi.y * e1 - pHi.x * e2) / glm::length(pHi);
  c.slack = wedgeSlack(A, ab2);
  if (!sectors) return c;
  // Padded as the cells pad an occluder's angles (kSectorAnglePad).
  const double scale = double(S) / (2.0 * kPi);
  const int first = int(std::floor((std::atan2(pLo.y, pLo.x) - kSectorAnglePad + kPi) * scale));
  int last = int(std::floor((std::atan2(pHi.y, pHi.x) + kSectorAnglePad + kPi) * scale));
  if (last < first) last += S;  // across the angle pi
  c.sectors = std::min(S, last - first + 1);
  c.firstSector = ((first % S) + S) % S;
  return c;
}

// The occluders as the tile tests take them: each box's half-edge vectors (the third one made
// from the other two, as the fragments make it, in float) and their directions, once per build
// rather than at every test of every tile (the lists' largest cost: perf, in the commit message).
// So too what the separating-axis tests need of an occluder alone (separatedAlongItsAxes,
// separatedAlongTheRoof): a triangle's or quad's plane (and a quad's fourth corner), a box's extent
// along each of its axes; every tile of a frame tests them.
struct Occluders {
  struct Box {
    glm::dvec3 edge[3];
    glm::dvec3 axis[3];                    // edge[i] normalised
    double edgeLength2[3], edgeLength[3];  // |edge[i]|^2, |edge[i]|
    glm::dvec2 extent[3];                  // the box's along axis[i] (extentAlong from the origin)
    // Where axis[i] is a world axis, +-(0, 0, 1) say: that axis (2) plus 1, negated for -;
    // else 0. Most of a room's boxes are so aligned, and the hull's extent along a world axis
    // is its box's (TileCone::hullLo, hullHi), exactly.
    int worldAxis[3];
    // Half the box's extent along n: the sum of its half-edges' projections.
    double radiusAlong(const glm::dvec3& n) const {
      return std::abs(glm::dot(edge[0], n)) + std::abs(glm::dot(edge[1], n)) +
             std::abs(glm::dot(edge[2], n));
    }
  };
  struct Plane {
    glm::dvec3 n;                  // (p1 - p0) x (p2 - p0)
    double d = 0.0, length = 0.0;  // n . p0, |n|
    glm::dvec3 fourth;             // a quad's fourth corner (polygonCorners), a triangle's p2
    int solid = -1;                // occluderSolid
    glm::dvec3 unit{0.0};          // n / |n| and d / |n|, where |n| > 0
    double unitD = 0.0;
  };
  const std::vector<GpuOccluder>& all;
  std::vector<std::int32_t> slot;  // per occluder: its index in boxes or planes, -1 for spheres
  std::vector<Box> boxes;
  std::vector<Plane> planes;

  explicit Occluders(const std::vector<GpuOccluder>& occluders)
      : all(occluders), slot(occluders.size(), -1) {
    for (std::size_t i = 0; i < occluders.size(); ++i) {
      const GpuOccluder& o = occluders[i];
      const glm::dvec3 p0(o.p0);
      glm::dvec3 corners[4];
      if (const int n = polygonCorners(o, corners)) {
        slot[i] = std::int32_t(planes.size());
        Plane t;
        t.n = glm::cross(corners[1] - corners[0], corners[2] - corners[0]);
        t.d = glm::dot(p0, t.n);
        t.length = glm::length(t.n);
        if (t.length > 0.0) {
          t.unit = t.n / t.length;
          t.unitD = t.d / t.length;
        }
        t.fourth = corners[n - 1];
        t.solid = occluderSolid(o);
        planes.push_back(t);
      }
      if (shared::occluderKind(o) != shared::LINEA_OCCLUDER_BOX) continue;
      slot[i] = std::int32_t(boxes.size());
      Box b;
      b.edge[0] = glm::dvec3(o.p1);
      b.edge[1] = glm::dvec3(o.p2);
      b.edge[2] = glm::dvec3(shared::boxThirdEdge(o));
      for (int k = 0; k < 3; ++k) {
        b.edgeLength2[k] = glm::dot(b.edge[k], b.edge[k]);
        b.edgeLength[k] = std::sqrt(b.edgeLength2[k]);
        b.axis[k] = glm::normalize(b.edge[k]);
      }
      for (int k = 0; k < 3; ++k) {
        const double c = glm::dot(p0, b.axis[k]), r = b.radiusAlong(b.axis[k]);
        b.extent[k] = {c - r, c + r};
        b.worldAxis[k] = 0;
        for (int j = 0; j < 3; ++j)
          if (std::abs(b.axis[k][j]) == 1.0 && b.axis[k][(j + 1) % 3] == 0.0 &&
              b.axis[k][(j + 2) % 3] == 0.0)
            b.worldAxis[k] = b.axis[k][j] > 0.0 ? j + 1 : -(j + 1);
      }
      boxes.push_back(b);
    }
    supports.resize(occluders.size());
    for (std::size_t i = 0; i < occluders.size(); ++i) {
      const GpuOccluder& o = occluders[i];
      const int kind = shared::occluderKind(o);
      Support& u = supports[i];
      double size = 0.0;
      auto add = [&](int k, const glm::dvec3& p) {
        u.v[k] = glm::vec3(p);
        size += std::abs(p.x) + std::abs(p.y) + std::abs(p.z);
      };
      add(0, glm::dvec3(o.p0));
      if (kind == shared::LINEA_OCCLUDER_BOX) {
        u.box = true;
        for (int k = 0; k < 3; ++k) add(k + 1, box(std::uint32_t(i)).edge[k]);
      } else if (kind == shared::LINEA_OCCLUDER_SPHERE) {
        u.radius = o.p1.x;
      } else if (slot[i] >= 0) {
        u.corners = 4;
        add(1, glm::dvec3(o.p1));
        add(2, glm::dvec3(o.p2));
        add(3, plane(std::uint32_t(i)).fourth);
      }
      u.size = float(size);
    }
  }
  // Each occluder in float, as the per-pixel plane test reads it (keepWhatSomePixelNeeds): a
  // box's centre and half-edges, a polygon's corners, a sphere's centre and radius; `size`, the
  // sum of their coordinates' magnitudes, bounds what float dot products of them round by.
  struct Support {
    glm::vec3 v[4];
    float radius = 0.0f, size = 0.0f;
    int corners = 0;  // 4 for a polygon (a triangle's third repeated), else 0
    bool box = false;
  };
  std::vector<Support> supports;
  const GpuOccluder& operator[](std::uint32_t i) const { return all[i]; }
  const Box& box(std::uint32_t i) const { return boxes[std::size_t(slot[i])]; }
  const Plane& plane(std::uint32_t i) const { return planes[std::size_t(slot[i])]; }
};

// The extent of occluder i along unit n, from the point o. Inlined, as withinCone: the wedge and
// roof tests call it for most entries of every tile (out of line, 9% of the library's lists).
[[gnu::always_inline]] inline void extentAlong(const Occluders& occluders, std::uint32_t i,
                                               const glm::dvec3& o, const glm::dvec3& n, double& lo,
                                               double& hi) {
  const GpuOccluder& oc = occluders[i];
  const int kind = shared::occluderKind(oc);
  const double c = glm::dot(glm::dvec3(oc.p0) - o, n);
  if (kind == shared::LINEA_OCCLUDER_SPHERE) {
    lo = c - double(oc.p1.x);
    hi = c + double(oc.p1.x);
    return;
  }
  if (kind == shared::LINEA_OCCLUDER_BOX) {
    const double r = occluders.box(i).radiusAlong(n);
    lo = c - r;
    hi = c + r;
    return;
  }
  const double c1 = glm::dot(glm::dvec3(oc.p1) - o, n), c2 = glm::dot(glm::dvec3(oc.p2) - o, n);
  lo = std::min(c, std::min(c1, c2));
  hi = std::max(c, std::max(c1, c2));
  if (kind == shared::LINEA_OCCLUDER_QUAD) {
    const double c3 = glm::dot(occluders.plane(i).fourth - o, n);
    lo = std::min(lo, c3);
    hi = std::max(hi, c3);
  }
}

// The cone test of the tile's light triangles (groupTriangleReach) for an entry. Inlined: called
// for every entry the lists visit, out of line it cost the library's lists 5%.
// With the near side's (groupTriangleFloor), as outsideLightTriangle makes it for each
// fragment: an occluder wholly past every apex, or nearer to the axis than every triangle's near
// edge, is left out. (Each of the library's pixels rules out a third of the entries it visits so;
// at the tiles the hull's planes rule nearly all of those out too, later and at more cost.)
[[gnu::always_inline]] inline bool withinCone(const GpuCellEntry& e, const ApexRange& c) {
  const glm::vec2 t = unpackAxialExtent(e.axialExtent);
  if (!(e.axisDistance <=
        c.reach *
            (shared::groupTriangleReach(c.tOLo, c.tOHi, 0.0f, 1.0f, t.x, t.y) + LINEA_CONE_SLACK)))
    return false;
  const float floor = shared::groupTriangleFloor(c.tOLo, c.tOHi, t.x, t.y);
  return !(floor > 1.0f + LINEA_CONE_SLACK ||
           shared::entryAxisDistanceMax(e) * (1.0f + 2.0f * LINEA_REACH_MARGIN) <
               c.reachLo * (floor - LINEA_CONE_SLACK));
}

bool outsideWedge(const Occluders& occluders, std::uint32_t i, const TileCone& c) {
  double lo, hi;
  extentAlong(occluders, i, c.a, c.nLo, lo, hi);
  if (hi < -c.slack) return true;
  extentAlong(occluders, i, c.a, c.nHi, lo, hi);
  return hi < -c.slack;
}

// The faces of box o that some apex of the tile can face, as the bits of hiddenByPiece's pieces:
// piece i is the face across e_i turned towards O, none where O lies between the pair's planes
// (boxFace), which holds for the whole tile when its box lies within them, with a margin for the
// fragment's float arithmetic.
unsigned boxPieces(const Occluders& occluders, std::uint32_t index, const TileCone& c) {
  const glm::dvec3 centre = 0.5 * (c.lo + c.hi) - glm::dvec3(occluders[index].p0);
  const glm::dvec3 half = 0.5 * (c.hi - c.lo);
  const Occluders::Box& box = occluders.box(index);
  const double size = glm::length(centre) + glm::length(half);
  unsigned pieces = 0;
  for (unsigned i = 0; i < 3; ++i) {
    const glm::dvec3& f = box.edge[i];
    const double ff = box.edgeLength2[i];
    const double side = glm::dot(centre, f), spread = glm::dot(half, glm::abs(f));
    const double margin = 1e-4 * ff + 1e-5 * size * box.edgeLength[i];
    if (std::abs(side) + spread > ff - margin) pieces |= 1u << i;
  }
  return pieces;
}

// Names in each box entry the pieces worth testing (entryPieces, light_buffer.glsl); none (the
// tile's box reaches inside the box) leaves 0, which means every piece.
void markPieces(const Occluders& occluders, const TileCone& c, std::vector<GpuCellEntry>& list) {
  for (GpuCellEntry& e : list) {
    if (shared::occluderKind(occluders[e.occluder]) == shared::LINEA_OCCLUDER_BOX)
      e.occluder |= boxPieces(occluders, e.occluder, c) << shared::LINEA_ENTRY_PIECES_SHIFT;
  }
}

// The extent along n of the tile's hull (every light triangle of the tile lies in it): its box's,
// in closed form (centre and half-size), and A's and B's.
glm::dvec2 hullExtent(const TileCone& c, const glm::dvec3& n) {
  const double centre = glm::dot(0.5 * (c.lo + c.hi), n);
  const double half = glm::dot(0.5 * (c.hi - c.lo), glm::abs(n));
  const double a = glm::dot(c.lightA, n), b = glm::dot(c.lightB, n);
  return {std::min(centre - half, std::min(a, b)), std::max(centre + half, std::max(a, b))};
}

// Whether the extents [lo, hi] and `hull` along n (of length nLength) are apart by more than
// rounding: a plane across n separates the occluder from every light triangle of the tile.
bool apart(double lo, double hi, glm::dvec2 hull, const TileCone& c, double nLength) {
  const double margin = 1e-5 * (c.scale + std::max(std::abs(lo), std::abs(hi)) / nLength) * nLength;
  return lo > hull.y + margin || hi < hull.x - margin;
}

// Separating-axis tests between the occluder and the tile's hull on the occluder's own face
// normals (a triangle's or quad's, a box's three; separatedAlongItsAxes) and on the sloping sides
// of the light triangle at the tile's centre (roofA, roofB; separatedAlongTheRoof).
bool separatedAlongItsAxes(const Occluders& occluders, std::uint32_t index, const TileCone& c) {
  const int kind = shared::occluderKind(occluders[index]);
  if (kind == shared::LINEA_OCCLUDER_TRIANGLE || kind == shared::LINEA_OCCLUDER_QUAD) {
    const Occluders::Plane& t = occluders.plane(index);
    if (apart(t.d, t.d, hullExtent(c, t.n), c, t.length)) return true;
  } else if (kind == shared::LINEA_OCCLUDER_BOX) {
    // Along each edge's direction, the box's full extent: its edges need not be exactly
    // orthogonal (boxOf accepts a tolerance), so every edge's projection counts.
    const Occluders::Box& b = occluders.box(index);
    for (int k = 0; k < 3; ++k) {
      const int w = b.worldAxis[k];
      const int j = std::abs(w) - 1;
      const glm::dvec2 hull = w > 0   ? glm::dvec2(c.hullLo[j], c.hullHi[j])
                              : w < 0 ? glm::dvec2(-c.hullHi[j], -c.hullLo[j])
                                      : hullExtent(c, b.axis[k]);
      if (apart(b.extent[k].x, b.extent[k].y, hull, c, 1.0)) return true;
    }
  }
  return false;
}

bool separatedAlongTheRoof(const Occluders& occluders, std::uint32_t index, const TileCone& c) {
  if (!c.roof) return false;
  double lo, hi;
  extentAlong(occluders, index, glm::dvec3(0.0), c.roofA, lo, hi);
  if (apart(lo, hi, c.roofAHull, c, 1.0)) return true;
  extentAlong(occluders, index, glm::dvec3(0.0), c.roofB, lo, hi);
  return apart(lo, hi, c.roofBHull, c, 1.0);
}

// A tile's pixels in the G-buffer (rows from the bottom), with their normals.
struct TilePixels {
  const PositionImage* image = nullptr;
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
};

// Whether every light triangle of the tile lies strictly on the side n.x > d of a plane: the
// light's ends and every shaded pixel's shadow origin O. O is the pixel's P lifted off the
// light's line (by at most the clearance, and only within it of the segment) and moved along
// its normal N by LINEA_SHADOW_BIAS times shadowOffset's scale (visibility.glsl). A pixel on
// or near the plane must have N turned to that side, and O beyond the plane by ten times the
// fragment's rounding or more; a pixel farther than O can move from P (the tile's pad) needs
// nothing more. With the light's ends beyond the plane by more than the pad and the clearance,
// a lifted pixel is one of the latter. The plane's own surface then hides nothing from the
// tile's pixels (which lie on it), as the fragment's exact test finds too, at a test per pixel.
// The plane is n.x = d with n unit; extent() gives the distance from the tile to the surface's
// far corners, made only where the light's ends pass (most calls end there).
template <class Extent>
bool tileAbovePlane(const TilePixels& px, const TileCone& c, const glm::dvec3& n, double d,
                    const Extent& extent) {
  const double L = c.lightLength;
  const double lightMargin = c.pad + double(LINEA_LINE_CLEARANCE) * L + 1e-3 * L;
  if (!(glm::dot(n, c.lightA) - d > lightMargin && glm::dot(n, c.lightB) - d > lightMargin))
    return false;
  // The fragment's rounding: a few float steps of the coordinates' scale, and of the distances
  // from the tile to the surface's far corners (`extent`: a floor's two triangles span the room).
  const double rounding = 2e-7 * std::max(c.scale, extent());
  const glm::dvec3& mid = c.lightMid;
  const PositionImage& im = *px.image;
  for (int y = px.y0; y < px.y1; ++y)
    for (int x = px.x0; x < px.x1; ++x) {
      const std::size_t k = std::size_t(y) * std::size_t(im.width) + std::size_t(x);
      const glm::vec4& p = im.pixels[k];
      if (p.w == 0.0f || !std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
        continue;  // not a tile point (buildTileLists)
      const glm::vec4& nw = im.normals[k];
      if (nw.w < 0.0f) continue;  // a tube: not shaded
      const glm::dvec3 P(p), N(nw);
      const double h = glm::dot(n, P) - d;
      if (h > c.pad + rounding) continue;
      const double along = glm::dot(n, N);
      // shadowOffset's scale, as the fragment makes it for P.
      const double scale =
          std::max(std::abs(P.x), std::max(std::abs(P.y), std::abs(P.z))) + glm::length(mid - P);
      const double lift = double(LINEA_SHADOW_BIAS) * scale * along;
      if (!(along >= 0.1 && h + lift > 10.0 * rounding)) return false;
    }
  return true;
}

// Whether the tile's pixels lie on the plane of a triangle or quad occluder with all their light
// triangles above it (tileAbovePlane): a room's floor, walls and ceiling are large triangles
// that every pixel on them tested (1.1 of the cafeteria's 2.55 occluders tested per pixel and
// light). Boxes' faces are not tried: that cost the lists more time than it saved the walk.
bool belowTheTile(const Occluders& occluders, std::uint32_t index, const TilePixels& px,
                  const TileCone& c) {
  const GpuOccluder& o = occluders[index];
  const int kind = shared::occluderKind(o);
  if (kind == shared::LINEA_OCCLUDER_TRIANGLE || kind == shared::LINEA_OCCLUDER_QUAD) {
    const Occluders::Plane& t = occluders.plane(index);  // made once per build
    if (!(t.length > 0.0)) return false;
    auto extent = [&] {
      const glm::dvec3 p0(o.p0), p1(o.p1), p2(o.p2);
      const glm::dvec3 mid = 0.5 * (c.lo + c.hi);
      return glm::length(0.5 * (c.hi - c.lo)) +
             std::max({glm::length(p0 - mid), glm::length(p1 - mid), glm::length(p2 - mid),
                       glm::length(t.fourth - mid)});
    };
    return tileAbovePlane(px, c, t.unit, t.unitD, extent) ||
           tileAbovePlane(px, c, -t.unit, -t.unitD, extent);
  }
  return false;
}

// The extent along unit u of a solid's opening: of the disk of its radius, as thick as its
// loop is, that holds its polygon.
glm::dvec2 capExtent(const SolidCap& cap, const glm::dvec3& u) {
  const double along = glm::dot(glm::dvec3(cap.normal), u);
  const double r = double(cap.radius) * std::sqrt(std::max(0.0, 1.0 - along * along)) +
                   double(cap.thickness) * std::abs(along);
  const double centre = glm::dot(glm::dvec3(cap.centre), u);
  return {centre - r, centre + r};
}

// Whether a plane separates the opening from every light triangle of the tile (their hull):
// one across a world axis, the opening's normal, the light plane through the tile's centre or
// the light triangle's sloping sides there, the perpendicular from the light's axis through the
// opening's centre, or a side of the tile's wedge.
bool capApart(const SolidCap& cap, const TileCone& c) {
  glm::dvec3 axes[8] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, glm::dvec3(cap.normal)};
  int count = 4;
  if (c.roof) {
    axes[count++] = c.lightPlane;
    axes[count++] = c.roofA;
    axes[count++] = c.roofB;
  }
  const glm::dvec3 ab = c.lightB - c.lightA, to = glm::dvec3(cap.centre) - c.lightA;
  const glm::dvec3 across = to - ab * (glm::dot(to, ab) / glm::dot(ab, ab));
  if (glm::dot(across, across) > 0.0) axes[count++] = glm::normalize(across);
  for (int k = 0; k < count; ++k) {
    const glm::dvec2 e = capExtent(cap, axes[k]);
    if (apart(e.x, e.y, hullExtent(c, axes[k]), c, 1.0)) return true;
  }
  // Outside the wedge of the apexes' half-planes around the axis, which holds the hull
  // (outsideWedge): near the light, where openings beside it are, the hull is that thin.
  if (!c.wedge) return false;
  for (const glm::dvec3& n : {c.nLo, c.nHi})
    if (capExtent(cap, n).y - glm::dot(c.a, n) < -c.slack) return true;
  return false;
}

// Which solids' faces a tile's list may leave out where no apex of the tile faces them: a
// shadow ray from O outside a solid (its bounds) first crosses the closed surface where it
// enters, through a face with O in front; where no light triangle of the tile reaches an opening
// (capApart), that face is one of the mesh's. Not where the light's cells kept only the faces
// lit from it (cellsKeepOnlyLitFaces): those are the faces rays leave through, and each crossing
// keeps one of its two faces by one rule alone. Decided once per solid and tile (a stamp per
// tile), for the tile's cone; the cells' rule once per solid and light, where the lists first
// meet the solid's faces (most solids are in no list of most lights).
struct SolidFacing {
  const std::vector<SolidBounds>& solids;
  std::vector<signed char> litOnly;  // per light and solid: 1, 0, -1 not yet known
  std::vector<std::uint32_t> stamp;
  std::vector<char> verdict;
  std::uint32_t now = 0;
  std::size_t light = 0;      // the tile's light
  glm::dvec3 lightA, lightB;  // its ends

  SolidFacing(const std::vector<SolidBounds>& s, int lights)
      : solids(s),
        litOnly(std::size_t(std::max(lights, 0)) * s.size(), -1),
        stamp(s.size(), 0),
        verdict(s.size(), 0) {}
  // A new tile, or the same tile's next light: light l, a -> b.
  void begin(int l, const GpuLinearLight& record) {
    light = std::size_t(l);
    lightA = glm::dvec3(glm::vec3(record.a));
    lightB = glm::dvec3(glm::vec3(record.b));
    if (++now == 0) {  // wrapped: no stamp may match
      std::fill(stamp.begin(), stamp.end(), 0u);
      now = 1;
    }
  }
  bool frontFacesOnly(int solid, const TileCone& c) {
    const auto k = std::size_t(solid);
    if (stamp[k] == now) return verdict[k];
    stamp[k] = now;
    verdict[k] = 0;
    signed char& lit = litOnly[light * solids.size() + k];
    if (lit < 0) lit = cellsKeepOnlyLitFaces(solids[k], lightA, lightB) ? 1 : 0;
    if (lit) return false;
    const SolidBounds& b = solids[k];
    const glm::dvec3 pad = 1e-4 * (glm::dvec3(b.hi) - glm::dvec3(b.lo)) + 1e-5 * c.scale;
    const glm::dvec3 lo = glm::dvec3(b.lo) - pad, hi = glm::dvec3(b.hi) + pad;
    const bool outside = glm::any(glm::lessThan(c.hi, lo)) || glm::any(glm::greaterThan(c.lo, hi));
    if (!outside) return false;
    for (const SolidCap& cap : b.caps)
      if (!capApart(cap, c)) return false;
    verdict[k] = 1;
    return true;
  }
};

// Which side of the plane of face t every apex of the tile (its box) lies on, beyond rounding:
// -1 behind, 1 in front, 0 neither.
int tileSideOfFace(const Occluders::Plane& t, const TileCone& c) {
  const double centre = glm::dot(0.5 * (c.lo + c.hi), t.n);
  const double half = glm::dot(0.5 * (c.hi - c.lo), glm::abs(t.n));
  const double margin = 1e-5 * (c.scale * t.length + std::abs(t.d));
  return centre + half < t.d - margin ? -1 : (centre - half > t.d + margin ? 1 : 0);
}
bool tileBehindFace(const Occluders::Plane& t, const TileCone& c) {
  return tileSideOfFace(t, c) < 0;
}

// Whether occluder i is a face of a solid that no apex of the tile faces, where that face can
// be left out (SolidFacing).
bool turnedAway(const Occluders& occluders, std::uint32_t i, const TileCone& c,
                SolidFacing& facing) {
  if (occluders.slot[i] < 0 || shared::occluderKind(occluders[i]) == shared::LINEA_OCCLUDER_BOX)
    return false;
  const Occluders::Plane& t = occluders.plane(i);
  if (t.solid < 0 || std::size_t(t.solid) >= facing.solids.size()) return false;
  return tileBehindFace(t, c) && facing.frontFacesOnly(t.solid, c);
}

// Eight floats, as one AVX register holds them (GCC's and Clang's vector extensions: two SSE2
// registers on x86-64 without AVX, plain code elsewhere), and their lanes' comparisons (-1 true,
// 0 false). Aligned to 16 bytes (as operator new's memory is), not 32: loads are unaligned.
typedef float Float8 __attribute__((vector_size(32), aligned(16)));
typedef std::int32_t Mask8 __attribute__((vector_size(32), aligned(16)));

// The apex ranges (ApexRange) of up to kConeLaneTiles tiles of a group (tile_lists.h), eight to
// a lane, for the cone test of an entry against all of them at once (tilesWithinCone). A lane
// past the tiles has reach -1, which no entry is within.
static_assert(kConeLaneTiles <= 32, "tilesWithinCone's bits are a 32-bit word");
struct TileConeLanes {
  struct Lanes {
    Float8 tOLo, tOHi, reach, reachLo;
  };
  std::vector<Lanes> lanes;

  void assign(const std::vector<TileCone>& cones) {
    lanes.assign((cones.size() + 7) / 8, Lanes{});
    for (Lanes& l : lanes)
      for (int k = 0; k < 8; ++k) l.reach[k] = -1.0f;
    for (std::size_t i = 0; i < cones.size(); ++i) {
      Lanes& l = lanes[i / 8];
      const int k = int(i % 8);
      l.tOLo[k] = cones[i].tOLo;
      l.tOHi[k] = cones[i].tOHi;
      l.reach[k] = cones[i].reach;
      l.reachLo[k] = cones[i].reachLo;
    }
  }
};

// withinCone of entry e for each tile of `t`, as bits (tile i: bit i): the same float operations
// in the same order, lane by lane (no fused multiply-add: the build contracts none), so the
// same answers (a second form of groupTriangleReach and groupTriangleFloor, light_buffer.glsl:
// TileLists.TheGroupsLanesListWhatEachTilesOwnConeTestLists fails where the two part); for a
// group's list its tiles' cone tests cost one pass, and each tile then visits only what passes its
// own (in the library 1.8 of its 3.8 million visits a frame were entries the cone test ruled out).
// Cloned for AVX2 where the machine has it.
__attribute__((target_clones("avx2", "default"))) std::uint32_t tilesWithinCone(
    const TileConeLanes& t, const GpuCellEntry& e) {
  const Float8 zero{}, one = zero + 1.0f;
  const glm::vec2 ext = unpackAxialExtent(e.axialExtent);
  const Float8 ta = zero + ext.x, tb = zero + ext.y, axisDistance = zero + e.axisDistance;
  const Float8 far = zero + shared::entryAxisDistanceMax(e) * (1.0f + 2.0f * LINEA_REACH_MARGIN);
  std::uint32_t bits = 0;
  for (std::size_t n = 0; n < t.lanes.size(); ++n) {
    const TileConeLanes::Lanes& l = t.lanes[n];
    // groupTriangleReach(tOLo, tOHi, 0, 1, ta, tb), max and min as GLM's (a select).
    Float8 left = tb / l.tOLo, right = (one - ta) / (one - l.tOHi);
    left = l.tOLo > zero ? (left < zero ? zero : left) : one;
    right = one > l.tOHi ? (right < zero ? zero : right) : one;
    const Float8 w = tb < l.tOLo ? left : (ta > l.tOHi ? right : one);
    // groupTriangleFloor(tOLo, tOHi, ta, tb).
    const Float8 pastX = ta / l.tOHi, pastY = (ta - one) / (l.tOHi - one);
    const Float8 beforeX = tb / l.tOLo, beforeY = (one - tb) / (one - l.tOLo);
    const Float8 past = pastY < pastX ? pastY : pastX;
    const Float8 before = beforeY < beforeX ? beforeY : beforeX;
    const Float8 floor = l.tOLo > one ? past : (l.tOHi < zero ? before : zero);
    const Mask8 in =
        (axisDistance <= l.reach * (w + LINEA_CONE_SLACK)) &
        ~((floor > one + LINEA_CONE_SLACK) | (far < l.reachLo * (floor - LINEA_CONE_SLACK)));
    for (int k = 0; k < 8; ++k)
      if (in[k]) bits |= 1u << unsigned(8 * n + std::size_t(k));
  }
  return bits;
}

// The entries of a larger tile's list (sorted, each occluder once) that the tile can reach;
// with the tile's pixels (and their normals), less those its pixels lie on (belowTheTile); less
// the faces of solids that no apex of the tile faces (turnedAway). With `within`, entry j's cone
// test is its bit `tile` (tilesWithinCone), else withinCone's. (Visiting only the entries whose
// bit is set, from each tile's bits of the list, took the library's lists 1.5 ms longer.)
void filterList(const Occluders& occluders, const TileCone& c,
                const std::vector<GpuCellEntry>& from, std::vector<GpuCellEntry>& list,
                SolidFacing& facing, const TilePixels* pixels = nullptr, bool roof = true,
                const std::uint32_t* within = nullptr, int tile = 0) {
  list.clear();
  for (std::size_t j = 0; j < from.size(); ++j) {
    const GpuCellEntry& e = from[j];
    if (e.axisDistance > c.reach * (1.0f + LINEA_CONE_SLACK)) break;
    if (within ? !(within[j] >> unsigned(tile) & 1u) : !withinCone(e, c)) continue;
    if (turnedAway(occluders, e.occluder, c, facing)) continue;
    // The cheapest first (along a world axis a box's test reads the hull's box).
    if (separatedAlongItsAxes(occluders, e.occluder, c)) continue;
    if (c.wedge && outsideWedge(occluders, e.occluder, c)) continue;
    if (roof && separatedAlongTheRoof(occluders, e.occluder, c)) continue;
    if (pixels && belowTheTile(occluders, e.occluder, *pixels, c)) continue;
    list.push_back(e);
  }
}

// The shaded pixels' apexes of a tile for one light, as the per-pixel test of the tile's list
// reads them (keepWhatSomePixelNeeds): for each, the cone test's bounds over the cube of what O
// can be (P within the tile's pad, as for the tile's box) and the light plane through the axis
// and P, with the most that O's plane can lie off it within the cone. A tile's box spans its
// pixels' depths (a depth edge, a grazing floor), and its cone and wedge reach much farther than
// any one pixel's. In lanes of eight (the last apex repeated to fill them: any lane that passes
// is what counts).
struct PixelApexes {
  int count = 0;  // apexes, a multiple of 8
  // groupTriangleReach and groupTriangleFloor (lo = 0, hi = 1) over [tOLo, tOHi], with their
  // divisions made once: 1 / tOLo where tOLo > 0 (else 0), 1 / (1 - tOHi) where tOHi < 1; past
  // B (pastB: -1) the floor is min(ta floor1, (ta - 1) floor2), before A min(tb floor1,
  // (1 - tb) floor2) (floor1 = floor2 = 0 where some apex lies within the span: floor 0).
  // The light plane: its unit normal n and the slack of its test (infinite: none, where P lies
  // within 2 sqrt(3) pads of the axis, where the slack would rule out little and the normal is
  // ill-conditioned; for speed, not for exactness).
  struct Lanes {
    Float8 tOLo, tOHi, reach, reachLo, perLo, perHi, floor1, floor2;
    Mask8 pastB;
    Float8 nx, ny, nz, slack;
  };
  std::vector<Lanes> lanes;
  glm::vec3 a;         // the light's end A, from which the plane test measures
  float aSize = 0.0f;  // the sum of A's coordinates' magnitudes
};

// The apexes of the tile's shaded pixels (tileAbovePlane's: drawn, finite, not a tube) into out.
void pixelApexes(const TilePixels& px, const TileCone& c, PixelApexes& out) {
  out.count = 0;
  out.lanes.clear();
  out.a = glm::vec3(c.lightA);
  out.aSize = std::abs(out.a.x) + std::abs(out.a.y) + std::abs(out.a.z);
  const glm::dvec3 ab = c.lightB - c.lightA;
  const double ab2 = glm::dot(ab, ab);
  if (!(ab2 > 0.0)) return;
  // The cube of half-size pad around P: its axial range, and its corners within sqrt(3) pads.
  const double corner = std::sqrt(3.0) * c.pad;
  const double spread = c.pad * (std::abs(ab.x) + std::abs(ab.y) + std::abs(ab.z)) / ab2;
  const double floatSlack = wedgeSlack(c.lightA, ab2), abLength = std::sqrt(ab2);
  const PositionImage& im = *px.image;
  PixelApexes::Lanes l{};
  for (int y = px.y0; y < px.y1; ++y)
    for (int x = px.x0; x < px.x1; ++x) {
      const std::size_t i = std::size_t(y) * std::size_t(im.width) + std::size_t(x);
      const glm::vec4& p = im.pixels[i];
      if (p.w == 0.0f || !std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
        continue;
      if (im.normals && im.normals[i].w < 0.0f) continue;
      const glm::dvec3 d = glm::dvec3(p) - c.lightA;
      const double along = glm::dot(d, ab) / ab2;
      const glm::dvec3 perp = d - along * ab;
      const double dist = glm::length(perp);
      const float lo = float(along - spread), hi = float(along + spread);
      const int k = out.count % 8;
      l.tOLo[k] = lo;
      l.tOHi[k] = hi;
      // As tileCone's, from the cube's corners' bounds (the fragment's rounding is in the pad).
      l.reach[k] = float((dist + corner) * (1.0 + LINEA_REACH_MARGIN));
      l.reachLo[k] =
          float(std::max(0.0, dist - corner) * (1.0 - 1e-5) * (1.0 + LINEA_REACH_MARGIN));
      l.perLo[k] = lo > 0.0f ? 1.0f / lo : 0.0f;
      l.perHi[k] = hi < 1.0f ? 1.0f / (1.0f - hi) : 0.0f;
      l.pastB[k] = lo > 1.0f ? -1 : 0;
      l.floor1[k] = lo > 1.0f ? 1.0f / hi : (hi < 0.0f ? 1.0f / lo : 0.0f);
      l.floor2[k] = lo > 1.0f ? 1.0f / (hi - 1.0f) : (hi < 0.0f ? 1.0f / (1.0f - lo) : 0.0f);
      // O's half-plane turns from P's by at most asin(corner / dist) about the axis: a point of
      // its light triangle (within dist + corner of the axis) then lies within
      // (dist + corner) corner / dist of P's plane; the wedge's slack covers the fragment's
      // float tests, as the tile's wedge's.
      // (ab x perp is ab's length times dist long: the two are orthogonal.)
      const glm::dvec3 n = glm::cross(ab, perp) / (abLength * dist);
      const bool plane = dist > 2.0 * corner;
      l.nx[k] = float(n.x);
      l.ny[k] = float(n.y);
      l.nz[k] = float(n.z);
      l.slack[k] = plane ? float((dist + corner) * corner / dist + floatSlack)
                         : std::numeric_limits<float>::infinity();
      if (++out.count % 8 == 0) out.lanes.push_back(l);
    }
  if (out.count % 8 == 0) return;
  for (int k = out.count % 8, last = k - 1; k < 8; ++k, ++out.count) {
    for (Float8* v : {&l.tOLo, &l.tOHi, &l.reach, &l.reachLo, &l.perLo, &l.perHi, &l.floor1,
                      &l.floor2, &l.nx, &l.ny, &l.nz, &l.slack})
      (*v)[k] = (*v)[last];
    l.pastB[k] = l.pastB[last];
  }
  out.lanes.push_back(l);
}

// Whether some pixel of the tile may need entry e (somewhere in its cone and off no light plane
// of it by more than the slack). Cloned for AVX2 where the machine has it (eight lanes at once).
__attribute__((target_clones("avx2", "default"))) bool somePixelNeeds(const Occluders& occluders,
                                                                      const PixelApexes& px,
                                                                      const GpuCellEntry& e) {
  const Float8 zero{}, one = zero + 1.0f;
  const glm::vec2 t = unpackAxialExtent(e.axialExtent);
  const Float8 ta = zero + t.x, tb = zero + t.y, axisDistance = zero + e.axisDistance;
  const Float8 far = zero + shared::entryAxisDistanceMax(e) * (1.0f + 2.0f * LINEA_REACH_MARGIN);
  // The occluder from A (Occluders::Support), with what float dot products of its vectors and of
  // A's round by to spare: a loose bound (the vectors' coordinates rather than their offsets
  // from A), which far from the origin leaves the plane test little to rule out.
  const Occluders::Support& u = occluders.supports[e.occluder];
  glm::vec3 v[4] = {u.v[0] - px.a, u.v[1], u.v[2], u.v[3]};
  const int corners = u.corners;
  for (int k = 1; k < corners; ++k) v[k] -= px.a;
  const Float8 rounding = zero + (2e-6f * (u.size + 4.0f * px.aSize) + u.radius);
  for (const PixelApexes::Lanes& l : px.lanes) {
    // withinCone in eight lanes (the same bounds: NaN rules nothing out).
    Float8 left = tb * l.perLo, right = (one - ta) * l.perHi;
    left = l.tOLo > zero ? (left > zero ? left : zero) : one;
    right = l.tOHi < one ? (right > zero ? right : zero) : one;
    const Float8 w = tb < l.tOLo ? left : (ta > l.tOHi ? right : one);
    const Float8 x = l.pastB ? ta : tb, y = l.pastB ? ta - one : one - tb;
    const Float8 x1 = x * l.floor1, y2 = y * l.floor2;
    const Float8 floor = y2 < x1 ? y2 : x1;
    Mask8 out = (axisDistance > l.reach * (w + LINEA_CONE_SLACK)) |
                (floor > one + LINEA_CONE_SLACK) | (far < l.reachLo * (floor - LINEA_CONE_SLACK));
    // The occluder's extent along the light plane's normal, against the plane's slack.
    Float8 lo, hi;
    if (corners == 0) {
      Float8 d[4];
      for (int k = 0; k < 4; ++k) d[k] = v[k].x * l.nx + v[k].y * l.ny + v[k].z * l.nz;
      const Float8 centre = d[0];
      Float8 r = zero;
      if (u.box)
        for (int k = 1; k < 4; ++k) r += d[k] < 0.0f ? -d[k] : d[k];
      lo = centre - r;
      hi = centre + r;
    } else {
      lo = hi = v[0].x * l.nx + v[0].y * l.ny + v[0].z * l.nz;
      for (int k = 1; k < corners; ++k) {
        const Float8 d = v[k].x * l.nx + v[k].y * l.ny + v[k].z * l.nz;
        lo = d < lo ? d : lo;
        hi = d > hi ? d : hi;
      }
    }
    const Float8 slack = l.slack + rounding;
    out |= (lo > slack) | (hi < -slack);
    // Every lane out: the lanes' bits all set (folded in 64-bit words, no lane extracted).
    std::uint64_t q[4];
    std::memcpy(q, &out, sizeof q);
    if ((q[0] & q[1] & q[2] & q[3]) != ~std::uint64_t(0)) return true;
  }
  return false;
}

// Leaves out of a tile's list what no pixel of it can need (somePixelNeeds): entries that every
// pixel's cone test rules out (withinCone's, with the pixel's light triangle at its widest, the
// whole tube) or that lie wholly off every pixel's light plane (the light triangle lies in it:
// such an occluder hides nothing). What each pixel would test of the list is kept, so its image
// is the same; in the library a pixel-light then visits 4.9 entries of its tile's list instead
// of 12.2.
void keepWhatSomePixelNeeds(const Occluders& occluders, const PixelApexes& px,
                            std::vector<GpuCellEntry>& list) {
  if (px.count == 0) return;  // no pixel shaded: every light triangle is empty
  std::size_t kept = 0;
  for (const GpuCellEntry& e : list)
    if (somePixelNeeds(occluders, px, e)) list[kept++] = e;
  list.resize(kept);
}

// The order of a tile's list: by distance to the axis, then by occluder (the pieces' bits
// aside).
bool nearerToTheAxis(const GpuCellEntry& x, const GpuCellEntry& y) {
  const unsigned a = x.occluder & shared::LINEA_ENTRY_INDEX,
                 b = y.occluder & shared::LINEA_ENTRY_INDEX;
  return x.axisDistance < y.axisDistance || (x.axisDistance == y.axisDistance && a < b);
}

// Gathers one kind's entries (kind 0: the cells walked first, boxes and long polygons; 1: the
// others) of the cells the tile's light triangles can reach into `list`, each occluder once (the
// least distance and the widest extent of its entries), unsorted (each within the cone, so
// within its reach: filterList needs no order for them).
void gatherKind(const LightBuffers& buffers, const Occluders& occluders,
                const GpuLinearLight& light, const TileCone& c, int kind, std::vector<int>& slotOf,
                std::vector<GpuCellEntry>& list, std::vector<unsigned>& ruledOut) {
  list.clear();
  ruledOut.clear();
  const int S = light.cells.y;
  const int first = light.cells.x;
  const float w = light.e2.w;
  const int slabLo = shared::slabOf(std::min(c.tOLo, 0.0f), w);
  const int slabHi = shared::slabOf(std::max(c.tOHi, 1.0f), w);
  for (int n = 0; n < c.sectors; ++n) {
    const int sector = (c.firstSector + n) % S;
    const GpuCell& mask = buffers.cells[std::size_t(first + 2 * LINEA_SLABS * S + sector)];
    const unsigned bits = kind == 0 ? mask.count : mask.first;
    const int base = first + LINEA_SLABS * sector + (kind == 0 ? LINEA_SLABS * S : 0);
    for (int k = slabLo; k <= slabHi; ++k) {
      if (!(bits >> unsigned(k) & 1u)) continue;
      const GpuCell& cell = buffers.cells[std::size_t(base + k)];
      const float slabReach =
          c.reach * (shared::groupTriangleReach(c.tOLo, c.tOHi, 0.0f, 1.0f, shared::slabEdge(k, w),
                                                shared::slabEdge(k + 1, w)) +
                     LINEA_CONE_SLACK);
      for (unsigned i = 0; i < cell.count; ++i) {
        const GpuCellEntry& e = buffers.entries[cell.first + i];
        if (e.axisDistance > slabReach) break;
        if (!withinCone(e, c)) continue;
        int& slot = slotOf[e.occluder];
        if (slot == -2) continue;  // outside the wedge
        if (slot == -1 && c.wedge && outsideWedge(occluders, e.occluder, c)) {
          slot = -2;
          ruledOut.push_back(e.occluder);
          continue;
        }
        // A tile's list spans sectors: its entries keep all of a sector's bins (no arc), so
        // their farAndArc words order as their distance bounds do (positive floats' bits).
        const std::uint32_t far = (e.farAndArc & kAxisDistanceMaxBits) | kWholeSectorArc;
        if (slot < 0) {
          slot = int(list.size());
          list.push_back(e);
          list.back().farAndArc = far;
          continue;
        }
        GpuCellEntry& m = list[std::size_t(slot)];
        m.axisDistance = std::min(m.axisDistance, e.axisDistance);
        m.farAndArc = std::max(m.farAndArc, far);
        m.axialExtent = widerAxialExtent(m.axialExtent, e.axialExtent);
      }
    }
  }
  for (const GpuCellEntry& e : list) slotOf[e.occluder] = -1;
  for (unsigned o : ruledOut) slotOf[o] = -1;
}

// Where a tile's list stands chords for a prism's faces (SolidPrism). The faces every apex of
// the tile faces (F, tileSideOfFace) make a run of the ring; a chord between lateral edges i and
// j of the ring (a quad inside the prism) cuts it in two, the run i..j - 1 on one side. A ray
// from an apex that crosses a face of the run enters the prism there (the apex faces it) and
// leaves that side through the chord, through an end, or not at all (the light inside it): where
// no light triangle of the tile reaches either end (capApart) and the light's line misses the
// prism, it crosses the chord. And a ray that meets the chord enters the prism through a face,
// not an end. So the chord over F's edges (or two that overlap) hides all that F's faces hide
// and nothing the prism's faces do not: standing for F's faces it changes no hidden interval, at
// one or two tests for several (whichever of the prism's faces the list holds beside them).
// Face k of a prism's ring (k taken mod n), and k's place in it.
int ringIndex(int k, int n) {
  return ((k % n) + n) % n;
}
std::uint32_t faceAt(const SolidPrism& p, int k) {
  return p.faces[std::size_t(ringIndex(k, int(p.faces.size())))];
}

struct PrismChords {
  const LightBuffers& buffers;
  const std::vector<std::int8_t>& faceOf;  // per occluder: its face number in its prism, or -1
  // Per light and solid, made where a tile first needs it: whether the light's line misses the
  // prism (1, 0; -1 not yet known).
  std::vector<signed char> misses;
  // Per light and solid, where a tile first needs one: the offset in `entries` of its chords'
  // entries (wholeAxisEntry), in the prism's order (-1: not yet made). Only the prisms the
  // worker's tiles use get them.
  std::vector<std::int32_t> chordsAt;
  std::vector<GpuCellEntry> entries;
  std::vector<std::pair<int, std::uint64_t>> found;  // the tile's prisms and their faces listed

  PrismChords(const LightBuffers& b, const std::vector<std::int8_t>& f, int l)
      : buffers(b),
        faceOf(f),
        misses(std::size_t(l) * b.solids.size(), -1),
        chordsAt(std::size_t(l) * b.solids.size(), -1) {}

  bool lineMisses(int l, const GpuLinearLight& light, int solid) {
    signed char& m = misses[std::size_t(l) * buffers.solids.size() + std::size_t(solid)];
    if (m >= 0) return m != 0;
    const SolidPrism& p = buffers.solids[std::size_t(solid)].prism;
    const glm::dvec3 A(glm::vec3(light.a)), u = glm::normalize(glm::dvec3(glm::vec3(light.b)) - A);
    auto across = [&](const glm::dvec3& x) { return (x - A) - glm::dot(x - A, u) * u; };
    // The prism lies within the hull of its ends' disks, so within the larger radius of the
    // segment between their centres.
    const glm::dvec3 p0 = across(glm::dvec3(p.ends[0].centre)),
                     dp = across(glm::dvec3(p.ends[1].centre)) - p0;
    const double dd = glm::dot(dp, dp);
    const double s = dd > 0.0 ? std::clamp(-glm::dot(p0, dp) / dd, 0.0, 1.0) : 0.0;
    double radius = 0.0, scale = glm::length(A);
    for (const SolidCap& end : p.ends) {
      radius = std::max(radius, double(end.radius) + double(end.thickness));
      scale = std::max(scale, glm::length(glm::dvec3(end.centre)));
    }
    m = glm::length(p0 + s * dp) > radius * (1.0 + 1e-3) + 1e-5 * scale ? 1 : 0;
    return m != 0;
  }

  // The entry of the prism's chord `chord` (an occluder's index) for light l.
  GpuCellEntry chordEntry(int l, const GpuLinearLight& light, int solid, std::uint32_t chord) {
    const SolidPrism& p = buffers.solids[std::size_t(solid)].prism;
    std::int32_t& at = chordsAt[std::size_t(l) * buffers.solids.size() + std::size_t(solid)];
    if (at < 0) {
      at = std::int32_t(entries.size());
      const std::uint32_t count = std::uint32_t(p.faces.size()) * std::uint32_t(p.chordSteps);
      for (std::uint32_t k = 0; k < count; ++k)
        entries.push_back(
            wholeAxisEntry(buffers.occluders[p.firstChord + k], p.firstChord + k, light));
    }
    return entries[std::size_t(at) + (chord - p.firstChord)];
  }

  // Stands chords for the faces of each prism in the tile's lists (both kinds) where that holds.
  void stand(const Occluders& occluders, const TileCone& c, int l, const GpuLinearLight& light,
             std::vector<GpuCellEntry> lists[2]) {
    found.clear();
    for (int kind = 0; kind < 2; ++kind)
      for (const GpuCellEntry& e : lists[kind]) {
        const std::uint32_t i = e.occluder & shared::LINEA_ENTRY_INDEX;
        if (faceOf[i] < 0) continue;
        const int solid = occluders.plane(i).solid;
        auto it =
            std::find_if(found.begin(), found.end(),
                         [&](const std::pair<int, std::uint64_t>& f) { return f.first == solid; });
        if (it == found.end()) it = found.insert(found.end(), {solid, 0u});
        it->second |= std::uint64_t(1) << faceOf[i];
      }
    for (const auto& [solid, listed] : found) {
      if (std::popcount(listed) < 2) continue;
      const SolidPrism& p = buffers.solids[std::size_t(solid)].prism;
      const int n = int(p.faces.size());
      if (p.chordSteps == 0) continue;
      if (!lineMisses(l, light, solid)) continue;
      // The run of faces every apex faces, from a listed one outwards: its faces alone are
      // tested (a convex ring's faces facing a box make one run).
      auto faces = [&](int k) { return tileSideOfFace(occluders.plane(faceAt(p, k)), c) > 0; };
      int seed = -1;
      for (std::uint64_t rest = listed; rest != 0 && seed < 0; rest &= rest - 1)
        if (faces(std::countr_zero(rest))) seed = std::countr_zero(rest);
      if (seed < 0) continue;
      int start = seed, end = seed + 1;  // the run start..end - 1, mod n
      while (end - start < n && faces(end)) ++end;
      while (end - start < n && faces(start - 1)) --start;
      const int run = end - start;
      if (2 * run > n) continue;  // a convex prism's faces facing a point outside are fewer
      std::uint64_t front = 0;
      for (int k = start; k < end; ++k) front |= std::uint64_t(1) << ringIndex(k, n);
      int step = 1;
      while (2 * step <= run) step *= 2;
      if (step < 2) continue;
      const int chords = run == step ? 1 : 2;
      const std::uint64_t replaced = listed & front;
      if (std::popcount(replaced) <= chords) continue;
      if (!capApart(p.ends[0], c) || !capApart(p.ends[1], c)) continue;
      for (int kind = 0; kind < 2; ++kind)
        std::erase_if(lists[kind], [&](const GpuCellEntry& e) {
          const std::uint32_t i = e.occluder & shared::LINEA_ENTRY_INDEX;
          // Face faceOf[i] of its own prism: this one's where it holds i there.
          const int k = faceOf[i];
          return k >= 0 && k < n && p.faces[std::size_t(k)] == i && (replaced >> k & 1u) != 0;
        });
      const std::uint32_t row =
          p.firstChord + std::uint32_t(n * (std::countr_zero(unsigned(step)) - 1));
      const int from[2] = {start, start + run - step};
      for (int k = 0; k < chords; ++k) {
        const GpuCellEntry e =
            chordEntry(l, light, solid, row + std::uint32_t(ringIndex(from[k], n)));
        if (!withinCone(e, c)) continue;
        lists[1].insert(std::upper_bound(lists[1].begin(), lists[1].end(), e, nearerToTheAxis), e);
      }
    }
  }
};

}  // namespace

int defaultTileSize(int sectors, bool softwareRasteriser) {
  return softwareRasteriser && sectors <= 72 ? kDefaultTileSize : 0;
}

float growForShadowOrigins(glm::vec3& lo, glm::vec3& hi, const glm::vec3& a, const glm::vec3& b) {
  // |O - P| <= clearance (the lift to Q) + LINEA_SHADOW_BIAS (max |Q_i| + |mid - Q|) (the
  // offset along the unit normal, taken at Q); at P the second term is that within 2 bias
  // clearance, which the factor 1.01 covers. Both terms are convex in P, so their largest over
  // the box is at a corner. Float rounding of O and of the fragment's distances adds a few ulps
  // of |P| and L.
  const glm::vec3 mid = 0.5f * (a + b);
  const float L = glm::length(b - a);
  float scale = 0.0f, extent = 0.0f;
  for (int k = 0; k < 8; ++k) {
    const glm::vec3 p(k & 1 ? hi.x : lo.x, k & 2 ? hi.y : lo.y, k & 4 ? hi.z : lo.z);
    const glm::vec3 q = glm::abs(p);
    const float m = std::max(std::max(q.x, q.y), q.z);
    extent = std::max(extent, m);
    scale = std::max(scale, m + glm::length(mid - p));
  }
  const float pad =
      1.01f * (LINEA_LINE_CLEARANCE * L + LINEA_SHADOW_BIAS * scale) + 4e-6f * (extent + L);
  lo -= glm::vec3(pad);
  hi += glm::vec3(pad);
  return pad;
}

TileLists buildTileLists(const LightBuffers& buffers, const std::vector<GpuLinearLight>& lights,
                         int linearLights, const PositionImage& image, int tileSize) {
  TileLists out;
  buildTileLists(buffers, lights, linearLights, image, tileSize, out);
  return out;
}

void buildTileLists(const LightBuffers& buffers, const std::vector<GpuLinearLight>& lights,
                    int linearLights, const PositionImage& image, int tileSize, TileLists& out,
                    int laneTiles) {
  laneTiles = std::clamp(laneTiles, 0, kConeLaneTiles);
  out.entries.clear();
  out.tileSize = std::max(1, tileSize);
  out.tilesX = (image.width + out.tileSize - 1) / out.tileSize;
  out.tilesY = (image.height + out.tileSize - 1) / out.tileSize;
  out.lights = std::clamp(linearLights, 0, int(lights.size()));
  const std::size_t tiles = std::size_t(out.tilesX) * std::size_t(out.tilesY);
  out.cells.assign(tiles * std::size_t(out.lights), GpuCell{0u, 0u});
  if (out.lights == 0 || tiles == 0 || !image.pixels) return;

  std::vector<Box> bounds(tiles);
  for (int y = 0; y < image.height; ++y) {
    Box* row = &bounds[std::size_t(y / out.tileSize) * std::size_t(out.tilesX)];
    const glm::vec4* px = image.pixels + std::size_t(y) * std::size_t(image.width);
    for (int x = 0; x < image.width; ++x) {
      const glm::vec4& p = px[x];
      if (p.w == 0.0f || !std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
        continue;
      Box& b = row[x / out.tileSize];
      b.lo = glm::min(b.lo, glm::vec3(p));
      b.hi = glm::max(b.hi, glm::vec3(p));
    }
  }
  auto boundsOf = [&](int tx, int ty) -> const Box& {
    return bounds[std::size_t(ty) * std::size_t(out.tilesX) + std::size_t(tx)];
  };

  // Two levels: the cells are walked once per group of G x G tiles (about kGroupPixels
  // across), whose list each of its tiles filters with its own, tighter bounds. Walking the
  // cells costs far more per tile than filtering a short list (a group spans a few sectors and
  // slabs whose entries repeat).
  const int G = std::max(1, kGroupPixels / out.tileSize);
  const int groupsX = (out.tilesX + G - 1) / G, groupsY = (out.tilesY + G - 1) / G;
  struct Rows {
    std::vector<GpuCellEntry> entries;
  };
  // Each row of groups' entries, in order; kept from one frame to the next (a frame's lists
  // are megabytes, and fresh memory costs a page fault per 4 KiB).
  thread_local std::vector<Rows> scratch;
  scratch.resize(std::size_t(groupsY));
  std::vector<Rows>& rows = scratch;  // the workers must see this thread's copy
  for (Rows& r : rows) r.entries.clear();
  std::atomic<int> next{0};
  const Occluders occluders(buffers.occluders);
  // Each occluder's face number in its prism (PrismChords), where the prisms have chords.
  std::vector<std::int8_t> faceOf;
  if (buffers.chords > 0 && buffers.chords <= buffers.occluders.size()) {
    faceOf.assign(buffers.occluders.size(), -1);
    for (const SolidBounds& b : buffers.solids)
      if (b.prism.chordSteps > 0)
        for (std::size_t k = 0; k < b.prism.faces.size(); ++k)
          faceOf[b.prism.faces[k]] = std::int8_t(k);
  }
  // Whether a tile's cone needs the roof's planes (tileCone): for openings (SolidFacing's
  // capApart) and prisms' ends (PrismChords).
  const bool capsOrEnds =
      !faceOf.empty() || std::any_of(buffers.solids.begin(), buffers.solids.end(),
                                     [](const SolidBounds& b) { return !b.caps.empty(); });
  auto work = [&] {
    SolidFacing facing(buffers.solids, out.lights);
    PrismChords prisms(buffers, faceOf, faceOf.empty() ? 0 : out.lights);
    std::vector<int> slotOf(buffers.occluders.size(), -1);
    std::vector<GpuCellEntry> groupLists[2], tileLists[2], list;
    std::vector<unsigned> ruledOut;
    std::vector<TileCone> cones;
    TileConeLanes coneLanes;
    std::vector<std::uint32_t> within[2];  // each group list entry's tiles within its cone
    PixelApexes apexes;
    for (int gy; (gy = next++) < groupsY;) {
      Rows& r = rows[std::size_t(gy)];
      for (int gx = 0; gx < groupsX; ++gx) {
        const int tx0 = gx * G, ty0 = gy * G;
        const int tx1 = std::min(out.tilesX, tx0 + G), ty1 = std::min(out.tilesY, ty0 + G);
        Box gb;
        for (int ty = ty0; ty < ty1; ++ty)
          for (int tx = tx0; tx < tx1; ++tx) {
            gb.lo = glm::min(gb.lo, boundsOf(tx, ty).lo);
            gb.hi = glm::max(gb.hi, boundsOf(tx, ty).hi);
          }
        if (gb.empty()) continue;
        for (int l = 0; l < out.lights; ++l) {
          const GpuLinearLight& light = lights[std::size_t(l)];
          if (light.cells.y < 1) continue;
          const TileCone gc = tileCone(light, gb.lo, gb.hi, true);
          cones.clear();
          for (int ty = ty0; ty < ty1; ++ty)
            for (int tx = tx0; tx < tx1; ++tx) {
              const Box& b = boundsOf(tx, ty);
              cones.push_back(G > 1 && !b.empty() ? tileCone(light, b.lo, b.hi, false, capsOrEnds)
                                                  : gc);
            }
          facing.begin(l, light);
          const bool lanes = cones.size() <= std::size_t(laneTiles);
          if (lanes) coneLanes.assign(cones);
          for (int kind = 0; kind < 2; ++kind) {
            gatherKind(buffers, occluders, light, gc, kind, slotOf, list, ruledOut);
            // The group's separating planes first: each of its tiles then filters less. Sorted
            // by distance to the axis after (a third fewer to sort: the library's lists 1 ms
            // faster).
            filterList(occluders, gc, list, groupLists[kind], facing);
            std::sort(groupLists[kind].begin(), groupLists[kind].end(), nearerToTheAxis);
            within[kind].clear();
            if (lanes)
              for (const GpuCellEntry& e : groupLists[kind])
                within[kind].push_back(tilesWithinCone(coneLanes, e));
          }
          const TileCone* cone = cones.data();
          for (int ty = ty0; ty < ty1; ++ty)
            for (int tx = tx0; tx < tx1; ++tx, ++cone) {
              if (boundsOf(tx, ty).empty()) continue;
              const TilePixels pixels{&image, tx * out.tileSize, ty * out.tileSize,
                                      std::min(image.width, (tx + 1) * out.tileSize),
                                      std::min(image.height, (ty + 1) * out.tileSize)};
              facing.begin(l, light);
              // The roof's planes are left to each pixel's cone, which bounds the same sides
              // tighter (keepWhatSomePixelNeeds, below): testing them too made the library's
              // lists 2 ms slower (71.2 -> 73.4) for 0.5% fewer entries.
              for (int kind = 0; kind < 2; ++kind)
                filterList(occluders, *cone, groupLists[kind], tileLists[kind], facing,
                           image.normals ? &pixels : nullptr, /*roof=*/false,
                           lanes ? within[kind].data() : nullptr, int(cone - cones.data()));
              if (!faceOf.empty()) prisms.stand(occluders, *cone, l, light, tileLists);
              if ((!tileLists[0].empty() || !tileLists[1].empty()) &&
                  glm::length(cone->hi - cone->lo) >= kPixelTestSpread * double(cone->reach)) {
                pixelApexes(pixels, *cone, apexes);
                for (int kind = 0; kind < 2; ++kind)
                  keepWhatSomePixelNeeds(occluders, apexes, tileLists[kind]);
              }
              markPieces(occluders, *cone, tileLists[0]);
              // One list of both kinds, by distance to the axis: the fragment walks it in one
              // loop (on a SIMD rasteriser each loop's body runs at least once).
              // first is local to the row until the rows are joined.
              out.cells[out.cellOf(tx, ty, l)] = {
                  unsigned(r.entries.size()), unsigned(tileLists[0].size() + tileLists[1].size())};
              std::merge(tileLists[0].begin(), tileLists[0].end(), tileLists[1].begin(),
                         tileLists[1].end(), std::back_inserter(r.entries), nearerToTheAxis);
            }
        }
      }
    }
  };
  const unsigned workers =
      std::max(1u, std::min(unsigned(groupsY), std::thread::hardware_concurrency()));
  std::vector<std::thread> threads;
  for (unsigned w = 1; w < workers; ++w) threads.emplace_back(work);
  work();
  for (std::thread& t : threads) t.join();

  std::size_t total = 0;
  for (const Rows& r : rows) total += r.entries.size();
  out.entries.reserve(total);
  for (int gy = 0; gy < groupsY; ++gy) {
    const auto base = unsigned(out.entries.size());
    for (int ty = gy * G; ty < std::min(out.tilesY, gy * G + G); ++ty)
      for (int tx = 0; tx < out.tilesX; ++tx)
        for (int l = 0; l < out.lights; ++l) out.cells[out.cellOf(tx, ty, l)].first += base;
    const Rows& r = rows[std::size_t(gy)];
    out.entries.insert(out.entries.end(), r.entries.begin(), r.entries.end());
  }
}

}  // namespace linea
