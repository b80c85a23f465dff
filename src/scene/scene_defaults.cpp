// Scene defaults: framing camera and default linear light (see scene_defaults.h).
#include "scene/scene_defaults.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>

namespace linea {
namespace {

constexpr double kYfov = 0.8;
constexpr double kDefaultAspect = 4.0 / 3.0;
constexpr int kIntegralSamples = 2048;

// Empty bounds (no geometry) stand for the unit cube centred on the origin.
Bounds usable(const Bounds& b) {
  if (!b.empty()) return b;
  Bounds u;
  u.extend(glm::vec3(-0.5f));
  u.extend(glm::vec3(0.5f));
  return u;
}

// ∫_AB max(0, n·ω) / r² dl by the midpoint rule: the light's definition must not depend on the
// closed form it is later compared with.
double diffuseIntegral(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& p,
                       const glm::dvec3& n, int samples) {
  const double dl = glm::length(b - a) / samples;
  double sum = 0.0;
  for (int i = 0; i < samples; ++i) {
    const glm::dvec3 x = glm::mix(a, b, (i + 0.5) / samples);
    const glm::dvec3 d = x - p;
    const double r2 = glm::dot(d, d);
    if (r2 > 0.0) sum += std::max(0.0, glm::dot(n, d)) / (r2 * std::sqrt(r2));
  }
  return sum * dl;
}

}  // namespace

Camera lookAtCamera(const glm::dvec3& eye, const glm::dvec3& target, const glm::dvec3& up,
                    float yfov) {
  const glm::dvec3 z = glm::normalize(eye - target);  // the camera looks down -Z
  const glm::dvec3 x = glm::normalize(glm::cross(up, z));
  const glm::dvec3 y = glm::cross(z, x);
  Camera cam;
  cam.name = "look-at";
  cam.worldFromView = glm::mat4(
      glm::dmat4(glm::dvec4(x, 0.0), glm::dvec4(y, 0.0), glm::dvec4(z, 0.0), glm::dvec4(eye, 1.0)));
  cam.yfov = yfov;
  cam.aspectRatio = 0.0f;
  return cam;
}

Camera framingCamera(const Bounds& bounds, float aspect) {
  const Bounds b = usable(bounds);
  const glm::dvec3 c(b.center());
  double radius = 0.5 * glm::length(glm::dvec3(b.extent()));
  if (!(radius > 0.0)) radius = 0.5;  // a single point: frame a unit-diameter sphere around it
  const double a = aspect > 0.0f && std::isfinite(aspect) ? double(aspect) : kDefaultAspect;

  // The sphere fits when it fits the narrower of the vertical and horizontal half-angles.
  const double halfV = 0.5 * kYfov;
  const double halfH = std::atan(a * std::tan(halfV));
  const double distance = radius / std::sin(std::min(halfV, halfH));

  const glm::dvec3 toEye = glm::normalize(glm::dvec3(1.0, 0.7, 1.4));
  Camera cam = lookAtCamera(c + distance * toEye, c, glm::dvec3(0.0, 1.0, 0.0), float(kYfov));
  cam.name = "framing";
  cam.aspectRatio = float(a);
  // The nearest geometry is at distance - radius (>= 1.5 radius); distance/1000 keeps depth
  // precision, and 0.1 radius caps it for very narrow aspects where the camera is far away.
  cam.znear = float(std::min(distance / 1000.0, 0.1 * radius));
  cam.zfar = float(2.0 * (distance + radius));
  return cam;
}

namespace {

// A horizontal light along the longer horizontal extent through the centre, at `height`,
// `lengthFraction` of that extent long, normalised as defaultLinearLight documents.
LinearLight horizontalLight(const Bounds& b, double height, double lengthFraction) {
  const glm::dvec3 lo(b.lo), c(b.center()), e(b.extent());
  const bool alongX = e.x >= e.z;
  double span = std::max(e.x, e.z);
  // A vertical line or a point has no horizontal extent: size the light from what there is.
  if (!(span > 0.0)) span = e.y > 0.0 ? e.y : 1.0;
  const glm::dvec3 axis = alongX ? glm::dvec3(1.0, 0.0, 0.0) : glm::dvec3(0.0, 0.0, 1.0);
  const glm::dvec3 mid(c.x, height, c.z);
  const glm::dvec3 a = mid - 0.5 * lengthFraction * span * axis;
  const glm::dvec3 bb = mid + 0.5 * lengthFraction * span * axis;

  const glm::dvec3 target(c.x, lo.y, c.z);
  const double integral =
      diffuseIntegral(a, bb, target, glm::dvec3(0.0, 1.0, 0.0), kIntegralSamples);

  LinearLight light;
  light.name = "default";
  light.a = glm::vec3(a);
  light.b = glm::vec3(bb);
  light.intensity = glm::vec3(float(1.0 / integral));
  return light;
}

struct DownHit {
  double y;
  bool facesDown;
};

// Every triangle a ray straight down through (x, z) meets, from the top, and which way their
// shading normals face.
std::vector<DownHit> hitsFromAbove(const Scene& s, double x, double z) {
  std::vector<DownHit> hits;
  for (const Mesh& m : s.meshes) {
    for (std::size_t i = 0; i + 2 < m.indices.size(); i += 3) {
      const std::uint32_t k[3] = {m.indices[i], m.indices[i + 1], m.indices[i + 2]};
      const glm::dvec3 p0(m.positions[k[0]]), p1(m.positions[k[1]]), p2(m.positions[k[2]]);
      // Barycentrics of (x, z) in the triangle's projection onto the XZ plane.
      const double det = (p1.x - p0.x) * (p2.z - p0.z) - (p2.x - p0.x) * (p1.z - p0.z);
      if (det == 0.0) continue;
      const double b1 = ((x - p0.x) * (p2.z - p0.z) - (p2.x - p0.x) * (z - p0.z)) / det;
      const double b2 = ((p1.x - p0.x) * (z - p0.z) - (x - p0.x) * (p1.z - p0.z)) / det;
      if (b1 < 0.0 || b2 < 0.0 || b1 + b2 > 1.0) continue;
      const glm::vec3 n = m.normals[k[0]] + m.normals[k[1]] + m.normals[k[2]];
      hits.push_back({p0.y + b1 * (p1.y - p0.y) + b2 * (p2.y - p0.y), n.y < 0.0f});
    }
  }
  std::sort(hits.begin(), hits.end(), [](const DownHit& p, const DownHit& q) { return p.y > q.y; });
  return hits;
}

// The underside of a ceiling over (x, z): the first down-facing surface within the top 15% of
// the bounds, below a first surface in the top 10%. Empty when the scene is open there.
std::optional<double> ceilingAt(const Scene& s, const Bounds& b, double x, double z) {
  const double top = double(b.hi.y), height = double(b.hi.y - b.lo.y);
  const auto hits = hitsFromAbove(s, x, z);
  if (hits.empty() || hits.front().y < top - 0.1 * height) return std::nullopt;
  for (const DownHit& h : hits) {
    if (h.y < top - 0.15 * height) break;
    if (h.facesDown) return h.y;
  }
  return std::nullopt;
}

}  // namespace

namespace {

// The bounds of the vertices inside the camera's frustum (no far plane), or nothing when none
// is: what the camera sees, as far as a default light must care.
std::optional<Bounds> visibleBounds(const Scene& s, const Camera& cam, double aspect) {
  const glm::dmat4 viewFromWorld = glm::inverse(glm::dmat4(cam.worldFromView));
  const double tanY = std::tan(0.5 * double(cam.yfov)), tanX = aspect * tanY;
  Bounds b;
  for (const Mesh& m : s.meshes)
    for (const glm::vec3& p : m.positions) {
      const glm::dvec3 v(viewFromWorld * glm::dvec4(glm::dvec3(p), 1.0));
      const double depth = -v.z;
      if (depth > 0.0 && std::abs(v.x) <= tanX * depth && std::abs(v.y) <= tanY * depth)
        b.extend(p);
    }
  for (const SphereOccluder& sp : s.spheres) {
    const glm::dvec3 v(viewFromWorld * glm::dvec4(glm::dvec3(sp.center), 1.0));
    if (-v.z > 0.0) {
      b.extend(sp.center - glm::vec3(sp.radius));
      b.extend(sp.center + glm::vec3(sp.radius));
    }
  }
  if (b.empty()) return std::nullopt;
  return b;
}

}  // namespace

LinearLight defaultLinearLight(const Scene& scene, const Camera& cam) {
  const Bounds all = usable(scene.bounds());
  const glm::dvec3 e(all.extent());
  // A closed room keeps its light under the ceiling: the camera is usually inside, and a light
  // behind it would be outside the walls. A ceiling spans the room: look for it at the centre
  // and at four points around it.
  if (e.y > 0.0) {
    const glm::dvec3 c(all.center());
    double ceiling = double(all.hi.y);
    bool closed = true;
    const double offsets[5][2] = {{0, 0}, {-0.3, -0.3}, {0.3, -0.3}, {-0.3, 0.3}, {0.3, 0.3}};
    for (const auto& o : offsets) {
      const auto y = ceilingAt(scene, all, c.x + o[0] * e.x, c.z + o[1] * e.z);
      if (!y) {
        closed = false;
        break;
      }
      ceiling = std::min(ceiling, *y);
    }
    if (closed) return horizontalLight(all, ceiling - 0.08 * (ceiling - double(all.lo.y)), 0.5);
  }

  // Open scene: above and behind the camera (its own up and back), across its view, so that
  // every surface facing the camera faces the light too, whichever axis the model faces.
  const double aspect =
      cam.aspectRatio > 0.0f && std::isfinite(cam.aspectRatio) ? cam.aspectRatio : kDefaultAspect;
  const Bounds seen = visibleBounds(scene, cam, aspect).value_or(all);
  const glm::dvec3 eye(cam.worldFromView[3]);
  const glm::dvec3 right = glm::normalize(glm::dvec3(cam.worldFromView[0]));
  const glm::dvec3 up = glm::normalize(glm::dvec3(cam.worldFromView[1]));
  const glm::dvec3 forward = -glm::normalize(glm::dvec3(cam.worldFromView[2]));
  const glm::dvec3 target(seen.center());
  double radius = 0.5 * glm::length(glm::dvec3(seen.extent()));
  if (!(radius > 0.0)) radius = 0.5 * std::max(glm::length(e), 1.0);
  // The distance to what is seen, at least a fraction of its size (a camera inside it).
  const double distance = std::max(glm::dot(target - eye, forward), 0.25 * radius);
  const double viewWidth = 2.0 * distance * aspect * std::tan(0.5 * double(cam.yfov));
  const double length = 0.8 * std::min(viewWidth, 2.0 * radius);
  const glm::dvec3 mid = eye + 0.3 * distance * (up - forward);
  const glm::dvec3 a = mid - 0.5 * length * right, b = mid + 0.5 * length * right;

  // Normalised at what is seen, for a surface facing the camera.
  const glm::dvec3 towardsEye = eye - target;
  const glm::dvec3 n = glm::length(towardsEye) > 0.0 ? glm::normalize(towardsEye) : -forward;
  const double integral = diffuseIntegral(a, b, target, n, kIntegralSamples);
  LinearLight light;
  light.name = "default";
  light.a = glm::vec3(a);
  light.b = glm::vec3(b);
  light.intensity =
      glm::vec3(integral > 0.0 && std::isfinite(integral) ? float(1.0 / integral) : 1.0f);
  return light;
}

void completeScene(Scene& s, int camera) {
  if (s.cameras.empty()) {
    Camera cam = framingCamera(s.bounds(), float(kDefaultAspect));
    // The fit is limited by the vertical field of view for any aspect >= 1, so the image's own
    // aspect can be used.
    cam.aspectRatio = 0.0f;
    s.cameras.push_back(cam);
    s.notes.push_back("no camera: added a framing camera");
  }
  if (s.linearLights.empty() && s.pointLights.empty()) {
    const std::size_t c =
        camera >= 0 && std::size_t(camera) < s.cameras.size() ? std::size_t(camera) : 0;
    const Camera& cam = s.cameras[c];
    const LinearLight light = defaultLinearLight(s, cam);
    const glm::vec3 mid = 0.5f * (light.a + light.b);
    const bool behind =
        glm::dot(mid - glm::vec3(cam.worldFromView[3]), glm::vec3(cam.worldFromView[2])) > 0.0f;
    std::ostringstream note;
    note << "no light: added a default linear light of length " << glm::length(light.b - light.a)
         << " and intensity " << light.intensity.x;
    if (behind)
      note << " above and behind camera " << c << (cam.name.empty() ? "" : " '" + cam.name + "'")
           << ", across its view";
    else
      note << " under the ceiling";
    note << ", from (" << light.a.x << ", " << light.a.y << ", " << light.a.z << ") to ("
         << light.b.x << ", " << light.b.y << ", " << light.b.z << ")";
    s.linearLights.push_back(light);
    s.notes.push_back(note.str());
  }
}

}  // namespace linea
