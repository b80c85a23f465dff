// The OpenGL 4.5 core entry points linea uses, loaded at run time through the context's
// getProcAddress (OSMesa, GLFW or EGL), so that no GL library is linked by name and two
// platforms can live in one binary. Call them as gl::CreateShader(...), never glCreateShader.
#pragma once

#include <stdexcept>
#include <string>

#include <GL/glcorearb.h>

// X-macro: type, name (without the gl prefix).
#define LINEA_GL_FUNCTIONS(X)                                          \
  X(PFNGLGETSTRINGPROC, GetString)                                     \
  X(PFNGLGETINTEGERVPROC, GetIntegerv)                                 \
  X(PFNGLGETERRORPROC, GetError)                                       \
  X(PFNGLENABLEPROC, Enable)                                           \
  X(PFNGLBLENDFUNCPROC, BlendFunc)                                     \
  X(PFNGLDISABLEPROC, Disable)                                         \
  X(PFNGLVIEWPORTPROC, Viewport)                                       \
  X(PFNGLSCISSORPROC, Scissor)                                         \
  X(PFNGLDEPTHFUNCPROC, DepthFunc)                                     \
  X(PFNGLDEPTHMASKPROC, DepthMask)                                     \
  X(PFNGLCULLFACEPROC, CullFace)                                       \
  X(PFNGLFRONTFACEPROC, FrontFace)                                     \
  X(PFNGLFINISHPROC, Finish)                                           \
  X(PFNGLFLUSHPROC, Flush)                                             \
  X(PFNGLPIXELSTOREIPROC, PixelStorei)                                 \
  X(PFNGLREADPIXELSPROC, ReadPixels)                                   \
  X(PFNGLDRAWARRAYSPROC, DrawArrays)                                   \
  X(PFNGLDRAWELEMENTSPROC, DrawElements)                               \
  X(PFNGLCREATESHADERPROC, CreateShader)                               \
  X(PFNGLSHADERSOURCEPROC, ShaderSource)                               \
  X(PFNGLCOMPILESHADERPROC, CompileShader)                             \
  X(PFNGLGETSHADERIVPROC, GetShaderiv)                                 \
  X(PFNGLGETSHADERINFOLOGPROC, GetShaderInfoLog)                       \
  X(PFNGLDELETESHADERPROC, DeleteShader)                               \
  X(PFNGLCREATEPROGRAMPROC, CreateProgram)                             \
  X(PFNGLATTACHSHADERPROC, AttachShader)                               \
  X(PFNGLLINKPROGRAMPROC, LinkProgram)                                 \
  X(PFNGLGETPROGRAMIVPROC, GetProgramiv)                               \
  X(PFNGLGETPROGRAMINFOLOGPROC, GetProgramInfoLog)                     \
  X(PFNGLDELETEPROGRAMPROC, DeleteProgram)                             \
  X(PFNGLUSEPROGRAMPROC, UseProgram)                                   \
  X(PFNGLGETUNIFORMLOCATIONPROC, GetUniformLocation)                   \
  X(PFNGLPROGRAMUNIFORM1IPROC, ProgramUniform1i)                       \
  X(PFNGLPROGRAMUNIFORM1FPROC, ProgramUniform1f)                       \
  X(PFNGLPROGRAMUNIFORM2FPROC, ProgramUniform2f)                       \
  X(PFNGLPROGRAMUNIFORM3FVPROC, ProgramUniform3fv)                     \
  X(PFNGLPROGRAMUNIFORM4FVPROC, ProgramUniform4fv)                     \
  X(PFNGLPROGRAMUNIFORMMATRIX4FVPROC, ProgramUniformMatrix4fv)         \
  X(PFNGLCREATEBUFFERSPROC, CreateBuffers)                             \
  X(PFNGLDELETEBUFFERSPROC, DeleteBuffers)                             \
  X(PFNGLNAMEDBUFFERSTORAGEPROC, NamedBufferStorage)                   \
  X(PFNGLNAMEDBUFFERDATAPROC, NamedBufferData)                         \
  X(PFNGLNAMEDBUFFERSUBDATAPROC, NamedBufferSubData)                   \
  X(PFNGLGETNAMEDBUFFERSUBDATAPROC, GetNamedBufferSubData)             \
  X(PFNGLBINDBUFFERBASEPROC, BindBufferBase)                           \
  X(PFNGLCREATEVERTEXARRAYSPROC, CreateVertexArrays)                   \
  X(PFNGLDELETEVERTEXARRAYSPROC, DeleteVertexArrays)                   \
  X(PFNGLBINDVERTEXARRAYPROC, BindVertexArray)                         \
  X(PFNGLVERTEXARRAYVERTEXBUFFERPROC, VertexArrayVertexBuffer)         \
  X(PFNGLVERTEXARRAYELEMENTBUFFERPROC, VertexArrayElementBuffer)       \
  X(PFNGLENABLEVERTEXARRAYATTRIBPROC, EnableVertexArrayAttrib)         \
  X(PFNGLVERTEXARRAYATTRIBFORMATPROC, VertexArrayAttribFormat)         \
  X(PFNGLVERTEXARRAYATTRIBBINDINGPROC, VertexArrayAttribBinding)       \
  X(PFNGLCREATETEXTURESPROC, CreateTextures)                           \
  X(PFNGLDELETETEXTURESPROC, DeleteTextures)                           \
  X(PFNGLTEXTURESTORAGE1DPROC, TextureStorage1D)                       \
  X(PFNGLTEXTURESTORAGE2DPROC, TextureStorage2D)                       \
  X(PFNGLTEXTURESUBIMAGE1DPROC, TextureSubImage1D)                     \
  X(PFNGLTEXTURESUBIMAGE2DPROC, TextureSubImage2D)                     \
  X(PFNGLTEXTUREPARAMETERIPROC, TextureParameteri)                     \
  X(PFNGLGENERATETEXTUREMIPMAPPROC, GenerateTextureMipmap)             \
  X(PFNGLBINDTEXTUREUNITPROC, BindTextureUnit)                         \
  X(PFNGLCREATEFRAMEBUFFERSPROC, CreateFramebuffers)                   \
  X(PFNGLDELETEFRAMEBUFFERSPROC, DeleteFramebuffers)                   \
  X(PFNGLNAMEDFRAMEBUFFERTEXTUREPROC, NamedFramebufferTexture)         \
  X(PFNGLNAMEDFRAMEBUFFERDRAWBUFFERSPROC, NamedFramebufferDrawBuffers) \
  X(PFNGLNAMEDFRAMEBUFFERREADBUFFERPROC, NamedFramebufferReadBuffer)   \
  X(PFNGLCHECKNAMEDFRAMEBUFFERSTATUSPROC, CheckNamedFramebufferStatus) \
  X(PFNGLCLEARNAMEDFRAMEBUFFERFVPROC, ClearNamedFramebufferfv)         \
  X(PFNGLCLEARNAMEDFRAMEBUFFERFIPROC, ClearNamedFramebufferfi)         \
  X(PFNGLBINDFRAMEBUFFERPROC, BindFramebuffer)                         \
  X(PFNGLCREATEQUERIESPROC, CreateQueries)                             \
  X(PFNGLDELETEQUERIESPROC, DeleteQueries)                             \
  X(PFNGLBEGINQUERYPROC, BeginQuery)                                   \
  X(PFNGLENDQUERYPROC, EndQuery)                                       \
  X(PFNGLGETQUERYOBJECTUI64VPROC, GetQueryObjectui64v)                 \
  X(PFNGLQUERYCOUNTERPROC, QueryCounter)                               \
  X(PFNGLDISPATCHCOMPUTEPROC, DispatchCompute)                         \
  X(PFNGLMEMORYBARRIERPROC, MemoryBarrier)

namespace linea::gpu {

// A GL failure that is not the user's input: no context, missing GL 4.5, a shader that does
// not compile, a GL error. The CLI exits with status 1.
class GpuError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

namespace gl {
#define LINEA_GL_DECLARE(type, name) extern type name;
LINEA_GL_FUNCTIONS(LINEA_GL_DECLARE)
#undef LINEA_GL_DECLARE
}  // namespace gl

using GlProcLoader = void* (*)(const char* name);

// Fills the gl:: table for the current context; throws GpuError naming any missing entry.
void loadGlFunctions(GlProcLoader loader);

// Throws GpuError("<what>: GL error 0x...") if the GL error flag is set.
void checkGlError(const char* what);

}  // namespace linea::gpu
