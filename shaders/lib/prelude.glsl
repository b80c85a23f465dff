// GLSL side of the GLSL/C++ common subset (DESIGN.md section 5). The C++ side is
// src/core/shared_math.h. Parameters that are written use OUT(T) / INOUT(T).
#define OUT(T) out T
#define INOUT(T) inout T
