#include "apps/scene_setup.h"

#include <algorithm>
#include <cstdio>

#include "core/chebyshev.h"
#include "core/light_buffer.h"
#include "core/tile_lists.h"
#include "io/image_io.h"
#include "scene/nff_loader.h"
#include "scene/occluders.h"
#include "scene/scene_defaults.h"

namespace linea::app {

float userCameraNear(const Bounds& b) {
  return b.empty() ? 0.01f : std::max(1e-4f * glm::length(b.extent()), 1e-6f);
}

Scene prepareScene(const RenderOptions& o) {
  Scene scene = loadScene(o.scene);
  for (const AddedLight& a : o.addedLights) {
    LinearLight l;
    l.name = "added";
    l.a = a.a;
    l.b = a.b;
    l.intensity = glm::vec3(a.intensity);
    l.radius = a.radius;
    scene.linearLights.push_back(l);
  }
  if (o.lookFrom) {
    Camera cam = lookAtCamera(*o.lookFrom, *o.lookAt, glm::dvec3(0.0, 1.0, 0.0),
                              glm::radians(o.fovDegrees > 0.0f ? o.fovDegrees : 60.0f));
    cam.znear = userCameraNear(scene.bounds());
    cam.name = "--look-from";
    scene.cameras.insert(scene.cameras.begin(), cam);
  }
  completeScene(scene, o.camera);
  if (o.camera >= static_cast<int>(scene.cameras.size()))
    throw SceneError(o.scene, "--camera " + std::to_string(o.camera) + ": the scene has " +
                                  std::to_string(scene.cameras.size()) + " camera(s)");
  return scene;
}

gpu::RenderSettings renderSettingsOf(const RenderOptions& o) {
  gpu::RenderSettings rs;
  rs.width = o.width;
  rs.height = o.height;
  rs.camera = o.camera;
  rs.cheb.degree = o.chebDegree;
  rs.cheb.eps = o.chebEps > 0.0 ? o.chebEps : chebEpsForDegree(o.chebDegree);
  rs.pointsPerLight = o.pointsPerLight;
  rs.shadows = o.shadows;
  rs.drawLights = o.drawLights;
  rs.sectors = o.sectors > 0 ? o.sectors : 0;  // 0: the renderer's default for what it gathers
  rs.tileSize = o.tileSize;  // -1: the renderer's default for the sectors and the GL renderer
  rs.emission = o.emission;
  rs.reference = o.reference;
  rs.exposure = o.exposure;
  return rs;
}

void printNotes(const Scene& scene, const std::string& file) {
  for (const std::string& note : scene.notes)
    std::fprintf(stderr, "linea: note: %s: %s\n", file.c_str(), note.c_str());
}

int runOnGpu(const std::function<int()>& body) {
  try {
    return body();
  } catch (const gpu::BackendChoiceError& e) {
    std::fprintf(stderr, "linea: error: %s\n", e.what());
    return 2;
  } catch (const gpu::GpuError& e) {
    std::fprintf(stderr, "linea: error: %s\n", e.what());
  } catch (const ImageError& e) {
    std::fprintf(stderr, "linea: error: %s\n", e.what());
  }
  return 1;
}

}  // namespace linea::app
