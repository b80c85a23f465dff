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
      "--program lighting-shadowed-groups --program lighting-shadowed-groups-first "
      "--program lighting-shadowed-tiles-groups "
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
  // Each program's limits: instructions, VGPRs, and the waves that share a SIMD (-1: any).
  const auto within = [&](const std::string& name, int vgprs, int waves) {
    ASSERT_EQ(byProgram.count(name), 1u) << name << ":\n" << readText(out);
    const Stats& s = byProgram[name];
    EXPECT_LE(s.instructions, 3500) << name;
    EXPECT_LE(s.vgprs, vgprs) << name;
    if (waves > 0) {
      EXPECT_GE(s.waves, waves) << name;
    }
  };
  ASSERT_EQ(byProgram.count("gbuffer"), 1u) << readText(out);
  // Issue 15: at most 80 VGPRs and 3500 instructions (120 and 5047 before the lean shader), so
  // that 12 waves share a SIMD.
  within("lighting-shadowed", 80, 12);
  // A scene with boxes (issue 12: one occluder each, walked in cells of their own) gets the
  // program that walks them: within the same instruction budget; 120 VGPRs when it landed, 88
  // since the light's axis comes from its record and a box face's corners are not carried from
  // one step of the walk to the next. The screen tiles' walk (linea render's default on a
  // software rasteriser): 112 when it landed, 88 since. The boxes' program holds the sector's
  // bins of the fragment through its walk (outsideSectorArc, light_buffer.glsl) at 96 VGPRs, 10
  // waves as at 88.
  within("lighting-shadowed-boxes", 96, 10);
  within("lighting-shadowed-tiles", 88, -1);
  // A scene with quads (pairs of a mesh's triangles, one test each): the quad test holds a
  // fourth corner in the light plane (three registers more at its peak), 88 VGPRs and 10 waves
  // since they landed (the boxes' program's), where a quad saves one of two tests.
  within("lighting-shadowed-quads", 88, 10);
  // Receiver groups (a fragment passes its own plane's faces by unread: scene/occluders.h) hold
  // the group's range through the walk and its index through the light loop: the quads'
  // program stays at 88 VGPRs and 10 waves with them; the tiles' goes from 88 to 96, 10 waves
  // either way (docs/bench/shader-stats.md).
  within("lighting-shadowed-groups", 88, 10);
  within("lighting-shadowed-tiles-groups", 96, 10);
  // With the cells walked first (polygons long along the axis: the hotel room's walls), the
  // walk over two kinds of cells and the slabs' masks: 96 VGPRs, still 10 waves.
  within("lighting-shadowed-groups-first", 96, 10);
}

}  // namespace
