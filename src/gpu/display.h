// linea view's drawing on the window: the display pass (the picture or a debug view of the
// renderer's targets) and the text overlay (stb_easy_font quads). Both draw into the bound
// default framebuffer.
#pragma once

#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "gpu/renderer.h"

namespace linea::gpu {

// In the order display.frag numbers them.
enum class DebugView {
  picture,
  position,
  normal,
  kd,
  visibleFraction,  // of the first light's diffuse term
  diffuse,
  specular,
  occluderHeat,  // occluders tested per fragment, summed over lights
  difference,    // |analytic - points:N|, exposed, as heat
  count
};
const char* debugViewName(DebugView v);

struct DisplayParams {
  DebugView view = DebugView::picture;
  float exposure = 1.0f;
  Bounds bounds;                // position view: lo..hi to 0..1
  float heatMax = 64.0f;        // occluder view: the top of the scale
  float differenceGain = 8.0f;  // difference view: exposed radiance times this
  glm::ivec2 source{0};         // the renderer's image size (0: the window's)
};

class DisplayPass {
 public:
  DisplayPass();  // needs a current context
  // `other` is the difference view's second image (ignored by the other views).
  void draw(const FrameTextures& t, GLuint other, const DisplayParams& p, int width, int height);

 private:
  Program program_;
  VertexArray vao_;
};

// One vertex of the overlay's triangles, in window pixels from the top-left.
struct OverlayVertex {
  glm::vec2 pixel;
  glm::vec4 color;
};
static_assert(sizeof(OverlayVertex) == 24);

// The triangles of `lines` at (margin, margin) on a translucent dark panel that fits them,
// characters `scale` times stb_easy_font's size. CPU only (tested without GL).
std::vector<OverlayVertex> layoutOverlay(const std::vector<std::string>& lines, float scale,
                                         glm::vec2* panelSize = nullptr);

class TextOverlay {
 public:
  TextOverlay();  // needs a current context
  void draw(const std::vector<std::string>& lines, float scale, int width, int height);

 private:
  Program program_;
  VertexArray vao_;
  Buffer vertices_;
  std::size_t capacity_ = 0;  // vertices the buffer holds
};

}  // namespace linea::gpu
