// The headless backends: `--backend egl` renders what `--backend osmesa` renders (on a machine
// without a GPU both are Mesa's llvmpipe), LINEA_BACKEND chooses the default, --device and
// --list-devices, a linea without OSMesa renders through EGL, and a bad backend is bad input.
#include "apps/cli_support.h"

namespace clitest {
namespace {

const std::string kPlate = std::string(LINEA_SOURCE_DIR) + "/models/plate2.gltf";

TEST(BackendCli, EglMatchesOsmesa) {
  if (!LINEA_TEST_HAVE_OSMESA) GTEST_SKIP() << "this linea is built without OSMesa";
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

// A render's --json platform with LINEA_BACKEND set to `backend` ("" unsets it).
RunResult renderWithBackendEnv(const TempDir& dir, const std::string& backend,
                               const std::vector<std::string>& extra = {}) {
  std::vector<std::string> args = {"render", kPlate,  "-o",    (dir.path() / "x.png").string(),
                                   "--size", "32x24", "--json"};
  args.insert(args.end(), extra.begin(), extra.end());
  const std::string env =
      backend.empty() ? "env -u LINEA_BACKEND" : "env LINEA_BACKEND=" + shellQuote(backend);
  return runLinea(args, dir.path(), {}, env);
}

std::string platformOf(const RunResult& r) {
  return json::parse(r.out)["platform"].get<std::string>();
}

TEST(BackendCli, LineaBackendChoosesTheDefaultAndTheWroteLineSaysWhich) {
  TempDir dir;
  const RunResult plain = renderWithBackendEnv(dir, "");
  ASSERT_EQ(plain.status, 0) << describe(plain);
  // Without LINEA_BACKEND: OSMesa where linea has it, else EGL.
  EXPECT_EQ(platformOf(plain).rfind(LINEA_TEST_HAVE_OSMESA ? "OSMesa" : "EGL", 0), 0u)
      << platformOf(plain);
  const json j = json::parse(plain.out);
  EXPECT_NE(plain.err.find(j["renderer"].get<std::string>() + " through " + platformOf(plain)),
            std::string::npos)
      << plain.err;
  const RunResult egl = renderWithBackendEnv(dir, "egl");
  if (egl.status == 1 && egl.err.find("EGL") != std::string::npos)
    GTEST_SKIP() << "no EGL display on this machine: " << egl.err;
  ASSERT_EQ(egl.status, 0) << describe(egl);
  EXPECT_EQ(platformOf(egl).rfind("EGL", 0), 0u) << platformOf(egl);
  // --backend wins over the variable.
  if (LINEA_TEST_HAVE_OSMESA) {
    const RunResult o = renderWithBackendEnv(dir, "egl", {"--backend", "osmesa"});
    ASSERT_EQ(o.status, 0) << describe(o);
    EXPECT_EQ(platformOf(o), "OSMesa");
  }
}

TEST(BackendCli, BadBackendChoicesAreBadInput) {
  TempDir dir;
  struct Case {
    std::string label, env;
    std::vector<std::string> args;
    std::string mustName;
  };
  std::vector<Case> cases = {
      {"LINEA_BACKEND=vulkan", "vulkan", {}, "LINEA_BACKEND"},
      {"--device past the end", "", {"--device", "1023"}, "--device 1023"},
      {"--device with osmesa", "", {"--device", "0", "--backend", "osmesa"}, "--device"},
      {"--device not a number", "", {"--device", "gpu"}, "--device"},
  };
  if (!LINEA_TEST_HAVE_OSMESA)
    cases.push_back({"--backend osmesa without OSMesa", "", {"--backend", "osmesa"}, "OSMesa"});
  for (const Case& c : cases) {
    SCOPED_TRACE(c.label);
    const RunResult r = renderWithBackendEnv(dir, c.env, c.args);
    EXPECT_EQ(r.status, 2) << describe(r);
    const auto errLines = lines(r.err);
    ASSERT_EQ(errLines.size(), 1u) << describe(r);
    EXPECT_EQ(errLines[0].rfind("linea: error: ", 0), 0u) << errLines[0];
    EXPECT_NE(errLines[0].find(c.mustName), std::string::npos) << errLines[0];
    EXPECT_TRUE(r.out.empty()) << describe(r);
    EXPECT_FALSE(fs::exists(dir.path() / "x.png"));
  }
}

TEST(BackendCli, ListDevicesNamesEachDeviceAndTheChoice) {
  TempDir dir;
  const RunResult r = runLinea({"render", "--list-devices"}, dir.path());
  if (r.status == 1 && r.err.find("EGL") != std::string::npos)
    GTEST_SKIP() << "no EGL on this machine: " << r.err;
  ASSERT_EQ(r.status, 0) << describe(r);
  std::printf("%s", r.out.c_str());
  if (r.out.find("EGL lists no devices") != std::string::npos) return;
  EXPECT_EQ(r.out.rfind("device 0: ", 0), 0u) << r.out;
  EXPECT_NE(r.out.find("extensions:"), std::string::npos) << r.out;
  const auto choice = r.out.find("[linea's choice without --device]");
  if (choice == std::string::npos) {
    EXPECT_NE(r.out.find("no device gives OpenGL 4.5 core"), std::string::npos) << r.out;
    return;
  }
  // The device marked as the choice is the one a render without --device takes.
  const auto head = r.out.rfind("device ", choice);
  const std::string index = r.out.substr(head + 7, r.out.find(':', head) - head - 7);
  const RunResult egl = renderWithBackendEnv(dir, "egl");
  ASSERT_EQ(egl.status, 0) << describe(egl);
  EXPECT_EQ(platformOf(egl).rfind("EGL device " + index + " ", 0), 0u) << platformOf(egl);
  const RunResult chosen = renderWithBackendEnv(dir, "", {"--device", index});
  ASSERT_EQ(chosen.status, 0) << describe(chosen);
  EXPECT_EQ(platformOf(chosen), platformOf(egl));
}

}  // namespace
}  // namespace clitest
