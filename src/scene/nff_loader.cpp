#include "scene/nff_loader.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <glm/gtx/component_wise.hpp>

#include "scene/gltf_loader.h"
#include "scene/scene_defaults.h"
#include "scene/shapes.h"

namespace linea {

namespace {

constexpr double kMaxShininess = 1e4;
// Triangles spent on all tessellated spheres together, spread evenly (each gets 8..32
// segments around).
constexpr double kSphereTriangleBudget = 1.0e6;

struct Token {
  std::string text;
  int line;
};

class Parser {
 public:
  Parser(std::string path, const std::string& text) : path_(std::move(path)) {
    std::istringstream in(text);
    std::string line;
    int number = 0;
    while (std::getline(in, line)) {
      ++number;
      const auto hash = line.find('#');
      if (hash != std::string::npos) line.resize(hash);
      std::istringstream words(line);
      std::string w;
      while (words >> w) tokens_.push_back({w, number});
    }
  }

  bool done() const { return at_ >= tokens_.size(); }
  const Token& peek() const { return tokens_[at_]; }
  Token next() {
    if (done()) fail(lastLine(), "unexpected end of file");
    return tokens_[at_++];
  }
  double number(const char* what) {
    const Token t = next();
    char* end = nullptr;
    const double v = std::strtod(t.text.c_str(), &end);
    if (end == t.text.c_str() || *end != '\0')
      fail(t.line, std::string("expected a number for ") + what + ", got '" + t.text + "'");
    if (!std::isfinite(v)) fail(t.line, std::string(what) + " is not finite");
    return v;
  }
  int count(const char* what, int lo, int hi) {
    const int line = done() ? lastLine() : peek().line;
    const double v = number(what);
    if (v != std::floor(v) || v < lo || v > hi)
      fail(line, std::string(what) + " must be an integer in [" + std::to_string(lo) + ", " +
                     std::to_string(hi) + "]");
    return int(v);
  }
  // A point or direction, turned from NFF's Z-up to linea's Y-up.
  glm::dvec3 point(const char* what) {
    const double x = number(what), y = number(what), z = number(what);
    return {x, z, -y};
  }
  void expectWord(const char* word) {
    const Token t = next();
    if (t.text != word) fail(t.line, std::string("expected '") + word + "', got '" + t.text + "'");
  }
  [[noreturn]] void fail(int line, const std::string& message) const {
    throw SceneError(path_, "line " + std::to_string(line) + ": " + message);
  }
  int lastLine() const { return tokens_.empty() ? 1 : tokens_.back().line; }

 private:
  std::string path_;
  std::vector<Token> tokens_;
  std::size_t at_ = 0;
};

struct PendingLight {
  glm::dvec3 position;
  glm::dvec3 color;
  int line;
};

struct SphereDef {
  glm::dvec3 centre;
  double radius;
  int material;
};

// Whether a planar polygon turns against its front normal anywhere (a concave corner).
bool hasReflexCorner(const std::vector<glm::dvec3>& v, const glm::dvec3& normal) {
  const std::size_t n = v.size();
  for (std::size_t i = 0; i < n; ++i) {
    const glm::dvec3& a = v[(i + n - 1) % n];
    const glm::dvec3& b = v[i];
    const glm::dvec3& c = v[(i + 1) % n];
    if (glm::dot(glm::cross(b - a, c - b), normal) < 0.0) return true;
  }
  return false;
}

}  // namespace

Scene loadNff(const std::string& path, NffCounts* counts) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw SceneError(path, "cannot open the file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  if (text.find_first_not_of(" \t\r\n") == std::string::npos)
    throw SceneError(path, "the file is empty");

  Parser p(path, text);
  Scene scene;
  scene.sourceFile = path;
  std::vector<PendingLight> lights;
  std::vector<SphereDef> spheres;
  // Polygons and cones per material, merged into one mesh each.
  std::map<int, shapes::MeshData> polygons;
  int material = -1;
  bool hasCamera = false;
  glm::dvec3 from(0.0), at(0.0, 0.0, -1.0), up(0.0, 1.0, 0.0);
  double angle = 45.0, hither = 0.01, aspect = 1.0;
  int clampedShininess = 0;
  NffCounts found;

  auto currentMaterial = [&]() {
    if (material < 0) {
      Material m;
      m.name = "nff default";
      scene.materials.push_back(m);
      material = int(scene.materials.size()) - 1;
    }
    return material;
  };

  while (!p.done()) {
    const Token t = p.next();
    const std::string& k = t.text;
    if (k == "v") {
      p.expectWord("from");
      from = p.point("from");
      p.expectWord("at");
      at = p.point("at");
      p.expectWord("up");
      up = p.point("up");
      up /= std::max(glm::compMax(glm::abs(up)), 1e-300);  // a direction: its length may overflow
      if (!withinCoordinateRange(from) || !withinCoordinateRange(at))
        p.fail(t.line, std::string("the view's 'from' or 'at' ") + kOutsideCoordinateRange);
      p.expectWord("angle");
      angle = p.number("angle");
      if (!(float(angle) > 0.0f && angle < 180.0))
        p.fail(t.line, "angle must be in (0, 180) degrees");
      p.expectWord("hither");
      hither = p.number("hither");
      if (!(hither >= 0.0 && hither <= kMaxCoordinate))
        p.fail(t.line, "hither must be in [0, 1e9] (linea's coordinate range)");
      p.expectWord("resolution");
      const int xres = p.count("resolution", 1, 1 << 16), yres = p.count("resolution", 1, 1 << 16);
      aspect = double(xres) / double(yres);
      if (!(glm::length(at - from) > 0.0) || !(glm::length(glm::cross(at - from, up)) > 0.0))
        p.fail(t.line, "the view has no direction, or 'up' is along it");
      hasCamera = true;
    } else if (k == "b") {
      for (int i = 0; i < 3; ++i) p.number("background colour");
    } else if (k == "l") {
      PendingLight l{p.point("light position"), glm::dvec3(1.0), t.line};
      if (!withinCoordinateRange(l.position))
        p.fail(t.line, std::string("the light's position ") + kOutsideCoordinateRange);
      // The colour is optional: three more numbers on the same line.
      if (!p.done() && p.peek().line == t.line) {
        for (int i = 0; i < 3; ++i) l.color[i] = p.number("light colour");
        if (glm::any(glm::lessThan(l.color, glm::dvec3(0.0))))
          p.fail(t.line, "negative light colour");
      }
      lights.push_back(l);
      ++found.lights;
    } else if (k == "f") {
      Material m;
      glm::dvec3 rgb;
      for (int i = 0; i < 3; ++i) rgb[i] = p.number("colour");
      const double kd = p.number("Kd"), ks = p.number("Ks"), shine = p.number("Shine"),
                   transmit = p.number("T");
      p.number("index of refraction");
      if (glm::any(glm::lessThan(rgb, glm::dvec3(0.0))) || kd < 0.0 || ks < 0.0 || shine < 0.0 ||
          transmit < 0.0)
        p.fail(t.line, "negative material value");
      m.name = "nff material " + std::to_string(scene.materials.size());
      m.kd = glm::vec3(rgb * kd);
      if (!std::isfinite(m.kd.x) || !std::isfinite(m.kd.y) || !std::isfinite(m.kd.z) ||
          !std::isfinite(float(ks)))
        p.fail(t.line, "colour times Kd, or Ks, is beyond single precision");
      m.ks = glm::vec3(float(ks));
      m.shininess = ks > 0.0 ? float(std::min(shine, kMaxShininess)) : 1.0f;
      clampedShininess += ks > 0.0 && shine > kMaxShininess;
      m.doubleSided = transmit > 0.0;
      scene.materials.push_back(m);
      material = int(scene.materials.size()) - 1;
    } else if (k == "s") {
      const glm::dvec3 c = p.point("sphere centre");
      const double r = p.number("sphere radius");
      if (!(float(r) > 0.0f)) p.fail(t.line, "sphere radius must be positive");
      if (!withinCoordinateRange(glm::abs(c) + r))
        p.fail(t.line, std::string("the sphere ") + kOutsideCoordinateRange);
      spheres.push_back({c, r, currentMaterial()});
      ++found.spheres;
    } else if (k == "c") {
      const glm::dvec3 base = p.point("cone base");
      const double r0 = p.number("cone base radius");
      const glm::dvec3 apex = p.point("cone apex");
      const double r1 = p.number("cone apex radius");
      const glm::dvec3 axis = apex - base;
      const double h = glm::length(axis);
      if (!(h > 0.0) || (float(std::abs(r0)) == 0.0f && float(std::abs(r1)) == 0.0f))
        p.fail(t.line, "degenerate cone");
      // Every point of the cone lies within its larger radius of a point between its ends.
      const double reach = std::max(std::abs(r0), std::abs(r1));
      if (!withinCoordinateRange(glm::max(glm::abs(base), glm::abs(apex)) + reach))
        p.fail(t.line, std::string("the cone ") + kOutsideCoordinateRange);
      // Negative radii: the inside is meant to be seen.
      if (r0 < 0.0 || r1 < 0.0) scene.materials[std::size_t(currentMaterial())].doubleSided = true;
      shapes::MeshData cone = shapes::cone(float(std::abs(r0)), float(std::abs(r1)), 1.0f, 32);
      // Local +Y onto the axis, scaled to its length.
      const glm::dvec3 y = axis / h;
      const glm::dvec3 x = glm::normalize(
          glm::cross(std::abs(y.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0), y));
      const glm::dvec3 z = glm::cross(x, y);
      for (glm::vec3& v : cone.positions)
        v = glm::vec3(base + double(v.x) * x + double(v.y) * h * y + double(v.z) * z);
      for (glm::vec3& n : cone.normals)
        n = glm::vec3(glm::normalize(double(n.x) * x + double(n.y) * y + double(n.z) * z));
      polygons[currentMaterial()].append(cone);
      ++found.cones;
    } else if (k == "p" || k == "pp") {
      const bool patch = k == "pp";
      const int n = p.count("vertex count", 3, 1 << 20);
      std::vector<glm::dvec3> v(static_cast<std::size_t>(n));
      std::vector<glm::dvec3> nv;
      for (int i = 0; i < n; ++i) {
        v[std::size_t(i)] = p.point("vertex");
        if (!withinCoordinateRange(v[std::size_t(i)]))
          p.fail(t.line, "vertex " + std::to_string(i) + " " + kOutsideCoordinateRange);
        if (patch) nv.push_back(p.point("vertex normal"));
      }
      // The first three vertices make a convex corner (NFF's promise): the face normal.
      const glm::dvec3 face = glm::cross(v[1] - v[0], v[2] - v[0]);
      if (!(glm::length(face) > 0.0)) p.fail(t.line, "degenerate polygon (first three vertices)");
      const auto tris = shapes::triangulatePolygon(v, glm::normalize(face));
      if (tris.empty()) p.fail(t.line, "degenerate polygon");
      shapes::MeshData& mesh = polygons[currentMaterial()];
      const auto base = std::uint32_t(mesh.positions.size());
      for (int i = 0; i < n; ++i) {
        mesh.positions.push_back(glm::vec3(v[std::size_t(i)]));
        glm::dvec3 normal = patch ? nv[std::size_t(i)] : face;
        normal /= std::max(glm::compMax(glm::abs(normal)), 1e-300);  // its length may overflow
        if (!(glm::length(normal) > 0.0)) normal = face;
        mesh.normals.push_back(glm::vec3(glm::normalize(normal)));
      }
      for (std::uint32_t idx : tris) mesh.indices.push_back(base + idx);
      ++(patch ? found.patches : found.polygons);
      found.concavePolygons += hasReflexCorner(v, face);
    } else {
      p.fail(t.line, "unknown entity '" + k + "'");
    }
  }

  for (auto& [mat, data] : polygons) {
    Mesh m;
    m.name = "nff polygons";
    m.positions = std::move(data.positions);
    m.normals = std::move(data.normals);
    m.indices = std::move(data.indices);
    m.material = mat;
    scene.meshes.push_back(std::move(m));
  }
  if (!spheres.empty()) {
    const double perSphere = kSphereTriangleBudget / double(spheres.size());
    const int segments = std::clamp(int(std::sqrt(perSphere)), 8, 32);
    const shapes::MeshData unit = shapes::uvSphere(segments, segments / 2);
    std::map<int, Mesh> byMaterial;
    for (const SphereDef& s : spheres) {
      Mesh& m = byMaterial[s.material];
      const auto base = std::uint32_t(m.positions.size());
      for (std::size_t i = 0; i < unit.positions.size(); ++i) {
        m.positions.push_back(glm::vec3(s.centre + s.radius * glm::dvec3(unit.positions[i])));
        m.normals.push_back(unit.normals[i]);
      }
      for (std::uint32_t idx : unit.indices) m.indices.push_back(base + idx);
      scene.spheres.push_back({glm::vec3(s.centre), float(s.radius), -1});
    }
    for (auto& [mat, m] : byMaterial) {
      m.name = "nff spheres";
      m.material = mat;
      m.castsShadows = false;  // the exact spheres shadow instead
      scene.meshes.push_back(std::move(m));
    }
  }
  if (scene.meshes.empty()) throw SceneError(path, "no objects");
  if (scene.materials.empty()) scene.materials.push_back(Material{});

  if (hasCamera) {
    Camera cam = lookAtCamera(from, at, up, float(glm::radians(angle)));
    cam.name = "nff view";
    cam.aspectRatio = float(aspect);
    cam.znear = float(std::max(hither, 1e-4 * glm::length(at - from)));
    scene.cameras.push_back(cam);
  }
  const glm::dvec3 centre(scene.bounds().center());
  for (std::size_t i = 0; i < lights.size(); ++i) {
    const double d2 = glm::dot(lights[i].position - centre, lights[i].position - centre);
    PointLight l;
    l.name = "nff light " + std::to_string(i);
    l.position = glm::vec3(lights[i].position);
    l.intensity = glm::vec3(lights[i].color * (std::max(d2, 1e-12) / double(lights.size())));
    if (!std::isfinite(l.intensity.x) || !std::isfinite(l.intensity.y) ||
        !std::isfinite(l.intensity.z))
      p.fail(lights[i].line, "the light's colour, scaled to the scene, is beyond single precision");
    scene.pointLights.push_back(l);
  }
  if (counts) *counts = found;
  if (clampedShininess > 0)
    scene.notes.push_back("clamped the shininess of " + std::to_string(clampedShininess) +
                          " material(s) to 10^4");
  return scene;
}

Scene loadScene(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
  if (ext == ".nff") return loadNff(path);
  return loadGltf(path);
}

}  // namespace linea
