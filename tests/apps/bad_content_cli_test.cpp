// Bad scene content end to end: a valid one-triangle glTF with an external buffer, broken one
// way at a time (buffers, accessors, indices, NaN positions, lights, materials, extensions,
// camera), and malformed NFF files. Each must exit with status 2 and one line that names the
// file and the problem, write nothing, and not crash.
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>

#include "apps/cli_support.h"

namespace clitest {
namespace {

struct Triangle3 {
  std::vector<float> positions = {-1, 0, -1, 1, 0, -1, 0, 0, 1};
  std::vector<float> normals = {0, 1, 0, 0, 1, 0, 0, 1, 0};
  std::vector<std::uint16_t> indices = {0, 2, 1};
};

// A valid scene: a floor triangle under a linear light, its buffer in tri.bin.
struct ValidScene {
  json doc;
  std::vector<unsigned char> bin;
  ValidScene() {
    const Triangle3 t;
    auto append = [&](const void* p, std::size_t n) {
      const auto* b = static_cast<const unsigned char*>(p);
      bin.insert(bin.end(), b, b + n);
      while (bin.size() % 4) bin.push_back(0);
    };
    append(t.positions.data(), t.positions.size() * 4);
    append(t.normals.data(), t.normals.size() * 4);
    append(t.indices.data(), t.indices.size() * 2);
    doc = json::parse(R"({
      "asset": {"version": "2.0"},
      "extensionsUsed": ["LINEA_lights_linear", "LINEA_materials_phong"],
      "extensions": {"LINEA_lights_linear": {"lights": [
        {"name": "tube", "color": [1, 1, 1], "intensity": 2.0, "length": 1.0}]}},
      "buffers": [{"uri": "tri.bin", "byteLength": 80}],
      "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36},
                      {"buffer": 0, "byteOffset": 36, "byteLength": 36},
                      {"buffer": 0, "byteOffset": 72, "byteLength": 6}],
      "accessors": [
        {"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
         "min": [-1, 0, -1], "max": [1, 0, 1]},
        {"bufferView": 1, "componentType": 5126, "count": 3, "type": "VEC3"},
        {"bufferView": 2, "componentType": 5123, "count": 3, "type": "SCALAR"}],
      "materials": [{"extensions": {"LINEA_materials_phong":
        {"diffuse": [0.8, 0.8, 0.8], "specular": [0.2, 0.2, 0.2], "shininess": 16}}}],
      "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1}, "indices": 2,
                                  "material": 0}]}],
      "nodes": [{"mesh": 0},
                {"translation": [0, 1, 0], "extensions": {"LINEA_lights_linear": {"light": 0}}}],
      "scenes": [{"nodes": [0, 1]}],
      "scene": 0
    })");
  }
  void setPosition(int i, float v) { std::memcpy(bin.data() + 4 * i, &v, 4); }
  void setIndex(int i, std::uint16_t v) { std::memcpy(bin.data() + 72 + 2 * i, &v, 2); }
};

struct ContentCase {
  std::string label;
  std::function<void(ValidScene&)> breakIt;
  std::string mustContain;  // besides the file's name
  bool removeBin = false;
  std::vector<std::string> extraArgs;
};

void expectCleanFailure(const RunResult& r, const fs::path& work, const std::string& file,
                        const std::string& part) {
  EXPECT_EQ(r.status, 2) << describe(r);
  const auto errLines = lines(r.err);
  ASSERT_EQ(errLines.size(), 1u) << describe(r);
  EXPECT_EQ(errLines[0].rfind("linea: error: " + file, 0), 0u) << errLines[0];
  EXPECT_NE(errLines[0].find(part), std::string::npos)
      << "the message should say '" << part << "': " << errLines[0];
  EXPECT_TRUE(r.out.empty());
  EXPECT_FALSE(fs::exists(work / "out.png"));
  EXPECT_FALSE(fs::exists(work / "aov"));
}

TEST(BadContentCli, BrokenGltfFailsCleanly) {
  TempDir tmp;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  const std::vector<ContentCase> cases = {
      {"valid (control)", [](ValidScene&) {}, ""},
      {"buffer file missing", [](ValidScene&) {}, "tri.bin", true},
      {"buffer shorter than its byteLength", [](ValidScene& s) { s.bin.resize(40); }, "buffer"},
      {"buffer view beyond its buffer",
       [](ValidScene& s) { s.doc["bufferViews"][2]["byteOffset"] = 200; }, "buffer"},
      {"accessor beyond its buffer view",
       [](ValidScene& s) { s.doc["accessors"][0]["count"] = 3000; }, "accessor"},
      {"index out of range", [](ValidScene& s) { s.setIndex(1, 7); }, "index"},
      {"NaN position", [nan](ValidScene& s) { s.setPosition(4, nan); }, "NaN or Inf"},
      {"infinite position", [inf](ValidScene& s) { s.setPosition(0, inf); }, "NaN or Inf"},
      {"zero-length light",
       [](ValidScene& s) { s.doc["extensions"]["LINEA_lights_linear"]["lights"][0]["length"] = 0; },
       "length"},
      {"negative-length light",
       [](ValidScene& s) {
         s.doc["extensions"]["LINEA_lights_linear"]["lights"][0]["length"] = -2;
       },
       "length"},
      {"negative intensity",
       [](ValidScene& s) {
         s.doc["extensions"]["LINEA_lights_linear"]["lights"][0]["intensity"] = -1;
       },
       "intensity"},
      {"shininess out of range",
       [](ValidScene& s) {
         s.doc["materials"][0]["extensions"]["LINEA_materials_phong"]["shininess"] = 1e6;
       },
       "shininess"},
      {"unsupported required extension",
       [](ValidScene& s) {
         s.doc["extensionsRequired"] = json::array({"KHR_draco_mesh_compression"});
         s.doc["extensionsUsed"].push_back("KHR_draco_mesh_compression");
       },
       "KHR_draco_mesh_compression"},
      {"unknown camera index", [](ValidScene&) {}, "--camera", false, {"--camera", "3"}},
  };
  int k = 0;
  for (const ContentCase& c : cases) {
    SCOPED_TRACE(c.label);
    const fs::path work = tmp / ("case" + std::to_string(k++));
    fs::create_directory(work);
    ValidScene s;
    c.breakIt(s);
    const fs::path gltf = work / "scene.gltf";
    writeText(gltf, s.doc.dump());
    if (!c.removeBin) writeText(work / "tri.bin", std::string(s.bin.begin(), s.bin.end()));
    std::vector<std::string> args = {
        "render", gltf.string(),           "-o",     (work / "out.png").string(),
        "--aov",  (work / "aov").string(), "--size", "32x24"};
    args.insert(args.end(), c.extraArgs.begin(), c.extraArgs.end());
    const RunResult r = runLinea(args, work, work);
    if (c.mustContain.empty()) {
      EXPECT_EQ(r.status, 0) << describe(r);
      EXPECT_TRUE(fs::exists(work / "out.png"));
      continue;
    }
    expectCleanFailure(r, work, gltf.string(), c.mustContain);
  }
}

TEST(BadContentCli, MalformedNffFailsCleanly) {
  TempDir tmp;
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"p 3\n0 0 0\n1 0 0\n", "end of file"},
      {"p -4\n", "vertex count"},
      {"p 3\n0 0 0\n1 0 0\n0 one 0\n", "expected a number"},
      {"s 0 0 0\n", "end of file"},
      {"tri 0 0 0\n", "unknown entity"},
      {"f 1 1 1 0.5 0.5 nan 0 1\ns 0 0 0 1\n", "finite"},
      {"# only a comment\n", "no objects"},
  };
  int k = 0;
  for (const auto& [text, part] : cases) {
    SCOPED_TRACE(text);
    const fs::path work = tmp / ("nff" + std::to_string(k++));
    fs::create_directory(work);
    const fs::path nff = work / "scene.nff";
    writeText(nff, text);
    const RunResult r = runLinea({"render", nff.string(), "-o", (work / "out.png").string(),
                                  "--aov", (work / "aov").string(), "--size", "32x24"},
                                 work, work);
    expectCleanFailure(r, work, nff.string(), part);
  }
}

}  // namespace
}  // namespace clitest
