#include "gpu/gl.h"

#include <cstdio>

namespace linea::gpu {

namespace gl {
#define LINEA_GL_DEFINE(type, name) type name = nullptr;
LINEA_GL_FUNCTIONS(LINEA_GL_DEFINE)
#undef LINEA_GL_DEFINE
}  // namespace gl

void loadGlFunctions(GlProcLoader loader) {
  std::string missing;
#define LINEA_GL_LOAD(type, name)                        \
  gl::name = reinterpret_cast<type>(loader("gl" #name)); \
  if (!gl::name) missing += (missing.empty() ? "gl" : ", gl") + std::string(#name);
  LINEA_GL_FUNCTIONS(LINEA_GL_LOAD)
#undef LINEA_GL_LOAD
  if (!missing.empty()) throw GpuError("OpenGL 4.5 entry points missing: " + missing);
}

void checkGlError(const char* what) {
  const GLenum e = gl::GetError();
  if (e == GL_NO_ERROR) return;
  char buf[32];
  std::snprintf(buf, sizeof buf, "0x%04x", e);
  throw GpuError(std::string(what) + ": GL error " + buf);
}

}  // namespace linea::gpu
