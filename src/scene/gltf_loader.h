// glTF 2.0 loader (.gltf and .glb) producing a world-space linea::Scene (DESIGN.md section 4).
#pragma once

#include <string>

#include "scene/scene.h"

namespace linea {

// Loads the default scene of a glTF 2.0 file: the format is taken from the magic bytes ("glTF"
// means binary), else from the extension. Geometry is baked to world space as triangle lists;
// materials become Phong (LINEA_materials_phong, else mapped from metallic-roughness); linear
// lights come from LINEA_lights_linear, point lights from KHR_lights_punctual, cameras from
// perspective cameras. What linea does not use is skipped with one line in Scene::notes.
// Relative URIs are resolved against the file's folder only.
//
// Throws SceneError(path, one-line message) for any unreadable or invalid input; never returns
// a partial scene. Missing or undecodable images are not errors (a note; texture unused).
Scene loadGltf(const std::string& path);

}  // namespace linea
