// `linea bench` end to end at a tiny size: it writes well-formed results (JSON, CSV, a report
// with its tables and goals) and rejects bad options. No timing is asserted: speed lives in the
// bench's own report.
#include "apps/cli_support.h"

namespace clitest {
namespace {

TEST(BenchCli, WritesResultsReportAndPlotData) {
  TempDir dir;
  const fs::path out = dir.path() / "bench";
  // A scene left by an earlier run (of another generator) is made afresh, not measured.
  fs::create_directories(out / "scenes");
  writeText(out / "scenes" / "cafeteria.gltf",
            readText(fs::path(LINEA_SOURCE_DIR) / "models" / "default.gltf"));
  const RunResult r = runLinea({"bench", "--suites", "table2,table3,cafeteria", "--size", "48x36",
                                "--frames", "1", "-o", out.string()},
                               dir.path());
  ASSERT_EQ(r.status, 0) << describe(r);
  const RunResult fresh =
      runLinea({"scene", "cafeteria", "-o", (dir.path() / "fresh.gltf").string()}, dir.path());
  ASSERT_EQ(fresh.status, 0) << describe(fresh);
  EXPECT_EQ(readText(out / "scenes" / "cafeteria.gltf"), readText(dir.path() / "fresh.gltf"));
  const json j = json::parse(readText(out / "results.json"));
  EXPECT_TRUE(j.contains("machine"));
  EXPECT_FALSE(j["machine"]["gl_renderer"].get<std::string>().empty());
  EXPECT_EQ(j["machine"]["resolution"], "48x36");
  ASSERT_TRUE(j["table3"].is_array());
  EXPECT_EQ(j["table3"].size(), 14u);  // 7 sector counts, 2 scenes
  for (const auto& row : j["table3"]) {
    EXPECT_GT(row["lighting_ms"].get<double>(), 0.0);
    EXPECT_GE(row["occluders_tested"].get<double>(), 0.0);
  }
  // More sectors never test more occluders (machine-independent).
  for (std::size_t i = 1; i < 7; ++i)
    EXPECT_LE(j["table3"][i]["occluders_tested"].get<double>(),
              j["table3"][i - 1]["occluders_tested"].get<double>() * 1.0001);
  ASSERT_TRUE(j["table2"].is_array());
  EXPECT_GT(j["cafeteria"]["rebuild_12_buffers_ms"].get<double>(), 0.0);
  ASSERT_TRUE(j["goals"].is_array());
  EXPECT_GE(j["goals"].size(), 3u);
  const std::string csv = readText(out / "results.csv");
  EXPECT_EQ(csv.rfind("suite,scene,variant,parameter,metric,value\n", 0), 0u);
  EXPECT_GT(lines(csv).size(), 20u);
  const std::string md = readText(out / "report.md");
  for (const char* part : {"## Goals", "## Table III", "## Table II", "## The cafeteria frame"})
    EXPECT_NE(md.find(part), std::string::npos) << part;
  EXPECT_TRUE(fs::exists(out / "plots" / "table3_sectors.dat"));
  EXPECT_TRUE(fs::exists(out / "plots" / "table2_grid.dat"));
}

TEST(BenchCli, BadOptionsExitWith2) {
  TempDir dir;
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"bench", "--suites", "table9"},
        std::vector<std::string>{"bench", "--size", "0x0"},
        std::vector<std::string>{"bench", "--frames", "x"},
        std::vector<std::string>{"bench", "--bogus"}}) {
    const RunResult r = runLinea(args, dir.path());
    EXPECT_EQ(r.status, 2) << describe(r);
    EXPECT_EQ(lines(r.err).size(), 1u) << describe(r);
  }
}

}  // namespace
}  // namespace clitest
