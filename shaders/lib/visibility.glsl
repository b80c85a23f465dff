// Shadows of linear lights, per fragment and analytic (DESIGN.md section 3; Poulin & Amanatides
// 1990, section 5). For a shadow origin O and the light's visible window [t0, t1] after the
// tangent-plane cut, the light triangle is (O, X(t0), X(t1)) with X(t) = A + t (B - A). Each
// occluder that cuts it hides one interval of t (occluders are convex: a triangle, a quad, a box
// or a sphere); the hidden intervals are subtracted from the visible set, and the integrals of
// linear_light.glsl are taken over what remains.
// Requires prelude.glsl, types.glsl, safe_math.glsl, chebyshev.glsl and linear_light.glsl.

// The shadow origin is P moved off its own surface along N by this fraction of the scale of
// its coordinates and of its distance to the light. The surface P lies on, and every
// neighbouring face of a convex object, is then strictly below the light triangle, so flat and
// convex surfaces cannot shadow themselves through rounding (no acne).
const float LINEA_SHADOW_BIAS = 1e-5f;

// O inside a sphere occluder, or within this relative margin of its surface, is not shadowed by
// it: O then belongs to the sphere's own (tessellated, hence inscribed) surface, where the
// tangent-plane cut already removes the light below the horizon.
const float LINEA_SPHERE_SELF_MARGIN = 2e-4f;

// O - P. Kept apart from P where the light plane is built (lightPlaneFromShadow): rounded to a
// float position, O would be off by half an ulp of P's coordinates, up to 6e-8 of their scale or
// 0.6% of this offset, and the directions from O to an occluder touching P as much.
vec3 shadowOffset(vec3 P, vec3 N, vec3 A, vec3 B) {
  float scale = maxAbsComponent(P) + length(0.5f * (A + B) - P);
  return N * (LINEA_SHADOW_BIAS * scale);
}

vec3 shadowOrigin(vec3 P, vec3 N, vec3 A, vec3 B) { return P + shadowOffset(P, N, A, B); }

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
// two, so the count grows by at most one: the set holds at most LINEA_MAX_VISIBLE - 1 pieces
// between cuts, and one that reaches LINEA_MAX_VISIBLE gives up its last piece and ends where
// that began (see VisibleSet in types.glsl).
// Straight-line, every index constant: each piece's (at most two) remainders are placed by
// selects at the running count. A loop writing at the count indexed the set per lane, which a
// SIMD rasteriser runs as a loop over its lanes (on llvmpipe this made the subtraction the
// largest part of the shadow walk: measured in the commit that brought this in).
void subtractHidden(INOUT(VisibleSet) vs, float h0, float h1) {
  if (!(h1 > h0)) return;
  VisibleSet kept = vs;
  int count = 0;
  for (int i = 0; i < LINEA_MAX_VISIBLE - 1; ++i) {
    float lo = vs.lo[i];
    float hi = vs.hi[i];
    bool valid = i < vs.count;
    bool apart = hi <= h0 || lo >= h1;
    // What is left of the piece: all of it (apart), or its part before h0 and its part after
    // h1, each where it is at least LINEA_MIN_VISIBLE_PIECE long.
    bool before = valid && (apart || h0 - lo >= LINEA_MIN_VISIBLE_PIECE);
    bool after = valid && !apart && hi - h1 >= LINEA_MIN_VISIBLE_PIECE;
    bool first = before || after;
    bool second = before && after;
    float firstLo = before ? lo : h1;
    float firstHi = before && !apart ? h0 : hi;
    for (int k = 0; k < LINEA_MAX_VISIBLE; ++k) {
      bool atFirst = first && count == k;
      bool atSecond = second && count + 1 == k;
      kept.lo[k] = atFirst ? firstLo : (atSecond ? h1 : kept.lo[k]);
      kept.hi[k] = atFirst ? firstHi : (atSecond ? hi : kept.hi[k]);
    }
    count += (first ? 1 : 0) + (second ? 1 : 0);
  }
  kept.count = count;
  if (count == LINEA_MAX_VISIBLE) {
    kept.overflowed = true;
    kept.count = LINEA_MAX_VISIBLE - 1;
  }
  vs = kept;
}

// Where the set's window ends: t1, the window's own end, until a subtraction fills the set,
// then where the piece it gave up began, which stays in the last slot (only a subtraction that
// fills the set writes that slot). Read, not held: a GPU keeps every field of the set in
// registers through the walk.
float windowEnd(VisibleSet vs, float t1) {
  return vs.overflowed ? vs.lo[LINEA_MAX_VISIBLE - 1] : t1;
}

// The upper end of the set's last piece (the set not empty), with constant indices.
float visibleSetEnd(VisibleSet vs) {
  float end = vs.hi[0];
  for (int k = 1; k < LINEA_MAX_VISIBLE; ++k) end = vs.count > k ? vs.hi[k] : end;
  return end;
}

float visibleLength(VisibleSet vs) {
  float sum = 0.0f;
  for (int i = 0; i < vs.count; ++i) sum += vs.hi[i] - vs.lo[i];
  return sum;
}

// ---- Hidden intervals ---------------------------------------------------------------------

// The light plane seen from O = origin + offset: 2D coordinates x along u = (B - A) / L and y
// along e2 (from O towards the line, which is y = d); m is the plane's normal. s0 is A's x
// coordinate, so the line's point at x has parameter t = (x - s0) / L. A point X is taken
// relative to O as (X - origin) - offset: exact for X near origin, where it matters.
struct LightPlane {
  vec3 origin;
  vec3 offset;
  vec3 u;
  vec3 e2;
  vec3 m;
  float d;
  float s0;
  float L;
  float t0;
  float t1;
};

// The light plane from O = P + offset (offset = shadowOffset). False when O lies on the light's
// line (no light plane).
bool lightPlaneFromShadow(vec3 P, vec3 offset, LightAxis ax, float t0, float t1,
                          OUT(LightPlane) lp) {
  lp.origin = P;
  lp.offset = offset;
  lp.L = ax.L;
  lp.t0 = t0;
  lp.t1 = t1;
  lp.u = ax.u;
  vec3 ao = (ax.A - P) - offset;
  lp.s0 = dot(ao, lp.u);
  vec3 w = ao - lp.s0 * lp.u;
  // ao - s0 u cancels where O lies near the line far from A (d << |A - O|: beyond an end, on
  // the axis), leaving w's rounding (a few float steps of |A - O|) as a part along u: e2 would
  // then tilt towards u by that over d, and a point at x along u would move by x times it across
  // the plane (1.8e-4 for d = 4e-4 at 1.4 lengths from A: a sphere beyond the axis came out
  // hiding the whole light). Taken off as perpendicularFromLine does.
  w -= dot(w, lp.u) * lp.u;
  lp.d = length(w);
  lp.e2 = lp.d > 0.0f ? w / lp.d : anyPerpendicular(lp.u);
  lp.m = cross(lp.u, lp.e2);
  return lp.d > 0.0f && lp.L > 0.0f;
}

bool lightPlaneFromShadow(vec3 P, vec3 offset, vec3 A, vec3 B, float t0, float t1,
                          OUT(LightPlane) lp) {
  return lightPlaneFromShadow(P, offset, lightAxisOf(A, B), t0, t1, lp);
}

// The light plane from a given O.
bool lightPlaneOf(vec3 O, vec3 A, vec3 B, float t0, float t1, OUT(LightPlane) lp) {
  return lightPlaneFromShadow(O, vec3(0.0f), A, B, t0, t1, lp);
}

// The parameter t at which the ray from O through the plane point (x, y), y > 0, meets the line.
float projectToLine(LightPlane lp, float x, float y) { return (x * (lp.d / y) - lp.s0) / lp.L; }

// Beyond every parameter a light reaches (the hidden intervals are cut to [t0, t1]).
const float LINEA_T_INFINITE = 1e30f;

// projectToLine for a point of the strip 0 <= y <= d, its near edge included: as y -> 0+ the
// ray through (x, y) turns parallel to the line and meets it at t -> +-infinity on x's side.
// An occluder that crosses y = 0 beside O (a contact shadow: a face through P, which O is just
// above) hides the light from its crossing to the end on that side, however far its farther
// points project. (Clipping the near part away instead, at some y > 0, lost that part: the
// projection's far end is set by the points nearest O.) Never NaN or Inf.
float projectToLineOrBeyond(LightPlane lp, float x, float y) {
  if (y > 1e-30f * lp.d) return clamp(projectToLine(lp, x, y), -LINEA_T_INFINITE, LINEA_T_INFINITE);
  return x < 0.0f ? -LINEA_T_INFINITE : LINEA_T_INFINITE;
}

vec2 emptyInterval() { return vec2(1.0f, 0.0f); }

// The interval that the plane segment q0-q1 hides: the segment is clipped to the strip between
// O and the line (0 <= y <= d), projected from O onto the line (monotone along the segment;
// an end on y = 0 projects to infinity), and cut to [t0, t1]. Empty when the result has x >= y.
vec2 hiddenBySegment2D(LightPlane lp, vec2 q0, vec2 q1) {
  float yMax = lp.d;
  float a = 0.0f;
  float b = 1.0f;
  float dy = q1.y - q0.y;
  if (dy == 0.0f) {
    if (!(q0.y > 0.0f && q0.y <= yMax)) return emptyInterval();
  } else {
    float sa = -q0.y / dy;
    float sb = (yMax - q0.y) / dy;
    a = max(a, min(sa, sb));
    b = min(b, max(sa, sb));
    if (!(a <= b)) return emptyInterval();
  }
  vec2 c0 = q0 + a * (q1 - q0);
  vec2 c1 = q0 + b * (q1 - q0);
  float ta = projectToLineOrBeyond(lp, c0.x, min(c0.y, yMax));
  float tb = projectToLineOrBeyond(lp, c1.x, min(c1.y, yMax));
  return vec2(max(min(ta, tb), lp.t0), min(max(ta, tb), lp.t1));
}

// Where the edge pa-pb (heights za, zb of opposite signs over the plane) crosses the plane,
// interpolated from the end nearer the plane: its error is then a fraction of that end's
// distance. (From the far end, a crossing next to a vertex touching P would carry the rounding
// of the far vertex's coordinates, ~1e-7 of the triangle's size, which is larger than O's
// height above P can resolve: a contact shadow's near end would flip sides.)
vec2 edgeCrossing(vec2 pa, float za, vec2 pb, float zb) {
  if (abs(za) <= abs(zb)) return pa + (pb - pa) * (za / (za - zb));
  return pb + (pa - pb) * (zb / (zb - za));
}

// A convex quad v0 v1 v2 v3 cuts the light plane in a segment, between the two edges that cross
// it (a vertex with z >= 0 counts as above, so a vertex on the plane is found once). Its fourth
// corner is v2 + a (v1 - v0) + b (v2 - v0) (quadFourthCorner): a = b = 0 makes the triangle v0
// v1 v2 (v3 = v2 exactly: the edge v2 v3 never crosses), a = -1, b = 0 a parallelogram (a box
// face). Made in the light plane's frame, where the projection is linear: one test for
// triangles, quads and box faces, without a select between kinds (a SIMD rasteriser runs both
// sides of one), so that it is compiled once and a box takes three steps of the walk, not six.
// A polygon in the plane itself hides nothing of positive measure for almost every fragment and
// is skipped. The corners are given relative to O (X - origin - offset, see LightPlane).
vec2 hiddenByQuadFromO(LightPlane lp, vec3 r0, vec3 r1, vec3 r2, float a, float b) {
  // Each vertex in the light plane's frame (x along u, y along e2, z along m), projected before
  // the crossings are chosen: the selections below then move 2D points, not 3D vectors.
  vec3 p0 = vec3(dot(r0, lp.u), dot(r0, lp.e2), dot(r0, lp.m));
  vec3 p1 = vec3(dot(r1, lp.u), dot(r1, lp.e2), dot(r1, lp.m));
  vec3 p2 = vec3(dot(r2, lp.u), dot(r2, lp.e2), dot(r2, lp.m));
#if LINEA_QUADS || LINEA_BOX_CELLS
  vec3 p3 = p2 + a * (p1 - p0) + b * (p2 - p0);
#else
  vec3 p3 = p2;  // triangles only
#endif
  vec4 z = vec4(p0.z, p1.z, p2.z, p3.z);
  bvec4 above = greaterThanEqual(z, vec4(0.0f));
  if (all(above) || !any(above)) return emptyInterval();
  vec2 q0 = vec2(p0);
  vec2 q1 = vec2(p1);
  vec2 q2 = vec2(p2);
  vec2 q3 = vec2(p3);
  // The first crossing edge in the order 0-1, 1-2, 2-3, 3-0 and the last (exactly two cross),
  // chosen before their crossings are computed: one edgeCrossing each.
  bvec4 crosses = notEqual(above, bvec4(above.y, above.z, above.w, above.x));
  vec3 a0 = crosses.x ? vec3(q0, z.x) : (crosses.y ? vec3(q1, z.y) : vec3(q2, z.z));
  vec3 b0 = crosses.x ? vec3(q1, z.y) : (crosses.y ? vec3(q2, z.z) : vec3(q3, z.w));
  vec3 a1 = crosses.w ? vec3(q3, z.w) : (crosses.z ? vec3(q2, z.z) : vec3(q1, z.y));
  vec3 b1 = crosses.w ? vec3(q0, z.x) : (crosses.z ? vec3(q3, z.w) : vec3(q2, z.z));
  vec2 first = edgeCrossing(vec2(a0), a0.z, vec2(b0), b0.z);
  vec2 last = edgeCrossing(vec2(a1), a1.z, vec2(b1), b1.z);
  return hiddenBySegment2D(lp, first, last);
}

// X relative to O, exact for X near the origin P, where it matters (LightPlane).
vec3 fromO(LightPlane lp, vec3 X) { return (X - lp.origin) - lp.offset; }

// A sphere cuts the light plane in a disk (centre c2, radius rho). What it hides is the
// projection of the disk's part in the strip between O and the line; that convex region's
// extreme directions from O are tangent points of the circle inside the strip, or corners where
// the circle crosses the strip's edges (y = d: the circle's crossings with the light's line;
// y = 0: beside O, projecting to infinity on their side, see projectToLineOrBeyond).
vec2 hiddenBySphere(LightPlane lp, vec3 c, float r) {
  vec3 rel = (c - lp.origin) - lp.offset;
  if (dot(rel, rel) <= r * r * (1.0f + LINEA_SPHERE_SELF_MARGIN)) return emptyInterval();
  float cz = abs(dot(rel, lp.m));
  if (cz >= r) return emptyInterval();
  float rho = safeSqrt((r - cz) * (r + cz));
  vec2 c2 = vec2(dot(rel, lp.u), dot(rel, lp.e2));
  float dist = length(c2);  // > rho: O is outside the sphere
  float yMax = lp.d;
  float tMin = 2.0f * LINEA_T_INFINITE;
  float tMax = -2.0f * LINEA_T_INFINITE;
  vec2 dir = c2 / dist;
  vec2 side = vec2(-dir.y, dir.x);
  float tangentLength = safeSqrt((dist - rho) * (dist + rho));
  for (int k = 0; k < 2; ++k) {
    float s = k == 0 ? 1.0f : -1.0f;
    // The tangent point: at tangentLength from O, rotated by asin(rho / dist) off the centre.
    vec2 q = tangentLength * ((tangentLength / dist) * dir + s * (rho / dist) * side);
    if (q.y > 0.0f && q.y <= yMax) {
      float t = projectToLineOrBeyond(lp, q.x, q.y);
      tMin = min(tMin, t);
      tMax = max(tMax, t);
    }
  }
  for (int k = 0; k < 2; ++k) {
    float y = k == 0 ? yMax : 0.0f;
    float dy = y - c2.y;
    float halfWidth2 = (rho - dy) * (rho + dy);
    if (halfWidth2 >= 0.0f) {
      float hw = sqrt(halfWidth2);
      float ta = projectToLineOrBeyond(lp, c2.x - hw, y);
      float tb = projectToLineOrBeyond(lp, c2.x + hw, y);
      tMin = min(tMin, min(ta, tb));
      tMax = max(tMax, max(ta, tb));
    }
  }
  if (!(tMin <= tMax)) return emptyInterval();
  return vec2(max(tMin, lp.t0), min(tMax, lp.t1));
}

// The occluder's kind (LINEA_OCCLUDER_*): p0.w holds it below a solid's index (types.glsl).
int occluderKind(GpuOccluder o) { return int(o.p0.w) & (LINEA_OCCLUDER_SOLID_STEP - 1); }

// A quad's fourth corner from its first three, v2 + a (v1 - v0) + b (v2 - v0) (types.glsl; a
// triangle's a = b = 0 make it v2), the three given relative to any point (O, or the origin): the
// result is relative to the same one.
vec3 quadFourthCorner(GpuOccluder o, vec3 r0, vec3 r1, vec3 r2) {
  return r2 + o.p1.w * (r1 - r0) + o.p2.w * (r2 - r0);
}

// A box's third half-edge vector, e2 = lambda (e0 x e1) (types.glsl).
vec3 boxThirdEdge(GpuOccluder o) { return cross(vec3(o.p1), vec3(o.p2)) * o.p1.w; }

// Piece `piece` (0..2) of box o: its face across axis e_piece turned towards the point at
// rel = X - c from its centre c, as a parallelogram's first three corners relative to X (the
// fourth is r2 - (r1 - r0)). False when neither face
// of the pair faces X (X lies between their planes), so that for X outside the box exactly the
// faces a ray from X can enter through are given (at most three), and none for X inside it.
bool boxFace(GpuOccluder o, vec3 rel, int piece, OUT(vec3) r0, OUT(vec3) r1, OUT(vec3) r2) {
  vec3 e0 = vec3(o.p1);
  vec3 e1 = vec3(o.p2);
  vec3 e2 = boxThirdEdge(o);
  // The face's half-edge vector and the two along it, in cyclic order.
  vec3 f = piece == 0 ? e0 : (piece == 1 ? e1 : e2);
  vec3 s = piece == 0 ? e1 : (piece == 1 ? e2 : e0);
  vec3 t = piece == 0 ? e2 : (piece == 1 ? e0 : e1);
  // X - c along f, in units of |f|^2: beyond +-1 the face at +-f is turned towards X.
  float side = dot(rel, f);
  // The corners relative to X: the face's centre c +- f less X, then +- s +- t. Written on
  // every path: an out parameter left unwritten on one path is carried by a compiler from one
  // loop iteration to the next (12 VGPRs through the walk on RDNA2).
  vec3 centre = (side > 0.0f ? 1.0f : -1.0f) * f - rel;
  vec3 low = centre - s;
  vec3 high = centre + s;
  r0 = low - t;
  r1 = high - t;
  r2 = high + t;
  return abs(side) > dot(f, f);
}

// A triangle, a quad or a sphere.
vec2 hiddenByTriangleOrSphere(LightPlane lp, GpuOccluder o) {
#if LINEA_SPHERES
  if (occluderKind(o) == LINEA_OCCLUDER_SPHERE) return hiddenBySphere(lp, vec3(o.p0), o.p1.x);
#endif
  return hiddenByQuadFromO(lp, fromO(lp, vec3(o.p0)), fromO(lp, vec3(o.p1)), fromO(lp, vec3(o.p2)),
                           o.p1.w, o.p2.w);
}

// What piece `piece` of an occluder hides: a triangle, a quad or a sphere is one piece (0); a
// box three, its faces turned towards O (boxFace), empty for an axis along which none is.
vec2 hiddenByPiece(LightPlane lp, GpuOccluder o, int piece) {
  int kind = occluderKind(o);
#if LINEA_SPHERES
  if (kind == LINEA_OCCLUDER_SPHERE) return hiddenBySphere(lp, vec3(o.p0), o.p1.x);
#endif
  vec3 r0 = fromO(lp, vec3(o.p0));
  vec3 r1 = fromO(lp, vec3(o.p1));
  vec3 r2 = fromO(lp, vec3(o.p2));
  // One call of the quad test for every kind: each inlined copy costs instructions. For a box
  // r0 is its centre relative to O, so O - c = -r0; its face is a parallelogram (a = -1; its
  // p2.w, b, is 0).
  bool box = kind == LINEA_OCCLUDER_BOX;
  if (box && !boxFace(o, -r0, piece, r0, r1, r2)) return emptyInterval();
#if LINEA_QUADS
  return hiddenByQuadFromO(lp, r0, r1, r2, box ? -1.0f : o.p1.w, o.p2.w);
#else
  return hiddenByQuadFromO(lp, r0, r1, r2, box ? -1.0f : 0.0f, 0.0f);  // a triangle's are 0
#endif
}

// Whether the occluder can cut the light plane at all: a cheap test before the exact one
// (hiddenByPiece), which finds nothing for an occluder wholly on one side of the plane. A
// triangle's or quad's corners are classed as hiddenByQuadFromO classes them, a sphere as
// hiddenBySphere does; a box by its centre's height against its extent across the plane, with
// slack for the rounding of the corners its faces' tests make: of the order of a float step of
// the centre's distance and of the edges' lengths (1-norms here, which bound them), however thin
// the box.
bool meetsLightPlane(LightPlane lp, GpuOccluder o) {
  int kind = occluderKind(o);
  vec3 r0 = fromO(lp, vec3(o.p0));
  float z0 = dot(r0, lp.m);
#if LINEA_SPHERES
  if (kind == LINEA_OCCLUDER_SPHERE) return abs(z0) < o.p1.x;
#endif
  if (kind == LINEA_OCCLUDER_BOX) {
    vec3 e0 = vec3(o.p1);
    vec3 e1 = vec3(o.p2);
    vec3 e2 = boxThirdEdge(o);
    float extent = abs(dot(e0, lp.m)) + abs(dot(e1, lp.m)) + abs(dot(e2, lp.m));
    vec3 sizes = abs(r0) + abs(e0) + abs(e1) + abs(e2);
    return abs(z0) <= extent * (1.0f + 1e-4f) + 1e-6f * (sizes.x + sizes.y + sizes.z);
  }
  vec3 r1 = fromO(lp, vec3(o.p1));
  vec3 r2 = fromO(lp, vec3(o.p2));
  bool above0 = z0 >= 0.0f;
  bool above1 = dot(r1, lp.m) >= 0.0f;
  bool above2 = dot(r2, lp.m) >= 0.0f;
  bool above3 = above2;
#if LINEA_QUADS
  above3 = dot(quadFourthCorner(o, r0, r1, r2), lp.m) >= 0.0f;  // a triangle's is v2
#endif
  return !(above0 && above1 && above2 && above3) && (above0 || above1 || above2 || above3);
}

// The pieces an occluder is tested as (hiddenByPiece).
int occluderPieces(GpuOccluder o) { return occluderKind(o) == LINEA_OCCLUDER_BOX ? 3 : 1; }

// What an occluder hides. A box hides what its faces turned towards O hide: a segment from O to
// the line that meets the (convex) box enters it through such a face, so the hidden intervals
// of those faces cover the box's, which is one interval (the box is convex): their
// hull, which also closes the cracks that rounding opens between them.
vec2 hiddenByOccluder(LightPlane lp, GpuOccluder o) {
  vec2 hidden = vec2(LINEA_T_INFINITE, -LINEA_T_INFINITE);
  for (int piece = 0; piece < occluderPieces(o); ++piece) {
    vec2 h = hiddenByPiece(lp, o, piece);
    if (h.x < h.y) hidden = vec2(min(hidden.x, h.x), max(hidden.y, h.y));
  }
  return hidden.x < hidden.y ? hidden : emptyInterval();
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

// True when the segment from O to X enters the box strictly between them (slab test in the box's
// frame, Kay & Kajiya 1986); never for O inside it, as hiddenByOccluder.
bool segmentHitsBox(vec3 O, vec3 X, GpuOccluder o) {
  vec3 rel = O - vec3(o.p0);
  vec3 dir = X - O;
  vec3 e[3];
  e[0] = vec3(o.p1);
  e[1] = vec3(o.p2);
  e[2] = boxThirdEdge(o);
  float enter = -LINEA_T_INFINITE;
  float leave = LINEA_T_INFINITE;
  bool outside = false;
  for (int i = 0; i < 3; ++i) {
    // In units of |e_i|^2, the box is -1 <= a + s b <= 1.
    float h2 = dot(e[i], e[i]);
    float a = dot(rel, e[i]);
    float b = dot(dir, e[i]);
    outside = outside || abs(a) > h2;
    if (b == 0.0f) {
      if (abs(a) > h2) return false;
    } else {
      float s0 = (-h2 - a) / b;
      float s1 = (h2 - a) / b;
      enter = max(enter, min(s0, s1));
      leave = min(leave, max(s0, s1));
    }
  }
  return outside && enter <= leave && enter > 0.0f && enter < 1.0f;
}

bool segmentHitsOccluder(vec3 O, vec3 X, GpuOccluder o) {
  int kind = occluderKind(o);
#if LINEA_SPHERES
  if (kind == LINEA_OCCLUDER_SPHERE) return segmentHitsSphere(O, X, vec3(o.p0), o.p1.x);
#endif
#if LINEA_BOX_CELLS
  if (kind == LINEA_OCCLUDER_BOX) return segmentHitsBox(O, X, o);
#endif
  vec3 v0 = vec3(o.p0);
  vec3 v2 = vec3(o.p2);
#if LINEA_QUADS
  // A quad as its two triangles, v0 v1 v2 and v0 v2 v3.
  if (kind == LINEA_OCCLUDER_QUAD &&
      segmentHitsTriangle(O, X, v0, v2, quadFourthCorner(o, v0, vec3(o.p1), v2)))
    return true;
#endif
  return segmentHitsTriangle(O, X, v0, vec3(o.p1), v2);
}
