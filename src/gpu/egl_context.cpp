// Headless EGL: a GPU's EGL device (NVIDIA's or Mesa's) with no surface at all, chosen by
// eglDeviceOrder (GPUs before Mesa's software device), or one the user names with --device;
// failing those, Mesa's surfaceless platform (a GPU's render node where Mesa finds one, else
// llvmpipe). Every pass draws into framebuffer objects, so no surface is needed
// (EGL_KHR_surfaceless_context).
#include "gpu/context.h"  // glcorearb.h first

#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <cstdio>
#include <string>
#include <vector>

namespace linea::gpu {

namespace {

template <typename F>
F eglProc(const char* name) {
  return reinterpret_cast<F>(eglGetProcAddress(name));
}

std::string eglString(const char* s) {
  return s ? s : "";
}

std::string eglErrorText() {
  char buf[32];
  std::snprintf(buf, sizeof buf, "EGL error 0x%04x", static_cast<unsigned>(eglGetError()));
  return buf;
}

std::string clientExtensions() {
  return eglString(eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS));
}

PFNEGLGETPLATFORMDISPLAYEXTPROC platformDisplayEntry() {
  auto getPlatformDisplay = eglProc<PFNEGLGETPLATFORMDISPLAYEXTPROC>("eglGetPlatformDisplayEXT");
  if (!getPlatformDisplay)
    throw GpuError("EGL: eglGetPlatformDisplayEXT is missing (EGL_EXT_platform_base)");
  return getPlatformDisplay;
}

// The EGL devices and what each says of itself, in EGL's order; none without
// EGL_EXT_device_enumeration (eglQueryDevicesEXT).
struct DeviceList {
  std::vector<EGLDeviceEXT> handles;
  std::vector<EglDeviceDesc> descs;
};

DeviceList listDevices() {
  DeviceList list;
  const std::string client = clientExtensions();
  if (!hasExtensionIn(client, "EGL_EXT_platform_device")) return list;
  auto queryDevices = eglProc<PFNEGLQUERYDEVICESEXTPROC>("eglQueryDevicesEXT");
  auto queryString = eglProc<PFNEGLQUERYDEVICESTRINGEXTPROC>("eglQueryDeviceStringEXT");
  EGLint count = 0;
  if (!queryDevices || !queryString || !queryDevices(0, nullptr, &count) || count <= 0) return list;
  list.handles.resize(static_cast<std::size_t>(count));
  if (!queryDevices(count, list.handles.data(), &count)) count = 0;
  list.handles.resize(static_cast<std::size_t>(count));
  for (EGLDeviceEXT dev : list.handles) {
    EglDeviceDesc d;
    d.extensions = eglString(queryString(dev, EGL_EXTENSIONS));
    if (hasExtensionIn(d.extensions, "EGL_EXT_device_drm"))
      d.drmFile = eglString(queryString(dev, EGL_DRM_DEVICE_FILE_EXT));
    if (hasExtensionIn(d.extensions, "EGL_EXT_device_drm_render_node"))
      d.renderNode = eglString(queryString(dev, EGL_DRM_RENDER_NODE_FILE_EXT));
    eglGetError();  // a string a device does not have is not an error of ours
    list.descs.push_back(std::move(d));
  }
  return list;
}

std::string deviceName(int index, const EglDeviceDesc& d) {
  const EglDeviceKind kind = eglDeviceKind(d);
  std::string where = kind == EglDeviceKind::Software ? "software"
                      : !d.renderNode.empty()         ? d.renderNode
                      : !d.drmFile.empty()            ? d.drmFile
                                                      : "no DRM node";
  return "EGL device " + std::to_string(index) + " (" + where + ")";
}

// The context attributes: 4.5 core, reset notification where the display offers it (EGL 1.5 or
// EGL_KHR_create_context name it for desktop GL; EGL_EXT_create_context_robustness says the
// driver can do it), the debug flag where KHR_debug output is wanted.
std::vector<EGLint> contextAttributes(EGLDisplay d, int eglMinor, bool robust) {
  const std::string ext = eglString(eglQueryString(d, EGL_EXTENSIONS));
  const bool khr = eglMinor >= 5 || hasExtensionIn(ext, "EGL_KHR_create_context");
  std::vector<EGLint> a = {EGL_CONTEXT_MAJOR_VERSION,       4,
                           EGL_CONTEXT_MINOR_VERSION,       5,
                           EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT};
  if (robust) {
    a.push_back(khr ? EGL_CONTEXT_OPENGL_RESET_NOTIFICATION_STRATEGY
                    : EGL_CONTEXT_OPENGL_RESET_NOTIFICATION_STRATEGY_EXT);
    a.push_back(EGL_LOSE_CONTEXT_ON_RESET);
  }
  if (glDebugWanted() && eglMinor >= 5) {
    a.push_back(EGL_CONTEXT_OPENGL_DEBUG);
    a.push_back(EGL_TRUE);
  } else if (glDebugWanted() && khr) {
    a.push_back(EGL_CONTEXT_FLAGS_KHR);
    a.push_back(EGL_CONTEXT_OPENGL_DEBUG_BIT_KHR);
  }
  a.push_back(EGL_NONE);
  return a;
}

// A display initialised with a current 4.5 core context on it, or the reason there is none
// (then nothing is left open).
struct Opened {
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;
  std::string problem;
  explicit operator bool() const { return context != EGL_NO_CONTEXT; }
};

Opened openDisplay(EGLDisplay d) {
  Opened o;
  if (d == EGL_NO_DISPLAY) {
    o.problem = "no display (" + eglErrorText() + ")";
    return o;
  }
  EGLint major = 0, minor = 0;
  if (!eglInitialize(d, &major, &minor)) {
    o.problem = "eglInitialize failed (" + eglErrorText() + ")";
    return o;
  }
  const std::string ext = eglString(eglQueryString(d, EGL_EXTENSIONS));
  if (!hasExtensionIn(ext, "EGL_KHR_surfaceless_context")) {
    o.problem = "no EGL_KHR_surfaceless_context";
  } else if (!eglBindAPI(EGL_OPENGL_API)) {
    o.problem = "no desktop OpenGL (eglBindAPI: " + eglErrorText() + ")";
  } else {
    const EGLint configAttribs[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
    EGLConfig config = nullptr;
    EGLint n = 0;
    eglChooseConfig(d, configAttribs, &config, 1, &n);
    const EGLConfig cfg = n > 0 ? config : EGL_NO_CONFIG_KHR;
    const int eglMinor = major > 1 ? 5 : minor;
    const bool canReset = eglMinor >= 5 || hasExtensionIn(ext, "EGL_KHR_create_context") ||
                          hasExtensionIn(ext, "EGL_EXT_create_context_robustness");
    // With reset notification first; a driver without it still renders, unprotected.
    for (const bool robust : {true, false}) {
      if (robust && !canReset) continue;
      const std::vector<EGLint> attribs = contextAttributes(d, eglMinor, robust);
      EGLContext c = eglCreateContext(d, cfg, EGL_NO_CONTEXT, attribs.data());
      if (c == EGL_NO_CONTEXT) {
        o.problem = "no OpenGL 4.5 core context (" + eglErrorText() + ")";
        continue;
      }
      if (!eglMakeCurrent(d, EGL_NO_SURFACE, EGL_NO_SURFACE, c)) {
        o.problem = "eglMakeCurrent failed (" + eglErrorText() + ")";
        eglDestroyContext(d, c);
        continue;
      }
      o.display = d;
      o.context = c;
      o.problem.clear();
      return o;
    }
  }
  eglTerminate(d);
  return o;
}

void closeDisplay(EGLDisplay d, EGLContext c) {
  eglMakeCurrent(d, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  eglDestroyContext(d, c);
  eglTerminate(d);
}

std::string currentGlString(GLenum name) {
  auto getString = eglProc<PFNGLGETSTRINGPROC>("glGetString");
  const GLubyte* s = getString ? getString(name) : nullptr;
  return s ? reinterpret_cast<const char*>(s) : "unknown";
}

class EglContext final : public Context {
 public:
  explicit EglContext(std::optional<int> requested) {
    auto getPlatformDisplay = platformDisplayEntry();
    const DeviceList devices = listDevices();
    if (requested && devices.descs.empty())
      throw BackendChoiceError("--device " + std::to_string(*requested) +
                               ": EGL lists no devices here (no EGL_EXT_device_enumeration)");
    std::string tried;
    auto note = [&](const std::string& what, const std::string& problem) {
      tried += (tried.empty() ? "" : "; ") + what + ": " + problem;
    };
    for (const int i : eglDeviceOrder(devices.descs, requested)) {
      const std::string name = deviceName(i, devices.descs[static_cast<std::size_t>(i)]);
      Opened o = openDisplay(getPlatformDisplay(
          EGL_PLATFORM_DEVICE_EXT, devices.handles[static_cast<std::size_t>(i)], nullptr));
      if (o) {
        take(o, name);
        break;
      }
      note(name, o.problem);
    }
    if (!requested && display_ == EGL_NO_DISPLAY) {
      if (hasExtensionIn(clientExtensions(), "EGL_MESA_platform_surfaceless")) {
        Opened o = openDisplay(
            getPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr));
        if (o)
          take(o, "EGL surfaceless");
        else
          note("EGL surfaceless", o.problem);
      } else {
        note("EGL surfaceless", "no EGL_MESA_platform_surfaceless");
      }
    }
    if (display_ == EGL_NO_DISPLAY)
      throw GpuError(std::string(requested ? "EGL: the device named by --device gives"
                                           : "EGL: no device or surfaceless display gives") +
                     " an OpenGL 4.5 core context (" + tried + ")");
    loadGlFunctions(
        [](const char* name) { return reinterpret_cast<void*>(eglGetProcAddress(name)); });
    warnIfSoftware();
  }
  ~EglContext() override { closeDisplay(display_, context_); }
  EglContext(const EglContext&) = delete;
  EglContext& operator=(const EglContext&) = delete;

  void makeCurrent() override {
    if (!eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_))
      throw GpuError("eglMakeCurrent failed");
  }
  std::string platform() const override { return platform_; }

 private:
  void take(const Opened& o, const std::string& name) {
    display_ = o.display;
    context_ = o.context;
    platform_ = name;
  }

  // The EGL backend is asked for to use a GPU: say so when it got the CPU. Once per process.
  void warnIfSoftware() const {
    static bool warned = false;
    if (warned || !softwareRenderer()) return;
    warned = true;
    std::fprintf(stderr,
                 "linea: warning: %s is a software rasteriser on the CPU, not a GPU (linea "
                 "render --list-devices shows the EGL devices)\n",
                 description().c_str());
  }

  EGLDisplay display_ = EGL_NO_DISPLAY;
  EGLContext context_ = EGL_NO_CONTEXT;
  std::string platform_;
};

}  // namespace

std::unique_ptr<Context> createEglContext(std::optional<int> device) {
  return std::make_unique<EglContext>(device);
}

std::vector<EglDeviceReport> probeEglDevices() {
  auto getPlatformDisplay = platformDisplayEntry();
  const DeviceList devices = listDevices();
  std::vector<EglDeviceReport> out;
  for (std::size_t i = 0; i < devices.descs.size(); ++i) {
    EglDeviceReport r;
    r.index = static_cast<int>(i);
    r.desc = devices.descs[i];
    Opened o =
        openDisplay(getPlatformDisplay(EGL_PLATFORM_DEVICE_EXT, devices.handles[i], nullptr));
    if (o) {
      r.works = true;
      r.renderer = currentGlString(GL_RENDERER);
      r.version = currentGlString(GL_VERSION);
      closeDisplay(o.display, o.context);
    } else {
      r.problem = o.problem;
    }
    out.push_back(std::move(r));
  }
  return out;
}

std::string eglDeviceListing(const std::vector<EglDeviceReport>& devices) {
  if (devices.empty())
    return "EGL lists no devices (no EGL_EXT_device_enumeration); linea's EGL backend uses "
           "Mesa's surfaceless platform\n";
  std::vector<EglDeviceDesc> descs;
  for (const EglDeviceReport& r : devices) descs.push_back(r.desc);
  int chosen = -1;
  for (const int i : eglDeviceOrder(descs, std::nullopt))
    if (devices[static_cast<std::size_t>(i)].works) {
      chosen = i;
      break;
    }
  std::string s;
  for (const EglDeviceReport& r : devices) {
    s += "device " + std::to_string(r.index) + ": " + eglDeviceKindName(eglDeviceKind(r.desc)) +
         (r.index == chosen ? "  [linea's choice without --device]" : "") + "\n";
    if (!r.desc.drmFile.empty()) s += "  DRM device:  " + r.desc.drmFile + "\n";
    if (!r.desc.renderNode.empty()) s += "  render node: " + r.desc.renderNode + "\n";
    s += "  extensions:  " + (r.desc.extensions.empty() ? "(none)" : r.desc.extensions) + "\n";
    if (r.works)
      s += "  OpenGL:      " + r.renderer + ", " + r.version +
           (isSoftwareRenderer(r.renderer) ? " (software)" : "") + "\n";
    else
      s += "  OpenGL:      none (" + r.problem + ")\n";
  }
  if (chosen < 0)
    s += "no device gives OpenGL 4.5 core: linea's EGL backend tries Mesa's surfaceless "
         "platform\n";
  return s;
}

}  // namespace linea::gpu
