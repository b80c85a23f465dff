// The renderer's own pieces: light expansion for points:N, exposure, and a frame of a tiny
// scene against the CPU reference shading of the same G-buffer.
#include "gpu/renderer.h"

#include <cmath>

#include <gtest/gtest.h>
#include <glm/gtx/component_wise.hpp>

#include "core/light_buffer.h"
#include "gpu/context.h"
#include "gpu/test_context.h"
#include "scene/occluders.h"
#include "scene/scene_defaults.h"
#include "scene/shapes.h"

namespace linea::gpu {
namespace {

// A square floor of half-size h at y = 0 under the tube a->b, not yet completed (completeScene),
// so that more can be put in it.
Scene floorAndTube(float h, const glm::vec3& a, const glm::vec3& b) {
  Scene s;
  Mesh floor;
  floor.positions = {{-h, 0, -h}, {h, 0, -h}, {h, 0, h}, {-h, 0, h}};
  floor.normals.assign(4, glm::vec3(0, 1, 0));
  floor.indices = {0, 2, 1, 0, 3, 2};
  s.meshes.push_back(floor);
  Material m;
  m.kd = glm::vec3(0.7f);
  m.ks = glm::vec3(0.3f);
  m.shininess = 40.0f;
  s.materials.push_back(m);
  LinearLight l;
  l.a = a;
  l.b = b;
  l.intensity = glm::vec3(2.0f);
  s.linearLights.push_back(l);
  return s;
}

Scene floorUnderTube() {
  Scene s = floorAndTube(2.0f, {-1.0f, 1.0f, 0.2f}, {1.2f, 1.3f, -0.3f});
  completeScene(s);
  return s;
}

TEST(LightsForMethod, PointsKeepTheTotalPowerAndSitAtMidpoints) {
  const Scene s = floorUnderTube();
  const LightSet set = lightsForMethod(s, 4);
  ASSERT_EQ(set.linear.size(), 0u);
  ASSERT_EQ(set.points.size(), 4u);
  const float L = glm::length(s.linearLights[0].b - s.linearLights[0].a);
  glm::vec3 total(0.0f);
  for (const PointLight& p : set.points) total += p.intensity;
  EXPECT_NEAR(total.x, 2.0f * L, 1e-5f);
  EXPECT_NEAR(set.points[0].position.x, glm::mix(-1.0f, 1.2f, 0.125f), 1e-6f);
  EXPECT_EQ(lightsForMethod(s, 0).linear.size(), 1u);
}

TEST(AutoExposure, MapsThePercentileAndIgnoresBackgroundAndLamps) {
  std::vector<glm::vec4> beauty(100, glm::vec4(2.0f)), pos(100, glm::vec4(1.0f)),
      normal(100, glm::vec4(0.0f, 1.0f, 0.0f, 0.0f));
  beauty[0] = glm::vec4(1e6f);
  pos[0].w = 0.0f;  // background, ignored
  EXPECT_NEAR(autoExposure(beauty, pos, normal), 0.4f, 1e-6f);
  // Ten bright tube pixels (slot -1) would move the 99th percentile; they do not count.
  for (int i = 1; i <= 10; ++i) {
    beauty[std::size_t(i)] = glm::vec4(1e4f);
    normal[std::size_t(i)].w = -1.0f;
  }
  EXPECT_NEAR(autoExposure(beauty, pos, normal), 0.4f, 1e-6f);
  std::vector<glm::vec4> black(10, glm::vec4(0.0f));
  EXPECT_EQ(autoExposure(black, pos, normal), 1.0f);
}

// Sectors 0 is the default for the occluders the renderer gathers (defaultSectors of what
// occluderCount counts), with shadows or without, kept when the settings change with 0 again; a
// negative count is an error.
TEST(Renderer, ChoosesTheDefaultSectorsFromWhatItGathers) {
  auto ctx = createTestContext();
  Scene s = floorUnderTube();
  // Enough boxes for more than the least default (72 sectors up to 6143 occluders).
  for (int i = 0; i < 6200; ++i) {
    const glm::vec3 c(-1.9f + 0.05f * float(i % 77), 0.1f + 0.01f * float(i / 77 % 9),
                      -1.9f + 0.3f * float(i / 693));
    Mesh box;
    const shapes::MeshData d = shapes::box(glm::vec3(0.01f));
    for (const glm::vec3& p : d.positions) box.positions.push_back(c + p);
    box.normals = d.normals;
    box.indices = d.indices;
    s.meshes.push_back(box);
  }
  const int expected = defaultSectors(occluderCount(s));
  ASSERT_GT(expected, 72);
  RenderSettings rs;
  rs.width = 32;
  rs.height = 24;
  rs.sectors = 0;
  for (const bool shadows : {true, false}) {
    rs.shadows = shadows;
    Renderer r(s, rs);
    EXPECT_EQ(r.settings().sectors, expected) << "shadows " << shadows;
    RenderSettings next = r.settings();
    next.sectors = 0;
    next.shadows = !shadows;
    r.setSettings(next);
    EXPECT_EQ(r.settings().sectors, expected) << "shadows " << shadows;
  }
  rs.sectors = -1;
  EXPECT_THROW(Renderer(s, rs), GpuError);
}

TEST(Renderer, FrameAgainstReferenceAndFinite) {
  auto ctx = createTestContext();
  const Scene s = floorUnderTube();
  RenderSettings rs;
  rs.width = 96;
  rs.height = 72;
  const Frame gpu = Renderer(s, rs).render();
  rs.reference = true;
  const Frame ref = Renderer(s, rs).render();
  float peakD = 0.0f, peakS = 0.0f;
  for (const auto& v : ref.diffuse) peakD = std::max(peakD, v.r);
  for (const auto& v : ref.specular) peakS = std::max(peakS, v.r);
  ASSERT_GT(peakD, 0.0f);
  ASSERT_GT(peakS, 0.0f);
  int covered = 0;
  for (std::size_t i = 0; i < gpu.diffuse.size(); ++i) {
    for (int c = 0; c < 4; ++c) {
      ASSERT_TRUE(std::isfinite(gpu.beauty[i][c]) && std::isfinite(gpu.normal[i][c]));
    }
    EXPECT_LT(std::abs(gpu.diffuse[i].r - ref.diffuse[i].r), peakD / 256) << i;
    EXPECT_LT(std::abs(gpu.specular[i].r - ref.specular[i].r), peakS / 256) << i;
    if (gpu.position[i].w > 0.0f) {
      ++covered;
      EXPECT_NEAR(glm::length(glm::vec3(gpu.normal[i])), 1.0f, 1e-4f);
    } else {
      EXPECT_EQ(gpu.normal[i], glm::vec4(0.0f));
    }
  }
  EXPECT_GT(covered, 100);
  EXPECT_EQ(gpu.rgba8.size(), std::size_t(96 * 72 * 4));
  EXPECT_GE(gpu.times.total, 0.0);
}

// The lighting pass is built for the occluder kinds a scene has (types.glsl): each mix of
// triangles, spheres and boxes, the program it gets, against the reference shading, whose
// visibility comes from shadow rays against the scene's own triangles and spheres.
// The floor under the tube with a tilted card (two triangles, not a solid) over it, and a
// sphere and a box where asked: occluders of each kind the lighting pass tests.
Scene floorWithOccluders(bool spheres, bool boxes) {
  Scene s = floorUnderTube();
  Mesh card;
  card.positions = {
      {-0.2f, 0.35f, 0.5f}, {0.4f, 0.45f, 0.5f}, {0.4f, 0.6f, 0.9f}, {-0.2f, 0.5f, 0.9f}};
  card.normals.assign(4, glm::vec3(0, 1, 0));
  card.indices = {0, 2, 1, 0, 3, 2};
  s.meshes.push_back(card);
  if (spheres) s.spheres.push_back({{-0.5f, 0.45f, -0.1f}, 0.15f, -1});
  if (boxes) {
    const shapes::MeshData box = shapes::box(glm::vec3(0.15f, 0.2f, 0.1f));
    Mesh m;
    for (const glm::vec3& p : box.positions)
      m.positions.push_back(p + glm::vec3(0.4f, 0.3f, -0.4f));
    m.normals = box.normals;
    m.indices = box.indices;
    s.meshes.push_back(m);
  }
  return s;
}

// Whether any cell of the scene's lights that a walk visits first lists anything (boxes,
// polygons long along the axis: core/light_buffer.h), so that the lighting pass walks them.
bool listsAnythingFirst(const Scene& s, int sectors) {
  LightBuffers buffers;
  buffers.occluders = gatherOccluders(s, &buffers.solids, /*boxes=*/true, /*quads=*/true);
  for (const LinearLight& l : s.linearLights) {
    if (listsAnythingFirst(buffers, appendLinearLightCells(buffers, l.a, l.b, sectors), sectors))
      return true;
  }
  return false;
}

TEST(Renderer, EachMixOfOccluderKindsMatchesTheReference) {
  auto ctx = createTestContext();
  // 0-3: a card long along the tube, with spheres (bit 0) and a box (bit 1); 4: a card short
  // along it and a floor that casts no shadow, so that no cell a walk visits first lists
  // anything and the program walks the others alone.
  for (int kinds = 0; kinds < 5; ++kinds) {
    const bool spheres = kinds & 1, boxes = kinds & 2;
    Scene s = floorWithOccluders(spheres, boxes);
    if (kinds == 4) {
      s.meshes[0].castsShadows = false;
      for (glm::vec3& p : s.meshes[1].positions) p.x = p.x < 0.0f ? 0.0f : 0.15f;
    }
    EXPECT_EQ(listsAnythingFirst(s, 72), kinds < 4) << kinds;
    RenderSettings rs;
    rs.width = 96;
    rs.height = 72;
    Renderer renderer(s, rs);
    const Frame gpu = renderer.render();
    EXPECT_EQ(renderer.lightBufferInfo().spheres, spheres ? 1u : 0u) << kinds;
    EXPECT_EQ(renderer.lightBufferInfo().boxes, boxes ? 1u : 0u) << kinds;
    rs.shadows = false;
    const Frame open = Renderer(s, rs).render();
    rs.shadows = true;
    rs.reference = true;
    const Frame ref = Renderer(s, rs).render();
    float peak = 0.0f;
    for (const auto& v : ref.diffuse) peak = std::max(peak, v.r);
    ASSERT_GT(peak, 0.0f);
    int shadowed = 0;
    for (std::size_t i = 0; i < gpu.diffuse.size(); ++i) {
      ASSERT_TRUE(std::isfinite(gpu.beauty[i].r)) << kinds << " " << i;
      EXPECT_LT(std::abs(gpu.diffuse[i].r - ref.diffuse[i].r), peak / 256) << kinds << " " << i;
      shadowed += open.diffuse[i].r - gpu.diffuse[i].r > peak / 20;
    }
    // The short card's shadow is the smaller (41 pixels when it came in).
    EXPECT_GT(shadowed, kinds < 4 ? 50 : 25) << "the occluders shadow the floor, kinds " << kinds;
  }
}

// A hall lit by a short tube: a 16 x 16 floor, a tube of length 1 at its middle, and tilted cards
// over the floor up to seven lengths beyond the tube's ends, where the light buffer's end slabs
// are wide (endSlabWidth: 2). Its cells and its record must agree on them: walked with the
// default width, cells built with this one miss occluders and the image is wrong.
Scene hallUnderShortTube() {
  Scene s = floorAndTube(8.0f, {-0.5f, 2.5f, 0.0f}, {0.5f, 2.5f, 0.0f});
  for (const float x : {-6.5f, -5.0f, -3.5f, -2.0f, 2.0f, 3.5f, 5.0f, 6.5f})
    for (const float z : {-1.5f, 0.0f, 1.5f}) {
      Mesh card;
      card.positions = {{x - 0.25f, 0.9f, z - 0.25f},
                        {x + 0.25f, 1.1f, z - 0.25f},
                        {x + 0.25f, 1.1f, z + 0.25f},
                        {x - 0.25f, 0.9f, z + 0.25f}};
      card.normals.assign(4, glm::vec3(0, 1, 0));
      card.indices = {0, 2, 1, 0, 3, 2};
      s.meshes.push_back(card);
    }
  completeScene(s);
  return s;
}

TEST(Renderer, WideEndSlabsOfAHallMatchTheReference) {
  auto ctx = createTestContext();
  const Scene s = hallUnderShortTube();
  const LinearLight& l = s.linearLights[0];
  ASSERT_EQ(endSlabWidth(gatherOccluders(s, nullptr, true, true), l.a, l.b), 2.0f);
  RenderSettings rs;
  rs.width = 96;
  rs.height = 72;
  rs.shadows = false;
  const Frame open = Renderer(s, rs).render();
  rs.shadows = true;
  rs.reference = true;
  const Frame ref = Renderer(s, rs).render();
  rs.reference = false;
  float peak = 0.0f;
  for (const auto& v : ref.diffuse) peak = std::max(peak, v.r);
  ASSERT_GT(peak, 0.0f);
  for (const int tileSize : {0, 4}) {  // each pixel's own cells, and the tiles' lists
    rs.tileSize = tileSize;
    const Frame gpu = Renderer(s, rs).render();
    int shadowed = 0;
    for (std::size_t i = 0; i < gpu.diffuse.size(); ++i) {
      ASSERT_TRUE(std::isfinite(gpu.beauty[i].r)) << i;
      EXPECT_LT(std::abs(gpu.diffuse[i].r - ref.diffuse[i].r), peak / 256)
          << "tile size " << tileSize << ", pixel " << i;
      shadowed += open.diffuse[i].r - gpu.diffuse[i].r > peak / 100;
    }
    // 59 pixels when it came in; with the record's width left at the default (the cells' 2),
    // the own cells' walk missed the cards' shadows (0 such pixels) and both walks were off.
    EXPECT_GT(shadowed, 40) << "the cards shadow the floor, tile size " << tileSize;
  }
}

// The scene of floorWithOccluders(true, true) scaled by s about the origin, framed anew.
Scene scaledOccluderScene(float s) {
  Scene scene = floorWithOccluders(true, true);
  for (Mesh& m : scene.meshes)
    for (glm::vec3& p : m.positions) p *= s;
  for (SphereOccluder& o : scene.spheres) {
    o.center *= s;
    o.radius *= s;
  }
  for (LinearLight& l : scene.linearLights) {
    l.a *= s;
    l.b *= s;
  }
  scene.cameras.clear();
  completeScene(scene);
  return scene;
}

// Light per unit length falls as 1 / distance: the scene scaled by s, the same intensities,
// shades s times darker, and otherwise alike, up to where its coordinates reach kMaxCoordinate
// (scene.h), the loaders' bound. Not far beyond it single precision is not enough: with
// coordinates at 20 times the bound the image is not the same (were it, the bound could grow).
TEST(Renderer, ShadesAlikeUpToTheCoordinateRange) {
  auto ctx = createTestContext();
  RenderSettings rs;
  rs.width = 96;
  rs.height = 72;
  rs.drawLights = false;
  const Frame unit = Renderer(scaledOccluderScene(1.0f), rs).render();
  float peak = 0.0f;
  for (const auto& v : unit.diffuse) peak = std::max(peak, v.r);
  ASSERT_GT(peak, 0.0f);
  auto differing = [&](float s) {
    const Scene scene = scaledOccluderScene(s);
    float reach = 0.0f;  // the largest |coordinate|
    for (const Mesh& m : scene.meshes)
      for (const glm::vec3& p : m.positions) reach = std::max(reach, glm::compMax(glm::abs(p)));
    EXPECT_LE(reach, float(20.0 * kMaxCoordinate));
    const Frame f = Renderer(scene, rs).render();
    int n = 0;
    for (std::size_t i = 0; i < f.diffuse.size(); ++i) {
      EXPECT_TRUE(std::isfinite(f.diffuse[i].r) && std::isfinite(f.specular[i].r)) << s;
      n += !(std::abs(f.diffuse[i].r * s - unit.diffuse[i].r) <= peak / 256 &&
             std::abs(f.specular[i].r * s - unit.specular[i].r) <= peak / 256);
    }
    return std::make_pair(n, reach);
  };
  // The floor's corners are the scene's farthest points, at 2 s.
  for (float s : {1e-3f, 1e3f, float(0.5 * kMaxCoordinate)}) {
    const auto [n, reach] = differing(s);
    EXPECT_EQ(n, 0) << "scale " << s << ", coordinates up to " << reach;
    if (s > 1e6f) {
      EXPECT_GE(reach, float(0.99 * kMaxCoordinate));  // the bound is reached
    }
  }
  // Coordinates up to 5e9 (measured) still give none, up to 1e10 17 pixels, up to 2e10 17: where
  // products of four distances pass float's largest value, on any IEEE single-precision device.
  EXPECT_GT(differing(float(10.0 * kMaxCoordinate)).first, 0);
}

// A small image at a fixed exposure: 70 x 45 is no multiple of a screen tile.
RenderSettings smallExposed() {
  RenderSettings rs;
  rs.width = 70;
  rs.height = 45;
  rs.exposure = 1.0f;
  return rs;
}

// The lighting pass with screen tiles' occluder lists (core/tile_lists.h) gives the image that
// each pixel walking its light's own cells gives, for any tile size, the image's edge tiles
// (70 x 45 is no multiple of a tile) included.
TEST(Renderer, TileListsShadeAsEachPixelsOwnCells) {
  auto ctx = createTestContext();
  const Scene s = floorWithOccluders(true, true);
  RenderSettings rs = smallExposed();
  rs.tileSize = 0;
  Renderer own(s, rs);
  const Frame walked = own.render();
  EXPECT_EQ(own.lightBufferInfo().tileEntries, 0u);
  float peak = 0.0f;
  for (const auto& v : walked.beauty) peak = std::max(peak, v.r);
  ASSERT_GT(peak, 0.0f);
  for (int tile : {1, 4, 16}) {
    rs.tileSize = tile;
    Renderer tiled(s, rs);
    const Frame f = tiled.render();
    EXPECT_GT(tiled.lightBufferInfo().tileEntries, 0u) << tile;
    ASSERT_EQ(f.beauty.size(), walked.beauty.size());
    float worst = 0.0f;
    for (std::size_t i = 0; i < f.beauty.size(); ++i)
      worst = std::max(worst, glm::length(f.beauty[i] - walked.beauty[i]));
    EXPECT_EQ(worst, 0.0f) << "tile size " << tile << " (peak " << peak << ")";
    EXPECT_EQ(f.overflowedPixels, walked.overflowedPixels) << tile;
  }
}

// The shadow data read through buffer textures (the default where the GL allows) and from the
// storage buffers give the same pixels, with tile lists and without.
TEST(Renderer, TexelBuffersShadeAsStorageBuffers) {
  auto ctx = createTestContext();
  const Scene s = floorWithOccluders(true, true);
  RenderSettings rs = smallExposed();
  for (int tile : {0, 4}) {
    rs.tileSize = tile;
    rs.texelBuffers = false;
    const Frame stored = Renderer(s, rs).render();
    rs.texelBuffers = true;
    const Frame texels = Renderer(s, rs).render();
    ASSERT_EQ(texels.beauty.size(), stored.beauty.size());
    float peak = 0.0f, worst = 0.0f;
    for (std::size_t i = 0; i < texels.beauty.size(); ++i) {
      peak = std::max(peak, stored.beauty[i].r);
      worst = std::max(worst, glm::length(texels.beauty[i] - stored.beauty[i]));
    }
    ASSERT_GT(peak, 0.0f) << tile;
    ASSERT_GT(stored.meanOccludersTested, 0.0) << tile;
    EXPECT_EQ(worst, 0.0f) << "tile size " << tile;
    EXPECT_EQ(texels.meanOccludersTested, stored.meanOccludersTested) << tile;
    // Changed in place (linea view's way), the setting takes effect: the same pixels again.
    rs.texelBuffers = false;
    Renderer changed(s, rs);
    rs.texelBuffers = true;
    changed.setSettings(rs);
    const Frame again = changed.render();
    ASSERT_EQ(again.beauty.size(), texels.beauty.size());
    for (std::size_t i = 0; i < again.beauty.size(); ++i)
      ASSERT_EQ(again.beauty[i], texels.beauty[i]) << "tile size " << tile << ", pixel " << i;
  }
}

// linea view changes the settings of one renderer while it runs; each change must give the
// frame a renderer made with those settings gives (same GL, so the same pixels).
TEST(Renderer, SettingsChangedInPlaceMatchAFreshRenderer) {
  auto ctx = createTestContext();
  Scene s = floorUnderTube();
  Mesh card;  // a card between the tube and the floor: a penumbra to get right
  card.positions = {{-0.4f, 0.5f, -0.4f}, {0.4f, 0.5f, -0.4f}, {0.4f, 0.5f, 0.4f}};
  card.normals.assign(3, glm::vec3(0, 1, 0));
  card.indices = {0, 2, 1};
  s.meshes.push_back(card);
  Material shiny = s.materials[0];
  shiny.shininess = 300.0f;  // two shininess values: two Chebyshev slots to rebuild
  s.materials.push_back(shiny);
  s.meshes.back().material = 1;
  RenderSettings base;
  base.width = 64;
  base.height = 48;
  base.exposure = 1.0f;
  Renderer changed(s, base);
  std::vector<std::pair<const char*, RenderSettings>> steps;
  RenderSettings r = base;
  r.sectors = 5;
  steps.emplace_back("sectors 5", r);
  r.pointsPerLight = 6;
  steps.emplace_back("points:6", r);
  r.shadows = false;
  steps.emplace_back("no shadows", r);
  r.shadows = true;
  r.pointsPerLight = 0;
  r.cheb.degree = 3;
  r.cheb.eps = 0.01;
  steps.emplace_back("degree 3", r);
  r.width = 40;
  r.height = 30;
  steps.emplace_back("40x30", r);
  r.tileSize = 0;
  steps.emplace_back("no tile lists", r);
  r.tileSize = 16;
  steps.emplace_back("16-pixel tiles", r);
  steps.emplace_back("back to the start", base);
  for (const auto& [what, settings] : steps) {
    changed.setSettings(settings);
    const Frame a = changed.render();
    const Frame b = Renderer(s, settings).render();
    ASSERT_EQ(a.width, settings.width) << what;
    ASSERT_EQ(a.beauty.size(), b.beauty.size()) << what;
    float worst = 0.0f;
    for (std::size_t i = 0; i < a.beauty.size(); ++i)
      worst = std::max(worst, glm::length(a.beauty[i] - b.beauty[i]));
    EXPECT_EQ(worst, 0.0f) << what;
    EXPECT_EQ(a.rgba8, b.rgba8) << what;
    EXPECT_EQ(changed.lightBufferInfo().entries, Renderer(s, settings).lightBufferInfo().entries)
        << what;
  }
  // (0 sectors is the scene's default: ChoosesTheDefaultSectorsFromWhatItGathers.)
  EXPECT_THROW(changed.setSettings([&] {
    RenderSettings bad = base;
    bad.sectors = -1;
    return bad;
  }()),
               GpuError);
}

// A camera set on the renderer renders as the same camera given in the scene.
TEST(Renderer, SetCameraMatchesASceneCamera) {
  auto ctx = createTestContext();
  Scene s = floorUnderTube();
  const Camera other =
      lookAtCamera(glm::dvec3(1.5, 2.0, 2.5), glm::dvec3(0.0), glm::dvec3(0, 1, 0), 0.9f);
  RenderSettings rs;
  rs.width = 48;
  rs.height = 36;
  rs.exposure = 1.0f;
  Renderer moved(s, rs);
  const Frame before = moved.render();
  moved.setCamera(other);
  const Frame a = moved.render();
  s.cameras.insert(s.cameras.begin(), other);
  const Frame b = Renderer(s, rs).render();
  EXPECT_EQ(a.rgba8, b.rgba8);
  EXPECT_NE(a.rgba8, before.rgba8);
}

// The lighting pass runs in tiles (256 pixels square): at a size crossing tile edges both ways
// every covered pixel of the lit floor is shaded, and the picture is the one the same renderer
// gives with the AOVs written too (which only adds outputs), pixel for pixel.
TEST(Renderer, TiledLightingCoversEveryPixelAndAovsChangeNothing) {
  auto ctx = createTestContext();
  Scene s = floorUnderTube();
  s.cameras.insert(s.cameras.begin(), lookAtCamera(glm::dvec3(0.0, 3.0, 0.01), glm::dvec3(0.0),
                                                   glm::dvec3(0, 1, 0), 1.2f));
  RenderSettings rs;
  rs.width = 300;
  rs.height = 270;
  rs.exposure = 1.0f;
  rs.aovOutputs = false;
  Renderer r(s, rs);
  const Frame lean = r.render();
  EXPECT_TRUE(lean.diffuse.empty());
  EXPECT_TRUE(lean.specular.empty());
  int covered = 0;
  for (std::size_t i = 0; i < lean.beauty.size(); ++i) {
    if (lean.position[i].w == 0.0f) continue;
    ++covered;
    ASSERT_GT(lean.beauty[i].g, 0.0f) << "pixel " << i % 300 << ", " << i / 300 << " not shaded";
  }
  EXPECT_GT(covered, 300 * 270 / 2);
  rs.aovOutputs = true;
  r.setSettings(rs);
  const Frame full = r.render();
  ASSERT_EQ(full.diffuse.size(), full.beauty.size());
  EXPECT_EQ(full.beauty, lean.beauty);
  EXPECT_EQ(full.rgba8, lean.rgba8);
  EXPECT_EQ(full.occludersTested, lean.occludersTested);
}

// Emission beyond the half-float range of its target (65504) stays finite: it saturates to
// white instead of becoming Inf in the target and NaN in the tonemap.
TEST(Renderer, EmissionBeyondHalfFloatStaysFiniteAndWhite) {
  auto ctx = createTestContext();
  Scene s = floorUnderTube();
  s.materials[0].emission = glm::vec3(1e6f, 1e30f, 7e4f);
  RenderSettings rs;
  rs.width = 32;
  rs.height = 24;
  rs.exposure = 1.0f;
  const Frame f = Renderer(s, rs).render();
  int covered = 0;
  for (std::size_t i = 0; i < f.beauty.size(); ++i) {
    if (f.position[i].w == 0.0f) continue;
    ++covered;
    for (int c = 0; c < 3; ++c) {
      ASSERT_TRUE(std::isfinite(f.beauty[i][c])) << i;
      EXPECT_EQ(f.rgba8[4 * i + std::size_t(c)], 255) << i;
    }
  }
  EXPECT_GT(covered, 0);
}

// draw() reads a frame's GPU times two draws later; finishDraws() gives the rest, oldest first.
TEST(Renderer, DrawReturnsGpuTimesTwoFramesLater) {
  auto ctx = createTestContext();
  const Scene s = floorUnderTube();
  RenderSettings rs;
  rs.width = 32;
  rs.height = 24;
  Renderer r(s, rs);
  for (std::int64_t k = 0; k < 5; ++k) {
    const FrameTimes t = r.draw(1.0f);
    EXPECT_EQ(t.serial, k);
    EXPECT_EQ(t.gpuSerial, k >= 2 ? k - 2 : -1);
    if (k >= 2) {
      EXPECT_GT(t.lighting, 0.0);
    }
  }
  const std::vector<FrameTimes> rest = r.finishDraws();
  ASSERT_EQ(rest.size(), 2u);
  EXPECT_EQ(rest[0].gpuSerial, 3);
  EXPECT_EQ(rest[1].gpuSerial, 4);
  EXPECT_GT(rest[1].lighting, 0.0);
  EXPECT_TRUE(r.finishDraws().empty());
}

// Moving lights refill the storage buffers in place; the frame is a fresh renderer's.
TEST(Renderer, MovedLightsMatchAFreshRenderer) {
  auto ctx = createTestContext();
  Scene s = floorUnderTube();
  Mesh card;  // an occluder, so that the light buffers hold cells to rebuild
  card.positions = {{-0.4f, 0.5f, -0.4f}, {0.4f, 0.5f, -0.4f}, {0.4f, 0.5f, 0.4f}};
  card.normals.assign(3, glm::vec3(0, 1, 0));
  card.indices = {0, 2, 1};
  s.meshes.push_back(card);
  RenderSettings rs;
  rs.width = 48;
  rs.height = 36;
  rs.exposure = 1.0f;
  Renderer moving(s, rs);
  std::vector<LinearLight> lights = s.linearLights;
  for (int step = 0; step < 3; ++step) {
    lights[0].a.x += 0.3f;  // the cells change with it (more, fewer)
    lights[0].b.z -= 0.2f * float(step);
    moving.setLinearLights(lights);
    Scene moved = s;
    moved.linearLights = lights;
    const Frame a = moving.render();
    const Frame b = Renderer(moved, rs).render();
    EXPECT_EQ(a.rgba8, b.rgba8) << "step " << step;
    EXPECT_EQ(a.beauty, b.beauty) << "step " << step;
  }
}

}  // namespace
}  // namespace linea::gpu
