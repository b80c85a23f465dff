#include "apps/options.h"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "scene/scene.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

namespace linea::app {

double parseNumber(const std::string& option, const std::string& text) {
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || errno != 0 || !std::isfinite(v))
    throw UsageError(option + ": expected a number, got '" + text + "'");
  return v;
}

int parseInt(const std::string& option, const std::string& text, int lo, int hi) {
  errno = 0;
  char* end = nullptr;
  const long v = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || end != text.c_str() + text.size() || errno != 0)
    throw UsageError(option + ": expected an integer, got '" + text + "'");
  if (v < lo || v > hi)
    throw UsageError(option + ": " + text + " is out of range [" + std::to_string(lo) + ", " +
                     std::to_string(hi) + "]");
  return static_cast<int>(v);
}

namespace {

// A point in scene units, within the loaders' coordinate range (scene.h).
glm::vec3 parsePoint(const std::string& option, const std::string& text) {
  glm::dvec3 p;
  std::stringstream ss(text);
  std::string part;
  int i = 0;
  while (std::getline(ss, part, ',')) {
    if (i >= 3) break;
    p[i++] = parseNumber(option, part);
  }
  if (i != 3 || ss.rdbuf()->in_avail() > 0)
    throw UsageError(option + ": expected x,y,z, got '" + text + "'");
  if (!withinCoordinateRange(p))
    throw UsageError(option + ": " + text + " " + kOutsideCoordinateRange);
  return glm::vec3(p);
}

AddedLight parseAddedLight(const std::string& text) {
  const std::string opt = "--add-light";
  const auto c1 = text.find(':');
  const auto c2 = c1 == std::string::npos ? c1 : text.find(':', c1 + 1);
  const auto c3 = c2 == std::string::npos ? c2 : text.find(':', c2 + 1);
  if (c2 == std::string::npos ||
      (c3 != std::string::npos && text.find(':', c3 + 1) != std::string::npos))
    throw UsageError(opt + ": expected x0,y0,z0:x1,y1,z1:I[:RADIUS], got '" + text + "'");
  AddedLight l;
  l.a = parsePoint(opt, text.substr(0, c1));
  l.b = parsePoint(opt, text.substr(c1 + 1, c2 - c1 - 1));
  l.intensity = static_cast<float>(
      parseNumber(opt, text.substr(c2 + 1, c3 == std::string::npos ? c3 : c3 - c2 - 1)));
  if (!(l.intensity >= 0.0f) || !std::isfinite(l.intensity))
    throw UsageError(opt + ": intensity must not be negative nor beyond single precision");
  if (c3 != std::string::npos) {
    const double radius = parseNumber(opt, text.substr(c3 + 1));
    l.radius = static_cast<float>(radius);
    if (!(l.radius > 0.0f) || !(radius <= kMaxCoordinate))
      throw UsageError(opt + ": the radius must be positive and at most 1e9");
  }
  if (glm::length(l.b - l.a) <= 0.0f) throw UsageError(opt + ": the two end points coincide");
  return l;
}

}  // namespace

std::string renderUsage() {
  return R"(usage: linea render SCENE [options]

Renders a glTF (.gltf/.glb) or NFF (.nff) scene headless through OSMesa to a PNG (and float EXR AOVs).

options:
  -o, --output FILE        PNG to write (default: SCENE's name with .png, current folder)
  --size WxH               image size in pixels (default 640x480; at most 16.7 megapixels)
  --camera N               scene camera to use (default 0, the first)
  --look-from X,Y,Z        a camera of your own at X,Y,Z (scene units; needs --look-at),
  --look-at X,Y,Z          looking at X,Y,Z with +Y up
  --fov DEGREES            its vertical field of view (default 60)
  --aov DIR                also write linear float32 EXRs before exposure: beauty, diffuse,
                           specular, position, normal (.exr) into DIR
  --exposure E             linear exposure multiplier (default: automatic, 99th percentile
                           of the lit pixels' luminance to 0.8)
  --method M               analytic (default) or points:N (each linear light as N point
                           lights at the midpoints of N equal pieces)
  --cheb-degree D          degree of the Chebyshev fit of cos^n (default 6, 1..16)
  --cheb-eps E             cut-off of the specular lobe, cos^n = E (default (1/256)^(D/6),
                           the paper's 1/256 at degree 6, smaller for higher degrees)
  --sectors S              angular sectors of each linear light buffer (1..4096; default 72,
                           more for scenes of over ~6000 occluders: triangles,
                           quads, boxes and spheres, 72 per 4096, up to 1440);
                           1 tests every occluder near the light's axis
  --tile-size T            linear lights' occluders gathered once per screen tile of T x T
                           pixels (0..256), then tested per pixel: the same image; 0 has every
                           pixel walk its light's cells alone (default: 4 on a software
                           rasteriser where the scene has at most 72 sectors, else 0)
  --no-shadows             no visibility: every light reaches every surface above its horizon
  --add-light A:B:I[:R]    add a linear light from A=x,y,z to B=x,y,z with intensity I per
                           unit length (repeatable), drawn as a tube of radius R (default:
                           a T8 tube's proportions, length / 115)
  --hide-lights            do not draw the tubes (they light and shadow the same either way)
  --emission E             isotropic or cylinder: every linear light's emission model, the
                           --add-light ones included (default: each light's own, isotropic
                           where the scene does not say)
  --reference              shade on the CPU in double precision by adaptive quadrature, with
                           visibility from shadow rays (slow: minutes for large images)
  --backend B              osmesa (default: Mesa's llvmpipe, no GPU needed) or egl (headless
                           EGL: the GPU where there is one, else Mesa's surfaceless llvmpipe);
                           the default is $LINEA_BACKEND where set, and egl in a linea built
                           without OSMesa
  --device N               render on EGL device N (implies --backend egl; default: the first
                           GPU that gives OpenGL 4.5, Mesa's software device last)
  --list-devices           list the EGL devices, what each gives and linea's choice; exit
  --json                   print timings and counts as one JSON object on stdout
  -h, --help               show this help

exit status: 0 success, 2 bad input (usage or scene), 1 other failure (GL, I/O).
)";
}

void parseSize(const std::string& v, int& width, int& height) {
  const auto x = v.find('x');
  if (x == std::string::npos) throw UsageError("--size: expected WxH, got '" + v + "'");
  width = parseInt("--size", v.substr(0, x), 1, 16384);
  height = parseInt("--size", v.substr(x + 1), 1, 16384);
  // Thirteen float images live at once: keep a frame within a few GiB.
  if (static_cast<long long>(width) * height > 4096LL * 4096LL)
    throw UsageError("--size: " + v + " is too large (at most 16.7 megapixels)");
}

std::string parseBackend(const std::string& v) {
  if (v != "osmesa" && v != "egl")
    throw UsageError("--backend: expected osmesa or egl, got '" + v + "'");
  return v;
}

std::vector<std::string> splitLongOptions(const std::vector<std::string>& args) {
  std::vector<std::string> out;
  for (const std::string& a : args) {
    const auto eq = a.find('=');
    if (a.rfind("--", 0) == 0 && eq != std::string::npos) {
      out.push_back(a.substr(0, eq));
      out.push_back(a.substr(eq + 1));
    } else {
      out.push_back(a);
    }
  }
  return out;
}

RenderOptions parseRenderOptions(const std::vector<std::string>& rawArgs,
                                 const std::string& command) {
  const std::vector<std::string> args = splitLongOptions(rawArgs);
  RenderOptions o;
  auto value = [&](std::size_t& i) -> const std::string& {
    if (i + 1 >= args.size()) throw UsageError(args[i] + ": missing value");
    return args[++i];
  };
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "-h" || a == "--help") {
      o.help = true;
    } else if (a == "-o" || a == "--output") {
      o.output = value(i);
    } else if (a == "--size") {
      parseSize(value(i), o.width, o.height);
    } else if (a == "--camera") {
      o.camera = parseInt("--camera", value(i), 0, 1 << 20);
    } else if (a == "--look-from") {
      o.lookFrom = parsePoint(a, value(i));
    } else if (a == "--look-at") {
      o.lookAt = parsePoint(a, value(i));
    } else if (a == "--fov") {
      const double f = parseNumber(a, value(i));
      if (!(f > 0.0 && f < 180.0)) throw UsageError("--fov: must be in (0, 180) degrees");
      o.fovDegrees = static_cast<float>(f);
    } else if (a == "--aov") {
      o.aovDir = value(i);
    } else if (a == "--exposure") {
      const double e = parseNumber("--exposure", value(i));
      if (!(float(e) > 0.0f) || !std::isfinite(float(e)))
        throw UsageError("--exposure: must be positive and within single precision");
      o.exposure = static_cast<float>(e);
    } else if (a == "--method") {
      const std::string& v = value(i);
      if (v == "analytic") {
        o.pointsPerLight = 0;
      } else if (v.rfind("points:", 0) == 0) {
        o.pointsPerLight = parseInt("--method", v.substr(7), 1, 4096);
      } else {
        throw UsageError("--method: expected analytic or points:N, got '" + v + "'");
      }
    } else if (a == "--cheb-degree") {
      o.chebDegree = parseInt("--cheb-degree", value(i), 1, 16);
    } else if (a == "--cheb-eps") {
      o.chebEps = parseNumber("--cheb-eps", value(i));
      if (!(o.chebEps > 0.0 && o.chebEps < 1.0)) throw UsageError("--cheb-eps: must be in (0, 1)");
    } else if (a == "--backend") {
      o.backend = parseBackend(value(i));
    } else if (a == "--device") {
      o.device = parseInt("--device", value(i), 0, 1023);
    } else if (a == "--list-devices") {
      o.listDevices = true;
    } else if (a == "--sectors") {
      o.sectors = parseInt("--sectors", value(i), 1, 4096);
    } else if (a == "--tile-size") {
      o.tileSize = parseInt("--tile-size", value(i), 0, 256);
    } else if (a == "--no-shadows") {
      o.shadows = false;
    } else if (a == "--add-light") {
      o.addedLights.push_back(parseAddedLight(value(i)));
    } else if (a == "--hide-lights") {
      o.drawLights = false;
    } else if (a == "--emission") {
      const std::string& v = value(i);
      o.emission = parseEmission(v);
      if (!o.emission)
        throw UsageError("--emission: expected isotropic or cylinder, got '" + v + "'");
    } else if (a == "--reference") {
      o.reference = true;
    } else if (a == "--json") {
      o.json = true;
    } else if (!a.empty() && a[0] == '-') {
      throw UsageError("unknown option '" + a + "' (see linea " + command + " --help)");
    } else if (o.scene.empty()) {
      o.scene = a;
    } else {
      throw UsageError("unexpected argument '" + a + "' (one scene per run)");
    }
  }
  if (!o.help && !o.listDevices && o.scene.empty())
    throw UsageError("no scene given (see linea " + command + " --help)");
  if (o.device && o.backend == "osmesa")
    throw UsageError("--device: chooses an EGL device, not with --backend osmesa");
  if (o.lookFrom.has_value() != o.lookAt.has_value())
    throw UsageError("--look-from and --look-at go together");
  if (o.fovDegrees > 0.0f && !o.lookFrom)
    throw UsageError("--fov: needs --look-from and --look-at");
  if (o.lookFrom) {
    const glm::vec3 view = *o.lookAt - *o.lookFrom;
    if (!(glm::length(view) > 0.0f) ||
        glm::length(glm::cross(glm::normalize(view), glm::vec3(0, 1, 0))) < 1e-4f)
      throw UsageError(
          "--look-at: must differ from --look-from and not be straight above or below it");
    if (o.camera != 0) throw UsageError("--camera: not with --look-from");
  }
  return o;
}

std::string viewUsage() {
  return R"(usage: linea view SCENE [options]

Opens a window on a glTF (.gltf/.glb) or NFF (.nff) scene, lit and shadowed per fragment as
linea render does it, to fly through and change the quality while watching.

options (as linea render's): --size WxH (window, default 960x600), --camera N, --look-from X,Y,Z
  --look-at X,Y,Z, --fov DEGREES, --exposure E (default: measured once at the start),
  --method analytic|points:N, --cheb-degree D, --cheb-eps E, --sectors S, --tile-size T,
  --no-shadows,
  --add-light A:B:I[:R], --hide-lights, --emission isotropic|cylinder
walkthrough options:
  --animate A              off (default), slide or swing: move the tubes, rebuilding their
                           light buffers every frame
  --no-vsync               do not wait for the display's refresh
  --render-scale S         render S times the window's size in each direction, shown with
                           nearest-pixel upscaling (default 1; 0.25 keeps llvmpipe, Mesa's
                           CPU rasteriser, interactive)
  -h, --help               show this help
scripted runs (tests, timing; the window closes by itself):
  --path FILE              camera keyframes, one per line: TIME FROM_X FROM_Y FROM_Z AT_X AT_Y
                           AT_Z [FOV_DEGREES] (seconds, increasing; '#' comments); the frames
                           spread evenly over the path
  --frames N               frames to draw (default with --path: 60 per second of path)
  --screenshot FILE        write the last frame (without the overlay) as PNG; a FILE with
                           %d or %0Nd in its name gets every frame, numbered from 0
  --screenshot-overlay     screenshots show the overlay too
  --keys "K K ..."         press these keys, one per frame from the second frame on (toggles
                           only: O T M + - [ ] , . V shift+V L X Z C R H F1 P)
  --json                   print per-frame times as one JSON object on stdout

keys:
  W A S D                  fly forward, left, back, right;  Q / E  down / up
  mouse drag               look around (any button held);  wheel  flying speed
  Shift                    fly four times faster
  C / R                    next scene camera / back to the current one
  O                        shadows on / off
  T                        emission of every tube: as in the scene, isotropic, cylinder
  M                        method: analytic / points:N;  + / -  N
  [ / ]                    Chebyshev degree down / up
  , / .                    sectors halved / doubled
  V / Shift+V              next / previous debug view: picture, position, normal, kd, visible
                           fraction of the first light, diffuse, specular, occluders tested
                           (heat map), difference analytic - points:N (heat map)
  L                        animate the lights: off, slide, swing
  X                        measure the exposure again from this view
  Z                        render scale: 1, 1/2, 1/4
  P                        screenshot to linea-view-NNN.png (current folder)
  H                        keys on screen;  F1  overlay on / off;  Esc  quit

exit status: 0 success, 2 bad input (usage, scene or path file), 1 other failure (no display,
no OpenGL 4.5, GL error).
)";
}

const ViewKey* findViewKey(const std::string& name) {
  static const ViewKey keys[] = {
      {"O", GLFW_KEY_O, 0},
      {"T", GLFW_KEY_T, 0},
      {"M", GLFW_KEY_M, 0},
      {"+", GLFW_KEY_EQUAL, 0},
      {"-", GLFW_KEY_MINUS, 0},
      {"[", GLFW_KEY_LEFT_BRACKET, 0},
      {"]", GLFW_KEY_RIGHT_BRACKET, 0},
      {",", GLFW_KEY_COMMA, 0},
      {".", GLFW_KEY_PERIOD, 0},
      {"V", GLFW_KEY_V, 0},
      {"shift+V", GLFW_KEY_V, GLFW_MOD_SHIFT},
      {"L", GLFW_KEY_L, 0},
      {"X", GLFW_KEY_X, 0},
      {"Z", GLFW_KEY_Z, 0},
      {"C", GLFW_KEY_C, 0},
      {"R", GLFW_KEY_R, 0},
      {"H", GLFW_KEY_H, 0},
      {"F1", GLFW_KEY_F1, 0},
      {"P", GLFW_KEY_P, 0},
  };
  for (const ViewKey& k : keys)
    if (name == k.name) return &k;
  return nullptr;
}

ViewOptions parseViewOptions(const std::vector<std::string>& rawArgs) {
  const std::vector<std::string> args = splitLongOptions(rawArgs);
  ViewOptions v;
  std::vector<std::string> rest;
  bool sized = false;
  auto value = [&](std::size_t& i) -> const std::string& {
    if (i + 1 >= args.size()) throw UsageError(args[i] + ": missing value");
    return args[++i];
  };
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--path") {
      v.path = value(i);
    } else if (a == "--frames") {
      v.frames = parseInt(a, value(i), 1, 1000000);
    } else if (a == "--screenshot") {
      v.screenshot = value(i);
      const std::string ext =
          v.screenshot.size() >= 4 ? v.screenshot.substr(v.screenshot.size() - 4) : std::string();
      if (ext != ".png" && ext != ".PNG")
        throw UsageError("--screenshot: " + v.screenshot + ": must be a .png");
      const auto pct = v.screenshot.find('%');
      if (pct != std::string::npos) {
        std::size_t k = pct + 1;
        while (k < v.screenshot.size() && std::isdigit(static_cast<unsigned char>(v.screenshot[k])))
          ++k;
        if (k >= v.screenshot.size() || v.screenshot[k] != 'd' || k - pct > 4 ||
            v.screenshot.find('%', k) != std::string::npos)
          throw UsageError("--screenshot: " + v.screenshot +
                           ": the only % allowed is one frame number, %d or %0Nd");
      }
    } else if (a == "--screenshot-overlay") {
      v.screenshotOverlay = true;
    } else if (a == "--keys") {
      std::istringstream words(value(i));
      for (std::string k; words >> k;) {
        if (!findViewKey(k))
          throw UsageError("--keys: unknown key '" + k + "' (see the keys in linea view --help)");
        v.keys.push_back(k);
      }
    } else if (a == "--no-vsync") {
      v.vsync = false;
    } else if (a == "--render-scale") {
      const double r = parseNumber(a, value(i));
      if (!(r > 0.0 && r <= 1.0)) throw UsageError("--render-scale: must be in (0, 1]");
      v.renderScale = float(r);
    } else if (a == "--animate") {
      v.animate = value(i);
      if (v.animate != "off" && v.animate != "slide" && v.animate != "swing")
        throw UsageError("--animate: expected off, slide or swing, got '" + v.animate + "'");
    } else if (a == "-o" || a == "--output" || a == "--aov" || a == "--reference" ||
               a == "--backend" || a == "--device" || a == "--list-devices") {
      throw UsageError(a +
                       " is an option of linea render, not of linea view (see linea view "
                       "--help)");
    } else {
      if (a == "--size") sized = true;
      rest.push_back(a);
    }
  }
  v.scene = parseRenderOptions(rest, "view");
  if (!sized) {
    v.scene.width = 960;
    v.scene.height = 600;
  }
  if (v.scene.pointsPerLight > 0) v.points = v.scene.pointsPerLight;
  if (!v.screenshot.empty() && !v.scripted())
    throw UsageError("--screenshot: needs --frames or --path (interactive screenshots: key P)");
  return v;
}

}  // namespace linea::app
