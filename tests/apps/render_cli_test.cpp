// End-to-end tests of `linea render` (DESIGN.md sections 2 and 4): the program is run as a user
// runs it (std::system, stdout and stderr captured in files), on a glTF scene written by the
// test itself and on the shared real scenes, and its outputs are read back and checked.
//
//  - Accuracy: the GPU's analytic diffuse and specular agree with the CPU's double-precision
//    quadrature (--reference) within 1/256 of the image's peak, pixel by pixel; the G-buffer
//    AOVs agree with a ray cast done here; no NaN or Inf anywhere.
//  - Convergence: the specular error falls as --cheb-degree rises; --method points:N tends to
//    the analytic image as N grows.
//  - Bad input: exit status 2, exactly one line "linea: error: ..." naming the file or option,
//    and no output file.
//  - Success path: default output name, image size, --json, --add-light, scenes without
//    lights, the real scenes under LINEA_SHARED_DIR.
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>
#include <nlohmann/json.hpp>

#include "apps/cli_support.h"
#include "io/image_io.h"

namespace {

using namespace clitest;

// ---------------------------------------------------------------------------------------------
// The test scene: an 8x8 floor at y = 0 (shininess 32), an octahedron standing on its tip
// (shininess 64) and a turned box (shininess 200) on it, two tubes well above (one tilted),
// one camera. The objects cast shadows (the octahedron's penumbra lies on the floor beside it);
// --reference samples visibility with shadow rays. tests/apps/shadow_cli_test.cpp has the
// scenes made for shadows.

constexpr int kWidth = 320;
constexpr int kHeight = 240;

struct TestScene {
  std::string gltf;
  std::vector<Triangle> triangles;
  std::vector<LightDef> lights;
  std::vector<MaterialDef> materials;
  PinholeCamera camera;
  int triangleCount = 0;
};

TestScene makeTestScene() {
  GltfBuilder b;
  const int floorMat = b.addMaterial("floor", {0.7f, 0.65f, 0.6f}, {0.3f, 0.3f, 0.3f}, 32.0);
  const int octaMat = b.addMaterial("octahedron", {0.2f, 0.5f, 0.8f}, {0.5f, 0.5f, 0.5f}, 64.0);
  const int boxMat = b.addMaterial("box", {0.8f, 0.3f, 0.2f}, {0.6f, 0.6f, 0.6f}, 200.0);

  b.addSolid("floor", {{{-4, 0, -4}, {4, 0, -4}, {4, 0, 4}, {-4, 0, 4}}}, {0, -1, 0}, floorMat);

  const glm::dvec3 oc(-1.3, 0.6, 0.2);
  const double r = 0.6;
  std::vector<std::vector<glm::dvec3>> octa;
  for (int sx = -1; sx <= 1; sx += 2)
    for (int sy = -1; sy <= 1; sy += 2)
      for (int sz = -1; sz <= 1; sz += 2)
        octa.push_back({oc + glm::dvec3(sx * r, 0, 0), oc + glm::dvec3(0, sy * r, 0),
                        oc + glm::dvec3(0, 0, sz * r)});
  b.addSolid("octahedron", octa, oc, octaMat);

  const glm::dvec3 bc(1.1, 0.0, -0.4);  // centre of the bottom face
  const double ang = glm::radians(25.0);
  const glm::dvec3 u(std::cos(ang), 0, -std::sin(ang)), w(std::sin(ang), 0, std::cos(ang));
  const double hx = 0.6, hz = 0.45, h = 0.7;
  auto corner = [&](int i, int j, int k) {
    return bc + (i ? hx : -hx) * u + (k ? hz : -hz) * w + glm::dvec3(0, j ? h : 0.0, 0);
  };
  const std::vector<std::vector<glm::dvec3>> box = {
      {corner(0, 0, 0), corner(1, 0, 0), corner(1, 0, 1), corner(0, 0, 1)},
      {corner(0, 1, 0), corner(1, 1, 0), corner(1, 1, 1), corner(0, 1, 1)},
      {corner(0, 0, 0), corner(1, 0, 0), corner(1, 1, 0), corner(0, 1, 0)},
      {corner(0, 0, 1), corner(1, 0, 1), corner(1, 1, 1), corner(0, 1, 1)},
      {corner(0, 0, 0), corner(0, 0, 1), corner(0, 1, 1), corner(0, 1, 0)},
      {corner(1, 0, 0), corner(1, 0, 1), corner(1, 1, 1), corner(1, 1, 0)}};
  b.addSolid("box", box, bc + glm::dvec3(0, 0.5 * h, 0), boxMat);

  b.addLinearLight("tube", {1.0f, 0.95f, 0.9f}, 3.0, 2.5, {0.3, 3.0, 0.5}, glm::dquat(1, 0, 0, 0));
  const glm::dquat tilt = glm::angleAxis(glm::radians(60.0), glm::dvec3(0, 1, 0)) *
                          glm::angleAxis(glm::radians(35.0), glm::dvec3(0, 0, 1));
  b.addLinearLight("tilted", {0.8f, 0.9f, 1.0f}, 2.0, 2.0, {1.7, 2.9, -4.0}, tilt);

  TestScene s;
  s.camera = b.addCamera({0.4, 3.6, 5.6}, {0.0, 0.1, -0.6}, 0.8, double(kWidth) / kHeight);
  s.gltf = b.text();
  s.triangles = b.triangles();
  s.lights = b.lights();
  s.materials = b.materials();
  s.triangleCount = int(s.triangles.size());
  return s;
}

// Pixel (x, y) (first row at the top) with sub-pixel offset (dx, dy) from its centre.
glm::dvec3 rayDirection(const PinholeCamera& c, double x, double y) {
  const double aspect = double(kWidth) / kHeight;
  const double t = std::tan(0.5 * c.yfov);
  const double ndcX = x / kWidth * 2.0 - 1.0;
  const double ndcY = 1.0 - y / kHeight * 2.0;
  return glm::normalize(ndcX * t * aspect * c.x + ndcY * t * c.y - c.z);
}

enum class Coverage { kBackground, kInterior, kEdge };

// Interior: the centre and four points near the pixel's corners all hit the same face;
// background: all five miss; otherwise an edge pixel (not judged).
Coverage classify(const TestScene& s, int x, int y, Hit* centre) {
  static const double offsets[5][2] = {
      {0.5, 0.5}, {0.02, 0.02}, {0.98, 0.02}, {0.02, 0.98}, {0.98, 0.98}};
  int face = -2;
  bool same = true;
  for (int k = 0; k < 5; ++k) {
    const Hit h = castRay(s.triangles, s.camera.eye,
                          rayDirection(s.camera, x + offsets[k][0], y + offsets[k][1]));
    if (k == 0) {
      *centre = h;
      face = h.face;
    } else if (h.face != face) {
      same = false;
    }
  }
  if (!same) return Coverage::kEdge;
  return face < 0 ? Coverage::kBackground : Coverage::kInterior;
}

// The test's own shading of a point, straight from the formulas of DESIGN.md section 2 with
// the lights and materials as the test wrote them into the file: the segment is cut by the
// tangent plane, then integrated by the midpoint rule, each sample visible or not by a ray
// cast here (from P lifted by 1e-6 along N). Nothing of linea is used.
struct Shade {
  glm::dvec3 diffuse{0.0}, specular{0.0};
};

Shade shadeByMidpoints(const TestScene& s, const glm::dvec3& P, const glm::dvec3& N,
                       const MaterialDef& m, int samples) {
  const glm::dvec3 V = glm::normalize(s.camera.eye - P);
  const glm::dvec3 R = 2.0 * glm::dot(N, V) * N - V;
  Shade out;
  for (const LightDef& l : s.lights) {
    // Keep the part of A + t (B - A) above the tangent plane: N . (X - P) > 0, linear in t.
    const double fa = glm::dot(N, l.a - P), fb = glm::dot(N, l.b - P);
    double t0 = 0.0, t1 = 1.0;
    if (fa <= 0.0 && fb <= 0.0) continue;
    if (fa <= 0.0) t0 = fa / (fa - fb);
    if (fb <= 0.0) t1 = fa / (fa - fb);
    const double dl = glm::length(l.b - l.a) * (t1 - t0) / samples;
    double d = 0.0, sp = 0.0;
    for (int k = 0; k < samples; ++k) {
      const glm::dvec3 x = glm::mix(l.a, l.b, t0 + (t1 - t0) * (k + 0.5) / samples);
      if (occluded(s.triangles, P + 1e-6 * N, x)) continue;
      const glm::dvec3 v = x - P;
      const double r2 = glm::dot(v, v);
      const glm::dvec3 w = v / std::sqrt(r2);
      d += std::max(0.0, glm::dot(N, w)) / r2;
      sp += std::pow(std::max(0.0, glm::dot(R, w)), m.shininess) / r2;
    }
    out.diffuse += m.kd * l.intensity * (d * dl);
    out.specular += m.ks * l.intensity * (sp * dl);
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// The fixture

// The fixture writes the test scene once per process; the tests that compare against the
// plain analytic and --reference renders get them from renderOnce(), rendered at first use.
class RenderCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir();
    scene_ = new TestScene(makeTestScene());
    scenePath_ = (dir_->path() / "linea_test_scene.gltf").string();
    writeText(scenePath_, scene_->gltf);
  }

  static void TearDownTestSuite() {
    delete analytic_;
    delete reference_;
    delete scene_;
    delete renderError_;
    if (dir_ && anyFailed_) dir_->keep();
    delete dir_;
    analytic_ = reference_ = nullptr;
    scene_ = nullptr;
    renderError_ = nullptr;
    dir_ = nullptr;
  }

  void SetUp() override { ASSERT_TRUE(fs::is_regular_file(scenePath_)) << scenePath_; }

  void TearDown() override {
    if (HasFailure()) anyFailed_ = true;
  }

  // Renders the test scene analytically and with --reference (once); returns what went wrong,
  // empty on success. The tubes are not drawn: these tests check the shading and the G-buffer
  // against a ray cast of the scene's surfaces (RenderCliLamps tests the drawn tubes).
  static const std::string& renderOnce() {
    if (renderError_) return *renderError_;
    renderError_ = new std::string();
    const std::string size = std::to_string(kWidth) + "x" + std::to_string(kHeight);
    const RunResult a =
        runLinea({"render", scenePath_, "-o", (*dir_ / "analytic.png").string(), "--size", size,
                  "--aov", (*dir_ / "analytic").string(), "--hide-lights"},
                 dir_->path());
    const RunResult r =
        runLinea({"render", scenePath_, "-o", (*dir_ / "reference.png").string(), "--size", size,
                  "--reference", "--aov", (*dir_ / "reference").string(), "--hide-lights"},
                 dir_->path());
    if (a.status != 0) *renderError_ += "analytic render failed\n" + describe(a);
    if (r.status != 0) *renderError_ += "reference render failed\n" + describe(r);
    if (!renderError_->empty()) return *renderError_;
    try {
      analytic_ = new Aovs(readAovs(*dir_ / "analytic"));
      reference_ = new Aovs(readAovs(*dir_ / "reference"));
    } catch (const linea::ImageError& e) {
      *renderError_ += std::string("cannot read the AOVs: ") + e.what();
    }
    return *renderError_;
  }

  // Renders the test scene analytically with extra options into AOV folder `name`.
  static std::optional<Aovs> renderVariant(const std::string& name,
                                           const std::vector<std::string>& extra) {
    return renderAovs(dir_->path(), scenePath_, name, kWidth, kHeight, extra);
  }

  static std::vector<bool> coveredMask(const Aovs& a) {
    std::vector<bool> m(std::size_t(a.normal.width) * a.normal.height);
    for (std::size_t i = 0; i < m.size(); ++i) m[i] = glm::length(rgbAt(a.normal, int(i))) > 0.5;
    return m;
  }

  static TempDir* dir_;
  static TestScene* scene_;
  static std::string scenePath_;
  static std::string* renderError_;
  static Aovs* analytic_;
  static Aovs* reference_;
  static bool anyFailed_;
};

TempDir* RenderCli::dir_ = nullptr;
TestScene* RenderCli::scene_ = nullptr;
std::string RenderCli::scenePath_;
std::string* RenderCli::renderError_ = nullptr;
Aovs* RenderCli::analytic_ = nullptr;
Aovs* RenderCli::reference_ = nullptr;
bool RenderCli::anyFailed_ = false;

// 1. The key acceptance check: analytic GPU shading against the CPU's quadrature.
TEST_F(RenderCli, AnalyticMatchesReferenceWithin1Over256OfPeak) {
  ASSERT_EQ(renderOnce(), "");
  const Aovs& a = *analytic_;
  const Aovs& r = *reference_;
  for (const linea::ImageF* img : {&a.diffuse, &a.specular, &r.diffuse, &r.specular}) {
    ASSERT_EQ(img->width, kWidth);
    ASSERT_EQ(img->height, kHeight);
    ASSERT_GE(img->channels, 3);
  }
  // Both runs shade the same G-buffer.
  EXPECT_EQ(linea::compareImages(a.position, r.position).maxAbs, 0.0);
  EXPECT_EQ(linea::compareImages(a.normal, r.normal).maxAbs, 0.0);

  const std::vector<bool> covered = coveredMask(r);
  const auto coveredCount = std::count(covered.begin(), covered.end(), true);
  const std::pair<const char*, std::pair<const linea::ImageF*, const linea::ImageF*>> channels[] = {
      {"diffuse", {&a.diffuse, &r.diffuse}}, {"specular", {&a.specular, &r.specular}}};
  for (const auto& [name, images] : channels) {
    const double peak = peakOf(*images.second);
    ASSERT_GT(peak, 0.0) << name << ": the reference is black";
    // The image must have substance: a good part of the covered pixels above 5% of the peak.
    int lit = 0;
    for (int i = 0; i < kWidth * kHeight; ++i) lit += max3(rgbAt(*images.second, i)) > 0.05 * peak;
    EXPECT_GT(lit, std::string(name) == "diffuse" ? coveredCount / 2 : 300) << name;
    const ErrorStats e = errorIn256ths(*images.first, *images.second, peak, covered);
    std::printf(
        "[ accuracy ] %-8s peak %.5g, error max %.4f/256 at (%d, %d), mean %.5f/256 "
        "(lit pixels: %d of %lld covered)\n",
        name, peak, e.max256, e.worstX, e.worstY, e.mean256, lit,
        static_cast<long long>(coveredCount));
    EXPECT_LE(e.max256, 1.0) << name << ": analytic vs --reference, worst pixel (" << e.worstX
                             << ", " << e.worstY << ")";
    if (e.max256 > 1.0)
      writeDiagnostics(dir_->path(), name, *images.first, *images.second, peak / 256.0);
  }

  // Every shininess of the scene has a highlight in view, so each one's Chebyshev fit is
  // exercised: per material, the specular peak on its pixels and the worst error there.
  const char* materialNames[3] = {"floor n=32", "octahedron n=64", "box n=200"};
  const double specPeak = peakOf(r.specular);
  double matPeak[3] = {0, 0, 0}, matError[3] = {0, 0, 0};
  int matPixels[3] = {0, 0, 0};
  for (int y = 0; y < kHeight; ++y)
    for (int x = 0; x < kWidth; ++x) {
      Hit h;
      if (classify(*scene_, x, y, &h) != Coverage::kInterior) continue;
      const int i = y * kWidth + x, m = h.material;
      ASSERT_TRUE(m >= 0 && m < 3);
      ++matPixels[m];
      matPeak[m] = std::max(matPeak[m], max3(rgbAt(r.specular, i)));
      matError[m] =
          std::max(matError[m], max3(glm::abs(rgbAt(a.specular, i) - rgbAt(r.specular, i))));
    }
  for (int m = 0; m < 3; ++m) {
    std::printf(
        "[ accuracy ] %-16s %5d pixels, specular peak %.3f of the image's, error max "
        "%.4f/256 of the image's peak\n",
        materialNames[m], matPixels[m], matPeak[m] / specPeak, matError[m] * 256.0 / specPeak);
    EXPECT_GT(matPeak[m], 0.3 * specPeak) << materialNames[m] << " has no highlight in view";
  }
}

// 1a. The same check against the test's own shading, which knows the scene only from what it
// wrote into the file: catches what both of linea's paths would share, such as a light placed,
// turned or coloured wrongly by the loader, kd/ks applied wrongly, or the wrong eye. Judged on
// every 4th pixel that lies inside one face, shadowed or not.
TEST_F(RenderCli, AnalyticMatchesIndependentShading) {
  ASSERT_EQ(renderOnce(), "");
  const double diffusePeak = peakOf(reference_->diffuse);
  const double specularPeak = peakOf(reference_->specular);
  int judged = 0, shadowed = 0, bad = 0;
  double worstD = 0.0, worstS = 0.0;
  for (int y = 1; y < kHeight; y += 4)
    for (int x = 1; x < kWidth; x += 4) {
      Hit h;
      if (classify(*scene_, x, y, &h) != Coverage::kInterior) continue;
      bool blocked = false;
      for (const LightDef& l : scene_->lights)
        for (int k = 0; k < 32 && !blocked; ++k)
          blocked = occluded(scene_->triangles, h.point + 1e-6 * h.normal,
                             glm::mix(l.a, l.b, (k + 0.5) / 32));
      shadowed += blocked;
      ++judged;
      const MaterialDef& m = scene_->materials[std::size_t(h.material)];
      const Shade mine = shadeByMidpoints(*scene_, h.point, h.normal, m, 2048);
      const int i = y * kWidth + x;
      const double ed = max3(glm::abs(rgbAt(analytic_->diffuse, i) - mine.diffuse));
      const double es = max3(glm::abs(rgbAt(analytic_->specular, i) - mine.specular));
      worstD = std::max(worstD, ed * 256.0 / diffusePeak);
      worstS = std::max(worstS, es * 256.0 / specularPeak);
      if ((ed * 256.0 > diffusePeak || es * 256.0 > specularPeak) && bad++ < 5)
        ADD_FAILURE() << "pixel (" << x << ", " << y << "), material " << h.material
                      << ": diffuse off by " << ed * 256.0 / diffusePeak << "/256, specular by "
                      << es * 256.0 / specularPeak << "/256";
    }
  std::printf(
      "[ accuracy ] against the test's own midpoint shading: %d pixels judged (%d with "
      "a tube partly hidden); worst diffuse %.4f/256, specular %.4f/256\n",
      judged, shadowed, worstD, worstS);
  EXPECT_EQ(bad, 0);
  EXPECT_GT(judged, 1500);
  EXPECT_GT(shadowed, 20) << "the octahedron's shadow must be judged too";
}

// 1b. No NaN or Inf in any AOV, in either run; beauty = diffuse + specular.
TEST_F(RenderCli, AovsAreFiniteAndConsistent) {
  ASSERT_EQ(renderOnce(), "");
  for (const Aovs* run : {analytic_, reference_}) {
    const linea::ImageF* images[] = {&run->beauty, &run->diffuse, &run->specular, &run->position,
                                     &run->normal};
    for (int k = 0; k < 5; ++k) {
      EXPECT_EQ(images[k]->width, kWidth) << kAovs[k];
      EXPECT_EQ(images[k]->height, kHeight) << kAovs[k];
      EXPECT_EQ(countNonFinite(*images[k]), 0u)
          << kAovs[k] << ".exr of the " << (run == analytic_ ? "analytic" : "reference") << " run";
    }
    // Nothing in the scene emits: beauty is the sum of the two lit terms.
    const double peak = peakOf(run->beauty);
    int inconsistent = 0;
    for (int i = 0; i < kWidth * kHeight; ++i)
      inconsistent +=
          max3(glm::abs(rgbAt(run->beauty, i) - rgbAt(run->diffuse, i) - rgbAt(run->specular, i))) >
          1e-6 * peak;
    EXPECT_EQ(inconsistent, 0) << "pixels where beauty != diffuse + specular";
  }
}

// 1c. The G-buffer AOVs against a ray cast through the same scene and camera: on pixels that
// lie inside one face, position is the hit point and normal the face's unit normal; on
// background pixels normal is 0 (and nothing is shaded).
TEST_F(RenderCli, PositionAndNormalMatchRayCast) {
  ASSERT_EQ(renderOnce(), "");
  const Aovs& a = *analytic_;
  int interior = 0, background = 0, edge = 0;
  int badPosition = 0, badNormal = 0, badBackground = 0;
  double worstPosition = 0.0, worstNormal = 0.0;
  for (int y = 0; y < kHeight; ++y) {
    for (int x = 0; x < kWidth; ++x) {
      const int i = y * kWidth + x;
      Hit h;
      const Coverage c = classify(*scene_, x, y, &h);
      const glm::dvec3 p = rgbAt(a.position, i), n = rgbAt(a.normal, i);
      if (c == Coverage::kEdge) {
        ++edge;
        continue;
      }
      if (c == Coverage::kBackground) {
        ++background;
        const bool ok = n == glm::dvec3(0.0) && rgbAt(a.diffuse, i) == glm::dvec3(0.0) &&
                        rgbAt(a.specular, i) == glm::dvec3(0.0);
        if (!ok && badBackground++ < 5)
          ADD_FAILURE() << "background pixel (" << x << ", " << y << "): normal " << n.x << " "
                        << n.y << " " << n.z;
        continue;
      }
      ++interior;
      const double dp = glm::length(p - h.point);
      const double dn = glm::length(n - h.normal);
      worstPosition = std::max(worstPosition, dp);
      worstNormal = std::max(worstNormal, dn);
      if (dp > 2e-3 && badPosition++ < 5)
        ADD_FAILURE() << "pixel (" << x << ", " << y << "): position " << p.x << " " << p.y << " "
                      << p.z << ", ray cast " << h.point.x << " " << h.point.y << " " << h.point.z;
      if ((dn > 1e-3 || std::abs(glm::length(n) - 1.0) > 1e-4) && badNormal++ < 5)
        ADD_FAILURE() << "pixel (" << x << ", " << y << "): normal " << n.x << " " << n.y << " "
                      << n.z << " (length " << glm::length(n) << "), face normal " << h.normal.x
                      << " " << h.normal.y << " " << h.normal.z;
    }
  }
  std::printf(
      "[ g-buffer ] %d interior, %d background, %d edge pixels; worst |position - ray "
      "cast| %.3g, worst |normal - face normal| %.3g\n",
      interior, background, edge, worstPosition, worstNormal);
  EXPECT_EQ(badPosition, 0);
  EXPECT_EQ(badNormal, 0);
  EXPECT_EQ(badBackground, 0);
  // The view must show both: most of the image is geometry, and some of it is background.
  EXPECT_GT(interior, kWidth * kHeight / 2);
  EXPECT_GT(background, kWidth * kHeight / 50);
}

// 2. The specular error against --reference falls as the Chebyshev degree rises.
TEST_F(RenderCli, SpecularErrorFallsWithChebyshevDegree) {
  ASSERT_EQ(renderOnce(), "");
  const double peak = peakOf(reference_->specular);
  const std::vector<bool> covered = coveredMask(*reference_);
  std::vector<double> errors;
  const int degrees[] = {2, 4, 6, 10};
  for (int d : degrees) {
    const auto aovs =
        renderVariant("cheb" + std::to_string(d), {"--cheb-degree", std::to_string(d)});
    ASSERT_TRUE(aovs);
    const ErrorStats e = errorIn256ths(aovs->specular, reference_->specular, peak, covered);
    std::printf("[ chebyshev] degree %2d: specular error max %.4f/256, mean %.5f/256\n", d,
                e.max256, e.mean256);
    errors.push_back(e.max256);
  }
  EXPECT_GT(errors[0], errors[1]) << "degree 2 vs 4";
  EXPECT_GT(errors[1], errors[2]) << "degree 4 vs 6";
  EXPECT_GT(errors[2], errors[3]) << "degree 6 vs 10";
  EXPECT_GT(errors[0], 10.0 * errors[2]) << "degree 2 vs 6";
  EXPECT_LE(errors[2], 1.0) << "the default degree 6 must be within 1/256";
  EXPECT_LE(errors[3], 1.0) << "degree 10";
  // Degree 2 is far from good enough (DESIGN.md section 7: 15/256 on the integrand).
  EXPECT_GT(errors[0], 1.0);
}

// 3. --method points:N converges to the analytic image.
// Without shadows the midpoint rule is of second order: 4x the points, about 16x less error.
// With shadows every point casts a hard shadow, so in a penumbra the error falls only as 1/N.
TEST_F(RenderCli, PointLightsConvergeToAnalytic) {
  ASSERT_EQ(renderOnce(), "");
  const auto open = renderVariant("analytic-noshadows", {"--no-shadows"});
  ASSERT_TRUE(open);
  const std::vector<bool> covered = coveredMask(*analytic_);
  const int counts[] = {2, 8, 32, 128};
  for (bool shadows : {false, true}) {
    const Aovs& base = shadows ? *analytic_ : *open;
    const double peak = peakOf(base.diffuse);
    const double specPeak = peakOf(base.specular);
    std::vector<ErrorStats> errors;
    for (int n : counts) {
      std::vector<std::string> extra = {"--method", "points:" + std::to_string(n)};
      if (!shadows) extra.push_back("--no-shadows");
      const auto aovs =
          renderVariant("points" + std::to_string(n) + (shadows ? "" : "-noshadows"), extra);
      ASSERT_TRUE(aovs);
      const ErrorStats e = errorIn256ths(aovs->diffuse, base.diffuse, peak, covered);
      const ErrorStats s = errorIn256ths(aovs->specular, base.specular, specPeak, covered);
      std::printf(
          "[ points   ] %s N = %3d: diffuse error max %.4f/256, mean %.5f/256; specular max "
          "%.3f/256, mean %.4f/256\n",
          shadows ? "shadows   " : "no shadows", n, e.max256, e.mean256, s.max256, s.mean256);
      errors.push_back(e);
      EXPECT_EQ(countNonFinite(aovs->diffuse) + countNonFinite(aovs->specular), 0u);
    }
    for (std::size_t k = 1; k < errors.size(); ++k) {
      const double maxRatio = errors[k - 1].max256 / errors[k].max256;
      const double meanRatio = errors[k - 1].mean256 / errors[k].mean256;
      EXPECT_GT(maxRatio, shadows ? 2.5 : 6.0) << "N = " << counts[k] << " vs " << counts[k - 1];
      EXPECT_GT(meanRatio, shadows ? 3.0 : 6.0) << "N = " << counts[k] << " vs " << counts[k - 1];
    }
    EXPECT_GT(errors[0].max256, 2.0) << "two points per tube should be visibly wrong";
    EXPECT_LE(errors[3].max256, shadows ? 1.0 : 0.02) << "N = 128";
  }
}

// ---------------------------------------------------------------------------------------------
// 4. Bad input: exit status, one error line naming the culprit, no output written.

struct BadCase {
  std::string label;
  std::vector<std::string> args;  // after "render"; "@out" and "@aov" are replaced
  std::vector<std::string> mustName;
  int status = 2;
};

TEST_F(RenderCli, BadInputFailsCleanly) {
  TempDir tmp;
  const std::string good = scenePath_;
  const std::string valid = scene_->gltf;
  writeText(tmp / "empty.gltf", "");
  writeText(tmp / "truncated.gltf", valid.substr(0, valid.size() / 2));
  {
    std::string glb = "glTF";
    const std::uint32_t words[2] = {2, 999999};
    glb.append(reinterpret_cast<const char*>(words), 8);
    glb += std::string(40, ' ');
    writeText(tmp / "badlength.glb", glb);
    writeText(tmp / "badmagic.glb", "glTx" + glb.substr(4));
  }
  const std::string hotelGlb = kShared + "/models-real/hotel-room/original/scene.glb";
  ASSERT_TRUE(fs::exists(hotelGlb)) << hotelGlb;
  const auto p = [&](const char* name) { return (tmp / name).string(); };

  const std::vector<BadCase> cases = {
      {"missing scene", {p("nope.gltf")}, {p("nope.gltf")}},
      {"empty file", {p("empty.gltf")}, {p("empty.gltf"), "empty"}},
      {"truncated JSON", {p("truncated.gltf")}, {p("truncated.gltf"), "JSON"}},
      {"glb with bad length", {p("badlength.glb")}, {p("badlength.glb")}},
      {"glb with bad magic", {p("badmagic.glb")}, {p("badmagic.glb")}},
      {"scene is a folder", {tmp.path().string()}, {tmp.path().string()}},
      {"unsupported required extension", {hotelGlb}, {hotelGlb, "EXT_meshopt_compression"}},
      {"unknown option", {good, "--frobnicate"}, {"--frobnicate"}},
      {"size 0x0", {good, "--size", "0x0"}, {"--size"}},
      {"size 100000x100000", {good, "--size", "100000x100000"}, {"--size"}},
      {"size 5000x5000 (too many pixels)", {good, "--size", "5000x5000"}, {"--size"}},
      {"size abc", {good, "--size", "abc"}, {"--size"}},
      {"size without value", {good, "--size"}, {"--size"}},
      {"method points:0", {good, "--method", "points:0"}, {"--method"}},
      {"method foo", {good, "--method", "foo"}, {"--method"}},
      {"cheb-degree 0", {good, "--cheb-degree", "0"}, {"--cheb-degree"}},
      {"tile-size -1", {good, "--tile-size", "-1"}, {"--tile-size"}},
      {"tile-size 257", {good, "--tile-size", "257"}, {"--tile-size"}},
      {"camera 5 of 1", {good, "--camera", "5"}, {good, "--camera"}},
      {"add-light malformed", {good, "--add-light", "1,2:3"}, {"--add-light"}},
      {"add-light beyond float",
       {good, "--add-light", "0,0,0:1e39,0,0:1"},
       {"--add-light", "1e39,0,0", "beyond 1e9"}},
      {"add-light intensity beyond float",
       {good, "--add-light", "0,0,0:1,0,0:1e39"},
       {"--add-light", "intensity"}},
      {"exposure beyond float", {good, "--exposure", "1e39"}, {"--exposure"}},
      {"look-from beyond the coordinate range",
       {good, "--look-from", "2e9,0,0", "--look-at", "0,0,0"},
       {"--look-from", "beyond 1e9"}},
      {"exposure negative", {good, "--exposure", "-1"}, {"--exposure"}},
      {"two scenes", {good, good}, {good}},
      {"no scene argument", {}, {"scene"}},
  };
  int k = 0;
  for (const BadCase& c : cases) {
    SCOPED_TRACE(c.label);
    const fs::path work = tmp / ("case" + std::to_string(k++));
    fs::create_directory(work);
    const fs::path out = work / "out.png";
    const fs::path aov = work / "aov";
    // The case's own arguments last: options are checked as they come, and a missing value
    // must be the last word.
    std::vector<std::string> args = {"render",     "-o",     out.string(), "--aov",
                                     aov.string(), "--size", "64x48"};
    args.insert(args.end(), c.args.begin(), c.args.end());
    const RunResult r = runLinea(args, tmp.path(), work);
    EXPECT_EQ(r.status, c.status) << describe(r);
    const auto errLines = lines(r.err);
    ASSERT_EQ(errLines.size(), 1u) << describe(r);
    EXPECT_EQ(errLines[0].rfind("linea: error: ", 0), 0u) << errLines[0];
    EXPECT_EQ(r.err.back(), '\n');
    for (const std::string& name : c.mustName)
      EXPECT_NE(errLines[0].find(name), std::string::npos)
          << "the message should name '" << name << "': " << errLines[0];
    EXPECT_TRUE(r.out.empty()) << describe(r);
    EXPECT_FALSE(fs::exists(out));
    // Nothing at all is left in the run's folder: no output, no temporary, no EXR.
    EXPECT_EQ(filesIn(work), std::vector<std::string>{}) << describe(r);
  }

  // -o with another extension: refused before anything is rendered.
  {
    const fs::path work = tmp / "jpg";
    fs::create_directory(work);
    const RunResult r = runLinea({"render", good, "-o", (work / "out.jpg").string(), "--aov",
                                  (work / "aov").string(), "--size", "64x48"},
                                 tmp.path(), work);
    EXPECT_EQ(r.status, 2) << describe(r);
    const auto errLines = lines(r.err);
    ASSERT_EQ(errLines.size(), 1u) << describe(r);
    EXPECT_EQ(errLines[0].rfind("linea: error: ", 0), 0u) << errLines[0];
    EXPECT_NE(errLines[0].find("out.jpg"), std::string::npos) << errLines[0];
    EXPECT_EQ(filesIn(work), std::vector<std::string>{});
  }

  // Unknown command.
  {
    const RunResult r = runLinea({"frobnicate", good}, tmp.path(), tmp.path());
    EXPECT_EQ(r.status, 2) << describe(r);
    const auto errLines = lines(r.err);
    ASSERT_EQ(errLines.size(), 1u) << describe(r);
    EXPECT_EQ(errLines[0].rfind("linea: error: ", 0), 0u) << errLines[0];
    EXPECT_NE(errLines[0].find("frobnicate"), std::string::npos) << errLines[0];
  }

  // No command at all: usage on stderr, status 2.
  {
    const RunResult r = runLinea({}, tmp.path(), tmp.path());
    EXPECT_EQ(r.status, 2) << describe(r);
    EXPECT_NE(r.err.find("usage: linea"), std::string::npos) << describe(r);
    EXPECT_TRUE(r.out.empty());
  }
}

TEST_F(RenderCli, HelpPrintsUsageOnStdout) {
  TempDir tmp;
  const std::vector<std::vector<std::string>> helps = {
      {"--help"}, {"-h"}, {"render", "--help"}, {"render", "-h"}, {"render", scenePath_, "--help"}};
  for (const auto& args : helps) {
    const RunResult r = runLinea(args, tmp.path(), tmp.path());
    EXPECT_EQ(r.status, 0) << describe(r);
    EXPECT_TRUE(r.err.empty()) << describe(r);
    EXPECT_EQ(r.out.rfind("usage: linea", 0), 0u) << describe(r);
    if (args[0] == "render") {
      for (const char* option : {"--size", "--aov", "--method", "--cheb-degree", "--reference",
                                 "--json", "--add-light", "--camera", "--exposure"})
        EXPECT_NE(r.out.find(option), std::string::npos) << option << "\n" << describe(r);
    } else {
      EXPECT_NE(r.out.find("render"), std::string::npos) << describe(r);
    }
  }
  EXPECT_EQ(filesIn(tmp.path()), std::vector<std::string>{});
}

// ---------------------------------------------------------------------------------------------
// 5. The success path.

TEST_F(RenderCli, DefaultOutputNameIsSceneStemInCurrentFolder) {
  TempDir tmp;
  fs::create_directory(tmp / "scenes");
  fs::create_directory(tmp / "cwd");
  const fs::path scene = tmp / "scenes" / "my.room.gltf";
  fs::copy_file(scenePath_, scene);
  const RunResult r =
      runLinea({"render", scene.string(), "--size", "160x120"}, tmp.path(), tmp / "cwd");
  ASSERT_EQ(r.status, 0) << describe(r);
  EXPECT_EQ(filesIn(tmp / "cwd"), std::vector<std::string>{"my.room.png"});
  EXPECT_EQ(filesIn(tmp / "scenes"), std::vector<std::string>{"my.room.gltf"});
  const linea::ImageF png = linea::readImageF((tmp / "cwd" / "my.room.png").string());
  EXPECT_EQ(png.width, 160);
  EXPECT_EQ(png.height, 120);
  EXPECT_GT(peakOf(png), 0.5) << "the image is (nearly) black";

  // A relative scene path, and -o into a sub-folder given relative to the current folder.
  const RunResult r2 =
      runLinea({"render", "../scenes/my.room.gltf", "--size", "100x60", "-o", "sub.png"},
               tmp.path(), tmp / "cwd");
  ASSERT_EQ(r2.status, 0) << describe(r2);
  const linea::ImageF png2 = linea::readImageF((tmp / "cwd" / "sub.png").string());
  EXPECT_EQ(png2.width, 100);
  EXPECT_EQ(png2.height, 60);
}

TEST_F(RenderCli, JsonReportAndAddLight) {
  TempDir tmp;
  auto render = [&](const std::string& name, const std::vector<std::string>& extra) {
    std::vector<std::string> args = {
        "render", scenePath_, "-o",    (tmp / (name + ".png")).string(),
        "--size", "160x120",  "--aov", (tmp / name).string(),
        "--json"};
    args.insert(args.end(), extra.begin(), extra.end());
    return runLinea(args, tmp.path(), tmp.path());
  };
  const RunResult plain = render("plain", {});
  ASSERT_EQ(plain.status, 0) << describe(plain);
  json j;
  ASSERT_NO_THROW(j = json::parse(plain.out)) << "stdout is not one JSON object:\n" << plain.out;
  ASSERT_TRUE(j.is_object()) << plain.out;
  for (const char* key : {"triangles", "spheres", "linear_lights", "point_lights", "materials"}) {
    ASSERT_TRUE(j["scene"].contains(key)) << key << "\n" << plain.out;
    EXPECT_TRUE(j["scene"][key].is_number_integer()) << key;
  }
  for (const char* key : {"gbuffer", "lighting", "light_buffer_build", "total"}) {
    ASSERT_TRUE(j["times_ms"].contains(key)) << key << "\n" << plain.out;
    ASSERT_TRUE(j["times_ms"][key].is_number()) << key;
    EXPECT_GE(j["times_ms"][key].get<double>(), 0.0) << key;
  }
  EXPECT_GT(j["times_ms"]["total"].get<double>(), 0.0);
  ASSERT_TRUE(j.contains("renderer") && j["renderer"].is_string()) << plain.out;
  EXPECT_FALSE(j["renderer"].get<std::string>().empty());
  EXPECT_EQ(j["scene"]["triangles"], scene_->triangleCount);
  EXPECT_EQ(j["scene"]["spheres"], 0);
  EXPECT_EQ(j["scene"]["linear_lights"], 2);
  EXPECT_EQ(j["scene"]["point_lights"], 0);
  EXPECT_EQ(j["scene"]["materials"], 3);
  EXPECT_EQ(j["settings"]["sectors"], 72);  // a small scene: the default count
  // Screen tiles' lists by default on a software rasteriser at 72 sectors (defaultTileSize).
  if (j["renderer"].get<std::string>().find("llvmpipe") != std::string::npos) {
    EXPECT_EQ(j["settings"]["tile_size"], 4);
    EXPECT_GT(j["shadows"]["tile_list_entries"].get<std::int64_t>(), 0);
    EXPECT_GT(j["times_ms"]["tile_lists"].get<double>(), 0.0);
  }

  // Two more tubes, given with negative coordinates: counted, and every pixel at least as
  // bright (linear beauty, before exposure), the image as a whole clearly brighter.
  const RunResult more =
      render("more", {"--add-light", "-2,2.5,2:2,2.5,2:3", "--add-light", "-3,2,-3:-3,3,3:1.5"});
  ASSERT_EQ(more.status, 0) << describe(more);
  json j2;
  ASSERT_NO_THROW(j2 = json::parse(more.out)) << more.out;
  EXPECT_EQ(j2["scene"]["linear_lights"], 4);
  const linea::ImageF before = linea::readImageF((tmp / "plain" / "beauty.exr").string());
  const linea::ImageF after = linea::readImageF((tmp / "more" / "beauty.exr").string());
  ASSERT_EQ(before.pixels.size(), after.pixels.size());
  const double peak = peakOf(before);
  int darker = 0;
  for (std::size_t i = 0; i < before.pixels.size(); ++i)
    darker += after.pixels[i] < before.pixels[i] - 1e-5 * peak;
  EXPECT_EQ(darker, 0) << "pixels that got darker when lights were added";
  std::printf("[ add-light] mean linear beauty %.4g -> %.4g\n", meanRgb(before), meanRgb(after));
  EXPECT_GT(meanRgb(after), 1.3 * meanRgb(before));
}

TEST_F(RenderCli, SceneWithoutLightsGetsDefaultLightAndNote) {
  TempDir tmp;
  const std::string box = kShared + "/gltf-samples/Box.gltf";
  const RunResult r = runLinea({"render", box, "-o", (tmp / "box.png").string(), "--size",
                                "160x120", "--aov", (tmp / "aov").string(), "--json"},
                               tmp.path(), tmp.path());
  ASSERT_EQ(r.status, 0) << describe(r);
  int lightNotes = 0;
  for (const std::string& line : lines(r.err))
    if (line.rfind("linea: note: ", 0) == 0 && line.find("light") != std::string::npos)
      ++lightNotes;
  EXPECT_EQ(lightNotes, 1) << r.err;
  EXPECT_EQ(r.err.find("linea: error"), std::string::npos) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["scene"]["linear_lights"], 1);
  const linea::ImageF png = linea::readImageF((tmp / "box.png").string());
  EXPECT_EQ(png.width, 160);
  EXPECT_EQ(png.height, 120);
  // Box.gltf's material is metallic (glTF's default metallicFactor is 1): kd = 0, all
  // specular. The default tube lies above the top face, so only that face is lit (the sides
  // face away from it).
  int bright = 0;
  for (int i = 0; i < png.width * png.height; ++i) bright += max3(rgbAt(png, i)) > 0.1;
  EXPECT_GT(bright, png.width * png.height / 50) << "the box is (nearly) black";
  const Aovs aovs = readAovs(tmp / "aov");
  EXPECT_GT(peakOf(aovs.beauty), 0.0);
  EXPECT_GT(peakOf(aovs.specular), 0.0);
  for (const linea::ImageF* img :
       {&aovs.beauty, &aovs.diffuse, &aovs.specular, &aovs.position, &aovs.normal})
    EXPECT_EQ(countNonFinite(*img), 0u);
}

// The real scenes: render at a small size, status 0, no NaN, not black.
// `sectors`: what the render chooses for the scene where none is named (defaultSectors: 72 for
// small scenes, more for large ones: 216 for the Cornell box's 12k occluders (its 16k triangles,
// some paired into quads), 1440 for the hotel room's 85k).
void renderRealScene(const std::string& scene, const std::vector<std::string>& extra, int sectors) {
  SCOPED_TRACE(scene);
  ASSERT_TRUE(fs::exists(scene)) << scene;
  TempDir tmp;
  std::vector<std::string> args = {"render", scene,     "-o",    (tmp / "out.png").string(),
                                   "--size", "160x120", "--aov", (tmp / "aov").string(),
                                   "--json"};
  args.insert(args.end(), extra.begin(), extra.end());
  const RunResult r = runLinea(args, tmp.path(), tmp.path());
  ASSERT_EQ(r.status, 0) << describe(r);
  EXPECT_EQ(r.err.find("linea: error"), std::string::npos) << r.err;
  json j;
  ASSERT_NO_THROW(j = json::parse(r.out)) << r.out;
  std::printf("[ real     ] %s: %lld triangles, %lld linear lights, %.1f ms total\n",
              fs::path(scene).filename().c_str(),
              static_cast<long long>(j["scene"]["triangles"].get<std::int64_t>()),
              static_cast<long long>(j["scene"]["linear_lights"].get<std::int64_t>()),
              j["times_ms"]["total"].get<double>());
  EXPECT_EQ(j["settings"]["sectors"], sectors);
  if (sectors > 72) {
    EXPECT_EQ(j["settings"]["tile_size"], 0);  // each pixel's own cells
  }
  const linea::ImageF png = linea::readImageF((tmp / "out.png").string());
  EXPECT_EQ(png.width, 160);
  EXPECT_EQ(png.height, 120);
  int bright = 0;
  for (int i = 0; i < png.width * png.height; ++i) bright += max3(rgbAt(png, i)) > 0.1;
  EXPECT_GT(bright, png.width * png.height / 50) << "the image is (nearly) black";
  const Aovs aovs = readAovs(tmp / "aov");
  const linea::ImageF* images[] = {&aovs.beauty, &aovs.diffuse, &aovs.specular, &aovs.position,
                                   &aovs.normal};
  for (int k = 0; k < 5; ++k) EXPECT_EQ(countNonFinite(*images[k]), 0u) << kAovs[k];
  // Shading normals are unit length wherever something was drawn.
  int badNormals = 0;
  for (int i = 0; i < aovs.normal.width * aovs.normal.height; ++i) {
    const double len = glm::length(rgbAt(aovs.normal, i));
    badNormals += len != 0.0 && std::abs(len - 1.0) > 1e-3;
  }
  EXPECT_EQ(badNormals, 0);
}

TEST_F(RenderCli, RealSceneCornellBox) {
  renderRealScene(kShared + "/models-real/cornell-box-nvpro/cornellBox.gltf", {}, 216);
}

TEST_F(RenderCli, RealSceneHotelRoomWithAddedTube) {
  // Millimetres; the room spans x 6791..13274, z -11129..-1134: a tube across its middle.
  renderRealScene(kShared + "/models-real/hotel-room/hotel-room.gltf",
                  {"--add-light", "7500,2000,-6130:12500,2000,-6130:1000"}, 1440);
  // A named count is kept.
  renderRealScene(kShared + "/models-real/hotel-room/hotel-room.gltf",
                  {"--add-light", "7500,2000,-6130:12500,2000,-6130:1000", "--sectors", "36"}, 36);
}

// Every Khronos sample renders lit with the default settings: the default light lights what
// the camera sees (none of them has a light, most face +Z, a single one-sided triangle among
// them). "Lit": not flat, i.e. some pixels clearly bright and a clear spread of values.
class KhronosSample : public ::testing::TestWithParam<const char*> {};

TEST_P(KhronosSample, RendersLitByDefault) {
  const std::string file = kShared + "/gltf-samples/" + GetParam() + ".gltf";
  ASSERT_TRUE(fs::exists(file)) << file;
  TempDir tmp;
  const RunResult r =
      runLinea({"render", file, "-o", (tmp / "out.png").string(), "--size", "80x60"}, tmp.path(),
               tmp.path());
  ASSERT_EQ(r.status, 0) << describe(r);
  const linea::ImageF png = linea::readImageF((tmp / "out.png").string());
  const int pixels = png.width * png.height;
  int bright = 0;
  double lo = 1.0, hi = 0.0;
  for (int i = 0; i < pixels; ++i) {
    const double v = max3(rgbAt(png, i));
    bright += v > 0.125;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  EXPECT_GE(bright, pixels / 100) << "(nearly) black: " << r.err;
  EXPECT_GT(hi - lo, 0.25) << "flat: " << r.err;
}

INSTANTIATE_TEST_SUITE_P(AllOfThem, KhronosSample,
                         ::testing::Values("AnimatedTriangle", "Box", "BoxAnimated", "BoxTextured",
                                           "BoxVertexColors", "Cameras", "MeshPrimitiveModes",
                                           "MultipleScenes", "OrientationTest", "SimpleMeshes",
                                           "SimpleMorph", "SimpleSkin", "SimpleSparseAccessor",
                                           "TextureCoordinateTest", "Triangle",
                                           "TriangleWithoutIndices"));

// The whole set is the folder: a sample added to ../shared must be added above.
TEST(KhronosSamples, TheListAboveIsTheFolder) {
  int count = 0;
  for (const auto& e : fs::directory_iterator(kShared + "/gltf-samples"))
    count += e.path().extension() == ".gltf";
  EXPECT_EQ(count, 16);
}

// A .gltf whose "extras" holds 200,000 nested arrays overflowed the stack in the recursive
// JSON parse (a segmentation fault): one line and status 2, no output.
TEST_F(RenderCli, DeeplyNestedJsonIsBadInputNotACrash) {
  TempDir tmp;
  std::ifstream in(kShared + "/gltf-samples/Triangle.gltf");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto close = text.rfind('}');
  ASSERT_NE(close, std::string::npos);
  const std::size_t depth = 200000;
  text = text.substr(0, close) + ",\"extras\": " + std::string(depth, '[') +
         std::string(depth, ']') + "}\n";
  const fs::path file = tmp / "nested.gltf";
  std::ofstream(file) << text;
  const RunResult r =
      runLinea({"render", file.string(), "-o", (tmp / "out.png").string()}, tmp.path(), tmp.path());
  EXPECT_EQ(r.status, 2) << describe(r);
  ASSERT_EQ(lines(r.err).size(), 1u) << describe(r);
  EXPECT_EQ(r.err.rfind("linea: error: " + file.string() + ": ", 0), 0u) << r.err;
  EXPECT_NE(r.err.find("nested deeper than"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(tmp / "out.png"));
}

// The tubes: an added light in front of a box, drawn with its radius. On the tube's pixels the
// beauty is I / (2 radius), diffuse and specular are zero, position and normal are the
// cylinder's surface, and the picture is white; every other pixel is what it is with
// --hide-lights (the tube lights and shadows nothing, and the exposure does not change).
TEST(RenderCliLamps, TubesAreDrawnAsEmissionOnly) {
  TempDir tmp;
  const std::string box = kShared + "/gltf-samples/Box.gltf";
  const glm::dvec3 a(-0.8, 0.55, 0.9), b(0.8, 0.55, 0.9);
  const double radius = 0.05, intensity = 2.0;
  auto render = [&](const std::string& name, bool hide) {
    std::vector<std::string> args = {"render",
                                     box,
                                     "-o",
                                     (tmp / (name + ".png")).string(),
                                     "--size",
                                     "160x120",
                                     "--aov",
                                     (tmp / name).string(),
                                     "--json",
                                     "--look-from",
                                     "0,0.3,3",
                                     "--look-at",
                                     "0,0.3,0",
                                     "--add-light",
                                     "-0.8,0.55,0.9:0.8,0.55,0.9:2:0.05",
                                     "--add-light",
                                     "-1,2,2:1,2,2:3"};
    if (hide) args.push_back("--hide-lights");
    const RunResult r = runLinea(args, tmp.path(), tmp.path());
    EXPECT_EQ(r.status, 0) << describe(r);
    return json::parse(r.out);
  };
  const json drawn = render("drawn", false), hidden = render("hidden", true);
  EXPECT_EQ(drawn["settings"]["exposure"], hidden["settings"]["exposure"]);
  EXPECT_TRUE(drawn["settings"]["draw_lights"].get<bool>());
  EXPECT_FALSE(hidden["settings"]["draw_lights"].get<bool>());
  const Aovs d = readAovs(tmp / "drawn"), h = readAovs(tmp / "hidden");
  const linea::ImageF pd = linea::readImageF((tmp / "drawn.png").string());
  const linea::ImageF ph = linea::readImageF((tmp / "hidden.png").string());
  const glm::dvec3 axis = glm::normalize(b - a);
  auto offAxis = [&](const glm::dvec3& p) {
    const glm::dvec3 v = p - a;
    return v - glm::dot(v, axis) * axis;
  };
  int tube = 0, hiddenNearLine = 0, changed = 0;
  for (int i = 0; i < d.beauty.width * d.beauty.height; ++i) {
    const glm::dvec3 p = rgbAt(d.position, i), q = rgbAt(h.position, i);
    if (d.position.pixels[std::size_t(i) * d.position.channels + 3] > 0.0f &&
        glm::length(offAxis(p)) < 1.01 * radius) {
      ++tube;
      const double expected = intensity / (2.0 * radius);
      const glm::dvec3 e = rgbAt(d.beauty, i);
      EXPECT_NEAR(e.x, expected, 2e-3 * expected) << "pixel " << i;
      EXPECT_EQ(max3(rgbAt(d.diffuse, i)), 0.0) << "pixel " << i;
      EXPECT_EQ(max3(rgbAt(d.specular, i)), 0.0) << "pixel " << i;
      const glm::dvec3 n = rgbAt(d.normal, i);
      const double along = std::abs(glm::dot(n, axis));
      // The side's normal points away from the axis; a cap's along it.
      if (along < 0.5) {
        EXPECT_GT(glm::dot(n, glm::normalize(offAxis(p))), 0.99) << "pixel " << i;
      }
      EXPECT_GE(max3(rgbAt(pd, i)), 250.0 / 255.0) << "not white at pixel " << i;
    }
    if (h.position.pixels[std::size_t(i) * h.position.channels + 3] > 0.0f &&
        glm::length(offAxis(q)) < 1.01 * radius)
      ++hiddenNearLine;
    if (p == q && rgbAt(d.beauty, i) != rgbAt(h.beauty, i)) ++changed;
    if (p == q && rgbAt(pd, i) != rgbAt(ph, i)) ++changed;
  }
  EXPECT_GT(tube, 40) << "the tube covers too few pixels";
  EXPECT_EQ(hiddenNearLine, 0) << "--hide-lights still draws the tube";
  EXPECT_EQ(changed, 0) << "pixels off the tube that changed when it was drawn";
}

TEST(RenderCliLamps, BadRadiusIsAUsageError) {
  TempDir tmp;
  for (const char* light : {"0,0,0:1,0,0:1:0", "0,0,0:1,0,0:1:-2", "0,0,0:1,0,0:1:x",
                            "0,0,0:1,0,0:1:1:2", "0,0,0:1,0,0:1:2e9"}) {
    const RunResult r = runLinea({"render", kShared + "/gltf-samples/Box.gltf", "-o",
                                  (tmp / "out.png").string(), "--add-light", light},
                                 tmp.path(), tmp.path());
    EXPECT_EQ(r.status, 2) << light << ": " << describe(r);
    EXPECT_EQ(lines(r.err).size(), 1u) << describe(r);
    EXPECT_FALSE(fs::exists(tmp / "out.png"));
  }
}

}  // namespace
