// The second headless backend: `--backend egl` renders what `--backend osmesa` renders (on a
// machine without a GPU both are Mesa's llvmpipe), and a bad backend is a usage error.
#include "apps/cli_support.h"

namespace clitest {
namespace {

TEST(BackendCli, EglMatchesOsmesa) {
  TempDir dir;
  const std::string scene = std::string(LINEA_SOURCE_DIR) + "/models/plate2.gltf";
  const fs::path egl = dir.path() / "egl", osmesa = dir.path() / "osmesa";
  const RunResult r = runLinea({"render", scene, "-o", (dir.path() / "egl.png").string(), "--size",
                                "96x72", "--backend", "egl", "--aov", egl.string(), "--json"},
                               dir.path());
  if (r.status == 1 && r.err.find("EGL") != std::string::npos)
    GTEST_SKIP() << "no EGL display on this machine: " << r.err;
  ASSERT_EQ(r.status, 0) << describe(r);
  const json j = json::parse(r.out);
  EXPECT_EQ(j["platform"].get<std::string>().rfind("EGL", 0), 0u) << j["platform"];
  const RunResult o = runLinea({"render", scene, "-o", (dir.path() / "osmesa.png").string(),
                                "--size", "96x72", "--backend", "osmesa", "--aov", osmesa.string()},
                               dir.path());
  ASSERT_EQ(o.status, 0) << describe(o);
  const Aovs a = readAovs(egl), b = readAovs(osmesa);
  const double peak = peakOf(b.beauty);
  const ErrorStats e = errorIn256ths(a.beauty, b.beauty, peak);
  // Another platform may round differently, but it is the same renderer: far under 1/256.
  EXPECT_LT(e.max256, 0.5) << "EGL and OSMesa beauty differ by " << e.max256 << "/256";
}

TEST(BackendCli, UnknownBackendIsAUsageError) {
  TempDir dir;
  const RunResult r = runLinea({"render", std::string(LINEA_SOURCE_DIR) + "/models/plate2.gltf",
                                "-o", (dir.path() / "x.png").string(), "--backend", "vulkan"},
                               dir.path());
  EXPECT_EQ(r.status, 2) << describe(r);
  EXPECT_NE(r.err.find("--backend"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir.path() / "x.png"));
}

}  // namespace
}  // namespace clitest
