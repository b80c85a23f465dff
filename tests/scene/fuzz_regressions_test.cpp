// Replays every input the fuzzers once broke the loaders with (tests/fuzz/regressions/): each
// must load or fail with a SceneError, and a loaded scene must hold only finite positions and
// valid indices.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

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
      const Scene s = load(entry.path().string());
      for (const Mesh& m : s.meshes) {
        for (const glm::vec3& p : m.positions)
          ASSERT_TRUE(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z));
        for (std::uint32_t i : m.indices) ASSERT_LT(i, m.positions.size());
      }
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

}  // namespace
}  // namespace linea
