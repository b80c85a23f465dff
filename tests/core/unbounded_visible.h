// The visible pieces of a light's window with no bound on their number: an independent
// reference for the visible set (shaders/lib/visibility.glsl) and the walks that take a light
// in windows when the set fills (linearLightShadowedIn, shaders/lib/light_buffer.glsl).
#pragma once

#include <vector>

#include <glm/glm.hpp>

#include "core/shared_math.h"

namespace linea::test {

// [t0, t1] less each hidden interval (x, y) in turn, by subtractHidden's rule for what is kept:
// of an interval a cut overlaps, the parts left and right of it that are at least
// LINEA_MIN_VISIBLE_PIECE long. Sorted, disjoint.
inline std::vector<glm::vec2> subtractUnbounded(float t0, float t1,
                                                const std::vector<glm::vec2>& hidden) {
  std::vector<glm::vec2> pieces;
  if (t1 > t0) pieces.emplace_back(t0, t1);
  for (const glm::vec2& h : hidden) {
    if (!(h.y > h.x)) continue;
    std::vector<glm::vec2> next;
    for (const glm::vec2& p : pieces) {
      if (p.y <= h.x || p.x >= h.y) {
        next.push_back(p);
        continue;
      }
      if (h.x - p.x >= shared::LINEA_MIN_VISIBLE_PIECE) next.emplace_back(p.x, h.x);
      if (p.y - h.y >= shared::LINEA_MIN_VISIBLE_PIECE) next.emplace_back(h.y, p.y);
    }
    pieces.swap(next);
  }
  return pieces;
}

// The pieces of a VisibleSet, up to where it ends.
inline std::vector<glm::vec2> piecesOf(const shared::VisibleSet& vs) {
  std::vector<glm::vec2> out;
  for (int i = 0; i < vs.count; ++i) out.emplace_back(vs.lo[i], vs.hi[i]);
  return out;
}

// A fragment shaded by brute force: every occluder's hidden interval from its light plane lp
// subtracted in turn from its window [t0, t1] (subtractUnbounded), the pieces integrated
// (linearLightSegment). `hides` gets the occluders that hide anything, `pieces` the count.
struct BruteForceShading {
  glm::vec2 terms{0.0f};
  std::vector<unsigned> hides;
  std::size_t pieces = 0;
};
inline BruteForceShading shadeByBruteForce(const glm::vec3& P, const glm::vec3& N,
                                           const glm::vec3& R, const glm::vec3& a,
                                           const glm::vec3& b,
                                           const std::vector<GpuOccluder>& occluders,
                                           const shared::ChebFit& fit, float t0, float t1,
                                           const shared::LightPlane& lp) {
  BruteForceShading out;
  std::vector<glm::vec2> hidden;
  for (std::size_t i = 0; i < occluders.size(); ++i) {
    const glm::vec2 h = shared::hiddenByOccluder(lp, occluders[i]);
    if (h.x < h.y) {
      out.hides.push_back(unsigned(i));
      hidden.push_back(h);
    }
  }
  const std::vector<glm::vec2> pieces = subtractUnbounded(t0, t1, hidden);
  out.pieces = pieces.size();
  for (const glm::vec2& p : pieces)
    out.terms += shared::linearLightSegment(P, N, R, a, b, p.x, p.y, p.x == t0 && t0 > 0.0f,
                                            p.y == t1 && t1 < 1.0f, fit);
  return out;
}

}  // namespace linea::test
