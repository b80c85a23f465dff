// The deferred renderer: G-buffer pass, lighting pass (all linear and point lights), tonemap,
// readback. Needs a current GL 4.5 context (gpu/context.h).
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "core/chebyshev.h"
#include "gpu/gl_objects.h"
#include "scene/scene.h"

namespace linea::gpu {

struct RenderSettings {
  int width = 640;
  int height = 480;
  int camera = 0;
  ChebSettings cheb;
  int pointsPerLight = 0;            // 0: analytic; N: each linear light as N point lights
  bool shadows = true;               // visibility against every occluder (--no-shadows: off)
  bool drawLights = true;            // the linear lights' tubes, emission only (scene/lamps.h)
  int sectors = 72;                  // S, angular sectors of each linear light buffer; 0: the
                                     // default for the occluders the renderer gathers
                                     // (defaultSectors), which settings() then reports
  int tileSize = -1;                 // linear lights' occluders gathered per screen tile of this
                                     // many pixels squared (core/tile_lists.h); 0: each fragment
                                     // walks its light's own cells; -1: defaultTileSize for the
                                     // sectors and the GL renderer (LightBufferInfo::tileSize)
  bool reference = false;            // shade the G-buffer on the CPU by adaptive quadrature
  bool visibleFraction = false;      // stats.w: the first light's visible fraction (an extra
                                     // unshadowed evaluation per fragment; linea view's debug view)
  bool aovOutputs = true;            // the lighting pass writes the diffuse and specular targets
                                     // (Frame::diffuse, specular; linea view's debug views need
                                     // them and draw()'s statistics too); off, it writes less and
                                     // the targets are not allocated
  bool texelBuffers = true;          // the lighting pass reads the shadow data through buffer
                                     // textures where the GL's hold it (false: from the storage
                                     // buffers; the same image)
  std::optional<float> exposure;     // linear multiplier; automatic when empty
  std::optional<Emission> emission;  // --emission: every linear light's model (empty: each its
                                     // own, as the scene says)
};

// GPU times of each pass from GL timer queries, and wall-clock times, in milliseconds.
struct FrameTimes {
  double gbuffer = 0.0;
  double lighting = 0.0;
  double tonemap = 0.0;
  double referenceCpu = 0.0;  // --reference: CPU shading time (replaces the lighting pass)
  double readback = 0.0;
  double tileLists = 0.0;  // CPU: reading the positions back, building the tile lists, uploading
  double total = 0.0;
  double warmUp = 0.0;  // compiling shaders at their first draw, before the frame (not in total)
  // draw(): gbuffer, lighting and tonemap are the GPU times of an earlier draw(), gpuSerial
  // (read two draws later, so that the CPU need not wait for the GPU; -1 and zero times while
  // none is due); serial numbers this draw() (0, 1, ...). finishDraws() gives the rest.
  std::int64_t serial = -1;
  std::int64_t gpuSerial = -1;
};

// What the light buffers hold (all lights together) and what building them took.
struct LightBufferInfo {
  std::size_t occluders = 0;
  std::size_t triangles = 0;
  std::size_t spheres = 0;
  std::size_t boxes = 0;   // box meshes, each one occluder (scene/occluders.h, boxOf)
  std::size_t quads = 0;   // pairs of a mesh's triangles, each one occluder (gatherOccluders)
  std::size_t chords = 0;  // prisms' chords, for the tiles' lists (appendPrismChords), apart
  std::size_t receiverGroups = 0;  // planes of the meshes' faces (scene/occluders.h), 0: unused
  std::size_t cells = 0;
  std::size_t entries = 0;
  std::size_t bytes = 0;        // the light buffers' occluders, cells and entries (not the tiles')
  double buildMs = 0.0;         // CPU time of the last build (all lights)
  int tileSize = 0;             // the tile size in use (RenderSettings::tileSize resolved)
  std::size_t tileEntries = 0;  // the last frame's tile lists
};

// The renderer's targets after draw(), for a display pass of its own (linea view's debug
// views). Owned by the renderer; valid until the next setSettings that resizes.
struct FrameTextures {
  GLuint position = 0, normal = 0, kd = 0, ks = 0;  // G-buffer (normal.w: shininess slot)
  GLuint diffuse = 0, specular = 0, beauty = 0;     // lighting pass, linear, before exposure
  GLuint stats = 0;  // x: occluders tested, y: overflowed, z: truncated, w: first light visible
  GLuint ldr = 0;    // tonemapped RGBA8
};

// One rendered frame, every image with its first row at the top.
struct Frame {
  int width = 0;
  int height = 0;
  std::vector<glm::vec4> beauty, diffuse, specular, position, normal;
  std::vector<glm::vec4> kd, ks;       // read back for --reference only
  std::vector<float> occludersTested;  // per pixel, summed over lights (0 for --reference)
  double meanOccludersTested = 0.0;    // over covered pixels
  std::size_t overflowedPixels = 0;    // pixels that needed more than LINEA_MAX_SHADOW_WALKS walks
  std::size_t truncatedPixels = 0;     // pixels whose walk hit LINEA_MAX_LIGHT_ENTRIES
  std::vector<std::uint8_t> rgba8;
  float exposure = 1.0f;
  FrameTimes times;
};

// The lights as the GPU sees them for a method: with pointsPerLight = N each linear light
// becomes N point lights at the midpoints of N equal sub-segments, intensity I L / N each.
struct LightSet {
  std::vector<LinearLight> linear;
  std::vector<PointLight> points;
  std::vector<int> pointSource;  // per point: the scene linear light it stands for, or -1
};
LightSet lightsForMethod(const std::vector<LinearLight>& linear,
                         const std::vector<PointLight>& points, int pointsPerLight);
inline LightSet lightsForMethod(const Scene& scene, int pointsPerLight) {
  return lightsForMethod(scene.linearLights, scene.pointLights, pointsPerLight);
}

// The packed Chebyshev table (packChebTable) as a 1D R32F texture.
Texture makeChebTexture(const std::vector<float>& table);

// clipFromWorld of a scene camera for an image aspect ratio; far plane from the bounds.
glm::mat4 clipFromWorld(const Camera& cam, const Bounds& bounds, float aspect);

// The exposure that maps the 99th percentile of covered pixels' luminance to 0.8 (before the
// filmic curve), 1 if the image is black. Pixels that only emit (the lights' tubes: G-buffer
// normal.w, the shininess slot, is -1) do not count: drawing the lamps leaves it unchanged.
float autoExposure(const std::vector<glm::vec4>& beauty, const std::vector<glm::vec4>& position,
                   const std::vector<glm::vec4>& normal);

class Renderer {
 public:
  Renderer(const Scene& scene, const RenderSettings& settings);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  Frame render();
  const std::vector<float>& shininessSlots() const;
  const LightBufferInfo& lightBufferInfo() const;

  // A walkthrough (linea view) changes the camera and the settings between frames and draws
  // without reading back. setSettings rebuilds only what changed (targets for the size, the
  // Chebyshev table, occluders, light buffers); the camera index is ignored once setCamera
  // was called, and `reference` cannot change.
  void setCamera(const Camera& camera);
  void setSettings(const RenderSettings& settings);
  const RenderSettings& settings() const;
  // The G-buffer, lighting and tonemap passes at `exposure`. Does not wait for the GPU: the GPU
  // times it returns are those of the draw() two calls earlier (FrameTimes::gpuSerial).
  FrameTimes draw(float exposure);
  // Waits for the GPU times of the draws that draw() has not returned yet, oldest first.
  std::vector<FrameTimes> finishDraws();
  FrameTextures textures() const;

  // Moves the scene's linear lights (same count, as a walkthrough's animation does) and
  // rebuilds their light buffers.
  void setLinearLights(const std::vector<LinearLight>& lights);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace linea::gpu
