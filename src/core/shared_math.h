// The C++ build of the per-fragment math in shaders/lib/ (DESIGN.md section 5): the very
// functions the GPU runs, compiled by the C++ compiler with GLM in float precision.
#pragma once

#include <glm/glm.hpp>

namespace linea::shared {
using namespace glm;

// The C++ half of the two-line prelude (the GLSL half is shaders/lib/prelude.glsl).
#define OUT(T) T&
#define INOUT(T) T&

#include "shaders/lib/types.glsl"

// The functions get internal linkage (each TU its own copy, as each shader has), so that the
// GLSL text needs no C++-only qualifiers.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
namespace {
// The order matters (each file uses the ones before it), so clang-format must not sort them.
// clang-format off
#include "shaders/lib/safe_math.glsl"
#include "shaders/lib/chebyshev.glsl"
#include "shaders/lib/linear_light.glsl"
// clang-format on
}  // namespace
#pragma GCC diagnostic pop

#undef OUT
#undef INOUT
}  // namespace linea::shared
