// End-to-end tests of shadows (DESIGN.md section 3) through `linea render`, on scenes this test
// writes itself: the analytic penumbrae against --reference (whose visibility is sampled by
// shadow rays), the sector count changing nothing, and the robustness cases: flat and convex
// surfaces free of acne, contact shadows in concave corners, a light passing through an
// occluder, an occluder between a light and nothing, lights inside a closed room.
#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <tuple>
#include <vector>

#include <nlohmann/json.hpp>

#include "apps/cli_support.h"

namespace {

using namespace clitest;

constexpr int kW = 320;
constexpr int kH = 240;

using Polygons = std::vector<std::vector<glm::dvec3>>;

// The six faces of a box with its bottom centre at `base`, turned by `angle` about Y.
Polygons boxFaces(const glm::dvec3& base, const glm::dvec3& half, double angle) {
  const glm::dvec3 u(std::cos(angle), 0, -std::sin(angle)), w(std::sin(angle), 0, std::cos(angle));
  auto c = [&](int i, int j, int k) {
    return base + (i ? half.x : -half.x) * u + glm::dvec3(0, j ? 2.0 * half.y : 0.0, 0) +
           (k ? half.z : -half.z) * w;
  };
  return {{c(0, 0, 0), c(1, 0, 0), c(1, 0, 1), c(0, 0, 1)},
          {c(0, 1, 0), c(1, 1, 0), c(1, 1, 1), c(0, 1, 1)},
          {c(0, 0, 0), c(1, 0, 0), c(1, 1, 0), c(0, 1, 0)},
          {c(0, 0, 1), c(1, 0, 1), c(1, 1, 1), c(0, 1, 1)},
          {c(0, 0, 0), c(0, 0, 1), c(0, 1, 1), c(0, 1, 0)},
          {c(1, 0, 0), c(1, 0, 1), c(1, 1, 1), c(1, 1, 0)}};
}

// An icosahedron (20 flat faces) of circumradius r.
Polygons icosahedron(const glm::dvec3& c, double r) {
  const double p = (1.0 + std::sqrt(5.0)) / 2.0, s = r / std::sqrt(1.0 + p * p);
  const glm::dvec3 v[12] = {{-1, p, 0}, {1, p, 0}, {-1, -p, 0}, {1, -p, 0},
                            {0, -1, p}, {0, 1, p}, {0, -1, -p}, {0, 1, -p},
                            {p, 0, -1}, {p, 0, 1}, {-p, 0, -1}, {-p, 0, 1}};
  const int f[20][3] = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                        {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                        {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                        {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  Polygons out;
  for (const auto& t : f) out.push_back({c + s * v[t[0]], c + s * v[t[1]], c + s * v[t[2]]});
  return out;
}

// A horizontal quad y = h over [x0, x1] x [z0, z1].
std::vector<glm::dvec3> quadY(double h, double x0, double x1, double z0, double z1) {
  return {{x0, h, z0}, {x1, h, z0}, {x1, h, z1}, {x0, h, z1}};
}

glm::dquat turn(double yawDeg, double tiltDeg) {
  return glm::angleAxis(glm::radians(yawDeg), glm::dvec3(0, 1, 0)) *
         glm::angleAxis(glm::radians(tiltDeg), glm::dvec3(0, 0, 1));
}

struct Written {
  std::string path;
  PinholeCamera camera;
};

Written writeScene(const TempDir& dir, const std::string& name, const GltfBuilder& b,
                   const PinholeCamera& cam) {
  const std::string path = (dir.path() / (name + ".gltf")).string();
  writeText(path, b.text());
  return {path, cam};
}

// Floor, two walls meeting it and each other, a box standing on the floor against nothing, a
// box in the corner, a low-poly convex solid and a prism floating, under two tilted tubes low
// enough for wide penumbrae.
Written shadowScene(const TempDir& dir) {
  GltfBuilder b;
  const int floorM = b.addMaterial("floor", {0.7f, 0.7f, 0.65f}, {0.25f, 0.25f, 0.25f}, 24.0);
  const int wallM = b.addMaterial("wall", {0.6f, 0.65f, 0.7f}, {0.1f, 0.1f, 0.1f}, 8.0);
  const int boxM = b.addMaterial("box", {0.8f, 0.35f, 0.2f}, {0.5f, 0.5f, 0.5f}, 90.0);
  const int icoM = b.addMaterial("ico", {0.2f, 0.6f, 0.3f}, {0.6f, 0.6f, 0.6f}, 40.0);
  b.addSolid("floor", {quadY(0, -4, 4, -3, 4)}, {0, -1, 0}, floorM);
  b.addSolid("back wall", {{{-4, 0, -3}, {4, 0, -3}, {4, 3, -3}, {-4, 3, -3}}}, {0, 1, -4}, wallM);
  b.addSolid("side wall", {{{-4, 0, -3}, {-4, 0, 4}, {-4, 3, 4}, {-4, 3, -3}}}, {-5, 1, 0}, wallM);
  b.addSolid("box", boxFaces({0.9, 0, 0.4}, {0.45, 0.35, 0.35}, 0.35), {0.9, 0.3, 0.4}, boxM);
  b.addSolid("corner box", boxFaces({-3.5, 0, -2.5}, {0.5, 0.6, 0.5}, 0.0), {-3.5, 0.5, -2.5},
             boxM);
  b.addSolid("icosahedron", icosahedron({-1.2, 0.9, 0.6}, 0.5), {-1.2, 0.9, 0.6}, icoM);
  b.addSolid("prism",
             {{{1.8, 1.1, -1.6}, {2.6, 1.1, -1.6}, {2.2, 1.1, -0.9}},
              {{1.8, 1.5, -1.6}, {2.6, 1.5, -1.6}, {2.2, 1.5, -0.9}},
              {{1.8, 1.1, -1.6}, {2.6, 1.1, -1.6}, {2.6, 1.5, -1.6}, {1.8, 1.5, -1.6}},
              {{2.6, 1.1, -1.6}, {2.2, 1.1, -0.9}, {2.2, 1.5, -0.9}, {2.6, 1.5, -1.6}},
              {{2.2, 1.1, -0.9}, {1.8, 1.1, -1.6}, {1.8, 1.5, -1.6}, {2.2, 1.5, -0.9}}},
             {2.2, 1.3, -1.35}, boxM);
  b.addLinearLight("tube", {1.0f, 0.95f, 0.85f}, 2.5, 2.4, {-0.3, 2.3, -0.2}, turn(25, 12));
  b.addLinearLight("tilted", {0.85f, 0.9f, 1.0f}, 1.5, 1.6, {1.5, 2.0, 1.2}, turn(-70, 35));
  const PinholeCamera cam = b.addCamera({1.2, 3.6, 6.2}, {-0.4, 0.4, -0.6}, 0.85, double(kW) / kH);
  return writeScene(dir, "shadows", b, cam);
}

// A closed room (every wall an occluder, facing in), a pillar from floor to ceiling that one
// tube passes through, a panel between the other tube and the ceiling (it shadows only the
// ceiling), and a box on the floor.
Written roomScene(const TempDir& dir) {
  GltfBuilder b;
  const int wallM = b.addMaterial("wall", {0.7f, 0.7f, 0.7f}, {0.1f, 0.1f, 0.1f}, 10.0);
  const int floorM = b.addMaterial("floor", {0.55f, 0.5f, 0.45f}, {0.3f, 0.3f, 0.3f}, 30.0);
  const int boxM = b.addMaterial("box", {0.3f, 0.4f, 0.8f}, {0.4f, 0.4f, 0.4f}, 60.0);
  const double X = 3.0, Y = 2.8, Z = 2.5;
  b.addSolid("floor", {quadY(0, -X, X, -Z, Z)}, {0, -1, 0}, floorM);
  b.addSolid("ceiling", {quadY(Y, -X, X, -Z, Z)}, {0, Y + 1, 0}, wallM);
  b.addSolid("back", {{{-X, 0, -Z}, {X, 0, -Z}, {X, Y, -Z}, {-X, Y, -Z}}}, {0, 1, -Z - 1}, wallM);
  b.addSolid("front", {{{-X, 0, Z}, {X, 0, Z}, {X, Y, Z}, {-X, Y, Z}}}, {0, 1, Z + 1}, wallM);
  b.addSolid("left", {{{-X, 0, -Z}, {-X, 0, Z}, {-X, Y, Z}, {-X, Y, -Z}}}, {-X - 1, 1, 0}, wallM);
  b.addSolid("right", {{{X, 0, -Z}, {X, 0, Z}, {X, Y, Z}, {X, Y, -Z}}}, {X + 1, 1, 0}, wallM);
  b.addSolid("pillar", boxFaces({-1.2, 0, -0.8}, {0.2, 0.5 * Y, 0.2}, 0.3), {-1.2, 1, -0.8}, boxM);
  b.addSolid("panel", {quadY(2.6, 0.6, 2.2, 0.3, 1.3)}, {1.4, 2.7, 0.8}, boxM);
  b.addSolid("box", boxFaces({0.5, 0, -1.2}, {0.4, 0.3, 0.3}, -0.4), {0.5, 0.3, -1.2}, boxM);
  // Through the pillar: the tube's middle is inside it.
  b.addLinearLight("through", {1.0f, 0.95f, 0.9f}, 1.2, 2.2, {-1.2, 2.2, -0.8}, turn(20, 8));
  b.addLinearLight("under panel", {0.9f, 0.95f, 1.0f}, 1.0, 1.2, {1.4, 2.45, 0.8}, turn(-30, 5));
  const PinholeCamera cam = b.addCamera({2.6, 2.2, 2.3}, {-0.8, 0.6, -1.0}, 1.1, double(kW) / kH);
  return writeScene(dir, "room", b, cam);
}

void expectAgreesWithReference(const TempDir& dir, const std::string& scene, const char* label) {
  const auto analytic = renderAovs(dir.path(), scene, "analytic", kW, kH);
  const auto reference = renderAovs(dir.path(), scene, "reference", kW, kH, {"--reference"});
  const auto open = renderAovs(dir.path(), scene, "open", kW, kH, {"--no-shadows"});
  ASSERT_TRUE(analytic && reference && open);
  const std::vector<bool> mask = coveredPixels(*analytic);
  for (int k = 0; k < 2; ++k) {
    const linea::ImageF& got = k == 0 ? analytic->diffuse : analytic->specular;
    const linea::ImageF& want = k == 0 ? reference->diffuse : reference->specular;
    const linea::ImageF& free = k == 0 ? open->diffuse : open->specular;
    const Agreement a = agreement(got, want, free, mask);
    const double fraction = a.lit ? double(a.within) / double(a.lit) : 0.0;
    std::printf(
        "[ shadows  ] %s %s: %zu lit pixels, %.4f%% within 1/256 of the peak, max error "
        "%.3f/256\n",
        label, k == 0 ? "diffuse " : "specular", a.lit, 100.0 * fraction, a.max256);
    EXPECT_GT(a.lit, std::size_t(kW * kH / 4));
    EXPECT_GE(fraction, 0.999) << label << (k ? " specular" : " diffuse");
    EXPECT_LE(a.max256, 4.0) << label << (k ? " specular" : " diffuse");
    if (fraction < 0.999 || a.max256 > 4.0)
      writeDiagnostics(dir.path(), std::string(label) + (k ? "_specular" : "_diffuse"), got, want,
                       256.0 / peakOf(want));
    EXPECT_EQ(countNonFinite(got), 0u);
  }
  // Penumbrae: pixels where a light is partly hidden (neither lit as without shadows, nor
  // dark), and shadows never brighten.
  std::size_t penumbra = 0, brighter = 0;
  for (int i = 0; i < kW * kH; ++i) {
    if (!mask[std::size_t(i)]) continue;
    const double with = max3(rgbAt(analytic->diffuse, i)), without = max3(rgbAt(open->diffuse, i));
    if (!(without > 0.0)) continue;
    const double ratio = with / without;
    penumbra += ratio > 0.05 && ratio < 0.95;
    brighter += with > without * (1.0 + 1e-5);
  }
  std::printf("[ shadows  ] %s: %zu penumbra pixels\n", label, penumbra);
  EXPECT_GT(penumbra, std::size_t(kW * kH / 50)) << label << ": the image must show penumbrae";
  EXPECT_EQ(brighter, 0u);
}

bool sameBits(const linea::ImageF& a, const linea::ImageF& b, std::size_t* differing) {
  *differing = 0;
  if (a.pixels.size() != b.pixels.size()) return false;
  for (std::size_t i = 0; i < a.pixels.size(); ++i) *differing += a.pixels[i] != b.pixels[i];
  return *differing == 0;
}

TEST(Shadows, PenumbraeAgreeWithRaySampledReference) {
  TempDir dir;
  const Written s = shadowScene(dir);
  expectAgreesWithReference(dir, s.path, "scene");
  if (HasFailure()) dir.keep();
}

TEST(Shadows, ClosedRoomWithLightThroughAPillarAgreesWithReference) {
  TempDir dir;
  const Written s = roomScene(dir);
  expectAgreesWithReference(dir, s.path, "room");
  if (HasFailure()) dir.keep();
}

// The light buffer only skips occluders that cannot hide anything: any sector count gives the
// very same image as S = 1 (every occluder of the region tested).
TEST(Shadows, SectorCountDoesNotChangeTheImage) {
  TempDir dir;
  const Written s = shadowScene(dir);
  const auto one = renderAovs(dir.path(), s.path, "s1", kW, kH, {"--sectors", "1"});
  ASSERT_TRUE(one);
  for (const char* S : {"5", "72", "720"}) {
    const auto other =
        renderAovs(dir.path(), s.path, std::string("s") + S, kW, kH, {"--sectors", S});
    ASSERT_TRUE(other);
    std::size_t d = 0, sp = 0;
    EXPECT_TRUE(sameBits(one->diffuse, other->diffuse, &d)) << "S = " << S << ": " << d;
    EXPECT_TRUE(sameBits(one->specular, other->specular, &sp)) << "S = " << S << ": " << sp;
  }
  if (HasFailure()) dir.keep();
}

// Screen tiles' occluder lists (core/tile_lists.h) only leave out occluders that cannot hide
// anything from any pixel of the tile: every tile size gives the very same image as none (each
// pixel walking its own cells), tiles cut by the image's edge included. (Its prism has three
// sides: no chords, which agree to float rounding only: PrismChordsKeepTheDesksImage.)
TEST(Shadows, TileSizeDoesNotChangeTheImage) {
  TempDir dir;
  const Written s = shadowScene(dir);
  const auto own = renderAovs(dir.path(), s.path, "t0", kW, kH, {"--tile-size", "0"});
  ASSERT_TRUE(own);
  for (const char* T : {"1", "3", "4", "16", "64"}) {
    const auto other =
        renderAovs(dir.path(), s.path, std::string("t") + T, kW, kH, {"--tile-size", T});
    ASSERT_TRUE(other);
    std::size_t d = 0, sp = 0;
    EXPECT_TRUE(sameBits(own->diffuse, other->diffuse, &d)) << "tile size " << T << ": " << d;
    EXPECT_TRUE(sameBits(own->specular, other->specular, &sp)) << "tile size " << T << ": " << sp;
  }
  if (HasFailure()) dir.keep();
}

// Where a tile's list stands a prism's chords for its faces (the desk lamp's arm, two open
// cylinders beside the tube: core/tile_lists.cpp, PrismChords), the image is the one each
// pixel's own cells give (every face tested), up to float rounding of the faces' crossings.
TEST(Shadows, PrismChordsKeepTheDesksImage) {
  TempDir dir;
  const std::string desk = std::string(LINEA_SOURCE_DIR) + "/models/desk.gltf";
  auto report = [&](const char* tileSize) {
    const RunResult r = runLinea({"render", desk, "-o", (dir / "json.png").string(), "--size",
                                  "160x120", "--json", "--tile-size", tileSize},
                                 dir.path());
    EXPECT_EQ(r.status, 0) << describe(r);
    return r.status == 0 ? nlohmann::json::parse(r.out) : nlohmann::json();
  };
  const nlohmann::json tiles = report("4"), cells = report("0");
  ASSERT_TRUE(tiles.is_object() && cells.is_object());
  EXPECT_GT(tiles["shadows"]["prism_chords"].get<long>(), 0);
  // The tiles' lists stand chords for the arms' faces: without them a pixel-light tests 8.7
  // occluders where its own cells test 13.9; with them 5.1.
  EXPECT_LT(tiles["shadows"]["mean_occluders_tested"].get<double>(),
            0.45 * cells["shadows"]["mean_occluders_tested"].get<double>());
  const auto tiled = renderAovs(dir.path(), desk, "t4", 160, 120, {"--tile-size", "4"});
  const auto own = renderAovs(dir.path(), desk, "t0", 160, 120, {"--tile-size", "0"});
  ASSERT_TRUE(tiled && own);
  for (const auto& [got, want, what] : {std::tuple{&tiled->diffuse, &own->diffuse, "diffuse"},
                                        std::tuple{&tiled->specular, &own->specular, "specular"}}) {
    ASSERT_EQ(got->pixels.size(), want->pixels.size());
    const double peak = peakOf(*want);
    double worst = 0.0;
    for (std::size_t i = 0; i < got->pixels.size(); ++i)
      worst = std::max(worst, double(std::abs(got->pixels[i] - want->pixels[i])));
    std::printf("[ chords   ] %s: largest difference %.2g of a peak of %.3g\n", what, worst, peak);
    EXPECT_LE(worst, 1e-5 * peak) << what;
  }
  if (HasFailure()) dir.keep();
}

// No acne: a lit plane alone, a convex polyhedron alone and a tessellated sphere shadowing as
// its exact sphere alone are exactly what they are without shadows.
TEST(Shadows, FlatAndConvexSurfacesDoNotShadowThemselves) {
  TempDir dir;
  struct Case {
    const char* name;
    void (*build)(GltfBuilder&, int);
  };
  const Case cases[] = {
      {"plane",
       [](GltfBuilder& b, int m) {
         b.addSolid("plane", {quadY(0, -3, 3, -3, 3)}, {0, -1, 0}, m);
       }},
      {"icosahedron",
       [](GltfBuilder& b, int m) {
         b.addSolid("ico", icosahedron({0, 0.6, 0}, 1.0), {0, 0.6, 0}, m);
       }},
      {"sphere",
       [](GltfBuilder& b, int m) {
         b.addSphere("sphere", {0, 0.6, 0}, 1.0, m, 24, 12, true);
       }},
  };
  for (const Case& c : cases) {
    GltfBuilder b;
    const int m = b.addMaterial("m", {0.7f, 0.6f, 0.5f}, {0.5f, 0.5f, 0.5f}, 50.0);
    c.build(b, m);
    // Tilted, one end below the plane of the first case: the tangent-plane cut is exercised.
    b.addLinearLight("tube", {1, 1, 1}, 2.0, 4.0, {0.4, 1.2, -0.3}, turn(30, 25));
    b.addCamera({0.5, 3.0, 4.0}, {0, 0.3, 0}, 0.9, 4.0 / 3.0);
    const Written s = writeScene(dir, c.name, b, {});
    const auto with = renderAovs(dir.path(), s.path, std::string(c.name) + "-shadows", 160, 120);
    const auto without =
        renderAovs(dir.path(), s.path, std::string(c.name) + "-open", 160, 120, {"--no-shadows"});
    ASSERT_TRUE(with && without);
    std::size_t d = 0, sp = 0;
    EXPECT_TRUE(sameBits(with->diffuse, without->diffuse, &d)) << c.name << ": " << d;
    EXPECT_TRUE(sameBits(with->specular, without->specular, &sp)) << c.name << ": " << sp;
    EXPECT_GT(peakOf(with->diffuse), 0.0) << c.name << " must be lit";
  }
  if (HasFailure()) dir.keep();
}

}  // namespace
