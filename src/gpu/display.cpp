#include "gpu/display.h"

#include <algorithm>

#include <glm/gtc/type_ptr.hpp>

#include "gpu/shader.h"

#include <stb_easy_font.h>

namespace linea::gpu {

const char* debugViewName(DebugView v) {
  switch (v) {
    case DebugView::picture:
      return "picture";
    case DebugView::position:
      return "position";
    case DebugView::normal:
      return "normal";
    case DebugView::kd:
      return "kd (diffuse colour)";
    case DebugView::visibleFraction:
      return "visible fraction of the first light";
    case DebugView::diffuse:
      return "diffuse";
    case DebugView::specular:
      return "specular";
    case DebugView::occluderHeat:
      return "occluders tested per fragment";
    case DebugView::difference:
      return "difference analytic - points:N";
    case DebugView::count:
      break;
  }
  return "?";
}

DisplayPass::DisplayPass()
    : program_(buildProgram(
          {{GL_VERTEX_SHADER, "fullscreen.vert"}, {GL_FRAGMENT_SHADER, "display.frag"}})),
      vao_(VertexArray::create()) {}

void DisplayPass::draw(const FrameTextures& t, GLuint other, const DisplayParams& p, int width,
                       int height) {
  const GLuint prog = program_.get();
  gl::BindFramebuffer(GL_FRAMEBUFFER, 0);
  gl::Viewport(0, 0, width, height);
  gl::Disable(GL_DEPTH_TEST);
  gl::Disable(GL_BLEND);
  gl::UseProgram(prog);
  const GLuint inputs[9] = {t.ldr,   t.position, t.normal,
                            t.kd,    t.diffuse,  t.specular,
                            t.stats, t.beauty,   other ? other : t.beauty};
  for (GLuint i = 0; i < 9; ++i) gl::BindTextureUnit(i, inputs[i]);
  const glm::vec3 lo = p.bounds.empty() ? glm::vec3(0.0f) : p.bounds.lo;
  const glm::vec3 extent = p.bounds.empty() ? glm::vec3(1.0f) : p.bounds.extent();
  const glm::vec3 inv = 1.0f / glm::max(extent, glm::vec3(1e-20f));
  gl::ProgramUniform1i(prog, gl::GetUniformLocation(prog, "view"), int(p.view));
  gl::ProgramUniform1f(prog, gl::GetUniformLocation(prog, "exposure"), p.exposure);
  gl::ProgramUniform3fv(prog, gl::GetUniformLocation(prog, "boundsLo"), 1, glm::value_ptr(lo));
  gl::ProgramUniform3fv(prog, gl::GetUniformLocation(prog, "boundsInvExtent"), 1,
                        glm::value_ptr(inv));
  gl::ProgramUniform1f(prog, gl::GetUniformLocation(prog, "heatMax"), p.heatMax);
  gl::ProgramUniform1f(prog, gl::GetUniformLocation(prog, "differenceGain"), p.differenceGain);
  const glm::vec2 source =
      p.source.x > 0 && p.source.y > 0 ? glm::vec2(p.source) : glm::vec2(width, height);
  gl::ProgramUniform2f(prog, gl::GetUniformLocation(prog, "sourceScale"), source.x / float(width),
                       source.y / float(height));
  gl::BindVertexArray(vao_.get());
  gl::DrawArrays(GL_TRIANGLES, 0, 3);
}

std::vector<OverlayVertex> layoutOverlay(const std::vector<std::string>& lines, float scale,
                                         glm::vec2* panelSize) {
  constexpr float kMargin = 6.0f, kLine = 12.0f;  // stb_easy_font advances 12 units per line
  struct StbVertex {
    float x, y, z;
    unsigned char rgba[4];
  };
  static_assert(sizeof(StbVertex) == 16);
  std::vector<OverlayVertex> text;
  float widest = 0.0f;
  std::vector<StbVertex> quads;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    std::vector<char> buf(lines[i].begin(), lines[i].end());
    std::replace(buf.begin(), buf.end(), '\n', ' ');
    buf.push_back('\0');
    widest = std::max(widest, float(stb_easy_font_width(buf.data())));
    // About 270 bytes of quads per character at most (stb_easy_font's advice).
    quads.resize(buf.size() * 270 / sizeof(StbVertex) + 4);
    unsigned char white[4] = {255, 255, 255, 255};
    const int n = stb_easy_font_print(0.0f, kLine * float(i), buf.data(), white, quads.data(),
                                      int(quads.size() * sizeof(StbVertex)));
    for (int q = 0; q < n; ++q) {
      const StbVertex* v = &quads[std::size_t(q) * 4];
      for (int k : {0, 1, 2, 0, 2, 3})
        text.push_back({glm::vec2(kMargin + 4.0f * scale) + scale * glm::vec2(v[k].x, v[k].y),
                        glm::vec4(0.95f, 0.95f, 0.9f, 1.0f)});
    }
  }
  const glm::vec2 size =
      glm::vec2(widest, kLine * float(lines.size())) * scale + glm::vec2(8.0f * scale);
  if (panelSize) *panelSize = size;
  std::vector<OverlayVertex> out;
  if (lines.empty()) return out;
  const glm::vec2 a(kMargin), b = a + size;
  const glm::vec4 panel(0.0f, 0.0f, 0.0f, 0.6f);
  for (glm::vec2 p : {a, glm::vec2(b.x, a.y), b, a, b, glm::vec2(a.x, b.y)})
    out.push_back({p, panel});
  out.insert(out.end(), text.begin(), text.end());
  return out;
}

TextOverlay::TextOverlay()
    : program_(
          buildProgram({{GL_VERTEX_SHADER, "overlay.vert"}, {GL_FRAGMENT_SHADER, "overlay.frag"}})),
      vao_(VertexArray::create()) {
  const GLuint vao = vao_.get();
  gl::EnableVertexArrayAttrib(vao, 0);
  gl::VertexArrayAttribFormat(vao, 0, 2, GL_FLOAT, GL_FALSE, offsetof(OverlayVertex, pixel));
  gl::VertexArrayAttribBinding(vao, 0, 0);
  gl::EnableVertexArrayAttrib(vao, 1);
  gl::VertexArrayAttribFormat(vao, 1, 4, GL_FLOAT, GL_FALSE, offsetof(OverlayVertex, color));
  gl::VertexArrayAttribBinding(vao, 1, 0);
}

void TextOverlay::draw(const std::vector<std::string>& lines, float scale, int width, int height) {
  const std::vector<OverlayVertex> v = layoutOverlay(lines, scale);
  if (v.empty()) return;
  if (v.size() > capacity_) {
    capacity_ = std::max<std::size_t>(v.size() * 2, 4096);
    vertices_ = Buffer::create();
    gl::NamedBufferData(vertices_.get(), GLsizeiptr(capacity_ * sizeof(OverlayVertex)), nullptr,
                        GL_DYNAMIC_DRAW);
    gl::VertexArrayVertexBuffer(vao_.get(), 0, vertices_.get(), 0, sizeof(OverlayVertex));
  }
  gl::NamedBufferSubData(vertices_.get(), 0, GLsizeiptr(v.size() * sizeof(OverlayVertex)),
                         v.data());
  const GLuint prog = program_.get();
  gl::BindFramebuffer(GL_FRAMEBUFFER, 0);
  gl::Viewport(0, 0, width, height);
  gl::Enable(GL_BLEND);
  gl::BlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  gl::UseProgram(prog);
  gl::ProgramUniform2f(prog, gl::GetUniformLocation(prog, "windowSize"), float(width),
                       float(height));
  gl::BindVertexArray(vao_.get());
  gl::DrawArrays(GL_TRIANGLES, 0, GLsizei(v.size()));
  gl::Disable(GL_BLEND);
}

}  // namespace linea::gpu
