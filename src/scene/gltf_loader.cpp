// glTF 2.0 loader. tinygltf parses buffers and images; everything it does not check (accessor
// bounds, index ranges, transforms, extension contents) is validated here, because a renderer
// must never read out of bounds or see NaN. The raw JSON is parsed a second time with nlohmann
// so that required extensions are refused before tinygltf trips over them, so that buffers can
// be checked with clear messages, and so that linea's own extensions are read in one way.
#include "scene/gltf_loader.h"

#include <tiny_gltf.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <utility>
#include <vector>

#include <glm/gtc/quaternion.hpp>
#include <nlohmann/json.hpp>

namespace linea {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

constexpr double kMaxShininess = 1e4;

// ---------------------------------------------------------------------------------------------
// Errors and small helpers

// Thrown by the helpers below; loadGltf() turns it into SceneError(path, message).
struct LoadError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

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

// tinygltf and nlohmann report multi-line or prefixed messages; the CLI wants one short line.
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

// Unit vector, or nothing when v is zero, denormal-tiny or not finite.
std::optional<glm::dvec3> safeNormalize(const glm::dvec3& v) {
  const double len = glm::length(v);
  if (!(len > 1e-300) || !std::isfinite(len)) return std::nullopt;
  return v / len;
}

// ---------------------------------------------------------------------------------------------
// Reading JSON values of extensions (which tinygltf leaves as untyped values)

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

// ---------------------------------------------------------------------------------------------
// File and container level

std::vector<unsigned char> readFile(const std::string& path) {
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st)) fail("file not found");
  if (fs::is_directory(st)) fail("is a directory, not a glTF file");
  const auto size = fs::file_size(path, ec);
  if (ec) fail("cannot determine the file's size");
  if (size == 0) fail("file is empty");
  if (size > std::numeric_limits<unsigned int>::max()) fail("file is larger than 4 GiB");
  std::ifstream in(path, std::ios::binary);
  if (!in) fail("cannot open file");
  std::vector<unsigned char> bytes(static_cast<std::size_t>(size));
  in.read(reinterpret_cast<char*>(bytes.data()), std::streamsize(size));
  if (in.gcount() != std::streamsize(size)) fail("read error");
  return bytes;
}

std::uint32_t le32(const std::vector<unsigned char>& b, std::size_t at) {
  return std::uint32_t(b[at]) | std::uint32_t(b[at + 1]) << 8 | std::uint32_t(b[at + 2]) << 16 |
         std::uint32_t(b[at + 3]) << 24;
}

struct Container {
  bool binary = false;
  std::string_view jsonText;
  std::size_t binChunkSize = 0;  // 0: no BIN chunk
};

// GLB layout (glTF 2.0 spec section 4.4): 12-byte header, JSON chunk, optional BIN chunk.
// tinygltf accepts a header length smaller than the file; the spec does not, nor do we.
Container splitContainer(const std::vector<unsigned char>& b, const std::string& path) {
  Container c;
  const bool magic = b.size() >= 4 && std::memcmp(b.data(), "glTF", 4) == 0;
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
  if (!magic && ext != ".glb") {
    c.jsonText = std::string_view(reinterpret_cast<const char*>(b.data()), b.size());
    return c;
  }
  c.binary = true;
  if (!magic) fail("not a binary glTF file (bad magic, expected \"glTF\")");
  if (b.size() < 12) fail("truncated .glb header (" + str(b.size()) + " bytes)");
  const std::uint32_t version = le32(b, 4);
  const std::uint32_t length = le32(b, 8);
  if (version != 2) fail("unsupported .glb container version " + std::to_string(version));
  if (length != b.size())
    fail(".glb header length " + std::to_string(length) + " does not match the file size " +
         str(b.size()));
  if (b.size() < 20) fail("truncated .glb: no JSON chunk");
  const std::uint32_t jsonLength = le32(b, 12);
  if (le32(b, 16) != 0x4E4F534Au) fail("first .glb chunk is not JSON");
  if (jsonLength == 0 || jsonLength > b.size() - 20)
    fail(".glb JSON chunk length " + std::to_string(jsonLength) + " exceeds the file");
  c.jsonText = std::string_view(reinterpret_cast<const char*>(b.data()) + 20, jsonLength);
  const std::size_t next = 20 + std::size_t(jsonLength);
  if (next < b.size()) {
    if (b.size() - next < 8) fail("truncated .glb BIN chunk header");
    const std::uint32_t binLength = le32(b, next);
    if (le32(b, next + 4) != 0x004E4942u) fail("second .glb chunk is not BIN");
    if (binLength > b.size() - next - 8)
      fail(".glb BIN chunk length " + std::to_string(binLength) + " exceeds the file");
    c.binChunkSize = binLength;
  }
  return c;
}

json parseJson(std::string_view text) {
  json doc;
  try {
    doc = json::parse(text.begin(), text.end());
  } catch (const json::exception& e) {
    std::string what = e.what();
    const auto close = what.find("] ");
    if (what.rfind("[json.exception", 0) == 0 && close != std::string::npos)
      what = what.substr(close + 2);
    fail("invalid JSON: " + oneLine(what));
  }
  if (!doc.is_object()) fail("invalid glTF: the top-level JSON value is not an object");
  return doc;
}

void checkVersion(const json& doc) {
  const json* asset = member(doc, "asset");
  const json* version = asset ? member(*asset, "version") : nullptr;
  if (!version || !version->is_string()) fail("invalid glTF: missing asset.version");
  const std::string v = version->get<std::string>();
  if (v.rfind("2.", 0) != 0) fail("unsupported glTF version " + v + " (linea reads glTF 2.x)");
}

const std::set<std::string>& supportedExtensions() {
  static const std::set<std::string> s = {"LINEA_lights_linear", "LINEA_materials_phong",
                                          "LINEA_occluder", "KHR_lights_punctual",
                                          "KHR_materials_emissive_strength"};
  return s;
}

std::vector<std::string> stringList(const json& doc, const char* key) {
  std::vector<std::string> out;
  const json* list = member(doc, key);
  if (!list) return out;
  if (!list->is_array()) fail(std::string("invalid glTF: '") + key + "' is not an array");
  for (const json& e : *list) {
    if (!e.is_string()) fail(std::string("invalid glTF: '") + key + "' holds a non-string");
    out.push_back(e.get<std::string>());
  }
  return out;
}

// Done before tinygltf runs: a file needing e.g. EXT_meshopt_compression has buffers that
// tinygltf cannot make sense of, and the user must hear about the extension, not the symptom.
void checkExtensions(const json& doc, std::vector<std::string>& notes) {
  for (const std::string& e : stringList(doc, "extensionsRequired"))
    if (!supportedExtensions().count(e)) fail("requires unsupported extension " + e);
  for (const std::string& e : stringList(doc, "extensionsUsed"))
    if (!supportedExtensions().count(e)) notes.push_back("ignored optional extension " + e);
}

std::string percentDecode(const std::string& s) {
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '%' && i + 2 < s.size() && std::isxdigit(static_cast<unsigned char>(s[i + 1])) &&
        std::isxdigit(static_cast<unsigned char>(s[i + 2]))) {
      out += static_cast<char>(std::stoi(s.substr(i + 1, 2), nullptr, 16));
      i += 2;
    } else {
      out += s[i];
    }
  }
  return out;
}

// What tinygltf's base64 decoder yields for a data URI: it stops at the first character that
// is not base64 (padding included). Computed, not decoded: buffers can be large.
std::size_t base64PayloadBytes(const std::string& uri) {
  const auto start = uri.find(";base64,");
  if (start == std::string::npos) return 0;
  std::size_t n = 0;
  for (std::size_t i = start + 8; i < uri.size(); ++i, ++n) {
    const auto ch = static_cast<unsigned char>(uri[i]);
    if (!std::isalnum(ch) && ch != '+' && ch != '/') break;
  }
  return n / 4 * 3 + (n % 4 == 0 ? 0 : n % 4 - 1);
}

std::size_t byteLengthOf(const json& object, const std::string& where) {
  const json* v = member(object, "byteLength");
  if (!v || !v->is_number_integer() || v->get<std::int64_t>() < 0)
    fail(where + ": missing or invalid byteLength");
  return static_cast<std::size_t>(v->get<std::int64_t>());
}

// Gives clear messages for the usual buffer problems (tinygltf's are long or vague) and makes
// sure every buffer has exactly byteLength bytes, which tinygltf insists on anyway.
void checkBuffers(const json& doc, const Container& c, const fs::path& baseDir) {
  const json* buffers = member(doc, "buffers");
  if (!buffers) return;
  if (!buffers->is_array()) fail("invalid glTF: 'buffers' is not an array");
  for (std::size_t i = 0; i < buffers->size(); ++i) {
    const json& buffer = (*buffers)[i];
    const std::string where = "buffer " + str(i);
    const std::size_t length = byteLengthOf(buffer, where);
    const json* uri = member(buffer, "uri");
    if (!uri) {
      if (!c.binary || i != 0) fail(where + " has no uri");
      if (length > c.binChunkSize)
        fail(where + ": byteLength " + str(length) + " exceeds the .glb BIN chunk (" +
             str(c.binChunkSize) + " bytes)");
      continue;
    }
    if (!uri->is_string()) fail(where + ": uri is not a string");
    const std::string u = uri->get<std::string>();
    std::size_t actual = 0;
    if (u.rfind("data:", 0) == 0) {
      actual = tinygltf::IsDataURI(u) ? base64PayloadBytes(u) : 0;
      if (actual == 0) fail(where + ": unsupported or empty data URI");
    } else {
      const fs::path file = baseDir / percentDecode(u);
      std::error_code ec;
      if (!fs::is_regular_file(file, ec)) fail(where + ": file '" + u + "' not found");
      actual = static_cast<std::size_t>(fs::file_size(file, ec));
      if (ec) fail(where + ": cannot read file '" + u + "'");
    }
    if (actual < length)
      fail(where + " is shorter than its byteLength: " + str(actual) + " bytes, byteLength " +
           str(length));
    if (actual > length)
      fail(where + " is longer than its byteLength: " + str(actual) + " bytes, byteLength " +
           str(length) + " (must be equal)");
  }
}

// tinygltf decodes images stored in bufferViews without checking the view against its buffer
// (an out-of-bounds read): check those views before it runs.
void checkImageViews(const json& doc) {
  const json* images = member(doc, "images");
  if (!images || !images->is_array()) return;
  const json* views = member(doc, "bufferViews");
  const json* buffers = member(doc, "buffers");
  for (std::size_t i = 0; i < images->size(); ++i) {
    const json& image = (*images)[i];
    if (!member(image, "bufferView")) continue;
    const std::string where = "image " + str(i);
    if (!views || !views->is_array() || !buffers || !buffers->is_array())
      fail(where + ": refers to a bufferView but the file has none");
    const json& view = (*views)[std::size_t(indexIn(image, "bufferView", views->size(), where))];
    const std::string vwhere = "bufferView " + std::to_string(image["bufferView"].get<int>());
    const json& buffer = (*buffers)[std::size_t(indexIn(view, "buffer", buffers->size(), vwhere))];
    const double offsetValue = numberOr(view, "byteOffset", 0, vwhere);
    if (offsetValue < 0) fail(vwhere + ": negative byteOffset");
    const auto offset = static_cast<std::size_t>(offsetValue);
    const std::size_t length = byteLengthOf(view, vwhere);
    const std::size_t bufferLength = byteLengthOf(buffer, "buffer");
    if (offset > bufferLength || length > bufferLength - offset)
      fail(where + ": " + vwhere + " exceeds its buffer");
  }
}

// ---------------------------------------------------------------------------------------------
// tinygltf with callbacks that keep it inside the file's folder and tolerant of bad images

struct ImageFailures {
  std::map<int, std::string> why;  // image index -> decoder message
};

// An image that fails to decode must not fail the load (DESIGN.md: skip what we cannot use):
// remember why and report success with no pixels.
bool decodeImageTolerantly(tinygltf::Image* image, const int index, std::string* /*err*/,
                           std::string* warn, int /*reqWidth*/, int /*reqHeight*/,
                           const unsigned char* bytes, int size, void* user) {
  std::string why;
  // nullptr options: expand every image to RGBA, which is what Texture stores.
  if (!tinygltf::LoadImageData(image, index, &why, warn, 0, 0, bytes, size, nullptr)) {
    static_cast<ImageFailures*>(user)->why[index] = oneLine(why);
    image->image.clear();
    image->width = image->height = -1;
  }
  return true;
}

// tinygltf tries the base folder and then "." (the process's working directory); relative
// URIs must resolve against the file's folder only, so only absolute paths "exist".
bool fileExistsAbsolute(const std::string& path, void*) {
  std::error_code ec;
  return fs::path(path).is_absolute() && fs::is_regular_file(path, ec);
}

std::string expandNothing(const std::string& path, void*) {
  return path;
}

bool readRegularFile(std::vector<unsigned char>* out, std::string* err, const std::string& path,
                     void*) {
  std::ifstream in(path, std::ios::binary);
  if (in) out->assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  if (!in.bad() && !out->empty()) return true;
  // An empty image file would otherwise make tinygltf fail the whole load.
  if (err) *err += out->empty() ? "file is empty or unreadable" : "read error";
  out->clear();
  return false;
}

bool refuseWrite(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
  if (err) *err += "writing is disabled";
  return false;
}

tinygltf::Model runTinyGltf(const std::vector<unsigned char>& bytes, const Container& c,
                            const fs::path& baseDir, ImageFailures& failures) {
  tinygltf::TinyGLTF parser;
  parser.SetFsCallbacks(
      {&fileExistsAbsolute, &expandNothing, &readRegularFile, &refuseWrite, nullptr});
  parser.SetImageLoader(&decodeImageTolerantly, &failures);
  tinygltf::Model model;
  std::string err, warn;
  bool ok = false;
  try {
    const auto size = static_cast<unsigned int>(bytes.size());
    ok = c.binary ? parser.LoadBinaryFromMemory(&model, &err, &warn, bytes.data(), size,
                                                baseDir.string())
                  : parser.LoadASCIIFromString(&model, &err, &warn,
                                               reinterpret_cast<const char*>(bytes.data()), size,
                                               baseDir.string());
  } catch (const std::exception& e) {
    fail(std::string("glTF parser failed: ") + oneLine(e.what()));
  }
  if (!ok) {
    const std::string msg = oneLine(err.empty() ? warn : err);
    fail(msg.empty() ? "glTF parser failed" : "invalid glTF: " + msg);
  }
  return model;
}

// ---------------------------------------------------------------------------------------------
// Accessors

std::size_t componentSize(int componentType) {
  switch (componentType) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return 1;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      return 2;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
    case TINYGLTF_COMPONENT_TYPE_FLOAT:
      return 4;
    default:
      return 0;
  }
}

std::size_t componentCount(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR:
      return 1;
    case TINYGLTF_TYPE_VEC2:
      return 2;
    case TINYGLTF_TYPE_VEC3:
      return 3;
    case TINYGLTF_TYPE_VEC4:
      return 4;
    default:
      return 0;  // matrices have column padding rules; linea never reads them
  }
}

double decodeComponent(const unsigned char* p, int componentType, bool normalized) {
  switch (componentType) {
    case TINYGLTF_COMPONENT_TYPE_FLOAT: {
      float f;
      std::memcpy(&f, p, 4);
      return f;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return normalized ? p[0] / 255.0 : p[0];
    case TINYGLTF_COMPONENT_TYPE_BYTE: {
      const auto v = static_cast<std::int8_t>(p[0]);
      return normalized ? std::max(v / 127.0, -1.0) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
      std::uint16_t v;
      std::memcpy(&v, p, 2);
      return normalized ? v / 65535.0 : v;
    }
    case TINYGLTF_COMPONENT_TYPE_SHORT: {
      std::int16_t v;
      std::memcpy(&v, p, 2);
      return normalized ? std::max(v / 32767.0, -1.0) : v;
    }
    default: {  // UNSIGNED_INT
      std::uint32_t v;
      std::memcpy(&v, p, 4);
      return normalized ? v / 4294967295.0 : v;
    }
  }
}

// Start of `count` elements of `elementSize` bytes, `stride` apart, at `offset` inside a buffer
// view, after checking that all of them lie inside the view and the view inside its buffer.
const unsigned char* viewData(const tinygltf::Model& m, int viewIndex, std::size_t offset,
                              std::size_t count, std::size_t elementSize, std::size_t stride,
                              const std::string& where) {
  if (viewIndex < 0 || std::size_t(viewIndex) >= m.bufferViews.size())
    fail(where + ": bufferView " + str(viewIndex) + " does not exist");
  const tinygltf::BufferView& view = m.bufferViews[std::size_t(viewIndex)];
  const std::string vwhere = "bufferView " + str(viewIndex);
  if (view.buffer < 0 || std::size_t(view.buffer) >= m.buffers.size())
    fail(vwhere + ": buffer " + str(view.buffer) + " does not exist");
  const std::vector<unsigned char>& data = m.buffers[std::size_t(view.buffer)].data;
  if (view.byteOffset > data.size() || view.byteLength > data.size() - view.byteOffset)
    fail(vwhere + " (offset " + str(view.byteOffset) + ", length " + str(view.byteLength) +
         ") exceeds buffer " + str(view.buffer) + " (" + str(data.size()) + " bytes)");
  if (count > 0) {
    const bool fits = offset <= view.byteLength && elementSize <= view.byteLength - offset &&
                      count - 1 <= (view.byteLength - offset - elementSize) / stride;
    if (!fits)
      fail(where + ": " + str(count) + " elements of " + str(elementSize) + " bytes (offset " +
           str(offset) + ", stride " + str(stride) + ") exceed " + vwhere + " (" +
           str(view.byteLength) + " bytes)");
  }
  return data.data() + view.byteOffset + offset;
}

struct AccessorValues {
  std::size_t count = 0;
  std::size_t components = 0;
  std::vector<double> values;  // count * components, row by row
  double at(std::size_t i, std::size_t c) const { return values[i * components + c]; }
};

void applySparse(const tinygltf::Model& m, const tinygltf::Accessor& a, std::size_t elementSize,
                 AccessorValues& out, const std::string& where) {
  const auto& s = a.sparse;
  if (s.count < 1 || std::size_t(s.count) > a.count)
    fail(where + ": sparse count " + str(s.count) + " out of range");
  if (s.indices.byteOffset < 0 || s.values.byteOffset < 0)
    fail(where + ": negative sparse byteOffset");
  const std::size_t n = std::size_t(s.count);
  const std::size_t indexSize = componentSize(s.indices.componentType);
  if (s.indices.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
      s.indices.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
      s.indices.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
    fail(where + ": invalid sparse index componentType " + str(s.indices.componentType));
  // Sparse data is tightly packed (the spec forbids byteStride on these views).
  const unsigned char* idx = viewData(m, s.indices.bufferView, std::size_t(s.indices.byteOffset), n,
                                      indexSize, indexSize, where + " sparse indices");
  const unsigned char* val = viewData(m, s.values.bufferView, std::size_t(s.values.byteOffset), n,
                                      elementSize, elementSize, where + " sparse values");
  const std::size_t cs = componentSize(a.componentType);
  for (std::size_t k = 0; k < n; ++k) {
    const auto target = static_cast<std::size_t>(
        decodeComponent(idx + k * indexSize, s.indices.componentType, false));
    if (target >= a.count)
      fail(where + ": sparse index " + str(target) + " out of range (" + str(a.count) +
           " elements)");
    for (std::size_t c = 0; c < out.components; ++c)
      out.values[target * out.components + c] =
          decodeComponent(val + k * elementSize + c * cs, a.componentType, a.normalized);
  }
}

// Reads one accessor (base data, or zeros when it has no bufferView, then sparse substitution)
// after checking its type and component type against what the caller accepts.
AccessorValues readAccessor(const tinygltf::Model& m, int index, int expectedType,
                            std::initializer_list<int> allowedComponents, bool allowNormalized,
                            const std::string& where) {
  if (index < 0 || std::size_t(index) >= m.accessors.size())
    fail(where + ": accessor " + str(index) + " does not exist");
  const tinygltf::Accessor& a = m.accessors[std::size_t(index)];
  const std::string awhere = where + " (accessor " + str(index) + ")";
  if (a.type != expectedType) fail(awhere + ": unexpected accessor type");
  if (std::find(allowedComponents.begin(), allowedComponents.end(), a.componentType) ==
          allowedComponents.end() ||
      (a.normalized && !allowNormalized))
    fail(awhere + ": unsupported componentType " + str(a.componentType) +
         (a.normalized ? " (normalized)" : ""));
  const std::size_t cs = componentSize(a.componentType);
  AccessorValues out;
  out.count = a.count;
  out.components = componentCount(a.type);
  const std::size_t elementSize = cs * out.components;
  const unsigned char* base = nullptr;
  std::size_t stride = elementSize;
  if (a.bufferView >= 0) {
    if (std::size_t(a.bufferView) < m.bufferViews.size()) {
      const std::size_t declared = m.bufferViews[std::size_t(a.bufferView)].byteStride;
      if (declared != 0 && (declared < elementSize || declared % cs != 0))
        fail(awhere + ": byteStride " + str(declared) + " does not fit elements of " +
             str(elementSize) + " bytes");
      if (declared != 0) stride = declared;
    }
    base = viewData(m, a.bufferView, a.byteOffset, a.count, elementSize, stride, awhere);
  } else if (a.count > (std::size_t(1) << 28)) {
    fail(awhere + ": count " + str(a.count) + " is implausibly large");
  }
  out.values.assign(a.count * out.components, 0.0);
  if (base)
    for (std::size_t i = 0; i < a.count; ++i)
      for (std::size_t c = 0; c < out.components; ++c)
        out.values[i * out.components + c] =
            decodeComponent(base + i * stride + c * cs, a.componentType, a.normalized);
  if (a.sparse.isSparse) applySparse(m, a, elementSize, out, awhere);
  return out;
}

std::vector<glm::dvec3> readPositions(const tinygltf::Model& m, int index,
                                      const std::string& where) {
  const AccessorValues v = readAccessor(
      m, index, TINYGLTF_TYPE_VEC3, {TINYGLTF_COMPONENT_TYPE_FLOAT}, false, where + " POSITION");
  std::vector<glm::dvec3> out(v.count);
  for (std::size_t i = 0; i < v.count; ++i) {
    out[i] = {v.at(i, 0), v.at(i, 1), v.at(i, 2)};
    if (!isFinite(out[i])) fail(where + ": POSITION has NaN or Inf (vertex " + str(i) + ")");
  }
  return out;
}

std::vector<glm::dvec3> readNormals(const tinygltf::Model& m, int index, const std::string& where) {
  const AccessorValues v = readAccessor(m, index, TINYGLTF_TYPE_VEC3,
                                        {TINYGLTF_COMPONENT_TYPE_FLOAT}, false, where + " NORMAL");
  std::vector<glm::dvec3> out(v.count);
  for (std::size_t i = 0; i < v.count; ++i) out[i] = {v.at(i, 0), v.at(i, 1), v.at(i, 2)};
  return out;  // invalid ones are repaired after baking
}

std::vector<glm::vec2> readTexcoords(const tinygltf::Model& m, int index,
                                     const std::string& where) {
  const AccessorValues v =
      readAccessor(m, index, TINYGLTF_TYPE_VEC2,
                   {TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE,
                    TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT},
                   true, where + " TEXCOORD_0");
  const int ct = m.accessors[std::size_t(index)].componentType;
  if (ct != TINYGLTF_COMPONENT_TYPE_FLOAT && !m.accessors[std::size_t(index)].normalized)
    fail(where + " TEXCOORD_0: integer texture coordinates must be normalized");
  std::vector<glm::vec2> out(v.count);
  for (std::size_t i = 0; i < v.count; ++i) {
    out[i] = {float(v.at(i, 0)), float(v.at(i, 1))};
    if (!std::isfinite(out[i].x) || !std::isfinite(out[i].y))
      fail(where + ": TEXCOORD_0 has NaN or Inf (vertex " + str(i) + ")");
  }
  return out;
}

std::vector<std::uint32_t> readIndices(const tinygltf::Model& m, int index,
                                       const std::string& where) {
  const AccessorValues v =
      readAccessor(m, index, TINYGLTF_TYPE_SCALAR,
                   {TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT,
                    TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT},
                   false, where + " indices");
  std::vector<std::uint32_t> out(v.count);
  for (std::size_t i = 0; i < v.count; ++i) out[i] = static_cast<std::uint32_t>(v.values[i]);
  return out;
}

// ---------------------------------------------------------------------------------------------
// Geometry

// Triangle list from the element sequence of a triangle mode (glTF 2.0 spec section 3.7.2.1):
// strips alternate so that every triangle keeps the winding of the first.
std::vector<std::uint32_t> triangleList(const std::vector<std::uint32_t>& e, int mode) {
  std::vector<std::uint32_t> t;
  const std::size_t n = e.size();
  if (mode == TINYGLTF_MODE_TRIANGLES) {
    t.assign(e.begin(), e.begin() + std::ptrdiff_t(n - n % 3));  // incomplete tail ignored, as GL
  } else if (n >= 3) {
    t.reserve((n - 2) * 3);
    for (std::size_t i = 0; i + 2 < n; ++i) {
      if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
        const bool odd = i % 2 == 1;
        t.insert(t.end(), {e[i], e[odd ? i + 2 : i + 1], e[odd ? i + 1 : i + 2]});
      } else {  // fan
        t.insert(t.end(), {e[i + 1], e[i + 2], e[0]});
      }
    }
  }
  return t;
}

// Maps normals like the inverse-transpose, without dividing by the determinant: the cofactor
// matrix is det * M^-T, well defined even for a singular (flattening) transform.
glm::dmat3 normalMatrix(const glm::dmat3& m) {
  const glm::dmat3 cof(glm::cross(m[1], m[2]), glm::cross(m[2], m[0]), glm::cross(m[0], m[1]));
  return glm::determinant(m) < 0.0 ? -cof : cof;
}

glm::dvec3 faceNormalUnnormalized(const std::vector<glm::vec3>& p, std::uint32_t a, std::uint32_t b,
                                  std::uint32_t c) {
  const glm::dvec3 pa(p[a]);
  return glm::cross(glm::dvec3(p[b]) - pa, glm::dvec3(p[c]) - pa);
}

// Used where no direction can be derived (a zero-area triangle with no usable NORMAL).
const glm::vec3 kFallbackNormal(0.0f, 1.0f, 0.0f);

struct PrimitiveStats {
  int pointLinePrimitives = 0;
  int flatNormalPrimitives = 0;
  int repairedNormals = 0;
  int noPositionPrimitives = 0;
  bool morphTargets = false;
};

int attribute(const tinygltf::Primitive& p, const char* name) {
  const auto it = p.attributes.find(name);
  return it == p.attributes.end() ? -1 : it->second;
}

// Bakes one primitive instanced by one node into a world-space triangle list. Returns nothing
// for primitives linea skips (points, lines, no POSITION).
std::optional<Mesh> bakePrimitive(const tinygltf::Model& m, int meshIndex, int primIndex, int node,
                                  const glm::dmat4& world, PrimitiveStats& stats) {
  const tinygltf::Mesh& gmesh = m.meshes[std::size_t(meshIndex)];
  const tinygltf::Primitive& prim = gmesh.primitives[std::size_t(primIndex)];
  const std::string where = "mesh " + str(meshIndex) + " primitive " + str(primIndex);
  const int mode = prim.mode < 0 ? TINYGLTF_MODE_TRIANGLES : prim.mode;
  if (mode >= TINYGLTF_MODE_POINTS && mode <= TINYGLTF_MODE_LINE_STRIP) {
    ++stats.pointLinePrimitives;
    return std::nullopt;
  }
  if (mode > TINYGLTF_MODE_TRIANGLE_FAN) fail(where + ": unknown primitive mode " + str(mode));
  if (!prim.targets.empty()) stats.morphTargets = true;
  const int positionIndex = attribute(prim, "POSITION");
  if (positionIndex < 0) {
    ++stats.noPositionPrimitives;
    return std::nullopt;
  }

  const std::vector<glm::dvec3> local = readPositions(m, positionIndex, where);
  const std::size_t n = local.size();
  std::vector<std::uint32_t> elements;
  if (prim.indices >= 0) {
    elements = readIndices(m, prim.indices, where);
    for (std::uint32_t i : elements)
      if (i >= n)
        fail(where + ": index " + std::to_string(i) + " out of range (" + str(n) + " vertices)");
  } else {
    if (n > std::numeric_limits<std::uint32_t>::max()) fail(where + ": too many vertices");
    elements.resize(n);
    for (std::size_t i = 0; i < n; ++i) elements[i] = std::uint32_t(i);
  }
  const std::vector<std::uint32_t> tris = triangleList(elements, mode);

  std::vector<glm::dvec3> localNormals;
  if (const int ni = attribute(prim, "NORMAL"); ni >= 0) {
    localNormals = readNormals(m, ni, where);
    if (localNormals.size() != n) fail(where + ": NORMAL count differs from POSITION count");
  }
  std::vector<glm::vec2> localUvs;
  if (const int ti = attribute(prim, "TEXCOORD_0"); ti >= 0) {
    localUvs = readTexcoords(m, ti, where);
    if (localUvs.size() != n) fail(where + ": TEXCOORD_0 count differs from POSITION count");
  }

  if (prim.material >= 0 && std::size_t(prim.material) >= m.materials.size())
    fail(where + ": material " + str(prim.material) + " does not exist");

  Mesh mesh;
  mesh.name = gmesh.name.empty() ? "mesh " + str(meshIndex) : gmesh.name;
  if (gmesh.primitives.size() > 1) mesh.name += "#" + str(primIndex);
  mesh.material = prim.material;  // -1 resolved to the default material by the caller
  mesh.node = node;

  // Keep only the vertices the triangles use: primitives often share one large accessor.
  std::vector<std::uint32_t> remap(n, std::numeric_limits<std::uint32_t>::max());
  std::vector<std::uint32_t> used;
  mesh.indices.reserve(tris.size());
  for (std::uint32_t i : tris) {
    if (remap[i] == std::numeric_limits<std::uint32_t>::max()) {
      remap[i] = std::uint32_t(used.size());
      used.push_back(i);
    }
    mesh.indices.push_back(remap[i]);
  }

  const glm::dmat3 linear(world);
  const glm::dmat3 nm = normalMatrix(linear);
  mesh.positions.reserve(used.size());
  for (std::uint32_t i : used) {
    const glm::dvec3 p = glm::dvec3(world * glm::dvec4(local[i], 1.0));
    if (!isFinite(p) || !std::isfinite(float(p.x)) || !std::isfinite(float(p.y)) ||
        !std::isfinite(float(p.z)))
      fail(where + ": vertex " + str(std::size_t(i)) + " is not finite in world space");
    mesh.positions.emplace_back(p);
  }
  if (!localUvs.empty())
    for (std::uint32_t i : used) mesh.uvs.push_back(localUvs[i]);

  // A mirroring transform turns counter-clockwise triangles clockwise: swap two corners.
  if (glm::determinant(linear) < 0.0)
    for (std::size_t t = 0; t < mesh.indices.size(); t += 3)
      std::swap(mesh.indices[t + 1], mesh.indices[t + 2]);

  if (localNormals.empty()) {
    // Flat shading needs one normal per face: give every triangle its own three vertices.
    ++stats.flatNormalPrimitives;
    Mesh flat = mesh;
    flat.positions.clear();
    flat.uvs.clear();
    flat.indices.clear();
    for (std::size_t t = 0; t < mesh.indices.size(); t += 3) {
      const auto* tri = &mesh.indices[t];
      const glm::vec3 fn =
          glm::vec3(safeNormalize(faceNormalUnnormalized(mesh.positions, tri[0], tri[1], tri[2]))
                        .value_or(glm::dvec3(kFallbackNormal)));
      for (int k = 0; k < 3; ++k) {
        flat.indices.push_back(std::uint32_t(flat.positions.size()));
        flat.positions.push_back(mesh.positions[tri[k]]);
        flat.normals.push_back(fn);
        if (!mesh.uvs.empty()) flat.uvs.push_back(mesh.uvs[tri[k]]);
      }
    }
    return flat;
  }

  // Given normals: inverse-transpose, renormalised; unusable ones get the (area-weighted)
  // normal of the faces around the vertex.
  std::vector<char> bad(used.size(), 0);
  mesh.normals.resize(used.size());
  bool anyBad = false;
  for (std::size_t v = 0; v < used.size(); ++v) {
    const auto unit = safeNormalize(nm * localNormals[used[v]]);
    if (unit && isFinite(localNormals[used[v]])) {
      mesh.normals[v] = glm::vec3(*unit);
    } else {
      bad[v] = 1;
      anyBad = true;
    }
  }
  if (anyBad) {
    std::vector<glm::dvec3> sum(used.size(), glm::dvec3(0.0));
    for (std::size_t t = 0; t < mesh.indices.size(); t += 3) {
      const auto* tri = &mesh.indices[t];
      const glm::dvec3 fn = faceNormalUnnormalized(mesh.positions, tri[0], tri[1], tri[2]);
      if (!isFinite(fn)) continue;
      for (int k = 0; k < 3; ++k) sum[tri[k]] += fn;
    }
    for (std::size_t v = 0; v < used.size(); ++v) {
      if (!bad[v]) continue;
      ++stats.repairedNormals;
      mesh.normals[v] = glm::vec3(safeNormalize(sum[v]).value_or(glm::dvec3(kFallbackNormal)));
    }
  }
  return mesh;
}

// ---------------------------------------------------------------------------------------------
// Textures and materials

struct TextureTable {
  std::vector<int> sceneIndexOfTexture;  // glTF texture -> Scene::textures index or -1
};

std::optional<Texture> convertImage(const tinygltf::Image& image, int index,
                                    const ImageFailures& failures, std::string& why) {
  if (image.image.empty()) {
    const auto it = failures.why.find(index);
    why = it != failures.why.end() ? "cannot be decoded (" + it->second + ")"
          : image.uri.empty()      ? "has no data"
                                   : "file not found or unreadable";
    return std::nullopt;
  }
  const std::size_t pixels =
      std::size_t(std::max(image.width, 0)) * std::size_t(std::max(image.height, 0));
  const int bytesPerChannel = image.bits == 16 ? 2 : 1;
  if (image.component != 4 || (image.bits != 8 && image.bits != 16) || pixels == 0 ||
      image.image.size() != pixels * 4 * std::size_t(bytesPerChannel)) {
    why = "has an unexpected pixel layout";
    return std::nullopt;
  }
  Texture t;
  t.width = image.width;
  t.height = image.height;
  t.name = !image.name.empty()  ? image.name
           : !image.uri.empty() ? image.uri
                                : "image " + str(index);
  if (bytesPerChannel == 1) {
    t.rgba = image.image;
  } else {  // stb gives native-endian 16-bit samples; keep the high byte
    t.rgba.resize(pixels * 4);
    for (std::size_t i = 0; i < t.rgba.size(); ++i) {
      std::uint16_t s;
      std::memcpy(&s, &image.image[2 * i], 2);
      t.rgba[i] = static_cast<std::uint8_t>(s >> 8);
    }
  }
  return t;
}

// One Scene texture per decodable image that some glTF texture uses; broken ones are noted.
TextureTable loadTextures(const tinygltf::Model& m, const ImageFailures& failures, Scene& scene) {
  TextureTable table;
  std::vector<int> sceneIndexOfImage(m.images.size(), -2);  // -2: not converted yet
  for (std::size_t t = 0; t < m.textures.size(); ++t) {
    const int src = m.textures[t].source;
    int sceneIndex = -1;
    if (src < 0 || std::size_t(src) >= m.images.size()) {
      scene.notes.push_back("texture " + str(t) + ": image " + str(src) +
                            " does not exist; texture ignored");
    } else if (sceneIndexOfImage[std::size_t(src)] != -2) {
      sceneIndex = sceneIndexOfImage[std::size_t(src)];
    } else {
      std::string why;
      const tinygltf::Image& image = m.images[std::size_t(src)];
      if (auto tex = convertImage(image, src, failures, why)) {
        sceneIndex = int(scene.textures.size());
        scene.textures.push_back(std::move(*tex));
      } else {
        const std::string label =
            image.uri.empty() || image.uri.rfind("data:", 0) == 0 ? "" : " ('" + image.uri + "')";
        scene.notes.push_back("image " + str(src) + label + " " + why +
                              "; textures using it are ignored");
      }
      sceneIndexOfImage[std::size_t(src)] = sceneIndex;
    }
    table.sceneIndexOfTexture.push_back(sceneIndex);
  }
  return table;
}

Material defaultMaterial() {
  Material d;
  d.name = "default";
  d.kd = glm::vec3(0.8f);
  d.ks = glm::vec3(0.0f);
  d.shininess = 1.0f;
  return d;
}

glm::dvec3 clamp01(const std::vector<double>& v, const glm::dvec3& fallback,
                   const std::string& what) {
  if (v.size() < 3) return fallback;
  glm::dvec3 r(v[0], v[1], v[2]);
  if (!isFinite(r)) fail(what + " is not finite");
  return glm::clamp(r, 0.0, 1.0);
}

// metallic-roughness -> Phong (README "Materials"): kd = base (1 - metallic),
// ks = mix(F0 = 0.04, base, metallic), n = 2 / alpha^2 - 2 with alpha = roughness^2.
void mapMetallicRoughness(const tinygltf::Material& gm, const std::string& where, Material& out) {
  const auto& pbr = gm.pbrMetallicRoughness;
  const glm::dvec3 base =
      clamp01(pbr.baseColorFactor, glm::dvec3(1.0), where + ": baseColorFactor");
  if (!std::isfinite(pbr.metallicFactor) || !std::isfinite(pbr.roughnessFactor))
    fail(where + ": metallicFactor/roughnessFactor is not finite");
  const double metallic = std::clamp(pbr.metallicFactor, 0.0, 1.0);
  const double roughness = std::clamp(pbr.roughnessFactor, 0.0, 1.0);
  out.kd = glm::vec3(base * (1.0 - metallic));
  out.ks = glm::vec3(glm::mix(glm::dvec3(0.04), base, metallic));
  const double alpha = roughness * roughness;
  const double n =
      alpha * alpha * (kMaxShininess + 2.0) <= 2.0 ? kMaxShininess : 2.0 / (alpha * alpha) - 2.0;
  out.shininess = float(std::clamp(n, 0.0, kMaxShininess));
}

// LINEA_materials_phong overrides what it specifies; missing members keep the mapped values.
void applyPhong(const json& phong, const std::string& where, Material& out) {
  const std::string w = where + " LINEA_materials_phong";
  if (!phong.is_object()) fail(w + ": not an object");
  const glm::dvec3 kd = vec3Or(phong, "diffuse", glm::dvec3(out.kd), w);
  const glm::dvec3 ks = vec3Or(phong, "specular", glm::dvec3(out.ks), w);
  if (glm::any(glm::lessThan(kd, glm::dvec3(0.0))) || glm::any(glm::lessThan(ks, glm::dvec3(0.0))))
    fail(w + ": negative diffuse or specular");
  const double n = numberOr(phong, "shininess", out.shininess, w);
  if (n < 0.0 || n > kMaxShininess)
    fail(w + ": shininess " + str(n) + " outside [0, " + str(kMaxShininess) + "]");
  out.kd = glm::vec3(kd);
  out.ks = glm::vec3(ks);
  out.shininess = float(n);
}

void loadMaterials(const tinygltf::Model& m, const json& doc, const TextureTable& textures,
                   Scene& scene) {
  const json* jmaterials = member(doc, "materials");
  int lostTextures = 0;
  for (std::size_t i = 0; i < m.materials.size(); ++i) {
    const tinygltf::Material& gm = m.materials[i];
    const json& jm = jmaterials && jmaterials->is_array() && i < jmaterials->size()
                         ? (*jmaterials)[i]
                         : json::object();
    const std::string where = "material " + str(i);
    Material out;
    out.name = gm.name;
    out.doubleSided = gm.doubleSided;
    mapMetallicRoughness(gm, where, out);
    if (const json* phong = extension(jm, "LINEA_materials_phong")) applyPhong(*phong, where, out);

    // emissiveFactor above 1 (as in the Cornell box) is taken as strength, as it stands.
    glm::dvec3 emissive(0.0);
    if (gm.emissiveFactor.size() >= 3)
      emissive = glm::dvec3(gm.emissiveFactor[0], gm.emissiveFactor[1], gm.emissiveFactor[2]);
    if (!isFinite(emissive)) fail(where + ": emissiveFactor is not finite");
    double strength = 1.0;
    if (const json* es = extension(jm, "KHR_materials_emissive_strength"))
      strength = numberOr(*es, "emissiveStrength", 1.0, where + " KHR_materials_emissive_strength");
    if (strength < 0.0) fail(where + ": negative emissiveStrength");
    out.emission = glm::vec3(glm::max(emissive, 0.0) * strength);

    const tinygltf::TextureInfo& bct = gm.pbrMetallicRoughness.baseColorTexture;
    if (bct.index >= 0) {
      if (std::size_t(bct.index) < textures.sceneIndexOfTexture.size() && bct.texCoord == 0)
        out.baseColorTexture = textures.sceneIndexOfTexture[std::size_t(bct.index)];
      if (out.baseColorTexture < 0) ++lostTextures;
    }
    scene.materials.push_back(std::move(out));
  }
  if (lostTextures > 0)
    scene.notes.push_back(str(lostTextures) +
                          " material(s) lost their base colour texture (missing or unusable "
                          "texture, or not on TEXCOORD_0)");
}

// ---------------------------------------------------------------------------------------------
// Lights

struct LinearLightDef {
  std::string name;
  glm::dvec3 intensity;  // colour * intensity, per unit length
  double length;
  Emission emission = Emission::isotropic;
};

struct PunctualLightDef {
  std::string name;
  std::string type;
  glm::dvec3 intensity;  // colour * intensity
};

const json* rootLightList(const json& doc, const char* ext) {
  const json* e = extension(doc, ext);
  if (!e) return nullptr;
  const json* lights = member(*e, "lights");
  if (!lights || !lights->is_array()) fail(std::string(ext) + ": missing 'lights' array");
  return lights;
}

glm::dvec3 lightIntensity(const json& light, const std::string& where) {
  const glm::dvec3 color = vec3Or(light, "color", glm::dvec3(1.0), where);
  const double intensity = numberOr(light, "intensity", 1.0, where);
  if (glm::any(glm::lessThan(color, glm::dvec3(0.0)))) fail(where + ": negative color");
  if (intensity < 0.0) fail(where + ": negative intensity " + str(intensity));
  return color * intensity;
}

std::string nameOf(const json& object) {
  const json* n = member(object, "name");
  return n && n->is_string() ? n->get<std::string>() : std::string();
}

// A linear light's optional "emission": "isotropic" (the default) or "cylinder".
Emission linearLightEmission(const json& light, const std::string& where) {
  const json* e = member(light, "emission");
  if (!e) return Emission::isotropic;
  const auto parsed = e->is_string() ? parseEmission(e->get<std::string>()) : std::nullopt;
  if (!parsed) fail(where + ": emission must be \"isotropic\" or \"cylinder\"");
  return *parsed;
}

// All declared lights are validated, used or not: a bad definition is a bad file.
std::vector<LinearLightDef> loadLinearLightDefs(const json& doc) {
  std::vector<LinearLightDef> defs;
  const json* lights = rootLightList(doc, "LINEA_lights_linear");
  if (!lights) return defs;
  for (std::size_t i = 0; i < lights->size(); ++i) {
    const json& l = (*lights)[i];
    const std::string where = "LINEA_lights_linear light " + str(i);
    if (!l.is_object()) fail(where + ": not an object");
    if (!member(l, "length")) fail(where + ": missing length");
    const double length = numberOr(l, "length", 0.0, where);
    if (!(length > 0.0)) fail(where + ": length " + str(length) + " must be positive");
    defs.push_back({nameOf(l), lightIntensity(l, where), length, linearLightEmission(l, where)});
  }
  return defs;
}

std::vector<PunctualLightDef> loadPunctualLightDefs(const json& doc) {
  std::vector<PunctualLightDef> defs;
  const json* lights = rootLightList(doc, "KHR_lights_punctual");
  if (!lights) return defs;
  for (std::size_t i = 0; i < lights->size(); ++i) {
    const json& l = (*lights)[i];
    const std::string where = "KHR_lights_punctual light " + str(i);
    if (!l.is_object()) fail(where + ": not an object");
    const json* type = member(l, "type");
    defs.push_back({nameOf(l), type && type->is_string() ? type->get<std::string>() : "",
                    lightIntensity(l, where)});
  }
  return defs;
}

// ---------------------------------------------------------------------------------------------
// Nodes, cameras and the scene walk

glm::dmat4 localTransform(const tinygltf::Node& n, const std::string& where) {
  auto finite = [&](const std::vector<double>& v, const char* what) {
    for (double d : v)
      if (!std::isfinite(d)) fail(where + ": " + what + " is not finite");
  };
  if (!n.matrix.empty()) {
    if (n.matrix.size() != 16) fail(where + ": matrix must have 16 numbers");
    finite(n.matrix, "matrix");
    glm::dmat4 m;
    for (int i = 0; i < 16; ++i) m[i / 4][i % 4] = n.matrix[std::size_t(i)];  // column-major
    return m;
  }
  glm::dmat4 t(1.0), r(1.0), s(1.0);
  if (!n.translation.empty()) {
    if (n.translation.size() != 3) fail(where + ": translation must have 3 numbers");
    finite(n.translation, "translation");
    t[3] = glm::dvec4(n.translation[0], n.translation[1], n.translation[2], 1.0);
  }
  if (!n.rotation.empty()) {
    if (n.rotation.size() != 4) fail(where + ": rotation must have 4 numbers");
    finite(n.rotation, "rotation");
    // glTF stores (x, y, z, w); exporters round, so renormalise.
    glm::dquat q(n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2]);
    const double len = glm::length(q);
    if (!(len > 1e-12)) fail(where + ": rotation quaternion has zero length");
    r = glm::mat4_cast(q / len);
  }
  if (!n.scale.empty()) {
    if (n.scale.size() != 3) fail(where + ": scale must have 3 numbers");
    finite(n.scale, "scale");
    s[0][0] = n.scale[0];
    s[1][1] = n.scale[1];
    s[2][2] = n.scale[2];
  }
  return t * r * s;
}

std::optional<Camera> convertCamera(const tinygltf::Camera& c, const glm::dmat4& world,
                                    const std::string& where) {
  if (c.type != "perspective") return std::nullopt;
  const tinygltf::PerspectiveCamera& p = c.perspective;
  if (!(p.yfov > 0.0) || !(p.yfov < glm::pi<double>()))
    fail(where + ": perspective yfov " + str(p.yfov) + " outside (0, pi)");
  if (!(p.aspectRatio >= 0.0) || !std::isfinite(p.aspectRatio))
    fail(where + ": invalid aspectRatio " + str(p.aspectRatio));
  if (!(p.znear > 0.0) || !std::isfinite(p.znear)) fail(where + ": znear must be positive");
  if (!(p.zfar == 0.0 || (p.zfar > p.znear && std::isfinite(p.zfar))))
    fail(where + ": zfar must be greater than znear");
  // The view must be rigid: keep the viewing axis exact, then the up direction, drop scale.
  const auto z = safeNormalize(glm::dvec3(world[2]));
  const auto y = z ? safeNormalize(glm::dvec3(world[1]) - glm::dot(glm::dvec3(world[1]), *z) * *z)
                   : std::nullopt;
  if (!z || !y) fail(where + ": camera node transform is degenerate");
  const glm::dvec3 x = glm::cross(*y, *z);
  Camera out;
  out.name = c.name;
  out.worldFromView =
      glm::mat4(glm::dmat4(glm::dvec4(x, 0.0), glm::dvec4(*y, 0.0), glm::dvec4(*z, 0.0), world[3]));
  out.yfov = float(p.yfov);
  out.aspectRatio = float(p.aspectRatio);
  out.znear = float(p.znear);
  out.zfar = float(p.zfar);
  return out;
}

class SceneBuilder {
 public:
  SceneBuilder(const tinygltf::Model& model, const json& doc, Scene& scene)
      : m_(model),
        doc_(doc),
        scene_(scene),
        linearDefs_(loadLinearLightDefs(doc)),
        punctualDefs_(loadPunctualLightDefs(doc)) {}

  void build() {
    for (int root : rootNodes()) walk(root);
    addNotes();
  }

  int defaultMaterialUses() const { return defaultMaterialUses_; }

 private:
  std::vector<int> rootNodes() const {
    std::vector<int> roots;
    if (!m_.scenes.empty()) {
      int s = m_.defaultScene < 0 ? 0 : m_.defaultScene;
      if (std::size_t(s) >= m_.scenes.size()) fail("default scene " + str(s) + " does not exist");
      roots = m_.scenes[std::size_t(s)].nodes;
    } else {  // no scenes: every node that is nobody's child
      std::vector<char> isChild(m_.nodes.size(), 0);
      for (const tinygltf::Node& n : m_.nodes)
        for (int c : n.children)
          if (c >= 0 && std::size_t(c) < m_.nodes.size()) isChild[std::size_t(c)] = 1;
      for (std::size_t i = 0; i < m_.nodes.size(); ++i)
        if (!isChild[i]) roots.push_back(int(i));
    }
    return roots;
  }

  // Iterative pre-order walk: deep hierarchies cannot overflow the stack, and a node reached
  // twice (a cycle, or a child shared by two parents, both invalid glTF) is an error.
  void walk(int root) {
    std::vector<std::pair<int, glm::dmat4>> stack{{root, glm::dmat4(1.0)}};
    visited_.resize(m_.nodes.size(), 0);
    while (!stack.empty()) {
      const auto [index, parent] = stack.back();
      stack.pop_back();
      if (index < 0 || std::size_t(index) >= m_.nodes.size())
        fail("node " + str(index) + " does not exist");
      if (visited_[std::size_t(index)])
        fail("node " + str(index) + " is reached twice (the node hierarchy must be a tree)");
      visited_[std::size_t(index)] = 1;
      const tinygltf::Node& node = m_.nodes[std::size_t(index)];
      const glm::dmat4 world = parent * localTransform(node, "node " + str(index));
      visitNode(index, node, world);
      for (auto it = node.children.rbegin(); it != node.children.rend(); ++it)
        stack.emplace_back(*it, world);
    }
  }

  const json& nodeJson(int index) const {
    static const json empty = json::object();
    const json* nodes = member(doc_, "nodes");
    return nodes && nodes->is_array() && std::size_t(index) < nodes->size()
               ? (*nodes)[std::size_t(index)]
               : empty;
  }

  void visitNode(int index, const tinygltf::Node& node, const glm::dmat4& world) {
    const std::string where = "node " + str(index);
    const json& jn = nodeJson(index);
    if (node.skin >= 0) skinned_ = true;
    if (node.mesh >= 0) addMesh(index, node, jn, world, where);
    if (const json* e = extension(jn, "LINEA_occluder"))
      addSphereOccluder(index, *e, jn, world, where);
    if (node.camera >= 0) addCamera(node, world, where);
    if (const json* e = extension(jn, "LINEA_lights_linear")) addLinearLight(*e, world, where);
    if (const json* e = extension(jn, "KHR_lights_punctual")) addPunctualLight(*e, world, where);
  }

  void addMesh(int index, const tinygltf::Node& node, const json& jn, const glm::dmat4& world,
               const std::string& where) {
    if (std::size_t(node.mesh) >= m_.meshes.size())
      fail(where + ": mesh " + str(node.mesh) + " does not exist");
    const bool casts = occluderCastsShadows(jn, where);
    // An exact sphere stands in for the mesh's triangles as an occluder.
    const json* occ = extension(jn, "LINEA_occluder");
    const bool replaced = occ && member(*occ, "sphere");
    const auto& prims = m_.meshes[std::size_t(node.mesh)].primitives;
    for (std::size_t p = 0; p < prims.size(); ++p) {
      auto mesh = bakePrimitive(m_, node.mesh, int(p), index, world, stats_);
      if (!mesh) continue;
      if (mesh->material < 0) {
        mesh->material = defaultMaterialIndex();
        ++defaultMaterialUses_;
      }
      mesh->castsShadows = casts && !replaced;
      scene_.meshes.push_back(std::move(*mesh));
    }
  }

  // LINEA_occluder on a node: {"castsShadows": false} makes its meshes visible but shadowless.
  bool occluderCastsShadows(const json& jn, const std::string& where) const {
    const json* occ = extension(jn, "LINEA_occluder");
    if (!occ) return true;
    if (!occ->is_object()) fail(where + ": LINEA_occluder must be an object");
    const json* v = member(*occ, "castsShadows");
    if (v && !v->is_boolean()) fail(where + ": LINEA_occluder castsShadows must be a boolean");
    return v ? v->get<bool>() : true;
  }

  // LINEA_occluder {"sphere": {"center": [x, y, z], "radius": r}}, in the node's local frame.
  // The node's transform must scale uniformly so that the sphere stays a sphere.
  void addSphereOccluder(int index, const json& occ, const json& jn, const glm::dmat4& world,
                         const std::string& where) {
    const json* sph = member(occ, "sphere");
    if (!sph) return;
    const std::string w = where + ": LINEA_occluder sphere";
    if (!sph->is_object()) fail(w + " must be an object");
    const json* c = member(*sph, "center");
    glm::dvec3 center(0.0);
    if (c) {
      if (!c->is_array() || c->size() != 3) fail(w + " center must be an array of 3 numbers");
      for (int i = 0; i < 3; ++i) {
        const json& x = (*c)[std::size_t(i)];
        if (!x.is_number() || !std::isfinite(x.get<double>()))
          fail(w + " center must be an array of 3 finite numbers");
        center[i] = x.get<double>();
      }
    }
    const json* r = member(*sph, "radius");
    if (!r || !r->is_number() || !std::isfinite(r->get<double>()) || !(r->get<double>() > 0.0))
      fail(w + " radius must be a positive finite number");
    const double s0 = glm::length(glm::dvec3(world[0])), s1 = glm::length(glm::dvec3(world[1])),
                 s2 = glm::length(glm::dvec3(world[2]));
    const double smax = std::max({s0, s1, s2}), smin = std::min({s0, s1, s2});
    if (!(smin > 0.0) || smax - smin > 1e-4 * smax)
      fail(w + " needs a uniform scale on the node (scales " + str(s0) + ", " + str(s1) + ", " +
           str(s2) + ")");
    if (!occluderCastsShadows(jn, where)) return;
    const glm::dvec3 cw(world * glm::dvec4(center, 1.0));
    const double rw = r->get<double>() * smax;
    if (!isFinite(cw) || !std::isfinite(rw) || !(float(rw) > 0.0f))
      fail(w + " is not finite after the node's transform");
    scene_.spheres.push_back({glm::vec3(cw), float(rw), index});
  }

  int defaultMaterialIndex() {
    if (defaultMaterial_ < 0) {
      defaultMaterial_ = int(scene_.materials.size());
      scene_.materials.push_back(defaultMaterial());
    }
    return defaultMaterial_;
  }

  void addCamera(const tinygltf::Node& node, const glm::dmat4& world, const std::string& where) {
    if (std::size_t(node.camera) >= m_.cameras.size())
      fail(where + ": camera " + str(node.camera) + " does not exist");
    const tinygltf::Camera& c = m_.cameras[std::size_t(node.camera)];
    if (auto cam = convertCamera(c, world, "camera " + str(node.camera)))
      scene_.cameras.push_back(std::move(*cam));
    else
      ++skippedCameras_;
  }

  void addLinearLight(const json& e, const glm::dmat4& world, const std::string& where) {
    const std::string w = where + " LINEA_lights_linear";
    const LinearLightDef& def =
        linearDefs_[std::size_t(indexIn(e, "light", linearDefs_.size(), w))];
    const glm::dvec3 a = glm::dvec3(world * glm::dvec4(-0.5 * def.length, 0.0, 0.0, 1.0));
    const glm::dvec3 b = glm::dvec3(world * glm::dvec4(0.5 * def.length, 0.0, 0.0, 1.0));
    if (!isFinite(a) || !isFinite(b) || !(glm::length(glm::vec3(b) - glm::vec3(a)) > 0.0f))
      fail(w + ": the light's segment is degenerate after the node's transform");
    scene_.linearLights.push_back(
        {def.name, glm::vec3(a), glm::vec3(b), glm::vec3(def.intensity), def.emission});
  }

  void addPunctualLight(const json& e, const glm::dmat4& world, const std::string& where) {
    const std::string w = where + " KHR_lights_punctual";
    const PunctualLightDef& def =
        punctualDefs_[std::size_t(indexIn(e, "light", punctualDefs_.size(), w))];
    if (def.type != "point") {
      ++skippedPunctual_;
      return;
    }
    const glm::dvec3 p(world[3]);
    if (!isFinite(p)) fail(w + ": position is not finite");
    scene_.pointLights.push_back({def.name, glm::vec3(p), glm::vec3(def.intensity)});
  }

  void addNotes() {
    auto& notes = scene_.notes;
    if (stats_.pointLinePrimitives > 0)
      notes.push_back("skipped " + str(stats_.pointLinePrimitives) +
                      " primitive(s) with point/line mode");
    if (stats_.noPositionPrimitives > 0)
      notes.push_back("skipped " + str(stats_.noPositionPrimitives) +
                      " primitive(s) without POSITION");
    if (stats_.flatNormalPrimitives > 0)
      notes.push_back("generated flat normals for " + str(stats_.flatNormalPrimitives) +
                      " primitive(s) without NORMAL");
    if (stats_.repairedNormals > 0)
      notes.push_back("replaced " + str(stats_.repairedNormals) +
                      " invalid normal(s) by face normals");
    if (stats_.morphTargets) notes.push_back("morph targets ignored (base geometry used)");
    if (skinned_ || !m_.skins.empty()) notes.push_back("skins ignored (geometry at rest pose)");
    if (!m_.animations.empty())
      notes.push_back("ignored " + str(m_.animations.size()) + " animation(s) (static scene)");
    if (skippedCameras_ > 0)
      notes.push_back("skipped " + str(skippedCameras_) +
                      " orthographic (non-perspective) camera(s)");
    if (skippedPunctual_ > 0)
      notes.push_back("skipped " + str(skippedPunctual_) +
                      " spot/directional light(s) of KHR_lights_punctual");
  }

  const tinygltf::Model& m_;
  const json& doc_;
  Scene& scene_;
  std::vector<LinearLightDef> linearDefs_;
  std::vector<PunctualLightDef> punctualDefs_;
  std::vector<char> visited_;
  PrimitiveStats stats_;
  int defaultMaterial_ = -1;
  int defaultMaterialUses_ = 0;
  int skippedCameras_ = 0;
  int skippedPunctual_ = 0;
  bool skinned_ = false;
};

Scene load(const std::string& path) {
  const std::vector<unsigned char> bytes = readFile(path);
  const Container container = splitContainer(bytes, path);
  const json doc = parseJson(container.jsonText);
  checkVersion(doc);
  Scene scene;
  scene.sourceFile = path;
  checkExtensions(doc, scene.notes);
  std::error_code ec;
  fs::path baseDir = fs::absolute(fs::path(path), ec).parent_path();
  if (ec) fail("cannot resolve the file's folder");
  checkBuffers(doc, container, baseDir);
  checkImageViews(doc);

  ImageFailures failures;
  const tinygltf::Model model = runTinyGltf(bytes, container, baseDir, failures);
  const TextureTable textures = loadTextures(model, failures, scene);
  loadMaterials(model, doc, textures, scene);
  SceneBuilder(model, doc, scene).build();
  if (scene.materials.empty()) scene.materials.push_back(defaultMaterial());
  return scene;
}

}  // namespace

Scene loadGltf(const std::string& path) {
  try {
    return load(path);
  } catch (const SceneError&) {
    throw;
  } catch (const LoadError& e) {
    throw SceneError(path, e.what());
  } catch (const std::bad_alloc&) {
    throw SceneError(path, "out of memory (file too large or corrupt)");
  } catch (const std::exception& e) {
    throw SceneError(path, "cannot load: " + oneLine(e.what()));
  }
}

}  // namespace linea
