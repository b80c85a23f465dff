// The occluders of a scene (DESIGN.md section 3): every triangle of every mesh that casts
// shadows, and the exact spheres. CPU only.
#pragma once

#include <vector>

#include "core/light_buffer.h"
#include "core/reference_visibility.h"
#include "scene/scene.h"

namespace linea {

// For the GPU's light buffers; triangles with no area are left out (they hide nothing).
std::vector<GpuOccluder> gatherOccluders(const Scene& scene);

// The same occluders in double precision for the ray-sampled reference.
reference::Occluders referenceOccluders(const Scene& scene);

}  // namespace linea
