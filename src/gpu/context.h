// A GL 4.5 core context, whatever platform made it: OSMesa, headless EGL (a GPU's EGL device or
// Mesa's surfaceless platform) or a GLFW window. All rendering goes to framebuffer objects, so
// a headless context needs no real surface.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "gpu/egl_device_choice.h"
#include "gpu/gl.h"

namespace linea::gpu {

class Context {
 public:
  virtual ~Context() = default;
  virtual void makeCurrent() = 0;
  // How the context was made: "OSMesa", "EGL device 1 (/dev/dri/renderD128)", "EGL
  // surfaceless", "GLFW 3.3.8 (X11)".
  virtual std::string platform() const = 0;
  std::string renderer() const;   // GL_RENDERER, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)"
  std::string glVersion() const;  // GL_VERSION
  // "llvmpipe (LLVM 15.0.6, 256 bits) through OSMesa": what renders, for messages.
  std::string description() const;
  bool softwareRenderer() const { return isSoftwareRenderer(renderer()); }
  // Whether the driver tells this context about GPU resets (GL_LOSE_CONTEXT_ON_RESET, from
  // ARB/KHR_robustness): checkGlError then reports a lost device as DeviceLostError.
  bool resetNotification() const;
};

// Whether this linea was built with OSMesa (CMake option LINEA_OSMESA, on where it is found).
bool haveOsmesa();

// The backend used where --backend is not given: $LINEA_BACKEND where it is set (osmesa or egl;
// BackendChoiceError for anything else), else osmesa where this linea has it, else egl.
std::string defaultBackend();

// Headless OpenGL 4.5 core through OSMesa (Mesa's llvmpipe on the CPU); loads the gl:: table.
// Throws GpuError when OSMesa cannot give a 4.5 core context, BackendChoiceError when linea
// was built without it.
std::unique_ptr<Context> createOsmesaContext();

// Headless OpenGL 4.5 core through EGL with no surface. Without `device`: the EGL devices in
// eglDeviceOrder's order (GPUs first, Mesa's software device last), then Mesa's surfaceless
// platform. With `device`: that EGL device alone. The context asks for reset notification where
// EGL offers it. Throws GpuError saying what each candidate answered when none gives 4.5 core.
std::unique_ptr<Context> createEglContext(std::optional<int> device = {});

// The EGL device where --device is not given: $LINEA_EGL_DEVICE where set (a number;
// BackendChoiceError otherwise), else none (eglDeviceOrder's choice).
std::optional<int> defaultEglDevice();

// "osmesa", "egl" or "" (defaultBackend()). A device implies egl (BackendChoiceError with
// osmesa); egl without one takes defaultEglDevice().
std::unique_ptr<Context> createHeadlessContext(const std::string& backend,
                                               std::optional<int> device = {});

// One EGL device as --list-devices shows it: what EGL lists, and what a context on it gives.
struct EglDeviceReport {
  int index = 0;
  EglDeviceDesc desc;
  bool works = false;    // gives an OpenGL 4.5 core context
  std::string renderer;  // GL_RENDERER where it works
  std::string version;   // GL_VERSION where it works
  std::string problem;   // why not, where it does not
};
// Opens a context on each EGL device in turn (none stays open). Empty where EGL has no
// EGL_EXT_device_enumeration; GpuError where EGL itself is missing.
std::vector<EglDeviceReport> probeEglDevices();
// The text of --list-devices: one block per device, and which one linea takes without --device.
std::string eglDeviceListing(const std::vector<EglDeviceReport>& devices);

}  // namespace linea::gpu
