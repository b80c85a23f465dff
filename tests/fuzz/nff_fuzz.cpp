// libFuzzer target for the NFF loader (tools/fuzz.sh). As gltf_fuzz.cpp: a SceneError is the
// answer to bad input; a crash, a sanitizer report, another exception or a non-finite vertex is
// a bug.
#include "fuzz/fuzz_support.h"
#include "scene/nff_loader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = linea::fuzz::scratchPath(".nff");
  linea::fuzz::writeScratch(path, data, size);
  try {
    linea::fuzz::checkScene(linea::loadNff(path));
  } catch (const linea::SceneError&) {
  }
  return 0;
}
