// Tests of the shipped scene generators through the glTF writer and back through loadGltf: the
// facts the paper and the issue state about each scene, and byte-for-byte determinism.
#include "scene/scene_generators.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <string>

#include "core/light_buffer.h"
#include "scene/gltf_loader.h"
#include "scene/occluders.h"
#include "scene/temp_dir_test.h"

namespace linea {
namespace {

namespace fs = std::filesystem;

class Generated : public TempDirTest {
 protected:
  Scene load(const std::string& name, int level = 0) {
    const std::optional<GltfWriter> w = generateScene(name, level);
    if (!w) throw std::runtime_error("no scene " + name);
    const std::string path = (dir_ / (name + ".gltf")).string();
    w->write(path);
    return loadGltf(path);
  }
};

double length(const LinearLight& l) {
  return glm::length(glm::dvec3(l.b) - glm::dvec3(l.a));
}

const Material& materialNamed(const Scene& s, const std::string& name) {
  for (const Material& m : s.materials)
    if (m.name == name) return m;
  throw std::runtime_error("no material " + name);
}

Bounds boundsOfMaterial(const Scene& s, const std::string& name) {
  Bounds b;
  for (const Mesh& m : s.meshes)
    if (s.materials[std::size_t(m.material)].name == name)
      for (const glm::vec3& p : m.positions) b.extend(p);
  return b;
}

TEST_F(Generated, EveryScene_LoadsWithACameraAndLights_Deterministically) {
  std::set<std::string> names;
  for (const SceneGenerator& g : sceneGenerators()) {
    SCOPED_TRACE(g.name);
    EXPECT_TRUE(names.insert(g.name).second) << "duplicate name";
    EXPECT_FALSE(g.description.empty());
    const Scene s = load(g.name);
    EXPECT_GE(s.cameras.size(), 1u);
    EXPECT_GE(s.linearLights.size() + s.pointLights.size(), 1u);
    EXPECT_GT(s.triangleCount(), 0u);
    EXPECT_TRUE(s.notes.empty()) << s.notes.front();  // nothing skipped or defaulted
    EXPECT_EQ(generateScene(g.name)->text(), generateScene(g.name)->text());
  }
  EXPECT_FALSE(generateScene("no such scene").has_value());
}

// The rows of a room's tubes, each level and near the ceiling but under it; the rows by z.
std::size_t ceilingRows(const Scene& s) {
  const Bounds b = s.bounds();
  std::set<float> rows;
  for (const LinearLight& l : s.linearLights) {
    EXPECT_NEAR(l.a.y, l.b.y, 1e-6f);
    EXPECT_GT(l.a.y, b.hi.y - 0.5f);  // near the ceiling
    EXPECT_LT(l.a.y, b.hi.y);         // but under it
    rows.insert(l.a.z);
  }
  return rows.size();
}

// "A linear light source of length 10 is positioned at 5 units above a primitive located at 1
// unit above a plane. [...] The specular coefficient n is 64 for the primitive and 32 for the
// plane." (Poulin & Amanatides, Table I.)
// models/ holds each generator's output as committed; tools/make-models.sh rewrites them.
TEST(ShippedModels, MatchTheirGenerators) {
  for (const SceneGenerator& g : sceneGenerators()) {
    const fs::path path = fs::path(LINEA_SOURCE_DIR) / "models" / (g.name + ".gltf");
    std::ifstream in(path, std::ios::binary);
    ASSERT_TRUE(in) << path << " is missing: run tools/make-models.sh";
    const std::string committed((std::istreambuf_iterator<char>(in)),
                                std::istreambuf_iterator<char>());
    EXPECT_TRUE(committed == generateScene(g.name)->text())
        << path << " differs from its generator: run tools/make-models.sh and commit the result";
  }
}

TEST_F(Generated, TableOneScenesFollowThePaper) {
  for (const char* name :
       {"table1-square", "table1-cube", "table1-sphere", "table1-disk", "table1-patch"}) {
    SCOPED_TRACE(name);
    const Scene s = load(name);
    ASSERT_EQ(s.linearLights.size(), 1u);
    EXPECT_TRUE(s.pointLights.empty());
    const LinearLight& l = s.linearLights[0];
    EXPECT_NEAR(length(l), 10.0, 1e-5);
    EXPECT_EQ(materialNamed(s, "primitive").shininess, 64.0f);
    EXPECT_EQ(materialNamed(s, "plane").shininess, 32.0f);
    const Bounds prim = boundsOfMaterial(s, "primitive");
    const Bounds plane = boundsOfMaterial(s, "plane");
    EXPECT_NEAR(prim.lo.y - plane.hi.y, 1.0f, 1e-4f);  // 1 above the plane
    EXPECT_NEAR(l.a.y - prim.hi.y, 5.0f, 1e-4f);       // 5 above the primitive
    EXPECT_NEAR(l.b.y, l.a.y, 1e-6f);                  // level
    // Similar shadows: each primitive's horizontal footprint is within a factor 2 of 4 units^2.
    const float footprint = (prim.hi.x - prim.lo.x) * (prim.hi.z - prim.lo.z);
    EXPECT_GT(footprint, 2.0f);
    EXPECT_LT(footprint, 8.0f);
  }
}

TEST_F(Generated, PlatesOneAndTwo) {
  const Scene one = load("plate1"), two = load("plate2");
  EXPECT_EQ(one.pointLights.size(), 7u);
  EXPECT_TRUE(one.linearLights.empty());
  EXPECT_EQ(two.linearLights.size(), 1u);
  EXPECT_TRUE(two.pointLights.empty());
  EXPECT_EQ(one.spheres.size(), 1u);  // the sphere shadows exactly
  EXPECT_EQ(two.spheres.size(), 1u);
}

TEST_F(Generated, CafeteriaHasTwelveTubesInCeilingRows) {
  const Scene s = load("cafeteria");
  ASSERT_EQ(s.linearLights.size(), 12u);
  EXPECT_EQ(ceilingRows(s), 3u);
  EXPECT_GE(s.cameras.size(), 2u);
  for (const char* m : {"table", "chair", "tray", "counter"}) EXPECT_NO_THROW(materialNamed(s, m));
}

// Issue 12's second room of the cafeteria's kind: tubes in ceiling rows over bookcases, tables
// and chairs, nearly all of it boxes, which the sector count is chosen by (one occluder each).
TEST_F(Generated, LibraryHasSixteenTubesOverBookcases) {
  const Scene s = load("library");
  ASSERT_EQ(s.linearLights.size(), 16u);
  EXPECT_EQ(ceilingRows(s), 4u);
  const Bounds b = s.bounds();
  EXPECT_GE(s.cameras.size(), 2u);
  for (const char* m : {"bookcase", "table", "chair", "book 0", "book 5"})
    EXPECT_NO_THROW(materialNamed(s, m));
  // The bookcases stand inside the room, below the tubes.
  const Bounds cases = boundsOfMaterial(s, "bookcase");
  EXPECT_GE(cases.lo.x, b.lo.x - 1e-4f);
  EXPECT_LT(cases.hi.y, s.linearLights[0].a.y);
  const std::size_t n = occluderCount(s);
  EXPECT_GT(n, 1500u);  // the books
  EXPECT_LT(10 * n, s.triangleCount());
  EXPECT_EQ(defaultSectors(n), 72);
}

TEST_F(Generated, DeskHasItsObjects) {
  const Scene s = load("desk");
  ASSERT_EQ(s.linearLights.size(), 1u);
  EXPECT_EQ(s.spheres.size(), 1u);  // the paperweight
  for (const char* m : {"desk", "lamp", "paperweight", "pen holder"})
    EXPECT_NO_THROW(materialNamed(s, m));
  // The lamp's arm stands below the tube: it is an occluder above the desk.
  const Bounds lamp = boundsOfMaterial(s, "lamp");
  EXPECT_LT(lamp.lo.y, s.linearLights[0].a.y);
  // Its cylinders (the lamp's base and arms, the pen holder and pens) are solids open at both
  // ends, so that the tile lists can leave out their faces turned away (a seam open by a float
  // step made one of the arms none); the boxes are boxes.
  int tubes = 0;
  for (const Mesh& m : s.meshes) {
    if (m.name != "cylinder") continue;
    const std::optional<SolidBounds> solid = solidOf(m);
    ASSERT_TRUE(solid) << "a cylinder of the desk is no solid";
    EXPECT_EQ(solid->caps.size(), 2u);
    ++tubes;
  }
  EXPECT_EQ(tubes, 7);
}

TEST_F(Generated, SphereflakeAndTetrahedronCounts) {
  EXPECT_EQ(load("sphereflake").spheres.size(), 91u);  // 1 + 9 + 81, Table II's
  EXPECT_EQ(load("sphereflake", 2).spheres.size(), 10u);
  const Scene t = load("tetrahedron");
  std::size_t tetra = 0;
  for (const Mesh& m : t.meshes)
    if (t.materials[std::size_t(m.material)].name == "tetrahedron") tetra += m.indices.size() / 3;
  EXPECT_EQ(tetra, 4096u);  // Table III's
  EXPECT_EQ(generateScene("tetrahedron", 3).has_value(), true);
  EXPECT_THROW(generateScene("tetrahedron", 99), std::invalid_argument);
}

}  // namespace
}  // namespace linea
