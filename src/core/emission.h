// The emission model of a linear light (DESIGN.md section 2).
#pragma once

#include <optional>
#include <string_view>

namespace linea {

// isotropic: every element of the segment an isotropic emitter (the paper's model, the default);
// cylinder: a Lambertian tube, each element emitting I sin(phi), phi the angle from its axis.
// The values are the shaders' LINEA_EMISSION_* (types.glsl).
enum class Emission { isotropic = 0, cylinder = 1 };

inline const char* emissionName(Emission e) {
  return e == Emission::cylinder ? "cylinder" : "isotropic";
}

// "isotropic" or "cylinder"; anything else is empty.
inline std::optional<Emission> parseEmission(std::string_view s) {
  if (s == "isotropic") return Emission::isotropic;
  if (s == "cylinder") return Emission::cylinder;
  return std::nullopt;
}

}  // namespace linea
