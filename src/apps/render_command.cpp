// `linea render`: load, complete, render headless, write PNG (+ AOVs) atomically.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "apps/commands.h"
#include "apps/options.h"
#include "apps/scene_setup.h"
#include "core/shared_math.h"
#include "gpu/context.h"
#include "gpu/renderer.h"
#include "io/image_io.h"

namespace linea::app {

namespace {

ImageF toImage(const std::vector<glm::vec4>& px, int w, int h) {
  ImageF img;
  img.width = w;
  img.height = h;
  img.channels = 4;
  img.pixels.resize(px.size() * 4);
  for (std::size_t i = 0; i < px.size(); ++i)
    for (int c = 0; c < 4; ++c) img.pixels[i * 4 + c] = px[i][c];
  return img;
}

std::string defaultOutput(const std::string& scene) {
  return std::filesystem::path(scene).stem().string() + ".png";
}

bool endsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         std::equal(suffix.rbegin(), suffix.rend(), s.rbegin(),
                    [](char a, char b) { return std::tolower(a) == std::tolower(b); });
}

nlohmann::json frameJson(const Scene& scene, const gpu::Frame& f, const RenderOptions& o,
                         const gpu::Context& ctx, double loadMs, const gpu::Renderer& renderer) {
  const gpu::LightBufferInfo& lb = renderer.lightBufferInfo();
  std::size_t triangles = scene.triangleCount();
  nlohmann::json j;
  j["scene"] = {{"file", scene.sourceFile},
                {"triangles", triangles},
                {"spheres", scene.spheres.size()},
                {"linear_lights", scene.linearLights.size()},
                {"point_lights", scene.pointLights.size()},
                {"materials", scene.materials.size()},
                {"shininess_values", renderer.shininessSlots().size()},
                {"meshes", scene.meshes.size()}};
  j["settings"] = {{"width", o.width},
                   {"height", o.height},
                   {"camera", o.camera},
                   {"method", o.pointsPerLight > 0 ? "points:" + std::to_string(o.pointsPerLight)
                                                   : std::string("analytic")},
                   {"cheb_degree", o.chebDegree},
                   {"cheb_eps", o.chebEps > 0.0 ? o.chebEps : chebEpsForDegree(o.chebDegree)},
                   {"shadows", o.shadows},
                   {"draw_lights", o.drawLights},
                   {"sectors", renderer.settings().sectors},  // defaultSectors unless named
                   {"tile_size", lb.tileSize},                // defaultTileSize unless named
                   {"emission", o.emission ? emissionName(*o.emission) : "scene"},
                   {"reference", o.reference},
                   {"exposure", f.exposure}};
  j["times_ms"] = {{"load", loadMs},
                   {"gbuffer", f.times.gbuffer},
                   {"lighting", o.reference ? f.times.referenceCpu : f.times.lighting},
                   {"tonemap", f.times.tonemap},
                   {"readback", f.times.readback},
                   {"light_buffer_build", lb.buildMs},
                   {"tile_lists", f.times.tileLists},
                   {"shader_warm_up", f.times.warmUp},
                   {"total", f.times.total}};
  j["shadows"] = {{"occluders", lb.occluders},
                  {"occluder_triangles", lb.triangles},
                  {"occluder_spheres", lb.spheres},
                  {"occluder_boxes", lb.boxes},
                  {"occluder_quads", lb.quads},
                  {"prism_chords", lb.chords},
                  {"receiver_groups", lb.receiverGroups},
                  {"cells", lb.cells},
                  {"cell_entries", lb.entries},
                  {"light_buffer_bytes", lb.bytes},
                  {"tile_list_entries", lb.tileEntries},
                  {"mean_occluders_tested", f.meanOccludersTested},
                  {"overflowed_pixels", f.overflowedPixels},
                  {"truncated_pixels", f.truncatedPixels}};
  j["renderer"] = ctx.renderer();
  j["gl_version"] = ctx.glVersion();
  j["platform"] = ctx.platform();
  j["gl_reset_notification"] = ctx.resetNotification();
  return j;
}

}  // namespace

int renderCommand(const std::vector<std::string>& args) {
  RenderOptions o;
  try {
    o = parseRenderOptions(args);
  } catch (const UsageError& e) {
    std::fprintf(stderr, "linea: error: %s\n", e.what());
    return 2;
  }
  if (o.help) {
    std::fputs(renderUsage().c_str(), stdout);
    return 0;
  }
  if (o.listDevices)
    return runOnGpu([] {
      std::fputs(gpu::eglDeviceListing(gpu::probeEglDevices()).c_str(), stdout);
      return 0;
    });
  if (o.output.empty()) o.output = defaultOutput(o.scene);
  if (!endsWith(o.output, ".png")) {
    std::fprintf(stderr, "linea: error: %s: the output must be a .png (EXR AOVs: --aov DIR)\n",
                 o.output.c_str());
    return 2;
  }

  // Load (CPU only), then complete with what DESIGN.md promises for missing parts.
  const auto t0 = std::chrono::steady_clock::now();
  Scene scene;
  try {
    scene = prepareScene(o);
  } catch (const SceneError& e) {
    std::fprintf(stderr, "linea: error: %s\n", e.what());
    return 2;
  }
  const double loadMs =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  printNotes(scene, o.scene);
  gpu::RenderSettings rs = renderSettingsOf(o);
  rs.aovOutputs = !o.aovDir.empty();  // the lighting pass writes diffuse and specular for --aov

  return runOnGpu([&] {
    auto ctx = gpu::createHeadlessContext(o.backend, o.device);
    gpu::Renderer renderer(scene, rs);
    if (o.reference)
      std::fprintf(stderr, "linea: shading %dx%d pixels on the CPU by adaptive quadrature...\n",
                   o.width, o.height);
    const gpu::Frame f = renderer.render();
    if (f.overflowedPixels > 0)
      std::fprintf(stderr,
                   "linea: note: %s: %zu pixel(s) saw more visible pieces of a light than %d "
                   "walks of its cells take; the rest of that light was treated as hidden\n",
                   o.scene.c_str(), f.overflowedPixels, shared::LINEA_MAX_SHADOW_WALKS);

    if (f.truncatedPixels > 0)
      std::fprintf(stderr,
                   "linea: note: %s: %zu pixel(s) met more than %d light buffer entries for one "
                   "light; the walk stopped there, so light may pass what was not tested "
                   "(try more --sectors)\n",
                   o.scene.c_str(), f.truncatedPixels, shared::LINEA_MAX_LIGHT_ENTRIES);
    OutputBatch batch;
    Image8 ldr;
    ldr.width = f.width;
    ldr.height = f.height;
    ldr.channels = 4;
    ldr.pixels = f.rgba8;
    batch.addPng(o.output, ldr);
    if (!o.aovDir.empty()) {
      std::error_code ec;
      std::filesystem::create_directories(o.aovDir, ec);
      const std::filesystem::path dir(o.aovDir);
      batch.addExr((dir / "beauty.exr").string(), toImage(f.beauty, f.width, f.height));
      batch.addExr((dir / "diffuse.exr").string(), toImage(f.diffuse, f.width, f.height));
      batch.addExr((dir / "specular.exr").string(), toImage(f.specular, f.width, f.height));
      // position.exr keeps its alpha: 1 where a surface was drawn, 0 on the background.
      batch.addExr((dir / "position.exr").string(), toImage(f.position, f.width, f.height), 4);
      batch.addExr((dir / "normal.exr").string(), toImage(f.normal, f.width, f.height));
    }
    batch.commit();
    std::fprintf(stderr, "linea: wrote %s (%dx%d, %s, %.1f ms, %s)%s%s\n", o.output.c_str(),
                 f.width, f.height, o.reference ? "reference" : "analytic", f.times.total,
                 ctx->description().c_str(), o.aovDir.empty() ? "" : " and AOVs in ",
                 o.aovDir.c_str());
    if (o.json) std::printf("%s\n", frameJson(scene, f, o, *ctx, loadMs, renderer).dump(2).c_str());
    return 0;
  });
}

}  // namespace linea::app
