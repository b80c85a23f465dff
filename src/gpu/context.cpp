// What every platform shares: the GL strings, the backend choice, and a stand-in for OSMesa
// where linea is built without it (Mesa 25 no longer ships OSMesa; EGL takes its place).
#include "gpu/context.h"

#include <cstdlib>

namespace linea::gpu {

namespace {

std::string glString(GLenum name) {
  const GLubyte* s = gl::GetString ? gl::GetString(name) : nullptr;
  return s ? reinterpret_cast<const char*>(s) : "unknown";
}

}  // namespace

std::string Context::renderer() const {
  return glString(GL_RENDERER);
}

std::string Context::glVersion() const {
  return glString(GL_VERSION);
}

std::string Context::description() const {
  return renderer() + " through " + platform();
}

bool Context::resetNotification() const {
  GLint strategy = 0;
  gl::GetIntegerv(GL_RESET_NOTIFICATION_STRATEGY, &strategy);
  return strategy == GL_LOSE_CONTEXT_ON_RESET;
}

bool haveOsmesa() {
#ifdef LINEA_HAVE_OSMESA
  return true;
#else
  return false;
#endif
}

std::string defaultBackend() {
  const char* env = std::getenv("LINEA_BACKEND");
  if (env && *env) {
    const std::string b = env;
    if (b != "osmesa" && b != "egl")
      throw BackendChoiceError("LINEA_BACKEND: expected osmesa or egl, got '" + b + "'");
    return b;
  }
  return haveOsmesa() ? "osmesa" : "egl";
}

std::optional<int> defaultEglDevice() {
  const char* env = std::getenv("LINEA_EGL_DEVICE");
  if (!env || !*env) return std::nullopt;
  char* end = nullptr;
  const long n = std::strtol(env, &end, 10);
  if (*end != '\0' || n < 0 || n > 1023)
    throw BackendChoiceError("LINEA_EGL_DEVICE: expected a device number, got '" +
                             std::string(env) + "'");
  return static_cast<int>(n);
}

#ifndef LINEA_HAVE_OSMESA
std::unique_ptr<Context> createOsmesaContext() {
  throw BackendChoiceError(
      "this linea was built without OSMesa (not found, or LINEA_OSMESA=OFF): use --backend egl");
}
#endif

std::unique_ptr<Context> createHeadlessContext(const std::string& backend,
                                               std::optional<int> device) {
  const std::string b = backend.empty() ? (device ? "egl" : defaultBackend()) : backend;
  if (b == "egl") return createEglContext(device ? device : defaultEglDevice());
  if (b == "osmesa") {
    if (device) throw BackendChoiceError("--device chooses an EGL device: it needs --backend egl");
    return createOsmesaContext();
  }
  throw BackendChoiceError("unknown backend '" + b + "' (egl or osmesa)");
}

}  // namespace linea::gpu
