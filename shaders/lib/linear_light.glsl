// Per-fragment integrals of a linear light, written once for the GPU and the C++ core.
// Model: DESIGN.md section 2 (Poulin & Amanatides 1990, sections 3-4). Symbols:
//   P  shaded point, N unit normal, R unit reflected view direction 2(N.V)N - V,
//   A, B segment end points, t in [0, 1] the parameter along A->B, L = |B - A|,
//   d  distance from P to the light's line, theta the angle of omega in the light plane,
//   measured from the perpendicular dropped from P onto the line.
// Results are the bare integrals, without I, kd or ks:
//   x = integral max(0, N.omega) / r^2 dl,   y = integral [N.omega > 0] max(0, R.omega)^n / r^2 dl
// for the isotropic model, both integrands weighted by sin(phi) for the cylinder model (phi the
// angle of omega from the light's axis; linearLightSegment).
// Requires prelude.glsl, safe_math.glsl and chebyshev.glsl.

// A point closer than LINEA_LINE_CLEARANCE * L to the light's line is evaluated as if it were
// that far away (moved straight out from the line). On the segment itself the integrals diverge
// like 1/d; this gives them a large but finite value, continuous with the points around it.
const float LINEA_LINE_CLEARANCE = 1e-4f;

// Below this angular width (scaled by the lobe width 1/sqrt(n + 1)) the specular integral is
// taken by Simpson's rule on the exact integrand instead of a difference of the antiderivative,
// which would cancel catastrophically when the light subtends a tiny angle.
const float LINEA_SIMPSON_MAX_WIDTH = 0.1f;
// The same up to this width where P is closer than the clearance to the line (beyond an end):
// there the value can exceed the clearance's peak many times, and the degree-6 fit's error of
// ~3e-4 of the lobe showed (0.84% of the value, 2.1/256 of the peak, at 0.46 lobe widths);
// Simpson's error at 0.5 lobe widths (h^5 / 2880 max |f''''|) is ~1e-5 of the lobe.
const float LINEA_SIMPSON_NEAR_MAX_WIDTH = 0.5f;

// The light's segment as every fragment uses it: A, B, B - A, its length L and direction u.
// The same for all fragments, so the renderer derives it once per light on the CPU and keeps it
// in the light record (GpuLinearLight; axisOf): a GPU then reads it into scalar registers where
// computing it per fragment held it in vector ones (RDNA has no scalar float ALU; 8 of the
// lighting pass's VGPRs: docs/bench/shader-stats.md). lightAxisOf is that derivation, for the
// record and for callers with bare end points.
struct LightAxis {
  vec3 A;
  vec3 B;
  vec3 ab;    // B - A
  float L2;   // |B - A|^2
  vec3 u;     // (B - A) / L
  float L;    // |B - A|
  vec3 uErr;  // (B - A) exactly, minus u L: u's direction error times L (perpendicularFromLine)
  float clearance;  // LINEA_LINE_CLEARANCE L
};

LightAxis lightAxisOf(vec3 A, vec3 B) {
  LightAxis ax;
  ax.A = A;
  ax.B = B;
  precise vec3 ab = B - A;
  ax.ab = ab;
  ax.L2 = dot(ab, ab);
  ax.L = length(ab);
  ax.u = ab / ax.L;
  // B - A's own rounding error (TwoSum), and the fused residual of u L.
  vec3 abErr = twoSumError(B, -A, ab);
  precise vec3 uErr = fusedMultiplyAdd(-ax.u, vec3(ax.L), ab) + abErr;
  ax.uErr = uErr;
  ax.clearance = LINEA_LINE_CLEARANCE * ax.L;
  return ax;
}

LightAxis axisOf(GpuLinearLight light) {
  LightAxis ax;
  ax.A = vec3(light.a);
  ax.B = vec3(light.b);
  ax.ab = vec3(light.ab);
  ax.L2 = light.ab.w;
  ax.u = vec3(light.u);
  ax.L = light.u.w;
  ax.uErr = vec3(light.uErr);
  ax.clearance = light.uErr.w;
  return ax;
}

// The direction in which a point closer than the clearance to the segment moves away from it:
// straight out from the line (w from the line to the point, d = |w|, u along the line), or,
// so close that w's direction is rounding noise, deterministically towards the lit side.
vec3 liftDirection(vec3 N, vec3 u, vec3 w, float d, float clearance) {
  if (d > 0.01f * clearance) return w / d;
  vec3 nPerp = N - dot(N, u) * u;
  return dot(nPerp, nPerp) > 1e-12f ? normalize(nPerp) : anyPerpendicular(u);
}

// P moved away from the segment A-B if it lies closer to it than the clearance. Only beside the
// segment do the integrals diverge; beyond its ends (even on the line's extension) they are
// finite and P stays where it is.
vec3 liftOffLightLine(vec3 P, vec3 N, LightAxis ax) {
  vec3 ap = P - ax.A;
  float s = dot(ap, ax.u);
  vec3 w = ap - s * ax.u;  // from the line to P, perpendicular to it
  float d = length(w);
  float clearance = ax.clearance;
  if (d >= clearance || s < 0.0f || s > ax.L) return P;
  return P + (clearance - d) * liftDirection(N, ax.u, w, d, clearance);
}

vec3 liftOffLightLine(vec3 P, vec3 N, vec3 A, vec3 B) {
  return liftOffLightLine(P, N, lightAxisOf(A, B));
}

// The perpendicular from P to the light's line: w = (A - P) minus its component along u. Close
// to a long line (d << |A - P|) the plain form loses d to rounding: A - P, B - A and u are each
// off by ~3e-8 of their size, which tilts and turns the light plane by ~3e-8 |A - P| / d
// (1e-3 rad at d = 1e-4 L), enough to move a narrow specular lobe (n = 10^4: 0.01 rad) by a
// tenth of its width. Here the rounding error of A - P is kept (TwoSum), the projection is
// fused, and the errors are added back to first order with u's (LightAxis::uErr, from B - A's
// TwoSum error and the fused residual of u L): w is then as good as the float inputs define it.
// s is A's position along the line from P's foot: -s is P's along it from A.
vec3 perpendicularFromLine(vec3 P, LightAxis ax, OUT(float) s) {
  vec3 u = ax.u;
  precise vec3 ap = ax.A - P;
  vec3 apErr = twoSumError(ax.A, -P, ap);
  s = dot(ap, u);
  precise vec3 w = fusedMultiplyAdd(vec3(-s), u, ap);
  w = w + (apErr - (s / ax.L) * ax.uErr);
  return w - dot(w, u) * u;
}

// The part [t0, t1] of the segment above P's tangent plane. False when nothing is above it.
bool tangentPlaneCut(vec3 P, vec3 N, vec3 A, vec3 B, OUT(float) t0, OUT(float) t1) {
  float h0 = dot(N, A - P);
  float h1 = dot(N, B - P);
  t0 = 0.0f;
  t1 = 1.0f;
  if (h0 <= 0.0f && h1 <= 0.0f) return false;
  float tCross = h0 / (h0 - h1);  // only used when the signs differ
  if (h0 < 0.0f) t0 = tCross;
  if (h1 < 0.0f) t1 = tCross;
  return t1 > t0;
}

// What the integrals over any sub-interval of the segment share for one shaded point and one
// light: the perpendicular from P to the line (compensated, perpendicularFromLine) and the
// clearance lift. Computed once per light per fragment (linearLightFrameOf), not once per
// visible piece.
struct LinearLightFrame {
  vec3 N, R;      // the shaded point's normal, the reflected view (unit)
  vec3 toA;       // A from the lifted P: (A - P) - lift, A - P taken first (linearLightFrameOf)
  vec3 ab;        // B - A
  float L;        // |B - A|
  vec3 u;         // (B - A) / L
  vec3 e2;        // unit, from the (lifted) P towards the line, in the light plane
  float d;        // the (lifted) P's distance from the line, at least 1e-30
  float n;        // Phong exponent
  bool nearLine;  // closer than 0.99 of the clearance (beyond an end): Simpson's wider range
  int emission;   // LINEA_EMISSION_ISOTROPIC or LINEA_EMISSION_CYLINDER
};

// The frame of P (normal N, unit reflected view R) and the light A-B (|B - A| > 0) for the
// emission model. fit is the Chebyshev fit the integrals use: of cos^n for the isotropic model,
// of cos^(n + 1) for the cylinder model (its shininess is then n + 1; see
// linearLightSegment).
// P is the shaded point itself: closer than the clearance to the segment, it is lifted here as
// liftOffLightLine lifts it, but the light plane stays P's own, w scaled out to the clearance.
// Re-deriving it from the moved point in float would turn it by ulp(|P|) / clearance (3e-4 rad
// at |P| = L / 2), a jump across the clearance edge of several percent of a narrow lobe
// (n = 10^4).
LinearLightFrame linearLightFrameOf(vec3 P, vec3 N, vec3 R, LightAxis ax, int emission,
                                    ChebFit fit) {
  LinearLightFrame f;
  f.N = N;
  f.R = R;
  f.ab = ax.ab;
  f.L = ax.L;
  f.u = ax.u;
  f.emission = emission;
  float shininess = LINEA_CHEB_SHININESS(fit);
  f.n = emission == LINEA_EMISSION_CYLINDER ? shininess - 1.0f : shininess;

  // The perpendicular from P to the line, and P's distance d from it.
  // foot: P's position along the line from A, -dot(A - P, u), which is dot(P - A, u) exactly
  // (taken from here, not again: a compiler keeps a value it has seen before in a register).
  float aFromFoot;
  vec3 w = perpendicularFromLine(P, ax, aFromFoot);
  float foot = -aFromFoot;
  float d = length(w);
  float clearance = ax.clearance;
  // Where the clearance lift moves P (0 outside the clearance).
  vec3 lift = vec3(0.0f);
  if (d < clearance && foot >= 0.0f && foot <= f.L) {
    vec3 wLifted = d > 0.01f * clearance ? w * (clearance / d)
                                         : -clearance * liftDirection(N, f.u, -w, d, clearance);
    lift = w - wLifted;
    w = wLifted;
  }
  // A - P first: exact where P lies near the tube (Sterbenz), so that the pieces' ends keep
  // their offsets from P however far both lie from the origin (linearLightSegment).
  f.toA = (ax.A - P) - lift;
  f.d = max(length(w), 1e-30f);
  f.e2 = w / f.d;
  f.nearLine = f.d < 0.99f * clearance;
  return f;
}

LinearLightFrame linearLightFrameOf(vec3 P, vec3 N, vec3 R, vec3 A, vec3 B, int emission,
                                    ChebFit fit) {
  return linearLightFrameOf(P, N, R, lightAxisOf(A, B), emission, fit);
}

// (Delta - sin Delta) / Delta for Delta in [0, pi], without the cancellation of the plain form
// for a small Delta (Taylor series below 0.5: 4 terms, truncation 2e-11).
float oneMinusSinc(float x) {
  if (x >= 0.5f) return (x - sin(x)) / x;
  float x2 = x * x;
  return x2 / 6.0f * (1.0f - x2 / 20.0f * (1.0f - x2 / 42.0f * (1.0f - x2 / 72.0f)));
}

// max(0, cos x)^p for an angle x (|x| < 3 pi / 2), p >= 0. 1 - cos x is taken as
// 2 sin^2(x / 2), which keeps its relative precision near the peak (p = 10^4).
float cosPowerOfAngle(float x, float p) {
  if (!(abs(x) < LINEA_HALF_PI)) return 0.0f;
  float s = sin(0.5f * x);
  return powOneMinus(2.0f * s * s, p);
}

// Diffuse and specular integrals over the sub-segment [ta, tb] of the frame's light, all of it
// above the tangent plane (the caller cuts, at liftOffLightLine's point).
// horizonA (horizonB) says that ta (tb) is where the tangent plane cuts the segment: the
// specular integral then takes that end's angle from N in the light plane instead of from the
// float t, which resolves it only to ulp(t) L / d (6e-4 rad at d = 1e-4 L near the foot).
//
// The cylinder model (DESIGN.md section 2) weights both integrands by sin(phi), phi the angle
// of omega from the light's axis; in the light plane sin(phi) = cos(theta), theta measured from
// the perpendicular e2 dropped from P onto the line. With N.omega = ne cos(theta) + nu
// sin(theta) (ne = N.e2, nu = N.u) and dl / r^2 = dtheta / d:
//   diffuse  = 1/d integral (ne cos + nu sin) cos dtheta
//            = [ne (Delta - sin Delta) + 2 sin(Delta) cos(thetaM) N.omegaM] / (2 d),
// Delta = theta1 - theta0, thetaM = (theta0 + theta1) / 2 (product to sum: cos^2 = (1 + cos
// 2theta) / 2, sin cos = sin 2theta / 2, then sum to product). sin(Delta) / d = subLength /
// (r0 r1) and the bisector omegaM of the two ends' directions are algebraic in d, s0, s1, so
// nothing divides by a vanishing d: on the line's extension (sin(phi) -> 0) the value goes to
// 0 like d, as it must.
//   specular = |R_p|^n / d integral max(0, cos(theta - thetaR))^n cos(theta) dtheta; with
//   x = theta - thetaR, cos(theta) = cos(x) cos(thetaR) - sin(x) sin(thetaR), so
//            = |R_p|^n / d [cos(thetaR) (G_{n+1}(x1) - G_{n+1}(x0))
//                           + sin(thetaR) (c(x1)^(n+1) - c(x0)^(n+1)) / (n + 1)],
//   c = max(0, cos): the Chebyshev antiderivative at shininess n + 1 (fit) and a closed form.
vec2 linearLightSegment(LinearLightFrame f, float ta, float tb, bool horizonA, bool horizonB,
                        ChebFit fit) {
  float subLength = (tb - ta) * f.L;
  if (!(subLength > 0.0f)) return vec2(0.0f);
  vec3 N = f.N;
  vec3 R = f.R;
  vec3 u = f.u;
  vec3 e2 = f.e2;
  float d = f.d;
  bool cylinder = f.emission == LINEA_EMISSION_CYLINDER;

  // From the lifted P to the piece's ends, from toA. (A + t (B - A) rounded first, then less P,
  // lost the ends' offsets far from the origin: at coordinates of 3e4 an end 0.5 mm from P came
  // out at P itself, and the diffuse term 0 / 0.)
  vec3 l0 = f.toA + ta * f.ab;
  vec3 l1 = f.toA + tb * f.ab;
  float r0 = length(l0);
  float r1 = length(l1);
  // |l0 x l1| = d * subLength.
  float s0 = dot(l0, u);
  float s1 = s0 + subLength;

  float c = d * subLength;
  float dTheta = atan(c, d * d + s0 * s1);  // theta1 - theta0, without cancellation
  // dTheta / d, also where d -> 0 (P on the line's extension, beyond an end): there
  // atan(c, x) / d -> subLength / x, x = d^2 + s0 s1 > 0.
  float x = d * d + s0 * s1;
  float perD = dTheta > 1e-3f || !(x > 0.0f) ? dTheta / d : subLength / x;
  // The bisector of the ends' directions l0 / r0, l1 / r1 in the light plane's (e2, u) frame:
  // cos and sin of thetaM times |l0 / r0 + l1 / r1| (nonzero: dTheta < pi off the segment).
  float bisE = d / r0 + d / r1;
  float bisU = s0 / r0 + s1 / r1;
  float bis2 = max(bisE * bisE + bisU * bisU, 1e-30f);

  float diffuse;
  if (cylinder) {
    float ne = dot(N, e2);
    float nu = dot(N, u);
    diffuse = 0.5f * ne * perD * oneMinusSinc(dTheta) +
              subLength * bisE * (ne * bisE + nu * bisU) / (r0 * r1 * bis2);
  } else {
    // Diffuse, closed vector form (DESIGN.md section 2):
    //   L (N.l0/|l0| + N.l1/|l1|) / (|l0||l1| + l0.l1).
    // The denominator cancels when l0 and l1 point apart (P beside the segment); there it
    // equals |l0 x l1|^2 / (|l0||l1| - l0.l1), which does not.
    float l01 = dot(l0, l1);
    float denom = l01 >= 0.0f ? r0 * r1 + l01 : c * c / (r0 * r1 - l01);
    diffuse = subLength * (max(dot(N, l0), 0.0f) / r0 + max(dot(N, l1), 0.0f) / r1) / denom;
  }
  diffuse = max(diffuse, 0.0f);

  // Specular: |R_p|^n / d * [G(theta1 - thetaR) - G(theta0 - thetaR)] (isotropic).
  float n = f.n;
  float specular;
  float simpsonMax = f.nearLine ? LINEA_SIMPSON_NEAR_MAX_WIDTH : LINEA_SIMPSON_MAX_WIDTH;
  if (dTheta * sqrt(n + 1.0f) < simpsonMax) {
    // dl / r^2 = dtheta / d; the integrand (R.omega)^n sampled at both ends and at the angular
    // midpoint (the bisector of l0 and l1); for the cylinder model times cos(theta) there.
    vec3 w0 = l0 / r0;
    vec3 w1 = l1 / r1;
    vec3 wm = safeNormalize(w0 + w1);
    float f0 = cosPower(R, w0, n);
    float f1 = cosPower(R, w1, n);
    float fm = cosPower(R, wm, n);
    if (cylinder) {
      f0 *= d / r0;
      f1 *= d / r1;
      fm *= bisE * inversesqrt(bis2);
    }
    specular = perD * (f0 + 4.0f * fm + f1) / 6.0f;
  } else {
    float ru = dot(R, u);
    float rw = dot(R, e2);
    float rm = dot(R, cross(u, e2));  // out of the light plane: |R_p|^2 = 1 - rm^2
    // |R_p|^n from 1 - rm^2 near the plane (to relative precision for a huge n), from
    // ru^2 + rw^2 when R stands nearly perpendicular to it, where 1 - rm^2 cancels (|R_p| =
    // 0.003 lost 0.5% to it).
    float rp2 = ru * ru + rw * rw;
    float rpPowN = 1.0f;
    if (n > 0.0f) rpPowN = rp2 < 0.5f ? pow(rp2, 0.5f * n) : powOneMinus(rm * rm, 0.5f * n);
    float thetaR = atan(ru, rw);
    float theta0 = atan(s0, d);
    float theta1 = atan(s1, d);
    if (horizonA || horizonB) {
      // The horizon, N.omega = 0 with omega = cos(theta) e2 + sin(theta) u, on the line's side
      // (cos(theta) > 0).
      float nu = dot(N, u);
      float ne = dot(N, e2);
      float thetaH = nu >= 0.0f ? atan(-ne, nu) : atan(ne, -nu);
      if (horizonA) theta0 = thetaH;
      if (horizonB) theta1 = thetaH;
    }
    float g = chebAntiderivative(fit, theta1 - thetaR) - chebAntiderivative(fit, theta0 - thetaR);
    if (cylinder) {
      // cos(thetaR), sin(thetaR) of R_p's direction (rw, ru) / |R_p|; |R_p| = 0 sees nothing.
      float rp = sqrt(rp2);
      float m = n + 1.0f;
      g = rp > 0.0f ? (rw * g + ru * (cosPowerOfAngle(theta1 - thetaR, m) -
                                      cosPowerOfAngle(theta0 - thetaR, m)) /
                                     m) /
                          rp
                    : 0.0f;
    }
    specular = rpPowN / d * max(g, 0.0f);
  }
  return vec2(diffuse, specular);
}

// One piece of the isotropic model, its frame computed for it alone (a caller with several
// pieces computes the frame once: linearLightFrameOf).
vec2 linearLightSegment(vec3 P, vec3 N, vec3 R, vec3 A, vec3 B, float ta, float tb,
                        bool horizonA, bool horizonB, ChebFit fit) {
  LinearLightFrame frame = linearLightFrameOf(P, N, R, A, B, LINEA_EMISSION_ISOTROPIC, fit);
  return linearLightSegment(frame, ta, tb, horizonA, horizonB, fit);
}

// The unshadowed linear light: tangent-plane cut, then the integrals over what is left, for the
// emission model (fit as linearLightFrameOf takes it).
vec2 linearLightUnshadowedModel(vec3 P, vec3 N, vec3 R, vec3 A, vec3 B, int emission,
                                ChebFit fit) {
  if (!(length(B - A) > 0.0f)) return vec2(0.0f);
  vec3 Q = liftOffLightLine(P, N, A, B);
  float t0;
  float t1;
  if (!tangentPlaneCut(Q, N, A, B, t0, t1)) return vec2(0.0f);
  LinearLightFrame frame = linearLightFrameOf(P, N, R, A, B, emission, fit);
  return linearLightSegment(frame, t0, t1, t0 > 0.0f, t1 < 1.0f, fit);
}

// The same for the paper's isotropic model.
vec2 linearLightUnshadowed(vec3 P, vec3 N, vec3 R, vec3 A, vec3 B, ChebFit fit) {
  return linearLightUnshadowedModel(P, N, R, A, B, LINEA_EMISSION_ISOTROPIC, fit);
}

// The emission model of a light record (its intensity.w, types.glsl).
int emissionOf(GpuLinearLight light) {
  return light.intensity.w > 0.5f ? LINEA_EMISSION_CYLINDER : LINEA_EMISSION_ISOTROPIC;
}

// The cylinder model's weight sin(phi) = |omega x axis| of a point at X seen from P, axis the
// unit direction of the tube it belongs to (points:N stand-ins, DESIGN.md section 2).
float cylinderWeight(vec3 P, vec3 X, vec3 axis) {
  return min(length(cross(safeNormalize(X - P), axis)), 1.0f);
}

// A point light at X: (max(0, N.omega), [N.omega > 0] max(0, R.omega)^n) / r^2.
vec2 pointLightTerms(vec3 P, vec3 N, vec3 R, vec3 X, float n) {
  vec3 l = X - P;
  float r2 = dot(l, l);
  if (!(r2 > 0.0f)) return vec2(0.0f);
  vec3 omega = l * inversesqrt(r2);
  float cosN = dot(N, omega);
  if (cosN <= 0.0f) return vec2(0.0f);
  float spec = cosPower(R, omega, n);
  return vec2(cosN, spec) / r2;
}

// Reflected view direction R = 2 (N.V) N - V.
vec3 reflectView(vec3 N, vec3 V) { return 2.0f * dot(N, V) * N - V; }
