// What both loader fuzzers share: the input written to a scratch file of this process, and the
// checks a loaded scene must pass (a failure aborts, which libFuzzer reports with the input).
#pragma once

#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <string>

#include "scene/scene.h"

namespace linea::fuzz {

inline std::string scratchPath(const char* ext) {
  const char* tmp = std::getenv("TMPDIR");
  return std::string(tmp ? tmp : "/tmp") + "/linea_fuzz_" + std::to_string(::getpid()) + ext;
}

inline void writeScratch(const std::string& path, const std::uint8_t* data, std::size_t size) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), std::streamsize(size));
}

// Finite positions and indices in range: what the renderer relies on.
inline void checkScene(const Scene& s) {
  for (const Mesh& m : s.meshes) {
    for (const glm::vec3& p : m.positions)
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) std::abort();
    for (std::uint32_t i : m.indices)
      if (i >= m.positions.size()) std::abort();
  }
}

}  // namespace linea::fuzz
