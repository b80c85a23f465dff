// The headless context of every GPU test: the backend LINEA_BACKEND names (osmesa by default,
// egl in a linea built without OSMesa), as for the linea binary that the CLI and golden tests
// run. `LINEA_BACKEND=egl ctest` thus runs the whole suite, the GPU-against-C++ math and the
// goldens included, on the EGL device linea chooses: a real GPU driver where there is one.
#pragma once

#include <memory>

#include "gpu/context.h"

namespace linea::gpu {

inline std::unique_ptr<Context> createTestContext() {
  return createHeadlessContext(defaultBackend());
}

}  // namespace linea::gpu
