#include "core/reference_visibility.h"

#include <algorithm>
#include <cmath>

namespace linea::reference {

using glm::dvec3;

namespace {

// Moller-Trumbore in double; s is the hit's fraction of the way from O to X.
bool hitsTriangle(const dvec3& O, const dvec3& X, const Occluders::Triangle& t) {
  const dvec3 dir = X - O, e1 = t.v1 - t.v0, e2 = t.v2 - t.v0;
  const dvec3 pv = glm::cross(dir, e2);
  const double det = glm::dot(e1, pv);
  if (det == 0.0) return false;
  const dvec3 tv = O - t.v0;
  const double b1 = glm::dot(tv, pv) / det;
  if (b1 < 0.0 || b1 > 1.0) return false;
  const dvec3 qv = glm::cross(tv, e1);
  const double b2 = glm::dot(dir, qv) / det;
  if (b2 < 0.0 || b1 + b2 > 1.0) return false;
  const double s = glm::dot(e2, qv) / det;
  return s > 0.0 && s < 1.0;
}

bool hitsSphere(const dvec3& O, const dvec3& X, const Occluders::Sphere& sp) {
  const dvec3 rel = O - sp.center;
  const double r2 = sp.radius * sp.radius;
  const double c = glm::dot(rel, rel);
  if (c <= r2 * (1.0 + 2e-4)) return false;
  const dvec3 dir = X - O;
  const double a = glm::dot(dir, dir), b = glm::dot(rel, dir);
  const double disc = b * b - a * (c - r2);
  if (!(a > 0.0) || disc < 0.0) return false;
  const double s = (-b - std::sqrt(disc)) / a;
  return s > 0.0 && s < 1.0;
}

}  // namespace

dvec3 shadowOrigin(const dvec3& P, const dvec3& N, const dvec3& A, const dvec3& B) {
  const double scale =
      std::max({std::abs(P.x), std::abs(P.y), std::abs(P.z)}) + glm::length(0.5 * (A + B) - P);
  return P + N * (1e-5 * scale);
}

bool segmentBlocked(const dvec3& O, const dvec3& X, const Occluders& occluders) {
  for (const auto& t : occluders.triangles)
    if (hitsTriangle(O, X, t)) return true;
  for (const auto& s : occluders.spheres)
    if (hitsSphere(O, X, s)) return true;
  return false;
}

Occluders occludersNear(const dvec3& O, const dvec3& X0, const dvec3& X1, const Occluders& all) {
  const dvec3 lo = glm::min(O, glm::min(X0, X1)), hi = glm::max(O, glm::max(X0, X1));
  auto overlaps = [&](const dvec3& a, const dvec3& b) {
    return a.x <= hi.x && a.y <= hi.y && a.z <= hi.z && b.x >= lo.x && b.y >= lo.y && b.z >= lo.z;
  };
  Occluders near;
  for (const auto& t : all.triangles)
    if (overlaps(glm::min(t.v0, glm::min(t.v1, t.v2)), glm::max(t.v0, glm::max(t.v1, t.v2))))
      near.triangles.push_back(t);
  for (const auto& s : all.spheres)
    if (overlaps(s.center - dvec3(s.radius), s.center + dvec3(s.radius))) near.spheres.push_back(s);
  return near;
}

std::vector<Interval> sampledVisibleIntervals(const dvec3& O, const dvec3& A, const dvec3& B,
                                              double t0, double t1, const Occluders& occluders,
                                              int samples, int bisections) {
  std::vector<Interval> out;
  if (!(t1 > t0)) return out;
  const dvec3 ab = B - A;
  Occluders near = occludersNear(O, A + t0 * ab, A + t1 * ab, occluders);
  // Only what reaches the plane through O and the light can block a ray to the light.
  const dvec3 m = glm::cross(A - O, ab);
  const double mlen = glm::length(m);
  if (mlen > 0.0) {
    const dvec3 mu = m / mlen;
    auto side = [&](const dvec3& p) { return glm::dot(mu, p - O); };
    std::erase_if(near.triangles, [&](const Occluders::Triangle& t) {
      const double a = side(t.v0), b = side(t.v1), c = side(t.v2);
      return std::min({a, b, c}) > 0.0 || std::max({a, b, c}) < 0.0;
    });
    std::erase_if(near.spheres,
                  [&](const Occluders::Sphere& s) { return std::abs(side(s.center)) > s.radius; });
  }
  if (near.empty()) return {{t0, t1}};
  auto visible = [&](double t) { return !segmentBlocked(O, A + t * ab, near); };
  samples = std::max(1, samples);
  double start = t0;
  bool inside = visible(t0);
  double prevT = t0;
  for (int k = 1; k <= samples; ++k) {
    const double t = k == samples ? t1 : t0 + (t1 - t0) * k / samples;
    const bool v = visible(t);
    if (v != inside) {
      double lo = prevT, hi = t;  // visible(lo) == inside, visible(hi) == v
      for (int i = 0; i < bisections; ++i) {
        const double mid = 0.5 * (lo + hi);
        (visible(mid) == inside ? lo : hi) = mid;
      }
      const double edge = 0.5 * (lo + hi);
      if (inside) out.emplace_back(start, edge);
      start = edge;
      inside = v;
    }
    prevT = t;
  }
  if (inside) out.emplace_back(start, t1);
  return out;
}

}  // namespace linea::reference
