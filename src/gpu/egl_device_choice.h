// Which EGL device linea renders on: a pure function of what eglQueryDevicesEXT listed, so that
// the choice can be tested against the lists real drivers give (no EGL needed).
//
// Mesa lists its software device (llvmpipe; extension EGL_MESA_device_software) first and its
// GPUs (EGL_EXT_device_drm, usually with EGL_EXT_device_drm_render_node) after it; NVIDIA's
// driver lists its GPUs (EGL_NV_device_cuda and EGL_EXT_device_drm); with libglvnd both
// vendors' devices appear in one list. Taking the first device that works, as linea once did,
// measures llvmpipe on every AMD or Intel machine.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace linea::gpu {

// What EGL says about one device before any display is opened on it.
struct EglDeviceDesc {
  std::string extensions;  // eglQueryDeviceStringEXT(device, EGL_EXTENSIONS)
  std::string drmFile;     // EGL_DRM_DEVICE_FILE_EXT, e.g. /dev/dri/card0 ("" if none)
  std::string renderNode;  // EGL_DRM_RENDER_NODE_FILE_EXT, e.g. /dev/dri/renderD128
};

enum class EglDeviceKind {
  DrmRenderNode,  // a GPU with a render node: the best guess for rendering
  Drm,            // a DRM device without a render node (can be a display-only controller)
  Hardware,       // neither software nor DRM (e.g. an NVIDIA device with only EGL_NV_device_cuda)
  Software,       // EGL_MESA_device_software: llvmpipe on the CPU
};

EglDeviceKind eglDeviceKind(const EglDeviceDesc& device);
const char* eglDeviceKindName(EglDeviceKind kind);  // "GPU (DRM render node)", ..., "software"

// The device indices to try, best first: with `requested`, that device alone (GpuError naming
// the valid range when there is no such device); otherwise every device, DRM GPUs with a render
// node first, then other DRM devices, then other hardware, each group in the listed order, and
// the software devices last, so that llvmpipe is taken only when no GPU gives a context.
std::vector<int> eglDeviceOrder(const std::vector<EglDeviceDesc>& devices,
                                std::optional<int> requested);

// True for GL_RENDERER strings of CPU rasterisers: Mesa's llvmpipe and softpipe, its classic
// swrast, Google's SwiftShader, Microsoft's GDI and Basic Render drivers.
bool isSoftwareRenderer(const std::string& glRenderer);

// Whether a space-separated extension list names `name` exactly (not as a prefix).
bool hasExtensionIn(const std::string& list, const std::string& name);

}  // namespace linea::gpu
