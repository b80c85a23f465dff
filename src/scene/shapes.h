// Triangle meshes of simple shapes, in their own frame (CPU only): what the scene generators
// and the NFF loader tessellate. Every shape has unit normals and counter-clockwise front faces.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

namespace linea::shapes {

struct MeshData {
  std::vector<glm::vec3> positions;
  std::vector<glm::vec3> normals;
  std::vector<std::uint32_t> indices;

  std::size_t triangleCount() const { return indices.size() / 3; }
  // Appends `other` moved by `offset` and scaled by `scale`.
  void append(const MeshData& other, const glm::vec3& offset = glm::vec3(0.0f), float scale = 1.0f);
  // A flat polygon (convex, counter-clockwise seen from the front), fanned.
  void addConvexPolygon(const std::vector<glm::vec3>& corners);
};

// An axis-aligned box centred on the origin with flat faces.
MeshData box(const glm::vec3& halfExtents);
// A UV sphere of radius 1 (segments around +Y, rings from pole to pole), smooth normals.
MeshData uvSphere(int segments, int rings);
// A disk of radius 1 in the XZ plane facing +Y.
MeshData disk(int segments);
// A square [-1, 1]^2 in the XZ plane facing +Y.
MeshData square();
// An open cylinder or cone along +Y from (0, 0, 0) radius r0 to (0, h, 0) radius r1, smooth
// normals, no caps.
MeshData cone(float r0, float r1, float h, int segments);
// A bicubic Bezier patch (control points row-major, 4x4) tessellated n x n with the analytic
// normals of the surface (cross product of its partial derivatives).
MeshData bezierPatch(const std::array<glm::vec3, 16>& control, int n);
// Haines' tetrahedral pyramid: `level` subdivisions of a regular tetrahedron of circumradius 1
// centred on the origin, 4^level outward-facing flat triangles (the SPD "tetra" at level 6 has
// 4096).
MeshData sierpinskiTetrahedron(int level);

// Triangulates a simple planar polygon (concave allowed) by ear clipping; `normal` gives the
// front side (counter-clockwise). Returns indices into `corners`; empty when it is degenerate.
std::vector<std::uint32_t> triangulatePolygon(const std::vector<glm::dvec3>& corners,
                                              const glm::dvec3& normal);

}  // namespace linea::shapes
