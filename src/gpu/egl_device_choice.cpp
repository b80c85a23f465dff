#include "gpu/egl_device_choice.h"

#include <algorithm>
#include <array>
#include <cctype>

#include "gpu/gl.h"  // GpuError

namespace linea::gpu {

bool hasExtensionIn(const std::string& list, const std::string& name) {
  if (name.empty()) return false;
  for (std::size_t at = list.find(name); at != std::string::npos; at = list.find(name, at + 1)) {
    const bool startsWord = at == 0 || list[at - 1] == ' ';
    const std::size_t end = at + name.size();
    const bool endsWord = end == list.size() || list[end] == ' ';
    if (startsWord && endsWord) return true;
  }
  return false;
}

EglDeviceKind eglDeviceKind(const EglDeviceDesc& d) {
  // Software first: a software device that also claims DRM (Mesa's kms_swrast) is still the CPU.
  if (hasExtensionIn(d.extensions, "EGL_MESA_device_software")) return EglDeviceKind::Software;
  // A render node is what a GPU renders through; a DRM device without one may only scan out.
  if (hasExtensionIn(d.extensions, "EGL_EXT_device_drm"))
    return d.renderNode.empty() ? EglDeviceKind::Drm : EglDeviceKind::DrmRenderNode;
  return EglDeviceKind::Hardware;
}

const char* eglDeviceKindName(EglDeviceKind kind) {
  switch (kind) {
    case EglDeviceKind::DrmRenderNode:
      return "GPU (DRM render node)";
    case EglDeviceKind::Drm:
      return "DRM device without a render node";
    case EglDeviceKind::Hardware:
      return "hardware device (no DRM)";
    case EglDeviceKind::Software:
      return "software (EGL_MESA_device_software)";
  }
  return "unknown";
}

std::vector<int> eglDeviceOrder(const std::vector<EglDeviceDesc>& devices,
                                std::optional<int> requested) {
  const int n = static_cast<int>(devices.size());
  if (requested) {
    if (*requested < 0 || *requested >= n)
      throw BackendChoiceError("--device " + std::to_string(*requested) + ": " +
                               (n == 0 ? std::string("EGL lists no devices on this machine")
                                       : "EGL lists " + std::to_string(n) +
                                             " device(s), numbered 0 to " + std::to_string(n - 1)) +
                               " (linea render --list-devices shows them)");
    return {*requested};
  }
  // The enum's order is the preference; a stable sort keeps the listed order within a kind.
  std::vector<int> order(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) order[static_cast<std::size_t>(i)] = i;
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return eglDeviceKind(devices[static_cast<std::size_t>(a)]) <
           eglDeviceKind(devices[static_cast<std::size_t>(b)]);
  });
  return order;
}

bool isSoftwareRenderer(const std::string& glRenderer) {
  std::string r = glRenderer;
  std::transform(r.begin(), r.end(), r.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  static constexpr std::array<const char*, 7> kSoftware = {
      "llvmpipe", "softpipe",    "software rasterizer",   "swiftshader",
      "swrast",   "gdi generic", "microsoft basic render"};
  return std::any_of(kSoftware.begin(), kSoftware.end(),
                     [&](const char* s) { return r.find(s) != std::string::npos; });
}

}  // namespace linea::gpu
