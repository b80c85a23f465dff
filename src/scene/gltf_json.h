// The glTF loader's shared vocabulary: its error, number formatting for messages, and readers
// of JSON values (linea's extensions, which tinygltf leaves untyped), each validating what it
// reads. Internal to src/scene/gltf_*.cpp.
#pragma once

#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>

#include <glm/glm.hpp>
#include <nlohmann/json.hpp>

namespace linea::gltf {

using json = nlohmann::json;

// Thrown by the loader's parts; loadGltf() turns it into SceneError(path, message).
struct LoadError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

[[noreturn]] void fail(const std::string& message);

std::string str(std::size_t v);
std::string str(int v);
std::string str(double v);

// tinygltf and nlohmann report multi-line or prefixed messages; the CLI wants one short line.
std::string oneLine(const std::string& text);

bool isFinite(const glm::dvec3& v);
// Unit vector, or nothing when v is zero, denormal-tiny or not finite.
std::optional<glm::dvec3> safeNormalize(const glm::dvec3& v);

// object[key], or nullptr when object is not an object or has no such member.
const json* member(const json& object, const char* key);
// object.extensions[name], or nullptr.
const json* extension(const json& object, const char* name);
// A finite number, or fallback when absent; fails naming `where` otherwise.
double numberOr(const json& object, const char* key, double fallback, const std::string& where);
// An array of 3 finite numbers, or fallback when absent.
glm::dvec3 vec3Or(const json& object, const char* key, const glm::dvec3& fallback,
                  const std::string& where);
// An integer index into a list of `size` entries.
int indexIn(const json& object, const char* key, std::size_t size, const std::string& where);

}  // namespace linea::gltf
