// Support for the end-to-end tests of the `linea` program: temporary folders, running the
// program with captured output, reading AOVs back, error statistics in 1/256 of a peak, a glTF
// writer for scenes the tests make themselves, and a brute-force ray cast through them.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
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

#include "io/image_io.h"

namespace clitest {

namespace fs = std::filesystem;
using nlohmann::json;

inline const std::string kShared = LINEA_SHARED_DIR;

// ---------------------------------------------------------------------------------------------
// Files, folders and running the program

inline std::string readText(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

inline void writeText(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
  ASSERT_TRUE(out.good()) << "cannot write " << p;
}

// A fresh folder under the system's temporary folder, removed at the end unless the test
// failed or LINEA_KEEP_TEST_FILES is set (then it is kept and named, so the images can be
// looked at).
class TempDir {
 public:
  TempDir() {
    static std::atomic<int> counter{0};
    std::random_device rd;
    for (int attempt = 0; attempt < 100; ++attempt) {
      const fs::path p = fs::temp_directory_path() /
                         ("linea_cli_test_" + std::to_string(::getpid()) + "_" +
                          std::to_string(counter++) + "_" + std::to_string(rd() % 1000000));
      std::error_code ec;
      if (fs::create_directory(p, ec)) {
        path_ = p;
        return;
      }
    }
    ADD_FAILURE() << "cannot create a temporary folder";
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  ~TempDir() {
    if (path_.empty()) return;
    if (keep_ || ::testing::Test::HasFailure() || std::getenv("LINEA_KEEP_TEST_FILES")) {
      std::printf("[ kept    ] %s\n", path_.c_str());
      return;
    }
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  void keep() { keep_ = true; }
  const fs::path& path() const { return path_; }
  fs::path operator/(const std::string& name) const { return path_ / name; }

 private:
  fs::path path_;
  bool keep_ = false;
};

inline std::string shellQuote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

struct RunResult {
  int status = -1;  // exit status; 128 + signal if killed by a signal
  std::string out, err;
  std::string command;
};

// Runs `linea ARGS...` with the working directory `cwd`; stdout and stderr go to files in
// `captureDir`. The status is the program's exit status. `prefix` (shell words, e.g. xvfb-run
// and its options, or env -u DISPLAY) goes before the program.
inline RunResult runLinea(const std::vector<std::string>& args, const fs::path& captureDir,
                          const fs::path& cwd = {}, const std::string& prefix = {}) {
  static std::atomic<int> counter{0};
  const int k = counter++;
  const fs::path outFile = captureDir / ("stdout_" + std::to_string(k) + ".txt");
  const fs::path errFile = captureDir / ("stderr_" + std::to_string(k) + ".txt");
  std::string cmd = (prefix.empty() ? "" : prefix + " ") + shellQuote(LINEA_BINARY);
  for (const std::string& a : args) cmd += " " + shellQuote(a);
  RunResult r;
  r.command = cmd;
  std::string full = cmd + " >" + shellQuote(outFile.string()) + " 2>" +
                     shellQuote(errFile.string()) + " </dev/null";
  if (!cwd.empty()) full = "cd " + shellQuote(cwd.string()) + " && " + full;
  const int raw = std::system(full.c_str());
  if (raw == -1) {
    r.status = -1;
  } else if (WIFEXITED(raw)) {
    r.status = WEXITSTATUS(raw);
  } else if (WIFSIGNALED(raw)) {
    r.status = 128 + WTERMSIG(raw);
  }
  r.out = readText(outFile);
  r.err = readText(errFile);
  std::error_code ec;
  fs::remove(outFile, ec);
  fs::remove(errFile, ec);
  return r;
}

inline std::string describe(const RunResult& r) {
  return "command: " + r.command + "\nstatus: " + std::to_string(r.status) + "\nstderr:\n" + r.err +
         "stdout:\n" + r.out.substr(0, 2000);
}

inline std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) out.push_back(line);
  return out;
}

inline std::vector<std::string> filesIn(const fs::path& dir) {
  std::vector<std::string> names;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return names;
  for (const auto& e : fs::recursive_directory_iterator(dir, ec))
    names.push_back(fs::relative(e.path(), dir, ec).string());
  std::sort(names.begin(), names.end());
  return names;
}

// ---------------------------------------------------------------------------------------------
// Images

inline const char* const kAovs[] = {"beauty", "diffuse", "specular", "position", "normal"};

struct Aovs {
  linea::ImageF beauty, diffuse, specular, position, normal;
};

inline Aovs readAovs(const fs::path& dir) {
  Aovs a;
  a.beauty = linea::readImageF((dir / "beauty.exr").string());
  a.diffuse = linea::readImageF((dir / "diffuse.exr").string());
  a.specular = linea::readImageF((dir / "specular.exr").string());
  a.position = linea::readImageF((dir / "position.exr").string());
  a.normal = linea::readImageF((dir / "normal.exr").string());
  int k = 0;
  for (const linea::ImageF* img : {&a.beauty, &a.diffuse, &a.specular, &a.position, &a.normal}) {
    if (img->channels < 3 || img->width != a.beauty.width || img->height != a.beauty.height)
      throw linea::ImageError(
          (dir / kAovs[k]).string() + ".exr: expected RGB of " + std::to_string(a.beauty.width) +
          "x" + std::to_string(a.beauty.height) + ", got " + std::to_string(img->channels) +
          " channel(s) of " + std::to_string(img->width) + "x" + std::to_string(img->height));
    ++k;
  }
  return a;
}

inline std::size_t countNonFinite(const linea::ImageF& img) {
  return static_cast<std::size_t>(std::count_if(img.pixels.begin(), img.pixels.end(),
                                                [](float v) { return !std::isfinite(v); }));
}

// Max over pixels and the first three channels.
inline double peakOf(const linea::ImageF& img) {
  double peak = 0.0;
  for (int i = 0; i < img.width * img.height; ++i)
    for (int c = 0; c < std::min(3, img.channels); ++c)
      peak = std::max(peak, double(img.pixels[std::size_t(i) * img.channels + c]));
  return peak;
}

inline glm::dvec3 rgbAt(const linea::ImageF& img, int i) {
  const std::size_t o = std::size_t(i) * std::size_t(img.channels);
  return {img.pixels[o], img.pixels[o + 1], img.pixels[o + 2]};
}

inline double max3(const glm::dvec3& v) {
  return std::max(v.x, std::max(v.y, v.z));
}

inline double meanRgb(const linea::ImageF& img) {
  double sum = 0.0;
  for (int i = 0; i < img.width * img.height; ++i) {
    const glm::dvec3 c = rgbAt(img, i);
    sum += c.r + c.g + c.b;
  }
  return sum / (3.0 * img.width * img.height);
}

// |a - b| over pixels and the first three channels, in units of 1/256 of `peak`. The mean is
// over the pixels where `mask` is set (all if empty). A non-finite difference is infinite.
// Pixels where a surface was drawn (the normal AOV is 0 on the background).
inline std::vector<bool> coveredPixels(const Aovs& a) {
  std::vector<bool> m(std::size_t(a.normal.width) * a.normal.height);
  for (std::size_t i = 0; i < m.size(); ++i) m[i] = glm::length(rgbAt(a.normal, int(i))) > 0.5;
  return m;
}

// DESIGN's acceptance measure: over lit pixels (covered, and lit in `unshadowed`), the fraction
// within 1/256 of the image's peak and the largest error, in 1/256.
struct Agreement {
  std::size_t lit = 0, within = 0;
  double max256 = 0.0;
};

inline Agreement agreement(const linea::ImageF& got, const linea::ImageF& want,
                           const linea::ImageF& unshadowed, const std::vector<bool>& mask) {
  Agreement a;
  const double peak = std::max(peakOf(want), 1e-30);
  for (int i = 0; i < got.width * got.height; ++i) {
    if (!mask[std::size_t(i)] || !(max3(rgbAt(unshadowed, i)) > 0.0)) continue;
    ++a.lit;
    const double e = max3(glm::abs(rgbAt(got, i) - rgbAt(want, i))) * 256.0 / peak;
    a.within += e <= 1.0;
    a.max256 = std::max(a.max256, std::isfinite(e) ? e : 1e30);
  }
  return a;
}

struct ErrorStats {
  double max256 = 0.0;
  double mean256 = 0.0;
  int worstX = -1, worstY = -1;
};

inline ErrorStats errorIn256ths(const linea::ImageF& a, const linea::ImageF& b, double peak,
                                const std::vector<bool>& mask = {}) {
  ErrorStats s;
  if (a.width != b.width || a.height != b.height || a.channels < 3 || b.channels < 3) {
    s.max256 = std::numeric_limits<double>::infinity();
    return s;
  }
  double sum = 0.0, worst = -1.0;
  std::size_t n = 0;
  for (int i = 0; i < a.width * a.height; ++i) {
    const glm::dvec3 d = glm::abs(rgbAt(a, i) - rgbAt(b, i));
    double e = max3(d);
    if (!std::isfinite(e)) e = std::numeric_limits<double>::infinity();
    if (e > worst) {
      worst = e;
      s.worstX = i % a.width;
      s.worstY = i / a.width;
    }
    if (mask.empty() || mask[std::size_t(i)]) {
      sum += d.x + d.y + d.z;
      n += 3;
    }
  }
  s.max256 = std::max(worst, 0.0);
  s.max256 *= 256.0 / peak;
  s.mean256 = n ? sum / double(n) * 256.0 / peak : 0.0;
  return s;
}

// For a failing comparison: writes NAME_actual.png, NAME_expected.png (both scaled to the
// expected image's peak, gamma 2) and NAME_difference.png (`scale` maps to white) into dir.
inline void writeDiagnostics(const fs::path& dir, const std::string& name,
                             const linea::ImageF& actual, const linea::ImageF& expected,
                             double scale) {
  try {
    const double peak = std::max(peakOf(expected), 1e-30);
    auto toPng = [&](const linea::ImageF& img) {
      linea::Image8 out;
      out.width = img.width;
      out.height = img.height;
      out.channels = 4;
      out.pixels.resize(std::size_t(img.width) * img.height * 4);
      for (int i = 0; i < img.width * img.height; ++i) {
        const glm::dvec3 c = rgbAt(img, i) / peak;
        for (int k = 0; k < 3; ++k)
          out.pixels[std::size_t(i) * 4 + std::size_t(k)] =
              std::uint8_t(std::clamp(std::sqrt(std::max(c[k], 0.0)) * 255.0, 0.0, 255.0));
        out.pixels[std::size_t(i) * 4 + 3] = 255;
      }
      return out;
    };
    linea::writePng((dir / (name + "_actual.png")).string(), toPng(actual));
    linea::writePng((dir / (name + "_expected.png")).string(), toPng(expected));
    linea::writePng((dir / (name + "_difference.png")).string(),
                    linea::differenceImage(actual, expected, scale));
    std::printf("[ images  ] %s/%s_{actual,expected,difference}.png\n", dir.c_str(), name.c_str());
  } catch (const linea::ImageError& e) {
    std::printf("cannot write diagnostics: %s\n", e.what());
  }
}

// ---------------------------------------------------------------------------------------------
// A small glTF writer: meshes (flat-shaded convex polygons), Phong materials, linear lights,
// one perspective camera; one buffer as a base64 data URI. It keeps the world-space triangles
// for the ray cast below.

// Renders `scene` into dir/NAME.png and its AOVs into dir/NAME/ with extra options; the AOVs,
// or nothing (with a test failure) when the run fails.
inline std::optional<Aovs> renderAovs(const fs::path& dir, const std::string& scene,
                                      const std::string& name, int width, int height,
                                      const std::vector<std::string>& extra = {}) {
  std::vector<std::string> args = {"render", scene,
                                   "-o",     (dir / (name + ".png")).string(),
                                   "--size", std::to_string(width) + "x" + std::to_string(height),
                                   "--aov",  (dir / name).string()};
  args.insert(args.end(), extra.begin(), extra.end());
  const RunResult r = runLinea(args, dir);
  EXPECT_EQ(r.status, 0) << describe(r);
  if (r.status != 0) return std::nullopt;
  try {
    return readAovs(dir / name);
  } catch (const linea::ImageError& e) {
    ADD_FAILURE() << e.what();
    return std::nullopt;
  }
}

inline std::string base64(const std::vector<unsigned char>& bytes) {
  static const char* table = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = unsigned(bytes[i]) << 16 | unsigned(bytes[i + 1]) << 8 | bytes[i + 2];
    for (int s = 18; s >= 0; s -= 6) out += table[(v >> s) & 63];
  }
  if (i + 1 == bytes.size()) {
    const unsigned v = unsigned(bytes[i]) << 16;
    out += table[(v >> 18) & 63];
    out += table[(v >> 12) & 63];
    out += "==";
  } else if (i + 2 == bytes.size()) {
    const unsigned v = unsigned(bytes[i]) << 16 | unsigned(bytes[i + 1]) << 8;
    out += table[(v >> 18) & 63];
    out += table[(v >> 12) & 63];
    out += table[(v >> 6) & 63];
    out += '=';
  }
  return out;
}

struct Triangle {
  glm::dvec3 a, b, c;
  glm::dvec3 normal;  // unit, outward
  int face;           // planar polygon it belongs to
  int material;
};

// What the file says, as the test understands DESIGN.md section 4 (for its own shading).
struct LightDef {
  glm::dvec3 a, b;       // world-space end points
  glm::dvec3 intensity;  // colour * intensity, per unit length
};

struct MaterialDef {
  glm::dvec3 kd, ks;
  double shininess;
};

struct PinholeCamera {
  glm::dvec3 eye, x, y, z;  // z points backwards (the camera looks down -z)
  double yfov = 0.8;
};

class GltfBuilder {
 public:
  GltfBuilder() {
    doc_["asset"] = {{"version", "2.0"}, {"generator", "linea render_cli_test"}};
    doc_["extensionsUsed"] = json::array({"LINEA_lights_linear", "LINEA_materials_phong"});
    doc_["extensions"]["LINEA_lights_linear"]["lights"] = json::array();
  }

  int addMaterial(const std::string& name, const glm::vec3& kd, const glm::vec3& ks,
                  double shininess) {
    json m;
    m["name"] = name;
    m["pbrMetallicRoughness"] = {{"baseColorFactor", {kd.r, kd.g, kd.b, 1.0}},
                                 {"metallicFactor", 0.0}};
    m["extensions"]["LINEA_materials_phong"] = {{"diffuse", {kd.r, kd.g, kd.b}},
                                                {"specular", {ks.r, ks.g, ks.b}},
                                                {"shininess", shininess}};
    doc_["materials"].push_back(m);
    materials_.push_back({glm::dvec3(kd), glm::dvec3(ks), shininess});
    return int(doc_["materials"].size()) - 1;
  }

  // Convex planar polygons of a convex solid (or of a sheet: `inside` is any point on the
  // back side of every face); each is turned to face away from `inside` and fan-triangulated
  // with its own vertices and flat normal.
  void addSolid(const std::string& name, const std::vector<std::vector<glm::dvec3>>& polygons,
                const glm::dvec3& inside, int material) {
    std::vector<float> positions, normals;
    std::vector<std::uint32_t> indices;
    glm::dvec3 lo(1e30), hi(-1e30);
    for (std::vector<glm::dvec3> poly : polygons) {
      glm::dvec3 n = glm::normalize(glm::cross(poly[1] - poly[0], poly[2] - poly[0]));
      if (glm::dot(n, poly[0] - inside) < 0.0) {
        std::reverse(poly.begin(), poly.end());
        n = -n;
      }
      const auto base = std::uint32_t(positions.size() / 3);
      for (const glm::dvec3& p : poly) {
        positions.insert(positions.end(), {float(p.x), float(p.y), float(p.z)});
        normals.insert(normals.end(), {float(n.x), float(n.y), float(n.z)});
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
      }
      for (std::size_t k = 1; k + 1 < poly.size(); ++k) {
        indices.insert(indices.end(), {base, base + std::uint32_t(k), base + std::uint32_t(k + 1)});
        triangles_.push_back({poly[0], poly[k], poly[k + 1], n, faceCount_, material});
      }
      ++faceCount_;
    }
    addNode(meshNode(name, positions, normals, indices, lo, hi, material));
  }

  // A UV sphere (smooth normals, `segments` around Y, `rings` from pole to pole). With
  // `exact`, the node declares LINEA_occluder's exact sphere, which shadows instead of the
  // triangles; the triangles are still recorded for the test's ray casts.
  void addSphere(const std::string& name, const glm::dvec3& centre, double radius, int material,
                 int segments, int rings, bool exact) {
    std::vector<float> positions, normals;
    std::vector<std::uint32_t> indices;
    std::vector<glm::dvec3> points;
    for (int j = 0; j <= rings; ++j)
      for (int i = 0; i <= segments; ++i) {
        const double th = M_PI * j / rings, ph = 2.0 * M_PI * i / segments;
        const glm::dvec3 n(std::sin(th) * std::cos(ph), std::cos(th), -std::sin(th) * std::sin(ph));
        points.push_back(centre + radius * n);
        positions.insert(positions.end(),
                         {float(points.back().x), float(points.back().y), float(points.back().z)});
        normals.insert(normals.end(), {float(n.x), float(n.y), float(n.z)});
      }
    const auto at = [&](int i, int j) { return std::uint32_t(j * (segments + 1) + i); };
    for (int j = 0; j < rings; ++j)
      for (int i = 0; i < segments; ++i) {
        const std::uint32_t q[4] = {at(i, j), at(i, j + 1), at(i + 1, j + 1), at(i + 1, j)};
        for (const auto& t : {std::array<int, 3>{0, 1, 2}, std::array<int, 3>{0, 2, 3}}) {
          const glm::dvec3 a = points[q[t[0]]], b = points[q[t[1]]], c = points[q[t[2]]];
          const glm::dvec3 n = glm::cross(b - a, c - a);
          if (glm::dot(n, n) < 1e-24) continue;  // the poles' degenerate triangles
          indices.insert(indices.end(), {q[t[0]], q[t[1]], q[t[2]]});
          triangles_.push_back({a, b, c, glm::normalize(n), faceCount_++, material});
        }
      }
    json node = meshNode(name, positions, normals, indices, centre - glm::dvec3(radius),
                         centre + glm::dvec3(radius), material);
    if (exact) {
      node["extensions"]["LINEA_occluder"] = {
          {"sphere", {{"center", {centre.x, centre.y, centre.z}}, {"radius", radius}}}};
      if (std::find(doc_["extensionsUsed"].begin(), doc_["extensionsUsed"].end(),
                    "LINEA_occluder") == doc_["extensionsUsed"].end())
        doc_["extensionsUsed"].push_back("LINEA_occluder");
    }
    addNode(node);
  }

  // A linear light of the given length on the local X axis of a node at `at`, turned by `q`.
  void addLinearLight(const std::string& name, const glm::vec3& color, double intensity,
                      double length, const glm::dvec3& at, const glm::dquat& q) {
    json& list = doc_["extensions"]["LINEA_lights_linear"]["lights"];
    list.push_back({{"name", name},
                    {"color", {color.r, color.g, color.b}},
                    {"intensity", intensity},
                    {"length", length}});
    const int index = int(list.size()) - 1;
    const glm::dvec3 half = q * glm::dvec3(0.5 * length, 0.0, 0.0);
    lights_.push_back({at - half, at + half, glm::dvec3(color) * intensity});
    addNode({{"name", name},
             {"translation", {at.x, at.y, at.z}},
             {"rotation", {q.x, q.y, q.z, q.w}},
             {"extensions", {{"LINEA_lights_linear", {{"light", index}}}}}});
  }

  // Sets "emission" ("isotropic" or "cylinder", or anything a test wants the loader to reject)
  // on every linear light added so far.
  void setLinearLightEmission(const std::string& emission) {
    for (json& l : doc_["extensions"]["LINEA_lights_linear"]["lights"]) l["emission"] = emission;
  }

  // A perspective camera at `eye` looking at `target` (world up +Y), given as a node matrix.
  PinholeCamera addCamera(const glm::dvec3& eye, const glm::dvec3& target, double yfov,
                          double aspect) {
    PinholeCamera c;
    c.eye = eye;
    c.z = glm::normalize(eye - target);
    c.x = glm::normalize(glm::cross(glm::dvec3(0, 1, 0), c.z));
    c.y = glm::cross(c.z, c.x);
    c.yfov = yfov;
    doc_["cameras"].push_back(
        {{"type", "perspective"},
         {"perspective",
          {{"yfov", yfov}, {"aspectRatio", aspect}, {"znear", 0.05}, {"zfar", 100.0}}}});
    addNode({{"name", "camera"},
             {"camera", int(doc_["cameras"].size()) - 1},
             {"matrix",
              {c.x.x, c.x.y, c.x.z, 0.0, c.y.x, c.y.y, c.y.z, 0.0, c.z.x, c.z.y, c.z.z, 0.0, eye.x,
               eye.y, eye.z, 1.0}}});
    return c;
  }

  std::string text() const {
    json doc = doc_;
    json buffer = {{"byteLength", bin_.size()},
                   {"uri", "data:application/octet-stream;base64," + base64(bin_)}};
    doc["buffers"] = json::array({buffer});
    doc["scenes"] = json::array({json{{"nodes", rootNodes_}}});
    doc["scene"] = 0;
    return doc.dump(1);
  }

  const std::vector<Triangle>& triangles() const { return triangles_; }
  const std::vector<LightDef>& lights() const { return lights_; }
  const std::vector<MaterialDef>& materials() const { return materials_; }

 private:
  // A mesh of one indexed triangle list (positions with bounds lo..hi, normals) and a node
  // that refers to it, not yet added.
  json meshNode(const std::string& name, const std::vector<float>& positions,
                const std::vector<float>& normals, const std::vector<std::uint32_t>& indices,
                const glm::dvec3& lo, const glm::dvec3& hi, int material) {
    const auto count = positions.size() / 3;
    const int pos = addAccessor(positions.data(), positions.size() * 4, 5126, count, "VEC3");
    doc_["accessors"][std::size_t(pos)]["min"] = {lo.x, lo.y, lo.z};
    doc_["accessors"][std::size_t(pos)]["max"] = {hi.x, hi.y, hi.z};
    const int nrm = addAccessor(normals.data(), normals.size() * 4, 5126, count, "VEC3");
    const int idx = addAccessor(indices.data(), indices.size() * 4, 5125, indices.size(), "SCALAR");
    json prim = {{"attributes", {{"POSITION", pos}, {"NORMAL", nrm}}},
                 {"indices", idx},
                 {"material", material},
                 {"mode", 4}};
    doc_["meshes"].push_back({{"name", name}, {"primitives", json::array({prim})}});
    return {{"name", name}, {"mesh", int(doc_["meshes"].size()) - 1}};
  }

  int addAccessor(const void* data, std::size_t bytes, int componentType, std::size_t count,
                  const char* type) {
    const std::size_t offset = bin_.size();
    const auto* p = static_cast<const unsigned char*>(data);
    bin_.insert(bin_.end(), p, p + bytes);
    doc_["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", offset}, {"byteLength", bytes}});
    doc_["accessors"].push_back({{"bufferView", int(doc_["bufferViews"].size()) - 1},
                                 {"componentType", componentType},
                                 {"count", count},
                                 {"type", type}});
    return int(doc_["accessors"].size()) - 1;
  }

  void addNode(const json& node) {
    doc_["nodes"].push_back(node);
    rootNodes_.push_back(int(doc_["nodes"].size()) - 1);
  }

  json doc_;
  std::vector<unsigned char> bin_;
  std::vector<int> rootNodes_;
  std::vector<Triangle> triangles_;
  std::vector<LightDef> lights_;
  std::vector<MaterialDef> materials_;
  int faceCount_ = 0;
};

// Ray cast through the test scene: the face hit first, and where.
struct Hit {
  int face = -1;
  int material = -1;
  double t = std::numeric_limits<double>::infinity();
  glm::dvec3 point{0.0}, normal{0.0};
};

inline Hit castRay(const std::vector<Triangle>& tris, const glm::dvec3& o, const glm::dvec3& d) {
  Hit best;
  for (const Triangle& tr : tris) {
    const glm::dvec3 e1 = tr.b - tr.a, e2 = tr.c - tr.a;
    const glm::dvec3 p = glm::cross(d, e2);
    const double det = glm::dot(e1, p);
    if (std::abs(det) < 1e-14) continue;
    const glm::dvec3 s = o - tr.a;
    const double uu = glm::dot(s, p) / det;
    if (uu < 0.0 || uu > 1.0) continue;
    const glm::dvec3 q = glm::cross(s, e1);
    const double vv = glm::dot(d, q) / det;
    if (vv < 0.0 || uu + vv > 1.0) continue;
    const double t = glm::dot(e2, q) / det;
    if (t > 1e-9 && t < best.t) {
      best.t = t;
      best.face = tr.face;
      best.material = tr.material;
      best.point = o + t * d;
      best.normal = tr.normal;
    }
  }
  return best;
}

// Whether the segment p -> x crosses a triangle of the scene strictly between its ends.
inline bool occluded(const std::vector<Triangle>& tris, const glm::dvec3& p, const glm::dvec3& x) {
  const glm::dvec3 d = x - p;
  return castRay(tris, p + 1e-7 * d, d).t < 1.0 - 1e-7;
}

}  // namespace clitest
