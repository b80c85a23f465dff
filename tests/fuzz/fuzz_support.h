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

// What the renderer relies on of a loaded scene, or "" when it holds: positions (vertices, lights,
// spheres, cameras) within the coordinate range, indices in range, every other number finite as
// the float it is, normals of unit length or none, sizes and lenses positive.
inline std::string sceneProblem(const Scene& s) {
  auto finite = [](const glm::vec3& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
  };
  auto inRange = [](const glm::vec3& v) { return withinCoordinateRange(glm::dvec3(v)); };
  for (const Mesh& m : s.meshes) {
    for (const glm::vec3& p : m.positions)
      if (!inRange(p)) return "mesh '" + m.name + "': a vertex outside the coordinate range";
    for (const glm::vec3& n : m.normals)
      if (!finite(n) || !(std::abs(glm::length(n) - 1.0f) < 1e-3f))
        return "mesh '" + m.name + "': a normal not of unit length";
    for (const glm::vec2& uv : m.uvs)
      if (!std::isfinite(uv.x) || !std::isfinite(uv.y)) return "mesh '" + m.name + "': a uv";
    for (std::uint32_t i : m.indices)
      if (i >= m.positions.size()) return "mesh '" + m.name + "': an index out of range";
    if (m.material < 0 || std::size_t(m.material) >= s.materials.size())
      return "mesh '" + m.name + "': no such material";
  }
  for (const Material& m : s.materials)
    if (!finite(m.kd) || !finite(m.ks) || !finite(m.emission) || !std::isfinite(m.shininess))
      return "material '" + m.name + "': a number beyond float";
  for (const LinearLight& l : s.linearLights)
    if (!inRange(l.a) || !inRange(l.b) || !finite(l.intensity) || !std::isfinite(l.radius) ||
        l.radius < 0.0f)
      return "linear light '" + l.name + "'";
  for (const PointLight& l : s.pointLights)
    if (!inRange(l.position) || !finite(l.intensity)) return "point light '" + l.name + "'";
  for (const SphereOccluder& o : s.spheres)
    if (!inRange(o.center) || !(o.radius > 0.0f) || !std::isfinite(o.radius))
      return "a sphere occluder";
  for (const Camera& c : s.cameras) {
    for (int i = 0; i < 4; ++i)
      if (!finite(glm::vec3(c.worldFromView[i])) || !std::isfinite(c.worldFromView[i].w))
        return "camera '" + c.name + "': its transform";
    if (!inRange(glm::vec3(c.worldFromView[3])) || !(c.yfov > 0.0f) || !(c.yfov < 3.1416f) ||
        !(c.znear > 0.0f) || !std::isfinite(c.znear) || !(c.zfar >= 0.0f) ||
        !std::isfinite(c.zfar) || !(c.aspectRatio >= 0.0f) || !std::isfinite(c.aspectRatio))
      return "camera '" + c.name + "': its position or lens";
  }
  return "";
}

// Aborts (which libFuzzer reports with the input) where sceneProblem finds one.
inline void checkScene(const Scene& s) {
  if (!sceneProblem(s).empty()) std::abort();
}

}  // namespace linea::fuzz
