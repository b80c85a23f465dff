// A GL 4.5 core context, whatever platform made it (OSMesa now; a window or EGL later).
// All rendering goes to framebuffer objects, so a headless context needs no real surface.
#pragma once

#include <memory>
#include <string>

#include "gpu/gl.h"

namespace linea::gpu {

class Context {
 public:
  virtual ~Context() = default;
  virtual void makeCurrent() = 0;
  // e.g. "OSMesa (llvmpipe (LLVM 15.0.6, 256 bits))": the platform and GL_RENDERER.
  virtual std::string platform() const = 0;
  std::string renderer() const;
  std::string glVersion() const;
};

// Headless OpenGL 4.5 core through OSMesa (Mesa's llvmpipe on the CPU); loads the gl:: table.
// Throws GpuError when OSMesa cannot give a 4.5 core context.
std::unique_ptr<Context> createOsmesaContext();

// Headless OpenGL 4.5 core through EGL with no surface: the GPU's EGL device where there is one
// (EGL_EXT_platform_device), else Mesa's surfaceless platform. Throws GpuError when neither
// gives a 4.5 core context.
std::unique_ptr<Context> createEglContext();

// "osmesa" or "egl" (--backend); throws GpuError for anything else.
std::unique_ptr<Context> createHeadlessContext(const std::string& backend);

}  // namespace linea::gpu
