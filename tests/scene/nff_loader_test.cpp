// Tests of loadNff against Haines' SPD files in ../shared/spd (counts from their README) and
// against small files written here, good and broken.
#include "scene/nff_loader.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "scene/gltf_loader.h"
#include "scene/temp_dir_test.h"

namespace linea {
namespace {

namespace fs = std::filesystem;

const std::string kSpd = std::string(LINEA_SHARED_DIR) + "/spd/";

std::size_t sphereMeshTriangles(const Scene& s) {
  std::size_t n = 0;
  for (const Mesh& m : s.meshes)
    if (!m.castsShadows) n += m.indices.size() / 3;
  return n;
}

std::size_t occludingTriangles(const Scene& s) {
  std::size_t n = 0;
  for (const Mesh& m : s.meshes)
    if (m.castsShadows) n += m.indices.size() / 3;
  return n;
}

double triangleArea(const Scene& s) {
  double area = 0.0;
  for (const Mesh& m : s.meshes) {
    if (!m.castsShadows) continue;
    for (std::size_t i = 0; i < m.indices.size(); i += 3) {
      const glm::dvec3 a(m.positions[m.indices[i]]), b(m.positions[m.indices[i + 1]]),
          c(m.positions[m.indices[i + 2]]);
      area += 0.5 * glm::length(glm::cross(b - a, c - a));
    }
  }
  return area;
}

// The area of every `p` polygon in an NFF file by Newell's formula, read here independently of
// the loader (and of its triangulation).
double polygonAreaOfFile(const std::string& path) {
  std::ifstream in(path);
  std::string word;
  double area = 0.0;
  while (in >> word) {
    if (word != "p") continue;
    int n = 0;
    in >> n;
    std::vector<glm::dvec3> v(static_cast<std::size_t>(n));
    for (auto& p : v) in >> p.x >> p.y >> p.z;
    glm::dvec3 newell(0.0);
    for (std::size_t i = 0; i < v.size(); ++i) newell += glm::cross(v[i], v[(i + 1) % v.size()]);
    area += 0.5 * glm::length(newell);
  }
  return area;
}

TEST(NffLoader, SphereflakeLevel2) {
  NffCounts c;
  const Scene s = loadNff(kSpd + "balls_sf2.nff", &c);
  EXPECT_EQ(c.spheres, 91);
  EXPECT_EQ(c.polygons, 1);  // the floor
  EXPECT_EQ(c.lights, 3);
  ASSERT_EQ(s.spheres.size(), 91u);
  EXPECT_EQ(s.pointLights.size(), 3u);
  ASSERT_EQ(s.cameras.size(), 1u);
  EXPECT_EQ(occludingTriangles(s), 2u);  // the spheres shadow as exact spheres only
  EXPECT_GT(sphereMeshTriangles(s), 91u * 100u);
  // The README: the spheres lie within [-0.95, 0.95]^2 in x, y and [-0.5, 0.83] in z (NFF's
  // up), so within y in [-0.5, 0.83] here, and the biggest has radius 0.5.
  float biggest = 0.0f;
  for (const SphereOccluder& o : s.spheres) {
    EXPECT_GE(o.center.y - o.radius, -0.5f - 1e-4f);
    EXPECT_LE(o.center.y + o.radius, 0.83f + 1e-2f);
    EXPECT_LE(std::abs(o.center.x) + o.radius, 0.96f);
    biggest = std::max(biggest, o.radius);
  }
  EXPECT_NEAR(biggest, 0.5f, 1e-6f);
  // Z-up to Y-up: the camera's eye (2.1, 1.3, 1.7) is at (2.1, 1.7, -1.3), looking at the origin.
  const glm::vec3 eye(s.cameras[0].worldFromView[3]);
  EXPECT_NEAR(eye.x, 2.1f, 1e-5f);
  EXPECT_NEAR(eye.y, 1.7f, 1e-5f);
  EXPECT_NEAR(eye.z, -1.3f, 1e-5f);
  const glm::vec3 forward = -glm::vec3(s.cameras[0].worldFromView[2]);
  EXPECT_GT(glm::dot(forward, glm::normalize(-eye)), 0.9999f);
  EXPECT_NEAR(s.cameras[0].yfov, glm::radians(45.0f), 1e-6f);
  // Every vertex of the tessellated spheres lies on one of the spheres, its normal outward.
  int off = 0;
  for (const Mesh& m : s.meshes) {
    if (m.castsShadows) continue;
    ASSERT_EQ(m.positions.size(), m.normals.size());
    for (std::size_t i = 0; i < m.positions.size(); ++i) {
      bool on = false;
      for (const SphereOccluder& o : s.spheres) {
        const glm::vec3 d = m.positions[i] - o.center;
        on |= std::abs(glm::length(d) - o.radius) < 1e-5f * (1.0f + o.radius) &&
              glm::dot(d / o.radius, m.normals[i]) > 0.9999f;
      }
      off += !on;
    }
  }
  EXPECT_EQ(off, 0);
}

TEST(NffLoader, SphereflakeLevel4Has7381Spheres) {
  NffCounts c;
  const Scene s = loadNff(kSpd + "balls_sf4.nff", &c);
  EXPECT_EQ(c.spheres, 7381);
  EXPECT_EQ(s.spheres.size(), 7381u);
  // Tessellation stays within its budget even for thousands of spheres.
  EXPECT_LE(sphereMeshTriangles(s), 1100000u);
}

TEST(NffLoader, TetrahedronHas4096Triangles) {
  NffCounts c;
  const Scene s = loadNff(kSpd + "tetra_sf6.nff", &c);
  EXPECT_EQ(c.polygons, 4096);
  EXPECT_EQ(c.lights, 1);
  EXPECT_EQ(s.triangleCount(), 4096u);
  EXPECT_TRUE(s.spheres.empty());
  const Bounds b = s.bounds();
  for (int k = 0; k < 3; ++k) {
    EXPECT_GE(b.lo[k], -1.0f - 1e-5f);
    EXPECT_LE(b.hi[k], 1.0f + 1e-5f);
  }
}

TEST(NffLoader, GearsConcaveFacesTriangulateToTheirArea) {
  NffCounts c;
  const std::string path = kSpd + "gears_sf4.nff";
  const Scene s = loadNff(path, &c);
  EXPECT_EQ(c.polygons, 9345);
  EXPECT_EQ(c.lights, 5);
  // Two 144-gons per gear, each concave: 64 gears.
  EXPECT_EQ(c.concavePolygons, 128);
  EXPECT_EQ(c.concavePolygons / 2, 64);
  // An n-gon becomes n - 2 triangles: 128 * 142 + 9216 * 2 + 2.
  EXPECT_EQ(s.triangleCount(), 128u * 142u + 9216u * 2u + 2u);
  // The triangles cover exactly the polygons' area: a fan over a concave face would cover more.
  const double expected = polygonAreaOfFile(path);
  EXPECT_NEAR(triangleArea(s), expected, 1e-5 * expected);
  // 13 transparent gears (T = 0.8): two-sided materials.
  int twoSided = 0;
  for (const Material& m : s.materials) twoSided += m.doubleSided;
  EXPECT_GE(twoSided, 1);
}

TEST(NffLoader, LoadSceneDispatchesOnTheExtension) {
  EXPECT_EQ(loadScene(kSpd + "tetra_sf6.nff").triangleCount(), 4096u);
  EXPECT_EQ(loadScene(std::string(LINEA_SHARED_DIR) + "/gltf-samples/Box.gltf").triangleCount(),
            12u);
}

// ---- Small files written here ----

class NffFile : public TempDirTest {
 protected:
  std::string write(const std::string& text) {
    const std::string path = (dir_ / "scene.nff").string();
    std::ofstream(path, std::ios::binary) << text;
    return path;
  }
  // Expects an error naming the file and containing `part`.
  void expectError(const std::string& text, const std::string& part) {
    const std::string path = write(text);
    try {
      loadNff(path);
      ADD_FAILURE() << "loaded, expected an error with '" << part << "' for:\n" << text;
    } catch (const SceneError& e) {
      EXPECT_EQ(e.file(), path);
      EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);
      EXPECT_NE(e.message().find(part), std::string::npos)
          << "'" << e.message() << "' lacks '" << part << "'";
    }
  }
};

const char* kTriangle = "f 1 1 1 0.8 0 0 0 1\np 3\n0 0 0\n1 0 0\n0 1 0\n";

TEST_F(NffFile, PolygonPatchConeAndMaterial) {
  const Scene s = loadNff(write(std::string("l 0 0 5 0.5 0.5 0.5\n") +
                                "f 1 0.5 0.25 0.8 0.3 20 0 1\n"
                                "pp 3\n0 0 0 0 0 1\n1 0 0 0 0 1\n0 1 0 0.6 0 0.8\n"
                                "c\n0 0 0 0.5\n0 0 2 0.25\n"
                                "f 1 1 1 1 0 100000 0.5 1.5\n" +
                                kTriangle));
  ASSERT_EQ(s.materials.size(), 3u);
  EXPECT_NEAR(s.materials[0].kd.y, 0.4f, 1e-6f);
  EXPECT_NEAR(s.materials[0].ks.x, 0.3f, 1e-6f);
  EXPECT_EQ(s.materials[0].shininess, 20.0f);
  EXPECT_FALSE(s.materials[0].doubleSided);
  EXPECT_EQ(s.materials[1].shininess, 1.0f);  // Ks = 0: no highlight, whatever Shine says
  EXPECT_TRUE(s.materials[1].doubleSided);    // T > 0
  ASSERT_EQ(s.pointLights.size(), 1u);
  EXPECT_NEAR(s.pointLights[0].position.y, 5.0f, 1e-6f);  // z up becomes y up
  // The patch keeps its vertex normals (turned to Y-up): (0.6, 0, 0.8) becomes (0.6, 0.8, 0).
  bool found = false;
  for (const Mesh& m : s.meshes)
    for (const glm::vec3& n : m.normals)
      found |= glm::length(n - glm::vec3(0.6f, 0.8f, 0.0f)) < 1e-5f;
  EXPECT_TRUE(found);
  // The cone's side: radius from 0.5 to 0.25 along y from 0 to 2.
  for (const Mesh& m : s.meshes)
    for (const glm::vec3& p : m.positions)
      if (p.y > 1e-4f) {
        const float r = std::hypot(p.x, p.z);
        EXPECT_LE(r, 0.5f - 0.125f * p.y + 1e-5f);
      }
}

TEST_F(NffFile, ConcavePolygonTriangulatesInsideItself) {
  // An L shape (concave at (1, 1)), counter-clockwise from +z.
  const Scene s = loadNff(write("p 6\n0 0 0\n2 0 0\n2 1 0\n1 1 0\n1 2 0\n0 2 0\n"));
  ASSERT_EQ(s.triangleCount(), 4u);
  double area = 0.0;
  const Mesh& m = s.meshes[0];
  for (std::size_t i = 0; i < m.indices.size(); i += 3) {
    const glm::dvec3 a(m.positions[m.indices[i]]), b(m.positions[m.indices[i + 1]]),
        c(m.positions[m.indices[i + 2]]);
    const glm::dvec3 n = glm::cross(b - a, c - a);
    EXPECT_GT(n.y, 0.0) << "triangle " << i / 3 << " faces away from the polygon's front";
    area += 0.5 * glm::length(n);
    const glm::dvec3 centroid = (a + b + c) / 3.0;  // inside the L: not in the missing square
    EXPECT_FALSE(centroid.x > 1.0 && -centroid.z > 1.0);
  }
  EXPECT_NEAR(area, 3.0, 1e-9);
}

TEST_F(NffFile, CommentsAndViewAreRead) {
  const Scene s =
      loadNff(write("# a comment line\nv\nfrom 0 -5 0\nat 0 0 0\nup 0 0 1\nangle 30\n"
                    "hither 0.1\nresolution 640 480\n" +
                    std::string(kTriangle) + "# trailing\n"));
  ASSERT_EQ(s.cameras.size(), 1u);
  EXPECT_NEAR(s.cameras[0].aspectRatio, 4.0f / 3.0f, 1e-6f);
  EXPECT_NEAR(s.cameras[0].yfov, glm::radians(30.0f), 1e-6f);
  const glm::vec3 eye(s.cameras[0].worldFromView[3]);
  EXPECT_NEAR(eye.z, 5.0f, 1e-6f);  // NFF (0, -5, 0) is (0, 0, 5) with y up
}

TEST_F(NffFile, BrokenFilesNameTheFileAndLine) {
  expectError("", "empty");
  expectError("p 3\n0 0 0\n1 0 0\n", "unexpected end of file");
  expectError("p 3\n0 0 0\n1 0 0\n0 x 0\n", "line 4: expected a number");
  expectError("p 2\n0 0 0\n1 0 0\n", "line 1: vertex count must be an integer in [3");
  expectError("p 3.5\n0 0 0\n1 0 0\n0 1 0\n", "vertex count must be an integer");
  expectError("p 3\n0 0 0\n1 0 0\n2 0 0\n", "degenerate polygon");
  expectError("s 0 0 0 -1\n", "radius must be positive");
  expectError("s 0 0 nan 1\n", "not finite");
  expectError("s 0 0 inf 1\n", "not finite");
  expectError("q 1 2 3\n", "line 1: unknown entity 'q'");
  expectError(std::string(kTriangle) + "torus 1 2\n", "line 6: unknown entity 'torus'");
  expectError("f 1 1 1 -1 0 0 0 1\n" + std::string(kTriangle), "negative material value");
  expectError("v\nfrom 0 0 0\nat 0 0 0\nup 0 0 1\nangle 45\nhither 1\nresolution 1 1\n" +
                  std::string(kTriangle),
              "no direction");
  expectError("v\nfrom 0 0 0\nat 1 0 0\nup 0 0 1\nangle 45\nresolution 1 1\n", "expected 'hither'");
  expectError("c\n0 0 0 1\n0 0 0 1\n", "degenerate cone");
  expectError("l 0 0 1\n", "no objects");
  // Beyond kMaxCoordinate (scene.h), as far as the range of float, and beyond float.
  const std::string range = "is not finite or has a coordinate beyond 1e9 in magnitude";
  for (const char* x : {"2e9", "1e38", "1e39", "1e300"})
    expectError(std::string("p 3\n0 0 0\n") + x + " 0 0\n0 1 0\n", "line 1: vertex 1 " + range);
  expectError("s 9e8 0 0 2e8\n", "line 1: the sphere " + range);
  expectError("c\n0 0 9.9e8 0.5\n0 0 0 2e7\n", "line 1: the cone " + range);
  expectError("l 0 2e9 0\n" + std::string(kTriangle), "line 1: the light's position " + range);
  expectError("v\nfrom 0 0 -3e9\nat 0 0 0\nup 0 1 0\nangle 45\nhither 1\nresolution 1 1\n" +
                  std::string(kTriangle),
              "line 1: the view's 'from' or 'at' " + range);
  expectError("v\nfrom 0 0 -3\nat 0 0 0\nup 0 1 0\nangle 45\nhither 1e39\nresolution 1 1\n" +
                  std::string(kTriangle),
              "line 1: hither must be in [0, 1e9]");
  expectError("f 1e300 1 1 1e300 0 0 0 1\n" + std::string(kTriangle), "beyond single precision");
  expectError("s 0 0 0 1e-50\n", "line 1: sphere radius must be positive");  // 0 as a float
  expectError("c\n0 0 0 1e-50\n0 0 1 1e-60\n", "line 1: degenerate cone");
  expectError("v\nfrom 0 0 -3\nat 0 0 0\nup 0 1 0\nangle 1e-50\nhither 1\nresolution 1 1\n" +
                  std::string(kTriangle),
              "angle must be in (0, 180)");
  expectError("l 0 0 1 1e300 1 1\n" + std::string(kTriangle),
              "line 1: the light's colour, scaled to the scene, is beyond single precision");
}

// Directions of any finite length: 'up' and a patch's vertex normals whose length overflows.
TEST_F(NffFile, HugeDirectionsAreDirections) {
  const Scene s =
      loadNff(write("v\nfrom 0 -5 0\nat 0 0 0\nup 0 0 1e300\nangle 30\nhither 0.1\n"
                    "resolution 4 3\npp 3\n0 0 0 0 0 1e300\n1 0 0 0 0 1e300\n"
                    "0 1 0 1e-300 0 1e-300\n"));
  ASSERT_EQ(s.cameras.size(), 1u);
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) EXPECT_TRUE(std::isfinite(s.cameras[0].worldFromView[c][r]));
  EXPECT_NEAR(s.cameras[0].worldFromView[1].y, 1.0f, 1e-6f);  // NFF's z up is linea's y
  ASSERT_EQ(s.meshes.size(), 1u);
  for (const glm::vec3& n : s.meshes[0].normals) EXPECT_NEAR(glm::length(n), 1.0f, 1e-6f);
  EXPECT_NEAR(s.meshes[0].normals[0].y, 1.0f, 1e-6f);
  EXPECT_NEAR(s.meshes[0].normals[2].x, std::sqrt(0.5f), 1e-6f);
}

TEST_F(NffFile, CoordinatesUpToTheRangeLoad) {
  const Scene s = loadNff(write("s 9e8 0 0 1e8\np 3\n-1e9 0 0\n1e9 0 0\n0 1e9 0\n"));
  EXPECT_EQ(s.spheres.size(), 1u);
  EXPECT_EQ(s.bounds().lo.x, -1e9f);
  EXPECT_EQ(s.bounds().hi.x, 1e9f);
}

TEST_F(NffFile, MissingFile) {
  const std::string path = (dir_ / "absent.nff").string();
  try {
    loadScene(path);
    ADD_FAILURE() << "loaded a missing file";
  } catch (const SceneError& e) {
    EXPECT_EQ(e.file(), path);
  }
}

}  // namespace
}  // namespace linea
