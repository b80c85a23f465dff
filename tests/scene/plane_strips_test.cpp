// Strips of a planar region: they cover what the faces cover and nothing else (against the faces
// themselves, point by point, on random overlapping faces of either winding in random planes),
// do not overlap, are convex trapezoids along the direction, and cut a fan-triangulated wall
// into the fewest pieces a line along it crosses.
#include "scene/plane_strips.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include <glm/gtc/matrix_transform.hpp>

#include "core/light_buffer.h"

namespace linea {
namespace {

using glm::dvec2;
using glm::dvec3;
using glm::vec3;

// A convex polygon's corners in the plane's 2D frame.
std::vector<dvec2> inFrame(const dvec3* c, int n, const dvec3& o, const dvec3& U, const dvec3& V) {
  std::vector<dvec2> out;
  for (int i = 0; i < n; ++i) out.push_back({glm::dot(c[i] - o, U), glm::dot(c[i] - o, V)});
  return out;
}

// The signed distance of x inside a convex polygon (either winding): the least over its edges
// (negative outside).
double insideBy(const std::vector<dvec2>& p, const dvec2& x) {
  double area = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const dvec2 a = p[i], b = p[(i + 1) % p.size()];
    area += a.x * b.y - b.x * a.y;
  }
  const double s = area > 0.0 ? 1.0 : -1.0;
  double least = INFINITY;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const dvec2 a = p[i], b = p[(i + 1) % p.size()];
    const dvec2 e = b - a;
    least = std::min(least, s * (e.x * (x.y - a.y) - e.y * (x.x - a.x)) / glm::length(e));
  }
  return least;
}

TEST(PlaneStrips, CoverWhatTheFacesCoverOnce) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> R(0.0, 1.0);
  long inside = 0, samples = 0;
  int cut = 0, cutOverlapping = 0;
  for (int trial = 0; trial < 40; ++trial) {
    // A plane turned at random, far from the origin (as a real room's walls are).
    const glm::dmat3 turn(glm::rotate(glm::dmat4(1.0), 6.0 * R(rng),
                                      glm::normalize(dvec3(R(rng), R(rng), R(rng)) + 0.01)));
    const dvec3 U0 = turn[0], V0 = turn[1], n = turn[2];
    const dvec3 origin = dvec3(1000.0 * R(rng), 50.0 * R(rng), -800.0 * R(rng));
    const auto at = [&](double x, double y) { return vec3(origin + x * U0 + y * V0); };
    std::vector<GpuOccluder> faces;
    // A fan over a convex polygon (faces sharing edges), beside it a 2 x 2 grid of cells each a
    // quad, two triangles or two quads with a corner on a neighbour's edge (a T junction), and in
    // odd trials loose triangles and quads that overlap them and each other, either winding.
    const int corners = 3 + trial % 6;
    std::vector<vec3> ring;
    for (int k = 0; k < corners; ++k) {
      const double a = 6.283185307179586 * (k + 0.3 * R(rng)) / corners;
      ring.push_back(at(2.0 * std::cos(a), 1.5 * std::sin(a)));
    }
    for (int k = 1; k + 1 < corners; ++k)
      faces.push_back(triangleOccluder(ring[0], ring[k], ring[k + 1]));
    const double gx[3] = {2.2, 2.2 + 0.5 + R(rng), 4.5}, gy[3] = {-1.0, -1.0 + 0.3 + R(rng), 1.8};
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2; ++j) {
        const vec3 a = at(gx[i], gy[j]), b = at(gx[i + 1], gy[j]), c = at(gx[i + 1], gy[j + 1]),
                   d = at(gx[i], gy[j + 1]);
        const int how = (trial + i + 2 * j) % 3;
        if (how == 0) {
          faces.push_back(quadOccluder(a, b, c, d));
        } else if (how == 1) {
          faces.push_back(triangleOccluder(a, b, c));
          faces.push_back(triangleOccluder(a, c, d));
        } else {
          const double ym = 0.5 * (gy[j] + gy[j + 1]);
          const vec3 e = at(gx[i], ym), f = at(gx[i + 1], ym);
          faces.push_back(quadOccluder(a, b, f, e));
          faces.push_back(quadOccluder(e, f, c, d));
        }
      }
    const bool overlapping = trial % 2 == 1;
    // A decal: a face wholly inside another, wound the other way (no edges cross).
    if (overlapping) {
      faces.push_back(quadOccluder(at(-2.9, -1.0), at(-2.2, -1.0), at(-2.2, 1.0), at(-2.9, 1.0)));
      faces.push_back(quadOccluder(at(-2.4, -0.2), at(-2.7, -0.2), at(-2.7, 0.3), at(-2.4, 0.3)));
    }
    for (int k = 0; overlapping && trial % 4 == 3 && k < 1 + trial % 3; ++k) {
      const double x = 4.0 * R(rng) - 2.0, y = 3.0 * R(rng) - 1.5, w = 0.2 + R(rng),
                   h = 0.2 + R(rng);
      if (k % 2)
        faces.push_back(triangleOccluder(at(x, y), at(x + w, y + 0.3 * h), at(x + 0.2 * w, y + h)));
      else if (R(rng) < 0.5)
        faces.push_back(quadOccluder(at(x, y), at(x + w, y), at(x + w, y + h), at(x, y + h)));
      else
        faces.push_back(quadOccluder(at(x, y + h), at(x + w, y + h), at(x + w, y), at(x, y)));
    }
    // Along the grid's edges, or at least 20 degrees off them: a T junction rounds off its edge
    // by a float step, which a sweep nearly along that edge reads as edges that cross.
    const double turnBy = trial % 4 == 0 ? 0.0 : 0.35 + 0.87 * R(rng) + 1.5707963 * (trial % 4);
    const dvec3 along = U0 * std::cos(turnBy) + V0 * std::sin(turnBy);
    const std::vector<PlanarPiece> strips = stripsAlong(faces.data(), faces.size(), n, along);
    // Faces that meet edge to edge are always cut; overlapping ones may be declined.
    if (overlapping && strips.empty()) continue;
    ASSERT_FALSE(strips.empty()) << "trial " << trial;
    ++cut;
    cutOverlapping += overlapping;
    // The strips' frame: v across them.
    const dvec3 U = glm::normalize(along - n * glm::dot(n, along)), V = glm::cross(n, U);
    std::vector<std::vector<dvec2>> facePolys, stripPolys;
    for (const GpuOccluder& f : faces) {
      dvec3 c[4];
      const int k = polygonCorners(f, c);
      facePolys.push_back(inFrame(c, k, origin, U, V));
    }
    for (const PlanarPiece& p : strips) {
      ASSERT_TRUE(p.count == 3 || p.count == 4);
      dvec3 c[4];
      for (int i = 0; i < p.count; ++i) {
        c[i] = dvec3(p.corners[i]);
        EXPECT_NEAR(glm::dot(c[i] - origin, n), 0.0, 1e-3) << "a corner off the plane";
      }
      stripPolys.push_back(inFrame(c, p.count, origin, U, V));
      // Wound as n says, convex, and its corners at two heights across the direction.
      const std::vector<dvec2>& q = stripPolys.back();
      double lo = INFINITY, hi = -INFINITY;
      for (std::size_t i = 0; i < q.size(); ++i) {
        const dvec2 a = q[i], b = q[(i + 1) % q.size()], d = q[(i + 2) % q.size()];
        // (up to the rounding of float corners about 1000 from the origin)
        EXPECT_GE((b.x - a.x) * (d.y - b.y) - (b.y - a.y) * (d.x - b.x),
                  -1e-4 * glm::length(b - a) * glm::length(d - b));
        lo = std::min(lo, a.y);
        hi = std::max(hi, a.y);
      }
      for (const dvec2& a : q)
        EXPECT_TRUE(std::abs(a.y - lo) < 1e-4 || std::abs(a.y - hi) < 1e-4)
            << "a corner between the strip's two heights";
    }
    // Points away from every edge (by more than rounding) are in some face exactly where they
    // are in one strip.
    for (int s = 0; s < 4000; ++s) {
      const dvec2 x(8.0 * R(rng) - 3.0, 5.0 * R(rng) - 2.5);
      bool inFaces = false, nearEdge = false;
      for (const auto& f : facePolys) {
        const double d = insideBy(f, x);
        inFaces |= d > 0.0;
        nearEdge |= std::abs(d) < 1e-4;
      }
      int inStrips = 0;
      for (const auto& p : stripPolys) {
        const double d = insideBy(p, x);
        inStrips += d > 0.0;
        nearEdge |= std::abs(d) < 1e-4;
      }
      if (nearEdge) continue;
      ++samples;
      inside += inFaces;
      ASSERT_EQ(inFaces, inStrips == 1) << "trial " << trial << " at " << x.x << ", " << x.y;
      ASSERT_LE(inStrips, 1) << "strips overlap, trial " << trial;
    }
  }
  EXPECT_GT(inside, samples / 10);
  // Every region is cut, the 20 with overlapping faces too (their edges' crossings swept).
  EXPECT_EQ(cutOverlapping, 20);
  EXPECT_EQ(cut, 40);
  std::printf("%d of 40 regions cut (%d with overlaps), %ld points compared\n", cut, cutOverlapping,
              samples);
}

// A wall 4 wide and 2.5 high with a door (1 to 2 across, 2 high), made of long thin triangles
// as a modeller's triangulation is: a line across it at any height meets one strip per stretch
// of wall, three strips in all.
std::vector<std::array<vec3, 3>> wallWithADoor(const glm::mat4& place) {
  const auto p = [&](float x, float y) { return vec3(place * glm::vec4(x, y, 0.0f, 1.0f)); };
  return {{p(0, 0), p(1, 0), p(0, 2.5f)},    {p(1, 0), p(1, 2), p(0, 2.5f)},
          {p(1, 2), p(4, 2.5f), p(0, 2.5f)}, {p(1, 2), p(2, 2), p(4, 2.5f)},
          {p(2, 2), p(2, 0), p(4, 2.5f)},    {p(2, 0), p(4, 0), p(4, 2.5f)}};
}

TEST(PlaneStrips, AWallWithADoorIsThreeStrips) {
  const glm::mat4 place = glm::translate(glm::mat4(1.0f), vec3(7000.0f, 100.0f, -4000.0f));
  std::vector<GpuOccluder> faces;
  for (const auto& t : wallWithADoor(place)) faces.push_back(triangleOccluder(t[0], t[1], t[2]));
  const std::vector<PlanarPiece> strips =
      stripsAlong(faces.data(), faces.size(), dvec3(0, 0, 1), dvec3(1, 0, 0));
  ASSERT_EQ(strips.size(), 3u);
  double area = 0.0;
  for (const PlanarPiece& s : strips) {
    EXPECT_EQ(s.count, 4);
    for (int i = 1; i + 1 < s.count; ++i)
      area +=
          0.5 *
          glm::cross(dvec3(s.corners[i] - s.corners[0]), dvec3(s.corners[i + 1] - s.corners[0])).z;
  }
  EXPECT_NEAR(area, 4.0 * 2.5 - 2.0, 1e-3);  // anticlockwise about +z: positive
}

// The sweep's work is bounded by a multiple of the edges: 2048 thin slats at staggered heights
// (each band crosses them all, and every strip continues through thousands of bands) would have
// taken about a minute; they are declined (their faces kept). A grid of as many quads is cut.
TEST(PlaneStrips, WorkIsBounded) {
  std::vector<GpuOccluder> slats, grid;
  for (int i = 0; i < 2048; ++i) {
    const float x = 0.01f * float(i), y = 1e-4f * float(i);
    slats.push_back(quadOccluder(vec3(x, y, 0), vec3(x + 0.005f, y, 0), vec3(x + 0.005f, y + 1, 0),
                                 vec3(x, y + 1, 0)));
  }
  EXPECT_TRUE(stripsAlong(slats.data(), slats.size(), dvec3(0, 0, 1), dvec3(1, 0, 0)).empty());
  for (int i = 0; i < 32; ++i)
    for (int j = 0; j < 64; ++j) {
      const float x = float(j), y = float(i);
      grid.push_back(
          quadOccluder(vec3(x, y, 0), vec3(x + 1, y, 0), vec3(x + 1, y + 1, 0), vec3(x, y + 1, 0)));
    }
  const std::vector<PlanarPiece> rows =
      stripsAlong(grid.data(), grid.size(), dvec3(0, 0, 1), dvec3(1, 0, 0));
  // One rectangle, its 32 rows running on in one line, but a strip passes at most 16 corners on
  // a side (each band checks them again): two strips.
  EXPECT_EQ(rows.size(), 2u);
}

TEST(PlaneStrips, NothingToCutGivesNothing) {
  const GpuOccluder flat = triangleOccluder(vec3(0), vec3(1, 0, 0), vec3(2, 0, 0));
  EXPECT_TRUE(stripsAlong(&flat, 1, dvec3(0, 0, 1), dvec3(1, 0, 0)).empty());
  const GpuOccluder t = triangleOccluder(vec3(0), vec3(1, 0, 0), vec3(0, 1, 0));
  EXPECT_TRUE(stripsAlong(&t, 1, dvec3(0, 0, 1), dvec3(0, 0, 1)).empty());  // along the normal
  const float inf = INFINITY;
  const GpuOccluder bad = triangleOccluder(vec3(0), vec3(inf, 0, 0), vec3(0, 1, 0));
  EXPECT_TRUE(stripsAlong(&bad, 1, dvec3(0, 0, 1), dvec3(1, 0, 0)).empty());
  EXPECT_EQ(stripDirection(dvec3(0, 0, 1), {dvec3(0, 0, 1)}), dvec3(0.0));
  EXPECT_EQ(stripDirection(dvec3(0, 0, 1), {dvec3(0, 0, 1), dvec3(1, 0, 0)}), dvec3(1, 0, 0));
}

}  // namespace
}  // namespace linea
