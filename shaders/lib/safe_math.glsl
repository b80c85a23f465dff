// Numerically careful helpers, shared by the shaders and the C++ core (pbrt-v4 style).
// Every literal carries an f suffix so that C++ computes in float, exactly like the GPU.

const float LINEA_PI = 3.14159265358979f;
const float LINEA_HALF_PI = 1.57079632679490f;

float safeSqrt(float x) { return sqrt(max(x, 0.0f)); }

float safeAcos(float x) { return acos(clamp(x, -1.0f, 1.0f)); }

// The largest |v_i|: a position's scale, for relative offsets and rounding margins.
float maxAbsComponent(vec3 v) { return max(max(abs(v.x), abs(v.y)), abs(v.z)); }

// a*b - c*d without the cancellation of the naive form (Kahan's algorithm).
float differenceOfProducts(float a, float b, float c, float d) {
  float cd = c * d;
  float err = fma(-c, d, cd);
  float dop = fma(a, b, -cd);
  return dop + err;
}

// The rounding error of s = a + b (computed by the caller as exactly that sum): a + b = s + the
// result, exactly (Knuth's TwoSum). `precise` keeps the GLSL compiler from simplifying it away.
vec3 twoSumError(vec3 a, vec3 b, vec3 s) {
  precise vec3 bb = s - a;
  precise vec3 err = (a - (s - bb)) + (b - bb);
  return err;
}

// a * b + c per component with one rounding (GLSL's fma is only fused for a precise result;
// C++'s std::fma, through glm, is scalar).
vec3 fusedMultiplyAdd(vec3 a, vec3 b, vec3 c) {
  precise vec3 r = vec3(fma(a.x, b.x, c.x), fma(a.y, b.y, c.y), fma(a.z, b.z, c.z));
  return r;
}

// atan(y, x) in (-pi, pi] from +, *, / alone, within LINEA_ATAN2_ERROR radians of the exact
// angle (at the float inputs): GLSL bounds its built-in atan only to 4096 ULP, and a fragment's
// place within its sector (lightSectorOf) needs better. The octant's ratio a in [0, 1] (one
// division), then atan(a) = a (1 + c2 a^2 + ... + c16 a^16), Abramowitz & Stegun 4.4.49 (error
// under 2e-8), then the octant's reflections. 0 where x = y = 0.
const float LINEA_ATAN2_ERROR = 1e-6f;
float preciseAtan2(float y, float x) {
  float ax = abs(x);
  float ay = abs(y);
  float big = max(ax, ay);
  if (!(big > 0.0f)) return 0.0f;
  float a = min(ax, ay) / big;
  float s = a * a;
  float p = 0.0028662257f;
  p = p * s - 0.0161657367f;
  p = p * s + 0.0429096138f;
  p = p * s - 0.0752896400f;
  p = p * s + 0.1065626393f;
  p = p * s - 0.1420889944f;
  p = p * s + 0.1999355085f;
  p = p * s - 0.3333314528f;
  float r = a + a * (s * p);
  r = ay > ax ? LINEA_HALF_PI - r : r;
  r = x < 0.0f ? LINEA_PI - r : r;
  return y < 0.0f ? -r : r;
}

// Unit vector along v, or the zero vector when v has no length (never NaN).
vec3 safeNormalize(vec3 v) {
  float len2 = dot(v, v);
  return len2 > 1e-36f ? v * inversesqrt(len2) : vec3(0.0f);
}

// Angle between unit vectors, accurate near 0 and near pi (unlike acos of the dot product).
float angleBetween(vec3 a, vec3 b) {
  if (dot(a, b) < 0.0f) return LINEA_PI - 2.0f * asin(min(length(a + b) * 0.5f, 1.0f));
  return 2.0f * asin(min(length(b - a) * 0.5f, 1.0f));
}

// Any unit vector perpendicular to the unit vector u.
vec3 anyPerpendicular(vec3 u) {
  vec3 t = abs(u.x) < 0.7f ? vec3(1.0f, 0.0f, 0.0f) : vec3(0.0f, 1.0f, 0.0f);
  return normalize(cross(u, t));
}

// (1 - x)^p for x in [0, 1], accurate when x is tiny and p huge (a Phong lobe with n = 1e4 near
// its peak), where pow(1 - x, p) would lose x to rounding first.
float powOneMinus(float x, float p) {
  if (x >= 1.0f) return 0.0f;
  float logOneMinus = x < 1e-2f ? -x * (1.0f + x * (0.5f + x * (1.0f / 3.0f + 0.25f * x)))
                                : log(1.0f - x);
  return exp(p * logOneMinus);
}

// max(0, a.b)^n for unit vectors a, b. Near the peak 1 - a.b is taken as |a - b|^2 / 2, which
// keeps its relative precision where the dot product would round it away.
float cosPower(vec3 a, vec3 b, float n) {
  float c = dot(a, b);
  if (c <= 0.0f) return 0.0f;
  if (c < 0.5f) return pow(c, n);
  vec3 diff = a - b;
  return powOneMinus(0.5f * dot(diff, diff), n);
}
