// End-to-end tests of `linea view` in a virtual display (xvfb-run, Debian's xvfb): a scripted
// run's screenshot against the headless render of the same camera within the golden tolerance,
// camera paths, the keys' toggles (through --keys, the same handler a person's keys reach), the
// debug views, animated lights, the JSON of a scripted run, and the errors.
#include <cstdlib>
#include <string>
#include <vector>

#include "apps/cli_support.h"
#include "apps/golden_compare.h"

namespace clitest {
namespace {

const std::string kCafeteria = (fs::path(LINEA_SOURCE_DIR) / "models" / "cafeteria.gltf").string();
const std::string kXvfb = "xvfb-run -a -s '-screen 0 1024x768x24'";

bool haveXvfb() {
  static const bool have =
      std::system(
          "command -v xvfb-run >/dev/null 2>&1 && command -v Xvfb >/dev/null 2>&1 && "
          "command -v xauth >/dev/null 2>&1") == 0;
  return have;
}

#define REQUIRE_XVFB()                                                                           \
  if (!haveXvfb())                                                                               \
  GTEST_SKIP() << "xvfb-run, Xvfb or xauth is missing (Debian's xvfb and xauth; tools/setup.sh " \
                  "installs them)"

// linea with `args` in a virtual display, `env` (shell words) before it. linea's exit status
// and stderr are taken inside the display's session: xvfb-run's own are not linea's (it once
// exited 5, "problem while cleaning up temporary directory", after a linea that had done what
// it should). Where the session never ran linea, xvfb-run's status and messages are the result.
RunResult underXvfb(const std::vector<std::string>& args, const fs::path& dir,
                    const std::string& env = {}) {
  const fs::path status = dir / "linea.status", err = dir / "linea.err";
  std::error_code ec;
  fs::remove(status, ec);
  RunResult r = runLinea(args, dir, dir,
                         env + kXvfb + " sh -c '\"$0\" \"$@\" 2>linea.err; echo $? >linea.status'");
  if (!fs::exists(status)) return r;
  r.status = std::stoi(readText(status));
  r.err = readText(err);
  fs::remove(status, ec);
  fs::remove(err, ec);
  return r;
}

RunResult view(std::vector<std::string> args, const fs::path& dir) {
  args.insert(args.begin(), "view");
  return underXvfb(args, dir);
}

RunResult render(std::vector<std::string> args, const fs::path& dir) {
  args.insert(args.begin(), "render");
  return runLinea(args, dir, dir);
}

// The window's picture against the headless one, with the failure's images kept.
void expectMatch(const fs::path& windowPng, const fs::path& headlessPng, const std::string& what) {
  ASSERT_TRUE(fs::exists(windowPng)) << windowPng;
  ASSERT_TRUE(fs::exists(headlessPng)) << headlessPng;
  const linea::ImageF a = linea::readImageF(windowPng.string());
  const linea::ImageF b = linea::readImageF(headlessPng.string());
  const Verdict v = compareToGolden(a, b);
  if (!v.matches() && a.width == b.width && a.height == b.height && a.channels == b.channels)
    linea::writePng(
        (windowPng.parent_path() / (windowPng.stem().string() + "_difference.png")).string(),
        linea::differenceImage(a, b, 1.0 / 8.0));
  EXPECT_TRUE(v.matches()) << what << ": " << v;
}

double pixelDifference(const linea::ImageF& a, const linea::ImageF& b) {
  if (a.pixels.size() != b.pixels.size()) return 1.0;
  double sum = 0.0;
  for (std::size_t i = 0; i < a.pixels.size(); ++i) sum += std::abs(a.pixels[i] - b.pixels[i]);
  return sum / double(a.pixels.size());
}

// The same for two PNGs of one folder.
double pngDifference(const fs::path& dir, const std::string& a, const std::string& b) {
  return pixelDifference(linea::readImageF((dir / a).string()),
                         linea::readImageF((dir / b).string()));
}

TEST(View, ScriptedCafeteriaMatchesTheHeadlessRenderAndReportsEveryFrame) {
  REQUIRE_XVFB();
  TempDir dir;
  const RunResult w = view(
      {kCafeteria, "--size", "160x120", "--frames", "3", "--screenshot", "window.png", "--json"},
      dir.path());
  ASSERT_EQ(w.status, 0) << describe(w);
  const RunResult h = render({kCafeteria, "--size", "160x120", "-o", "headless.png"}, dir.path());
  ASSERT_EQ(h.status, 0) << describe(h);
  expectMatch(dir.path() / "window.png", dir.path() / "headless.png", "cafeteria, scene camera");

  const json j = json::parse(w.out);  // throws (and fails) if it is not one JSON object
  ASSERT_TRUE(j["frames"].is_array());
  ASSERT_EQ(j["frames"].size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    const json& f = j["frames"][i];
    EXPECT_EQ(f["frame"], int(i));
    EXPECT_GT(f["frame_ms"].get<double>(), 0.0);
    EXPECT_GT(f["lighting_ms"].get<double>(), 0.0);
    EXPECT_GE(f["gbuffer_ms"].get<double>(), 0.0);
    EXPECT_GE(f["tonemap_ms"].get<double>(), 0.0);
    EXPECT_EQ(f["light_buffer_build_ms"].get<double>(), 0.0);  // lights at rest: never rebuilt
    EXPECT_EQ(f["eye"].size(), 3u);
    EXPECT_EQ(f["settings"]["method"], "analytic");
  }
  EXPECT_EQ(j["summary"]["frames"], 3);
  EXPECT_GT(j["summary"]["mean_frame_ms"].get<double>(), 0.0);
  EXPECT_EQ(j["scene"]["linear_lights"], 12);
  EXPECT_EQ(j["settings"]["width"], 160);
  EXPECT_GT(j["light_buffers"]["bytes"].get<double>(), 0.0);
  EXPECT_FALSE(j["renderer"].get<std::string>().empty());
  EXPECT_NE(j["platform"].get<std::string>().find("GLFW"), std::string::npos);
}

TEST(View, CameraPathEndsAtItsLastKeyframe) {
  REQUIRE_XVFB();
  TempDir dir;
  writeText(dir.path() / "walk.txt",
            "# time  from           at          fov\n"
            "0       8.5 1.6 6.2    0 1.2 0     60\n"
            "2       4 1.7 -3       -6 0.8 -8   50\n");
  const RunResult w = view({kCafeteria, "--size", "160x120", "--path", "walk.txt", "--frames", "3",
                            "--exposure", "0.07", "--screenshot", "end.png", "--json"},
                           dir.path());
  ASSERT_EQ(w.status, 0) << describe(w);
  const RunResult h =
      render({kCafeteria, "--size", "160x120", "--look-from", "4,1.7,-3", "--look-at", "-6,0.8,-8",
              "--fov", "50", "--exposure", "0.07", "-o", "headless.png"},
             dir.path());
  ASSERT_EQ(h.status, 0) << describe(h);
  expectMatch(dir.path() / "end.png", dir.path() / "headless.png", "the path's last keyframe");
  const json j = json::parse(w.out);
  ASSERT_EQ(j["frames"].size(), 3u);
  const std::vector<glm::vec3> eyes = {{8.5f, 1.6f, 6.2f}, {6.25f, 1.65f, 1.6f}, {4, 1.7f, -3}};
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_NEAR(j["frames"][i]["time_s"].get<double>(), double(i), 1e-9);
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR(j["frames"][i]["eye"][k].get<double>(), eyes[i][k], 1e-4) << i;
  }
}

// Every toggle through --keys (the handler keys pressed in the window reach), checked in the
// settings each frame was drawn with, and two of them in the picture against linea render.
TEST(View, KeysToggleTheSettings) {
  REQUIRE_XVFB();
  TempDir dir;
  const RunResult w = view({kCafeteria, "--size", "96x72", "--exposure", "0.06", "--frames", "11",
                            "--keys", "O M + - [ . , ] L Z", "--screenshot", "k-%d.png", "--json"},
                           dir.path());
  ASSERT_EQ(w.status, 0) << describe(w);
  const json j = json::parse(w.out);
  ASSERT_EQ(j["frames"].size(), 11u);
  auto s = [&](int frame) { return j["frames"][std::size_t(frame)]["settings"]; };
  EXPECT_EQ(s(0)["shadows"], true);
  EXPECT_EQ(s(1)["shadows"], false);      // O
  EXPECT_EQ(s(2)["method"], "points:8");  // M
  EXPECT_EQ(s(3)["method"], "points:9");  // +
  EXPECT_EQ(s(4)["method"], "points:8");  // -
  EXPECT_EQ(s(5)["cheb_degree"], 5);      // [
  EXPECT_EQ(s(6)["sectors"], 144);        // .
  EXPECT_EQ(s(7)["sectors"], 72);         // ,
  EXPECT_EQ(s(8)["cheb_degree"], 6);      // ]
  EXPECT_EQ(s(8)["animate"], "off");
  EXPECT_EQ(s(9)["animate"], "slide");  // L
  EXPECT_GT(j["frames"][9]["light_buffer_build_ms"].get<double>(), 0.0);
  EXPECT_EQ(s(10)["render_scale"], 0.5);  // Z
  EXPECT_EQ(s(10)["width"], 48);
  const RunResult off = render(
      {kCafeteria, "--size", "96x72", "--exposure", "0.06", "--no-shadows", "-o", "no-shadows.png"},
      dir.path());
  ASSERT_EQ(off.status, 0) << describe(off);
  expectMatch(dir.path() / "k-1.png", dir.path() / "no-shadows.png", "after O");
  const RunResult pts = render({kCafeteria, "--size", "96x72", "--exposure", "0.06", "--no-shadows",
                                "--method", "points:8", "-o", "points.png"},
                               dir.path());
  ASSERT_EQ(pts.status, 0) << describe(pts);
  expectMatch(dir.path() / "k-2.png", dir.path() / "points.png", "after O M");
  // The shadows' absence shows: the first two frames differ.
  EXPECT_GT(pngDifference(dir.path(), "k-0.png", "k-1.png"), 0.005);
}

// T cycles every tube's emission: as in the scene, isotropic, cylinder, back; each frame is
// the image linea render makes with that --emission.
TEST(View, EmissionKeyCyclesTheModel) {
  REQUIRE_XVFB();
  TempDir dir;
  const std::string scene = (fs::path(LINEA_SOURCE_DIR) / "models" / "emission.gltf").string();
  const RunResult w = view({scene, "--size", "96x72", "--exposure", "1.5", "--frames", "4",
                            "--keys", "T T T", "--screenshot", "t-%d.png", "--json"},
                           dir.path());
  ASSERT_EQ(w.status, 0) << describe(w);
  const json j = json::parse(w.out);
  ASSERT_EQ(j["frames"].size(), 4u);
  const char* want[4] = {"scene", "isotropic", "cylinder", "scene"};
  for (int f = 0; f < 4; ++f)
    EXPECT_EQ(j["frames"][std::size_t(f)]["settings"]["emission"], want[f]) << f;
  for (const char* e : {"isotropic", "cylinder"}) {
    const RunResult r = render({scene, "--size", "96x72", "--exposure", "1.5", "--emission", e,
                                "-o", std::string(e) + ".png"},
                               dir.path());
    ASSERT_EQ(r.status, 0) << describe(r);
  }
  expectMatch(dir.path() / "t-1.png", dir.path() / "isotropic.png", "after T");
  expectMatch(dir.path() / "t-2.png", dir.path() / "cylinder.png", "after T T");
  EXPECT_GT(pngDifference(dir.path(), "t-1.png", "t-2.png"), 0.002);
}

TEST(View, DebugViewsShowTheirChannel) {
  REQUIRE_XVFB();
  TempDir dir;
  const RunResult w = view({kCafeteria, "--size", "96x72", "--frames", "9", "--keys",
                            "V V V V V V V V", "--screenshot", "v-%d.png", "--json"},
                           dir.path());
  ASSERT_EQ(w.status, 0) << describe(w);
  const json j = json::parse(w.out);
  std::vector<linea::ImageF> img;
  for (int i = 0; i < 9; ++i) {
    EXPECT_EQ(j["frames"][std::size_t(i)]["settings"]["view"].get<std::string>().empty(), false);
    img.push_back(linea::readImageF((dir.path() / ("v-" + std::to_string(i) + ".png")).string()));
  }
  EXPECT_EQ(j["frames"][1]["settings"]["view"], "position");
  EXPECT_EQ(j["frames"][7]["settings"]["view"], "occluders tested per fragment");
  for (int a = 0; a < 9; ++a)
    for (int b = a + 1; b < 9; ++b)
      EXPECT_GT(pixelDifference(img[std::size_t(a)], img[std::size_t(b)]), 0.002)
          << "views " << a << " and " << b << " look the same";

  // The normal view is the normal AOV of linea render, mapped n/2 + 1/2.
  const RunResult h =
      render({kCafeteria, "--size", "96x72", "-o", "h.png", "--aov", "aov"}, dir.path());
  ASSERT_EQ(h.status, 0) << describe(h);
  const linea::ImageF normal = linea::readImageF((dir.path() / "aov" / "normal.exr").string());
  const linea::ImageF& shown = img[2];
  ASSERT_EQ(shown.width * shown.height, normal.width * normal.height);
  int compared = 0, off = 0;
  for (int i = 0; i < shown.width * shown.height; ++i) {
    const float* n = &normal.pixels[std::size_t(i * normal.channels)];
    if (n[0] == 0.0f && n[1] == 0.0f && n[2] == 0.0f) continue;  // background
    ++compared;
    for (int k = 0; k < 3; ++k)
      off += std::abs(shown.pixels[std::size_t(i * shown.channels + k)] - (0.5f * n[k] + 0.5f)) >
             2.0f / 255.0f;
  }
  EXPECT_GT(compared, 1000);
  EXPECT_LT(off, compared / 100) << "of " << compared << " normals";

  // The visible fraction of the first light is grey, with both lit and shadowed pixels.
  const linea::ImageF& vis = img[4];
  int grey = 0, lit = 0, dark = 0;
  for (int i = 0; i < vis.width * vis.height; ++i) {
    const float* p = &vis.pixels[std::size_t(i * vis.channels)];
    grey += p[0] == p[1] && p[1] == p[2];
    lit += p[0] > 0.99f;
    dark += p[0] < 0.5f;
  }
  EXPECT_EQ(grey, vis.width * vis.height);
  EXPECT_GT(lit, 100);
  EXPECT_GT(dark, 100);
}

TEST(View, AnimatedLightsRebuildTheirBuffersEveryFrame) {
  REQUIRE_XVFB();
  TempDir dir;
  // A path that stands still for two seconds: frames at 0, 1 and 2 s of the swing.
  writeText(dir.path() / "still.txt", "0 8.5 1.6 6.2 0 1.2 0\n2 8.5 1.6 6.2 0 1.2 0\n");
  const RunResult w =
      view({kCafeteria, "--size", "64x48", "--exposure", "0.06", "--path", "still.txt", "--frames",
            "3", "--animate", "swing", "--screenshot", "a-%d.png", "--json"},
           dir.path());
  ASSERT_EQ(w.status, 0) << describe(w);
  const json j = json::parse(w.out);
  ASSERT_EQ(j["frames"].size(), 3u);
  for (const json& f : j["frames"]) EXPECT_GT(f["light_buffer_build_ms"].get<double>(), 0.0);
  EXPECT_GT(pngDifference(dir.path(), "a-0.png", "a-2.png"), 0.001);
}

// --render-scale 0.5: the window shows the half-size render, each pixel twice in each direction.
TEST(View, RenderScaleShowsTheSmallerRenderUpscaled) {
  REQUIRE_XVFB();
  TempDir dir;
  const RunResult w = view({kCafeteria, "--size", "160x120", "--render-scale", "0.5", "--frames",
                            "2", "--screenshot", "half.png", "--json"},
                           dir.path());
  ASSERT_EQ(w.status, 0) << describe(w);
  EXPECT_EQ(json::parse(w.out)["settings"]["width"], 80);
  const RunResult h = render({kCafeteria, "--size", "80x60", "-o", "small.png"}, dir.path());
  ASSERT_EQ(h.status, 0) << describe(h);
  const linea::ImageF big = linea::readImageF((dir.path() / "half.png").string());
  ASSERT_EQ(big.width, 160);
  ASSERT_EQ(big.height, 120);
  linea::ImageF picked;  // the window's pixel (2x, 2y) and its three neighbours must agree
  picked.width = 80;
  picked.height = 60;
  picked.channels = big.channels;
  int blocky = 0;
  for (int y = 0; y < 60; ++y)
    for (int x = 0; x < 80; ++x) {
      auto at = [&](int xx, int yy, int c) {
        return big.pixels[std::size_t((yy * 160 + xx) * big.channels + c)];
      };
      for (int c = 0; c < big.channels; ++c) {
        picked.pixels.push_back(at(2 * x, 2 * y, c));
        blocky += at(2 * x + 1, 2 * y + 1, c) == at(2 * x, 2 * y, c);
      }
    }
  EXPECT_EQ(blocky, 80 * 60 * big.channels);
  linea::writePng((dir.path() / "picked.png").string(), [&] {
    linea::Image8 img;
    img.width = 80;
    img.height = 60;
    img.channels = picked.channels;
    for (float v : picked.pixels) img.pixels.push_back(std::uint8_t(std::lround(v * 255.0f)));
    return img;
  }());
  expectMatch(dir.path() / "picked.png", dir.path() / "small.png", "render scale 0.5");
}

TEST(View, HelpListsTheKeys) {
  TempDir dir;
  const RunResult r = runLinea({"view", "--help"}, dir.path());
  ASSERT_EQ(r.status, 0) << describe(r);
  for (const char* k :
       {"W A S D", "Q / E", "Shift", "C / R", "M ", "+ / -", "[ / ]", ", / .", "V / Shift+V", "L ",
        "P ", "Esc", "--path", "--frames", "--screenshot", "--json", "--no-vsync"})
    EXPECT_NE(r.out.find(k), std::string::npos) << k;
}

// Bad input: exit status 2, one line naming the file or option, no window, nothing written.
TEST(View, BadInputIsAnErrorBeforeAnyWindow) {
  TempDir dir;
  writeText(dir.path() / "bad-path.txt", "0 1 2 3 4 5 6\n1 1 2 3 x 5 6\n");
  writeText(dir.path() / "empty.gltf", "");
  struct Case {
    std::vector<std::string> args;
    std::string says;
  };
  const std::vector<Case> cases = {
      {{"view", kCafeteria, "--path", "bad-path.txt"}, "bad-path.txt: line 2: 'x'"},
      {{"view", kCafeteria, "--path", "missing.txt"}, "missing.txt"},
      {{"view", "empty.gltf", "--frames", "1"}, "empty.gltf"},
      {{"view", "nothing.gltf"}, "nothing.gltf"},
      {{"view", kCafeteria, "--frames", "1", "--screenshot", "s.jpg"}, "must be a .png"},
      {{"view", kCafeteria, "--frames", "1", "--screenshot", "s-%s.png"}, "frame number"},
      {{"view", kCafeteria, "--screenshot", "s.png"}, "needs --frames or --path"},
      {{"view", kCafeteria, "--frames", "0"}, "out of range"},
      {{"view", kCafeteria, "--keys", "O Y"}, "unknown key 'Y'"},
      {{"view", kCafeteria, "--animate", "spin"}, "--animate"},
      {{"view", kCafeteria, "--render-scale", "0"}, "--render-scale"},
      {{"view", kCafeteria, "--render-scale", "2"}, "--render-scale"},
      {{"view", kCafeteria, "-o", "x.png"}, "not of linea view"},
      {{"view", kCafeteria, "--camera", "99", "--frames", "1"}, "--camera 99"},
      {{"view", kCafeteria, "--bogus"}, "see linea view --help"},
      {{"view"}, "no scene given"},
  };
  for (const Case& c : cases) {
    const RunResult r = runLinea(c.args, dir.path(), dir.path(), "env -u DISPLAY");
    EXPECT_EQ(r.status, 2) << describe(r);
    EXPECT_NE(r.err.find(c.says), std::string::npos) << describe(r);
    EXPECT_EQ(lines(r.err).size(), 1u) << describe(r);
  }
  const std::vector<std::string> left = filesIn(dir.path());
  EXPECT_EQ(left, (std::vector<std::string>{"bad-path.txt", "empty.gltf"}));
}

TEST(View, NoDisplayIsAClearError) {
  TempDir dir;
  const RunResult r = runLinea({"view", kCafeteria, "--frames", "1", "--screenshot", "s.png"},
                               dir.path(), dir.path(), "env -u DISPLAY -u WAYLAND_DISPLAY");
  EXPECT_EQ(r.status, 1) << describe(r);
  EXPECT_NE(r.err.find("cannot open a window"), std::string::npos) << describe(r);
  EXPECT_NE(r.err.find("DISPLAY"), std::string::npos) << describe(r);
  EXPECT_EQ(lines(r.err).size(), 1u) << describe(r);
  EXPECT_FALSE(fs::exists(dir.path() / "s.png"));
}

// Mesa can be told to offer no more than OpenGL 3.3: then there is no 4.5 context to be had.
TEST(View, NoOpenGl45IsAClearError) {
  REQUIRE_XVFB();
  TempDir dir;
  const RunResult r =
      underXvfb({"view", kCafeteria, "--size", "64x48", "--frames", "1", "--screenshot", "s.png"},
                dir.path(), "env MESA_GL_VERSION_OVERRIDE=3.3 ");
  if (r.status == 0) GTEST_SKIP() << "the GL driver ignores MESA_GL_VERSION_OVERRIDE (not Mesa)";
  EXPECT_EQ(r.status, 1) << describe(r);
  EXPECT_NE(r.err.find("OpenGL 4.5"), std::string::npos) << describe(r);
  EXPECT_EQ(lines(r.err).size(), 1u) << describe(r);
  EXPECT_FALSE(fs::exists(dir.path() / "s.png"));
}

// A person's keyboard and mouse, played by xdotool in the virtual display: W held flies forward,
// a drag turns the view, P saves a screenshot, Esc closes the window (the run's JSON says where
// the camera was each frame). Esc is pressed and not released: the window closes on the press,
// and a release sent to it after it is gone fails xdotool (BadWindow), which failed one run in
// five or so.
TEST(View, KeyboardAndMouseFlyTheCamera) {
  REQUIRE_XVFB();
  if (std::system("command -v xdotool >/dev/null 2>&1") != 0)
    GTEST_SKIP() << "xdotool is missing (Debian's xdotool; tools/setup.sh installs it)";
  TempDir dir;
  writeText(
      dir.path() / "person.sh",
      "set -e\n"
      "\"$LINEA\" view \"$SCENE\" --size 64x48 --json > view.json 2> view.err &\n"
      "viewer=$!\n"
      "w=$(timeout 120 xdotool search --sync --name 'linea view' | head -1)\n"
      "sleep 1\n"
      "xdotool keydown --window \"$w\" w; sleep 2; xdotool keyup --window \"$w\" w; sleep 0.5\n"
      "xdotool mousemove --window \"$w\" 20 24 mousedown 1 sleep 0.3 mousemove --window "
      "\"$w\" 50 24 sleep 0.6 mouseup 1; sleep 0.5\n"
      "xdotool key --window \"$w\" p; sleep 0.5\n"
      "xdotool keydown --window \"$w\" Escape\n"
      "wait $viewer\n");
  const std::string cmd = "cd " + shellQuote(dir.path().string()) +
                          " && LINEA=" + shellQuote(LINEA_BINARY) +
                          " SCENE=" + shellQuote(kCafeteria) + " " + kXvfb +
                          " sh -c 'bash person.sh > person.out 2>&1; echo $? > person.status'";
  // The person's status from inside the display's session (see underXvfb).
  const int raw = std::system(cmd.c_str());
  const fs::path status = dir.path() / "person.status";
  ASSERT_TRUE(fs::exists(status)) << "xvfb-run exited " << raw << " before the session ran";
  ASSERT_EQ(std::stoi(readText(status)), 0)
      << readText(dir.path() / "person.out") << readText(dir.path() / "view.err");
  const json j = json::parse(readText(dir.path() / "view.json"));
  const json& frames = j["frames"];
  ASSERT_GE(frames.size(), 3u);
  auto vec = [](const json& a) {
    return glm::vec3(a[0].get<float>(), a[1].get<float>(), a[2].get<float>());
  };
  const glm::vec3 eye0 = vec(frames.front()["eye"]), eye1 = vec(frames.back()["eye"]);
  const glm::vec3 fwd0 = vec(frames.front()["forward"]), fwd1 = vec(frames.back()["forward"]);
  // Forward along the first view direction (W), level (no Q/E), and turned by the drag.
  EXPECT_GT(glm::dot(eye1 - eye0, fwd0), 0.1f) << "W did not fly forward";
  EXPECT_LT(std::abs(eye1.y - eye0.y), 0.5f * glm::length(eye1 - eye0) + 1e-3f);
  EXPECT_LT(glm::dot(glm::normalize(fwd0), glm::normalize(fwd1)), 0.9999f)
      << "the drag did not turn the view";
  EXPECT_TRUE(fs::exists(dir.path() / "linea-view-001.png")) << readText(dir.path() / "view.err");
}

}  // namespace
}  // namespace clitest
