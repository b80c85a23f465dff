// libFuzzer target for the glTF loader (tools/fuzz.sh builds it with ASan and UBSan). The input
// is written to a file, as .glb when it starts with the GLB magic and .gltf otherwise, and
// loaded; a SceneError is the expected answer to bad input, anything else (a crash, a sanitizer
// report, another exception, a NaN that reaches the scene) is a bug.
#include "fuzz/fuzz_support.h"
#include "scene/gltf_loader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const bool glb =
      size >= 4 && data[0] == 'g' && data[1] == 'l' && data[2] == 'T' && data[3] == 'F';
  static const std::string gltfPath = linea::fuzz::scratchPath(".gltf");
  static const std::string glbPath = linea::fuzz::scratchPath(".glb");
  const std::string& path = glb ? glbPath : gltfPath;
  linea::fuzz::writeScratch(path, data, size);
  try {
    linea::fuzz::checkScene(linea::loadGltf(path));
  } catch (const linea::SceneError&) {
  }
  return 0;
}
