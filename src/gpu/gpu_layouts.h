// The std430 layouts of shaders/lib/types.glsl, checked on the C++ side (one definition each).
#pragma once

#include <cstddef>

#include "core/shared_math.h"

namespace linea::gpu {

using shared::GpuLinearLight;
using shared::GpuPointLight;

static_assert(sizeof(GpuLinearLight) == 48, "std430 GpuLinearLight is 3 vec4");
static_assert(offsetof(GpuLinearLight, a) == 0);
static_assert(offsetof(GpuLinearLight, b) == 16);
static_assert(offsetof(GpuLinearLight, intensity) == 32);
static_assert(sizeof(GpuPointLight) == 32, "std430 GpuPointLight is 2 vec4");
static_assert(offsetof(GpuPointLight, position) == 0);
static_assert(offsetof(GpuPointLight, intensity) == 16);

}  // namespace linea::gpu
