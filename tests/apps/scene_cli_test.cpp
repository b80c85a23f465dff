// `linea scene` and NFF input end to end: what is written, exit statuses and messages.
#include "apps/cli_support.h"

namespace clitest {
namespace {

TEST(SceneCli, WritesAScene_TheSameBytesTwice) {
  TempDir dir;
  const fs::path a = dir.path() / "a.gltf", b = dir.path() / "b.gltf";
  ASSERT_EQ(runLinea({"scene", "tetrahedron", "--level", "3", "-o", a.string()}, dir.path()).status,
            0);
  ASSERT_EQ(runLinea({"scene", "tetrahedron", "--level", "3", "-o", b.string()}, dir.path()).status,
            0);
  EXPECT_EQ(readText(a), readText(b));
  EXPECT_NE(readText(a).find("LINEA_lights_linear"), std::string::npos);
  const RunResult r = runLinea(
      {"render", a.string(), "-o", (dir.path() / "t.png").string(), "--size", "64x48"}, dir.path());
  EXPECT_EQ(r.status, 0) << describe(r);
}

TEST(SceneCli, ListAndHelp) {
  TempDir dir;
  const RunResult list = runLinea({"scene", "--list"}, dir.path());
  ASSERT_EQ(list.status, 0);
  for (const char* name :
       {"plate1", "plate2", "table1-square", "table1-cube", "table1-sphere", "table1-disk",
        "table1-patch", "cafeteria", "desk", "library", "sphereflake", "tetrahedron"})
    EXPECT_NE(list.out.find(std::string(name) + "\n"), std::string::npos) << name;
  const RunResult help = runLinea({"scene", "--help"}, dir.path());
  EXPECT_EQ(help.status, 0);
  EXPECT_NE(help.out.find("usage: linea scene"), std::string::npos);
}

TEST(SceneCli, UsageErrorsExitWith2AndWriteNothing) {
  TempDir dir;
  const fs::path out = dir.path() / "x.gltf";
  const std::vector<std::vector<std::string>> bad = {
      {"scene"},
      {"scene", "no-such-scene", "-o", out.string()},
      {"scene", "desk", "--level", "2", "-o", out.string()},
      {"scene", "tetrahedron", "--level", "99", "-o", out.string()},
      {"scene", "tetrahedron", "--level", "x", "-o", out.string()},
      {"scene", "desk", "--bogus"},
  };
  for (const auto& args : bad) {
    const RunResult r = runLinea(args, dir.path());
    EXPECT_EQ(r.status, 2) << describe(r);
    EXPECT_EQ(lines(r.err).size(), 1u) << describe(r);
    EXPECT_NE(r.err.find("linea: error:"), std::string::npos) << describe(r);
  }
  EXPECT_FALSE(fs::exists(out));
}

TEST(NffCli, RendersAnSpdFileWithAnAddedTube) {
  TempDir dir;
  const fs::path png = dir.path() / "tetra.png";
  const RunResult r =
      runLinea({"render", kShared + "/spd/tetra_sf6.nff", "-o", png.string(), "--size", "80x60",
                "--add-light=-1.5,2.5,-0.5:1.5,2.8,0.5:1", "--json"},
               dir.path());
  ASSERT_EQ(r.status, 0) << describe(r);
  const json j = json::parse(r.out);
  EXPECT_EQ(j["shadows"]["occluder_triangles"], 4096);
  EXPECT_TRUE(fs::exists(png));
}

TEST(NffCli, BrokenNffNamesFileAndLine) {
  TempDir dir;
  const fs::path nff = dir.path() / "bad.nff";
  writeText(nff, "p 3\n0 0 0\n1 0 0\n0 1 zero\n");
  const fs::path png = dir.path() / "bad.png";
  const RunResult r = runLinea({"render", nff.string(), "-o", png.string()}, dir.path());
  EXPECT_EQ(r.status, 2) << describe(r);
  ASSERT_EQ(lines(r.err).size(), 1u) << describe(r);
  EXPECT_NE(r.err.find(nff.string() + ": line 4: expected a number"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(png));
}

TEST(CameraCli, LookFromOptionsAreChecked) {
  TempDir dir;
  const std::string scene = std::string(LINEA_SOURCE_DIR) + "/models/plate2.gltf";
  const std::vector<std::vector<std::string>> bad = {
      {"--look-from", "0,1,5"},
      {"--look-at", "0,0,0"},
      {"--look-from", "0,1,5", "--look-at", "0,1,5"},
      {"--look-from", "0,5,0", "--look-at", "0,0,0"},
      {"--look-from", "0,1,5", "--look-at", "0,0,0", "--fov", "180"},
      {"--fov", "40"},
  };
  for (const auto& extra : bad) {
    std::vector<std::string> args = {"render", scene, "-o", (dir.path() / "x.png").string()};
    args.insert(args.end(), extra.begin(), extra.end());
    const RunResult r = runLinea(args, dir.path());
    EXPECT_EQ(r.status, 2) << describe(r);
  }
  const RunResult ok = runLinea({"render", scene, "-o", (dir.path() / "y.png").string(), "--size",
                                 "64x48", "--look-from=4,3,6", "--look-at=0,1,0", "--fov=50"},
                                dir.path());
  EXPECT_EQ(ok.status, 0) << describe(ok);
}

}  // namespace
}  // namespace clitest
