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
  X(PFNGLTEXTUREBUFFERPROC, TextureBuffer)                             \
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

// Limits, robustness and KHR_debug (all core in 4.5), kept apart from the drawing entry points.
#define LINEA_GL_DIAGNOSTIC_FUNCTIONS(X)                               \
  X(PFNGLGETINTEGER64VPROC, GetInteger64v)                             \
  X(PFNGLGETNAMEDBUFFERPARAMETERI64VPROC, GetNamedBufferParameteri64v) \
  X(PFNGLGETPROGRAMINTERFACEIVPROC, GetProgramInterfaceiv)             \
  X(PFNGLGETPROGRAMRESOURCEIVPROC, GetProgramResourceiv)               \
  X(PFNGLGETGRAPHICSRESETSTATUSPROC, GetGraphicsResetStatus)           \
  X(PFNGLDEBUGMESSAGECALLBACKPROC, DebugMessageCallback)               \
  X(PFNGLDEBUGMESSAGECONTROLPROC, DebugMessageControl)                 \
  X(PFNGLISENABLEDPROC, IsEnabled)

namespace linea::gpu {

// A GL failure that is not the user's input: no context, missing GL 4.5, a shader that does
// not compile, a GL error. The CLI exits with status 1.
class GpuError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A backend or device the user named that this machine or build does not have ($LINEA_BACKEND,
// --device N, --backend osmesa without OSMesa): bad input, so the CLI exits with status 2.
class BackendChoiceError : public GpuError {
 public:
  using GpuError::GpuError;
};

// The driver reset the GPU (a watchdog timeout, a fault): the context is gone. A GpuError, so
// the CLI exits with status 1 rather than waiting on a dead device.
class DeviceLostError : public GpuError {
 public:
  using GpuError::GpuError;
};

namespace gl {
#define LINEA_GL_DECLARE(type, name) extern type name;
LINEA_GL_FUNCTIONS(LINEA_GL_DECLARE)
LINEA_GL_DIAGNOSTIC_FUNCTIONS(LINEA_GL_DECLARE)
#undef LINEA_GL_DECLARE
}  // namespace gl

using GlProcLoader = void* (*)(const char* name);

// Fills the gl:: table for the current context, reads its limits (glLimits) and, where
// glDebugWanted(), turns on KHR_debug output; throws GpuError naming any missing entry.
// gl::BindBufferBase then checks each shader storage buffer it binds against
// GL_MAX_SHADER_STORAGE_BLOCK_SIZE (checkStorageBufferBinding), wherever it is called from.
void loadGlFunctions(GlProcLoader loader);

// Throws DeviceLostError where the driver reports a reset (glGetGraphicsResetStatus, or the
// error GL_CONTEXT_LOST), else GpuError("<what>: GL error 0x...") if the GL error flag is set.
// The renderer calls it after every frame, so a lost device ends the run instead of hanging it.
void checkGlError(const char* what);
void checkDeviceReset(const char* what);

// The limits linea can exceed, read from the current context by loadGlFunctions.
struct GlLimits {
  GLint64 maxShaderStorageBlockSize = 0;       // bytes (GL 4.5 promises 2^27)
  GLint maxCombinedShaderOutputResources = 0;  // storage blocks + images + fragment outputs (8)
  GLint maxTextureSize = 0;                    // texels per side (16384)
};
const GlLimits& glLimits();

// Throws GpuError when `buffer`, bound to storage binding `index`, is larger than `limit` bytes:
// a shader would not see its end on this GL.
void checkStorageBufferBinding(GLuint index, GLuint buffer, GLint64 limit);

// KHR_debug output: in Debug builds, or with LINEA_GL_DEBUG=1 (LINEA_GL_DEBUG=0: never).
bool glDebugWanted();
// Routes the driver's errors, undefined-behaviour, portability and performance messages (not
// its notifications) to `sink`, or to stderr as "linea: GL debug: ..." where `sink` is empty.
// Synchronous, so a message comes from inside the GL call that caused it.
using GlDebugSink = void (*)(const std::string& message);
void enableGlDebugOutput(GlDebugSink sink = nullptr);
void disableGlDebugOutput();

}  // namespace linea::gpu
