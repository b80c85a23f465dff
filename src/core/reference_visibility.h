// Ray-sampled visibility for the reference shading: an independent method for the analytic
// intervals of shaders/lib/visibility.glsl. The light's parameter range is sampled by shadow
// rays (double precision, brute force over the occluders near the light triangle), and every
// change of visibility between neighbouring samples is located by bisection with more rays.
#pragma once

#include <vector>

#include <glm/glm.hpp>

#include "core/reference.h"

namespace linea::reference {

struct Occluders {
  struct Triangle {
    glm::dvec3 v0, v1, v2;
  };
  struct Sphere {
    glm::dvec3 center;
    double radius;
  };
  std::vector<Triangle> triangles;
  std::vector<Sphere> spheres;
  bool empty() const { return triangles.empty() && spheres.empty(); }
};

// The origin of shadow rays from a surface point, by the convention the renderer documents
// (shaders/lib/visibility.glsl, shadowOrigin): P moved along N by 1e-5 of its scale.
glm::dvec3 shadowOrigin(const glm::dvec3& P, const glm::dvec3& N, const glm::dvec3& A,
                        const glm::dvec3& B);

// True when the segment from O to X crosses an occluder strictly between them. Spheres never
// block rays from inside (or within 2e-4 relative of) themselves, as in the renderer.
bool segmentBlocked(const glm::dvec3& O, const glm::dvec3& X, const Occluders& occluders);

// The occluders whose bounding boxes meet the bounding box of the triangle (O, X0, X1): the
// only ones any ray from O to the segment X0-X1 can meet.
Occluders occludersNear(const glm::dvec3& O, const glm::dvec3& X0, const glm::dvec3& X1,
                        const Occluders& all);

// The visible parts of [t0, t1] of the segment A->B from O: `samples` + 1 evenly spaced rays,
// each visibility change between neighbours bisected to `bisections` steps. Features thinner
// than the sample spacing can be missed.
std::vector<Interval> sampledVisibleIntervals(const glm::dvec3& O, const glm::dvec3& A,
                                              const glm::dvec3& B, double t0, double t1,
                                              const Occluders& occluders, int samples = 1024,
                                              int bisections = 40);

}  // namespace linea::reference
