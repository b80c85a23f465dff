// Replays every input the fuzzers once broke the loaders with (tests/fuzz/regressions/): each
// must load or fail with a SceneError, and a loaded scene must pass the fuzzers' own checks
// (fuzz::sceneProblem: positions within the coordinate range, valid indices, finite numbers).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>

#include "fuzz/fuzz_support.h"
#include "scene/gltf_loader.h"
#include "scene/nff_loader.h"

namespace linea {
namespace {

namespace fs = std::filesystem;

void replay(const fs::path& dir, Scene (*load)(const std::string&)) {
  if (!fs::exists(dir)) return;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (!entry.is_regular_file() || entry.path().extension() == ".md") continue;
    SCOPED_TRACE(entry.path().string());
    try {
      EXPECT_EQ(fuzz::sceneProblem(load(entry.path().string())), "");
    } catch (const SceneError& e) {
      EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);
    }
  }
}

Scene loadNffOnly(const std::string& path) {
  return loadNff(path);
}

TEST(FuzzRegressions, GltfInputsFailCleanly) {
  replay(fs::path(LINEA_SOURCE_DIR) / "tests/fuzz/regressions/gltf", &loadGltf);
}

TEST(FuzzRegressions, NffInputsFailCleanly) {
  replay(fs::path(LINEA_SOURCE_DIR) / "tests/fuzz/regressions/nff", &loadNffOnly);
}

// The checks can fail: each kind of problem they name is found.
TEST(FuzzRegressions, TheChecksFindWhatTheyName) {
  Scene s;
  s.materials.push_back(Material{});
  Mesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  m.normals.assign(3, glm::vec3(0, 0, 1));
  m.indices = {0, 1, 2};
  s.meshes.push_back(m);
  s.linearLights.push_back(LinearLight{});
  s.cameras.push_back(Camera{});
  EXPECT_EQ(fuzz::sceneProblem(s), "");
  const float inf = std::numeric_limits<float>::infinity();
  auto broken = [&](auto change) {
    Scene t = s;
    change(t);
    return fuzz::sceneProblem(t);
  };
  EXPECT_NE(broken([](Scene& t) { t.meshes[0].positions[1].x = 2e9f; }), "");
  EXPECT_NE(broken([](Scene& t) { t.meshes[0].indices[2] = 3; }), "");
  EXPECT_NE(broken([](Scene& t) { t.meshes[0].normals[0] = glm::vec3(0.0f); }), "");
  EXPECT_NE(broken([&](Scene& t) { t.materials[0].emission.x = inf; }), "");
  EXPECT_NE(broken([&](Scene& t) { t.linearLights[0].intensity.y = inf; }), "");
  EXPECT_NE(broken([](Scene& t) { t.spheres.push_back({{0, 0, 0}, 0.0f, -1}); }), "");
  EXPECT_NE(broken([](Scene& t) { t.cameras[0].yfov = 0.0f; }), "");
  EXPECT_NE(broken([&](Scene& t) { t.cameras[0].zfar = inf; }), "");
}

// The checks hold for the scenes linea ships and the Khronos samples: what they ask is what a
// loader gives a well-formed file.
TEST(FuzzRegressions, ShippedScenesAndSamplesPassTheChecks) {
  int loaded = 0;
  for (const fs::path& dir : {fs::path(LINEA_SOURCE_DIR) / "models",
                              fs::path(LINEA_SOURCE_DIR) / "../shared/gltf-samples"}) {
    if (!fs::exists(dir)) continue;
    for (const auto& entry : fs::directory_iterator(dir)) {
      if (entry.path().extension() != ".gltf") continue;
      SCOPED_TRACE(entry.path().string());
      EXPECT_EQ(fuzz::sceneProblem(loadGltf(entry.path().string())), "");
      ++loaded;
    }
  }
  EXPECT_GE(loaded, 15);
}

}  // namespace
}  // namespace linea
