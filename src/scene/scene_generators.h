// The scenes linea ships (`linea scene NAME`), made deterministically as glTF with the LINEA
// extensions: the paper's plates and Table I scenes, the cafeteria and the desk of its plates 3
// and 4, and the sphereflake and tetrahedron of its Tables II and III (Haines' SPD). CPU only.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "scene/gltf_writer.h"

namespace linea {

struct SceneGenerator {
  std::string name;
  std::string description;
  bool hasLevel = false;  // takes --level (recursion depth)
  int defaultLevel = 0;
  int maxLevel = 0;
};

const std::vector<SceneGenerator>& sceneGenerators();

// The named scene; std::nullopt for an unknown name. `level` (sphereflake, tetrahedron) must be
// in [1, maxLevel]; 0 takes the default.
std::optional<GltfWriter> generateScene(const std::string& name, int level = 0);

}  // namespace linea
