// Tests of loadGltf against the Khronos samples and real files in ../shared (facts from their
// READMEs), against small files written here, and against broken files made by mutating them.
#include "scene/gltf_loader.h"

#include "scene/gltf_accessors.h"
#include "scene/gltf_document.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <nlohmann/json.hpp>

namespace linea {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

const std::string kShared = LINEA_SHARED_DIR;

std::string sample(const std::string& name) {
  return kShared + "/gltf-samples/" + name;
}

bool hasNote(const Scene& s, const std::string& part) {
  for (const std::string& n : s.notes)
    if (n.find(part) != std::string::npos) return true;
  return false;
}

int countNotes(const Scene& s, const std::string& part) {
  int k = 0;
  for (const std::string& n : s.notes)
    if (n.find(part) != std::string::npos) ++k;
  return k;
}

// Expects loadGltf(path) to throw SceneError naming the file and containing every `parts`.
void expectError(const std::string& path, const std::vector<std::string>& parts) {
  try {
    const Scene s = loadGltf(path);
    ADD_FAILURE() << path << ": loaded (" << s.triangleCount() << " triangles), expected an error";
  } catch (const SceneError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
    for (const std::string& p : parts)
      EXPECT_NE(e.message().find(p), std::string::npos)
          << "message '" << e.message() << "' lacks '" << p << "'";
  }
}

// Invariants every loaded scene must satisfy, whatever the file.
void expectWellFormed(const Scene& s) {
  ASSERT_FALSE(s.materials.empty());
  for (const Mesh& m : s.meshes) {
    ASSERT_EQ(m.indices.size() % 3, 0u) << m.name;
    ASSERT_EQ(m.normals.size(), m.positions.size()) << m.name;
    ASSERT_TRUE(m.uvs.empty() || m.uvs.size() == m.positions.size()) << m.name;
    ASSERT_GE(m.material, 0);
    ASSERT_LT(std::size_t(m.material), s.materials.size());
    for (std::uint32_t i : m.indices) ASSERT_LT(i, m.positions.size()) << m.name;
    for (std::size_t v = 0; v < m.positions.size(); ++v) {
      ASSERT_TRUE(std::isfinite(m.positions[v].x) && std::isfinite(m.positions[v].y) &&
                  std::isfinite(m.positions[v].z))
          << m.name;
      ASSERT_NEAR(glm::length(m.normals[v]), 1.0f, 1e-4f) << m.name << " vertex " << v;
    }
  }
  for (const Material& mat : s.materials) {
    EXPECT_GE(mat.shininess, 0.0f);
    EXPECT_LE(mat.shininess, 1e4f);
    EXPECT_LT(mat.baseColorTexture, int(s.textures.size()));
  }
  for (const Texture& t : s.textures)
    EXPECT_EQ(t.rgba.size(), std::size_t(t.width) * std::size_t(t.height) * 4);
}

// A folder of its own under the system temp dir, removed afterwards.
class TempDir {
 public:
  TempDir() {
    static std::atomic<int> counter{0};
    std::random_device rd;
    path_ = fs::temp_directory_path() /
            ("linea_scene_test_" + std::to_string(rd()) + "_" + std::to_string(counter++));
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  fs::path path_;
};

void writeBytes(const std::string& path, const void* data, std::size_t size) {
  std::ofstream out(path, std::ios::binary);
  out.write(static_cast<const char*>(data), std::streamsize(size));
}

void writeText(const std::string& path, const std::string& text) {
  writeBytes(path, text.data(), text.size());
}

json readJson(const std::string& path) {
  std::ifstream in(path);
  return json::parse(in);
}

std::string writeJson(const TempDir& dir, const std::string& name, const json& doc) {
  const std::string path = dir.file(name);
  writeText(path, doc.dump(1));
  return path;
}

json triangleJson() {
  return readJson(sample("Triangle.gltf"));
}

// Builds small glTF files: geometry goes to one binary buffer, written as an external .bin
// (which also exercises URI resolution against the file's folder) or as a .glb BIN chunk.
class GltfBuilder {
 public:
  json doc = {{"asset", {{"version", "2.0"}}},
              {"scene", 0},
              {"scenes", json::array({json::object({{"nodes", json::array()}})})},
              {"nodes", json::array()},
              {"meshes", json::array()},
              {"accessors", json::array()},
              {"bufferViews", json::array()}};
  std::vector<unsigned char> bin;

  int addView(const void* data, std::size_t bytes) {
    while (bin.size() % 4) bin.push_back(0);
    const std::size_t offset = bin.size();
    bin.resize(offset + bytes);
    std::memcpy(bin.data() + offset, data, bytes);
    doc["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", offset}, {"byteLength", bytes}});
    return int(doc["bufferViews"].size()) - 1;
  }
  int addAccessor(int view, int componentType, std::size_t count, const char* type) {
    doc["accessors"].push_back(
        {{"bufferView", view}, {"componentType", componentType}, {"count", count}, {"type", type}});
    return int(doc["accessors"].size()) - 1;
  }
  int addVec3(const std::vector<glm::vec3>& v) {
    return addAccessor(addView(v.data(), v.size() * 12), 5126, v.size(), "VEC3");
  }
  int addIndices(const std::vector<std::uint16_t>& i) {
    return addAccessor(addView(i.data(), i.size() * 2), 5123, i.size(), "SCALAR");
  }
  // A mesh of one triangle-list primitive; returns the mesh index.
  int addMesh(const std::vector<glm::vec3>& positions, const std::vector<glm::vec3>& normals,
              const std::vector<std::uint16_t>& indices, int material = -1) {
    json prim = {{"attributes", {{"POSITION", addVec3(positions)}}}};
    if (!normals.empty()) prim["attributes"]["NORMAL"] = addVec3(normals);
    if (!indices.empty()) prim["indices"] = addIndices(indices);
    if (material >= 0) prim["material"] = material;
    doc["meshes"].push_back({{"primitives", json::array({prim})}});
    return int(doc["meshes"].size()) - 1;
  }
  // Adds a node and makes it a root of scene 0.
  int addRoot(const json& node) {
    doc["nodes"].push_back(node);
    const int index = int(doc["nodes"].size()) - 1;
    doc["scenes"][0]["nodes"].push_back(index);
    return index;
  }
  std::string writeGltf(const TempDir& dir, const std::string& name) {
    json d = doc;
    d["buffers"] = json::array({{{"uri", name + ".bin"}, {"byteLength", bin.size()}}});
    writeBytes(dir.file(name + ".bin"), bin.data(), bin.size());
    return writeJson(dir, name + ".gltf", d);
  }
  std::vector<unsigned char> glbBytes() const {
    json d = doc;
    d["buffers"] = json::array({{{"byteLength", bin.size()}}});
    std::string text = d.dump();
    while (text.size() % 4) text += ' ';
    std::vector<unsigned char> b = bin;
    while (b.size() % 4) b.push_back(0);
    const std::size_t total = 12 + 8 + text.size() + 8 + b.size();
    std::vector<unsigned char> out(total);
    std::size_t at = 0;
    auto put = [&out, &at](const void* data, std::size_t n) {
      std::memcpy(out.data() + at, data, n);
      at += n;
    };
    auto u32 = [&put](std::uint32_t v) {
      const unsigned char le[4] = {
          static_cast<unsigned char>(v), static_cast<unsigned char>(v >> 8),
          static_cast<unsigned char>(v >> 16), static_cast<unsigned char>(v >> 24)};
      put(le, 4);
    };
    put("glTF", 4);
    u32(2);
    u32(std::uint32_t(total));
    u32(std::uint32_t(text.size()));
    u32(0x4E4F534Au);
    put(text.data(), text.size());
    u32(std::uint32_t(b.size()));
    u32(0x004E4942u);
    put(b.data(), b.size());
    return out;
  }
};

// One triangle in the XY plane, facing +Z, with normals.
int addTriangleMesh(GltfBuilder& g, int material = -1) {
  return g.addMesh({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}}, {0, 1, 2},
                   material);
}

// A unit cube centred on the origin: 24 vertices with outward normals, CCW from outside.
void cubeData(std::vector<glm::vec3>& p, std::vector<glm::vec3>& n, std::vector<std::uint16_t>& i) {
  for (int k = 0; k < 3; ++k)
    for (float s : {1.0f, -1.0f}) {
      glm::vec3 normal(0.0f), u(0.0f), v(0.0f);
      normal[k] = s;
      u[(k + 1) % 3] = 1.0f;
      v[(k + 2) % 3] = s;  // u x v = normal
      const auto base = std::uint16_t(p.size());
      for (auto [a, b] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}) {
        p.push_back(0.5f * normal + 0.5f * float(a) * u + 0.5f * float(b) * v);
        n.push_back(normal);
      }
      i.insert(i.end(), {base, std::uint16_t(base + 1), std::uint16_t(base + 2), base,
                         std::uint16_t(base + 2), std::uint16_t(base + 3)});
    }
}

void expectVec3Near(const glm::vec3& a, const glm::vec3& b, float tol = 1e-5f) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(a.z, b.z, tol);
}

// ---------------------------------------------------------------------------------------------
// Khronos samples (facts from gltf-samples/README.md)

TEST(GltfSamples, DrawnTriangleCountsOfEverySample) {
  const std::vector<std::pair<const char*, std::size_t>> expected = {
      {"Triangle.gltf", 1},
      {"TriangleWithoutIndices.gltf", 1},
      {"SimpleMeshes.gltf", 2},
      {"MultipleScenes.gltf", 2},
      {"Cameras.gltf", 2},
      {"SimpleSparseAccessor.gltf", 12},
      {"MeshPrimitiveModes.gltf", 16},  // 6 + 4 (strip) + 6 (fan); points and lines skipped
      {"Box.gltf", 12},
      {"BoxVertexColors.gltf", 12},
      {"BoxTextured.gltf", 12},
      {"TextureCoordinateTest.gltf", 10},
      {"AnimatedTriangle.gltf", 1},
      {"BoxAnimated.gltf", 254},
      {"SimpleSkin.gltf", 8},
      {"SimpleMorph.gltf", 1},
      {"OrientationTest.gltf", 524},
  };
  for (const auto& [file, tris] : expected) {
    SCOPED_TRACE(file);
    const Scene s = loadGltf(sample(file));
    EXPECT_EQ(s.triangleCount(), tris);
    EXPECT_EQ(s.sourceFile, sample(file));
    expectWellFormed(s);
  }
}

TEST(GltfSamples, MeshPrimitiveModesConvertsStripAndFanAndNotesPointsAndLinesOnce) {
  const Scene s = loadGltf(sample("MeshPrimitiveModes.gltf"));
  EXPECT_EQ(s.triangleCount(), 16u);
  EXPECT_EQ(s.meshes.size(), 3u);
  EXPECT_EQ(countNotes(s, "point/line"), 1);
  EXPECT_TRUE(hasNote(s, "skipped 4 primitive(s) with point/line mode"));
  // The hexagon lies in a plane of constant z and every triangle, strip ones included (their
  // order alternates), must keep the winding of the first: all face +Z.
  for (const Mesh& m : s.meshes)
    for (std::size_t t = 0; t < m.indices.size(); t += 3) {
      const glm::vec3 a = m.positions[m.indices[t]], b = m.positions[m.indices[t + 1]],
                      c = m.positions[m.indices[t + 2]];
      EXPECT_GT(glm::cross(b - a, c - a).z, 0.0f) << m.name << " triangle " << t / 3;
      EXPECT_NEAR(m.normals[m.indices[t]].z, 1.0f, 1e-6f);
    }
}

TEST(GltfSamples, MultipleScenesUsesDefaultSceneOne) {
  const Scene s = loadGltf(sample("MultipleScenes.gltf"));
  ASSERT_EQ(s.meshes.size(), 1u);
  EXPECT_EQ(s.meshes[0].node, 1);  // scene 1 holds node 1, the square
  EXPECT_EQ(s.triangleCount(), 2u);
}

TEST(GltfSamples, SimpleMorphWithoutSceneFallsBackAndNotesMorphAndAnimation) {
  const Scene s = loadGltf(sample("SimpleMorph.gltf"));
  EXPECT_EQ(s.triangleCount(), 1u);
  EXPECT_TRUE(hasNote(s, "morph targets"));
  EXPECT_TRUE(hasNote(s, "animation"));
}

TEST(GltfSamples, SimpleSkinDrawsRestPoseWithNote) {
  const Scene s = loadGltf(sample("SimpleSkin.gltf"));
  EXPECT_EQ(s.triangleCount(), 8u);
  EXPECT_EQ(countNotes(s, "skins"), 1);
}

TEST(GltfSamples, SimpleSparseAccessorSubstitutesValues) {
  const Scene s = loadGltf(sample("SimpleSparseAccessor.gltf"));
  EXPECT_EQ(s.triangleCount(), 12u);
  const Bounds b = s.bounds();
  expectVec3Near(b.hi, {6, 4, 0});  // without substitution y would top out at 1
  expectVec3Near(b.lo, {0, 0, 0});
}

TEST(GltfSamples, BoxMatrixIsColumnMajorZUpToYUp) {
  const Scene s = loadGltf(sample("Box.gltf"));
  expectVec3Near(s.bounds().lo, glm::vec3(-0.5f));
  expectVec3Near(s.bounds().hi, glm::vec3(0.5f));
  // Same file without the matrix gives the local data; the column-major matrix maps
  // (x, y, z) to (x, z, -y) (a row-major reading would give (x, -z, y)).
  TempDir dir;
  json doc = readJson(sample("Box.gltf"));
  doc["nodes"][0].erase("matrix");
  const Scene local = loadGltf(writeJson(dir, "BoxLocal.gltf", doc));
  ASSERT_EQ(s.meshes.size(), 1u);
  ASSERT_EQ(local.meshes.size(), 1u);
  const Mesh &w = s.meshes[0], &l = local.meshes[0];
  ASSERT_EQ(w.positions.size(), l.positions.size());
  EXPECT_EQ(w.indices, l.indices);  // a rotation does not flip the winding
  for (std::size_t v = 0; v < w.positions.size(); ++v) {
    const glm::vec3 p = l.positions[v], n = l.normals[v];
    expectVec3Near(w.positions[v], {p.x, p.z, -p.y});
    expectVec3Near(w.normals[v], {n.x, n.z, -n.y});
  }
  // baseColorFactor (0.8, 0, 0) with the default metallic 1: all specular.
  ASSERT_EQ(s.materials.size(), 1u);
  expectVec3Near(s.materials[0].kd, glm::vec3(0.0f));
  expectVec3Near(s.materials[0].ks, {0.8f, 0.0f, 0.0f});
}

TEST(GltfSamples, CamerasLoadsPerspectiveAndSkipsOrthographic) {
  const Scene s = loadGltf(sample("Cameras.gltf"));
  ASSERT_EQ(s.cameras.size(), 1u);
  const Camera& c = s.cameras[0];
  EXPECT_FLOAT_EQ(c.yfov, 0.7f);
  EXPECT_FLOAT_EQ(c.aspectRatio, 1.0f);
  EXPECT_FLOAT_EQ(c.znear, 0.01f);
  EXPECT_FLOAT_EQ(c.zfar, 100.0f);
  expectVec3Near(glm::vec3(c.worldFromView[3]), {0.5f, 0.5f, 3.0f});
  expectVec3Near(glm::vec3(c.worldFromView[2]), {0, 0, 1});  // looks down -Z
  EXPECT_EQ(countNotes(s, "orthographic"), 1);
}

TEST(GltfSamples, BoxTexturedDecodesTheEmbeddedPng) {
  const Scene s = loadGltf(sample("BoxTextured.gltf"));
  ASSERT_EQ(s.textures.size(), 1u);
  const Texture& t = s.textures[0];
  EXPECT_EQ(t.width, 211);
  EXPECT_EQ(t.height, 211);
  ASSERT_EQ(t.rgba.size(), 211u * 211u * 4u);
  EXPECT_NE(std::count(t.rgba.begin(), t.rgba.end(), t.rgba[0]), std::ptrdiff_t(t.rgba.size()));
  ASSERT_EQ(s.materials.size(), 1u);
  EXPECT_EQ(s.materials[0].baseColorTexture, 0);
  ASSERT_EQ(s.meshes.size(), 1u);
  EXPECT_EQ(s.meshes[0].uvs.size(), s.meshes[0].positions.size());
}

TEST(GltfSamples, TextureCoordinateTestReadsUint8IndicesAndDoubleSided) {
  const Scene s = loadGltf(sample("TextureCoordinateTest.gltf"));
  EXPECT_EQ(s.triangleCount(), 10u);
  ASSERT_EQ(s.textures.size(), 1u);
  EXPECT_EQ(s.textures[0].width, 512);
  EXPECT_EQ(s.textures[0].height, 512);
  bool anyDoubleSided = false;
  for (const Material& m : s.materials) anyDoubleSided |= m.doubleSided;
  EXPECT_TRUE(anyDoubleSided);
  for (const Mesh& m : s.meshes)
    for (const glm::vec2& uv : m.uvs) {
      EXPECT_GE(uv.x, 0.0f);
      EXPECT_LE(uv.x, 1.0f);
    }
}

TEST(GltfSamples, OrientationTestHas524Triangles) {
  const Scene s = loadGltf(sample("OrientationTest.gltf"));
  EXPECT_EQ(s.triangleCount(), 524u);
  EXPECT_EQ(s.meshes.size(), 13u);
  EXPECT_EQ(s.materials.size(), 7u);
}

TEST(GltfSamples, SimpleMeshesInstancesOneMeshTwiceWithTranslation) {
  const Scene s = loadGltf(sample("SimpleMeshes.gltf"));
  ASSERT_EQ(s.meshes.size(), 2u);
  EXPECT_EQ(s.meshes[0].node, 0);
  EXPECT_EQ(s.meshes[1].node, 1);
  ASSERT_EQ(s.meshes[0].positions.size(), s.meshes[1].positions.size());
  for (std::size_t v = 0; v < s.meshes[0].positions.size(); ++v)
    expectVec3Near(s.meshes[1].positions[v], s.meshes[0].positions[v] + glm::vec3(1, 0, 0));
  EXPECT_EQ(s.meshes[0].normals, s.meshes[1].normals);
}

TEST(GltfSamples, TriangleGetsTheDefaultMaterialAndFlatNormals) {
  const Scene s = loadGltf(sample("Triangle.gltf"));
  ASSERT_EQ(s.materials.size(), 1u);
  expectVec3Near(s.materials[0].kd, glm::vec3(0.8f));
  expectVec3Near(s.materials[0].ks, glm::vec3(0.0f));
  EXPECT_FLOAT_EQ(s.materials[0].shininess, 1.0f);
  ASSERT_EQ(s.meshes.size(), 1u);
  EXPECT_EQ(s.meshes[0].material, 0);
  for (const glm::vec3& n : s.meshes[0].normals) expectVec3Near(n, {0, 0, 1});
  EXPECT_EQ(countNotes(s, "flat normals"), 1);
}

// ---------------------------------------------------------------------------------------------
// Real files

TEST(GltfReal, CornellBox) {
  const std::string path = kShared + "/models-real/cornell-box-nvpro/cornellBox.gltf";
  const Scene s = loadGltf(path);
  expectWellFormed(s);
  // The README's 16,720 counts each of the 9 meshes once; mesh 1 is drawn by nodes 2 and 3.
  std::size_t withoutSecondInstance = 0;
  for (const Mesh& m : s.meshes)
    if (m.node != 3) withoutSecondInstance += m.indices.size() / 3;
  EXPECT_EQ(withoutSecondInstance, 16720u);
  EXPECT_EQ(s.triangleCount(), 16720u + 12u);
  ASSERT_EQ(s.cameras.size(), 1u);
  const Camera& c = s.cameras[0];
  expectVec3Near(glm::vec3(c.worldFromView[3]), {0.0f, 0.0f, 19.992092f}, 1e-4f);
  expectVec3Near(glm::vec3(c.worldFromView[2]), {0, 0, 1});  // view -Z = world -Z
  EXPECT_NEAR(c.yfov, 0.7175f, 1e-4f);
  EXPECT_NEAR(c.aspectRatio, 4.0f / 3.0f, 1e-5f);
  int emissive = 0;
  for (const Material& m : s.materials)
    if (m.emission != glm::vec3(0.0f)) {
      ++emissive;
      expectVec3Near(m.emission, glm::vec3(10.0f));
      EXPECT_EQ(m.name, "cube_instance_8_material");
      EXPECT_FLOAT_EQ(m.shininess, 1e4f);  // roughness 0
    }
  EXPECT_EQ(emissive, 1);
  // textures[0].source names an image that does not exist: tolerated, noted, unused.
  EXPECT_TRUE(s.textures.empty());
  EXPECT_TRUE(hasNote(s, "texture 0"));
  EXPECT_TRUE(hasNote(s, "NV_materials_mdl"));
  EXPECT_TRUE(s.linearLights.empty());
  EXPECT_TRUE(s.pointLights.empty());
}

class HotelRoom : public ::testing::Test {
 protected:
  // 3.6 MB of geometry and six JPEGs: load once for the whole suite.
  static void SetUpTestSuite() {
    scene_ = new Scene(loadGltf(kShared + "/models-real/hotel-room/hotel-room.gltf"));
  }
  static void TearDownTestSuite() {
    delete scene_;
    scene_ = nullptr;
  }
  static const Scene& scene() { return *scene_; }

 private:
  static Scene* scene_;
};
Scene* HotelRoom::scene_ = nullptr;

TEST_F(HotelRoom, TrianglesAndSkippedLines) {
  expectWellFormed(scene());
  EXPECT_EQ(scene().triangleCount(), 99029u);
  EXPECT_EQ(scene().meshes.size(), 11u);
  EXPECT_EQ(countNotes(scene(), "skipped 1 primitive(s) with point/line mode"), 1);
}

TEST_F(HotelRoom, SixTexturesDecoded) {
  ASSERT_EQ(scene().textures.size(), 6u);
  for (const Texture& t : scene().textures) {
    EXPECT_GE(t.width, 256);
    EXPECT_LE(t.width, 1024);
    EXPECT_GE(t.height, 256);
    EXPECT_LE(t.height, 1024);
  }
  int textured = 0, doubleSided = 0;
  for (const Material& m : scene().materials) {
    textured += m.baseColorTexture >= 0;
    doubleSided += m.doubleSided;
  }
  EXPECT_EQ(textured, 6);
  EXPECT_EQ(doubleSided, 3);
}

TEST_F(HotelRoom, BoundsInMillimetres) {
  // README: x 6775..13275, y -66..2131, z -11129..-1134. Its x minimum comes from the LINES
  // primitive (6775.45), which is skipped; the drawn triangles start at x = 6791.5.
  const Bounds b = scene().bounds();
  EXPECT_NEAR(b.lo.x, 6791.5f, 0.5f);
  EXPECT_NEAR(b.hi.x, 13274.5f, 0.5f);
  EXPECT_NEAR(b.lo.y, -66.2f, 0.5f);
  EXPECT_NEAR(b.hi.y, 2130.74f, 0.5f);
  EXPECT_NEAR(b.lo.z, -11129.2f, 0.5f);
  EXPECT_NEAR(b.hi.z, -1134.32f, 0.5f);
}

TEST_F(HotelRoom, MetallicZeroGivesF0Specular) {
  ASSERT_EQ(scene().materials.size(), 11u);
  for (const Material& m : scene().materials) {
    expectVec3Near(m.ks, glm::vec3(0.04f));
    EXPECT_FLOAT_EQ(m.shininess, 0.0f);  // default roughness 1
  }
  EXPECT_TRUE(scene().cameras.empty());
}

TEST(GltfReal, HotelRoomOriginalGlbNeedsMeshopt) {
  expectError(kShared + "/models-real/hotel-room/original/scene.glb",
              {"requires unsupported extension EXT_meshopt_compression"});
}

// ---------------------------------------------------------------------------------------------
// Bad input

TEST(GltfBadInput, MissingFile) {
  TempDir dir;
  expectError(dir.file("nothing-here.gltf"), {"not found"});
}

TEST(GltfBadInput, EmptyFile) {
  TempDir dir;
  writeText(dir.file("empty.gltf"), "");
  expectError(dir.file("empty.gltf"), {"empty"});
}

TEST(GltfBadInput, TruncatedJson) {
  TempDir dir;
  const std::string text = triangleJson().dump(1);
  writeText(dir.file("truncated.gltf"), text.substr(0, text.size() / 2));
  expectError(dir.file("truncated.gltf"), {"invalid JSON"});
}

TEST(GltfBadInput, NotJsonAtAll) {
  TempDir dir;
  writeText(dir.file("garbage.gltf"), "\x01\x02 not json");
  expectError(dir.file("garbage.gltf"), {"invalid JSON"});
}

TEST(GltfBadInput, GlbRoundTripLoadsAndBadHeadersFail) {
  TempDir dir;
  GltfBuilder g;
  g.addRoot({{"mesh", addTriangleMesh(g)}});
  std::vector<unsigned char> glb = g.glbBytes();
  writeBytes(dir.file("good.glb"), glb.data(), glb.size());
  EXPECT_EQ(loadGltf(dir.file("good.glb")).triangleCount(), 1u);
  // Binary by magic, whatever the extension.
  writeBytes(dir.file("good-named.gltf"), glb.data(), glb.size());
  EXPECT_EQ(loadGltf(dir.file("good-named.gltf")).triangleCount(), 1u);

  std::vector<unsigned char> badMagic = glb;
  badMagic[3] = 'X';
  writeBytes(dir.file("magic.glb"), badMagic.data(), badMagic.size());
  expectError(dir.file("magic.glb"), {"magic"});

  std::vector<unsigned char> badLength = glb;
  badLength[8] = static_cast<unsigned char>(badLength[8] + 4);
  writeBytes(dir.file("length.glb"), badLength.data(), badLength.size());
  expectError(dir.file("length.glb"), {"length"});

  std::vector<unsigned char> truncated(glb.begin(), glb.begin() + 40);
  writeBytes(dir.file("truncated.glb"), truncated.data(), truncated.size());
  expectError(dir.file("truncated.glb"), {"length"});
}

TEST(GltfBadInput, BufferShorterThanByteLength) {
  TempDir dir;
  json doc = triangleJson();
  doc["buffers"][0]["byteLength"] = 100;  // the data URI holds 44 bytes
  expectError(writeJson(dir, "short-uri.gltf", doc), {"buffer 0", "shorter", "byteLength"});

  GltfBuilder g;
  g.addRoot({{"mesh", addTriangleMesh(g)}});
  const std::string path = g.writeGltf(dir, "short-file");
  fs::resize_file(dir.file("short-file.bin"), g.bin.size() - 8);
  expectError(path, {"buffer 0", "shorter", "byteLength"});
}

TEST(GltfBadInput, MissingBufferFile) {
  TempDir dir;
  GltfBuilder g;
  g.addRoot({{"mesh", addTriangleMesh(g)}});
  const std::string path = g.writeGltf(dir, "nobin");
  fs::remove(dir.file("nobin.bin"));
  expectError(path, {"buffer 0", "nobin.bin", "not found"});
}

TEST(GltfBadInput, AccessorOutsideItsBufferView) {
  TempDir dir;
  json doc = triangleJson();
  doc["accessors"][1]["count"] = 4;  // 4 * 12 bytes > the view's 36
  expectError(writeJson(dir, "count.gltf", doc), {"accessor 1", "bufferView 1"});
  doc = triangleJson();
  doc["accessors"][1]["byteOffset"] = 4;
  expectError(writeJson(dir, "offset.gltf", doc), {"accessor 1", "bufferView 1"});
  doc = triangleJson();
  doc["bufferViews"][1]["byteLength"] = 40;  // 8 + 40 > the buffer's 44
  expectError(writeJson(dir, "view.gltf", doc), {"bufferView 1", "exceeds buffer 0"});
}

TEST(GltfBadInput, IndexOutOfRange) {
  TempDir dir;
  GltfBuilder g;
  std::vector<glm::vec3> p(8, glm::vec3(0.0f));
  for (int i = 0; i < 8; ++i) p[std::size_t(i)] = glm::vec3(float(i), float(i * i % 3), 0.0f);
  g.addRoot({{"mesh", g.addMesh(p, {}, {0, 1, 2, 3, 4, 9})}});
  expectError(g.writeGltf(dir, "index"), {"primitive 0: index 9 out of range (8 vertices)"});
}

TEST(GltfBadInput, NaNInPositions) {
  TempDir dir;
  GltfBuilder g;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  g.addRoot({{"mesh", g.addMesh({{0, 0, 0}, {1, nan, 0}, {0, 1, 0}}, {}, {0, 1, 2})}});
  expectError(g.writeGltf(dir, "nan"), {"POSITION", "NaN"});
  GltfBuilder h;
  const float inf = std::numeric_limits<float>::infinity();
  h.addRoot({{"mesh", h.addMesh({{0, 0, 0}, {1, 0, 0}, {0, inf, 0}}, {}, {})}});
  expectError(h.writeGltf(dir, "inf"), {"POSITION", "Inf"});
}

json linearLightDoc(const json& light) {
  json doc = triangleJson();
  doc["extensionsUsed"] = {"LINEA_lights_linear"};
  doc["extensions"]["LINEA_lights_linear"]["lights"] = json::array({light});
  doc["nodes"].push_back({{"extensions", {{"LINEA_lights_linear", {{"light", 0}}}}}});
  doc["scenes"][0]["nodes"].push_back(1);
  return doc;
}

TEST(GltfBadInput, BadLinearLights) {
  TempDir dir;
  expectError(writeJson(dir, "len0.gltf", linearLightDoc({{"intensity", 1}, {"length", 0}})),
              {"light 0", "length"});
  expectError(writeJson(dir, "lenneg.gltf", linearLightDoc({{"length", -1}})), {"length"});
  expectError(writeJson(dir, "nolen.gltf", linearLightDoc({{"intensity", 1}})), {"length"});
  expectError(writeJson(dir, "neg.gltf", linearLightDoc({{"intensity", -2}, {"length", 1}})),
              {"light 0", "negative intensity"});
  expectError(writeJson(dir, "color.gltf", linearLightDoc({{"color", {1, -1, 1}}, {"length", 1}})),
              {"negative color"});
  json doc = linearLightDoc({{"length", 1}});
  doc["nodes"][1]["extensions"]["LINEA_lights_linear"]["light"] = 3;
  expectError(writeJson(dir, "index.gltf", doc), {"light index 3 out of range"});
  doc = linearLightDoc({{"length", 1}});
  doc["nodes"][1]["scale"] = {0, 0, 0};
  expectError(writeJson(dir, "zeroscale.gltf", doc), {"degenerate"});
  expectError(writeJson(dir, "radius0.gltf", linearLightDoc({{"length", 1}, {"radius", 0}})),
              {"light 0", "radius 0 must be positive"});
  expectError(writeJson(dir, "radiusneg.gltf", linearLightDoc({{"length", 1}, {"radius", -1}})),
              {"radius -1 must be positive"});
  expectError(writeJson(dir, "radiusstr.gltf", linearLightDoc({{"length", 1}, {"radius", "x"}})),
              {"'radius' must be a number"});
  expectError(writeJson(dir, "radiusfar.gltf", linearLightDoc({{"length", 1}, {"radius", 2e9}})),
              {"radius", "beyond 1e9"});
  expectError(writeJson(dir, "hot.gltf", linearLightDoc({{"length", 1}, {"intensity", 1e39}})),
              {"light 0", "beyond single precision"});
}

// Beyond kMaxCoordinate single-precision shading is not exact (scene.h): every kind of position
// is held to it, after its node's transform; at the bound a scene loads.
TEST(GltfBadInput, PositionsBeyondTheCoordinateRange) {
  TempDir dir;
  const std::string range = "is not finite or has a coordinate beyond 1e9 in magnitude";
  json doc = triangleJson();
  doc["nodes"][0]["scale"] = {1e9, 1e9, 1e9};  // the triangle's corners reach 1
  EXPECT_EQ(loadGltf(writeJson(dir, "at.gltf", doc)).meshes.size(), 1u);
  doc["nodes"][0]["scale"] = {1e9, 2e9, 1e9};
  expectError(writeJson(dir, "mesh.gltf", doc), {"vertex 2 in world space", range});
  doc["nodes"][0]["scale"] = {1e30, 1e30, 1e30};  // beyond, yet finite in float
  expectError(writeJson(dir, "far.gltf", doc), {"in world space", range});
  doc = linearLightDoc({{"length", 1}});
  doc["nodes"][1]["translation"] = {0, 0, -2e9};
  expectError(writeJson(dir, "linear.gltf", doc), {"LINEA_lights_linear", "segment", range});
  doc = triangleJson();
  doc["extensionsUsed"] = {"KHR_lights_punctual"};
  doc["extensions"]["KHR_lights_punctual"]["lights"] = json::array({{{"type", "point"}}});
  doc["nodes"].push_back(
      {{"translation", {3e9, 0, 0}}, {"extensions", {{"KHR_lights_punctual", {{"light", 0}}}}}});
  doc["scenes"][0]["nodes"].push_back(1);
  expectError(writeJson(dir, "point.gltf", doc), {"KHR_lights_punctual", "position", range});
  GltfBuilder g;
  g.doc["extensionsUsed"] = {"LINEA_occluder"};
  g.addRoot({{"mesh", g.addMesh({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {}, {})},
             {"translation", {9e8, 0, 0}},
             {"extensions", {{"LINEA_occluder", {{"sphere", {{"radius", 2e8}}}}}}}});
  expectError(g.writeGltf(dir, "sphere"), {"LINEA_occluder sphere", range});
}

// A camera's position is held to the coordinate range; znear to float; a zfar beyond float is
// glTF's infinite one (0: from the scene's bounds).
TEST(GltfBadInput, CamerasBeyondSinglePrecision) {
  TempDir dir;
  auto withCamera = [](const json& perspective, const json& translation) {
    json doc = triangleJson();
    doc["cameras"] = json::array({{{"type", "perspective"}, {"perspective", perspective}}});
    doc["nodes"].push_back({{"camera", 0}, {"translation", translation}});
    doc["scenes"][0]["nodes"].push_back(1);
    return doc;
  };
  const json lens = {{"yfov", 0.8}, {"znear", 0.1}, {"zfar", 1e39}};
  const Scene s = loadGltf(writeJson(dir, "far.gltf", withCamera(lens, {0, 0, 3})));
  ASSERT_EQ(s.cameras.size(), 1u);
  EXPECT_EQ(s.cameras[0].zfar, 0.0f);
  expectError(writeJson(dir, "eye.gltf", withCamera(lens, {0, 0, 2e9})),
              {"camera's position", "beyond 1e9 in magnitude"});
  expectError(writeJson(dir, "near.gltf", withCamera({{"yfov", 0.8}, {"znear", 2e9}}, {0, 0, 3})),
              {"znear", "at most 1e9"});
  expectError(writeJson(dir, "fov.gltf", withCamera({{"yfov", 1e-50}, {"znear", 0.1}}, {0, 0, 3})),
              {"yfov"});
  const json near = {{"yfov", 0.8}, {"znear", 2.0}, {"zfar", 1e38}};  // 2 zfar znear: Inf in float
  EXPECT_EQ(loadGltf(writeJson(dir, "far2.gltf", withCamera(near, {0, 0, 3}))).cameras[0].zfar,
            0.0f);
}

TEST(GltfBadInput, ShininessOutOfRange) {
  TempDir dir;
  json doc = triangleJson();
  doc["materials"] = json::array(
      {{{"extensions",
         {{"LINEA_materials_phong", {{"diffuse", {0.5, 0.5, 0.5}}, {"shininess", 1e9}}}}}}});
  doc["meshes"][0]["primitives"][0]["material"] = 0;
  expectError(writeJson(dir, "shiny.gltf", doc), {"material 0", "shininess"});
  doc["materials"][0]["extensions"]["LINEA_materials_phong"]["shininess"] = -1;
  expectError(writeJson(dir, "negshiny.gltf", doc), {"shininess"});
}

TEST(GltfBadInput, UnknownRequiredExtension) {
  TempDir dir;
  json doc = triangleJson();
  doc["extensionsUsed"] = {"EXT_foo", "KHR_lights_punctual"};
  doc["extensionsRequired"] = {"KHR_lights_punctual", "EXT_foo"};
  expectError(writeJson(dir, "ext.gltf", doc), {"requires unsupported extension EXT_foo"});
}

TEST(GltfBadInput, OtherInvalidStructure) {
  TempDir dir;
  json doc = triangleJson();
  doc["asset"]["version"] = "1.0";
  expectError(writeJson(dir, "v1.gltf", doc), {"version"});
  doc = triangleJson();
  doc["nodes"][0]["children"] = {0};
  expectError(writeJson(dir, "cycle.gltf", doc), {"node 0", "reached twice"});
  doc = triangleJson();
  doc["nodes"][0]["mesh"] = 5;
  expectError(writeJson(dir, "mesh.gltf", doc), {"mesh 5"});
  doc = triangleJson();
  doc["meshes"][0]["primitives"][0]["material"] = 2;
  expectError(writeJson(dir, "material.gltf", doc), {"material 2"});
  doc = triangleJson();
  doc["accessors"][1]["componentType"] = 5121;  // unsigned byte positions
  expectError(writeJson(dir, "ctype.gltf", doc), {"POSITION", "componentType"});
  doc = triangleJson();
  doc["scene"] = 4;
  expectError(writeJson(dir, "scene.gltf", doc), {"scene"});
  doc = triangleJson();
  doc["buffers"][0]["uri"] = "data:application/octet-stream;base64,";
  expectError(writeJson(dir, "emptyuri.gltf", doc), {"buffer 0"});
  expectError(dir.file(""), {});  // a directory
}

// ---------------------------------------------------------------------------------------------
// Features on small files written here

TEST(GltfFeatures, LinearLightFollowsNodeTransformWithScale) {
  TempDir dir;
  json doc = linearLightDoc(
      {{"name", "tube"}, {"color", {1.0, 0.5, 0.25}}, {"intensity", 4.0}, {"length", 1.2}});
  const double h = std::sqrt(0.5);
  doc["nodes"][1]["translation"] = {1, 2, 3};
  doc["nodes"][1]["rotation"] = {0, h, 0, h};  // 90 degrees about +Y: local +X -> world -Z
  doc["nodes"][1]["scale"] = {2, 2, 2};
  const Scene s = loadGltf(writeJson(dir, "light.gltf", doc));
  ASSERT_EQ(s.linearLights.size(), 1u);
  const LinearLight& l = s.linearLights[0];
  EXPECT_EQ(l.name, "tube");
  expectVec3Near(l.a, {1.0f, 2.0f, 4.2f});
  expectVec3Near(l.b, {1.0f, 2.0f, 1.8f});
  EXPECT_NEAR(glm::length(l.b - l.a), 2.4f, 1e-5f);
  expectVec3Near(l.intensity, {4.0f, 2.0f, 1.0f});
  EXPECT_EQ(l.radius, 0.0f);  // none given: drawn with the default (lamps.h)

  // A radius scales with the node, as the length does.
  doc["extensions"]["LINEA_lights_linear"]["lights"][0]["radius"] = 0.02;
  const Scene r = loadGltf(writeJson(dir, "radius.gltf", doc));
  EXPECT_NEAR(r.linearLights[0].radius, 0.04f, 1e-6f);
}

TEST(GltfFeatures, LinearLightUnderTranslatedParentAsRequiredExtension) {
  TempDir dir;
  json doc = linearLightDoc({{"length", 2.0}});
  doc["extensionsRequired"] = {"LINEA_lights_linear"};
  // Move the light node under a translated parent.
  doc["nodes"].push_back({{"translation", {0, 5, 0}}, {"children", {1}}});
  doc["scenes"][0]["nodes"] = {0, 2};
  const Scene s = loadGltf(writeJson(dir, "nested.gltf", doc));
  ASSERT_EQ(s.linearLights.size(), 1u);
  expectVec3Near(s.linearLights[0].a, {-1, 5, 0});
  expectVec3Near(s.linearLights[0].b, {1, 5, 0});
  expectVec3Near(s.linearLights[0].intensity, glm::vec3(1.0f));
}

TEST(GltfFeatures, PhongMaterialExtension) {
  TempDir dir;
  json doc = triangleJson();
  doc["extensionsUsed"] = {"LINEA_materials_phong"};
  doc["materials"] = json::array(
      {{{"name", "phong"},
        {"doubleSided", true},
        {"extensions",
         {{"LINEA_materials_phong",
           {{"diffuse", {0.2, 0.3, 0.4}}, {"specular", {0.5, 0.6, 0.7}}, {"shininess", 64}}}}}}});
  doc["meshes"][0]["primitives"][0]["material"] = 0;
  const Scene s = loadGltf(writeJson(dir, "phong.gltf", doc));
  ASSERT_EQ(s.materials.size(), 1u);  // no default material needed
  const Material& m = s.materials[0];
  EXPECT_EQ(m.name, "phong");
  expectVec3Near(m.kd, {0.2f, 0.3f, 0.4f});
  expectVec3Near(m.ks, {0.5f, 0.6f, 0.7f});
  EXPECT_FLOAT_EQ(m.shininess, 64.0f);
  EXPECT_TRUE(m.doubleSided);
  EXPECT_EQ(s.meshes[0].material, 0);
}

TEST(GltfFeatures, MetallicRoughnessMappingAndEmissiveStrength) {
  TempDir dir;
  json doc = triangleJson();
  doc["materials"] = json::array(
      {{{"pbrMetallicRoughness",
         {{"baseColorFactor", {0.8, 0.4, 0.2, 1.0}},
          {"metallicFactor", 0.5},
          {"roughnessFactor", 0.5}}},
        {"emissiveFactor", {1.0, 0.5, 0.0}},
        {"extensions", {{"KHR_materials_emissive_strength", {{"emissiveStrength", 4.0}}}}}},
       {{"pbrMetallicRoughness", {{"roughnessFactor", 0.0}}}}});
  doc["meshes"][0]["primitives"][0]["material"] = 0;
  const Scene s = loadGltf(writeJson(dir, "pbr.gltf", doc));
  ASSERT_EQ(s.materials.size(), 2u);
  const Material& m = s.materials[0];
  expectVec3Near(m.kd, {0.4f, 0.2f, 0.1f});
  expectVec3Near(m.ks, {0.42f, 0.22f, 0.12f});
  EXPECT_NEAR(m.shininess, 30.0f, 1e-4f);  // alpha = 0.25, 2 / 0.0625 - 2
  expectVec3Near(m.emission, {4.0f, 2.0f, 0.0f});
  // Defaults: base 1, metallic 1 -> kd 0, ks 1; roughness 0 -> the cap 1e4.
  expectVec3Near(s.materials[1].kd, glm::vec3(0.0f));
  expectVec3Near(s.materials[1].ks, glm::vec3(1.0f));
  EXPECT_FLOAT_EQ(s.materials[1].shininess, 1e4f);
}

TEST(GltfFeatures, PunctualPointLightAndSkippedSpot) {
  TempDir dir;
  json doc = triangleJson();
  doc["extensionsUsed"] = {"KHR_lights_punctual"};
  doc["extensions"]["KHR_lights_punctual"]["lights"] = json::array(
      {{{"type", "point"}, {"name", "bulb"}, {"color", {1.0, 0.5, 0.25}}, {"intensity", 8.0}},
       {{"type", "spot"}, {"spot", json::object()}},
       {{"type", "directional"}}});
  for (int i = 0; i < 3; ++i) {
    doc["nodes"].push_back({{"translation", {1.0 + i, 2.0, 3.0}},
                            {"extensions", {{"KHR_lights_punctual", {{"light", i}}}}}});
    doc["scenes"][0]["nodes"].push_back(i + 1);
  }
  const Scene s = loadGltf(writeJson(dir, "point.gltf", doc));
  ASSERT_EQ(s.pointLights.size(), 1u);
  EXPECT_EQ(s.pointLights[0].name, "bulb");
  expectVec3Near(s.pointLights[0].position, {1, 2, 3});
  expectVec3Near(s.pointLights[0].intensity, {8, 4, 2});
  EXPECT_EQ(countNotes(s, "spot/directional"), 1);
  EXPECT_TRUE(hasNote(s, "skipped 2"));
}

TEST(GltfFeatures, FlatNormalsWhenNormalIsMissing) {
  TempDir dir;
  GltfBuilder g;
  // A quad in the XZ plane, counter-clockwise seen from +Y, sharing 4 vertices.
  g.addRoot(
      {{"mesh", g.addMesh({{0, 0, 0}, {0, 0, 1}, {1, 0, 1}, {1, 0, 0}}, {}, {0, 1, 2, 0, 2, 3})}});
  const Scene s = loadGltf(g.writeGltf(dir, "flat"));
  ASSERT_EQ(s.meshes.size(), 1u);
  const Mesh& m = s.meshes[0];
  EXPECT_EQ(m.positions.size(), 6u);  // un-shared
  EXPECT_EQ(m.indices.size(), 6u);
  for (const glm::vec3& n : m.normals) expectVec3Near(n, {0, 1, 0});
  EXPECT_EQ(countNotes(s, "flat normals"), 1);
}

TEST(GltfFeatures, NegativeScaleKeepsOutwardNormalsAndCcwFronts) {
  TempDir dir;
  GltfBuilder g;
  std::vector<glm::vec3> p, n;
  std::vector<std::uint16_t> idx;
  cubeData(p, n, idx);
  const int mesh = g.addMesh(p, n, idx);
  g.addRoot({{"mesh", mesh}, {"scale", {-1, 1, 1}}, {"translation", {3, 0, 0}}});
  g.addRoot({{"mesh", mesh}, {"scale", {-2, -1, 3}}});                  // det < 0, non-uniform
  g.addRoot({{"mesh", mesh}, {"scale", {-1, -1, 1}}});                  // det > 0
  g.addRoot({{"mesh", g.addMesh(p, {}, idx)}, {"scale", {1, 1, -1}}});  // flat normals path
  const Scene s = loadGltf(g.writeGltf(dir, "mirror"));
  ASSERT_EQ(s.meshes.size(), 4u);
  for (const Mesh& m : s.meshes) {
    SCOPED_TRACE(m.node);
    glm::vec3 centre(0.0f);
    for (const glm::vec3& q : m.positions) centre += q / float(m.positions.size());
    for (std::size_t t = 0; t < m.indices.size(); t += 3) {
      const glm::vec3 a = m.positions[m.indices[t]], b = m.positions[m.indices[t + 1]],
                      c = m.positions[m.indices[t + 2]];
      const glm::vec3 geometric = glm::normalize(glm::cross(b - a, c - a));
      const glm::vec3 outward = (a + b + c) / 3.0f - centre;
      EXPECT_GT(glm::dot(geometric, outward), 0.0f) << "front face not CCW from outside";
      for (int k = 0; k < 3; ++k)
        expectVec3Near(m.normals[m.indices[t + std::size_t(k)]], geometric, 1e-5f);
    }
  }
}

TEST(GltfFeatures, DegenerateTrianglesAndInvalidNormalsNeverGiveNaN) {
  TempDir dir;
  GltfBuilder g;
  // Zero-area (collinear) triangle, with and without NORMAL; zero normals are invalid.
  const std::vector<glm::vec3> line = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  g.addRoot({{"mesh", g.addMesh(line, {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}}, {0, 1, 2})}});
  g.addRoot({{"mesh", g.addMesh(line, {}, {0, 1, 2})}});
  // A good triangle whose second normal is zero: replaced by the face normal (+Z).
  g.addRoot({{"mesh", g.addMesh({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}},
                                {{0, 0, 1}, {0, 0, 0}, {0, 0, 1}}, {0, 1, 2})}});
  const Scene s = loadGltf(g.writeGltf(dir, "degenerate"));
  expectWellFormed(s);
  ASSERT_EQ(s.meshes.size(), 3u);
  EXPECT_EQ(s.triangleCount(), 3u);  // degenerate triangles are kept
  expectVec3Near(s.meshes[2].normals[1], {0, 0, 1});
  EXPECT_TRUE(hasNote(s, "invalid normal"));
}

TEST(GltfFeatures, MissingAndUndecodableImagesAreNotErrors) {
  TempDir dir;
  GltfBuilder g;
  writeText(dir.file("garbage.png"), "this is not a PNG");
  g.doc["images"] = json::array({{{"uri", "missing.png"}}, {{"uri", "garbage.png"}}});
  g.doc["textures"] = json::array({{{"source", 0}}, {{"source", 1}}});
  g.doc["materials"] =
      json::array({{{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}},
                   {{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 1}}}}}}});
  g.addRoot({{"mesh", addTriangleMesh(g, 0)}});
  g.addRoot({{"mesh", addTriangleMesh(g, 1)}});
  const Scene s = loadGltf(g.writeGltf(dir, "images"));
  EXPECT_TRUE(s.textures.empty());
  ASSERT_EQ(s.materials.size(), 2u);
  EXPECT_EQ(s.materials[0].baseColorTexture, -1);
  EXPECT_EQ(s.materials[1].baseColorTexture, -1);
  EXPECT_TRUE(hasNote(s, "missing.png"));
  EXPECT_TRUE(hasNote(s, "garbage.png"));
  EXPECT_TRUE(hasNote(s, "cannot be decoded"));
}

TEST(GltfFeatures, GlbImageInBufferView) {
  TempDir dir;
  const std::string jpg = kShared + "/models-real/hotel-room/baseColor_2.jpg";
  std::ifstream in(jpg, std::ios::binary);
  const std::vector<char> bytes((std::istreambuf_iterator<char>(in)),
                                std::istreambuf_iterator<char>());
  ASSERT_FALSE(bytes.empty());
  GltfBuilder g;
  const int view = g.addView(bytes.data(), bytes.size());
  g.doc["images"] = json::array({{{"bufferView", view}, {"mimeType", "image/jpeg"}}});
  g.doc["textures"] = json::array({{{"source", 0}}});
  g.doc["materials"] =
      json::array({{{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}}});
  g.addRoot({{"mesh", addTriangleMesh(g, 0)}});
  std::vector<unsigned char> glb = g.glbBytes();
  writeBytes(dir.file("image.glb"), glb.data(), glb.size());
  const Scene s = loadGltf(dir.file("image.glb"));
  ASSERT_EQ(s.textures.size(), 1u);
  EXPECT_GE(s.textures[0].width, 256);
  EXPECT_EQ(s.materials[0].baseColorTexture, 0);

  // tinygltf would read such a view out of bounds: refused before it runs.
  g.doc["bufferViews"][std::size_t(view)]["byteLength"] = g.bin.size() + 100;
  glb = g.glbBytes();
  writeBytes(dir.file("image-bad.glb"), glb.data(), glb.size());
  expectError(dir.file("image-bad.glb"), {"image 0", "exceeds"});
}

TEST(GltfFeatures, OccluderExtensionAndNoScenes) {
  TempDir dir;
  GltfBuilder g;
  g.doc.erase("scene");
  g.doc.erase("scenes");
  g.doc["extensionsRequired"] = {"LINEA_occluder"};
  g.doc["nodes"].push_back({{"mesh", addTriangleMesh(g)},
                            {"extensions", {{"LINEA_occluder", {{"castsShadows", false}}}}}});
  g.doc["nodes"].push_back({{"mesh", addTriangleMesh(g)}, {"children", {2}}});
  g.doc["nodes"].push_back({{"mesh", addTriangleMesh(g)}, {"translation", {0, 0, 1}}});
  const Scene s = loadGltf(g.writeGltf(dir, "noscene"));
  ASSERT_EQ(s.meshes.size(), 3u);  // all root nodes (0 and 1) and the child of 1
  EXPECT_FALSE(s.meshes[0].castsShadows);
  EXPECT_TRUE(s.meshes[1].castsShadows);
  EXPECT_EQ(s.meshes[2].node, 2);
  EXPECT_FLOAT_EQ(s.meshes[2].positions[0].z, 1.0f);
}

TEST(GltfFeatures, SphereOccluderReplacesTheMeshTriangles) {
  TempDir dir;
  GltfBuilder g;
  g.doc["extensionsUsed"] = {"LINEA_occluder"};
  // A sphere on a mesh node, scaled by 2 and moved: centre and radius follow the transform.
  g.addRoot({{"mesh", addTriangleMesh(g)},
             {"translation", {1, 2, 3}},
             {"scale", {2, 2, 2}},
             {"extensions",
              {{"LINEA_occluder", {{"sphere", {{"center", {0, 1, 0}}, {"radius", 0.5}}}}}}}});
  // A sphere without a mesh, and one that opts out of shadows.
  g.addRoot({{"extensions", {{"LINEA_occluder", {{"sphere", {{"radius", 1.5}}}}}}}});
  g.addRoot({{"extensions",
              {{"LINEA_occluder", {{"castsShadows", false}, {"sphere", {{"radius", 1}}}}}}}});
  const Scene s = loadGltf(g.writeGltf(dir, "spheres"));
  ASSERT_EQ(s.meshes.size(), 1u);
  EXPECT_FALSE(s.meshes[0].castsShadows);  // the exact sphere shadows instead
  ASSERT_EQ(s.spheres.size(), 2u);
  EXPECT_NEAR(s.spheres[0].center.x, 1.0f, 1e-6f);
  EXPECT_NEAR(s.spheres[0].center.y, 4.0f, 1e-6f);
  EXPECT_NEAR(s.spheres[0].center.z, 3.0f, 1e-6f);
  EXPECT_NEAR(s.spheres[0].radius, 1.0f, 1e-6f);
  EXPECT_EQ(s.spheres[0].node, 0);
  EXPECT_NEAR(s.spheres[1].radius, 1.5f, 1e-6f);
  EXPECT_EQ(s.spheres[1].node, 1);
}

TEST(GltfErrors, BadSphereOccluders) {
  TempDir dir;
  auto write = [&](const json& ext, const json& scale, const char* name) {
    GltfBuilder g;
    g.addMesh({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {}, {});
    g.addRoot({{"mesh", 0}, {"scale", scale}, {"extensions", {{"LINEA_occluder", ext}}}});
    return g.writeGltf(dir, name);
  };
  expectError(write({{"sphere", {{"radius", -1}}}}, {1, 1, 1}, "neg"), {"node 0", "radius"});
  expectError(write({{"sphere", {{"center", {0, 1}}, {"radius", 1}}}}, {1, 1, 1}, "center"),
              {"node 0", "center"});
  expectError(write({{"sphere", {{"radius", 1}}}}, {1, 2, 1}, "scale"),
              {"node 0", "uniform scale"});
  expectError(write({{"castsShadows", 1}}, {1, 1, 1}, "flag"), {"node 0", "castsShadows"});
}

TEST(GltfFeatures, NormalizedIntegerTexcoords) {
  TempDir dir;
  GltfBuilder g;
  addTriangleMesh(g);
  const std::uint8_t u8[] = {0, 255, 255, 0, 51, 102};
  const std::uint16_t u16[] = {0, 65535, 65535, 0, 13107, 26214};
  const int a8 = g.addAccessor(g.addView(u8, sizeof u8), 5121, 3, "VEC2");
  const int a16 = g.addAccessor(g.addView(u16, sizeof u16), 5123, 3, "VEC2");
  g.doc["accessors"][std::size_t(a8)]["normalized"] = true;
  g.doc["accessors"][std::size_t(a16)]["normalized"] = true;
  json prim = g.doc["meshes"][0]["primitives"][0];
  prim["attributes"]["TEXCOORD_0"] = a8;
  g.doc["meshes"][0]["primitives"][0] = prim;
  prim["attributes"]["TEXCOORD_0"] = a16;
  g.doc["meshes"][0]["primitives"].push_back(prim);
  g.addRoot({{"mesh", 0}});
  const Scene s = loadGltf(g.writeGltf(dir, "uv"));
  ASSERT_EQ(s.meshes.size(), 2u);
  for (const Mesh& m : s.meshes) {
    ASSERT_EQ(m.uvs.size(), 3u);
    EXPECT_FLOAT_EQ(m.uvs[0].x, 0.0f);
    EXPECT_FLOAT_EQ(m.uvs[0].y, 1.0f);
    EXPECT_FLOAT_EQ(m.uvs[1].x, 1.0f);
    EXPECT_FLOAT_EQ(m.uvs[2].x, 0.2f);
    EXPECT_FLOAT_EQ(m.uvs[2].y, 0.4f);
  }
  // Integer texture coordinates that are not normalized are invalid glTF.
  g.doc["accessors"][std::size_t(a8)].erase("normalized");
  expectError(g.writeGltf(dir, "uv-int"), {"TEXCOORD_0"});
}

TEST(GltfFeatures, OptionalUnknownExtensionIsNoted) {
  TempDir dir;
  json doc = triangleJson();
  doc["extensionsUsed"] = {"KHR_materials_clearcoat", "LINEA_materials_phong"};
  const Scene s = loadGltf(writeJson(dir, "used.gltf", doc));
  EXPECT_EQ(countNotes(s, "KHR_materials_clearcoat"), 1);
  EXPECT_FALSE(hasNote(s, "LINEA_materials_phong"));
}

// ---------------------------------------------------------------------------------------------
// Inputs whose cost a small file could make unbounded

TEST(GltfBounds, NestingDepthIgnoresStringsAndEscapes) {
  using gltf::jsonNestingDepth;
  EXPECT_EQ(jsonNestingDepth("{}", 10), 1u);
  EXPECT_EQ(jsonNestingDepth("{\"a\": [[1], {\"b\": []}]}", 10), 4u);
  EXPECT_EQ(jsonNestingDepth("{\"a\": \"[[[[{{{{\"}", 10), 1u);
  EXPECT_EQ(jsonNestingDepth("{\"a\": \"\\\"[[[[\"}", 10), 1u);  // escaped quote stays inside
  EXPECT_EQ(jsonNestingDepth("{\"a\": \"\\\\\", \"b\": [[]]}", 10), 3u);  // escaped backslash
  EXPECT_EQ(jsonNestingDepth(std::string(1000, '['), 10), 11u);           // stops past the limit
  EXPECT_EQ(jsonNestingDepth("]]]}}}[", 10), 1u);                         // never below zero
}

// 200,000 nested arrays in "extras" overflowed the 8 MiB stack in tinygltf's recursive parse.
TEST(GltfBounds, DeeplyNestedExtrasAreAnErrorNotACrash) {
  TempDir dir;
  const std::size_t depth = 200000;
  std::string text = triangleJson().dump();
  ASSERT_EQ(text.back(), '}');
  text.pop_back();
  text += ",\"extras\":" + std::string(depth, '[') + std::string(depth, ']') + "}";
  writeText(dir.file("nested.gltf"), text);
  expectError(dir.file("nested.gltf"), {"nested deeper than 128"});

  // At the bound it loads.
  std::string ok = triangleJson().dump();
  ok.pop_back();
  const std::size_t allowed = gltf::kMaxJsonDepth - 1;  // the root object is one level
  ok += ",\"extras\":" + std::string(allowed, '[') + std::string(allowed, ']') + "}";
  writeText(dir.file("deep-ok.gltf"), ok);
  EXPECT_EQ(loadGltf(dir.file("deep-ok.gltf")).triangleCount(), 1u);
}

// A mesh instanced by many nodes is baked once per node: refused before any is baked.
TEST(GltfBounds, InstancedTrianglesAreBoundedBeforeBaking) {
  TempDir dir;
  GltfBuilder g;
  std::vector<glm::vec3> p(3 * 20000);
  for (std::size_t i = 0; i < p.size(); ++i)
    p[i] = glm::vec3(float(i % 3 == 1), float(i % 3 == 2), 0.0f);
  const int mesh = g.addMesh(p, {}, {});
  for (int i = 0; i < 1000; ++i)
    g.addRoot({{"mesh", mesh}, {"translation", {0.0, 0.0, double(i)}}});
  expectError(g.writeGltf(dir, "instanced"), {"more than 16777216 triangles"});
}

// An accessor without a bufferView is all zeros and free in the file: bounded by the decode
// budget before anything is allocated.
TEST(GltfBounds, HugeAccessorWithoutBufferViewIsAnError) {
  TempDir dir;
  GltfBuilder g;
  g.doc["accessors"].push_back(
      {{"componentType", 5126}, {"count", std::size_t(1) << 27}, {"type", "VEC3"}});
  const int indices = g.addIndices({0, 1, 2});
  g.doc["meshes"].push_back(
      {{"primitives", json::array({{{"attributes", {{"POSITION", 0}}}, {"indices", indices}}})}});
  g.addRoot({{"mesh", 0}});
  expectError(g.writeGltf(dir, "zeros"), {"accessor 0", "exceed 134217728 values"});
}

// Primitives sharing one large accessor decode it each time, as nodes instancing a mesh do:
// every use is counted (a file doing so is refused once the uses add up).
TEST(GltfBounds, DecodeBudgetCountsEveryUse) {
  gltf::DecodeBudget budget(100);
  budget.spend(30, 3, "first");
  EXPECT_NO_THROW(budget.spend(1, 10, "second"));
  try {
    budget.spend(1, 1, "third");
    ADD_FAILURE() << "the budget of 100 was spent and it still gave";
  } catch (const gltf::LoadError& e) {
    EXPECT_NE(std::string(e.what()).find("third"), std::string::npos) << e.what();
  }
  // A count whose product with the components would wrap around is refused too.
  gltf::DecodeBudget big;
  EXPECT_THROW(big.spend(std::size_t(1) << 62, 4, "huge"), gltf::LoadError);
}

// A PNG's header can claim any size: its pixels are not decoded past the bound.
TEST(GltfBounds, ImageClaimingHugeSizeIsSkippedWithANote) {
  TempDir dir;
  // Signature, IHDR (16000 x 16000, 8-bit RGBA: 1 GB decoded, which stb itself would still
  // allocate), IEND; stb reads the size from IHDR alone.
  std::vector<unsigned char> png = {0x89, 'P', 'N', 'G', 0x0D, 0x0A, 0x1A, 0x0A,
                                    0,    0,   0,   13,  'I',  'H',  'D',  'R'};
  for (std::uint32_t v : {16000u, 16000u})
    for (int s = 24; s >= 0; s -= 8) png.push_back(static_cast<unsigned char>(v >> s));
  png.insert(png.end(), {8, 6, 0, 0, 0, 0, 0, 0, 0});  // depth, colour, methods, CRC
  png.insert(png.end(), {0, 0, 0, 0, 'I', 'E', 'N', 'D', 0xAE, 0x42, 0x60, 0x82});
  writeBytes(dir.file("huge.png"), png.data(), png.size());
  GltfBuilder g;
  g.doc["images"] = json::array({{{"uri", "huge.png"}}});
  g.doc["textures"] = json::array({{{"source", 0}}});
  g.doc["materials"] =
      json::array({{{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}}});
  g.addRoot({{"mesh", addTriangleMesh(g, 0)}});
  const Scene s = loadGltf(g.writeGltf(dir, "huge"));
  EXPECT_TRUE(s.textures.empty());
  EXPECT_TRUE(hasNote(s, "16000x16000 pixels, more than linea decodes")) << s.notes.size();
}

}  // namespace
}  // namespace linea
