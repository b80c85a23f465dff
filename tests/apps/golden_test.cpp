// Golden regression renders: every case of tests/golden/cases.txt rendered headless at 160x120
// and compared with tests/golden/NAME.png. The tolerance admits what another driver or GPU
// changes (rounding in the last bits, a few edge pixels rasterised differently) and not what a
// shading or shadow bug does; GoldenCompare.* below shows both sides of that line.
//
// On failure the actual image, the expected one and their difference (x8) are written to
// build/golden-failures/. Re-bless every golden with tools/bless-goldens.sh (it runs this test
// with LINEA_BLESS_GOLDENS=1, which writes the renders over the goldens instead of comparing).
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "apps/cli_support.h"
#include "apps/golden_compare.h"

namespace clitest {
namespace {

const fs::path kGoldenDir = fs::path(LINEA_SOURCE_DIR) / "tests" / "golden";
const fs::path kFailureDir = fs::path(LINEA_BINARY_DIR) / "golden-failures";
constexpr int kWidth = 160, kHeight = 120;

struct GoldenCase {
  std::string name;
  std::string scene;
  std::vector<std::string> args;
};

void PrintTo(const GoldenCase& c, std::ostream* os) {
  *os << c.name;
}

std::vector<GoldenCase> loadCases() {
  std::vector<GoldenCase> cases;
  std::ifstream in(kGoldenDir / "cases.txt");
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream words(line);
    GoldenCase c;
    if (!(words >> c.name >> c.scene)) continue;
    if (c.scene.rfind("$SHARED/", 0) == 0)
      c.scene = kShared + c.scene.substr(7);
    else
      c.scene = (fs::path(LINEA_SOURCE_DIR) / c.scene).string();
    for (std::string w; words >> w;) c.args.push_back(w);
    cases.push_back(c);
  }
  return cases;
}

// Renders a case (with `extra` options after its own) into dir/NAME.png.
std::optional<fs::path> renderCase(const GoldenCase& c, const fs::path& dir,
                                   const std::vector<std::string>& extra = {}) {
  const fs::path out = dir / (c.name + ".png");
  std::vector<std::string> args = {
      "render",     c.scene,  "-o",
      out.string(), "--size", std::to_string(kWidth) + "x" + std::to_string(kHeight)};
  args.insert(args.end(), c.args.begin(), c.args.end());
  args.insert(args.end(), extra.begin(), extra.end());
  const RunResult r = runLinea(args, dir);
  if (r.status != 0) {
    ADD_FAILURE() << describe(r);
    return std::nullopt;
  }
  return out;
}

void writeFailureImages(const GoldenCase& c, const fs::path& actualPng, const linea::ImageF& actual,
                        const linea::ImageF& golden) {
  std::error_code ec;
  fs::create_directories(kFailureDir, ec);
  fs::copy_file(actualPng, kFailureDir / (c.name + "_actual.png"),
                fs::copy_options::overwrite_existing, ec);
  fs::copy_file(kGoldenDir / (c.name + ".png"), kFailureDir / (c.name + "_expected.png"),
                fs::copy_options::overwrite_existing, ec);
  if (actual.width == golden.width && actual.height == golden.height &&
      actual.channels == golden.channels)
    linea::writePng((kFailureDir / (c.name + "_difference.png")).string(),
                    linea::differenceImage(actual, golden, 1.0 / 8.0));
  std::printf("[ images  ] %s/%s_{actual,expected,difference}.png\n", kFailureDir.c_str(),
              c.name.c_str());
}

class Golden : public ::testing::TestWithParam<GoldenCase> {};

TEST_P(Golden, MatchesItsGolden) {
  const GoldenCase& c = GetParam();
  TempDir dir;
  const auto png = renderCase(c, dir.path());
  ASSERT_TRUE(png);
  const fs::path golden = kGoldenDir / (c.name + ".png");
  if (std::getenv("LINEA_BLESS_GOLDENS")) {
    fs::copy_file(*png, golden, fs::copy_options::overwrite_existing);
    std::printf("[ blessed ] %s\n", golden.c_str());
    return;
  }
  ASSERT_TRUE(fs::exists(golden)) << golden << " is missing: run tools/bless-goldens.sh";
  const linea::ImageF actual = linea::readImageF(png->string());
  const linea::ImageF expected = linea::readImageF(golden.string());
  const Verdict v = compareToGolden(actual, expected);
  if (!v.matches()) writeFailureImages(c, *png, actual, expected);
  EXPECT_TRUE(v.matches()) << c.name << ": " << v;
}

std::string caseName(const ::testing::TestParamInfo<GoldenCase>& info) {
  std::string s = info.param.name;
  for (char& ch : s)
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  return s;
}

INSTANTIATE_TEST_SUITE_P(Scenes, Golden, ::testing::ValuesIn(loadCases()), caseName);

TEST(GoldenCases, EveryShippedModelHasOne) {
  std::vector<std::string> scenes;
  for (const GoldenCase& c : loadCases()) scenes.push_back(fs::path(c.scene).filename().string());
  for (const auto& entry : fs::directory_iterator(fs::path(LINEA_SOURCE_DIR) / "models"))
    if (entry.path().extension() == ".gltf") {
      EXPECT_NE(std::find(scenes.begin(), scenes.end(), entry.path().filename().string()),
                scenes.end())
          << entry.path() << " has no golden case in tests/golden/cases.txt";
    }
}

// ---- The tolerance's two sides -------------------------------------------------------------

const GoldenCase& caseNamed(const std::string& name) {
  static const std::vector<GoldenCase> cases = loadCases();
  for (const GoldenCase& c : cases)
    if (c.name == name) return c;
  throw std::runtime_error("no golden case " + name);
}

// What a driver change looks like: every channel off by up to 1/255 at random, and 0.3% of the
// pixels (edges rasterised the other way) replaced outright. It must pass. (A cruder specular
// fit, --cheb-degree 2, moves these 8-bit images by less than this: the fit is that good.)
TEST(GoldenCompare, AcceptsDriverNoise) {
  const linea::ImageF golden = linea::readImageF((kGoldenDir / "default.png").string());
  linea::ImageF noisy = golden;
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> lsb(-1, 1);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const int n = noisy.width * noisy.height;
  for (int i = 0; i < n; ++i) {
    const bool edge = u(rng) < 0.003;
    for (int k = 0; k < 3; ++k) {
      float& v = noisy.pixels[std::size_t(i * noisy.channels + k)];
      v = edge ? float(u(rng)) : std::clamp(v + float(lsb(rng)) / 255.0f, 0.0f, 1.0f);
    }
  }
  const Verdict v = compareToGolden(noisy, golden);
  EXPECT_TRUE(v.matches()) << v;
}

// What a bug looks like: the same scenes rendered with shading or shadows perturbed must fail.
TEST(GoldenCompare, RejectsPerturbedShadingAndShadows) {
  struct Perturbation {
    std::string scene;
    std::vector<std::string> options;
  };
  const Perturbation perturbations[] = {
      {"plate2", {"--no-shadows"}},  // shadows lost
      {"table1-cube", {"--sectors", "1", "--no-shadows"}},
      {"desk", {"--method", "points:4"}},     // banded shading and shadows
      {"default", {"--method", "points:1"}},  // each tube as one point
      {"default", {"--exposure", "0.9"}},     // 10% too dark: a normalisation bug
  };
  for (const Perturbation& p : perturbations) {
    SCOPED_TRACE(p.scene + " with " + p.options.front());
    const GoldenCase& c = caseNamed(p.scene);
    TempDir dir;
    const auto png = renderCase(c, dir.path(), p.options);
    ASSERT_TRUE(png);
    const Verdict v = compareToGolden(linea::readImageF(png->string()),
                                      linea::readImageF((kGoldenDir / (c.name + ".png")).string()));
    EXPECT_FALSE(v.matches()) << "the golden comparison missed the perturbation: " << v;
    std::printf("[ perturb ] %s %s: %s\n", p.scene.c_str(), p.options.front().c_str(),
                [&] {
                  std::ostringstream s;
                  s << v;
                  return s.str();
                }()
                    .c_str());
  }
}

}  // namespace
}  // namespace clitest
