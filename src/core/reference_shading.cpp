#include "core/reference_shading.h"

#include <algorithm>
#include <atomic>
#include <thread>

#include "core/reference.h"

namespace linea::reference {

using glm::dvec3;

namespace {

// The parts of the segment above P's tangent plane that shadow rays reach.
std::vector<Interval> visibleParts(const dvec3& P, const dvec3& N, const dvec3& A, const dvec3& B,
                                   const Occluders& occluders) {
  if (occluders.empty()) return {{0.0, 1.0}};
  const double h0 = glm::dot(N, A - P), h1 = glm::dot(N, B - P);
  if (h0 <= 0.0 && h1 <= 0.0) return {};
  double t0 = 0.0, t1 = 1.0;
  if (h0 < 0.0) t0 = h0 / (h0 - h1);
  if (h1 < 0.0) t1 = h0 / (h0 - h1);
  return sampledVisibleIntervals(shadowOrigin(P, N, A, B), A, B, t0, t1, occluders);
}

}  // namespace

void shadeGBuffer(const GBufferView& g, const dvec3& eye, const ShadingLights& lights,
                  std::vector<glm::vec4>& diffuse, std::vector<glm::vec4>& specular,
                  double relTol) {
  const std::size_t count = static_cast<std::size_t>(g.width) * g.height;
  diffuse.assign(count, glm::vec4(0.0f));
  specular.assign(count, glm::vec4(0.0f));
  std::atomic<int> nextRow{0};
  auto worker = [&]() {
    for (int y = nextRow++; y < g.height; y = nextRow++) {
      for (int x = 0; x < g.width; ++x) {
        const std::size_t i = static_cast<std::size_t>(y) * g.width + x;
        // Background, and surfaces that only emit (a light's tube, slot -1): nothing to shade.
        if (g.position[i].w == 0.0f || g.normal[i].w < 0.0f) continue;
        const dvec3 P(g.position[i]);
        const dvec3 N = glm::normalize(dvec3(g.normal[i]));
        const int slot = static_cast<int>(g.normal[i].w + 0.5f);
        const double n = (*g.shininess)[static_cast<std::size_t>(slot)];
        const dvec3 V = glm::normalize(eye - P);
        const dvec3 R = glm::normalize(2.0 * glm::dot(N, V) * N - V);
        dvec3 d(0.0), s(0.0);
        for (const auto& l : lights.linear) {
          const Integrals t =
              linearLight(P, N, R, n, l.a, l.b, visibleParts(P, N, l.a, l.b, lights.occluders),
                          relTol, l.emission);
          d += t.diffuse * l.intensity;
          s += t.specular * l.intensity;
        }
        for (const auto& l : lights.points) {
          Integrals t = pointLight(P, N, R, n, l.position);
          if (l.cylinderAxis != dvec3(0.0)) {
            const dvec3 omega = glm::normalize(l.position - P);
            const double sinPhi = glm::length(glm::cross(omega, l.cylinderAxis));
            t.diffuse *= sinPhi;
            t.specular *= sinPhi;
          }
          if (t.diffuse > 0.0 && !lights.occluders.empty()) {
            const dvec3 O = shadowOrigin(P, N, l.position, l.position);
            if (segmentBlocked(O, l.position,
                               occludersNear(O, l.position, l.position, lights.occluders)))
              t = Integrals{};
          }
          d += t.diffuse * l.intensity;
          s += t.specular * l.intensity;
        }
        diffuse[i] = glm::vec4(glm::vec3(d * dvec3(g.kd[i])), 1.0f);
        specular[i] = glm::vec4(glm::vec3(s * dvec3(g.ks[i])), 1.0f);
      }
    }
  };
  const unsigned threads = std::max(1u, std::thread::hardware_concurrency());
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
}

}  // namespace linea::reference
