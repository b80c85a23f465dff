#include "scene/plane_strips.h"

#include <algorithm>
#include <cmath>

#include "core/light_buffer.h"

namespace linea {

namespace {

// A point of the plane: its position, and its coordinates u along the strips and v across them.
struct Point {
  glm::dvec3 p{0.0};
  double u = 0.0, v = 0.0;
};

// A face's edge, its lower end (in v) first. winding: +1 where the face lies on the edge's
// larger-u side (crossing the edge towards larger u enters the face), -1 where on its other.
struct Edge {
  Point lo, hi;
  int winding = 0;
};

// The edge's point at height v (lo.v <= v <= hi.v): an end itself where v is an end's height,
// so that a face's corner comes out as it went in.
Point pointAt(const Edge& e, double v) {
  if (v == e.lo.v) return e.lo;
  if (v == e.hi.v) return e.hi;
  const double s = (v - e.lo.v) / (e.hi.v - e.lo.v);
  return {e.lo.p + s * (e.hi.p - e.lo.p), e.lo.u + s * (e.hi.u - e.lo.u), v};
}

bool samePoint(const Point& a, const Point& b, double tol) {
  return std::abs(a.u - b.u) <= tol && std::abs(a.v - b.v) <= tol;
}

// Whether x lies within tol of the line through a and c (a != c).
bool onLine(const Point& a, const Point& x, const Point& c, double tol) {
  const double du = c.u - a.u, dv = c.v - a.v;
  const double cross = (x.u - a.u) * dv - (x.v - a.v) * du;
  return std::abs(cross) <= tol * std::hypot(du, dv);
}

// A trapezoid growing upwards: its bottom corners, its top corners, and the corners it passed
// on each side (which must stay in line with its bottom and top ones).
struct Strip {
  Point bl, br, tl, tr;
  std::vector<Point> left, right;
  bool taken = false;  // continued by a strip of the next band
};

// The most corners a strip passes on each side before it ends (each band checks them all again).
constexpr std::size_t kMaxPassedCorners = 16;

bool continues(const Strip& s, const Point& bl, const Point& br, const Point& tl, const Point& tr,
               double tol) {
  // A strip whose top has closed to a point would continue as a bow tie.
  if (!(s.tr.u - s.tl.u > tol)) return false;
  if (s.left.size() >= kMaxPassedCorners) return false;
  if (!samePoint(s.tl, bl, tol) || !samePoint(s.tr, br, tol)) return false;
  if (!onLine(s.bl, s.tl, tl, tol) || !onLine(s.br, s.tr, tr, tol)) return false;
  for (const Point& x : s.left)
    if (!onLine(s.bl, x, tl, tol)) return false;
  for (const Point& x : s.right)
    if (!onLine(s.br, x, tr, tol)) return false;
  return true;
}

void emit(const Strip& s, double tol, std::vector<PlanarPiece>& out) {
  const bool bottomPoint = !(s.br.u - s.bl.u > tol);
  const bool topPoint = !(s.tr.u - s.tl.u > tol);
  if (bottomPoint && topPoint) return;  // no area
  PlanarPiece piece;
  if (bottomPoint) {
    piece.corners = {glm::vec3(s.bl.p), glm::vec3(s.tr.p), glm::vec3(s.tl.p), glm::vec3(0.0f)};
    piece.count = 3;
  } else if (topPoint) {
    piece.corners = {glm::vec3(s.bl.p), glm::vec3(s.br.p), glm::vec3(s.tr.p), glm::vec3(0.0f)};
    piece.count = 3;
  } else if (s.br.u - s.bl.u >= s.tr.u - s.tl.u) {
    // From the longer of the parallel sides: the quad's fourth corner is then fitted with
    // weights of at most 1 (quadOccluder), not the ratio of the sides, which would multiply the
    // rounding of the first side's corners.
    piece.corners = {glm::vec3(s.bl.p), glm::vec3(s.br.p), glm::vec3(s.tr.p), glm::vec3(s.tl.p)};
    piece.count = 4;
  } else {
    piece.corners = {glm::vec3(s.tr.p), glm::vec3(s.tl.p), glm::vec3(s.bl.p), glm::vec3(s.br.p)};
    piece.count = 4;
  }
  out.push_back(piece);
}

// The height at which the lines of edges a and b meet (NaN where they are parallel).
double crossingHeight(const Edge& a, const Edge& b) {
  const double sa = (a.hi.u - a.lo.u) / (a.hi.v - a.lo.v);
  const double sb = (b.hi.u - b.lo.u) / (b.hi.v - b.lo.v);
  if (sa == sb) return NAN;
  return (b.lo.u - a.lo.u + sa * a.lo.v - sb * b.lo.v) / (sa - sb);
}

// What a sweep came to: the strips; heights to add where edges cross within a band (the strips
// made are then not the region's); or none to be had (edges out of order that no height splits,
// or more work than its budget).
enum class Swept { strips, split, declined };

// One sweep of the edges (sorted by their lower ends) over the bands between the heights,
// appending the strips to out; `work` counts the crossings sorted and the strips matched, up to
// `budget` (a region of thousands of thin staggered faces or of crossing slivers would take
// minutes).
Swept sweep(const std::vector<Edge>& edges, const std::vector<double>& heights, double tol,
            std::size_t budget, std::vector<PlanarPiece>& out, std::vector<double>& splits) {
  std::size_t work = 0;
  std::vector<Strip> open, next;
  std::vector<const Edge*> active;
  struct Crossing {
    double u;
    const Edge* edge;
  };
  std::vector<Crossing> crossings;
  std::size_t nextEdge = 0;
  for (std::size_t h = 0; h + 1 < heights.size(); ++h) {
    const double v0 = heights[h], v1 = heights[h + 1];
    active.erase(
        std::remove_if(active.begin(), active.end(), [&](const Edge* e) { return e->hi.v <= v0; }),
        active.end());
    while (nextEdge < edges.size() && edges[nextEdge].lo.v <= v0)
      active.push_back(&edges[nextEdge++]);
    // The band's crossings in u at mid height, those entering a face before those leaving one
    // where they coincide (the two sides of an edge two faces share), so that the winding
    // number stays positive across it.
    const double vm = 0.5 * (v0 + v1);
    crossings.clear();
    for (const Edge* e : active) crossings.push_back({pointAt(*e, vm).u, e});
    std::sort(crossings.begin(), crossings.end(), [](const Crossing& a, const Crossing& b) {
      return a.u < b.u || (a.u == b.u && a.edge->winding > b.edge->winding);
    });
    // Edges that cross within the band (faces that overlap) would change its intervals
    // between its heights: the height where they cross is one more for the next sweep.
    for (std::size_t i = 0; i + 1 < crossings.size(); ++i) {
      const Edge& a = *crossings[i].edge;
      const Edge& b = *crossings[i + 1].edge;
      if (pointAt(a, v0).u > pointAt(b, v0).u + tol || pointAt(a, v1).u > pointAt(b, v1).u + tol) {
        const double v = crossingHeight(a, b);
        if (!(v > v0 && v < v1)) return Swept::declined;
        splits.push_back(v);
      }
    }
    // The band's intervals inside the union (winding number above 0), as their edges; an
    // interval that starts within tol of where the one before ended (a crack that rounding
    // opens where edges meet end to end) continues it.
    next.clear();
    int winding = 0;
    const Edge* left = nullptr;
    const Edge* lastRight = nullptr;
    std::vector<std::pair<const Edge*, const Edge*>> intervals;
    for (const Crossing& c : crossings) {
      const int before = winding;
      winding += c.edge->winding;
      if (before <= 0 && winding > 0) {
        left = c.edge;
        if (lastRight && samePoint(pointAt(*lastRight, v0), pointAt(*left, v0), tol) &&
            samePoint(pointAt(*lastRight, v1), pointAt(*left, v1), tol)) {
          left = intervals.back().first;
          intervals.pop_back();
        }
      } else if (before > 0 && winding <= 0 && left) {
        intervals.push_back({left, c.edge});
        lastRight = c.edge;
        left = nullptr;
      }
    }
    work += crossings.size() + intervals.size() * open.size();
    if (work > budget) return Swept::declined;
    for (const auto& [l, r] : intervals) {
      const Point bl = pointAt(*l, v0), br = pointAt(*r, v0);
      const Point tl = pointAt(*l, v1), tr = pointAt(*r, v1);
      if (!(br.u - bl.u > tol) && !(tr.u - tl.u > tol)) continue;
      bool extended = false;
      for (Strip& s : open) {
        if (s.taken || !continues(s, bl, br, tl, tr, tol)) continue;
        s.taken = true;
        Strip grown = std::move(s);
        grown.taken = false;
        grown.left.push_back(grown.tl);
        grown.right.push_back(grown.tr);
        grown.tl = tl;
        grown.tr = tr;
        next.push_back(std::move(grown));
        extended = true;
        break;
      }
      if (!extended) next.push_back({bl, br, tl, tr, {}, {}, false});
    }
    for (const Strip& s : open)
      if (!s.taken) emit(s, tol, out);
    std::swap(open, next);
  }
  for (const Strip& s : open) emit(s, tol, out);
  return splits.empty() ? Swept::strips : Swept::split;
}

}  // namespace

std::vector<PlanarPiece> stripsAlong(const shared::GpuOccluder* faces, std::size_t count,
                                     const glm::dvec3& n, const glm::dvec3& along) {
  const glm::dvec3 inPlane = along - n * glm::dot(n, along);
  const double length = glm::length(inPlane);
  if (count == 0 || !(length > 0.0) || !std::isfinite(length)) return {};
  const glm::dvec3 U = inPlane / length;
  const glm::dvec3 V = glm::cross(n, U);  // U x V = n: anticlockwise seen from n's side

  std::vector<Edge> edges;
  std::vector<double> heights;
  double scale = 0.0;
  glm::dvec3 origin(0.0);
  bool haveOrigin = false;
  for (std::size_t f = 0; f < count; ++f) {
    glm::dvec3 c[4];
    const int k = polygonCorners(faces[f], c);
    if (k < 3) continue;
    if (!haveOrigin) origin = c[0], haveOrigin = true;
    Point q[4];
    double area = 0.0;
    for (int i = 0; i < k; ++i) {
      const glm::dvec3 r = c[i] - origin;
      q[i] = {c[i], glm::dot(r, U), glm::dot(r, V)};
      if (!std::isfinite(q[i].u) || !std::isfinite(q[i].v)) return {};
      scale = std::max({scale, std::abs(c[i].x), std::abs(c[i].y), std::abs(c[i].z)});
    }
    for (int i = 0; i < k; ++i) area += q[i].u * q[(i + 1) % k].v - q[(i + 1) % k].u * q[i].v;
    if (area == 0.0) continue;
    const int orientation = area > 0.0 ? 1 : -1;
    for (int i = 0; i < k; ++i) {
      const Point& a = q[i];
      const Point& b = q[(i + 1) % k];
      if (a.v == b.v) continue;  // along the strips: it bounds no height band
      // Anticlockwise, the face lies left of each edge: of one running down (b below a), on
      // its larger-u side.
      const int down = b.v < a.v ? 1 : -1;
      edges.push_back(a.v < b.v ? Edge{a, b, down * orientation} : Edge{b, a, down * orientation});
      heights.push_back(a.v);
    }
  }
  if (edges.empty()) return {};
  const double tol = 1e-7 * std::max(scale, 1e-30);
  std::sort(heights.begin(), heights.end());
  heights.erase(std::unique(heights.begin(), heights.end()), heights.end());
  std::sort(edges.begin(), edges.end(),
            [](const Edge& a, const Edge& b) { return a.lo.v < b.lo.v; });

  // Swept again with the heights where edges cross added, at most kRounds times and to at most
  // a few heights per edge: faces that overlap (a modeller's slivers, vertices a few float steps
  // apart) keep their strips. The work of a sweep is bounded by a multiple of the edges.
  constexpr int kRounds = 4;
  const std::size_t budget = 256 * edges.size() + 4096;
  std::vector<PlanarPiece> out;
  std::vector<double> splits;
  for (int round = 0; round < kRounds; ++round) {
    out.clear();
    splits.clear();
    const Swept swept = sweep(edges, heights, tol, budget, out, splits);
    if (swept == Swept::strips) break;
    if (swept == Swept::declined || round + 1 == kRounds ||
        heights.size() + splits.size() > 4 * edges.size())
      return {};
    heights.insert(heights.end(), splits.begin(), splits.end());
    std::sort(heights.begin(), heights.end());
    heights.erase(std::unique(heights.begin(), heights.end()), heights.end());
  }
  for (const PlanarPiece& p : out)
    for (int i = 0; i < p.count; ++i)
      if (!std::isfinite(p.corners[i].x) || !std::isfinite(p.corners[i].y) ||
          !std::isfinite(p.corners[i].z))
        return {};
  return out;
}

glm::dvec3 stripDirection(const glm::dvec3& n, const std::vector<glm::dvec3>& axes) {
  glm::dvec3 best(0.0);
  double tilt = kStripAxisTilt;
  for (const glm::dvec3& u : axes) {
    const double c = std::abs(glm::dot(n, u));
    if (c <= tilt) {
      tilt = c;
      best = u - n * glm::dot(n, u);
    }
  }
  return best;
}

}  // namespace linea
