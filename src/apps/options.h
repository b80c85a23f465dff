// Command-line parsing for `linea` subcommands. Usage errors throw UsageError (exit status 2).
#pragma once

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "core/emission.h"

namespace linea::app {

class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct AddedLight {
  glm::vec3 a, b;
  float intensity;
  float radius = 0.0f;  // of the drawn tube; 0: the default (scene/lamps.h)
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
  int sectors = 0;       // 0: defaultSectors of the scene
  int tileSize = -1;     // --tile-size: screen tiles' occluder lists (0: none; -1: the
                         // renderer's defaultTileSize for the sectors and the rasteriser)
  bool shadows = true;
  bool drawLights = true;            // the linear lights' tubes (--hide-lights: off)
  std::optional<Emission> emission;  // --emission: every linear light's model
  std::vector<AddedLight> addedLights;
  bool reference = false;
  std::string backend;        // --backend: osmesa or egl; "": gpu::defaultBackend()
  std::optional<int> device;  // --device N: that EGL device (implies egl)
  bool listDevices = false;   // --list-devices: list the EGL devices and exit
  bool json = false;
  bool help = false;
};

// --size WxH (each 1..16384, at most 16.7 megapixels) and --backend (osmesa or egl), shared by
// the commands; UsageError otherwise.
void parseSize(const std::string& text, int& width, int& height);
std::string parseBackend(const std::string& text);

// "--option=value" as the two arguments "--option" "value"; everything else unchanged.
std::vector<std::string> splitLongOptions(const std::vector<std::string>& args);

// `linea render`'s arguments (after the command name). `command` names the subcommand in
// messages.
RenderOptions parseRenderOptions(const std::vector<std::string>& args,
                                 const std::string& command = "render");
std::string renderUsage();

// `linea view`: the scene and quality options of linea render (their defaults, but a 960x600
// window), and the walkthrough's own.
struct ViewOptions {
  RenderOptions scene;
  int points = 8;          // N of points:N when the method is switched to points
  std::string path;        // --path: camera keyframes (scene/walkthrough.h); scripted
  int frames = 0;          // --frames N: scripted, exits after N frames (0: not given)
  std::string screenshot;  // --screenshot FILE: the last frame as PNG (scripted runs); a FILE
                           // with one %d (printf: %d, %03d) gets every frame, numbered from 0
  bool screenshotOverlay = false;  // --screenshot-overlay: screenshots show the overlay too
  std::vector<std::string> keys;   // --keys "O M +": pressed one per frame from frame 1 on
  bool vsync = true;               // --no-vsync: draw as fast as it can
  float renderScale = 1.0f;        // --render-scale: renderer pixels per window pixel, (0, 1]
  std::string animate = "off";     // --animate off|slide|swing
  bool scripted() const { return frames > 0 || !path.empty(); }
};
// A key --keys can press, by name (O M + - [ ] , . V shift+V L X Z C R H F1 P), as the GLFW
// key and modifiers the window's handler receives; nullptr for any other name.
struct ViewKey {
  const char* name;
  int key, mods;
};
const ViewKey* findViewKey(const std::string& name);
ViewOptions parseViewOptions(const std::vector<std::string>& args);
std::string viewUsage();

// Strict number parsing: the whole string must be a finite number.
double parseNumber(const std::string& option, const std::string& text);
int parseInt(const std::string& option, const std::string& text, int lo, int hi);

}  // namespace linea::app
