// The std430 layouts of shaders/lib/types.glsl, checked on the C++ side (one definition each).
#pragma once

#include <cstddef>

#include "core/shared_math.h"

namespace linea::gpu {

using shared::GpuCell;
using shared::GpuCellEntry;
using shared::GpuLinearLight;
using shared::GpuOccluder;
using shared::GpuPointLight;
using shared::GpuReceiverGroup;

static_assert(sizeof(GpuLinearLight) == 144, "std430 GpuLinearLight is 8 vec4 and an ivec4");
static_assert(offsetof(GpuLinearLight, a) == 0);
static_assert(offsetof(GpuLinearLight, b) == 16);
static_assert(offsetof(GpuLinearLight, ab) == 32);
static_assert(offsetof(GpuLinearLight, u) == 48);
static_assert(offsetof(GpuLinearLight, uErr) == 64);
static_assert(offsetof(GpuLinearLight, intensity) == 80);
static_assert(offsetof(GpuLinearLight, e1) == 96);
static_assert(offsetof(GpuLinearLight, e2) == 112);
static_assert(offsetof(GpuLinearLight, cells) == 128);
static_assert(sizeof(GpuPointLight) == 48, "std430 GpuPointLight is 2 vec4 and an ivec4");
static_assert(offsetof(GpuPointLight, position) == 0);
static_assert(offsetof(GpuPointLight, intensity) == 16);
static_assert(offsetof(GpuPointLight, shadow) == 32);
static_assert(sizeof(GpuOccluder) == 48, "std430 GpuOccluder is 3 vec4");
static_assert(offsetof(GpuOccluder, p1) == 16);
static_assert(offsetof(GpuOccluder, p2) == 32);
static_assert(sizeof(GpuCell) == 8, "std430 GpuCell is 2 uint");
static_assert(offsetof(GpuCell, count) == 4);
static_assert(sizeof(GpuCellEntry) == 16, "std430 GpuCellEntry is a uint, a float and two uint");
static_assert(offsetof(GpuCellEntry, axisDistance) == 4);
static_assert(offsetof(GpuCellEntry, axialExtent) == 8);
static_assert(offsetof(GpuCellEntry, farAndArc) == 12);
// Read as two RGBA32UI texels (lighting.frag, receiverGroupAt).
static_assert(sizeof(GpuReceiverGroup) == 32, "GpuReceiverGroup is a vec4, 2 uint and 2 float");
static_assert(offsetof(GpuReceiverGroup, first) == 16);
static_assert(offsetof(GpuReceiverGroup, count) == 20);
static_assert(offsetof(GpuReceiverGroup, lo) == 24);
static_assert(offsetof(GpuReceiverGroup, hi) == 28);

}  // namespace linea::gpu
