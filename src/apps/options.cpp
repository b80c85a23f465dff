#include "apps/options.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>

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

glm::vec3 parsePoint(const std::string& option, const std::string& text) {
  glm::vec3 p;
  std::stringstream ss(text);
  std::string part;
  int i = 0;
  while (std::getline(ss, part, ',')) {
    if (i >= 3) break;
    p[i++] = static_cast<float>(parseNumber(option, part));
  }
  if (i != 3 || ss.rdbuf()->in_avail() > 0)
    throw UsageError(option + ": expected x,y,z, got '" + text + "'");
  return p;
}

AddedLight parseAddedLight(const std::string& text) {
  const std::string opt = "--add-light";
  const auto c1 = text.find(':');
  const auto c2 = c1 == std::string::npos ? c1 : text.find(':', c1 + 1);
  if (c2 == std::string::npos || text.find(':', c2 + 1) != std::string::npos)
    throw UsageError(opt + ": expected x0,y0,z0:x1,y1,z1:I, got '" + text + "'");
  AddedLight l;
  l.a = parsePoint(opt, text.substr(0, c1));
  l.b = parsePoint(opt, text.substr(c1 + 1, c2 - c1 - 1));
  l.intensity = static_cast<float>(parseNumber(opt, text.substr(c2 + 1)));
  if (l.intensity < 0.0f) throw UsageError(opt + ": intensity must not be negative");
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
  --sectors S              angular sectors of each linear light buffer (default 72, 1..4096);
                           1 tests every occluder near the light's axis
  --no-shadows             no visibility: every light reaches every surface above its horizon
  --add-light A:B:I        add a linear light from A=x,y,z to B=x,y,z with intensity I per
                           unit length (repeatable)
  --reference              shade on the CPU in double precision by adaptive quadrature, with
                           visibility from shadow rays (slow: minutes for large images)
  --backend B              osmesa (default: Mesa's llvmpipe, no GPU needed) or egl (headless
                           EGL: the GPU where there is one, else Mesa's surfaceless llvmpipe)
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

RenderOptions parseRenderOptions(const std::vector<std::string>& rawArgs) {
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
      if (!(e > 0.0)) throw UsageError("--exposure: must be positive");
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
    } else if (a == "--sectors") {
      o.sectors = parseInt("--sectors", value(i), 1, 4096);
    } else if (a == "--no-shadows") {
      o.shadows = false;
    } else if (a == "--add-light") {
      o.addedLights.push_back(parseAddedLight(value(i)));
    } else if (a == "--reference") {
      o.reference = true;
    } else if (a == "--json") {
      o.json = true;
    } else if (!a.empty() && a[0] == '-') {
      throw UsageError("unknown option '" + a + "' (see linea render --help)");
    } else if (o.scene.empty()) {
      o.scene = a;
    } else {
      throw UsageError("unexpected argument '" + a + "' (one scene per run)");
    }
  }
  if (!o.help && o.scene.empty()) throw UsageError("no scene given (see linea render --help)");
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

}  // namespace linea::app
