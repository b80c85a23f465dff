// The CPU reference shading of a G-buffer (`linea render --reference`): every pixel's diffuse
// and specular from src/core/reference (double precision, adaptive quadrature).
#pragma once

#include <vector>

#include <glm/glm.hpp>

#include "core/emission.h"
#include "core/reference_visibility.h"

namespace linea::reference {

struct ShadingLights {
  struct Linear {
    glm::dvec3 a, b, intensity;
    Emission emission = Emission::isotropic;
  };
  struct Point {
    glm::dvec3 position, intensity;
    // A points:N stand-in of a cylinder light: the tube's unit axis, the emission weighted by
    // sin(phi) about it. Zero: isotropic.
    glm::dvec3 cylinderAxis{0.0};
  };
  std::vector<Linear> linear;
  std::vector<Point> points;
  Occluders occluders;  // empty: no shadows
};

// A G-buffer as the renderer reads it back: position.w = 0 where nothing was drawn;
// normal.w is the index of the pixel's shininess in `shininess`.
struct GBufferView {
  int width = 0, height = 0;
  const glm::vec4* position = nullptr;
  const glm::vec4* normal = nullptr;
  const glm::vec4* kd = nullptr;
  const glm::vec4* ks = nullptr;
  const std::vector<float>* shininess = nullptr;
};

// Fills diffuse and specular (kd, ks and intensities applied, summed over lights), in parallel
// over rows. relTol is the quadrature's relative accuracy. Visibility is ray-sampled
// (sampledVisibleIntervals) from the shadow origin of each pixel.
void shadeGBuffer(const GBufferView& g, const glm::dvec3& eye, const ShadingLights& lights,
                  std::vector<glm::vec4>& diffuse, std::vector<glm::vec4>& specular,
                  double relTol = 1e-7);

}  // namespace linea::reference
