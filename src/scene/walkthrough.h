// What a walkthrough (linea view) does to a scene, without GL: a free-fly camera, camera paths
// read from a keyframe file for scripted runs, and animated linear lights.
#pragma once

#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "scene/scene.h"

namespace linea {

// A camera that flies: a position, a heading (yaw about +Y, 0 looking down -Z, positive turning
// towards +X) and a pitch (positive looking up, kept within +-89 degrees so that +Y stays up).
// A scene camera's roll is dropped when one is made from it.
struct FlyCamera {
  glm::vec3 position{0.0f};
  float yaw = 0.0f;    // radians
  float pitch = 0.0f;  // radians
  float yfov = 0.8f;
  float znear = 0.01f;
  float zfar = 0.0f;

  static FlyCamera from(const Camera& camera);
  Camera camera() const;
  glm::vec3 forward() const;
  glm::vec3 right() const;  // horizontal
  // Moves by `distance` along (right, world up, forward) weighted by `direction`'s x, y, z.
  void move(const glm::vec3& direction, float distance);
  void turn(float deltaYaw, float deltaPitch);
};

// Camera keyframes for a scripted walkthrough, one per line of a text file:
//   TIME  FROM_X FROM_Y FROM_Z  AT_X AT_Y AT_Z  [FOV_DEGREES]
// with times in seconds, strictly increasing; '#' starts a comment. Between keyframes the eye,
// the target and the field of view are interpolated linearly; outside, the nearest is held.
struct CameraKey {
  double time = 0.0;
  glm::vec3 from{0.0f}, at{0.0f, 0.0f, -1.0f};
  float fovDegrees = 0.0f;  // 0: the scene camera's
};

class CameraPath {
 public:
  // Throws SceneError naming the file and line.
  static CameraPath load(const std::string& file);
  static CameraPath parse(const std::string& text, const std::string& file);

  const std::vector<CameraKey>& keys() const { return keys_; }
  double start() const { return keys_.front().time; }
  double end() const { return keys_.back().time; }
  // The camera at `time`; `fallbackFov` (radians) where the keys give none.
  Camera at(double time, float fallbackFov) const;
  // The time of frame i of n spread evenly over the path (first at start, last at end).
  double frameTime(int i, int n) const;

 private:
  std::vector<CameraKey> keys_;
};

// How the linear lights move in a walkthrough: not at all, sliding back and forth along their
// own axis (a quarter of their length, period 4 s), or swinging about their midpoint around the
// vertical (35 degrees, period 3 s; around X for a vertical tube). Each light has its own phase.
// Lengths and intensities are kept.
enum class LightAnimation { off, slide, swing };
const char* lightAnimationName(LightAnimation a);
std::vector<LinearLight> animateLights(const std::vector<LinearLight>& rest, LightAnimation a,
                                       double seconds);

}  // namespace linea
