// Shadows of linear lights, per fragment and analytic (DESIGN.md section 3; Poulin & Amanatides
// 1990, section 5). For a shadow origin O and the light's visible window [t0, t1] after the
// tangent-plane cut, the light triangle is (O, X(t0), X(t1)) with X(t) = A + t (B - A). Each
// occluder that cuts it hides one interval of t (occluders are convex: a triangle or a sphere);
// the hidden intervals are subtracted from the visible set, and the integrals of
// linear_light.glsl are taken over what remains.
// Requires prelude.glsl, types.glsl, safe_math.glsl, chebyshev.glsl and linear_light.glsl.

// The shadow origin is P moved off its own surface along N by this fraction of the scale of
// its coordinates and of its distance to the light. The surface P lies on, and every
// neighbouring face of a convex object, is then strictly below the light triangle, so flat and
// convex surfaces cannot shadow themselves through rounding (no acne).
const float LINEA_SHADOW_BIAS = 1e-5f;

// Occluder points closer to O than this fraction of d, measured towards the light's line, are
// clipped away: their central projection onto the line is ill-conditioned, and what they hide
// is the light beyond the horizon of an object touching P, which their farther points also hide.
const float LINEA_NEAR_CLIP = 1e-6f;

// O inside a sphere occluder, or within this relative margin of its surface, is not shadowed by
// it: O then belongs to the sphere's own (tessellated, hence inscribed) surface, where the
// tangent-plane cut already removes the light below the horizon.
const float LINEA_SPHERE_SELF_MARGIN = 2e-4f;

vec3 shadowOrigin(vec3 P, vec3 N, vec3 A, vec3 B) {
  float scale = max(max(abs(P.x), abs(P.y)), abs(P.z)) + length(0.5f * (A + B) - P);
  return P + N * (LINEA_SHADOW_BIAS * scale);
}

// ---- The visible set ----------------------------------------------------------------------

// Pieces a cut leaves shorter than this (in t) are dropped: they are the cracks that rounding
// opens between the hidden intervals of adjacent triangles of one closed mesh, which would
// otherwise fill the bounded set with slivers. What they let through is below 4e-6 of the tube.
const float LINEA_MIN_VISIBLE_PIECE = 4e-6f;

VisibleSet visibleSetOf(float t0, float t1) {
  VisibleSet vs;
  vs.count = t1 > t0 ? 1 : 0;
  vs.overflowed = false;
  for (int i = 0; i < LINEA_MAX_VISIBLE; ++i) {
    vs.lo[i] = 0.0f;
    vs.hi[i] = 0.0f;
  }
  vs.lo[0] = t0;
  vs.hi[0] = t1;
  return vs;
}

// Removes (h0, h1) from the set. A single interval can split at most one visible interval in
// two, so the count grows by at most one; when the set is full the shorter piece is dropped
// (see VisibleSet in types.glsl).
void subtractHidden(INOUT(VisibleSet) vs, float h0, float h1) {
  if (!(h1 > h0)) return;
  VisibleSet src = vs;
  vs.count = 0;
  for (int i = 0; i < src.count; ++i) {
    float lo = src.lo[i];
    float hi = src.hi[i];
    if (hi <= h0 || lo >= h1) {
      vs.lo[vs.count] = lo;
      vs.hi[vs.count] = hi;
      ++vs.count;
      continue;
    }
    bool left = h0 - lo >= LINEA_MIN_VISIBLE_PIECE;
    bool right = hi - h1 >= LINEA_MIN_VISIBLE_PIECE;
    if (left && right && src.count == LINEA_MAX_VISIBLE) {
      vs.overflowed = true;
      if (h0 - lo >= hi - h1) {
        right = false;
      } else {
        left = false;
      }
    }
    if (left) {
      vs.lo[vs.count] = lo;
      vs.hi[vs.count] = h0;
      ++vs.count;
    }
    if (right) {
      vs.lo[vs.count] = h1;
      vs.hi[vs.count] = hi;
      ++vs.count;
    }
  }
}

float visibleLength(VisibleSet vs) {
  float sum = 0.0f;
  for (int i = 0; i < vs.count; ++i) sum += vs.hi[i] - vs.lo[i];
  return sum;
}

// ---- Hidden intervals ---------------------------------------------------------------------

// The light plane seen from O: 2D coordinates x along u = (B - A) / L and y along e2 (from O
// towards the line, which is y = d); m is the plane's normal. s0 is A's x coordinate, so the
// line's point at x has parameter t = (x - s0) / L.
struct LightPlane {
  vec3 origin;
  vec3 u;
  vec3 e2;
  vec3 m;
  float d;
  float s0;
  float L;
  float t0;
  float t1;
};

// False when O lies on the light's line (no light plane).
bool lightPlaneOf(vec3 O, vec3 A, vec3 B, float t0, float t1, OUT(LightPlane) lp) {
  vec3 ab = B - A;
  lp.origin = O;
  lp.L = length(ab);
  lp.t0 = t0;
  lp.t1 = t1;
  lp.u = ab / lp.L;
  vec3 ao = A - O;
  lp.s0 = dot(ao, lp.u);
  vec3 w = ao - lp.s0 * lp.u;
  lp.d = length(w);
  lp.e2 = lp.d > 0.0f ? w / lp.d : anyPerpendicular(lp.u);
  lp.m = cross(lp.u, lp.e2);
  return lp.d > 0.0f && lp.L > 0.0f;
}

// The parameter t at which the ray from O through the plane point (x, y), y > 0, meets the line.
float projectToLine(LightPlane lp, float x, float y) { return (x * (lp.d / y) - lp.s0) / lp.L; }

vec2 emptyInterval() { return vec2(1.0f, 0.0f); }

// The interval that the plane segment q0-q1 hides: the segment is clipped to the strip between
// O and the line (LINEA_NEAR_CLIP d <= y <= d), projected from O onto the line (monotone along
// the segment), and cut to [t0, t1]. Empty when the result has x >= y.
vec2 hiddenBySegment2D(LightPlane lp, vec2 q0, vec2 q1) {
  float yMin = LINEA_NEAR_CLIP * lp.d;
  float yMax = lp.d;
  float a = 0.0f;
  float b = 1.0f;
  float dy = q1.y - q0.y;
  if (dy == 0.0f) {
    if (q0.y < yMin || q0.y > yMax) return emptyInterval();
  } else {
    float sa = (yMin - q0.y) / dy;
    float sb = (yMax - q0.y) / dy;
    a = max(a, min(sa, sb));
    b = min(b, max(sa, sb));
    if (!(a <= b)) return emptyInterval();
  }
  vec2 c0 = q0 + a * (q1 - q0);
  vec2 c1 = q0 + b * (q1 - q0);
  float ta = projectToLine(lp, c0.x, clamp(c0.y, yMin, yMax));
  float tb = projectToLine(lp, c1.x, clamp(c1.y, yMin, yMax));
  return vec2(max(min(ta, tb), lp.t0), min(max(ta, tb), lp.t1));
}

// A triangle cuts the light plane in a segment, between the two edges that cross it (a vertex
// with z >= 0 counts as above, so a vertex on the plane is found once). A triangle in the plane
// itself hides nothing of positive measure for almost every fragment and is skipped.
vec2 hiddenByTriangle(LightPlane lp, vec3 v0, vec3 v1, vec3 v2) {
  vec3 r[3];
  r[0] = v0 - lp.origin;
  r[1] = v1 - lp.origin;
  r[2] = v2 - lp.origin;
  float z[3];
  bool above[3];
  for (int i = 0; i < 3; ++i) {
    z[i] = dot(r[i], lp.m);
    above[i] = z[i] >= 0.0f;
  }
  if (above[0] == above[1] && above[1] == above[2]) return emptyInterval();
  // The vertex alone on its side, and the two others.
  int k = above[0] == above[1] ? 2 : (above[0] == above[2] ? 1 : 0);
  int j0 = k == 0 ? 1 : 0;
  int j1 = k == 2 ? 1 : 2;
  vec2 pk = vec2(dot(r[k], lp.u), dot(r[k], lp.e2));
  vec2 p0 = vec2(dot(r[j0], lp.u), dot(r[j0], lp.e2));
  vec2 p1 = vec2(dot(r[j1], lp.u), dot(r[j1], lp.e2));
  vec2 q0 = pk + (p0 - pk) * (z[k] / (z[k] - z[j0]));
  vec2 q1 = pk + (p1 - pk) * (z[k] / (z[k] - z[j1]));
  return hiddenBySegment2D(lp, q0, q1);
}

// A sphere cuts the light plane in a disk (centre c2, radius rho). What it hides is the
// projection of the disk's part in the strip between O and the line; that convex region's
// extreme directions from O are tangent points of the circle inside the strip, or corners where
// the circle crosses the strip's edges (y = d: the circle's crossings with the light's line).
vec2 hiddenBySphere(LightPlane lp, vec3 c, float r) {
  vec3 rel = c - lp.origin;
  if (dot(rel, rel) <= r * r * (1.0f + LINEA_SPHERE_SELF_MARGIN)) return emptyInterval();
  float cz = abs(dot(rel, lp.m));
  if (cz >= r) return emptyInterval();
  float rho = safeSqrt((r - cz) * (r + cz));
  vec2 c2 = vec2(dot(rel, lp.u), dot(rel, lp.e2));
  float dist = length(c2);  // > rho: O is outside the sphere
  float yMin = LINEA_NEAR_CLIP * lp.d;
  float yMax = lp.d;
  float tMin = 1e30f;
  float tMax = -1e30f;
  vec2 dir = c2 / dist;
  vec2 side = vec2(-dir.y, dir.x);
  float tangentLength = safeSqrt((dist - rho) * (dist + rho));
  for (int k = 0; k < 2; ++k) {
    float s = k == 0 ? 1.0f : -1.0f;
    // The tangent point: at tangentLength from O, rotated by asin(rho / dist) off the centre.
    vec2 q = tangentLength * ((tangentLength / dist) * dir + s * (rho / dist) * side);
    if (q.y >= yMin && q.y <= yMax) {
      float t = projectToLine(lp, q.x, q.y);
      tMin = min(tMin, t);
      tMax = max(tMax, t);
    }
  }
  for (int k = 0; k < 2; ++k) {
    float y = k == 0 ? yMax : yMin;
    float dy = y - c2.y;
    float halfWidth2 = (rho - dy) * (rho + dy);
    if (halfWidth2 >= 0.0f) {
      float hw = sqrt(halfWidth2);
      float ta = projectToLine(lp, c2.x - hw, y);
      float tb = projectToLine(lp, c2.x + hw, y);
      tMin = min(tMin, min(ta, tb));
      tMax = max(tMax, max(ta, tb));
    }
  }
  if (!(tMin <= tMax)) return emptyInterval();
  return vec2(max(tMin, lp.t0), min(tMax, lp.t1));
}

vec2 hiddenByOccluder(LightPlane lp, GpuOccluder o) {
  if (int(o.p0.w) == LINEA_OCCLUDER_SPHERE) return hiddenBySphere(lp, vec3(o.p0), o.p1.x);
  return hiddenByTriangle(lp, vec3(o.p0), vec3(o.p1), vec3(o.p2));
}

// ---- Shadow rays (point lights, and --method points:N) ------------------------------------

// True when the segment from O to X crosses the triangle at a point strictly between them
// (Moller & Trumbore 1997).
bool segmentHitsTriangle(vec3 O, vec3 X, vec3 v0, vec3 v1, vec3 v2) {
  vec3 dir = X - O;
  vec3 edge1 = v1 - v0;
  vec3 edge2 = v2 - v0;
  vec3 pv = cross(dir, edge2);
  float det = dot(edge1, pv);
  if (det == 0.0f) return false;
  float inv = 1.0f / det;
  vec3 tv = O - v0;
  float b1 = dot(tv, pv) * inv;
  if (b1 < 0.0f || b1 > 1.0f) return false;
  vec3 qv = cross(tv, edge1);
  float b2 = dot(dir, qv) * inv;
  if (b2 < 0.0f || b1 + b2 > 1.0f) return false;
  float s = dot(edge2, qv) * inv;
  return s > 0.0f && s < 1.0f;
}

// True when the segment from O to X enters the sphere between them; never for O inside it
// (LINEA_SPHERE_SELF_MARGIN).
bool segmentHitsSphere(vec3 O, vec3 X, vec3 c, float r) {
  vec3 rel = O - c;
  float r2 = r * r;
  if (dot(rel, rel) <= r2 * (1.0f + LINEA_SPHERE_SELF_MARGIN)) return false;
  vec3 dir = X - O;
  float a = dot(dir, dir);
  float b = dot(rel, dir);
  float disc = b * b - a * (dot(rel, rel) - r2);
  if (!(a > 0.0f) || disc < 0.0f) return false;
  float s = (-b - sqrt(disc)) / a;
  return s > 0.0f && s < 1.0f;
}

bool segmentHitsOccluder(vec3 O, vec3 X, GpuOccluder o) {
  if (int(o.p0.w) == LINEA_OCCLUDER_SPHERE) return segmentHitsSphere(O, X, vec3(o.p0), o.p1.x);
  return segmentHitsTriangle(O, X, vec3(o.p0), vec3(o.p1), vec3(o.p2));
}
