#include "gpu/gl.h"

#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace linea::gpu {

namespace gl {
#define LINEA_GL_DEFINE(type, name) type name = nullptr;
LINEA_GL_FUNCTIONS(LINEA_GL_DEFINE)
LINEA_GL_DIAGNOSTIC_FUNCTIONS(LINEA_GL_DEFINE)
#undef LINEA_GL_DEFINE
}  // namespace gl

namespace {

GlLimits limits;
PFNGLBINDBUFFERBASEPROC driverBindBufferBase = nullptr;

// gl::BindBufferBase as the renderer sees it: the driver's, after the size check.
void APIENTRY checkedBindBufferBase(GLenum target, GLuint index, GLuint buffer) {
  if (target == GL_SHADER_STORAGE_BUFFER && buffer != 0)
    checkStorageBufferBinding(index, buffer, limits.maxShaderStorageBlockSize);
  driverBindBufferBase(target, index, buffer);
}

const char* resetName(GLenum status) {
  switch (status) {
    case GL_GUILTY_CONTEXT_RESET:
      return "GL_GUILTY_CONTEXT_RESET: linea's own work caused it";
    case GL_INNOCENT_CONTEXT_RESET:
      return "GL_INNOCENT_CONTEXT_RESET: another program's work caused it";
    default:
      return "GL_UNKNOWN_CONTEXT_RESET";
  }
}

[[noreturn]] void throwDeviceLost(const char* what, const char* status) {
  throw DeviceLostError(std::string(what) + ": the GPU was reset and this context is lost (" +
                        status +
                        "); a frame that runs for seconds trips the driver's watchdog: a "
                        "smaller --size or fewer lights take less time per frame");
}

GlDebugSink debugSink = nullptr;
int debugMessagesPrinted = 0;

const char* debugTypeName(GLenum type) {
  switch (type) {
    case GL_DEBUG_TYPE_ERROR:
      return "error";
    case GL_DEBUG_TYPE_DEPRECATED_BEHAVIOR:
      return "deprecated";
    case GL_DEBUG_TYPE_UNDEFINED_BEHAVIOR:
      return "undefined behaviour";
    case GL_DEBUG_TYPE_PORTABILITY:
      return "portability";
    case GL_DEBUG_TYPE_PERFORMANCE:
      return "performance";
    default:
      return "other";
  }
}

const char* debugSeverityName(GLenum severity) {
  switch (severity) {
    case GL_DEBUG_SEVERITY_HIGH:
      return "high";
    case GL_DEBUG_SEVERITY_MEDIUM:
      return "medium";
    default:
      return "low";
  }
}

void APIENTRY onDebugMessage(GLenum, GLenum type, GLuint id, GLenum severity, GLsizei length,
                             const GLchar* message, const void*) {
  const std::string text =
      std::string(debugTypeName(type)) + ", " + debugSeverityName(severity) + ", id " +
      std::to_string(id) + ": " +
      (length >= 0 ? std::string(message, static_cast<std::size_t>(length)) : std::string(message));
  if (debugSink) {
    debugSink(text);
    return;
  }
  // A driver can repeat one warning every draw: keep stderr readable.
  constexpr int kMaxPrinted = 50;
  if (debugMessagesPrinted < kMaxPrinted)
    std::fprintf(stderr, "linea: GL debug: %s\n", text.c_str());
  else if (debugMessagesPrinted == kMaxPrinted)
    std::fprintf(stderr, "linea: GL debug: further messages are not shown\n");
  ++debugMessagesPrinted;
}

}  // namespace

void loadGlFunctions(GlProcLoader loader) {
  std::string missing;
#define LINEA_GL_LOAD(type, name)                        \
  gl::name = reinterpret_cast<type>(loader("gl" #name)); \
  if (!gl::name) missing += (missing.empty() ? "gl" : ", gl") + std::string(#name);
  LINEA_GL_FUNCTIONS(LINEA_GL_LOAD)
  LINEA_GL_DIAGNOSTIC_FUNCTIONS(LINEA_GL_LOAD)
#undef LINEA_GL_LOAD
  if (!missing.empty()) throw GpuError("OpenGL 4.5 entry points missing: " + missing);

  limits = GlLimits{};
  gl::GetInteger64v(GL_MAX_SHADER_STORAGE_BLOCK_SIZE, &limits.maxShaderStorageBlockSize);
  gl::GetIntegerv(GL_MAX_COMBINED_SHADER_OUTPUT_RESOURCES,
                  &limits.maxCombinedShaderOutputResources);
  gl::GetIntegerv(GL_MAX_TEXTURE_SIZE, &limits.maxTextureSize);
  driverBindBufferBase = gl::BindBufferBase;
  gl::BindBufferBase = checkedBindBufferBase;
  if (glDebugWanted()) enableGlDebugOutput();
  checkGlError("reading the GL limits");
}

void checkDeviceReset(const char* what) {
  if (!gl::GetGraphicsResetStatus) return;
  const GLenum status = gl::GetGraphicsResetStatus();
  if (status != GL_NO_ERROR) throwDeviceLost(what, resetName(status));
}

void checkGlError(const char* what) {
  checkDeviceReset(what);
  const GLenum e = gl::GetError();
  if (e == GL_NO_ERROR) return;
  if (e == GL_CONTEXT_LOST) throwDeviceLost(what, "GL_CONTEXT_LOST");
  char buf[32];
  std::snprintf(buf, sizeof buf, "0x%04x", e);
  throw GpuError(std::string(what) + ": GL error " + buf);
}

const GlLimits& glLimits() {
  return limits;
}

void checkStorageBufferBinding(GLuint index, GLuint buffer, GLint64 limit) {
  GLint64 size = 0;
  gl::GetNamedBufferParameteri64v(buffer, GL_BUFFER_SIZE, &size);
  if (limit > 0 && size > limit)
    throw GpuError("a shader storage buffer of " + std::to_string(size) + " bytes (binding " +
                   std::to_string(index) + ") is larger than this GL's limit of " +
                   std::to_string(limit) + " bytes (GL_MAX_SHADER_STORAGE_BLOCK_SIZE)");
}

bool glDebugWanted() {
  const char* env = std::getenv("LINEA_GL_DEBUG");
  if (env && *env) return std::strcmp(env, "0") != 0;
#ifdef LINEA_GL_DEBUG_DEFAULT
  return true;
#else
  return false;
#endif
}

void enableGlDebugOutput(GlDebugSink sink) {
  debugSink = sink;
  debugMessagesPrinted = 0;
  gl::Enable(GL_DEBUG_OUTPUT);
  gl::Enable(GL_DEBUG_OUTPUT_SYNCHRONOUS);
  gl::DebugMessageCallback(onDebugMessage, nullptr);
  gl::DebugMessageControl(GL_DONT_CARE, GL_DONT_CARE, GL_DONT_CARE, 0, nullptr, GL_TRUE);
  gl::DebugMessageControl(GL_DONT_CARE, GL_DONT_CARE, GL_DEBUG_SEVERITY_NOTIFICATION, 0, nullptr,
                          GL_FALSE);
}

void disableGlDebugOutput() {
  gl::DebugMessageCallback(nullptr, nullptr);
  gl::Disable(GL_DEBUG_OUTPUT_SYNCHRONOUS);
  gl::Disable(GL_DEBUG_OUTPUT);
  debugSink = nullptr;
}

}  // namespace linea::gpu
