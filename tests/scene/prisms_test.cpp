// Convex prisms (scene/prisms.h) and the chords a tile's list stands for their faces
// (core/tile_lists.cpp, PrismChords): tessellated cylinders, open and closed, are prisms with
// their ring in order and their edges on their ends, other solids are not; and on random scenes
// of cylinders (thin bars beside a light, some nearly along its axis) shading from the tiles'
// lists, chords and all, is the shading from each fragment's own cells (which test every face),
// up to float rounding.
#include "scene/prisms.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include <glm/gtc/quaternion.hpp>

#include "core/chebyshev.h"
#include "core/reference_visibility.h"
#include "core/shared_math.h"
#include "core/tile_lists.h"
#include "scene/occluders.h"
#include "scene/shapes.h"

namespace linea {
namespace {

using glm::dvec3;
using glm::vec3;
using glm::vec4;

vec3 randomUnit(std::mt19937& rng) {
  std::normal_distribution<float> G(0.0f, 1.0f);
  for (;;) {
    const vec3 v(G(rng), G(rng), G(rng));
    if (glm::length(v) > 1e-3f) return glm::normalize(v);
  }
}

// A cylinder of n sides along +Y (radius r, height h) with its caps, or open, turned by q and
// moved to `at`; with `star`, every other ring corner pulled in (not convex); with `apex`, the
// top cap a fan from a centre raised above its plane by that much; r1, the top's radius (a
// frustum); `cut` tilts the bottom end (y += cut x: trapezoid faces) and `shear` the axis
// (x += shear y: an oblique prism), each still a prism.
Mesh cylinderMesh(int n, float r, float h, bool closed, const glm::quat& q, const vec3& at,
                  bool star = false, float apex = 0.0f, float r1 = -1.0f, float cut = 0.0f,
                  float shear = 0.0f) {
  shapes::MeshData d = shapes::cone(r, r1 < 0.0f ? r : r1, h, n);
  for (vec3& p : d.positions) {
    if (p.y < 0.5f * h) p.y += cut * p.x;
    p.x += shear * p.y;
  }
  if (star)
    for (std::size_t i = 0; i < d.positions.size(); ++i)
      if (i % (std::size_t(n) + 1) % 2 == 1) d.positions[i] *= vec3(0.6f, 1.0f, 0.6f);
  if (closed) {
    std::vector<vec3> bottom, top;
    for (int i = n - 1; i >= 0; --i) bottom.push_back(d.positions[std::size_t(i)]);
    for (int i = 0; i < n; ++i) top.push_back(d.positions[std::size_t(n + 1 + i)]);
    d.addConvexPolygon(bottom);
    if (apex == 0.0f) {
      d.addConvexPolygon(top);
    } else {
      const auto c = std::uint32_t(d.positions.size());
      d.positions.push_back(vec3(0.0f, h + apex, 0.0f));
      d.normals.push_back(vec3(0, 1, 0));
      for (int i = 0; i < n; ++i)
        d.indices.insert(d.indices.end(),
                         {std::uint32_t(n + 1 + i), std::uint32_t(n + 1 + (i + 1) % n), c});
    }
  }
  Mesh m;
  for (const vec3& p : d.positions) m.positions.push_back(at + q * p);
  for (const vec3& v : d.normals) m.normals.push_back(q * v);
  m.indices = d.indices;
  return m;
}

// The solids a scene of these meshes makes, as the renderer gathers them.
std::vector<SolidBounds> solidsOf(const std::vector<Mesh>& meshes,
                                  std::vector<GpuOccluder>* occluders = nullptr) {
  Scene scene;
  scene.meshes = meshes;
  std::vector<SolidBounds> solids;
  ReceiverGroups receivers;
  std::vector<GpuOccluder> all = gatherOccluders(scene, &solids, true, true, &receivers);
  if (occluders) *occluders = std::move(all);
  return solids;
}

TEST(Prisms, TessellatedCylindersAreRingsOfParallelEdges) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> U(0.0f, 1.0f);
  int found = 0;
  for (int n : {6, 7, 12, 32, 64}) {
    for (int closed = 0; closed < 2; ++closed) {
      const glm::quat q = glm::angleAxis(6.2831853f * U(rng), randomUnit(rng));
      // Where float positions resolve a face's flatness, so that its two triangles pair into
      // a quad (appendMeshOccluders): a prism's faces are quads.
      const vec3 at = randomUnit(rng) * U(rng);
      const float r = 0.05f + U(rng), h = 0.05f + 3.0f * U(rng);
      std::vector<GpuOccluder> occluders;
      const std::vector<SolidBounds> solids =
          solidsOf({cylinderMesh(n, r, h, closed != 0, q, at)}, &occluders);
      ASSERT_EQ(solids.size(), 1u) << n << " sides";
      const SolidPrism& p = solids[0].prism;
      ASSERT_EQ(p.faces.size(), std::size_t(n)) << n << " sides, closed " << closed;
      ASSERT_EQ(p.edges.size(), 2 * std::size_t(n));
      ++found;
      const dvec3 axis = glm::normalize(dvec3(q * vec3(0, 1, 0)));
      for (int k = 0; k < n; ++k) {
        // Face k holds edges k and k + 1 among its corners; each edge runs from end 0 to end 1,
        // along the cylinder's axis (either way), its ends within the end disks.
        dvec3 c[4];
        ASSERT_EQ(polygonCorners(occluders[p.faces[std::size_t(k)]], c), 4);
        for (int e : {k, (k + 1) % n})
          for (int s = 0; s < 2; ++s) {
            const dvec3 v(p.edges[std::size_t(2 * e + s)]);
            double nearest = 1e30;
            for (const dvec3& x : c) nearest = std::min(nearest, glm::length(x - v));
            EXPECT_LE(nearest, 1e-5 * (r + h)) << "face " << k << " edge " << e;
            const SolidCap& end = p.ends[s];
            EXPECT_LE(std::abs(glm::dot(v - dvec3(end.centre), dvec3(end.normal))),
                      double(end.thickness));
            EXPECT_LE(glm::length(v - dvec3(end.centre)), double(end.radius));
          }
        const dvec3 d = dvec3(p.edges[std::size_t(2 * k + 1)]) - dvec3(p.edges[std::size_t(2 * k)]);
        EXPECT_NEAR(std::abs(glm::dot(glm::normalize(d), axis)), 1.0, 1e-6);
        EXPECT_NEAR(glm::length(d), double(h), 1e-5 * (h + glm::length(at)));
      }
    }
  }
  EXPECT_EQ(found, 10);
}

TEST(Prisms, OtherSolidsAreNot) {
  const glm::quat q = glm::angleAxis(0.7f, glm::normalize(vec3(1, 2, 3)));
  const vec3 at(0.3f, -1.0f, 2.0f);
  struct Case {
    const char* what;
    Mesh mesh;
  };
  const Case cases[] = {
      {"a frustum", cylinderMesh(32, 1.0f, 2.0f, true, q, at, false, 0.0f, 0.5f)},
      {"a star", cylinderMesh(32, 1.0f, 2.0f, true, q, at, true)},
      {"a raised cap", cylinderMesh(32, 1.0f, 2.0f, true, q, at, false, 0.01f)},
      {"five sides", cylinderMesh(5, 1.0f, 2.0f, true, q, at)},
      {"65 sides", cylinderMesh(65, 1.0f, 2.0f, true, q, at)},
  };
  for (const Case& c : cases) {
    const std::vector<SolidBounds> solids = solidsOf({c.mesh});
    ASSERT_LE(solids.size(), 1u);
    if (solids.empty()) continue;  // not even a solid
    EXPECT_TRUE(solids[0].prism.faces.empty()) << c.what;
  }
  // A cylinder's own tessellation is one again when its top cap is flat (the same builder).
  EXPECT_EQ(solidsOf({cylinderMesh(32, 1.0f, 2.0f, true, q, at)})[0].prism.faces.size(), 32u);
}

// Random scenes: a light, thin cylinders (open and closed, 8 to 48 sides, in a third of the
// scenes oblique with a tilted end) beside it, some nearly along its axis (as a desk lamp's arm
// is), and 4 x 4 patches of receivers farther out, some nearer than the bars. Shading from the
// tiles' lists with chords (appendPrismChords) against the same lists without them, and against
// each pixel's own cells (every face of the bars): the same light up to float rounding, which
// near a bar's silhouette, where a lateral edge runs nearly in the light plane, makes the faces'
// own crossings of that edge differ by up to a few 1e-5 of the light (a quad's fitted corner;
// 2.2e-5 in a review's sheared and cut prisms): both bounded by 1e-4 (a face wrongly stood for,
// or a chord wrongly taken, is off by 0.1 or more). And the visible length against shadow rays
// in double precision (reference::sampledVisibleIntervals over the bars' triangles, 8192 a
// fragment: at 2048 the sampling missed a visible gap 2e-4 wide that both walks find) at a pixel
// of each tile whose list holds a chord.
TEST(PrismChords, TileListsShadeAsTheFacesThemselves) {
  std::mt19937 rng(2027);
  std::uniform_real_distribution<float> U(0.0f, 1.0f);
  const ChebFit fit = fitSpecularLobe(16.0f, {});
  const int w = 48, h = 48, tileSize = 4;
  long prisms = 0, fragments = 0, shadowed = 0, chordLists = 0, chordEntries = 0, tested = 0,
       testedPlain = 0, sampled = 0;
  double worstPlain = 0.0, worstOwn = 0.0, worstPlainOwn = 0.0, worstRays = 0.0, worstRaysOwn = 0.0;
  for (int scene = 0; scene < 12; ++scene) {
    const vec3 a = randomUnit(rng) * (scene % 3 == 0 ? 0.0f : 2.0f * U(rng));
    const vec3 u = randomUnit(rng);
    const float L = 0.3f + U(rng);
    const vec3 b = a + L * u;
    Scene sc;
    for (int i = 0; i < 6; ++i) {
      // A point beside the light, the bar along the axis tilted by up to 30 degrees or any way.
      const vec3 side = glm::normalize(glm::cross(u, randomUnit(rng)));
      const vec3 at = glm::mix(a, b, -0.3f + 1.6f * U(rng)) + side * (0.03f + 0.3f * U(rng));
      const vec3 dir =
          i % 2 == 0 ? glm::normalize(u + (0.6f * U(rng)) * randomUnit(rng)) : randomUnit(rng);
      const glm::quat q(vec3(0, 1, 0), dir);  // +Y onto dir
      const int sides = 8 + int(40.0f * U(rng));
      // Every third scene's bars oblique, with a tilted end.
      const float cut = scene % 3 == 2 ? U(rng) - 0.5f : 0.0f;
      const float shear = scene % 3 == 2 ? 0.8f * (U(rng) - 0.5f) : 0.0f;
      sc.meshes.push_back(cylinderMesh(sides, 0.01f + 0.03f * U(rng), 0.1f + 0.5f * U(rng),
                                       i % 3 == 0, q, at - dir * (0.2f * U(rng)), false, 0.0f,
                                       -1.0f, cut, shear));
    }
    // The lists without chords, and with them (as the renderer makes them: the chords after
    // every occluder the cells list, before the cells are built).
    LightBuffers plain, chorded;
    ReceiverGroups receivers;
    plain.occluders = gatherOccluders(sc, &plain.solids, true, true, &receivers);
    for (const SolidBounds& s : plain.solids) prisms += !s.prism.faces.empty();
    chorded.occluders = plain.occluders;
    chorded.solids = plain.solids;
    appendPrismChords(chorded);
    ASSERT_GT(chorded.chords, 0u);
    const std::vector<GpuLinearLight> lights = {
        gpuLinearLight(a, b, vec3(1), appendLinearLightCells(plain, a, b, 72), 72)};
    appendLinearLightCells(chorded, a, b, 72);
    ASSERT_EQ(chorded.entries.size(), plain.entries.size()) << "chords listed in a cell";
    // Receivers: 4 x 4 patches facing the light, most beyond the bars (0.4 to 2 from the axis),
    // some among them.
    std::vector<vec4> image(std::size_t(w) * std::size_t(h), vec4(0.0f));
    std::vector<vec3> normals(image.size(), vec3(0.0f));
    for (int by = 0; by < h; by += 4)
      for (int bx = 0; bx < w; bx += 4) {
        const vec3 side = glm::normalize(glm::cross(u, randomUnit(rng)));
        const float far = U(rng) < 0.8f ? 0.4f + 1.6f * U(rng) : 0.05f + 0.3f * U(rng);
        const vec3 centre = glm::mix(a, b, -0.5f + 2.0f * U(rng)) + side * far;
        const vec3 du = randomUnit(rng) * 0.01f, dv = randomUnit(rng) * 0.01f;
        const vec3 N = glm::normalize(-side + 0.5f * randomUnit(rng));
        for (int y = by; y < by + 4; ++y)
          for (int x = bx; x < bx + 4; ++x) {
            const std::size_t k = std::size_t(y) * std::size_t(w) + std::size_t(x);
            image[k] = vec4(centre + float(x - bx) * du + float(y - by) * dv, 1.0f);
            normals[k] = N;
          }
      }
    // Each set of lists after its light buffer's cells, as the lighting pass reads them.
    struct Bound {
      TileLists tiles;
      std::vector<GpuCell> cells;
      std::vector<GpuCellEntry> entries;
    };
    auto bind = [&](const LightBuffers& buffers) {
      Bound out{buildTileLists(buffers, lights, 1, {image.data(), w, h}, tileSize), buffers.cells,
                buffers.entries};
      for (GpuCell c : out.tiles.cells) {
        c.first += unsigned(buffers.entries.size());
        out.cells.push_back(c);
      }
      out.entries.insert(out.entries.end(), out.tiles.entries.begin(), out.tiles.entries.end());
      return out;
    };
    const Bound withChords = bind(chorded), without = bind(plain);
    const reference::Occluders rays = referenceOccluders(sc);
    for (int ty = 0; ty < withChords.tiles.tilesY; ++ty)
      for (int tx = 0; tx < withChords.tiles.tilesX; ++tx) {
        const std::size_t cell = withChords.tiles.cellOf(tx, ty, 0);
        const GpuCell c = withChords.tiles.cells[cell];
        long held = 0;
        for (unsigned e = c.first; e < c.first + c.count; ++e)
          held += (withChords.tiles.entries[e].occluder & shared::LINEA_ENTRY_INDEX) >=
                  chorded.occluders.size() - chorded.chords;
        chordLists += held > 0;
        chordEntries += held;
        for (int y = ty * tileSize; y < (ty + 1) * tileSize; ++y)
          for (int x = tx * tileSize; x < (tx + 1) * tileSize; ++x) {
            const std::size_t k = std::size_t(y) * std::size_t(w) + std::size_t(x);
            const vec3 P(image[k]), N = normals[k], R = randomUnit(rng);
            const int tileCell = int(chorded.cells.size() + cell);
            vec4 open, own, got, alone;
            shared::VisibleSet vs, ownSet;
            float t0 = 0.0f, t1 = 0.0f;
            {
              const shared::ShadowBufferBinding binding({lights.data(), chorded.occluders.data(),
                                                         withChords.cells.data(),
                                                         withChords.entries.data()});
              open = shared::linearLightShadowed(P, N, R, lights[0], fit, false);
              if (!(open.x > 0.0f)) continue;
              own = shared::linearLightShadowed(P, N, R, lights[0], fit, true);
              got = shared::linearLightShadowedIn(P, N, R, lights[0], fit, true, tileCell, -1);
              // The visible set the chords' walk leaves (one walk: fragments here need no more).
              const shared::LightAxis ax = shared::axisOf(lights[0]);
              const vec3 Q = shared::liftOffLightLine(P, N, ax);
              shared::tangentPlaneCut(Q, N, ax.A, ax.B, t0, t1);
              vs = shared::visibleSetOf(t0, t1);
              int budget = shared::LINEA_MAX_LIGHT_ENTRIES, count = 0;
              bool truncated = false;
              shared::subtractShadows(Q, N, lights[0], t0, t1, tileCell, -1, vs, budget, count,
                                      truncated);
              ownSet = shared::visibleSetOf(t0, t1);
              budget = shared::LINEA_MAX_LIGHT_ENTRIES;
              shared::subtractShadows(Q, N, lights[0], t0, t1, -1, -1, ownSet, budget, count,
                                      truncated);
            }
            {
              const shared::ShadowBufferBinding binding({lights.data(), plain.occluders.data(),
                                                         without.cells.data(),
                                                         without.entries.data()});
              alone = shared::linearLightShadowedIn(P, N, R, lights[0], fit, true, tileCell, -1);
            }
            ++fragments;
            shadowed += own.x < open.x * 0.999f;
            tested += long(got.z);
            testedPlain += long(alone.z);
            ASSERT_EQ(own.w, 0.0f);
            ASSERT_EQ(got.w, 0.0f);
            // Each term integrates a bounded weight over the visible pieces: an end moved by dt
            // moves either by at most its peak weight times dt.
            const float scale = std::max(open.x, open.y);
            auto off = [&](const vec4& p, const vec4& q) {
              return double(std::max(std::abs(p.x - q.x), std::abs(p.y - q.y)) / scale);
            };
            worstPlain = std::max(worstPlain, off(got, alone));
            worstOwn = std::max(worstOwn, off(got, own));
            worstPlainOwn = std::max(worstPlainOwn, off(alone, own));
            ASSERT_LE(off(got, alone), 1e-4)
                << "scene " << scene << " pixel " << x << "," << y << ": " << got.x << ", " << got.y
                << " with chords, " << alone.x << ", " << alone.y << " without";
            ASSERT_LE(off(got, own), 1e-4)
                << "scene " << scene << " pixel " << x << "," << y << ": " << got.x << ", " << got.y
                << " with chords, " << own.x << ", " << own.y << " from its own cells";
            // Against shadow rays, at the tile's first fragment where its list holds a chord.
            // (A set that filled holds only the pieces up to where it did: not measured.)
            if (held == 0 || y != ty * tileSize || x != tx * tileSize || vs.overflowed ||
                ownSet.overflowed)
              continue;
            const shared::LightAxis ax = shared::axisOf(lights[0]);
            const glm::dvec3 O(
                shared::liftOffLightLine(P, N, ax) +
                shared::shadowOffset(shared::liftOffLightLine(P, N, ax), N, ax.A, ax.B));
            double reference = 0.0;
            for (const reference::Interval& i : reference::sampledVisibleIntervals(
                     O, glm::dvec3(a), glm::dvec3(b), t0, t1, rays, 8192, 40))
              reference += i.second - i.first;
            const double length = double(shared::visibleLength(vs));
            worstRays = std::max(worstRays, std::abs(length - reference));
            worstRaysOwn =
                std::max(worstRaysOwn, std::abs(double(shared::visibleLength(ownSet)) - reference));
            ++sampled;
            EXPECT_NEAR(length, reference, 1e-4) << "scene " << scene << " pixel " << x << "," << y;
          }
      }
  }
  std::printf(
      "%ld bars of 72 prisms; %ld fragments, %ld shadowed; %ld tile lists with chords (%ld "
      "chords); tested %.2f (%.2f without chords); worst differences, of the unshadowed light: "
      "%.2g from the lists without chords, %.2g from the own cells (those lists' own %.2g); "
      "visible length against %ld ray-sampled: %.2g (own cells %.2g)\n",
      prisms, fragments, shadowed, chordLists, chordEntries, double(tested) / double(fragments),
      double(testedPlain) / double(fragments), worstPlain, worstOwn, worstPlainOwn, sampled,
      worstRays, worstRaysOwn);
  EXPECT_GE(prisms, 70);  // of 72 bars (those whose faces pair into quads)
  EXPECT_GT(shadowed, fragments / 10);
  EXPECT_GT(chordLists, 100);
  EXPECT_LT(tested, testedPlain * 9 / 10);
}

}  // namespace
}  // namespace linea
