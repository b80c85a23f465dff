#include "core/light_buffer.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <numbers>
#include <thread>

#include <glm/gtc/packing.hpp>

namespace linea {

namespace {

using glm::dvec2;
using glm::dvec3;

constexpr double kPi = std::numbers::pi;

// The next half float below and above h (bits), saturating at -inf and +inf.
std::uint16_t halfBelow(std::uint16_t h) {
  if (h == 0x0000u) return 0x8001u;  // +0: the negative least subnormal
  if (h & 0x8000u) return h == 0xFC00u ? h : std::uint16_t(h + 1u);
  return std::uint16_t(h - 1u);
}
std::uint16_t halfAbove(std::uint16_t h) {
  if (h == 0x8000u) return 0x0001u;  // -0
  if (h & 0x8000u) return std::uint16_t(h - 1u);
  return h == 0x7C00u ? h : std::uint16_t(h + 1u);
}

// An occluder's coordinates in the light's frame: t along the axis (0 at A, 1 at B), and the
// 2D position (x along e1, y along e2) in the plane perpendicular to it.
struct AxisPoint {
  double t;
  dvec2 p;
};

struct Frame {
  dvec3 a, ab, e1, e2;
  double length2;
  AxisPoint of(const glm::vec3& v) const { return of(dvec3(v)); }
  AxisPoint of(const dvec3& v) const {
    const dvec3 r = v - a;
    return {glm::dot(r, ab) / length2, {glm::dot(r, e1), glm::dot(r, e2)}};
  }
};

// The frame of the light a->b (lightAxisFrame).
Frame frameOf(const glm::vec3& a, const glm::vec3& b) {
  glm::vec3 e1, e2;
  lightAxisFrame(a, b, e1, e2);
  Frame f{dvec3(a), dvec3(b) - dvec3(a), dvec3(e1), dvec3(e2), 0.0};
  f.length2 = glm::dot(f.ab, f.ab);
  return f;
}

// A convex polygon of at most N corners (a quad clipped by two planes has at most 6).
template <int N>
struct PolygonOf {
  AxisPoint v[N];
  int n = 0;
};
using Polygon = PolygonOf<8>;
// A box's part in a slab, projected along the axis: its corners and its edges' crossings of the
// slab's two planes, at most 8 + 2 x 12 points, and their convex hull.
using Hull = PolygonOf<32>;

// The part of a convex polygon with lo <= t <= hi (Sutherland-Hodgman, two planes); no heap:
// this runs for every occluder, region and light at every rebuild.
Polygon clipToSlab(const Polygon& poly, double lo, double hi) {
  auto clip = [](const Polygon& in, double bound, double sign) {
    Polygon out;
    for (int i = 0; i < in.n; ++i) {
      const AxisPoint& p = in.v[i];
      const AxisPoint& q = in.v[(i + 1) % in.n];
      const double fp = sign * (p.t - bound), fq = sign * (q.t - bound);
      if (fp >= 0.0) out.v[out.n++] = p;
      if ((fp >= 0.0) != (fq >= 0.0)) {
        const double s = fp / (fp - fq);
        out.v[out.n++] = {p.t + s * (q.t - p.t), p.p + s * (q.p - p.p)};
      }
    }
    return out;
  };
  Polygon out = poly;
  if (std::isfinite(lo)) out = clip(out, lo, 1.0);
  if (out.n > 0 && std::isfinite(hi)) out = clip(out, hi, -1.0);
  return out;
}

// A triangle's or quad's corners in the frame, and their least and largest t.
Polygon polygonInFrame(const Frame& f, const GpuOccluder& o, double& tMin, double& tMax) {
  dvec3 corners[4];
  Polygon poly;
  poly.n = polygonCorners(o, corners);
  tMin = INFINITY;
  tMax = -INFINITY;
  for (int q = 0; q < poly.n; ++q) {
    poly.v[q] = f.of(corners[q]);
    tMin = std::min(tMin, poly.v[q].t);
    tMax = std::max(tMax, poly.v[q].t);
  }
  return poly;
}

double pointSegmentDistance(const dvec2& a, const dvec2& b) {
  const dvec2 ab = b - a;
  const double len2 = glm::dot(ab, ab);
  const double s = len2 > 0.0 ? std::clamp(-glm::dot(a, ab) / len2, 0.0, 1.0) : 0.0;
  return glm::length(a + s * ab);
}

// Where a shape lies around the axis: all angles (it meets or surrounds the axis), or the arc
// [lo, hi] in radians, and the smallest distance of its points to the axis.
struct AngularExtent {
  bool all = false;
  double lo = 0.0, hi = 0.0;
  double distance = 0.0;
  double farthest = 0.0;  // the largest distance of its points to the axis
};

template <int N>
AngularExtent extentOfPolygon(const PolygonOf<N>& poly) {
  AngularExtent e;
  const int n = poly.n;
  double scale = 0.0, distance = 1e300;
  bool pos = false, neg = false;
  for (int i = 0; i < n; ++i) {
    const dvec2& a = poly.v[i].p;
    const dvec2& b = poly.v[(i + 1) % n].p;
    scale = std::max(scale, glm::length(a));  // at a corner: distance to the axis is convex
    distance = std::min(distance, pointSegmentDistance(a, b));
    const double cross = a.x * b.y - a.y * b.x;
    pos |= cross > 0.0;
    neg |= cross < 0.0;
  }
  // The origin is inside when every edge turns the same way around it; a shape that passes
  // within rounding of the axis counts as meeting it.
  const bool inside = n >= 3 && !(pos && neg);
  e.farthest = scale;
  if (inside || distance <= 1e-7 * scale) {
    e.all = true;
    return e;
  }
  e.distance = distance;
  const dvec2 ref = poly.v[0].p;
  const double phi0 = std::atan2(ref.y, ref.x);
  double lo = 0.0, hi = 0.0;
  for (int i = 1; i < n; ++i) {
    const dvec2& p = poly.v[i].p;
    const double delta = std::atan2(ref.x * p.y - ref.y * p.x, glm::dot(ref, p));
    lo = std::min(lo, delta);
    hi = std::max(hi, delta);
  }
  e.lo = phi0 + lo;
  e.hi = phi0 + hi;
  return e;
}

// The convex hull of n points in the plane perpendicular to the axis (Andrew's monotone chain),
// counter-clockwise; collinear points dropped.
Hull convexHull(AxisPoint* pts, int n) {
  std::sort(pts, pts + n, [](const AxisPoint& a, const AxisPoint& b) {
    return a.p.x != b.p.x ? a.p.x < b.p.x : a.p.y < b.p.y;
  });
  auto turn = [](const AxisPoint& o, const AxisPoint& a, const AxisPoint& b) {
    return (a.p.x - o.p.x) * (b.p.y - o.p.y) - (a.p.y - o.p.y) * (b.p.x - o.p.x);
  };
  Hull h;
  if (n <= 2) {
    for (int i = 0; i < n; ++i) h.v[h.n++] = pts[i];
    return h;
  }
  AxisPoint chain[2 * 32];
  int k = 0;
  for (int i = 0; i < n; ++i) {  // lower hull
    while (k >= 2 && turn(chain[k - 2], chain[k - 1], pts[i]) <= 0.0) --k;
    chain[k++] = pts[i];
  }
  for (int i = n - 2, lower = k + 1; i >= 0; --i) {  // upper hull
    while (k >= lower && turn(chain[k - 2], chain[k - 1], pts[i]) <= 0.0) --k;
    chain[k++] = pts[i];
  }
  for (int i = 0; i + 1 < k && h.n < 32; ++i) h.v[h.n++] = chain[i];
  return h;
}

// Whether the segment a-b meets the box [lo, hi] (slab test).
bool segmentMeetsBox(const dvec3& a, const dvec3& b, const glm::vec3& lo, const glm::vec3& hi) {
  double s0 = 0.0, s1 = 1.0;
  const dvec3 d = b - a;
  for (int k = 0; k < 3; ++k) {
    if (d[k] == 0.0) {
      if (a[k] < lo[k] || a[k] > hi[k]) return false;
      continue;
    }
    double u = (double(lo[k]) - a[k]) / d[k], v = (double(hi[k]) - a[k]) / d[k];
    if (u > v) std::swap(u, v);
    s0 = std::max(s0, u);
    s1 = std::min(s1, v);
    if (s0 > s1) return false;
  }
  return true;
}

}  // namespace

bool cellsKeepOnlyLitFaces(const SolidBounds& solid, const dvec3& a, const dvec3& b) {
  if (!solid.caps.empty()) return false;
  const glm::vec3 pad = 1e-4f * (solid.hi - solid.lo) + 1e-6f;
  return !segmentMeetsBox(a, b, solid.lo - pad, solid.hi + pad);
}

namespace {

// Slab k's extent in t (types.glsl), padded so that a fragment near an edge finds what is just
// across it; relatively too, since a point light's virtual segment has large t values.
double padOf(double t) {
  return kRegionPad + 1e-5 * std::abs(t);
}
// shared::slabEdge for one light's end slab width, tabulated (the builder asks for it for every
// occluder), with each slab's padded extent.
struct SlabEdges {
  double e[shared::LINEA_SLABS + 1];
  explicit SlabEdges(float endSlab) {
    for (int k = 0; k <= shared::LINEA_SLABS; ++k) e[k] = shared::slabEdge(k, endSlab);
  }
  double lo(int k) const {
    if (k <= 0) return -INFINITY;
    return e[k] - padOf(e[k]);
  }
  double hi(int k) const {
    if (k + 1 >= shared::LINEA_SLABS) return INFINITY;
    return e[k + 1] + padOf(e[k + 1]);
  }
  // The slabs whose padded extents [tLo, tHi] can touch.
  void range(double tLo, double tHi, int& k0, int& k1) const {
    // The first slab whose padded top reaches tLo, the last whose padded bottom is under tHi.
    k0 = 0;
    while (k0 + 1 < shared::LINEA_SLABS && hi(k0) < tLo) ++k0;
    k1 = k0;
    while (k1 + 1 < shared::LINEA_SLABS && lo(k1 + 1) <= tHi) ++k1;
  }
};

struct Listing {
  std::uint32_t cell;
  float distance;
  std::uint32_t farAndArc;
  std::uint32_t occluder;
  std::uint32_t axialExtent;
};

// The bin of sector k (unwrapped: its angles may lie a turn away) that holds angle phi, clamped
// to the sector's bins; the place within the sector mapped as lightSectorOf maps it (its float
// pi), so that only its rounding is left to the fragment's pad (sectorArcOf).
int sectorBin(double phi, long k, int sectors) {
  const double pi = double(shared::LINEA_PI);
  const double place = (phi + pi) * (sectors / (2.0 * pi)) - double(k);
  return int(std::clamp(std::floor(place * shared::LINEA_SECTOR_BINS), 0.0,
                        double(shared::LINEA_SECTOR_BINS - 1)));
}

// Lists an occluder whose part in `slab` has angular extent e and axial extent [tLo, tHi], in
// the cells from `cellBase` on (0: triangles and spheres; 20 S: those walked first, boxes and the
// polygons long along the axis: types.glsl).
void listInSectors(std::vector<Listing>& out, const AngularExtent& e, int sectors, int slab,
                   std::uint32_t occluder, double tLo, double tHi, int cellBase = 0) {
  // The bounds are stored in float: the lower rounded down, the upper up, the axial extent
  // outwards.
  const float distance = std::max(0.0f, float(e.distance * (1.0 - 1e-6)));
  const std::uint32_t far = packAxisDistanceMax(e.farthest * (1.0 + 1e-6));
  // Relative too: a point light's virtual segment is short, so its t values are large, and the
  // fragment's t is rounded in float.
  const std::uint32_t extent = packAxialExtent(tLo - padOf(tLo), tHi + padOf(tHi));
  auto push = [&](int sector, std::uint32_t arc) {
    out.push_back({std::uint32_t(cellBase + shared::LINEA_SLABS * sector + slab), distance,
                   far | arc, occluder, extent});
  };
  const double lo = e.lo - kSectorAnglePad, hi = e.hi + kSectorAnglePad;
  const double perSector = sectors / (2.0 * kPi);
  const long first = long(std::floor((lo + kPi) * perSector));
  const long last = long(std::floor((hi + kPi) * perSector));
  // All sectors, with all of their bins, where the arc (padded) goes round the axis: a sector
  // it would reach twice gets one entry.
  if (e.all || hi - lo >= 2.0 * kPi || last - first >= sectors) {
    for (int k = 0; k < sectors; ++k) push(k, kWholeSectorArc);
    return;
  }
  // Each sector's bins from the unpadded arc: the fragment's angle is padded (sectorArcOf).
  for (long k = first; k <= last; ++k)
    push(int(((k % sectors) + sectors) % sectors),
         packSectorArc(sectorBin(e.lo, k, sectors), sectorBin(e.hi, k, sectors)));
}

// Counting sort by cell, then each cell's (short) run by distance: linear in the listings
// where one sort of them all is not. The cells' `first` count from the start of `entries`.
void sortIntoCells(const std::vector<Listing>& listings, int cellCount, std::vector<GpuCell>& cells,
                   std::vector<GpuCellEntry>& entries) {
  std::vector<std::uint32_t> start(std::size_t(cellCount) + 1, 0u);
  for (const Listing& l : listings) ++start[l.cell + 1];
  for (int c = 0; c < cellCount; ++c) start[std::size_t(c) + 1] += start[std::size_t(c)];
  cells.resize(std::size_t(cellCount));
  for (int c = 0; c < cellCount; ++c)
    cells[std::size_t(c)] = {start[std::size_t(c)],
                             start[std::size_t(c) + 1] - start[std::size_t(c)]};
  entries.resize(listings.size());
  std::vector<std::uint32_t> next(start.begin(), start.end() - 1);
  for (const Listing& l : listings)
    entries[next[l.cell]++] = {l.occluder, l.distance, l.axialExtent, l.farAndArc};
  for (const GpuCell& c : cells)
    std::sort(entries.begin() + c.first, entries.begin() + c.first + c.count,
              [](const GpuCellEntry& x, const GpuCellEntry& y) {
                if (x.axisDistance != y.axisDistance) return x.axisDistance < y.axisDistance;
                return x.occluder < y.occluder;
              });
}

// One light's cells and entries, alone (first counts from its own entries), and the listings
// they were sorted from (scratch whose capacity a rebuild reuses).
struct LightCells {
  std::vector<GpuCell> cells;  // 2 x S x 20 slab cells, then S mask cells (types.glsl)
  std::size_t slabCells = 0;
  std::vector<GpuCellEntry> entries;
  std::vector<Listing> listings;
};

// Appends a light's cells and entries to the buffers; returns the index of its first cell.
int appendLightCells(LightBuffers& buffers, const LightCells& light) {
  const int firstCell = int(buffers.cells.size());
  const auto base = std::uint32_t(buffers.entries.size());
  for (std::size_t i = 0; i < light.cells.size(); ++i) {
    GpuCell c = light.cells[i];
    if (i < light.slabCells) c.first += base;  // a mask cell's `first` is its mask
    buffers.cells.push_back(c);
  }
  buffers.entries.insert(buffers.entries.end(), light.entries.begin(), light.entries.end());
  return firstCell;
}

void buildLightCells(const LightBuffers& buffers, const LightSegment& light, int sectors,
                     LightCells& out);

}  // namespace

std::uint32_t packAxialExtent(double lo, double hi) {
  // No extent (a NaN, or lo > hi) is kept as all of the axis: an entry is never ruled out by
  // what is not known.
  if (!(lo <= hi)) return 0xFC00u | 0x7C00u << 16u;
  // The nearest half floats, then stepped outwards until they bound [lo, hi] (unpacking is
  // exact, on the GPU as here).
  std::uint16_t a = glm::packHalf1x16(float(lo));
  while (double(glm::unpackHalf1x16(a)) > lo) a = halfBelow(a);
  std::uint16_t b = glm::packHalf1x16(float(hi));
  while (double(glm::unpackHalf1x16(b)) < hi) b = halfAbove(b);
  return std::uint32_t(a) | std::uint32_t(b) << 16u;
}

std::uint32_t packAxisDistanceMax(double d) {
  if (!(d >= 0.0)) return 0x7F80u;  // unknown: +inf, which rules nothing out
  if (d == 0.0) return 0u;          // -0 too
  float f = float(d);
  if (double(f) < d) f = std::nextafter(f, INFINITY);
  std::uint32_t bits;
  std::memcpy(&bits, &f, sizeof bits);
  // Rounded up (towards +inf for a positive float: the next top half), unless exact.
  const std::uint32_t top = bits >> 16u;
  return std::min(0x7F80u, top + ((bits & 0xFFFFu) != 0u ? 1u : 0u));
}

std::uint32_t widerAxialExtent(std::uint32_t x, std::uint32_t y) {
  const glm::vec2 a = unpackAxialExtent(x), b = unpackAxialExtent(y);
  return ((a.x <= b.x ? x : y) & 0xFFFFu) | ((a.y >= b.y ? x : y) & 0xFFFF0000u);
}

namespace {
float kindAndSolid(int kind, int solid) {
  const int named = solid >= 0 && solid < kMaxSolids ? solid + 1 : 0;
  return float(kind + shared::LINEA_OCCLUDER_SOLID_STEP * named);
}
}  // namespace

GpuOccluder triangleOccluder(const glm::vec3& v0, const glm::vec3& v1, const glm::vec3& v2,
                             int solid) {
  return {glm::vec4(v0, kindAndSolid(shared::LINEA_OCCLUDER_TRIANGLE, solid)), glm::vec4(v1, 0.0f),
          glm::vec4(v2, 0.0f)};
}

GpuOccluder quadOccluder(const glm::vec3& v0, const glm::vec3& v1, const glm::vec3& v2,
                         const glm::vec3& v3, int solid) {
  // v3 - v2 = a e1 + b e2 (types.glsl): the normal equations of the least-squares fit (Cramer's
  // rule). A parallelogram's is a = -1, b = 0.
  const dvec3 e1 = dvec3(v1) - dvec3(v0), e2 = dvec3(v2) - dvec3(v0), d = dvec3(v3) - dvec3(v2);
  const double g11 = glm::dot(e1, e1), g12 = glm::dot(e1, e2), g22 = glm::dot(e2, e2);
  const double r1 = glm::dot(d, e1), r2 = glm::dot(d, e2);
  const double det = g11 * g22 - g12 * g12;
  const double a = det > 0.0 ? (r1 * g22 - r2 * g12) / det : 0.0;
  const double b = det > 0.0 ? (g11 * r2 - g12 * r1) / det : 0.0;
  return {glm::vec4(v0, kindAndSolid(shared::LINEA_OCCLUDER_QUAD, solid)), glm::vec4(v1, float(a)),
          glm::vec4(v2, float(b))};
}

int occluderSolid(const GpuOccluder& o) {
  const int kind = shared::occluderKind(o);
  if (kind != shared::LINEA_OCCLUDER_TRIANGLE && kind != shared::LINEA_OCCLUDER_QUAD) return -1;
  return int(o.p0.w) / shared::LINEA_OCCLUDER_SOLID_STEP - 1;
}

int polygonCorners(const GpuOccluder& o, dvec3 corners[4]) {
  const int kind = shared::occluderKind(o);
  if (kind != shared::LINEA_OCCLUDER_TRIANGLE && kind != shared::LINEA_OCCLUDER_QUAD) return 0;
  corners[0] = dvec3(glm::vec3(o.p0));
  corners[1] = dvec3(glm::vec3(o.p1));
  corners[2] = dvec3(glm::vec3(o.p2));
  if (kind == shared::LINEA_OCCLUDER_TRIANGLE) return 3;
  corners[3] =
      dvec3(shared::quadFourthCorner(o, glm::vec3(o.p0), glm::vec3(o.p1), glm::vec3(o.p2)));
  return 4;
}

GpuOccluder sphereOccluder(const glm::vec3& center, float radius) {
  return {glm::vec4(center, float(shared::LINEA_OCCLUDER_SPHERE)), glm::vec4(radius, 0, 0, 0),
          glm::vec4(0.0f)};
}

GpuOccluder boxOccluder(const glm::vec3& c, const glm::vec3& e0, const glm::vec3& e1,
                        const glm::vec3& e2) {
  // e2 = lambda (e0 x e1) (types.glsl): a scale rather than |e2|, so that no shader normalises.
  const float across = glm::length(glm::cross(e0, e1));
  const float lambda = across > 0.0f ? glm::length(e2) / across : 0.0f;
  return {glm::vec4(c, float(shared::LINEA_OCCLUDER_BOX)), glm::vec4(e0, lambda),
          glm::vec4(e1, 0.0f)};
}

void lightAxisFrame(const glm::vec3& a, const glm::vec3& b, glm::vec3& e1, glm::vec3& e2) {
  const glm::vec3 u = glm::normalize(b - a);
  e1 = shared::anyPerpendicular(u);
  e2 = glm::normalize(glm::cross(u, e1));
}

void occluderBounds(const GpuOccluder& o, glm::vec3& lo, glm::vec3& hi) {
  using glm::vec3;
  const int kind = shared::occluderKind(o);
  if (kind == shared::LINEA_OCCLUDER_BOX) {
    const vec3 h = glm::abs(vec3(o.p1)) + glm::abs(vec3(o.p2)) + glm::abs(shared::boxThirdEdge(o));
    lo = vec3(o.p0) - h;
    hi = vec3(o.p0) + h;
    return;
  }
  if (kind == shared::LINEA_OCCLUDER_SPHERE) {
    lo = vec3(o.p0) - vec3(o.p1.x);
    hi = vec3(o.p0) + vec3(o.p1.x);
    return;
  }
  lo = glm::min(glm::min(vec3(o.p0), vec3(o.p1)), vec3(o.p2));
  hi = glm::max(glm::max(vec3(o.p0), vec3(o.p1)), vec3(o.p2));
  if (kind == shared::LINEA_OCCLUDER_QUAD) {
    const vec3 fourth = shared::quadFourthCorner(o, vec3(o.p0), vec3(o.p1), vec3(o.p2));
    lo = glm::min(lo, fourth);
    hi = glm::max(hi, fourth);
  }
}

bool occluderBounds(const std::vector<GpuOccluder>& occluders, glm::vec3& lo, glm::vec3& hi) {
  glm::vec3 l(INFINITY), h(-INFINITY);
  for (const GpuOccluder& o : occluders) {
    glm::vec3 a, b;
    occluderBounds(o, a, b);
    if (!(std::isfinite(a.x) && std::isfinite(a.y) && std::isfinite(a.z) && std::isfinite(b.x) &&
          std::isfinite(b.y) && std::isfinite(b.z)))
      continue;
    l = glm::min(l, a);
    h = glm::max(h, b);
  }
  if (!(l.x <= h.x)) return false;
  lo = l;
  hi = h;
  return true;
}

float occluderScale(const std::vector<GpuOccluder>& occluders) {
  double scale = 0.0;
  for (const GpuOccluder& o : occluders) {
    glm::vec3 lo, hi;
    occluderBounds(o, lo, hi);
    const glm::dvec3 far = glm::max(glm::abs(dvec3(lo)), glm::abs(dvec3(hi)));
    const double m = std::max(far.x, std::max(far.y, far.z));
    // A NaN corner makes the scale infinite (nothing passed by), never NaN.
    scale = m >= scale ? m : (m == m ? scale : INFINITY);
  }
  // Widened for the float rounding of the bounds (a box's corners, a sphere's extent).
  return float(scale * (1.0 + 1e-6));
}

float endSlabWidth(const glm::vec3& lo, const glm::vec3& hi, const glm::vec3& a,
                   const glm::vec3& b) {
  const dvec3 A(a), ab = dvec3(b) - A;
  const double length2 = glm::dot(ab, ab);
  if (!(length2 > 0.0) || !std::isfinite(length2)) return kDefaultEndSlab;
  // How far beyond A or B the box reaches, in t: at a corner (t is linear).
  double reach = 0.0;
  for (int k = 0; k < 8; ++k) {
    const dvec3 p(k & 1 ? hi.x : lo.x, k & 2 ? hi.y : lo.y, k & 4 ? hi.z : lo.z);
    const double t = glm::dot(p - A, ab) / length2;
    reach = std::max(reach, std::max(t - 1.0, -t));
  }
  if (!(reach > 0.0) || !std::isfinite(reach)) return kDefaultEndSlab;
  const double exponent = std::clamp(std::round(std::log2(reach / 4.0)), -6.0, 1.0);
  return float(std::exp2(exponent));
}

float endSlabWidth(const std::vector<GpuOccluder>& occluders, const glm::vec3& a,
                   const glm::vec3& b) {
  glm::vec3 lo, hi;
  return occluderBounds(occluders, lo, hi) ? endSlabWidth(lo, hi, a, b) : kDefaultEndSlab;
}

GpuLinearLight gpuLinearLight(const glm::vec3& a, const glm::vec3& b, const glm::vec3& intensity,
                              int firstCell, int sectors, float scale, float endSlab) {
  glm::vec3 e1, e2;
  lightAxisFrame(a, b, e1, e2);
  const shared::LightAxis axis = shared::lightAxisOf(a, b);
  return {glm::vec4(a, 1.0f),
          glm::vec4(b, 1.0f),
          glm::vec4(axis.ab, axis.L2),
          glm::vec4(axis.u, axis.L),
          glm::vec4(axis.uErr, axis.clearance),
          glm::vec4(intensity, 0.0f),
          glm::vec4(e1, std::max(scale,
                                 std::max(shared::maxAbsComponent(a), shared::maxAbsComponent(b)))),
          glm::vec4(e2, usableEndSlab(endSlab)),
          glm::ivec4(firstCell, sectors, 0, 0)};
}

namespace {
int appendSegmentCells(LightBuffers& buffers, const LightSegment& light, int sectors) {
  LightCells cells;
  buildLightCells(buffers, light, sectors, cells);
  return appendLightCells(buffers, cells);
}
}  // namespace

int appendLinearLightCells(LightBuffers& buffers, const glm::vec3& a, const glm::vec3& b,
                           int sectors, float endSlab) {
  return appendSegmentCells(buffers, {a, b, false, endSlab}, sectors);
}

bool listsAnythingFirst(const LightBuffers& buffers, int firstCell, int sectors) {
  sectors = std::max(1, sectors);
  const std::size_t masks =
      std::size_t(firstCell) + 2u * shared::LINEA_SLABS * std::size_t(sectors);
  for (std::size_t k = 0; k < std::size_t(sectors); ++k)
    if (buffers.cells[masks + k].count != 0u) return true;
  return false;
}

std::vector<int> appendLinearLightCells(LightBuffers& buffers,
                                        const std::vector<LightSegment>& lights, int sectors) {
  // Each light's cells on its own thread (they read the occluders only), appended in order.
  thread_local std::vector<LightCells> scratch;  // kept across rebuilds
  scratch.resize(lights.size());
  std::vector<LightCells>& built = scratch;  // the workers must see this thread's copy
  const unsigned workers =
      std::max(1u, std::min(unsigned(lights.size()), std::thread::hardware_concurrency()));
  std::vector<std::thread> threads;
  std::atomic<std::size_t> next{0};
  auto work = [&] {
    for (std::size_t i; (i = next++) < lights.size();)
      buildLightCells(buffers, lights[i], sectors, built[i]);
  };
  for (unsigned w = 1; w < workers; ++w) threads.emplace_back(work);
  work();
  for (std::thread& t : threads) t.join();
  std::vector<int> first;
  for (const LightCells& l : built) first.push_back(appendLightCells(buffers, l));
  return first;
}

namespace {

// Lists a box in every cell its part in each slab touches: that part is the box clipped to the
// slab, whose projection along the axis is the hull of its corners within the slab and of its
// edges' crossings of the slab's planes.
void listBox(std::vector<Listing>& listings, const Frame& f, const SlabEdges& slabs,
             const GpuOccluder& o, int sectors, std::uint32_t index) {
  const dvec3 c(glm::vec3(o.p0)), e0(glm::vec3(o.p1)), e1(glm::vec3(o.p2)),
      e2(shared::boxThirdEdge(o));
  AxisPoint corner[8];
  double tMin = INFINITY, tMax = -INFINITY;
  for (int i = 0; i < 8; ++i) {
    corner[i] = f.of(c + (i & 1 ? e0 : -e0) + (i & 2 ? e1 : -e1) + (i & 4 ? e2 : -e2));
    tMin = std::min(tMin, corner[i].t);
    tMax = std::max(tMax, corner[i].t);
  }
  int k0, k1;
  slabs.range(tMin, tMax, k0, k1);
  for (int k = k0; k <= k1; ++k) {
    const double lo = slabs.lo(k), hi = slabs.hi(k);
    AxisPoint pts[32];
    int n = 0;
    for (const AxisPoint& p : corner)
      if (p.t >= lo && p.t <= hi) pts[n++] = p;
    if (k0 != k1)
      for (int i = 0; i < 8; ++i)
        for (int bit = 1; bit < 8; bit <<= 1) {
          if (i & bit) continue;  // each edge once, from its corner with the bit clear
          const AxisPoint& p = corner[i];
          const AxisPoint& q = corner[i | bit];
          for (const double plane : {lo, hi}) {
            if (!std::isfinite(plane) || !((p.t - plane) * (q.t - plane) < 0.0)) continue;
            const double s = (plane - p.t) / (q.t - p.t);
            pts[n++] = {plane, p.p + s * (q.p - p.p)};
          }
        }
    if (n == 0) continue;
    double tLo = pts[0].t, tHi = pts[0].t;
    for (int q = 1; q < n; ++q) {
      tLo = std::min(tLo, pts[q].t);
      tHi = std::max(tHi, pts[q].t);
    }
    listInSectors(listings, extentOfPolygon(convexHull(pts, n)), sectors, k, index, tLo, tHi,
                  shared::LINEA_SLABS * sectors);
  }
}

void buildLightCells(const LightBuffers& buffers, const LightSegment& light, int sectors,
                     LightCells& out) {
  const glm::vec3 a = light.a, b = light.b;
  sectors = std::max(1, sectors);
  const Frame f = frameOf(a, b);
  const double length = std::sqrt(f.length2);
  const SlabEdges slabs(usableEndSlab(light.endSlab));
  // Solids the light stays clear of (padded bounds): their faces that turn their back on the
  // whole light cannot shadow it (SolidBounds).
  const dvec3 A(a), B(b);
  std::vector<char> clear(buffers.solids.size());
  for (std::size_t k = 0; k < buffers.solids.size(); ++k)
    clear[k] = cellsKeepOnlyLitFaces(buffers.solids[k], A, B);
  // Scratch kept across rebuilds: a light that moves every frame allocates nothing (fresh pages
  // cost more than the work here).
  std::vector<Listing>& listings = out.listings;
  listings.clear();
  const int slabCells = shared::LINEA_SLABS * sectors;  // then the cells walked first
  // Prisms' chords are for the tiles' lists alone (appendPrismChords).
  const std::size_t listed =
      buffers.occluders.size() - std::min(buffers.chords, buffers.occluders.size());
  for (std::size_t i = 0; i < listed; ++i) {
    const GpuOccluder& o = buffers.occluders[i];
    const auto index = std::uint32_t(i);
    const int solid = occluderSolid(o);
    if (solid >= 0 && solid < int(clear.size()) && clear[std::size_t(solid)]) {
      const dvec3 p0(glm::vec3(o.p0));
      const dvec3 n = glm::cross(dvec3(glm::vec3(o.p1)) - p0, dvec3(glm::vec3(o.p2)) - p0);
      // Strictly behind, beyond rounding: a plane through the light keeps its face.
      const double tol = 1e-6 * glm::length(n) * (glm::length(B - A) + glm::length(A - p0));
      if (glm::dot(n, A - p0) < -tol && glm::dot(n, B - p0) < -tol) continue;
    }
    const int kind = shared::occluderKind(o);
    if (kind == shared::LINEA_OCCLUDER_SPHERE) {
      const AxisPoint c = f.of(glm::vec3(o.p0));
      const double r = o.p1.x;
      AngularExtent e;
      const double rho = glm::length(c.p);
      if (rho <= r) {
        e.all = true;
      } else {
        const double phi = std::atan2(c.p.y, c.p.x), half = std::asin(r / rho);
        e.lo = phi - half;
        e.hi = phi + half;
        e.distance = rho - r;
      }
      e.farthest = rho + r;
      int k0, k1;
      slabs.range(c.t - r / length, c.t + r / length, k0, k1);
      for (int k = k0; k <= k1; ++k) {
        const double lo = std::max(c.t - r / length, slabs.lo(k));
        const double hi = std::min(c.t + r / length, slabs.hi(k));
        if (lo <= hi) listInSectors(listings, e, sectors, k, index, lo, hi);
      }
      continue;
    }
    if (kind == shared::LINEA_OCCLUDER_BOX) {
      listBox(listings, f, slabs, o, sectors, index);
      continue;
    }
    // A triangle or a quad.
    double tMin, tMax;
    const Polygon tri = polygonInFrame(f, o, tMin, tMax);
    int k0, k1;
    slabs.range(tMin, tMax, k0, k1);
    const int cellBase = !light.point && tMax - tMin >= kLongAlongTheAxis ? slabCells : 0;
    for (int k = k0; k <= k1; ++k) {
      // A polygon within one slab needs no clipping.
      const Polygon part = k0 == k1 ? tri : clipToSlab(tri, slabs.lo(k), slabs.hi(k));
      if (part.n == 0) continue;
      double lo = part.v[0].t, hi = part.v[0].t;
      for (int q = 1; q < part.n; ++q) {
        lo = std::min(lo, part.v[q].t);
        hi = std::max(hi, part.v[q].t);
      }
      listInSectors(listings, extentOfPolygon(part), sectors, k, index, lo, hi, cellBase);
    }
  }
  sortIntoCells(listings, 2 * slabCells, out.cells, out.entries);
  // Each sector's masks of the slabs that list anything: triangles and spheres, then what is
  // walked first.
  out.slabCells = out.cells.size();
  for (int sector = 0; sector < sectors; ++sector) {
    std::uint32_t mask = 0u, firstMask = 0u;
    for (int k = 0; k < shared::LINEA_SLABS; ++k) {
      const std::size_t c = std::size_t(shared::LINEA_SLABS * sector + k);
      if (out.cells[c].count > 0) mask |= 1u << k;
      if (out.cells[c + std::size_t(slabCells)].count > 0) firstMask |= 1u << k;
    }
    out.cells.push_back({mask, firstMask});
  }
}

}  // namespace

void appendPrismChords(LightBuffers& buffers) {
  for (SolidBounds& solid : buffers.solids) {
    SolidPrism& p = solid.prism;
    const int n = int(p.faces.size());
    p.chordSteps = 0;
    if (n < 4 || p.edges.size() != 2 * p.faces.size()) continue;
    // An entry names its occluder in LINEA_ENTRY_INDEX's bits: past them, no more chords.
    std::size_t steps = 0;
    for (int step = 2; 2 * step <= n; step *= 2) ++steps;
    if (buffers.occluders.size() + steps * std::size_t(n) > std::size_t(shared::LINEA_ENTRY_INDEX))
      continue;
    p.firstChord = std::uint32_t(buffers.occluders.size());
    for (int step = 2; 2 * step <= n; step *= 2) {
      ++p.chordSteps;
      for (int k = 0; k < n; ++k) {
        const int j = (k + step) % n;
        // Up edge k, across end 1, down edge j: a parallelogram (its fourth corner fitted).
        buffers.occluders.push_back(
            quadOccluder(p.edges[std::size_t(2 * k)], p.edges[std::size_t(2 * k + 1)],
                         p.edges[std::size_t(2 * j + 1)], p.edges[std::size_t(2 * j)], -1));
        ++buffers.chords;
      }
    }
  }
}

GpuCellEntry wholeAxisEntry(const GpuOccluder& polygon, std::uint32_t index,
                            const GpuLinearLight& light) {
  double tLo, tHi;
  const AngularExtent e = extentOfPolygon(
      polygonInFrame(frameOf(glm::vec3(light.a), glm::vec3(light.b)), polygon, tLo, tHi));
  // As listInSectors stores them (and gatherKind joins them).
  const float distance = e.all ? 0.0f : std::max(0.0f, float(e.distance * (1.0 - 1e-6)));
  return {index, distance, packAxialExtent(tLo - padOf(tLo), tHi + padOf(tHi)),
          packAxisDistanceMax(e.farthest * (1.0 + 1e-6)) | kWholeSectorArc};
}

int defaultSectors(std::size_t occluders) {
  const double steps = std::round(double(occluders) / 4096.0);
  return 72 * int(std::clamp(steps, 1.0, 20.0));
}

LightSegment pointLightSegment(const glm::vec3& x, const glm::vec3& axis, float halfLength) {
  const glm::vec3 u = glm::normalize(axis);
  return {x - halfLength * u, x + halfLength * u, true};
}

GpuLinearLight appendPointLightCells(LightBuffers& buffers, const glm::vec3& x,
                                     const glm::vec3& axis, float halfLength, int sectors) {
  const LightSegment s = pointLightSegment(x, axis, halfLength);
  const int first = appendSegmentCells(buffers, s, sectors);
  return gpuLinearLight(s.a, s.b, glm::vec3(0.0f), first, sectors);
}

}  // namespace linea
