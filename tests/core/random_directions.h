// Random unit vectors for the randomized tests (fixed seeds chosen by each test).
#pragma once

#include <random>

#include <glm/glm.hpp>

namespace linea::test {

// Uniform on the sphere: a normalised Gaussian vector (redrawn in the rare case of a tiny one).
inline glm::dvec3 randomUnit(std::mt19937& rng) {
  std::normal_distribution<double> g;
  glm::dvec3 v;
  do v = glm::dvec3(g(rng), g(rng), g(rng));
  while (glm::length(v) < 1e-6);
  return glm::normalize(v);
}

}  // namespace linea::test
