// The visible tube of a linear light (DESIGN.md section 4): a closed cylinder of the light's
// radius around its segment, drawn as emission only. It is geometry for the eye alone: it
// lights nothing and occludes nothing (the light's model stays a line). CPU only.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "scene/scene.h"

namespace linea {

// Without a radius a light is drawn with a real T8 fluorescent tube's proportions: 13 mm of
// radius for 1.5 m of length, whatever the scene's unit.
constexpr float kDefaultLampRadiusPerLength = 0.013f / 1.5f;

// The radius the light is drawn with: its own, or kDefaultLampRadiusPerLength * length.
float lampRadius(const LinearLight& light);

// Radiance of the tube's surface: I / (2 radius), so that a tube seen broadside (its projected
// width 2 radius) sends the eye what its line of intensity I per unit length would.
glm::vec3 lampRadiance(const LinearLight& light);

struct LampMesh {
  std::vector<glm::vec3> positions;    // world space
  std::vector<glm::vec3> normals;      // unit, outward
  std::vector<std::uint32_t> indices;  // counter-clockwise seen from outside
};

// The closed cylinder around the light's segment A-B: `segments` quads around, and a flat cap
// at each end.
LampMesh lampMesh(const LinearLight& light, int segments = 24);

}  // namespace linea
