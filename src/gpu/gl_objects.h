// RAII owners of GL object names: created by the constructor, deleted exactly once by the
// destructor, movable, not copyable. No hand-written teardown anywhere else.
#pragma once

#include <utility>

#include "gpu/gl.h"

namespace linea::gpu {

template <typename Traits>
class GlObject {
 public:
  GlObject() = default;
  explicit GlObject(GLenum target) : name_(Traits::create(target)) {}
  static GlObject create() { return GlObject(Traits::create(0), 0); }
  ~GlObject() { reset(); }
  GlObject(GlObject&& o) noexcept : name_(std::exchange(o.name_, 0)) {}
  GlObject& operator=(GlObject&& o) noexcept {
    if (this != &o) {
      reset();
      name_ = std::exchange(o.name_, 0);
    }
    return *this;
  }
  GlObject(const GlObject&) = delete;
  GlObject& operator=(const GlObject&) = delete;

  GLuint get() const { return name_; }
  explicit operator bool() const { return name_ != 0; }
  void reset() {
    if (name_) Traits::destroy(name_);
    name_ = 0;
  }

 private:
  GlObject(GLuint name, int) : name_(name) {}
  GLuint name_ = 0;
};

struct BufferTraits {
  static GLuint create(GLenum) {
    GLuint n = 0;
    gl::CreateBuffers(1, &n);
    return n;
  }
  static void destroy(GLuint n) { gl::DeleteBuffers(1, &n); }
};
struct TextureTraits {
  static GLuint create(GLenum target) {
    GLuint n = 0;
    gl::CreateTextures(target, 1, &n);
    return n;
  }
  static void destroy(GLuint n) { gl::DeleteTextures(1, &n); }
};
struct FramebufferTraits {
  static GLuint create(GLenum) {
    GLuint n = 0;
    gl::CreateFramebuffers(1, &n);
    return n;
  }
  static void destroy(GLuint n) { gl::DeleteFramebuffers(1, &n); }
};
struct VertexArrayTraits {
  static GLuint create(GLenum) {
    GLuint n = 0;
    gl::CreateVertexArrays(1, &n);
    return n;
  }
  static void destroy(GLuint n) { gl::DeleteVertexArrays(1, &n); }
};
struct QueryTraits {
  static GLuint create(GLenum target) {
    GLuint n = 0;
    gl::CreateQueries(target, 1, &n);
    return n;
  }
  static void destroy(GLuint n) { gl::DeleteQueries(1, &n); }
};
struct ProgramTraits {
  static GLuint create(GLenum) { return gl::CreateProgram(); }
  static void destroy(GLuint n) { gl::DeleteProgram(n); }
};
struct ShaderTraits {
  static GLuint create(GLenum stage) { return gl::CreateShader(stage); }
  static void destroy(GLuint n) { gl::DeleteShader(n); }
};

using Buffer = GlObject<BufferTraits>;            // Buffer::create()
using Texture = GlObject<TextureTraits>;          // Texture(GL_TEXTURE_2D)
using Framebuffer = GlObject<FramebufferTraits>;  // Framebuffer::create()
using VertexArray = GlObject<VertexArrayTraits>;  // VertexArray::create()
using Query = GlObject<QueryTraits>;              // Query(GL_TIME_ELAPSED)
using Program = GlObject<ProgramTraits>;          // Program::create()
using Shader = GlObject<ShaderTraits>;            // Shader(GL_FRAGMENT_SHADER)

}  // namespace linea::gpu
