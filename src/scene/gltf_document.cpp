#include "scene/gltf_document.h"

#include <stb_image.h>

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>

namespace linea::gltf {
namespace {

namespace fs = std::filesystem;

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
  // Before any parser runs: tinygltf converts JSON values recursively, so a deep file would
  // overflow the stack.
  if (jsonNestingDepth(text, kMaxJsonDepth) > kMaxJsonDepth)
    fail("invalid glTF: JSON nested deeper than " + str(kMaxJsonDepth) + " levels");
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

// An image that fails to decode must not fail the load (DESIGN.md: skip what we cannot use):
// remember why and report success with no pixels. Its size is read from its header first: a
// small compressed file can claim a huge image, and many glTF images can name one file, so
// decoded pixels are bounded per image and over the load.
bool decodeImageTolerantly(tinygltf::Image* image, const int index, std::string* /*err*/,
                           std::string* warn, int /*reqWidth*/, int /*reqHeight*/,
                           const unsigned char* bytes, int size, void* user) {
  auto& decoding = *static_cast<ImageDecoding*>(user);
  auto skip = [&](const std::string& why) {
    decoding.failures[index] = why;
    image->image.clear();
    image->width = image->height = -1;
    return true;
  };
  int w = 0, h = 0, channels = 0;
  if (stbi_info_from_memory(bytes, size, &w, &h, &channels) && w > 0 && h > 0) {
    const std::size_t pixels = std::size_t(w) * std::size_t(h);
    if (pixels > kMaxImagePixels)
      return skip(str(w) + "x" + str(h) + " pixels, more than linea decodes (" +
                  str(kMaxImagePixels) + ")");
    if (pixels > decoding.pixelsLeft)
      return skip("the file's images together exceed " + str(kMaxImagePixelsTotal) + " pixels");
    decoding.pixelsLeft -= pixels;
  }
  std::string why;
  // nullptr options: expand every image to RGBA, which is what Texture stores.
  if (!tinygltf::LoadImageData(image, index, &why, warn, 0, 0, bytes, size, nullptr))
    return skip(oneLine(why));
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
                            const fs::path& baseDir, ImageDecoding& images) {
  tinygltf::TinyGLTF parser;
  parser.SetFsCallbacks(
      {&fileExistsAbsolute, &expandNothing, &readRegularFile, &refuseWrite, nullptr});
  parser.SetImageLoader(&decodeImageTolerantly, &images);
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

}  // namespace

std::size_t jsonNestingDepth(std::string_view text, std::size_t limit) {
  std::size_t depth = 0, deepest = 0;
  bool inString = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char ch = text[i];
    if (inString) {
      if (ch == '\\')
        ++i;  // the escaped character cannot end the string
      else if (ch == '"')
        inString = false;
    } else if (ch == '"') {
      inString = true;
    } else if (ch == '[' || ch == '{') {
      deepest = std::max(deepest, ++depth);
      if (deepest > limit) return limit + 1;
    } else if ((ch == ']' || ch == '}') && depth > 0) {
      --depth;
    }
  }
  return deepest;
}

Document readDocument(const std::string& path, std::vector<std::string>& notes) {
  const std::vector<unsigned char> bytes = readFile(path);
  const Container container = splitContainer(bytes, path);
  Document d;
  d.doc = parseJson(container.jsonText);
  checkVersion(d.doc);
  checkExtensions(d.doc, notes);
  std::error_code ec;
  const fs::path baseDir = fs::absolute(fs::path(path), ec).parent_path();
  if (ec) fail("cannot resolve the file's folder");
  checkBuffers(d.doc, container, baseDir);
  checkImageViews(d.doc);
  d.model = runTinyGltf(bytes, container, baseDir, d.images);
  return d;
}

}  // namespace linea::gltf
