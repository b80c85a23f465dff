// tools/shader-stats.sh: the lighting pass compiled offline for AMD RDNA2 by Mesa RADV's ACO
// (no GPU needed) reports numbers that parse, no scratch, and stays within the issue's
// instruction budget and today's register count. Skipped, saying why, where glslang-tools,
// mesa-vulkan-drivers or libvulkan-dev are missing.
#include <map>
#include <sstream>

#include "cli_support.h"

namespace {

using namespace clitest;

struct Stats {
  int vgprs = -1, sgprs = -1, scratch = -1, waves = -1, instructions = -1;
};

TEST(ShaderStats, LightingPassOnRdna2) {
  TempDir dir;
  const fs::path out = dir.path() / "stats.txt";
  const fs::path err = dir.path() / "stats.err";
  const std::string cmd =
      "bash " + shellQuote(std::string(LINEA_SOURCE_DIR) + "/tools/shader-stats.sh") +
      " --family navi21 --program lighting-shadowed --program lighting-shadowed-boxes "
      "--program lighting-shadowed-tiles --program lighting-shadowed-quads "
      "--program gbuffer >" +
      shellQuote(out.string()) + " 2>" + shellQuote(err.string());
  const int raw = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(raw)) << cmd;
  const int status = WEXITSTATUS(raw);
  if (status == 3) GTEST_SKIP() << "shader-stats.sh cannot run here: " << readText(err);
  ASSERT_EQ(status, 0) << cmd << "\n" << readText(err);

  std::map<std::string, Stats> byProgram;
  std::istringstream lines(readText(out));
  std::string line;
  std::getline(lines, line);  // the header
  ASSERT_NE(line.find("VGPRs"), std::string::npos) << line;
  while (std::getline(lines, line)) {
    std::istringstream fields(line);
    std::string program, family, stage;
    Stats s;
    fields >> program >> family >> stage >> s.vgprs >> s.sgprs >> s.scratch >> s.waves >>
        s.instructions;
    ASSERT_FALSE(fields.fail()) << "unparsable line: " << line;
    EXPECT_EQ(family, "navi21") << line;
    EXPECT_EQ(stage, "fragment") << line;
    EXPECT_GT(s.vgprs, 0) << line;
    EXPECT_LE(s.vgprs, 256) << line;
    EXPECT_GT(s.sgprs, 0) << line;
    EXPECT_GE(s.waves, 1) << line;
    EXPECT_LE(s.waves, 32) << line;
    EXPECT_GT(s.instructions, 0) << line;
    EXPECT_EQ(s.scratch, 0) << "spilled to scratch memory: " << line;
    byProgram[program] = s;
  }
  ASSERT_EQ(byProgram.count("lighting-shadowed"), 1u) << readText(out);
  ASSERT_EQ(byProgram.count("lighting-shadowed-quads"), 1u) << readText(out);
  ASSERT_EQ(byProgram.count("lighting-shadowed-boxes"), 1u) << readText(out);
  ASSERT_EQ(byProgram.count("lighting-shadowed-tiles"), 1u) << readText(out);
  ASSERT_EQ(byProgram.count("gbuffer"), 1u) << readText(out);
  const Stats& lighting = byProgram["lighting-shadowed"];
  // Issue 15: at most 80 VGPRs and 3500 instructions (120 and 5047 before the lean shader), so
  // that 12 waves share a SIMD.
  EXPECT_LE(lighting.instructions, 3500);
  EXPECT_LE(lighting.vgprs, 80);
  EXPECT_GE(lighting.waves, 12);
  // A scene with boxes (issue 12: one occluder each, walked in cells of their own) gets the
  // program that walks them: within the same instruction budget; 120 VGPRs when it landed, 88
  // since the light's axis comes from its record and a box face's corners are not carried from
  // one step of the walk to the next. The screen tiles' walk (linea render's default on a
  // software rasteriser): 112 when it landed, 88 since.
  const Stats& boxes = byProgram["lighting-shadowed-boxes"];
  EXPECT_LE(boxes.instructions, 3500);
  EXPECT_LE(boxes.vgprs, 88);
  const Stats& tiles = byProgram["lighting-shadowed-tiles"];
  EXPECT_LE(tiles.instructions, 3500);
  EXPECT_LE(tiles.vgprs, 88);
  // A scene with quads (pairs of a mesh's triangles, one test each): the quad test holds a
  // fourth corner in the light plane (three registers more at its peak), 88 VGPRs and 10 waves
  // since they landed (the boxes' program's), where a quad saves one of two tests.
  const Stats& quads = byProgram["lighting-shadowed-quads"];
  EXPECT_LE(quads.instructions, 3500);
  EXPECT_LE(quads.vgprs, 88);
  EXPECT_GE(quads.waves, 10);
}

}  // namespace
