// What `linea render` and `linea view` do alike before the GPU: load the scene, add the lights
// and the camera of the command line, complete it (DESIGN.md section 4), and turn the options
// into renderer settings.
#pragma once

#include <functional>
#include <string>

#include "apps/options.h"
#include "gpu/renderer.h"
#include "scene/scene.h"

namespace linea::app {

// Throws SceneError (exit status 2) for a bad scene or a camera index it does not have.
Scene prepareScene(const RenderOptions& o);

// The near plane of a camera of the user's: a ten-thousandth of the scene's size, whatever its
// units.
float userCameraNear(const Bounds& b);

gpu::RenderSettings renderSettingsOf(const RenderOptions& o);

// The scene's notes (what was skipped or added), one `linea: note:` line each on stderr.
void printNotes(const Scene& scene, const std::string& file);

// Runs the GPU part of a command: a GpuError or an ImageError becomes one line on stderr and
// exit status 1 (DESIGN.md section 4), a BackendChoiceError (a backend or device this machine
// lacks) status 2; otherwise the body's status.
int runOnGpu(const std::function<int()>& body);

}  // namespace linea::app
