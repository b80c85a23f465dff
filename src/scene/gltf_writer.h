// A glTF 2.0 writer for the scenes linea makes (`linea scene`): meshes with normals, Phong
// materials (LINEA_materials_phong, with a metallic-roughness fallback), linear lights
// (LINEA_lights_linear), point lights (KHR_lights_punctual), exact sphere occluders
// (LINEA_occluder) and perspective cameras, written as one .gltf with its buffer embedded.
// Output is deterministic: the same calls give the same bytes. CPU only.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include "core/emission.h"
#include "scene/shapes.h"

namespace linea {

struct PhongDef {
  std::string name;
  glm::vec3 kd{0.8f};
  glm::vec3 ks{0.0f};
  float shininess = 1.0f;
  glm::vec3 emission{0.0f};
  bool doubleSided = false;
};

struct NodeDef {
  std::string name;
  int mesh = -1;
  glm::vec3 translation{0.0f};
  glm::quat rotation{1.0f, 0.0f, 0.0f, 0.0f};
  glm::vec3 scale{1.0f};
  // LINEA_occluder: an exact sphere in the node's frame, and/or no shadows at all.
  std::optional<glm::vec4> sphere;  // xyz centre, w radius
  bool castsShadows = true;
};

class GltfWriter {
 public:
  GltfWriter(std::string generator, std::string copyright);

  int addMaterial(const PhongDef& m);
  int addMesh(const std::string& name, const shapes::MeshData& mesh, int material);
  int addNode(const NodeDef& n);
  // A linear light from a to b (a node on its local X axis), intensity per unit length
  // ("emission" written only when it is not the default).
  void addLinearLight(const std::string& name, const glm::vec3& a, const glm::vec3& b,
                      const glm::vec3& color, float intensity,
                      Emission emission = Emission::isotropic);
  void addPointLight(const std::string& name, const glm::vec3& position, const glm::vec3& color,
                     float intensity);
  // A camera at eye looking at target, with `up` as close to its up as possible.
  void addCamera(const std::string& name, const glm::vec3& eye, const glm::vec3& target,
                 const glm::vec3& up, float yfov, float aspect);

  std::string text() const;
  // Writes the file atomically (a temporary renamed onto `path`); throws std::runtime_error.
  void write(const std::string& path) const;

  ~GltfWriter();
  GltfWriter(GltfWriter&&) noexcept;
  GltfWriter& operator=(GltfWriter&&) noexcept;

 private:
  struct Doc;  // the JSON document and the binary buffer
  std::unique_ptr<Doc> doc_;
};

}  // namespace linea
