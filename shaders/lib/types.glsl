// Constants and structures shared by the shaders and the C++ core (DESIGN.md section 5).
// Kept apart from the functions: in C++ the types are public, the functions TU-local.

const int LINEA_CHEB_MAX_DEGREE = 16;
const int LINEA_CHEB_MAX_COEFFS = LINEA_CHEB_MAX_DEGREE + 2;

struct ChebFit {
  float shininess;  // n
  float thetaC;     // cut-off angle, in (0, pi/2]
  int count;        // number of antiderivative coefficients used (degree + 2)
  float c[LINEA_CHEB_MAX_COEFFS];
};


// GPU buffer layouts (std430), one definition for both languages: the C++ side checks the
// sizes and offsets with static_assert in src/gpu/gpu_layouts.h.
struct GpuLinearLight {
  vec4 a;          // xyz: end point A
  vec4 b;          // xyz: end point B
  vec4 intensity;  // rgb: intensity per unit length
};

struct GpuPointLight {
  vec4 position;   // xyz
  vec4 intensity;  // rgb
};

// Bindings shared by the lighting pass and the renderer.
const int LINEA_SSBO_LINEAR_LIGHTS = 0;
const int LINEA_SSBO_POINT_LIGHTS = 1;
const int LINEA_TEXTURE_UNIT_CHEB = 5;

// Per shininess slot, the Chebyshev table (a 1D R32F texture) holds: shininess, thetaC,
// coefficient count, then LINEA_CHEB_MAX_COEFFS coefficients.
const int LINEA_CHEB_TABLE_STRIDE = 3 + LINEA_CHEB_MAX_COEFFS;
