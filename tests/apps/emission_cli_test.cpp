// End to end, the cylinder emission model (DESIGN.md section 2) through `linea render`, on a
// glTF scene this test writes itself with "emission": "cylinder" on every tube: the diffuse and
// specular AOVs against --reference (an independent adaptive quadrature of the model) within
// 1/256 of the image's peak on every pixel unshadowed, and within the isotropic model's bounds
// (tests/apps/shadow_cli_test.cpp) with shadows; --emission overriding the file; points:N
// converging to the analytic image; bad emission values rejected.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "apps/cli_support.h"

namespace {

using namespace clitest;

constexpr int kW = 320;
constexpr int kH = 240;

// A floor, a back wall facing the tubes' ends, a box and an exact sphere, under two tubes: one
// along the view's depth pointing at the wall (seen end-on by the wall: where the models differ
// most), one tilted across.
std::string writeScene(const TempDir& dir, const std::string& name, const std::string& emission) {
  GltfBuilder b;
  const int floorM = b.addMaterial("floor", {0.7f, 0.7f, 0.65f}, {0.3f, 0.3f, 0.3f}, 24.0);
  const int wallM = b.addMaterial("wall", {0.6f, 0.65f, 0.7f}, {0.2f, 0.2f, 0.2f}, 6.0);
  const int boxM = b.addMaterial("box", {0.8f, 0.35f, 0.2f}, {0.5f, 0.5f, 0.5f}, 90.0);
  b.addSolid("floor", {{{-4, 0, -3}, {4, 0, -3}, {4, 0, 4}, {-4, 0, 4}}}, {0, -1, 0}, floorM);
  b.addSolid("back wall", {{{-4, 0, -3}, {4, 0, -3}, {4, 3, -3}, {-4, 3, -3}}}, {0, 1, -4}, wallM);
  const glm::dvec3 c(0.9, 0.0, 0.2), h(0.4, 0.35, 0.3);
  b.addSolid("box",
             {{{c.x - h.x, 0, c.z - h.z},
               {c.x + h.x, 0, c.z - h.z},
               {c.x + h.x, 0, c.z + h.z},
               {c.x - h.x, 0, c.z + h.z}},
              {{c.x - h.x, 2 * h.y, c.z - h.z},
               {c.x + h.x, 2 * h.y, c.z - h.z},
               {c.x + h.x, 2 * h.y, c.z + h.z},
               {c.x - h.x, 2 * h.y, c.z + h.z}},
              {{c.x - h.x, 0, c.z - h.z},
               {c.x + h.x, 0, c.z - h.z},
               {c.x + h.x, 2 * h.y, c.z - h.z},
               {c.x - h.x, 2 * h.y, c.z - h.z}},
              {{c.x - h.x, 0, c.z + h.z},
               {c.x + h.x, 0, c.z + h.z},
               {c.x + h.x, 2 * h.y, c.z + h.z},
               {c.x - h.x, 2 * h.y, c.z + h.z}},
              {{c.x - h.x, 0, c.z - h.z},
               {c.x - h.x, 0, c.z + h.z},
               {c.x - h.x, 2 * h.y, c.z + h.z},
               {c.x - h.x, 2 * h.y, c.z - h.z}},
              {{c.x + h.x, 0, c.z - h.z},
               {c.x + h.x, 0, c.z + h.z},
               {c.x + h.x, 2 * h.y, c.z + h.z},
               {c.x + h.x, 2 * h.y, c.z - h.z}}},
             c + glm::dvec3(0, h.y, 0), boxM);
  b.addSphere("ball", {-1.0, 0.45, 0.3}, 0.45, boxM, 32, 16, true);
  // Along -Z (the node's X axis turned by -90 degrees about Y), ending 1.6 before the wall.
  b.addLinearLight("end-on", {1.0f, 0.95f, 0.85f}, 2.0, 1.6, {-0.4, 1.9, -0.6},
                   glm::angleAxis(glm::radians(90.0), glm::dvec3(0, 1, 0)));
  b.addLinearLight("tilted", {0.85f, 0.9f, 1.0f}, 1.5, 1.4, {1.4, 2.1, 1.0},
                   glm::angleAxis(glm::radians(-30.0), glm::dvec3(0, 1, 0)) *
                       glm::angleAxis(glm::radians(20.0), glm::dvec3(0, 0, 1)));
  if (!emission.empty()) b.setLinearLightEmission(emission);
  b.addCamera({0.8, 3.0, 5.8}, {-0.2, 0.7, -1.0}, 0.85, double(kW) / kH);
  const std::string path = (dir.path() / (name + ".gltf")).string();
  writeText(path, b.text());
  return path;
}

TEST(Emission, CylinderTubesAgreeWithTheReference) {
  TempDir dir;
  const std::string scene = writeScene(dir, "cylinder", "cylinder");
  const auto open = renderAovs(dir.path(), scene, "open", kW, kH, {"--no-shadows"});
  const auto openRef =
      renderAovs(dir.path(), scene, "open-ref", kW, kH, {"--no-shadows", "--reference"});
  const auto analytic = renderAovs(dir.path(), scene, "analytic", kW, kH);
  const auto reference = renderAovs(dir.path(), scene, "reference", kW, kH, {"--reference"});
  ASSERT_TRUE(open && openRef && analytic && reference);
  const std::vector<bool> mask = coveredPixels(*analytic);
  for (int k = 0; k < 2; ++k) {
    const char* what = k == 0 ? "diffuse" : "specular";
    auto pick = [&](const Aovs& a) -> const linea::ImageF& {
      return k == 0 ? a.diffuse : a.specular;
    };
    // Unshadowed: every pixel within 1/256 of the peak.
    const Agreement u = agreement(pick(*open), pick(*openRef), pick(*openRef), mask);
    // With shadows: the isotropic model's bounds (shadow_cli_test.cpp): 99.9% of the lit
    // pixels within 1/256, none beyond 4/256 (visibility is ray-sampled in the reference).
    const Agreement s = agreement(pick(*analytic), pick(*reference), pick(*open), mask);
    std::printf(
        "[ cylinder ] %-8s unshadowed: %zu lit pixels, max error %.3f/256; shadowed: %.4f%% "
        "within 1/256, max %.3f/256\n",
        what, u.lit, u.max256, 100.0 * double(s.within) / double(std::max<std::size_t>(s.lit, 1)),
        s.max256);
    EXPECT_GT(u.lit, std::size_t(kW * kH / 3)) << what;
    EXPECT_LE(u.max256, 1.0) << what << " unshadowed";
    EXPECT_GE(double(s.within), 0.999 * double(s.lit)) << what << " shadowed";
    EXPECT_LE(s.max256, 4.0) << what << " shadowed";
    if (u.max256 > 1.0)
      writeDiagnostics(dir.path(), std::string("open_") + what, pick(*open), pick(*openRef),
                       256.0 / peakOf(pick(*openRef)));
    EXPECT_EQ(countNonFinite(pick(*analytic)), 0u);
  }
  // The shadows are there: pixels where a tube is partly hidden.
  std::size_t penumbra = 0;
  for (int i = 0; i < kW * kH; ++i) {
    const double with = max3(rgbAt(analytic->diffuse, i)), without = max3(rgbAt(open->diffuse, i));
    if (mask[std::size_t(i)] && without > 0.0 && with > 0.05 * without && with < 0.95 * without)
      ++penumbra;
  }
  std::printf("[ cylinder ] %zu penumbra pixels\n", penumbra);
  EXPECT_GT(penumbra, std::size_t(kW * kH / 50));
}

// --emission cylinder on a file that says nothing gives the same image as the file saying
// "cylinder" on every tube, bit for bit; --emission isotropic undoes the file's cylinder. The
// cylinder image is never brighter than the isotropic one, and the wall facing the end-on tube
// is much darker.
TEST(Emission, OptionOverridesEveryLight) {
  TempDir dir;
  const std::string plain = writeScene(dir, "plain", "");
  const std::string cylinder = writeScene(dir, "cyl", "cylinder");
  const auto iso = renderAovs(dir.path(), plain, "iso", kW, kH, {"--no-shadows"});
  const auto forced =
      renderAovs(dir.path(), plain, "forced", kW, kH, {"--no-shadows", "--emission", "cylinder"});
  const auto file = renderAovs(dir.path(), cylinder, "file", kW, kH, {"--no-shadows"});
  const auto undone =
      renderAovs(dir.path(), cylinder, "undone", kW, kH, {"--no-shadows", "--emission=isotropic"});
  ASSERT_TRUE(iso && forced && file && undone);
  EXPECT_EQ(forced->diffuse.pixels, file->diffuse.pixels);
  EXPECT_EQ(forced->specular.pixels, file->specular.pixels);
  EXPECT_EQ(undone->diffuse.pixels, iso->diffuse.pixels);
  EXPECT_EQ(undone->specular.pixels, iso->specular.pixels);
  std::size_t brighter = 0, muchDarker = 0, lit = 0;
  for (int i = 0; i < kW * kH; ++i) {
    const double a = max3(rgbAt(iso->diffuse, i)), c = max3(rgbAt(file->diffuse, i));
    if (!(a > 0.0)) continue;
    ++lit;
    brighter += c > a * (1.0 + 1e-4) + 1e-7;
    muchDarker += c < 0.5 * a;
  }
  EXPECT_EQ(brighter, 0u);
  EXPECT_GT(muchDarker, lit / 50) << "the end-on wall must be darker under the cylinder model";
  // An added light follows --emission too.
  const auto added = renderAovs(
      dir.path(), plain, "added", kW, kH,
      {"--no-shadows", "--emission", "cylinder", "--add-light", "-3,2.5,-2.8:-3,2.5,-1:1"});
  const auto addedIso = renderAovs(dir.path(), plain, "added-iso", kW, kH,
                                   {"--no-shadows", "--add-light", "-3,2.5,-2.8:-3,2.5,-1:1"});
  ASSERT_TRUE(added && addedIso);
  double extraCyl = 0.0, extraIso = 0.0;
  for (int i = 0; i < kW * kH; ++i) {
    extraCyl += max3(rgbAt(added->diffuse, i)) - max3(rgbAt(file->diffuse, i));
    extraIso += max3(rgbAt(addedIso->diffuse, i)) - max3(rgbAt(iso->diffuse, i));
  }
  EXPECT_GT(extraCyl, 0.0);
  EXPECT_LT(extraCyl, extraIso) << "the added tube, pointing at the wall, must be cylinder";
}

// points:N for cylinder tubes weights each point by sin(phi) about its tube's axis: the images
// converge to the analytic one as N grows.
TEST(Emission, PointLightsConvergeToTheAnalyticCylinder) {
  TempDir dir;
  const std::string scene = writeScene(dir, "cyl", "cylinder");
  const auto analytic = renderAovs(dir.path(), scene, "analytic", kW, kH, {"--no-shadows"});
  ASSERT_TRUE(analytic);
  const std::vector<bool> mask = coveredPixels(*analytic);
  const double peak = peakOf(analytic->diffuse);
  double previous = 1e30;
  for (int n : {4, 32, 256}) {
    const auto points = renderAovs(dir.path(), scene, "points" + std::to_string(n), kW, kH,
                                   {"--no-shadows", "--method", "points:" + std::to_string(n)});
    ASSERT_TRUE(points);
    const ErrorStats e = errorIn256ths(points->diffuse, analytic->diffuse, peak, mask);
    std::printf("[ cylinder ] points:%d diffuse vs analytic: max %.3f/256, mean %.4f/256\n", n,
                e.max256, e.mean256);
    EXPECT_LT(e.mean256, previous);
    previous = e.mean256;
  }
  EXPECT_LT(previous, 0.05);
}

TEST(Emission, BadValuesAreRejected) {
  TempDir dir;
  const std::string neon = writeScene(dir, "neon", "neon");
  const RunResult r =
      runLinea({"render", neon, "-o", (dir.path() / "neon.png").string()}, dir.path());
  EXPECT_EQ(r.status, 2) << describe(r);
  EXPECT_NE(r.err.find("linea: error: " + neon + ": "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("emission must be \"isotropic\" or \"cylinder\""), std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(dir.path() / "neon.png"));
  const std::string plain = writeScene(dir, "plain", "");
  const RunResult o = runLinea({"render", plain, "--emission", "neon"}, dir.path());
  EXPECT_EQ(o.status, 2) << describe(o);
  EXPECT_NE(o.err.find("--emission"), std::string::npos) << o.err;
}

// linea bench's emission suite at a tiny size: both models timed on every Table I scene, with
// and without shadows, and the cylinder's error against its reference (no time asserted).
TEST(Emission, BenchSuiteWritesBothModels) {
  TempDir dir;
  const fs::path out = dir.path() / "bench";
  const RunResult r = runLinea(
      {"bench", "--suites", "emission", "--size", "48x36", "--frames", "1", "-o", out.string()},
      dir.path());
  ASSERT_EQ(r.status, 0) << describe(r);
  const json j = json::parse(readText(out / "results.json"));
  ASSERT_TRUE(j["emission"].is_array());
  ASSERT_EQ(j["emission"].size(), 10u);  // 5 scenes, shading and shadows
  for (const auto& row : j["emission"]) {
    EXPECT_GT(row["isotropic_ms"].get<double>(), 0.0);
    EXPECT_GT(row["cylinder_ms"].get<double>(), 0.0);
    // Unshadowed within 1/256 of the peak; with shadows the isotropic bounds (4/256).
    EXPECT_LT(row["cylinder_max_err256"].get<double>(), row["shadows"].get<bool>() ? 4.0 : 1.0)
        << row["scene"];
  }
  EXPECT_NE(readText(out / "report.md").find("## Emission models"), std::string::npos);
}

}  // namespace
