// Headless EGL as a second platform: on a machine with a GPU, the GPU's EGL device (NVIDIA's
// or Mesa's) with no surface at all; elsewhere Mesa's surfaceless platform (llvmpipe). Every
// pass draws into framebuffer objects, so no surface is needed (EGL_KHR_surfaceless_context).
#include "gpu/context.h"  // glcorearb.h first

#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <string>
#include <vector>

namespace linea::gpu {

namespace {

template <typename F>
F eglProc(const char* name) {
  return reinterpret_cast<F>(eglGetProcAddress(name));
}

bool hasExtension(const char* list, const char* name) {
  if (!list) return false;
  const std::string all = std::string(" ") + list + " ";
  return all.find(std::string(" ") + name + " ") != std::string::npos;
}

class EglContext final : public Context {
 public:
  EglContext() {
    const char* clientExtensions = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    auto getPlatformDisplay = eglProc<PFNEGLGETPLATFORMDISPLAYEXTPROC>("eglGetPlatformDisplayEXT");
    if (!getPlatformDisplay)
      throw GpuError("EGL: eglGetPlatformDisplayEXT is missing (EGL_EXT_platform_base)");
    // A GPU first: the first EGL device that gives a display.
    if (hasExtension(clientExtensions, "EGL_EXT_platform_device")) {
      auto queryDevices = eglProc<PFNEGLQUERYDEVICESEXTPROC>("eglQueryDevicesEXT");
      EGLDeviceEXT devices[16];
      EGLint count = 0;
      if (queryDevices && queryDevices(16, devices, &count))
        for (EGLint i = 0; i < count && display_ == EGL_NO_DISPLAY; ++i) {
          EGLDisplay d = getPlatformDisplay(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr);
          if (tryDisplay(d)) platform_ = "EGL device " + std::to_string(i);
        }
    }
    if (display_ == EGL_NO_DISPLAY &&
        hasExtension(clientExtensions, "EGL_MESA_platform_surfaceless")) {
      EGLDisplay d =
          getPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
      if (tryDisplay(d)) platform_ = "EGL surfaceless";
    }
    if (display_ == EGL_NO_DISPLAY)
      throw GpuError("EGL: no device or surfaceless display gives an OpenGL 4.5 core context");
    loadGlFunctions(
        [](const char* name) { return reinterpret_cast<void*>(eglGetProcAddress(name)); });
  }
  ~EglContext() override {
    eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    eglDestroyContext(display_, context_);
    eglTerminate(display_);
  }
  EglContext(const EglContext&) = delete;
  EglContext& operator=(const EglContext&) = delete;

  void makeCurrent() override {
    if (!eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_))
      throw GpuError("eglMakeCurrent failed");
  }
  std::string platform() const override { return platform_; }

 private:
  // Initialises d and makes a current 4.5 core context on it; on failure leaves nothing open.
  bool tryDisplay(EGLDisplay d) {
    if (d == EGL_NO_DISPLAY) return false;
    EGLint major = 0, minor = 0;
    if (!eglInitialize(d, &major, &minor)) return false;
    if (!hasExtension(eglQueryString(d, EGL_EXTENSIONS), "EGL_KHR_surfaceless_context") ||
        !eglBindAPI(EGL_OPENGL_API)) {
      eglTerminate(d);
      return false;
    }
    const EGLint configAttribs[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
    EGLConfig config = nullptr;
    EGLint n = 0;
    eglChooseConfig(d, configAttribs, &config, 1, &n);
    const EGLint contextAttribs[] = {EGL_CONTEXT_MAJOR_VERSION,
                                     4,
                                     EGL_CONTEXT_MINOR_VERSION,
                                     5,
                                     EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                     EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                     EGL_NONE};
    EGLContext c =
        eglCreateContext(d, n > 0 ? config : EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT, contextAttribs);
    if (c == EGL_NO_CONTEXT || !eglMakeCurrent(d, EGL_NO_SURFACE, EGL_NO_SURFACE, c)) {
      if (c != EGL_NO_CONTEXT) eglDestroyContext(d, c);
      eglTerminate(d);
      return false;
    }
    display_ = d;
    context_ = c;
    return true;
  }

  EGLDisplay display_ = EGL_NO_DISPLAY;
  EGLContext context_ = EGL_NO_CONTEXT;
  std::string platform_;
};

}  // namespace

std::unique_ptr<Context> createEglContext() {
  return std::make_unique<EglContext>();
}

std::unique_ptr<Context> createHeadlessContext(const std::string& backend) {
  if (backend == "egl") return createEglContext();
  if (backend == "osmesa") return createOsmesaContext();
  throw GpuError("unknown backend '" + backend + "' (egl or osmesa)");
}

}  // namespace linea::gpu
