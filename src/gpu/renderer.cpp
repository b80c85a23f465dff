#include "gpu/renderer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "core/reference_shading.h"
#include "core/tile_lists.h"
#include "gpu/egl_device_choice.h"
#include "gpu/gpu_layouts.h"
#include "gpu/shader.h"
#include "scene/lamps.h"
#include "scene/occluders.h"

namespace linea::gpu {

namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// The G-buffer's shininess slot of a surface that only emits (a light's tube): the lighting
// pass writes its emission and shades nothing there, and automatic exposure ignores it.
constexpr float kEmissionOnlySlot = -1.0f;

// Interleaved vertex as uploaded: position, normal, uv.
struct Vertex {
  glm::vec3 position;
  glm::vec3 normal;
  glm::vec2 uv;
};
static_assert(sizeof(Vertex) == 32);

// A storage buffer and the bytes allocated for it (Renderer::Impl::fillStorage).
struct StorageBuffer {
  Buffer buffer;
  std::size_t capacity = 0;
  GLuint get() const { return buffer.get(); }
};

struct Draw {
  GLsizei count = 0;
  std::size_t firstIndex = 0;
  // The mesh's first triangle in the scene's numbering (the sum of the meshes' before it: as
  // gatherOccluders numbers them for ReceiverGroups::ofTriangle).
  std::size_t firstTriangle = 0;
  int material = 0;
};

Texture makeTexture2D(GLenum format, int w, int h) {
  Texture t(GL_TEXTURE_2D);
  gl::TextureStorage2D(t.get(), 1, format, w, h);
  gl::TextureParameteri(t.get(), GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  gl::TextureParameteri(t.get(), GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  return t;
}

void checkFramebuffer(const Framebuffer& fb, const char* what) {
  const GLenum status = gl::CheckNamedFramebufferStatus(fb.get(), GL_FRAMEBUFFER);
  if (status != GL_FRAMEBUFFER_COMPLETE)
    throw GpuError(std::string(what) + " framebuffer incomplete (" + std::to_string(status) + ")");
}

// Reads one colour attachment as RGBA floats into `rows`, in GL's order (the first row at the
// bottom). A vector kept from one frame to the next is filled where it lies: fresh memory costs a
// page fault per 4 KiB (a 320x240 image is 300 of them).
void readFloatRowsInto(const Framebuffer& fb, int attachment, int w, int h,
                       std::vector<glm::vec4>& rows) {
  rows.resize(static_cast<std::size_t>(w) * h);
  gl::NamedFramebufferReadBuffer(fb.get(), GL_COLOR_ATTACHMENT0 + attachment);
  gl::BindFramebuffer(GL_READ_FRAMEBUFFER, fb.get());
  gl::PixelStorei(GL_PACK_ALIGNMENT, 1);
  gl::ReadPixels(0, 0, w, h, GL_RGBA, GL_FLOAT, rows.data());
}

std::vector<glm::vec4> readFloatRows(const Framebuffer& fb, int attachment, int w, int h) {
  std::vector<glm::vec4> rows;
  readFloatRowsInto(fb, attachment, w, h, rows);
  return rows;
}

// The same, flipped so that the first row is the top.
std::vector<glm::vec4> readFloat(const Framebuffer& fb, int attachment, int w, int h) {
  const std::vector<glm::vec4> rows = readFloatRows(fb, attachment, w, h);
  std::vector<glm::vec4> out(rows.size());
  for (int y = 0; y < h; ++y)
    std::copy_n(rows.begin() + static_cast<std::ptrdiff_t>(y) * w, w,
                out.begin() + static_cast<std::ptrdiff_t>(h - 1 - y) * w);
  return out;
}

// The lights with every emission model set to `override`, or, without one, each its own as in
// `scene` (matched by index; `lights` may have moved since) or as it already is.
std::vector<LinearLight> withEmission(std::vector<LinearLight> lights,
                                      const std::optional<Emission>& override,
                                      const Scene* scene = nullptr) {
  for (std::size_t i = 0; i < lights.size(); ++i) {
    if (override)
      lights[i].emission = *override;
    else if (scene && i < scene->linearLights.size())
      lights[i].emission = scene->linearLights[i].emission;
  }
  return lights;
}

static_assert(int(Emission::isotropic) == shared::LINEA_EMISSION_ISOTROPIC &&
              int(Emission::cylinder) == shared::LINEA_EMISSION_CYLINDER);

// The buffer textures' size (GL_MAX_TEXTURE_BUFFER_SIZE) that the lighting pass needs to read
// the shadow data through them: 2^27 texels (2 GiB of entries), what llvmpipe and the desktop
// GPUs' drivers give, where GL's minimum is 65536 (less than the hotel room's light buffers).
constexpr GLint kTexelBufferElements = GLint(1) << 27;

}  // namespace

Texture makeChebTexture(const std::vector<float>& table) {
  GLint maxSize = 0;
  gl::GetIntegerv(GL_MAX_TEXTURE_SIZE, &maxSize);
  if (table.empty() || static_cast<GLint>(table.size()) > maxSize)
    throw GpuError("Chebyshev table of " + std::to_string(table.size()) +
                   " texels does not fit a 1D texture (limit " + std::to_string(maxSize) + ")");
  Texture t(GL_TEXTURE_1D);
  gl::TextureStorage1D(t.get(), 1, GL_R32F, static_cast<GLsizei>(table.size()));
  gl::TextureSubImage1D(t.get(), 0, 0, static_cast<GLsizei>(table.size()), GL_RED, GL_FLOAT,
                        table.data());
  return t;
}

LightSet lightsForMethod(const std::vector<LinearLight>& linear,
                         const std::vector<PointLight>& points, int pointsPerLight) {
  LightSet set;
  set.points = points;
  set.pointSource.assign(points.size(), -1);
  if (pointsPerLight <= 0) {
    set.linear = linear;
    return set;
  }
  for (std::size_t j = 0; j < linear.size(); ++j) {
    const LinearLight& l = linear[j];
    const float length = glm::length(l.b - l.a);
    for (int k = 0; k < pointsPerLight; ++k) {
      PointLight p;
      p.name = l.name + "#" + std::to_string(k);
      p.position = glm::mix(l.a, l.b, (k + 0.5f) / pointsPerLight);
      p.intensity = l.intensity * (length / pointsPerLight);
      set.points.push_back(p);
      set.pointSource.push_back(int(j));
    }
  }
  return set;
}

glm::mat4 clipFromWorld(const Camera& cam, const Bounds& bounds, float aspect) {
  const glm::mat4 viewFromWorld = glm::inverse(cam.worldFromView);
  float zfar = cam.zfar;
  float znear = cam.znear > 0.0f ? cam.znear : 0.01f;
  if (!(zfar > znear)) {
    // Far enough for every corner of the bounds.
    float far = 0.0f;
    const glm::vec3 eye(cam.worldFromView[3]);
    for (int i = 0; i < 8; ++i) {
      const glm::vec3 c(i & 1 ? bounds.hi.x : bounds.lo.x, i & 2 ? bounds.hi.y : bounds.lo.y,
                        i & 4 ? bounds.hi.z : bounds.lo.z);
      far = std::max(far, glm::length(c - eye));
    }
    zfar = std::max(far * 1.5f, znear * 10.0f);
  }
  return glm::perspective(cam.yfov, aspect, znear, zfar) * viewFromWorld;
}

float autoExposure(const std::vector<glm::vec4>& beauty, const std::vector<glm::vec4>& position,
                   const std::vector<glm::vec4>& normal) {
  std::vector<float> lum;
  lum.reserve(beauty.size());
  for (std::size_t i = 0; i < beauty.size(); ++i) {
    if (position[i].w == 0.0f || normal[i].w == kEmissionOnlySlot) continue;
    const glm::vec3 c(beauty[i]);
    const float y = 0.2126f * c.r + 0.7152f * c.g + 0.0722f * c.b;
    if (std::isfinite(y) && y > 0.0f) lum.push_back(y);
  }
  if (lum.empty()) return 1.0f;
  const std::size_t k = static_cast<std::size_t>(0.99 * double(lum.size() - 1));
  std::nth_element(lum.begin(), lum.begin() + static_cast<std::ptrdiff_t>(k), lum.end());
  return 0.8f / lum[k];
}

struct Renderer::Impl {
  const Scene& scene;
  RenderSettings settings;
  Bounds bounds;                         // of the static geometry, for the far plane
  std::vector<LinearLight> sceneLinear;  // the scene's linear lights where they are now
  LightSet lights;
  std::optional<Camera> cameraOverride;  // setCamera
  LightBuffers shadowData;               // occluders (static) and every light's cells (rebuilt)
  bool chordsMade = false;               // shadowData's prisms' chords (makeChordsIfTiled)
  float shadowScale = 0.0f;              // occluderScale of shadowData's occluders (static)
  bool shadowBounded = false;            // occluderBounds of them, where they have any
  glm::vec3 shadowLo{0.0f}, shadowHi{0.0f};
  bool shadowsActive = false;
  LightBufferInfo bufferInfo;
  bool softwareGl = false;  // GL_RENDERER is a software rasteriser (defaultTileSize)
  // The lighting pass reads the occluders, cells and entries through buffer textures where this
  // GL's hold what a room needs (kTexelBufferElements), else from the storage buffers: llvmpipe
  // loads a storage buffer element per SIMD lane in a loop of branches, a texel fetch as one
  // gather (measured in the commit that brought this in). maxTexels is the GL's limit.
  bool texelBuffers = false;
  GLint maxTexels = 0;
  std::vector<GpuLinearLight> linearRecords;  // as uploaded: the scene's, then point lights'
  TileLists tiles;                            // the last lighting pass's (tilesActive)
  std::vector<glm::vec4> tilePositions, tileNormals;  // their G-buffer, read back (reused)
  double warmUpMs = 0.0;
  std::vector<float> shininessOfSlot;
  std::vector<int> slotOfMaterial;
  int cylinderFitOffset = 0;  // slot of the first n + 1 fit in the table (0: none)

  // The lighting pass's variants (shaders/lighting.frag), built and warmed up when first drawn:
  // what is the same over a frame is compiled in, not branched on per fragment.
  struct LightingVariant {
    Program program;
    GLint eyeWorld = -1, linearLightCount = -1, pointLightCount = -1, cylinderFitOffset = -1;
    GLint tileCellBase = -1, tileSize = -1, tilesX = -1;
  };
  std::map<int, LightingVariant> lightingVariants;
  // What one lighting pass writes besides the beauty.
  struct LightingOutputs {
    bool aovs = true;   // diffuse and specular
    bool stats = true;  // occluders tested, overflow, truncation, visible fraction
  };
  // Uniform locations, looked up once.
  struct GbufferUniforms {
    GLint clipFromWorld = -1, kd = -1, ks = -1, emission = -1, shininessSlot = -1;
    GLint hasBaseColorTexture = -1, doubleSided = -1, firstTriangle = -1;
  } gbufferUniforms;
  GLint tonemapExposure = -1;
  Program gbufferProgram, tonemapProgram;
  Buffer vertexBuffer, indexBuffer;
  StorageBuffer linearLightBuffer, pointLightBuffer, occluderBuffer, cellBuffer, entryBuffer;
  // Views of the last three (texelBuffers), attached again before each pass: a storage buffer
  // that grows is a new buffer.
  Texture occluderTexels, cellTexels, entryTexels;
  // The receiver groups (scene/occluders.h) and each triangle's, viewed as buffer textures by
  // the lighting pass; used where the scene has any and they fit the GL's buffer texture limit
  // (receiverGroupsActive).
  StorageBuffer receiverGroupBuffer, triangleGroupBuffer;
  Texture receiverGroupTexels, triangleGroupTexels;
  bool receiverGroupsActive = false;
  // Whether any light's first-walked cells (boxes, polygons long along the axis: types.glsl)
  // list anything, so that the lighting pass must visit them (LINEA_FIRST_CELLS).
  bool firstCellsListed = false;
  // The linear lights' tubes (scene/lamps.h): emission only, moved with the lights.
  struct LampDraw {
    std::size_t firstIndex = 0;
    GLsizei count = 0;
    glm::vec3 radiance{0.0f};
  };
  Buffer lampVertexBuffer, lampIndexBuffer;
  VertexArray lampVao;
  std::vector<LampDraw> lampDraws;
  VertexArray meshVao, emptyVao;
  std::vector<Draw> draws;
  std::vector<Texture> materialTextures;  // per scene texture
  Texture chebTable;

  Texture gPosition, gNormal, gDiffuse, gSpecular, gEmission, gDepth;
  Texture lDiffuse, lSpecular, lBeauty, lStats, ldr;
  Framebuffer gbufferFb, lightingFb, tonemapFb;
  Query stamps[6];  // GL_TIMESTAMP before/after each pass (5: the lighting pass's start)

  static void validate(const RenderSettings& rs) {
    if (rs.width <= 0 || rs.height <= 0) throw GpuError("image size must be positive");
    if (rs.sectors < 0)
      throw GpuError("the sector count must be at least 1 (0: the scene's default)");
  }

  Impl(const Scene& s, const RenderSettings& rs) : scene(s), settings(rs) {
    validate(settings);
    const GLubyte* glRenderer = gl::GetString(GL_RENDERER);
    softwareGl = glRenderer && isSoftwareRenderer(reinterpret_cast<const char*>(glRenderer));
    gl::GetIntegerv(GL_MAX_TEXTURE_BUFFER_SIZE, &maxTexels);
    chooseTexelBuffers();
    sceneLinear = withEmission(scene.linearLights, settings.emission);
    lights = lightsForMethod(sceneLinear, scene.pointLights, settings.pointsPerLight);
    bounds = scene.bounds();
    gatherShadowOccluders();
    // The default sectors from the occluders just gathered: counting them apart gathered them
    // twice (the hotel room's, with its strips, 115 ms). Without shadows none were gathered.
    if (settings.sectors == 0)
      settings.sectors =
          defaultSectors(settings.shadows ? shadowData.occluders.size() : occluderCount(scene));
    makeChordsIfTiled();
    uploadOccluders();
    buildChebTable();
    uploadGeometry();
    uploadLamps();
    uploadTextures();
    uploadLights();
    createTargets();
    gbufferProgram =
        buildProgram({{GL_VERTEX_SHADER, "gbuffer.vert"}, {GL_FRAGMENT_SHADER, "gbuffer.frag"}});
    tonemapProgram =
        buildProgram({{GL_VERTEX_SHADER, "fullscreen.vert"}, {GL_FRAGMENT_SHADER, "tonemap.frag"}});
    const GLuint g = gbufferProgram.get();
    gbufferUniforms = {gl::GetUniformLocation(g, "clipFromWorld"),
                       gl::GetUniformLocation(g, "kd"),
                       gl::GetUniformLocation(g, "ks"),
                       gl::GetUniformLocation(g, "emission"),
                       gl::GetUniformLocation(g, "shininessSlot"),
                       gl::GetUniformLocation(g, "hasBaseColorTexture"),
                       gl::GetUniformLocation(g, "doubleSided"),
                       gl::GetUniformLocation(g, "firstTriangle")};
    tonemapExposure = gl::GetUniformLocation(tonemapProgram.get(), "exposure");
    emptyVao = VertexArray::create();
    // Timestamps rather than GL_TIME_ELAPSED: llvmpipe's first elapsed-time query of a context
    // reports the time since the context was created.
    for (Query& q : stamps) q = Query(GL_TIMESTAMP);
    checkGlError("renderer setup");
    warmUp();
  }

  // Draws every pass once into a single pixel, so that a driver which compiles shaders at
  // their first draw (llvmpipe's JIT takes seconds for the lighting pass) does it here and not
  // inside the first frame's timings.
  // The lighting variant warmed up here is render()'s; another is warmed up when first drawn
  // (lightingVariant), also before the frame's timings begin.
  void warmUp() {
    const auto t0 = Clock::now();
    gl::Enable(GL_SCISSOR_TEST);
    gl::Scissor(0, 0, 1, 1);
    gbufferPass();
    const LightingOutputs outputs = renderOutputs();
    lightingPass(lightingVariant(outputs, false), outputs, 1, 1, /*warm=*/true);
    gl::Enable(GL_SCISSOR_TEST);
    gl::Scissor(0, 0, 1, 1);
    tonemapPass(lBeauty.get(), 1.0f);
    gl::Finish();
    gl::Disable(GL_SCISSOR_TEST);
    checkGlError("shader warm-up");
    warmUpMs = msSince(t0);
  }

  // render() reads the statistics back always (--json, the overflow notes), the AOVs when asked.
  LightingOutputs renderOutputs() const { return {settings.aovOutputs, true}; }
  // draw() (linea view) writes the AOVs and statistics only for the debug views that show them.
  LightingOutputs drawOutputs() const { return {settings.aovOutputs, settings.aovOutputs}; }

  // The lighting program for the current settings and `outputs`, built at its first use; with
  // warm, drawn once into one pixel then (a JIT compiling at the first draw does it there).
  const LightingVariant& lightingVariant(const LightingOutputs& outputs, bool warm) {
    const bool fraction = settings.visibleFraction && outputs.stats;
    // Only the occluder kinds the scene has are tested (types.glsl): a scene without boxes gets
    // a program that holds 24 fewer registers; without spheres, one that does not run their test
    // beside every triangle's on llvmpipe.
    const bool boxes = shadowsActive && bufferInfo.boxes > 0;
    const bool spheres = shadowsActive && bufferInfo.spheres > 0;
    const bool quads = shadowsActive && bufferInfo.quads > 0;
    const bool groups = shadowsActive && receiverGroupsActive;
    const bool tiled = tilesActive();
    // The cells walked first, where any lists anything: a tiled program walks a light's own
    // cells for point lights alone (linear lights walk their tiles' lists).
    const bool firstCells = shadowsActive && firstCellsListed && (!tiled || !lights.points.empty());
    const int key = (shadowsActive ? 1 : 0) | (fraction ? 2 : 0) | (outputs.aovs ? 4 : 0) |
                    (outputs.stats ? 8 : 0) | (boxes ? 16 : 0) | (spheres ? 32 : 0) |
                    (tiled ? 64 : 0) | (texelBuffers ? 128 : 0) | (quads ? 256 : 0) |
                    (groups ? 512 : 0) | (firstCells ? 1024 : 0);
    auto it = lightingVariants.find(key);
    if (it != lightingVariants.end()) return it->second;
    LightingVariant v;
    v.program =
        buildProgram({{GL_VERTEX_SHADER, "fullscreen.vert"}, {GL_FRAGMENT_SHADER, "lighting.frag"}},
                     {{"LINEA_SHADOWS", shadowsActive ? "1" : "0"},
                      {"LINEA_VISIBLE_FRACTION", fraction ? "1" : "0"},
                      {"LINEA_AOV_OUTPUTS", outputs.aovs ? "1" : "0"},
                      {"LINEA_STATS_OUTPUT", outputs.stats ? "1" : "0"},
                      {"LINEA_BOX_CELLS", boxes ? "1" : "0"},
                      {"LINEA_SPHERES", spheres ? "1" : "0"},
                      {"LINEA_QUADS", quads ? "1" : "0"},
                      {"LINEA_RECEIVER_GROUPS", groups ? "1" : "0"},
                      {"LINEA_LINEAR_WALK", tiled ? "2" : "1"},
                      {"LINEA_FIRST_CELLS", firstCells ? "1" : "0"},
                      {"LINEA_TEXEL_BUFFERS", texelBuffers ? "1" : "0"}});
    const GLuint prog = v.program.get();
    v.eyeWorld = gl::GetUniformLocation(prog, "eyeWorld");
    v.linearLightCount = gl::GetUniformLocation(prog, "linearLightCount");
    v.pointLightCount = gl::GetUniformLocation(prog, "pointLightCount");
    v.cylinderFitOffset = gl::GetUniformLocation(prog, "cylinderFitOffset");
    v.tileCellBase = gl::GetUniformLocation(prog, "tileCellBase");
    v.tileSize = gl::GetUniformLocation(prog, "tileSize");
    v.tilesX = gl::GetUniformLocation(prog, "tilesX");
    const LightingVariant& built = lightingVariants.emplace(key, std::move(v)).first->second;
    if (warm) {
      const auto t0 = Clock::now();
      lightingPass(built, outputs, 1, 1, /*warm=*/true);
      gl::Finish();
      warmUpMs += msSince(t0);
    }
    return built;
  }

  // Linear lights find their occluders in lists per screen tile (core/tile_lists.h), built
  // before each lighting pass from the G-buffer's positions.
  bool tilesActive() const { return shadowsActive && tileSize() > 0 && !lights.linear.empty(); }
  int tileSize() const {
    return settings.tileSize >= 0 ? settings.tileSize
                                  : defaultTileSize(settings.sectors, softwareGl);
  }

  // Reads the positions back, builds the tile lists and puts them after the light buffers'
  // cells and entries (only they are uploaded: the light buffers stay). Returns the CPU time,
  // from when the G-buffer is drawn.
  // For a warm-up pass (one pixel of a G-buffer drawn for it alone) the lists are empty: no
  // read-back, nothing built.
  double prepareTileLists(bool warmUpPass) {
    // The read-back waits for the G-buffer pass to be drawn; that wait is the pass's own time
    // (its timer counts it), not the lists': on llvmpipe it was 2.3-3.5 ms of theirs.
    if (!warmUpPass) gl::Finish();
    const auto t0 = Clock::now();
    const int w = settings.width, h = settings.height;
    // The normals too: with them a tile leaves out the occluder its pixels lie on (tile_lists.h).
    if (!warmUpPass) {
      readFloatRowsInto(gbufferFb, 0, w, h, tilePositions);
      readFloatRowsInto(gbufferFb, 1, w, h, tileNormals);
    }
    buildTileLists(shadowData, linearRecords, int(lights.linear.size()),
                   {warmUpPass ? nullptr : tilePositions.data(), w, h,
                    warmUpPass ? nullptr : tileNormals.data()},
                   tileSize(), tiles);
    const auto base = unsigned(shadowData.entries.size());
    for (GpuCell& c : tiles.cells) c.first += base;
    fillStorageAfter(cellBuffer, shadowData.cells, tiles.cells);
    fillStorageAfter(entryBuffer, shadowData.entries, tiles.entries);
    if (!warmUpPass) {
      bufferInfo.tileEntries = tiles.entries.size();
      bufferInfo.tileSize = tiles.tileSize;
    }
    checkGlError("tile lists");
    return msSince(t0);
  }

  // The prisms' chords, for the tiles' lists alone (appendPrismChords, tile_lists.cpp): made
  // once the lists are in use. True when made now (the occluders are then to be uploaded).
  bool makeChordsIfTiled() {
    if (!tilesActive() || chordsMade) return false;
    appendPrismChords(shadowData);
    chordsMade = true;
    return true;
  }

  // The scene's occluders (not uploaded: uploadOccluders).
  void gatherShadowOccluders() {
    shadowData = LightBuffers{};
    chordsMade = false;
    ReceiverGroups receivers;
    if (settings.shadows)
      shadowData.occluders = gatherOccluders(scene, &shadowData.solids, /*boxes=*/true,
                                             /*quads=*/true, &receivers);
    // A light buffer entry names its occluder in LINEA_ENTRY_INDEX's bits (types.glsl).
    if (shadowData.occluders.size() > std::size_t(shared::LINEA_ENTRY_INDEX))
      throw GpuError("the scene has " + std::to_string(shadowData.occluders.size()) +
                     " occluders; at most " + std::to_string(shared::LINEA_ENTRY_INDEX) +
                     " can cast shadows");
    shadowsActive = !shadowData.occluders.empty();
    // Once: a light's move does not change them.
    shadowScale = occluderScale(shadowData.occluders);
    shadowBounded = occluderBounds(shadowData.occluders, shadowLo, shadowHi);
    uploadReceiverGroups(receivers);
  }

  void uploadReceiverGroups(const ReceiverGroups& receivers) {
    // The G-buffer names a triangle in a float (gbuffer.frag): exact below 2^24.
    receiverGroupsActive = shadowsActive && !receivers.groups.empty() &&
                           2 * receivers.groups.size() <= std::size_t(maxTexels) &&
                           receivers.ofTriangle.size() <= std::size_t(maxTexels) &&
                           receivers.ofTriangle.size() < (std::size_t(1) << 24) - 2;
    bufferInfo.receiverGroups = receiverGroupsActive ? receivers.groups.size() : 0;
    if (!receiverGroupsActive) return;
    fillStorage(receiverGroupBuffer, receivers.groups);
    fillStorage(triangleGroupBuffer, receivers.ofTriangle);
    if (!receiverGroupTexels) {
      receiverGroupTexels = Texture(GL_TEXTURE_BUFFER);
      triangleGroupTexels = Texture(GL_TEXTURE_BUFFER);
    }
    gl::TextureBuffer(receiverGroupTexels.get(), GL_RGBA32UI, receiverGroupBuffer.get());
    gl::TextureBuffer(triangleGroupTexels.get(), GL_R32I, triangleGroupBuffer.get());
  }

  // Whether the lighting pass reads the shadow data through buffer textures (texelBuffers), as
  // the settings and the GL's limit allow; the views are made when first needed.
  void chooseTexelBuffers() {
    texelBuffers = settings.texelBuffers && maxTexels >= kTexelBufferElements;
    if (texelBuffers && !entryTexels) {
      occluderTexels = Texture(GL_TEXTURE_BUFFER);
      cellTexels = Texture(GL_TEXTURE_BUFFER);
      entryTexels = Texture(GL_TEXTURE_BUFFER);
    }
  }

  void applySettings(const RenderSettings& requested) {
    validate(requested);
    if (requested.reference != settings.reference)
      throw GpuError("the reference mode cannot change after the renderer was made");
    RenderSettings next = requested;
    if (next.sectors == 0) next.sectors = settings.sectors;  // the default, chosen once
    const RenderSettings prev = settings;
    settings = next;
    if (next.width != prev.width || next.height != prev.height) createTargets();
    if (next.texelBuffers != prev.texelBuffers) chooseTexelBuffers();
    const bool emissionChanged = next.emission != prev.emission;
    if (emissionChanged) sceneLinear = withEmission(sceneLinear, settings.emission, &scene);
    if (next.cheb.degree != prev.cheb.degree || next.cheb.eps != prev.cheb.eps || emissionChanged)
      buildChebTable();
    const bool shadowsChanged = next.shadows != prev.shadows;
    if (shadowsChanged) gatherShadowOccluders();
    if (shadowsChanged || emissionChanged || next.pointsPerLight != prev.pointsPerLight ||
        next.sectors != prev.sectors) {
      lights = lightsForMethod(sceneLinear, scene.pointLights, settings.pointsPerLight);
      uploadLights();
    }
    // With the lights as they now are (tilesActive asks for linear ones); the cells never list
    // the chords, so they may come after them.
    if (makeChordsIfTiled() || shadowsChanged) uploadOccluders();
    checkGlError("changing the settings");
  }

  // draw()'s timestamps, a ring of kDrawRing frames: a frame's are read two draws later, when
  // the GPU has almost always finished it, so that the CPU does not wait for the GPU every
  // frame (it waits only when the GPU falls more than two frames behind).
  static constexpr int kDrawRing = 3;
  struct DrawStamps {
    Query q[5];  // before the G-buffer, lighting (after its tile lists) and tonemap passes, after
    std::int64_t serial = -1;  // the draw() they time; -1: free
    double tileMs = 0.0;       // CPU
  };
  DrawStamps drawStamps[kDrawRing];
  std::int64_t drawSerial = 0;

  // The GPU times of a ring slot (waiting for them if need be); frees the slot.
  static FrameTimes readStamps(DrawStamps& d) {
    GLuint64 ns[5] = {};
    for (int i = 0; i < 5; ++i) gl::GetQueryObjectui64v(d.q[i].get(), GL_QUERY_RESULT, &ns[i]);
    auto ms = [&](int a, int b) { return ns[b] > ns[a] ? double(ns[b] - ns[a]) * 1e-6 : 0.0; };
    FrameTimes t;
    t.gbuffer = ms(0, 1);
    t.lighting = ms(4, 2);
    t.tonemap = ms(2, 3);
    t.tileLists = d.tileMs;
    t.gpuSerial = d.serial;
    d.serial = -1;
    return t;
  }

  FrameTimes draw(float exposure) {
    const auto t0 = Clock::now();
    const LightingOutputs outputs = drawOutputs();
    const LightingVariant& variant = lightingVariant(outputs, true);
    DrawStamps& slot = drawStamps[drawSerial % kDrawRing];
    if (slot.serial >= 0) readStamps(slot);  // only if nobody read it: never with draw() alone
    if (!slot.q[0].get())
      for (Query& q : slot.q) q = Query(GL_TIMESTAMP);
    gl::QueryCounter(slot.q[0].get(), GL_TIMESTAMP);
    gbufferPass();
    gl::QueryCounter(slot.q[1].get(), GL_TIMESTAMP);
    lightingPass(variant, outputs, settings.width, settings.height, false, &slot.q[4],
                 &slot.tileMs);
    gl::QueryCounter(slot.q[2].get(), GL_TIMESTAMP);
    tonemapPass(lBeauty.get(), exposure);
    gl::QueryCounter(slot.q[3].get(), GL_TIMESTAMP);
    checkGlError("drawing");
    const std::int64_t serial = drawSerial++;
    slot.serial = serial;
    FrameTimes t;
    DrawStamps& earlier = drawStamps[(serial + kDrawRing - 2) % kDrawRing];
    if (serial >= 2 && earlier.serial == serial - 2) t = readStamps(earlier);
    t.serial = serial;
    t.total = msSince(t0);
    t.warmUp = warmUpMs;
    return t;
  }

  std::vector<FrameTimes> finishDraws() {
    std::vector<DrawStamps*> pending;
    for (DrawStamps& d : drawStamps)
      if (d.serial >= 0) pending.push_back(&d);
    std::sort(pending.begin(), pending.end(),
              [](const DrawStamps* a, const DrawStamps* b) { return a->serial < b->serial; });
    std::vector<FrameTimes> out;
    for (DrawStamps* d : pending) out.push_back(readStamps(*d));
    return out;
  }

  FrameTextures textures() const {
    return {gPosition.get(), gNormal.get(), gDiffuse.get(), gSpecular.get(), lDiffuse.get(),
            lSpecular.get(), lBeauty.get(), lStats.get(),   ldr.get()};
  }

  // One Chebyshev fit per shininess value present in the scene's materials.
  void buildChebTable() {
    shininessOfSlot.clear();
    slotOfMaterial.clear();
    std::vector<float> values;  // of the materials some mesh uses
    for (const Mesh& m : scene.meshes)
      values.push_back(scene.materials.at(static_cast<std::size_t>(m.material)).shininess);
    if (values.empty()) values.push_back(1.0f);
    shininessOfSlot = distinctShininess(values);
    for (const Material& m : scene.materials) {
      const auto it = std::lower_bound(shininessOfSlot.begin(), shininessOfSlot.end(), m.shininess);
      const auto slot =
          std::min<std::ptrdiff_t>(it - shininessOfSlot.begin(), std::ssize(shininessOfSlot) - 1);
      slotOfMaterial.push_back(static_cast<int>(slot));  // unused materials: any valid slot
    }
    std::vector<ChebFit> fits;
    for (float n : shininessOfSlot) fits.push_back(fitSpecularLobe(n, settings.cheb));
    // The cylinder model's specular integrates cos^(n + 1) (linear_light.glsl): fits at n + 1
    // after the others, only where a light needs them.
    cylinderFitOffset = 0;
    const auto cylinder = [](const LinearLight& l) { return l.emission == Emission::cylinder; };
    if (std::any_of(sceneLinear.begin(), sceneLinear.end(), cylinder)) {
      cylinderFitOffset = int(shininessOfSlot.size());
      for (float n : shininessOfSlot)
        fits.push_back(fitSpecularLobe(n, Emission::cylinder, settings.cheb));
    }
    chebTable = makeChebTexture(packChebTable(fits));
  }
  void uploadGeometry() {
    std::vector<Vertex> vertices;
    std::vector<std::uint32_t> indices;
    std::size_t triangles = 0;
    for (const Mesh& m : scene.meshes) {
      const auto base = static_cast<std::uint32_t>(vertices.size());
      for (std::size_t i = 0; i < m.positions.size(); ++i)
        vertices.push_back({m.positions[i], m.normals[i], m.uvs.empty() ? glm::vec2(0) : m.uvs[i]});
      Draw d;
      d.firstIndex = indices.size();
      d.firstTriangle = triangles;
      triangles += m.indices.size() / 3;
      d.count = static_cast<GLsizei>(m.indices.size());
      d.material = m.material;
      for (std::uint32_t idx : m.indices) indices.push_back(base + idx);
      if (d.count > 0) draws.push_back(d);
    }
    vertexBuffer = Buffer::create();
    indexBuffer = Buffer::create();
    gl::NamedBufferStorage(
        vertexBuffer.get(),
        static_cast<GLsizeiptr>(std::max<std::size_t>(1, vertices.size()) * sizeof(Vertex)),
        vertices.empty() ? nullptr : vertices.data(), 0);
    gl::NamedBufferStorage(indexBuffer.get(),
                           static_cast<GLsizeiptr>(std::max<std::size_t>(1, indices.size()) * 4),
                           indices.empty() ? nullptr : indices.data(), 0);
    meshVao = vertexArrayOf(vertexBuffer, indexBuffer);
  }

  // The same vertex layout as the scene's meshes (the G-buffer program draws both).
  static VertexArray vertexArrayOf(const Buffer& vertices, const Buffer& indices) {
    VertexArray vao = VertexArray::create();
    gl::VertexArrayVertexBuffer(vao.get(), 0, vertices.get(), 0, sizeof(Vertex));
    gl::VertexArrayElementBuffer(vao.get(), indices.get());
    const GLuint offsets[3] = {offsetof(Vertex, position), offsetof(Vertex, normal),
                               offsetof(Vertex, uv)};
    const GLint sizes[3] = {3, 3, 2};
    for (GLuint a = 0; a < 3; ++a) {
      gl::EnableVertexArrayAttrib(vao.get(), a);
      gl::VertexArrayAttribFormat(vao.get(), a, sizes[a], GL_FLOAT, GL_FALSE, offsets[a]);
      gl::VertexArrayAttribBinding(vao.get(), a, 0);
    }
    return vao;
  }

  // Tubes of the lights where they are now. The mesh's size depends only on the number of
  // lights, so a move (setLinearLights) rewrites the buffers in place.
  void uploadLamps() {
    std::vector<Vertex> vertices;
    std::vector<std::uint32_t> indices;
    lampDraws.clear();
    for (const LinearLight& l : sceneLinear) {
      const LampMesh m = lampMesh(l);
      const auto base = static_cast<std::uint32_t>(vertices.size());
      for (std::size_t i = 0; i < m.positions.size(); ++i)
        vertices.push_back({m.positions[i], m.normals[i], glm::vec2(0.0f)});
      LampDraw d;
      d.firstIndex = indices.size();
      d.count = static_cast<GLsizei>(m.indices.size());
      // Beyond half float's largest value gbuffer.frag clamps it, as every emission.
      d.radiance = lampRadiance(l);
      for (std::uint32_t idx : m.indices) indices.push_back(base + idx);
      if (d.count > 0) lampDraws.push_back(d);
    }
    const auto vertexBytes = static_cast<GLsizeiptr>(vertices.size() * sizeof(Vertex));
    const auto indexBytes = static_cast<GLsizeiptr>(indices.size() * sizeof(std::uint32_t));
    if (vertices.empty()) return;
    if (lampVao.get() != 0) {
      gl::NamedBufferSubData(lampVertexBuffer.get(), 0, vertexBytes, vertices.data());
      return;  // indices depend on the light count alone
    }
    lampVertexBuffer = Buffer::create();
    lampIndexBuffer = Buffer::create();
    gl::NamedBufferStorage(lampVertexBuffer.get(), vertexBytes, vertices.data(),
                           GL_DYNAMIC_STORAGE_BIT);
    gl::NamedBufferStorage(lampIndexBuffer.get(), indexBytes, indices.data(), 0);
    lampVao = vertexArrayOf(lampVertexBuffer, lampIndexBuffer);
  }

  void uploadTextures() {
    for (const linea::Texture& t : scene.textures) {
      gpu::Texture tex(GL_TEXTURE_2D);
      const int levels = 1 + static_cast<int>(std::floor(std::log2(std::max(t.width, t.height))));
      gl::TextureStorage2D(tex.get(), levels, GL_SRGB8_ALPHA8, t.width, t.height);
      gl::PixelStorei(GL_UNPACK_ALIGNMENT, 1);
      gl::TextureSubImage2D(tex.get(), 0, 0, 0, t.width, t.height, GL_RGBA, GL_UNSIGNED_BYTE,
                            t.rgba.data());
      gl::GenerateTextureMipmap(tex.get());
      gl::TextureParameteri(tex.get(), GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
      gl::TextureParameteri(tex.get(), GL_TEXTURE_MAG_FILTER, GL_LINEAR);
      gl::TextureParameteri(tex.get(), GL_TEXTURE_WRAP_S, GL_REPEAT);
      gl::TextureParameteri(tex.get(), GL_TEXTURE_WRAP_T, GL_REPEAT);
      materialTextures.push_back(std::move(tex));
    }
  }

  // Puts `data` into the storage buffer (one zeroed element when it is empty: GL does not allow
  // empty buffer storage). While it fits, in place: animated lights rebuild the cells every
  // frame, and creating and deleting buffers each time makes the driver allocate and free
  // memory and re-validate every binding. When it does not, a new one with half again as much
  // headroom.
  template <typename T>
  static void fillStorage(StorageBuffer& b, const std::vector<T>& data) {
    const std::size_t count = std::max<std::size_t>(1, data.size());
    const std::vector<T> one(data.empty() ? 1 : 0, T{});
    const void* bytes = data.empty() ? one.data() : data.data();
    const std::size_t size = count * sizeof(T);
    if (!b.buffer.get() || size > b.capacity) {
      b.capacity = b.buffer.get() ? size + size / 2 : size;
      b.buffer = Buffer::create();
      gl::NamedBufferStorage(b.buffer.get(), static_cast<GLsizeiptr>(b.capacity), nullptr,
                             GL_DYNAMIC_STORAGE_BIT);
    }
    gl::NamedBufferSubData(b.buffer.get(), 0, static_cast<GLsizeiptr>(size), bytes);
  }

  // Puts `tail` after `head` (which fillStorage put there): only the tail while the buffer
  // holds both, as the tile lists change every frame and the light buffers seldom; both when
  // it must grow (with half again as much headroom).
  template <typename T>
  static void fillStorageAfter(StorageBuffer& b, const std::vector<T>& head,
                               const std::vector<T>& tail) {
    const std::size_t headBytes = head.size() * sizeof(T);
    const std::size_t size = std::max(headBytes + tail.size() * sizeof(T), sizeof(T));
    if (!b.buffer.get() || size > b.capacity) {
      b.capacity = size + size / 2;
      b.buffer = Buffer::create();
      gl::NamedBufferStorage(b.buffer.get(), static_cast<GLsizeiptr>(b.capacity), nullptr,
                             GL_DYNAMIC_STORAGE_BIT);
      if (headBytes > 0)
        gl::NamedBufferSubData(b.buffer.get(), 0, static_cast<GLsizeiptr>(headBytes), head.data());
    }
    if (!tail.empty())
      gl::NamedBufferSubData(b.buffer.get(), static_cast<GLintptr>(headBytes),
                             static_cast<GLsizeiptr>(tail.size() * sizeof(T)), tail.data());
  }

  void uploadOccluders() {
    // The occluders' counts alone (the cells' are uploadLights'): the chords may come later.
    bufferInfo.spheres = bufferInfo.boxes = bufferInfo.quads = bufferInfo.triangles = 0;
    const std::size_t listed = shadowData.occluders.size() - shadowData.chords;
    for (std::size_t i = 0; i < listed; ++i) {
      const int kind = shared::occluderKind(shadowData.occluders[i]);
      ++(kind == shared::LINEA_OCCLUDER_SPHERE ? bufferInfo.spheres
         : kind == shared::LINEA_OCCLUDER_BOX  ? bufferInfo.boxes
         : kind == shared::LINEA_OCCLUDER_QUAD ? bufferInfo.quads
                                               : bufferInfo.triangles);
    }
    bufferInfo.occluders = listed;
    bufferInfo.chords = shadowData.chords;
    fillStorage(occluderBuffer, shadowData.occluders);
  }

  // Builds every light's cells (CPU) and uploads the lights and the cells. Linear lights are
  // uploaded even for points:N, whose shadow rays walk their cells.
  void uploadLights() {
    const auto t0 = Clock::now();
    shadowData.cells.clear();
    shadowData.entries.clear();
    // Scene point lights walk the cells of a virtual segment through them (never shaded: the
    // records go after the scene's linear lights), along the direction to the scene's centre so
    // that the sectors slice the scene as the light sees it.
    std::vector<LightSegment> segments;
    for (const LinearLight& l : sceneLinear)
      segments.push_back(
          {l.a, l.b, false,
           shadowBounded ? endSlabWidth(shadowLo, shadowHi, l.a, l.b) : kDefaultEndSlab});
    const float halfLength = 1e-4f * std::max(glm::length(bounds.extent()), 1e-6f);
    std::vector<int> source = lights.pointSource;
    for (std::size_t k = 0; k < lights.points.size(); ++k) {
      if (source[k] >= 0 || !shadowsActive) continue;
      glm::vec3 axis = bounds.center() - lights.points[k].position;
      if (!(glm::length(axis) > halfLength)) axis = glm::vec3(0.0f, 1.0f, 0.0f);
      source[k] = int(segments.size());
      segments.push_back(pointLightSegment(lights.points[k].position, axis, halfLength));
    }
    const std::vector<int> first =
        shadowsActive ? appendLinearLightCells(shadowData, segments, settings.sectors)
                      : std::vector<int>(segments.size(), 0);
    std::vector<GpuLinearLight> lin;
    for (std::size_t i = 0; i < segments.size(); ++i) {
      lin.push_back(
          gpuLinearLight(segments[i].a, segments[i].b,
                         i < sceneLinear.size() ? sceneLinear[i].intensity : glm::vec3(0.0f),
                         first[i], settings.sectors, shadowScale, segments[i].endSlab));
      if (i < sceneLinear.size()) lin.back().intensity.w = float(sceneLinear[i].emission);
    }
    std::vector<GpuPointLight> pts;
    for (std::size_t k = 0; k < lights.points.size(); ++k) {
      // A points:N stand-in emits as the light it stands for (shadow.x names it).
      const int j = lights.pointSource[k];
      const float emission = j >= 0 ? float(sceneLinear[std::size_t(j)].emission) : 0.0f;
      pts.push_back({glm::vec4(lights.points[k].position, 1.0f),
                     glm::vec4(lights.points[k].intensity, emission),
                     glm::ivec4(std::max(source[k], 0), 0, 0, 0)});
    }
    firstCellsListed = false;
    for (std::size_t i = 0; i < segments.size() && shadowsActive && !firstCellsListed; ++i)
      firstCellsListed = listsAnythingFirst(shadowData, first[i], settings.sectors);
    bufferInfo.buildMs = msSince(t0);
    bufferInfo.cells = shadowData.cells.size();
    bufferInfo.entries = shadowData.entries.size();
    bufferInfo.bytes = shadowData.bytes();
    linearRecords = lin;
    fillStorage(linearLightBuffer, lin);
    fillStorage(pointLightBuffer, pts);
    fillStorage(cellBuffer, shadowData.cells);
    fillStorage(entryBuffer, shadowData.entries);
  }

  void setLinearLights(const std::vector<LinearLight>& moved) {
    if (moved.size() != sceneLinear.size())
      throw GpuError("setLinearLights: the number of linear lights cannot change");
    sceneLinear = withEmission(moved, settings.emission, &scene);
    lights = lightsForMethod(sceneLinear, scene.pointLights, settings.pointsPerLight);
    uploadLights();
    uploadLamps();
  }

  void createTargets() {
    const int w = settings.width, h = settings.height;
    GLint maxSize = 0;
    gl::GetIntegerv(GL_MAX_TEXTURE_SIZE, &maxSize);
    if (w > maxSize || h > maxSize)
      throw GpuError("image size " + std::to_string(w) + "x" + std::to_string(h) +
                     " exceeds the GL limit of " + std::to_string(maxSize));
    // Position and normal in full float: the shadow tests and narrow specular lobes (n = 10^4,
    // 0.01 rad wide) need them to float precision. The materials kd and ks are reflectances
    // of about [0, 1]: half floats keep them to 2^-11, far inside the 1/256 the images are
    // held to. Emission is half float too, clamped to its range by gbuffer.frag.
    gPosition = makeTexture2D(GL_RGBA32F, w, h);
    gNormal = makeTexture2D(GL_RGBA32F, w, h);
    gDiffuse = makeTexture2D(GL_RGBA16F, w, h);
    gSpecular = makeTexture2D(GL_RGBA16F, w, h);
    gEmission = makeTexture2D(GL_RGBA16F, w, h);
    gDepth = makeTexture2D(GL_DEPTH_COMPONENT32F, w, h);
    gbufferFb = Framebuffer::create();
    const Texture* gTargets[5] = {&gPosition, &gNormal, &gDiffuse, &gSpecular, &gEmission};
    GLenum bufs[5];
    for (int i = 0; i < 5; ++i) {
      gl::NamedFramebufferTexture(gbufferFb.get(), GL_COLOR_ATTACHMENT0 + i, gTargets[i]->get(), 0);
      bufs[i] = GL_COLOR_ATTACHMENT0 + i;
    }
    gl::NamedFramebufferTexture(gbufferFb.get(), GL_DEPTH_ATTACHMENT, gDepth.get(), 0);
    gl::NamedFramebufferDrawBuffers(gbufferFb.get(), 5, bufs);
    checkFramebuffer(gbufferFb, "G-buffer");

    // The lighting pass's beauty; its AOV and statistics targets are made when a pass first
    // writes them (ensureLightingTargets): 48 bytes a pixel that a render without --aov, or
    // linea view's picture, never allocates.
    lDiffuse = Texture();
    lSpecular = Texture();
    lStats = Texture();
    lBeauty = makeTexture2D(GL_RGBA32F, w, h);
    lightingFb = Framebuffer::create();
    gl::NamedFramebufferTexture(lightingFb.get(), GL_COLOR_ATTACHMENT2, lBeauty.get(), 0);

    ldr = makeTexture2D(GL_RGBA8, w, h);
    tonemapFb = Framebuffer::create();
    gl::NamedFramebufferTexture(tonemapFb.get(), GL_COLOR_ATTACHMENT0, ldr.get(), 0);
    gl::NamedFramebufferDrawBuffers(tonemapFb.get(), 1, bufs);
    checkFramebuffer(tonemapFb, "tonemap");
  }

  void ensureLightingTargets(const LightingOutputs& outputs) {
    const int w = settings.width, h = settings.height;
    auto attach = [&](Texture& t, int attachment) {
      t = makeTexture2D(GL_RGBA32F, w, h);
      gl::NamedFramebufferTexture(lightingFb.get(), GLenum(GL_COLOR_ATTACHMENT0 + attachment),
                                  t.get(), 0);
    };
    if (outputs.aovs && !lDiffuse.get()) {
      attach(lDiffuse, 0);
      attach(lSpecular, 1);
    }
    if (outputs.stats && !lStats.get()) attach(lStats, 3);
  }

  const Camera& camera() const {
    if (cameraOverride) return *cameraOverride;
    return scene.cameras.at(static_cast<std::size_t>(settings.camera));
  }

  void gbufferPass() {
    const float aspect = float(settings.width) / float(settings.height);
    const glm::mat4 clip = clipFromWorld(camera(), bounds, aspect);
    const GLuint prog = gbufferProgram.get();
    gl::BindFramebuffer(GL_FRAMEBUFFER, gbufferFb.get());
    gl::Viewport(0, 0, settings.width, settings.height);
    const float zero[4] = {0, 0, 0, 0};
    for (int i = 0; i < 5; ++i) gl::ClearNamedFramebufferfv(gbufferFb.get(), GL_COLOR, i, zero);
    gl::ClearNamedFramebufferfi(gbufferFb.get(), GL_DEPTH_STENCIL, 0, 1.0f, 0);
    gl::Enable(GL_DEPTH_TEST);
    gl::DepthFunc(GL_LESS);
    gl::DepthMask(GL_TRUE);
    gl::UseProgram(prog);
    const GbufferUniforms& u = gbufferUniforms;
    gl::ProgramUniformMatrix4fv(prog, u.clipFromWorld, 1, GL_FALSE, glm::value_ptr(clip));
    gl::BindVertexArray(meshVao.get());
    for (const Draw& d : draws) {
      gl::ProgramUniform1i(prog, u.firstTriangle,
                           receiverGroupsActive ? GLint(d.firstTriangle) : -1);
      const Material& m = scene.materials.at(static_cast<std::size_t>(d.material));
      gl::ProgramUniform3fv(prog, u.kd, 1, glm::value_ptr(m.kd));
      gl::ProgramUniform3fv(prog, u.ks, 1, glm::value_ptr(m.ks));
      gl::ProgramUniform3fv(prog, u.emission, 1, glm::value_ptr(m.emission));
      gl::ProgramUniform1f(prog, u.shininessSlot,
                           float(slotOfMaterial[static_cast<std::size_t>(d.material)]));
      const bool textured =
          m.baseColorTexture >= 0 && m.baseColorTexture < int(materialTextures.size());
      gl::ProgramUniform1i(prog, u.hasBaseColorTexture, textured ? 1 : 0);
      if (textured) gl::BindTextureUnit(0, materialTextures[std::size_t(m.baseColorTexture)].get());
      gl::ProgramUniform1i(prog, u.doubleSided, m.doubleSided ? 1 : 0);
      // glTF: single-sided materials are culled from behind.
      if (m.doubleSided) {
        gl::Disable(GL_CULL_FACE);
      } else {
        gl::Enable(GL_CULL_FACE);
        gl::CullFace(GL_BACK);
        gl::FrontFace(GL_CCW);
      }
      gl::DrawElements(GL_TRIANGLES, d.count, GL_UNSIGNED_INT,
                       reinterpret_cast<const void*>(d.firstIndex * sizeof(std::uint32_t)));
    }
    if (settings.drawLights && !lampDraws.empty()) {
      // Emission only: no material (the lighting pass skips slot -1), closed, culled from behind.
      const glm::vec3 none(0.0f);
      gl::ProgramUniform3fv(prog, u.kd, 1, glm::value_ptr(none));
      gl::ProgramUniform3fv(prog, u.ks, 1, glm::value_ptr(none));
      gl::ProgramUniform1f(prog, u.shininessSlot, kEmissionOnlySlot);
      gl::ProgramUniform1i(prog, u.hasBaseColorTexture, 0);
      gl::ProgramUniform1i(prog, u.doubleSided, 0);
      gl::ProgramUniform1i(prog, u.firstTriangle, -1);
      gl::Enable(GL_CULL_FACE);
      gl::CullFace(GL_BACK);
      gl::FrontFace(GL_CCW);
      gl::BindVertexArray(lampVao.get());
      for (const LampDraw& d : lampDraws) {
        gl::ProgramUniform3fv(prog, u.emission, 1, glm::value_ptr(d.radiance));
        gl::DrawElements(GL_TRIANGLES, d.count, GL_UNSIGNED_INT,
                         reinterpret_cast<const void*>(d.firstIndex * sizeof(std::uint32_t)));
      }
    }
    gl::Disable(GL_CULL_FACE);
    gl::Disable(GL_DEPTH_TEST);
  }

  // The lighting pass over the lower-left w x h pixels, in tiles of kLightingTile squared,
  // each its own scissored draw, submitted (glFlush) before the next: no single submission runs
  // long enough for a GPU watchdog (about 2 s on Windows and Linux drivers) to reset the device
  // on a slow GPU or a heavy scene.
  static constexpr int kLightingTile = 256;
  // With tile lists, they are built first (their CPU time in *tileMs; empty for a warm-up pass,
  // `warm`); `start` (a timestamp query) then marks where the pass itself begins.
  void lightingPass(const LightingVariant& v, const LightingOutputs& outputs, int w, int h,
                    bool warm, const Query* start = nullptr, double* tileMs = nullptr) {
    const double ms = tilesActive() ? prepareTileLists(warm) : 0.0;
    if (!tilesActive()) bufferInfo.tileSize = 0, bufferInfo.tileEntries = 0;
    if (tileMs) *tileMs = ms;
    if (start) gl::QueryCounter(start->get(), GL_TIMESTAMP);
    ensureLightingTargets(outputs);
    const GLuint prog = v.program.get();
    gl::BindFramebuffer(GL_FRAMEBUFFER, lightingFb.get());
    const GLenum drawBuffers[4] = {outputs.aovs ? GLenum(GL_COLOR_ATTACHMENT0) : GLenum(GL_NONE),
                                   outputs.aovs ? GLenum(GL_COLOR_ATTACHMENT1) : GLenum(GL_NONE),
                                   GL_COLOR_ATTACHMENT2,
                                   outputs.stats ? GLenum(GL_COLOR_ATTACHMENT3) : GLenum(GL_NONE)};
    gl::NamedFramebufferDrawBuffers(lightingFb.get(), 4, drawBuffers);
    checkFramebuffer(lightingFb, "lighting");
    gl::Viewport(0, 0, settings.width, settings.height);
    gl::UseProgram(prog);
    const Texture* inputs[5] = {&gPosition, &gNormal, &gDiffuse, &gSpecular, &gEmission};
    for (int i = 0; i < 5; ++i) gl::BindTextureUnit(GLuint(i), inputs[i]->get());
    gl::BindTextureUnit(shared::LINEA_TEXTURE_UNIT_CHEB, chebTable.get());
    if (receiverGroupsActive) {
      gl::BindTextureUnit(shared::LINEA_TEXTURE_UNIT_RECEIVER_GROUPS, receiverGroupTexels.get());
      gl::BindTextureUnit(shared::LINEA_TEXTURE_UNIT_TRIANGLE_GROUPS, triangleGroupTexels.get());
    }
    gl::BindBufferBase(GL_SHADER_STORAGE_BUFFER, shared::LINEA_SSBO_LINEAR_LIGHTS,
                       linearLightBuffer.get());
    gl::BindBufferBase(GL_SHADER_STORAGE_BUFFER, shared::LINEA_SSBO_POINT_LIGHTS,
                       pointLightBuffer.get());
    gl::BindBufferBase(GL_SHADER_STORAGE_BUFFER, shared::LINEA_SSBO_OCCLUDERS,
                       occluderBuffer.get());
    gl::BindBufferBase(GL_SHADER_STORAGE_BUFFER, shared::LINEA_SSBO_CELLS, cellBuffer.get());
    gl::BindBufferBase(GL_SHADER_STORAGE_BUFFER, shared::LINEA_SSBO_CELL_ENTRIES,
                       entryBuffer.get());
    if (texelBuffers) {
      const bool tiled = tilesActive();
      attachTexels(occluderTexels, GL_RGBA32UI, occluderBuffer,
                   shadowData.occluders.size() * (sizeof(GpuOccluder) / 16),
                   shared::LINEA_TEXTURE_UNIT_OCCLUDERS);
      attachTexels(cellTexels, GL_RG32UI, cellBuffer,
                   shadowData.cells.size() + (tiled ? tiles.cells.size() : 0),
                   shared::LINEA_TEXTURE_UNIT_CELLS);
      attachTexels(entryTexels, GL_RGBA32UI, entryBuffer,
                   shadowData.entries.size() + (tiled ? tiles.entries.size() : 0),
                   shared::LINEA_TEXTURE_UNIT_ENTRIES);
    }
    const glm::vec3 eye(camera().worldFromView[3]);
    gl::ProgramUniform3fv(prog, v.eyeWorld, 1, glm::value_ptr(eye));
    gl::ProgramUniform1i(prog, v.linearLightCount, int(lights.linear.size()));
    gl::ProgramUniform1i(prog, v.pointLightCount, int(lights.points.size()));
    gl::ProgramUniform1i(prog, v.cylinderFitOffset, cylinderFitOffset);
    gl::ProgramUniform1i(prog, v.tileCellBase, int(shadowData.cells.size()));
    gl::ProgramUniform1i(prog, v.tileSize, std::max(1, tiles.tileSize));
    gl::ProgramUniform1i(prog, v.tilesX, tiles.tilesX);
    gl::BindVertexArray(emptyVao.get());
    gl::Enable(GL_SCISSOR_TEST);
    for (int y = 0; y < h; y += kLightingTile) {
      for (int x = 0; x < w; x += kLightingTile) {
        gl::Scissor(x, y, std::min(kLightingTile, w - x), std::min(kLightingTile, h - y));
        gl::DrawArrays(GL_TRIANGLES, 0, 3);
        if (x + kLightingTile < w || y + kLightingTile < h) gl::Flush();
      }
    }
    gl::Disable(GL_SCISSOR_TEST);
  }

  // Views `buffer` as texels of `format` at `unit`, of which the pass reads the first `used`.
  // Past the GL's limit they cannot all be read: an error, not a partial image.
  void attachTexels(const Texture& view, GLenum format, const StorageBuffer& buffer,
                    std::size_t used, int unit) const {
    if (used > std::size_t(maxTexels))
      throw GpuError("the shadow data (" + std::to_string(used) +
                     " texels) exceed this GL's buffer texture limit of " +
                     std::to_string(maxTexels) + " texels");
    gl::TextureBuffer(view.get(), format, buffer.get());
    gl::BindTextureUnit(GLuint(unit), view.get());
  }

  void tonemapPass(GLuint beautyTexture, float exposure) {
    const GLuint prog = tonemapProgram.get();
    gl::BindFramebuffer(GL_FRAMEBUFFER, tonemapFb.get());
    gl::Viewport(0, 0, settings.width, settings.height);
    gl::UseProgram(prog);
    gl::BindTextureUnit(0, beautyTexture);
    gl::ProgramUniform1f(prog, tonemapExposure, exposure);
    gl::BindVertexArray(emptyVao.get());
    gl::DrawArrays(GL_TRIANGLES, 0, 3);
  }

  // --reference: the CPU shades the read-back G-buffer; the result replaces the lighting
  // pass's images and is uploaded for the tonemap pass.
  void shadeOnCpu(Frame& f) {
    reference::ShadingLights rl;
    for (const LinearLight& l : lights.linear)
      rl.linear.push_back({glm::dvec3(l.a), glm::dvec3(l.b), glm::dvec3(l.intensity), l.emission});
    for (std::size_t k = 0; k < lights.points.size(); ++k) {
      const PointLight& p = lights.points[k];
      const int j = lights.pointSource[k];
      glm::dvec3 axis(0.0);
      if (j >= 0 && sceneLinear[std::size_t(j)].emission == Emission::cylinder)
        axis = glm::normalize(glm::dvec3(sceneLinear[std::size_t(j)].b) -
                              glm::dvec3(sceneLinear[std::size_t(j)].a));
      rl.points.push_back({glm::dvec3(p.position), glm::dvec3(p.intensity), axis});
    }
    if (shadowsActive) rl.occluders = referenceOccluders(scene);
    reference::GBufferView g{f.width,     f.height,    f.position.data(), f.normal.data(),
                             f.kd.data(), f.ks.data(), &shininessOfSlot};
    const auto t0 = Clock::now();
    reference::shadeGBuffer(g, glm::dvec3(camera().worldFromView[3]), rl, f.diffuse, f.specular);
    f.times.referenceCpu = msSince(t0);
    const auto emission = readFloat(gbufferFb, 4, f.width, f.height);
    f.beauty.resize(f.diffuse.size());
    for (std::size_t i = 0; i < f.beauty.size(); ++i)
      f.beauty[i] = glm::vec4(glm::vec3(f.diffuse[i] + f.specular[i] + emission[i]), 1.0f);
    // Upload bottom row first, as GL expects.
    std::vector<glm::vec4> flipped(f.beauty.size());
    for (int y = 0; y < f.height; ++y)
      std::copy_n(f.beauty.begin() + std::ptrdiff_t(y) * f.width, f.width,
                  flipped.begin() + std::ptrdiff_t(f.height - 1 - y) * f.width);
    gl::TextureSubImage2D(lBeauty.get(), 0, 0, 0, f.width, f.height, GL_RGBA, GL_FLOAT,
                          flipped.data());
  }

  Frame render() {
    const auto t0 = Clock::now();
    Frame f;
    f.width = settings.width;
    f.height = settings.height;
    const LightingOutputs outputs = renderOutputs();
    const LightingVariant* variant = settings.reference ? nullptr : &lightingVariant(outputs, true);
    gl::QueryCounter(stamps[0].get(), GL_TIMESTAMP);
    gbufferPass();
    gl::QueryCounter(stamps[1].get(), GL_TIMESTAMP);
    gl::QueryCounter(stamps[5].get(), GL_TIMESTAMP);  // issued even when no pass follows
    if (variant)
      lightingPass(*variant, outputs, f.width, f.height, false, &stamps[5], &f.times.tileLists);
    gl::QueryCounter(stamps[2].get(), GL_TIMESTAMP);
    checkGlError("rendering");
    const auto tr = Clock::now();
    f.position = readFloat(gbufferFb, 0, f.width, f.height);
    // w names the triangle (gbuffer.frag); the position AOV's alpha is 1 where covered.
    for (glm::vec4& p : f.position) p.w = p.w > 0.0f ? 1.0f : 0.0f;
    f.normal = readFloat(gbufferFb, 1, f.width, f.height);
    if (settings.reference) {
      // Only the CPU shading needs the materials back.
      f.kd = readFloat(gbufferFb, 2, f.width, f.height);
      f.ks = readFloat(gbufferFb, 3, f.width, f.height);
      shadeOnCpu(f);
    } else {
      if (outputs.aovs) {
        f.diffuse = readFloat(lightingFb, 0, f.width, f.height);
        f.specular = readFloat(lightingFb, 1, f.width, f.height);
      }
      f.beauty = readFloat(lightingFb, 2, f.width, f.height);
      const auto stats = readFloat(lightingFb, 3, f.width, f.height);
      f.occludersTested.resize(stats.size());
      double sum = 0.0;
      std::size_t covered = 0;
      for (std::size_t i = 0; i < stats.size(); ++i) {
        f.occludersTested[i] = stats[i].x;
        if (f.position[i].w == 0.0f) continue;
        sum += stats[i].x;
        ++covered;
        f.overflowedPixels += stats[i].y > 0.0f;
        f.truncatedPixels += stats[i].z > 0.0f;
      }
      f.meanOccludersTested = covered ? sum / double(covered) : 0.0;
    }
    f.exposure =
        settings.exposure ? *settings.exposure : autoExposure(f.beauty, f.position, f.normal);
    // The shading normal AOV is 0 on the background; strip the slot index from w.
    for (std::size_t i = 0; i < f.normal.size(); ++i)
      f.normal[i] =
          f.position[i].w == 0.0f ? glm::vec4(0.0f) : glm::vec4(glm::vec3(f.normal[i]), 1.0f);
    gl::QueryCounter(stamps[3].get(), GL_TIMESTAMP);
    tonemapPass(lBeauty.get(), f.exposure);
    gl::QueryCounter(stamps[4].get(), GL_TIMESTAMP);
    f.rgba8.resize(std::size_t(f.width) * f.height * 4);
    std::vector<std::uint8_t> rows(f.rgba8.size());
    gl::NamedFramebufferReadBuffer(tonemapFb.get(), GL_COLOR_ATTACHMENT0);
    gl::BindFramebuffer(GL_READ_FRAMEBUFFER, tonemapFb.get());
    gl::PixelStorei(GL_PACK_ALIGNMENT, 1);
    gl::ReadPixels(0, 0, f.width, f.height, GL_RGBA, GL_UNSIGNED_BYTE, rows.data());
    const std::size_t stride = std::size_t(f.width) * 4;
    for (int y = 0; y < f.height; ++y)
      std::copy_n(rows.begin() + std::ptrdiff_t(y * stride), stride,
                  f.rgba8.begin() + std::ptrdiff_t((f.height - 1 - y) * stride));
    checkGlError("readback");
    f.times.readback = msSince(tr) - f.times.referenceCpu;
    GLuint64 ns[6] = {};
    for (int i = 0; i < 6; ++i) gl::GetQueryObjectui64v(stamps[i].get(), GL_QUERY_RESULT, &ns[i]);
    auto ms = [&](int a, int b) { return ns[b] > ns[a] ? double(ns[b] - ns[a]) * 1e-6 : 0.0; };
    f.times.gbuffer = ms(0, 1);
    f.times.lighting = settings.reference ? 0.0 : ms(5, 2);
    f.times.tonemap = ms(3, 4);
    f.times.total = msSince(t0);
    f.times.warmUp = warmUpMs;
    return f;
  }
};

Renderer::Renderer(const Scene& scene, const RenderSettings& settings)
    : impl_(std::make_unique<Impl>(scene, settings)) {
  if (scene.cameras.empty()) throw GpuError("scene has no camera (call completeScene first)");
  if (settings.camera < 0 || settings.camera >= int(scene.cameras.size()))
    throw GpuError("camera index out of range");
}
Renderer::~Renderer() = default;
Frame Renderer::render() {
  return impl_->render();
}
const std::vector<float>& Renderer::shininessSlots() const {
  return impl_->shininessOfSlot;
}
const LightBufferInfo& Renderer::lightBufferInfo() const {
  return impl_->bufferInfo;
}
void Renderer::setCamera(const Camera& camera) {
  impl_->cameraOverride = camera;
}
void Renderer::setSettings(const RenderSettings& settings) {
  impl_->applySettings(settings);
}
const RenderSettings& Renderer::settings() const {
  return impl_->settings;
}
FrameTimes Renderer::draw(float exposure) {
  return impl_->draw(exposure);
}
std::vector<FrameTimes> Renderer::finishDraws() {
  return impl_->finishDraws();
}
FrameTextures Renderer::textures() const {
  return impl_->textures();
}
void Renderer::setLinearLights(const std::vector<LinearLight>& lights) {
  impl_->setLinearLights(lights);
}

}  // namespace linea::gpu
