#include "scene/walkthrough.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include <glm/gtc/matrix_transform.hpp>

#include "scene/scene_defaults.h"

namespace linea {

namespace {
constexpr float kMaxPitch = glm::radians(89.0f);
constexpr double kTwoPi = 6.283185307179586;
}  // namespace

// ---- FlyCamera ----

FlyCamera FlyCamera::from(const Camera& c) {
  FlyCamera f;
  f.position = glm::vec3(c.worldFromView[3]);
  f.yfov = c.yfov;
  f.znear = c.znear;
  f.zfar = c.zfar;
  const glm::vec3 forward = glm::normalize(-glm::vec3(c.worldFromView[2]));
  const glm::vec3 up = glm::normalize(glm::vec3(c.worldFromView[1]));
  f.pitch = std::clamp(std::asin(std::clamp(forward.y, -1.0f, 1.0f)), -kMaxPitch, kMaxPitch);
  // Looking straight down (up), the heading is where the image's top (bottom) points.
  const glm::vec3 heading = std::abs(forward.y) > 0.9999f ? (forward.y < 0.0f ? up : -up) : forward;
  f.yaw = std::atan2(heading.x, -heading.z);
  return f;
}

glm::vec3 FlyCamera::forward() const {
  return {std::cos(pitch) * std::sin(yaw), std::sin(pitch), -std::cos(pitch) * std::cos(yaw)};
}

glm::vec3 FlyCamera::right() const {
  return {std::cos(yaw), 0.0f, std::sin(yaw)};
}

Camera FlyCamera::camera() const {
  Camera c;
  c.name = "fly";
  const glm::vec3 f = forward(), r = right();
  const glm::vec3 u = glm::cross(r, f);
  c.worldFromView = glm::mat4(glm::vec4(r, 0.0f), glm::vec4(u, 0.0f), glm::vec4(-f, 0.0f),
                              glm::vec4(position, 1.0f));
  c.yfov = yfov;
  c.znear = znear;
  c.zfar = zfar;
  return c;
}

void FlyCamera::move(const glm::vec3& d, float distance) {
  if (!(std::isfinite(distance)) || d == glm::vec3(0.0f)) return;
  const glm::vec3 step = d.x * right() + d.y * glm::vec3(0.0f, 1.0f, 0.0f) + d.z * forward();
  const float len = glm::length(step);
  if (len > 0.0f) position += step * (distance / len);
}

void FlyCamera::turn(float deltaYaw, float deltaPitch) {
  if (!std::isfinite(deltaYaw) || !std::isfinite(deltaPitch)) return;
  yaw = std::remainder(yaw + deltaYaw, float(kTwoPi));
  pitch = std::clamp(pitch + deltaPitch, -kMaxPitch, kMaxPitch);
}

// ---- CameraPath ----

CameraPath CameraPath::load(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw SceneError(file, "cannot read the camera path");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse(ss.str(), file);
}

CameraPath CameraPath::parse(const std::string& text, const std::string& file) {
  CameraPath path;
  std::istringstream lines(text);
  std::string line;
  int number = 0;
  while (std::getline(lines, line)) {
    ++number;
    const std::string where = "line " + std::to_string(number) + ": ";
    if (const auto hash = line.find('#'); hash != std::string::npos) line.resize(hash);
    std::istringstream words(line);
    std::vector<double> v;
    std::string w;
    while (words >> w) {
      char* end = nullptr;
      const double x = std::strtod(w.c_str(), &end);
      if (end != w.c_str() + w.size() || !std::isfinite(x))
        throw SceneError(file, where + "'" + w + "' is not a finite number");
      v.push_back(x);
    }
    if (v.empty()) continue;
    if (v.size() != 7 && v.size() != 8)
      throw SceneError(file, where +
                                 "expected TIME FROM_X FROM_Y FROM_Z AT_X AT_Y AT_Z [FOV], got " +
                                 std::to_string(v.size()) + " numbers");
    if (!withinCoordinateRange({v[1], v[2], v[3]}) || !withinCoordinateRange({v[4], v[5], v[6]}))
      throw SceneError(file, where + "the camera's position or target " + kOutsideCoordinateRange);
    CameraKey k;
    k.time = v[0];
    k.from = glm::vec3(float(v[1]), float(v[2]), float(v[3]));
    k.at = glm::vec3(float(v[4]), float(v[5]), float(v[6]));
    if (v.size() == 8) {
      if (!(v[7] > 0.0 && v[7] < 180.0))
        throw SceneError(file, where + "the field of view must be in (0, 180) degrees");
      k.fovDegrees = float(v[7]);
    }
    const glm::vec3 view = k.at - k.from;
    if (!(glm::length(view) > 0.0f) ||
        glm::length(glm::cross(glm::normalize(view), glm::vec3(0, 1, 0))) < 1e-4f)
      throw SceneError(file, where +
                                 "the target must differ from the eye and not be straight "
                                 "above or below it");
    if (!path.keys_.empty() && !(k.time > path.keys_.back().time))
      throw SceneError(file, where + "times must increase from line to line");
    path.keys_.push_back(k);
  }
  if (path.keys_.empty()) throw SceneError(file, "the camera path has no keyframe");
  return path;
}

Camera CameraPath::at(double time, float fallbackFov) const {
  std::size_t i = 0;
  while (i + 1 < keys_.size() && keys_[i + 1].time <= time) ++i;
  const CameraKey& a = keys_[i];
  const CameraKey& b = keys_[std::min(i + 1, keys_.size() - 1)];
  const float s =
      b.time > a.time ? float(std::clamp((time - a.time) / (b.time - a.time), 0.0, 1.0)) : 0.0f;
  const glm::vec3 from = glm::mix(a.from, b.from, s);
  glm::vec3 to = glm::mix(a.at, b.at, s);
  // Two keys looking opposite ways can meet the eye half way: keep the first key's direction.
  if (!(glm::length(to - from) > 1e-6f * (1.0f + glm::length(from)))) to = from + (a.at - a.from);
  const float fa = a.fovDegrees > 0.0f ? glm::radians(a.fovDegrees) : fallbackFov;
  const float fb = b.fovDegrees > 0.0f ? glm::radians(b.fovDegrees) : fallbackFov;
  Camera c = lookAtCamera(glm::dvec3(from), glm::dvec3(to), glm::dvec3(0.0, 1.0, 0.0),
                          glm::mix(fa, fb, s));
  c.name = "path";
  return c;
}

double CameraPath::frameTime(int i, int n) const {
  if (n <= 1) return end();
  return start() + (end() - start()) * double(i) / double(n - 1);
}

// ---- light animation ----

const char* lightAnimationName(LightAnimation a) {
  switch (a) {
    case LightAnimation::off:
      return "off";
    case LightAnimation::slide:
      return "slide";
    case LightAnimation::swing:
      return "swing";
  }
  return "off";
}

std::vector<LinearLight> animateLights(const std::vector<LinearLight>& rest, LightAnimation a,
                                       double seconds) {
  std::vector<LinearLight> out = rest;
  if (a == LightAnimation::off) return out;
  for (std::size_t i = 0; i < out.size(); ++i) {
    LinearLight& l = out[i];
    const glm::vec3 axis = l.b - l.a;
    const float length = glm::length(axis);
    if (!(length > 0.0f)) continue;
    const double phase = 0.7 * double(i);
    if (a == LightAnimation::slide) {
      const float s = 0.25f * float(std::sin(kTwoPi * seconds / 4.0 + phase));
      l.a += s * axis;
      l.b += s * axis;
    } else {
      const glm::vec3 mid = 0.5f * (l.a + l.b);
      const glm::vec3 dir = axis / length;
      const glm::vec3 around =
          std::abs(dir.y) > 0.9f ? glm::vec3(1.0f, 0.0f, 0.0f) : glm::vec3(0.0f, 1.0f, 0.0f);
      const float angle = glm::radians(35.0f) * float(std::sin(kTwoPi * seconds / 3.0 + phase));
      const glm::mat3 turn(glm::rotate(glm::mat4(1.0f), angle, around));
      l.a = mid - 0.5f * length * (turn * dir);
      l.b = mid + 0.5f * length * (turn * dir);
    }
  }
  return out;
}

}  // namespace linea
