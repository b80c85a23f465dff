// The platform layer: which EGL device linea takes (against the device lists real drivers give),
// the backend that LINEA_BACKEND chooses, a GPU reset reported as a lost device, the GL limits,
// KHR_debug output, and compiler logs of Mesa, NVIDIA and AMD mapped to file:line.
#include <cstdlib>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "gpu/context.h"
#include "gpu/egl_device_choice.h"
#include "gpu/gl_objects.h"
#include "gpu/renderer.h"
#include "gpu/shader.h"
#include "gpu/test_context.h"
#include "scene/scene_defaults.h"

namespace linea::gpu {
namespace {

// ---- the device choice, a pure function of what EGL lists ----------------------------------

// What Mesa 22-24 lists: its software device first (with the render-node extension but no
// node), then one device per DRM GPU. This machine's llvmpipe-only list is the first entry.
const EglDeviceDesc kMesaSoftware{"EGL_MESA_device_software EGL_EXT_device_drm_render_node", "",
                                  ""};
EglDeviceDesc mesaGpu(int card) {
  return {"EGL_EXT_device_drm EGL_EXT_device_drm_render_node",
          "/dev/dri/card" + std::to_string(card), "/dev/dri/renderD" + std::to_string(128 + card)};
}
// NVIDIA's proprietary driver (525 and later) with EGL_EXT_device_drm; older ones list only
// CUDA devices.
const EglDeviceDesc kNvidia{
    "EGL_NV_device_cuda EGL_EXT_device_drm EGL_EXT_device_drm_render_node "
    "EGL_EXT_device_query_name EGL_EXT_device_persistent_id",
    "/dev/dri/card1", "/dev/dri/renderD128"};
const EglDeviceDesc kNvidiaCudaOnly{"EGL_NV_device_cuda", "", ""};
// A display controller without a GPU (e.g. a KMS-only card): DRM, but no render node.
const EglDeviceDesc kDisplayOnly{"EGL_EXT_device_drm", "/dev/dri/card0", ""};

TEST(EglDeviceChoice, KindsOfRealDevices) {
  EXPECT_EQ(eglDeviceKind(kMesaSoftware), EglDeviceKind::Software);
  EXPECT_EQ(eglDeviceKind(mesaGpu(0)), EglDeviceKind::DrmRenderNode);
  EXPECT_EQ(eglDeviceKind(kNvidia), EglDeviceKind::DrmRenderNode);
  EXPECT_EQ(eglDeviceKind(kNvidiaCudaOnly), EglDeviceKind::Hardware);
  EXPECT_EQ(eglDeviceKind(kDisplayOnly), EglDeviceKind::Drm);
  // A software device that also claims DRM is still the CPU.
  EXPECT_EQ(eglDeviceKind({"EGL_EXT_device_drm EGL_MESA_device_software", "/dev/dri/card0", ""}),
            EglDeviceKind::Software);
}

TEST(EglDeviceChoice, MesaWithAGpuTakesTheGpuNotLlvmpipe) {
  // AMD or Intel under Mesa: llvmpipe is listed first, and was measured as "the GPU".
  EXPECT_EQ(eglDeviceOrder({kMesaSoftware, mesaGpu(0)}, std::nullopt), (std::vector<int>{1, 0}));
  // Two GPUs (an Intel iGPU and an AMD dGPU): both before llvmpipe, in EGL's order.
  EXPECT_EQ(eglDeviceOrder({kMesaSoftware, mesaGpu(0), mesaGpu(1)}, std::nullopt),
            (std::vector<int>{1, 2, 0}));
}

TEST(EglDeviceChoice, NvidiaWithMesaBesideItThroughGlvnd) {
  // libglvnd lists NVIDIA's devices, then Mesa's (software, and the iGPU of a laptop).
  EXPECT_EQ(eglDeviceOrder({kNvidia, kMesaSoftware, mesaGpu(0)}, std::nullopt),
            (std::vector<int>{0, 2, 1}));
  // An older NVIDIA driver without EGL_EXT_device_drm: still hardware, before llvmpipe, but
  // after a GPU with a render node.
  EXPECT_EQ(eglDeviceOrder({kMesaSoftware, kNvidiaCudaOnly}, std::nullopt),
            (std::vector<int>{1, 0}));
  EXPECT_EQ(eglDeviceOrder({kNvidiaCudaOnly, kMesaSoftware, mesaGpu(0)}, std::nullopt),
            (std::vector<int>{2, 0, 1}));
}

TEST(EglDeviceChoice, DisplayOnlyDeviceAfterRealGpusSoftwareLast) {
  EXPECT_EQ(eglDeviceOrder({kMesaSoftware, kDisplayOnly, mesaGpu(1)}, std::nullopt),
            (std::vector<int>{2, 1, 0}));
  // Only llvmpipe (this machine): it is still taken.
  EXPECT_EQ(eglDeviceOrder({kMesaSoftware}, std::nullopt), (std::vector<int>{0}));
  EXPECT_EQ(eglDeviceOrder({}, std::nullopt), (std::vector<int>{}));
}

TEST(EglDeviceChoice, ARequestedDeviceAloneOrAClearError) {
  const std::vector<EglDeviceDesc> devices = {kMesaSoftware, mesaGpu(0)};
  // The user may want llvmpipe on purpose (--device 0).
  EXPECT_EQ(eglDeviceOrder(devices, 0), (std::vector<int>{0}));
  EXPECT_EQ(eglDeviceOrder(devices, 1), (std::vector<int>{1}));
  try {
    eglDeviceOrder(devices, 2);
    FAIL() << "device 2 of 2 was accepted";
  } catch (const BackendChoiceError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("--device 2"), std::string::npos) << m;
    EXPECT_NE(m.find("0 to 1"), std::string::npos) << m;
  }
  EXPECT_THROW(eglDeviceOrder(devices, -1), BackendChoiceError);
  EXPECT_THROW(eglDeviceOrder({}, 0), BackendChoiceError);
}

TEST(EglDeviceChoice, ExtensionNamesMatchWholeWords) {
  EXPECT_FALSE(hasExtensionIn("EGL_EXT_device_drm_render_node", "EGL_EXT_device_drm"));
  EXPECT_TRUE(
      hasExtensionIn("EGL_EXT_device_drm_render_node EGL_EXT_device_drm", "EGL_EXT_device_drm"));
  EXPECT_TRUE(hasExtensionIn("EGL_EXT_device_drm", "EGL_EXT_device_drm"));
  EXPECT_FALSE(hasExtensionIn("XEGL_EXT_device_drm", "EGL_EXT_device_drm"));
  EXPECT_FALSE(hasExtensionIn("", "EGL_EXT_device_drm"));
  EXPECT_FALSE(eglDeviceKind({"EGL_EXT_device_drm_render_node", "", ""}) ==
               EglDeviceKind::Software);
}

TEST(SoftwareRenderer, RecognisesCpuRasterisersOnly) {
  for (const char* s :
       {"llvmpipe (LLVM 15.0.6, 256 bits)", "softpipe", "Mesa X11 Software Rasterizer",
        "Google SwiftShader", "D3D12 (Microsoft Basic Render Driver)", "GDI Generic"})
    EXPECT_TRUE(isSoftwareRenderer(s)) << s;
  for (const char* s : {"NVIDIA GeForce RTX 3080/PCIe/SSE2", "NVIDIA H100 80GB HBM3/PCIe/SSE2",
                        "AMD Radeon RX 6800 XT (radeonsi, navi21, LLVM 15.0.7, DRM 3.49, 6.1.0)",
                        "Mesa Intel(R) UHD Graphics 620 (KBL GT2)", "Apple M1"})
    EXPECT_FALSE(isSoftwareRenderer(s)) << s;
}

// ---- the backend of the suite ---------------------------------------------------------------

// Sets an environment variable for one test and puts the old value back.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const char* value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    if (value)
      setenv(name, value, 1);
    else
      unsetenv(name);
  }
  ~ScopedEnv() {
    if (old_.empty())
      unsetenv(name_);
    else
      setenv(name_, old_.c_str(), 1);
  }

 private:
  const char* name_;
  std::string old_;
};

TEST(Backend, LineaBackendChoosesItAndOsmesaIsTheDefaultWhereBuilt) {
  {
    ScopedEnv env("LINEA_BACKEND", nullptr);
    EXPECT_EQ(defaultBackend(), haveOsmesa() ? "osmesa" : "egl");
  }
  {
    ScopedEnv env("LINEA_BACKEND", "egl");
    EXPECT_EQ(defaultBackend(), "egl");
  }
  {
    ScopedEnv env("LINEA_BACKEND", "osmesa");
    EXPECT_EQ(defaultBackend(), "osmesa");
  }
  {
    ScopedEnv env("LINEA_BACKEND", "vulkan");
    EXPECT_THROW(defaultBackend(), BackendChoiceError);
  }
}

TEST(Backend, LineaEglDeviceChoosesTheDeviceWhereNoneIsNamed) {
  {
    ScopedEnv env("LINEA_EGL_DEVICE", nullptr);
    EXPECT_EQ(defaultEglDevice(), std::nullopt);
  }
  {
    ScopedEnv env("LINEA_EGL_DEVICE", "0");
    EXPECT_EQ(defaultEglDevice(), 0);
    std::unique_ptr<Context> ctx;
    try {
      ctx = createHeadlessContext("egl");
    } catch (const BackendChoiceError&) {
      throw;
    } catch (const GpuError& e) {
      GTEST_SKIP() << "EGL device 0 gives no context here: " << e.what();
    }
    EXPECT_EQ(ctx->platform().rfind("EGL device 0 ", 0), 0u) << ctx->platform();
  }
  for (const char* bad : {"gpu", "-1", "1x"}) {
    ScopedEnv env("LINEA_EGL_DEVICE", bad);
    EXPECT_THROW(defaultEglDevice(), BackendChoiceError) << bad;
  }
}

TEST(Backend, TheTestContextIsTheOneLineaBackendNames) {
  auto ctx = createTestContext();
  const std::string platform = ctx->platform();
  if (defaultBackend() == "egl")
    EXPECT_EQ(platform.rfind("EGL", 0), 0u) << platform;
  else
    EXPECT_EQ(platform, "OSMesa");
  std::printf("[ context  ] %s, %s; reset notification %s\n", ctx->description().c_str(),
              ctx->glVersion().c_str(), ctx->resetNotification() ? "on" : "off");
}

TEST(Backend, WithoutOsmesaTheOsmesaBackendIsAChoiceError) {
  if (haveOsmesa()) {
    auto ctx = createOsmesaContext();
    EXPECT_EQ(ctx->platform(), "OSMesa");
    EXPECT_TRUE(ctx->softwareRenderer()) << ctx->renderer();
  } else {
    EXPECT_THROW(createOsmesaContext(), BackendChoiceError);
  }
  EXPECT_THROW(createHeadlessContext("osmesa", 0), BackendChoiceError);
  EXPECT_THROW(createHeadlessContext("vulkan"), BackendChoiceError);
}

TEST(Egl, ChosenDeviceAndListingAgree) {
  std::vector<EglDeviceReport> devices;
  try {
    devices = probeEglDevices();
  } catch (const GpuError& e) {
    GTEST_SKIP() << "no EGL here: " << e.what();
  }
  const std::string listing = eglDeviceListing(devices);
  std::printf("%s", listing.c_str());
  std::unique_ptr<Context> ctx;
  try {
    ctx = createEglContext();
  } catch (const GpuError& e) {
    GTEST_SKIP() << "EGL gives no OpenGL 4.5 core context here: " << e.what();
  }
  std::vector<EglDeviceDesc> descs;
  for (const EglDeviceReport& r : devices) descs.push_back(r.desc);
  int expected = -1;
  for (int i : eglDeviceOrder(descs, std::nullopt))
    if (devices[static_cast<std::size_t>(i)].works) {
      expected = i;
      break;
    }
  if (expected < 0) {
    EXPECT_EQ(ctx->platform(), "EGL surfaceless");
    return;
  }
  EXPECT_EQ(ctx->platform().rfind("EGL device " + std::to_string(expected) + " ", 0), 0u)
      << ctx->platform();
  EXPECT_NE(listing.find("device " + std::to_string(expected) + ": "), std::string::npos);
  EXPECT_EQ(ctx->renderer(), devices[static_cast<std::size_t>(expected)].renderer);
  ctx.reset();
  // Each device by number, as --device N takes it; one past the end is a choice error.
  for (const EglDeviceReport& r : devices) {
    if (!r.works) continue;
    auto c = createEglContext(r.index);
    EXPECT_EQ(c->platform().rfind("EGL device " + std::to_string(r.index) + " ", 0), 0u);
    EXPECT_EQ(c->renderer(), r.renderer);
  }
  EXPECT_THROW(createEglContext(static_cast<int>(devices.size())), BackendChoiceError);
}

// ---- a lost device is an error, never a hang -----------------------------------------------

GLenum APIENTRY guiltyReset() {
  return GL_GUILTY_CONTEXT_RESET;
}
GLenum APIENTRY contextLost() {
  return GL_CONTEXT_LOST;
}
GLenum APIENTRY noReset() {
  return GL_NO_ERROR;
}

// The driver's reset status replaced for one test (a real reset cannot be caused on purpose).
class FakeResetStatus {
 public:
  explicit FakeResetStatus(PFNGLGETGRAPHICSRESETSTATUSPROC fake)
      : saved_(gl::GetGraphicsResetStatus) {
    gl::GetGraphicsResetStatus = fake;
  }
  ~FakeResetStatus() { gl::GetGraphicsResetStatus = saved_; }

 private:
  PFNGLGETGRAPHICSRESETSTATUSPROC saved_;
};

Scene litTriangle() {
  Scene s;
  Mesh m;
  m.positions = {{-1, 0, -1}, {1, 0, -1}, {0, 0, 1}};
  m.normals.assign(3, glm::vec3(0, 1, 0));
  m.indices = {0, 2, 1};
  s.meshes.push_back(m);
  s.materials.push_back(Material{});
  LinearLight l;
  l.a = {-0.5f, 1.0f, 0.0f};
  l.b = {0.5f, 1.0f, 0.0f};
  l.intensity = glm::vec3(1.0f);
  s.linearLights.push_back(l);
  completeScene(s);
  return s;
}

TEST(DeviceLost, AResetEndsTheFrameWithDeviceLostError) {
  auto ctx = createTestContext();
  RenderSettings rs;
  rs.width = 32;
  rs.height = 24;
  const Scene scene = litTriangle();  // the renderer keeps a reference
  Renderer renderer(scene, rs);
  EXPECT_NO_THROW(renderer.render());
  {
    FakeResetStatus reset(guiltyReset);
    try {
      renderer.render();
      FAIL() << "a frame after a reset returned";
    } catch (const DeviceLostError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find("GL_GUILTY_CONTEXT_RESET"), std::string::npos) << m;
      EXPECT_NE(m.find("watchdog"), std::string::npos) << m;
    }
  }
  {
    FakeResetStatus fine(noReset);
    EXPECT_NO_THROW(checkGlError("after the reset test"));
  }
}

TEST(DeviceLost, ContextLostErrorIsALostDevice) {
  auto ctx = createTestContext();
  const PFNGLGETERRORPROC saved = gl::GetError;
  gl::GetError = contextLost;
  FakeResetStatus fine(noReset);
  EXPECT_THROW(checkGlError("test"), DeviceLostError);
  gl::GetError = saved;
  EXPECT_NO_THROW(checkGlError("test"));
}

// ---- limits ----------------------------------------------------------------------------------

TEST(GlLimits, ReadAndAtLeastGlMinimums) {
  auto ctx = createTestContext();
  const GlLimits& l = glLimits();
  EXPECT_GE(l.maxShaderStorageBlockSize, GLint64(1) << 27);
  EXPECT_GE(l.maxCombinedShaderOutputResources, 8);
  EXPECT_GE(l.maxTextureSize, 16384);
  std::printf("[ limits   ] storage block %lld bytes, %d output resources, texture %d\n",
              static_cast<long long>(l.maxShaderStorageBlockSize),
              l.maxCombinedShaderOutputResources, l.maxTextureSize);
}

TEST(GlLimits, StorageBufferLargerThanTheLimitIsRefused) {
  auto ctx = createTestContext();
  Buffer b = Buffer::create();
  const std::vector<char> bytes(4096, 0);
  gl::NamedBufferStorage(b.get(), 4096, bytes.data(), 0);
  EXPECT_NO_THROW(checkStorageBufferBinding(3, b.get(), 4096));
  try {
    checkStorageBufferBinding(3, b.get(), 4095);
    FAIL() << "a buffer over the limit was accepted";
  } catch (const GpuError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("4096 bytes"), std::string::npos) << m;
    EXPECT_NE(m.find("binding 3"), std::string::npos) << m;
    EXPECT_NE(m.find("GL_MAX_SHADER_STORAGE_BLOCK_SIZE"), std::string::npos) << m;
  }
  // The renderer's own binds go through the checked gl::BindBufferBase.
  EXPECT_NO_THROW(gl::BindBufferBase(GL_SHADER_STORAGE_BUFFER, 3, b.get()));
  gl::BindBufferBase(GL_SHADER_STORAGE_BUFFER, 3, 0);
  checkGlError("binding");
}

TEST(GlLimits, OutputResourcesCountedAndChecked) {
  auto ctx = createTestContext();
  // tonemap.frag: one colour output, no storage blocks or images.
  const Program tonemap =
      buildProgram({{GL_VERTEX_SHADER, "fullscreen.vert"}, {GL_FRAGMENT_SHADER, "tonemap.frag"}});
  const OutputResources t = outputResources(tonemap.get());
  EXPECT_EQ(t.fragmentOutputs, 1);
  EXPECT_EQ(t.storageBlocks, 0);
  EXPECT_EQ(t.images, 0);
  // The lighting pass: storage blocks and outputs both, within this GL's limit (it linked).
  const Program lighting =
      buildProgram({{GL_VERTEX_SHADER, "fullscreen.vert"}, {GL_FRAGMENT_SHADER, "lighting.frag"}});
  const OutputResources l = outputResources(lighting.get());
  EXPECT_GT(l.storageBlocks, 0);
  EXPECT_GT(l.fragmentOutputs, 0);
  EXPECT_LE(l.total(), glLimits().maxCombinedShaderOutputResources);
  std::printf("[ outputs  ] lighting: %d storage blocks + %d images + %d fragment outputs\n",
              l.storageBlocks, l.images, l.fragmentOutputs);
  EXPECT_NO_THROW(checkOutputResources("lighting.frag", l, l.total()));
  try {
    checkOutputResources("lighting.frag", {5, 0, 4}, 8);
    FAIL() << "9 resources against a limit of 8 passed";
  } catch (const GpuError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("lighting.frag uses 9"), std::string::npos) << m;
    EXPECT_NE(m.find("GL_MAX_COMBINED_SHADER_OUTPUT_RESOURCES"), std::string::npos) << m;
  }
}

// ---- KHR_debug -------------------------------------------------------------------------------

std::vector<std::string> debugMessages;
void collect(const std::string& m) {
  debugMessages.push_back(m);
}

TEST(GlDebug, DriverErrorsReachTheSink) {
  auto ctx = createTestContext();
  debugMessages.clear();
  enableGlDebugOutput(collect);
  gl::Enable(0x1234);  // not a capability: GL_INVALID_ENUM
  const GLenum error = gl::GetError();
  disableGlDebugOutput();
  EXPECT_EQ(error, GLenum(GL_INVALID_ENUM));
  GLint flags = 0;
  gl::GetIntegerv(GL_CONTEXT_FLAGS, &flags);
  // KHR_debug lets a driver stay silent outside debug contexts (Mesa does speak).
  if (debugMessages.empty() && !(flags & GL_CONTEXT_FLAG_DEBUG_BIT))
    GTEST_SKIP() << "this driver gives no KHR_debug messages outside a debug context "
                    "(LINEA_GL_DEBUG=1 asks for one)";
  ASSERT_FALSE(debugMessages.empty()) << "no KHR_debug message for GL_INVALID_ENUM";
  EXPECT_EQ(debugMessages[0].rfind("error, high", 0), 0u) << debugMessages[0];
  // Off again: nothing more arrives.
  const std::size_t before = debugMessages.size();
  gl::Enable(0x1234);
  gl::GetError();
  EXPECT_EQ(debugMessages.size(), before);
}

TEST(GlDebug, WantedInDebugBuildsOrByLineaGlDebug) {
  {
    ScopedEnv env("LINEA_GL_DEBUG", "1");
    EXPECT_TRUE(glDebugWanted());
  }
  {
    ScopedEnv env("LINEA_GL_DEBUG", "0");
    EXPECT_FALSE(glDebugWanted());
  }
}

// ---- compiler logs ---------------------------------------------------------------------------

const std::vector<std::string> kFiles = {"lighting.frag", "lib/visibility.glsl"};

// Lines of an included file (index 1) are numbered from 100000: a driver that keeps the source
// number and one that reports 0 (Mesa, for all but syntax errors) both map to the file.
TEST(ShaderLog, MesaLocations) {
  EXPECT_EQ(readableShaderLog("0:12(7): error: `x' undeclared\n0:100043(2): warning: unused\n"
                              "1:100044(9): error: syntax error, unexpected '}'\n",
                              kFiles),
            "shaders/lighting.frag:12:7: error: `x' undeclared\n"
            "shaders/lib/visibility.glsl:43:2: warning: unused\n"
            "shaders/lib/visibility.glsl:44:9: error: syntax error, unexpected '}'");
}

TEST(ShaderLog, NvidiaLocations) {
  EXPECT_EQ(readableShaderLog("1(100043) : error C1008: undefined variable \"lo\"\n"
                              "0(7) : warning C7050: \"c\" might be used before being initialized",
                              kFiles),
            "shaders/lib/visibility.glsl:43 : error C1008: undefined variable \"lo\"\n"
            "shaders/lighting.frag:7 : warning C7050: \"c\" might be used before being "
            "initialized");
}

TEST(ShaderLog, AmdLocations) {
  EXPECT_EQ(readableShaderLog("ERROR: 1:100043: 'lo' : undeclared identifier\n"
                              "WARNING: 0:5: extension not supported\n"
                              "ERROR: 2 compilation errors.  No code generated.\n",
                              kFiles),
            "ERROR: shaders/lib/visibility.glsl:43: 'lo' : undeclared identifier\n"
            "WARNING: shaders/lighting.frag:5: extension not supported\n"
            "ERROR: 2 compilation errors.  No code generated.");
}

TEST(ShaderLog, SourceNumberWhereTheLineDoesNotSay) {
  // A driver given another numbering (a line below 100000) still maps by the source number.
  EXPECT_EQ(readableShaderLog("1(43) : error C1008: x\nERROR: 1:43: y\n1:43(2): error: z", kFiles),
            "shaders/lib/visibility.glsl:43 : error C1008: x\n"
            "ERROR: shaders/lib/visibility.glsl:43: y\n"
            "shaders/lib/visibility.glsl:43:2: error: z");
}

TEST(ShaderLog, OtherLinesAndUnknownSourcesStayAsTheyAre) {
  // A source number past the files (not one of ours), text that only looks like a location
  // in the middle of a line, and a NUL-terminated log.
  EXPECT_EQ(readableShaderLog("7:3(1): error: x\nvec4(1) : not at the start 0(3)\n", kFiles),
            "7:3:1: error: x\nvec4(1) : not at the start 0(3)");
  EXPECT_EQ(readableShaderLog(std::string("0(2) : error\n") + '\0', kFiles),
            "shaders/lighting.frag:2 : error");
}

// The driver's log of compiling `source` as a fragment shader, which must fail.
std::string failedCompileLog(const std::string& source) {
  Shader sh(GL_FRAGMENT_SHADER);
  const char* text = source.c_str();
  gl::ShaderSource(sh.get(), 1, &text, nullptr);
  gl::CompileShader(sh.get());
  GLint ok = 1, len = 0;
  gl::GetShaderiv(sh.get(), GL_COMPILE_STATUS, &ok);
  EXPECT_EQ(ok, 0) << source;
  gl::GetShaderiv(sh.get(), GL_INFO_LOG_LENGTH, &len);
  std::string log(static_cast<std::size_t>(std::max(len, 1)), '\0');
  gl::GetShaderInfoLog(sh.get(), len, nullptr, log.data());
  return log;
}

TEST(ShaderLog, RealCompileErrorsOnThisDriverAreMapped) {
  auto ctx = createTestContext();
  // Sources numbered as expandShaderSource numbers them, with a semantic and a syntax error
  // in the "included" file (index 1, line 3): whatever this driver's format, the log must
  // name shaders/lib/visibility.glsl:3.
  for (const char* body : {"  c = undefinedThing;\n", "  c = vec4(1.0;\n"}) {
    const std::string log =
        failedCompileLog(std::string("#version 450 core\n#line 1 0\nout vec4 c;\n") +
                         "#line 100001 1\nvoid main() {\n\n" + body + "}\n");
    const std::string mapped = readableShaderLog(log, kFiles);
    EXPECT_NE(mapped.find("shaders/lib/visibility.glsl:3"), std::string::npos)
        << "driver log:\n"
        << log << "\nmapped:\n"
        << mapped;
  }
}

TEST(ShaderLog, ErrorInAnIncludedFileOfARealShaderNamesThatFile) {
  auto ctx = createTestContext();
  std::vector<std::string> files;
  std::string src = expandShaderSource("lighting.frag", {}, files);
  ASSERT_GT(files.size(), 1u) << "lighting.frag includes nothing";
  // A bad first line in the first included file, where the expanded text starts it.
  const std::string start = "#line 100001 1\n";
  const std::size_t at = src.find(start);
  ASSERT_NE(at, std::string::npos);
  src.insert(at + start.size(), "const float linea_bad = undefinedThing;\n");
  const std::string log = failedCompileLog(src);
  const std::string mapped = readableShaderLog(log, files);
  EXPECT_NE(mapped.find("shaders/" + files[1] + ":1"), std::string::npos) << "driver log:\n"
                                                                          << log << "\nmapped:\n"
                                                                          << mapped;
}

}  // namespace
}  // namespace linea::gpu
