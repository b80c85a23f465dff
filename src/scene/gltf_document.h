// The glTF file as a document: reading it, its container (.gltf or .glb), bounds on what a
// small file can make the loader do, the JSON-level checks tinygltf does not make, and
// tinygltf's parse with callbacks that keep it inside the file's folder. Internal to
// src/scene/gltf_*.cpp; no scene assembly here.
#pragma once

#include <tiny_gltf.h>

#include <cstddef>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "scene/gltf_json.h"

namespace linea::gltf {

// Deepest nesting of JSON arrays and objects accepted. glTF itself needs about 8 levels; the
// rest is room for "extras". tinygltf's recursive conversion must never see more.
constexpr std::size_t kMaxJsonDepth = 128;
// Decoded image pixels: per image (8192 x 8192) and for all images of a file together.
constexpr std::size_t kMaxImagePixels = std::size_t(1) << 26;
constexpr std::size_t kMaxImagePixelsTotal = std::size_t(1) << 28;

// The deepest nesting of arrays and objects in JSON text, strings (and their escapes) skipped,
// without parsing; stops counting once past `limit` (then returns limit + 1). Text that is not
// valid JSON gets some count; its parse fails later.
std::size_t jsonNestingDepth(std::string_view text, std::size_t limit);

struct ImageDecoding {
  std::map<int, std::string> failures;  // image index -> why it has no pixels
  std::size_t pixelsLeft = kMaxImagePixelsTotal;
};

struct Document {
  json doc;               // the raw JSON, for what tinygltf leaves untyped (extensions)
  tinygltf::Model model;  // tinygltf's parse: buffers loaded, images decoded where possible
  ImageDecoding images;
};

// Reads and checks the file, then parses it with tinygltf. Notes (ignored optional extensions)
// are appended to `notes`. Throws LoadError.
Document readDocument(const std::string& path, std::vector<std::string>& notes);

}  // namespace linea::gltf
