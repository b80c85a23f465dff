// The C++ build of the per-fragment math in shaders/lib/ (DESIGN.md section 5): the very
// functions the GPU runs, compiled by the C++ compiler with GLM in float precision.
#pragma once

#include <glm/glm.hpp>

namespace linea::shared {
using namespace glm;

// The C++ half of the two-line prelude (the GLSL half is shaders/lib/prelude.glsl).
#define OUT(T) T&
#define INOUT(T) T&

#include "shaders/lib/types.glsl"

// The functions get internal linkage (each TU its own copy, as each shader has), so that the
// GLSL text needs no C++-only qualifiers.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
namespace {
// The order matters (each file uses the ones before it), so clang-format must not sort them.
// The C++ stand-ins for the lighting pass's storage buffers, which light_buffer.glsl reads
// through these accessors; set them with ShadowBufferBinding (below) for the current thread.
struct ShadowBuffers {
  const GpuLinearLight* linearLights = nullptr;
  const GpuOccluder* occluders = nullptr;
  const GpuCell* cells = nullptr;
  const GpuCellEntry* entries = nullptr;
  const GpuReceiverGroup* receiverGroups = nullptr;
};
thread_local ShadowBuffers boundShadowBuffers;
GpuLinearLight linearLightAt(int i) {
  return boundShadowBuffers.linearLights[i];
}
GpuOccluder occluderAt(int i) {
  return boundShadowBuffers.occluders[i];
}
GpuCell cellAt(int i) {
  return boundShadowBuffers.cells[i];
}
GpuCellEntry cellEntryAt(int i) {
  return boundShadowBuffers.entries[i];
}
GpuReceiverGroup receiverGroupAt(int i) {
  return boundShadowBuffers.receiverGroups[i];
}

// GLSL's `precise` (no reassociation or fusion) is what C++ does anyway.
#define precise
// clang-format off
#include "shaders/lib/safe_math.glsl"
#include "shaders/lib/chebyshev.glsl"
#include "shaders/lib/linear_light.glsl"
#include "shaders/lib/visibility.glsl"
#include "shaders/lib/light_buffer.glsl"
// clang-format on

// Binds buffers for the shared traversal functions on this thread while it lives.
class ShadowBufferBinding {
 public:
  explicit ShadowBufferBinding(const ShadowBuffers& b) : previous_(boundShadowBuffers) {
    boundShadowBuffers = b;
  }
  ~ShadowBufferBinding() { boundShadowBuffers = previous_; }
  ShadowBufferBinding(const ShadowBufferBinding&) = delete;
  ShadowBufferBinding& operator=(const ShadowBufferBinding&) = delete;

 private:
  ShadowBuffers previous_;
};
}  // namespace
#pragma GCC diagnostic pop

#undef precise
#undef OUT
#undef INOUT
}  // namespace linea::shared
