// OSMesa as just another platform: a GL 4.5 core profile context rendering into a tiny client
// buffer that is never read (every pass draws into framebuffer objects). Built only where OSMesa
// is installed (LINEA_HAVE_OSMESA); context.cpp stands in for it elsewhere. OSMesa has no
// robustness or debug attributes: llvmpipe runs on the CPU and is never reset, and KHR_debug
// output works without a debug context in Mesa.
#include "gpu/context.h"  // glcorearb.h first: Mesa's GL/gl.h would hide its 1.1 typedefs

// osmesa.h pulls in the legacy GL/gl.h; glcorearb.h already declared everything it needs.
#define __gl_h_
#ifndef GLAPIENTRY
#define GLAPIENTRY APIENTRY
#endif
#include <GL/osmesa.h>

#include <vector>

namespace linea::gpu {

namespace {

class OsmesaContext final : public Context {
 public:
  OsmesaContext() : buffer_(kSize * kSize * 4) {
    const int attribs[] = {OSMESA_FORMAT,
                           OSMESA_RGBA,
                           OSMESA_DEPTH_BITS,
                           0,
                           OSMESA_STENCIL_BITS,
                           0,
                           OSMESA_ACCUM_BITS,
                           0,
                           OSMESA_PROFILE,
                           OSMESA_CORE_PROFILE,
                           OSMESA_CONTEXT_MAJOR_VERSION,
                           4,
                           OSMESA_CONTEXT_MINOR_VERSION,
                           5,
                           0};
    ctx_ = OSMesaCreateContextAttribs(attribs, nullptr);
    if (!ctx_) throw GpuError("OSMesa could not create an OpenGL 4.5 core context");
    makeCurrent();
    loadGlFunctions(
        [](const char* name) { return reinterpret_cast<void*>(OSMesaGetProcAddress(name)); });
  }
  ~OsmesaContext() override { OSMesaDestroyContext(ctx_); }
  OsmesaContext(const OsmesaContext&) = delete;
  OsmesaContext& operator=(const OsmesaContext&) = delete;

  void makeCurrent() override {
    if (!OSMesaMakeCurrent(ctx_, buffer_.data(), GL_UNSIGNED_BYTE, kSize, kSize))
      throw GpuError("OSMesaMakeCurrent failed");
  }
  std::string platform() const override { return "OSMesa"; }

 private:
  static constexpr int kSize = 4;
  std::vector<unsigned char> buffer_;
  OSMesaContext ctx_ = nullptr;
};

}  // namespace

std::unique_ptr<Context> createOsmesaContext() {
  return std::make_unique<OsmesaContext>();
}

}  // namespace linea::gpu
