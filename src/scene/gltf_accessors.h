// Accessor decoding and validation (glTF 2.0 spec section 3.6): every element read is checked
// to lie inside its buffer view and buffer, component types against what the attribute allows,
// sparse substitutions against the accessor's count; values come out as doubles or the
// attribute's type. Internal to src/scene/gltf_*.cpp; no scene assembly here.
#pragma once

#include <tiny_gltf.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "scene/gltf_json.h"

namespace linea::gltf {

// Accessor values decoded over one load, all accessors and all the nodes that instance them
// together: a file's cost must stay bounded by what it holds, but an accessor with no
// bufferView is free in the file and a mesh instanced by many nodes is decoded per node.
// 2^27 values is about 44 million triangles' indices, or 1 GiB of doubles at the peak.
constexpr std::size_t kMaxDecodedValues = std::size_t(1) << 27;

class DecodeBudget {
 public:
  explicit DecodeBudget(std::size_t values = kMaxDecodedValues) : left_(values) {}
  // Takes count * components values from the budget, or fails naming `where`.
  void spend(std::size_t count, std::size_t components, const std::string& where);

 private:
  std::size_t left_;
};

std::vector<glm::dvec3> readPositions(const tinygltf::Model& m, int index, DecodeBudget& budget,
                                      const std::string& where);
// As stored: invalid normals are repaired by the caller, which knows the faces.
std::vector<glm::dvec3> readNormals(const tinygltf::Model& m, int index, DecodeBudget& budget,
                                    const std::string& where);
std::vector<glm::vec2> readTexcoords(const tinygltf::Model& m, int index, DecodeBudget& budget,
                                     const std::string& where);
std::vector<std::uint32_t> readIndices(const tinygltf::Model& m, int index, DecodeBudget& budget,
                                       const std::string& where);

}  // namespace linea::gltf
