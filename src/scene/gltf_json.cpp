#include "scene/gltf_json.h"

#include <cmath>
#include <cstdint>
#include <sstream>

namespace linea::gltf {

[[noreturn]] void fail(const std::string& message) {
  throw LoadError(message);
}

std::string str(std::size_t v) {
  return std::to_string(v);
}
std::string str(int v) {
  return std::to_string(v);
}
std::string str(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

std::string oneLine(const std::string& text) {
  std::string line;
  std::istringstream in(text);
  while (std::getline(in, line)) {
    const auto b = line.find_first_not_of(" \t\r");
    if (b == std::string::npos) continue;
    line = line.substr(b, line.find_last_not_of(" \t\r") - b + 1);
    break;
  }
  // Data URIs can be megabytes long: never echo their payload.
  const auto data = line.find("data:");
  if (data != std::string::npos) {
    const auto end = line.find_first_of(" \t", data);
    line.replace(data, end == std::string::npos ? std::string::npos : end - data, "data:...");
  }
  if (line.size() > 200) line = line.substr(0, 197) + "...";
  return line;
}

bool isFinite(const glm::dvec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

std::optional<glm::dvec3> safeNormalize(const glm::dvec3& v) {
  const double len = glm::length(v);
  if (!(len > 1e-300) || !std::isfinite(len)) return std::nullopt;
  return v / len;
}

const json* member(const json& object, const char* key) {
  if (!object.is_object()) return nullptr;
  const auto it = object.find(key);
  return it == object.end() ? nullptr : &*it;
}

const json* extension(const json& object, const char* name) {
  const json* exts = member(object, "extensions");
  return exts ? member(*exts, name) : nullptr;
}

double numberOr(const json& object, const char* key, double fallback, const std::string& where) {
  const json* v = member(object, key);
  if (!v) return fallback;
  if (!v->is_number()) fail(where + ": '" + key + "' must be a number");
  const double d = v->get<double>();
  if (!std::isfinite(d)) fail(where + ": '" + key + "' is not finite");
  return d;
}

glm::dvec3 vec3Or(const json& object, const char* key, const glm::dvec3& fallback,
                  const std::string& where) {
  const json* v = member(object, key);
  if (!v) return fallback;
  if (!v->is_array() || v->size() != 3)
    fail(where + ": '" + key + "' must be an array of 3 numbers");
  glm::dvec3 r;
  for (int i = 0; i < 3; ++i) {
    const json& e = (*v)[static_cast<std::size_t>(i)];
    if (!e.is_number()) fail(where + ": '" + key + "' must be an array of 3 numbers");
    r[i] = e.get<double>();
  }
  if (!isFinite(r)) fail(where + ": '" + key + "' is not finite");
  return r;
}

int indexIn(const json& object, const char* key, std::size_t size, const std::string& where) {
  const json* v = member(object, key);
  if (!v || !v->is_number_integer()) fail(where + ": '" + key + "' must be an integer index");
  const auto i = v->get<std::int64_t>();
  if (i < 0 || static_cast<std::uint64_t>(i) >= size)
    fail(where + ": " + key + " index " + std::to_string(i) + " out of range (" + str(size) +
         " defined)");
  return static_cast<int>(i);
}

}  // namespace linea::gltf
