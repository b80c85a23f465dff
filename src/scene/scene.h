// The scene model: what every loader produces and every renderer consumes. CPU only, no GL.
// Geometry is baked to world space at load time (scenes are static; lights may move).
#pragma once

#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "core/emission.h"

namespace linea {

// A load or validation failure of an input file: the CLI prints
// "linea: error: <file>: <message>" and exits with status 2.
class SceneError : public std::runtime_error {
 public:
  SceneError(std::string file, const std::string& message)
      : std::runtime_error(file + ": " + message), file_(std::move(file)), message_(message) {}
  const std::string& file() const { return file_; }
  const std::string& message() const { return message_; }

 private:
  std::string file_;
  std::string message_;
};

// The largest |coordinate| (scene units, world space) the loaders accept. linea shades in single
// precision, where products of up to four distances occur: a scene scaled until its coordinates
// reach 5e9 shades as at scale 1, at 1e10 it does not (Renderer.ShadesAlikeUpToTheCoordinateRange).
inline constexpr double kMaxCoordinate = 1e9;
// Whether p is finite and within kMaxCoordinate of the origin on every axis (a cube, not a ball).
inline bool withinCoordinateRange(const glm::dvec3& p) {
  return std::abs(p.x) <= kMaxCoordinate && std::abs(p.y) <= kMaxCoordinate &&
         std::abs(p.z) <= kMaxCoordinate;
}
// What the loaders say of a point outside the range, after naming it.
inline constexpr const char* kOutsideCoordinateRange =
    "is not finite or has a coordinate beyond 1e9 in magnitude (linea's coordinate range)";

// An 8-bit RGBA texture, sRGB-encoded colour as stored in the file.
struct Texture {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgba;  // width * height * 4, first row = top of the image
  std::string name;
};

// Phong material of DESIGN.md section 2 (either given by LINEA_materials_phong or mapped from
// glTF metallic-roughness; see README "Materials").
struct Material {
  std::string name;
  glm::vec3 kd{0.8f};         // diffuse reflectance (linear)
  glm::vec3 ks{0.0f};         // specular reflectance (linear)
  float shininess = 1.0f;     // Phong exponent n, in [0, 1e4]
  glm::vec3 emission{0.0f};   // linear radiance added to beauty only
  int baseColorTexture = -1;  // index into Scene::textures; multiplies kd
  bool doubleSided = false;
};

// One triangle list in world space. indices.size() is a multiple of 3.
struct Mesh {
  std::string name;
  std::vector<glm::vec3> positions;  // world space
  std::vector<glm::vec3> normals;    // world space, unit length, same count as positions
  std::vector<glm::vec2> uvs;        // TEXCOORD_0, empty or same count as positions
  std::vector<std::uint32_t> indices;
  int material = 0;          // index into Scene::materials (always valid)
  int node = -1;             // glTF node it came from (-1: generated)
  bool castsShadows = true;  // its triangles are occluders (false: opted out, or
                             // replaced by an exact SphereOccluder)
};

// An exact analytic sphere occluder (LINEA_occluder "sphere" on a node, or a loader's sphere
// primitive): it shadows as one sphere while its tessellation, if any, is what gets drawn.
struct SphereOccluder {
  glm::vec3 center{0.0f};
  float radius = 1.0f;
  int node = -1;  // glTF node it came from (-1: generated)
};

// A linear light: the segment a->b with intensity (RGB) per unit length.
struct LinearLight {
  std::string name;
  glm::vec3 a{0.0f};
  glm::vec3 b{1.0f, 0.0f, 0.0f};
  glm::vec3 intensity{1.0f};                // colour * intensity, per unit world length
  Emission emission = Emission::isotropic;  // glTF "emission"; I is the broadside intensity
  float radius = 0.0f;  // of the tube drawn around the segment (lamps.h); 0: the default
};

// An isotropic point light with I / r^2 falloff.
struct PointLight {
  std::string name;
  glm::vec3 position{0.0f};
  glm::vec3 intensity{1.0f};  // colour * intensity
};

// A perspective camera. viewFromWorld is a rigid transform (camera looks down -Z in view space).
struct Camera {
  std::string name;
  glm::mat4 worldFromView{1.0f};
  float yfov = 0.8f;         // radians
  float aspectRatio = 0.0f;  // 0: take the image's
  float znear = 0.01f;
  float zfar = 0.0f;  // 0: chosen from the scene bounds
};

struct Bounds {
  glm::vec3 lo{1e30f};
  glm::vec3 hi{-1e30f};
  bool empty() const { return lo.x > hi.x; }
  void extend(const glm::vec3& p) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  glm::vec3 center() const { return 0.5f * (lo + hi); }
  glm::vec3 extent() const { return hi - lo; }
};

struct Scene {
  std::string sourceFile;
  std::vector<Mesh> meshes;
  std::vector<Material> materials;  // at least one
  std::vector<Texture> textures;
  std::vector<LinearLight> linearLights;
  std::vector<PointLight> pointLights;
  std::vector<Camera> cameras;
  std::vector<SphereOccluder> spheres;
  std::vector<std::string> notes;  // things skipped or defaulted, printed once each on stderr

  std::size_t triangleCount() const {
    std::size_t n = 0;
    for (const Mesh& m : meshes) n += m.indices.size() / 3;
    return n;
  }
  Bounds bounds() const {
    Bounds b;
    for (const Mesh& m : meshes)
      for (const glm::vec3& p : m.positions) b.extend(p);
    for (const SphereOccluder& s : spheres) {
      b.extend(s.center - glm::vec3(s.radius));
      b.extend(s.center + glm::vec3(s.radius));
    }
    return b;
  }
};

}  // namespace linea
