// Command-line parsing for `linea` subcommands. Usage errors throw UsageError (exit status 2).
#pragma once

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <glm/glm.hpp>

namespace linea::app {

class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct AddedLight {
  glm::vec3 a, b;
  float intensity;
};

struct RenderOptions {
  std::string scene;
  std::string output;  // empty: <scene stem>.png in the current folder
  int width = 640;
  int height = 480;
  int camera = 0;
  // --look-from / --look-at: a camera of the user's instead of the scene's (both or neither).
  std::optional<glm::vec3> lookFrom, lookAt;
  float fovDegrees = 0.0f;  // --fov: vertical field of view of that camera (0: the default)
  std::string aovDir;
  std::optional<float> exposure;
  int pointsPerLight = 0;  // --method points:N; 0 = analytic
  int chebDegree = 6;
  double chebEps = 0.0;  // 0: chebEpsForDegree(chebDegree)
  int sectors = 72;
  bool shadows = true;
  std::vector<AddedLight> addedLights;
  bool reference = false;
  std::string backend = "osmesa";  // --backend: osmesa or egl
  bool json = false;
  bool help = false;
};

// --size WxH (each 1..16384, at most 16.7 megapixels) and --backend (osmesa or egl), shared by
// the commands; UsageError otherwise.
void parseSize(const std::string& text, int& width, int& height);
std::string parseBackend(const std::string& text);

// "--option=value" as the two arguments "--option" "value"; everything else unchanged.
std::vector<std::string> splitLongOptions(const std::vector<std::string>& args);

// `linea render`'s arguments (after the command name).
RenderOptions parseRenderOptions(const std::vector<std::string>& args);
std::string renderUsage();

// Strict number parsing: the whole string must be a finite number.
double parseNumber(const std::string& option, const std::string& text);
int parseInt(const std::string& option, const std::string& text, int lo, int hi);

}  // namespace linea::app
