// Traversal of the linear light buffer (DESIGN.md section 3; built by src/core/light_buffer.cpp)
// and the shaded terms of a light with shadows. The includer provides the buffers as
//   GpuLinearLight linearLightAt(int), GpuOccluder occluderAt(int), GpuCell cellAt(int),
//   GpuCellEntry cellEntryAt(int)
//   GpuReceiverGroup receiverGroupAt(int) (where LINEA_RECEIVER_GROUPS)
// (storage buffers and buffer textures in the lighting pass, arrays in the C++ build).
// Requires visibility.glsl and what it requires.

// Relative margin on a fragment's distance to the axis before the sorted lists are cut off:
// covers the rounding of the two distances, computed on different sides in different ways.
const float LINEA_REACH_MARGIN = 1e-4f;

// Relative slack of the cone test against rounding (t and the distances are float).
const float LINEA_CONE_SLACK = 1e-4f;

// The cell of X around the light's axis: sector k covers angles [-pi + 2 pi k / S,
// -pi + 2 pi (k + 1) / S) measured from e1 towards e2; the region is where X's projection onto
// the axis falls. Returns the sector; region, the distance to the axis and X's place within the
// sector (in its bins, 0 to LINEA_SECTOR_BINS: entryArc) are written out.
int lightSectorOf(GpuLinearLight light, vec3 X, OUT(int) region, OUT(float) axisDistance,
                  OUT(float) within) {
  vec3 ax = X - vec3(light.a);
  float t = dot(ax, vec3(light.ab)) / light.ab.w;
  region = t < 0.0f ? LINEA_REGION_BEFORE : (t > 1.0f ? LINEA_REGION_AFTER : LINEA_REGION_CENTRE);
  float x = dot(ax, vec3(light.e1));
  float y = dot(ax, vec3(light.e2));
  axisDistance = length(vec2(x, y));
  int sectors = light.cells.y;
  float place = (preciseAtan2(y, x) + LINEA_PI) * (float(sectors) / (2.0f * LINEA_PI));
  int sector = clamp(int(floor(place)), 0, sectors - 1);
  within = (place - float(sector)) * float(LINEA_SECTOR_BINS);
  return sector;
}

// An entry less than 1 / LINEA_ARC_NEAR of the fragment's distance from the axis is never passed
// by for its arc (outsideSectorArc): its angle's margin would be too wide.
const float LINEA_ARC_NEAR = 4.0f;

// The bins of X's sector that its light plane may lie in (what the walk compares with each
// entry's arc: outsideSectorArc), as [lo, hi] (-1 to LINEA_SECTOR_BINS), packed as lo + 1 and
// hi + 1 in 16 bits each: X's place within the sector (lightSectorOf) padded by
// - the angle's error, 3 LINEA_ATAN2_ERROR: preciseAtan2's, and the map to the sector's place
//   (rounding near 2 pi, of a product up to S, and of S / (2 pi), a division GLSL allows 2.5
//   ULP); and X's position rounded in the float differences and dot products that make x and
//   y, under 4e-7 max |X, A, B| on the way, taken as `margin` = 2e-6 max |X, A, B|, which turns
//   X's angle by under margin / r (the rounding of A and B themselves is no error: the cells
//   are built from the same floats);
// - the exact tests decide in float too: they take an occluder's corners V from O (V - O), so
//   one whose points clear the plane through the axis and X by less than a few float epsilons
//   of max |V, X| may be found to cross it; `margin` therefore bounds the occluders' coordinates
//   as well (the light's e1.w holds max |V, A, B| over the scene's occluders, made once on the
//   CPU: occluderScale, gpuLinearLight; a huge occluder far along the axis, nearly in a plane
//   through it, was found crossing where it missed). A point at distance d from the axis that
//   lies an angle g beyond the plane clears it by about g d; an entry passed by lies at least
//   r / LINEA_ARC_NEAR from the axis, so g > LINEA_ARC_NEAR margin / r is enough.
// Near the axis (margin / r huge), or with no bound of the occluders' coordinates (e1.w
// infinite), the bins are all of them: nothing is passed by.
uint sectorArcOf(GpuLinearLight light, vec3 X, float within, float axisDistance) {
  float margin = 2e-6f * max(maxAbsComponent(X), light.e1.w);
  float perBin = 2.0f * LINEA_PI / (float(light.cells.y) * float(LINEA_SECTOR_BINS));
  float angle = 3.0f * LINEA_ATAN2_ERROR +
                (1.0f + LINEA_ARC_NEAR) * margin / max(axisDistance, 1e-30f);
  float pad = min(angle * (1.0f + 1e-5f) / perBin, 1e6f);
  float top = float(LINEA_SECTOR_BINS);
  float lo = clamp(floor(within - pad), -1.0f, top);
  float hi = clamp(floor(within + pad), -1.0f, top);
  return uint(lo + 1.0f) | uint(hi + 1.0f) << 16u;
}

// All of them (the walk of a tile's list, whose entries span sectors).
uint wholeSectorArc() { return uint(LINEA_SECTOR_BINS + 1) << 16u; }

const float LINEA_HUGE = 1e30f;

// The most cell entries a fragment visits for one light, over all its cells and walks (and for
// one point light's shadow ray): the lighting pass's work per pixel is bounded, so no scene can
// make a frame run unboundedly long (a GPU watchdog would kill it). Occluders past the bound are
// not tested; the light may leak through them. The renderer counts such pixels and says so
// (truncated_pixels in --json).
const int LINEA_MAX_LIGHT_ENTRIES = 16384;

// X's position along the light's axis: 0 at A, 1 at B.
float axialPosition(GpuLinearLight light, vec3 X) {
  return dot(X - vec3(light.a), vec3(light.ab)) / light.ab.w;
}

// The lower edge of slab k (0..20; 0 and 20 are -inf and +inf) for end slabs of width w (the
// light record's e2.w): see types.glsl.
float slabEdge(int k, float w) {
  if (k <= 0) return -LINEA_HUGE;
  if (k >= LINEA_SLABS) return LINEA_HUGE;
  if (k < LINEA_SLABS_BEFORE) return -w * float(1 << (LINEA_SLABS_BEFORE - 1 - k));
  if (k <= LINEA_SLABS_BEFORE + LINEA_SLABS_CENTRE)
    return 0.25f * float(k - LINEA_SLABS_BEFORE);
  return 1.0f + w * float(1 << (k - LINEA_SLABS_BEFORE - LINEA_SLABS_CENTRE - 1));
}

// The slab holding axial position t, for end slabs of width w.
int slabOf(float t, float w) {
  if (t >= 0.0f && t <= 1.0f)
    return LINEA_SLABS_BEFORE + min(int(t * float(LINEA_SLABS_CENTRE)), LINEA_SLABS_CENTRE - 1);
  // Before A, or after B mirrored onto before A: 1 - t.
  float u = t < 0.0f ? t : 1.0f - t;
  int k = LINEA_SLABS_BEFORE - 1;
  while (k > 0 && u < slabEdge(k, w)) --k;
  return t < 0.0f ? k : LINEA_SLABS - 1 - k;
}

// The light triangle O, A', B' of a shaded fragment (A', B' at t = lo, hi on the axis, O at tO)
// as the cone tests read it, with the reciprocals of O's run from each end along the axis made
// once for a run of entries, so that the test of each entry multiplies rather than divides. A
// run shorter than LINEA_CONE_RUN_MIN has no reciprocal (0): that side then rules nothing out
// (always finite, and on the safe side). perLo's sign says which side of lo O lies on (> 0:
// tO > lo), perHi's which side of hi (> 0: hi > tO).
struct LightCone {
  float tO;
  float lo;
  float hi;
  float perLo;  // 1 / (tO - lo)
  float perHi;  // 1 / (hi - tO)
};

const float LINEA_CONE_RUN_MIN = 1e-30f;

LightCone lightConeOf(float tO, float lo, float hi) {
  LightCone c;
  c.tO = tO;
  c.lo = lo;
  c.hi = hi;
  c.perLo = abs(tO - lo) >= LINEA_CONE_RUN_MIN ? 1.0f / (tO - lo) : 0.0f;
  c.perHi = abs(hi - tO) >= LINEA_CONE_RUN_MIN ? 1.0f / (hi - tO) : 0.0f;
  return c;
}

// The light triangle's cone test: a point of the triangle at axial position t is at most
// alpha(t) times O's distance from the axis, with alpha the largest weight of O among the
// triangle's points there (distance to the axis is convex, and zero at A' and B'). alpha is 1 at
// t = tO and falls linearly to each end, so over an occluder's axial extent [ta, tb] it peaks at
// clamp(tO, ta, tb). Returns that peak; an occluder farther from the axis than peak * reach
// cannot meet the triangle.
float lightTriangleReach(LightCone c, float ta, float tb) {
  float t = clamp(c.tO, ta, tb);
  float alpha = 1.0f;
  if (c.perLo > 0.0f) alpha = min(alpha, (t - c.lo) * c.perLo);
  if (c.perHi > 0.0f) alpha = min(alpha, (c.hi - t) * c.perHi);
  return max(alpha, 0.0f);
}

float lightTriangleReach(float tO, float lo, float hi, float ta, float tb) {
  return lightTriangleReach(lightConeOf(tO, lo, hi), ta, tb);
}

// The pieces of an entry's occluder to test (hiddenByPiece), as bits: those its entry names (a
// tile's list leaves out the faces of a box that no point of the tile faces), else all.
uint entryPieces(GpuCellEntry e, GpuOccluder o) {
  uint named = e.occluder >> LINEA_ENTRY_PIECES_SHIFT;
  return named != 0u ? named : (1u << uint(occluderPieces(o))) - 1u;
}

// The light triangle's near side (the cone test bounds the distance to the axis from above;
// this, from below): where the apex O lies beyond an end of [lo, hi] on the axis, past hi say,
// the triangle's points at axial position t (hi <= t <= tO) are at least (t - hi) / (tO - hi)
// times O's distance from the axis (the edge from X(hi) to O), and none lies past tO; mirrored
// before lo. Returns that least weight at the occluder's end nearest O (over 1: the occluder
// lies wholly past O), 0 where O lies within [lo, hi] (no near side).
float lightTriangleFloor(LightCone c, float ta, float tb) {
  if (c.perHi < 0.0f) return (c.hi - ta) * c.perHi;  // tO > hi
  if (c.perLo < 0.0f) return (tb - c.lo) * c.perLo;  // tO < lo
  return 0.0f;
}

// The entry's [tLo, tHi] (GpuCellEntry, types.glsl).
vec2 entryAxialExtent(GpuCellEntry e) {
  return unpackHalf2x16(e.axialExtent);
}

// The entry's upper bound of distance to the axis (GpuCellEntry, types.glsl).
float entryAxisDistanceMax(GpuCellEntry e) {
  return uintBitsToFloat(e.farAndArc << 16u);
}

// The bins [lo, hi] of its sector that the entry's occluder reaches (GpuCellEntry).
ivec2 entryArc(GpuCellEntry e) {
  return ivec2(int((e.farAndArc >> 16u) & 0xFFu), int(e.farAndArc >> 24u));
}

// Whether the fragment's light plane (through the axis and its X) passes the entry's occluder by:
// the entry's bins and the fragment's (sectorArcOf: X's angle, padded for its error and the
// exact tests' rounding) do not meet, and the entry lies at least r / LINEA_ARC_NEAR from the
// axis (reach is r with its margin). The light triangle lies in that plane (on X's side of the
// axis), so such an occluder hides nothing. Not in the shadow rays of point lights
// (cellBlocksSegment): their copy of it cost 50 instructions, over the budget of the boxes'
// program (tests/apps/shader_stats_test.cpp).
bool outsideSectorArc(GpuCellEntry e, uint arc, float reach) {
  // The entry's bins against the fragment's, which are packed plus 1.
  ivec2 bins = entryArc(e) + 1;
  return (bins.y < int(arc & 0xFFFFu) || bins.x > int(arc >> 16u)) &&
         e.axisDistance * LINEA_ARC_NEAR >= reach;
}

// The cone test, and the near side's (lightTriangleFloor): the entry's bounds of distance
// [axisDistance, axisDistanceMax] over its axial extent against the light triangle's, with
// reach O's distance from the axis (with margin) and slack for rounding on either side.
bool outsideLightTriangle(GpuCellEntry e, LightCone c, float reach) {
  vec2 t = entryAxialExtent(e);
  float floorWeight = lightTriangleFloor(c, t.x, t.y);
  return e.axisDistance > reach * (lightTriangleReach(c, t.x, t.y) + LINEA_CONE_SLACK) ||
         floorWeight > 1.0f + LINEA_CONE_SLACK ||
         entryAxisDistanceMax(e) * (1.0f + 2.0f * LINEA_REACH_MARGIN) <
             reach * (floorWeight - LINEA_CONE_SLACK);
}

bool outsideLightTriangle(GpuCellEntry e, float tO, float lo, float hi, float reach) {
  return outsideLightTriangle(e, lightConeOf(tO, lo, hi), reach);
}

// lightTriangleReach for a group of fragments (a screen tile: tile_lists.cpp) whose apexes lie
// at axial positions in [tOLo, tOHi] and whose light triangles lie within [lo, hi] on the axis:
// a bound of each one's peak over [ta, tb]. Left of every apex (tb < tOLo) a triangle's weight
// (t - lo') / (tO - lo') falls as lo' >= lo and tO >= tOLo grow, so the group's is at lo and
// tOLo; right of them the same mirrored; elsewhere 1.
float groupTriangleReach(float tOLo, float tOHi, float lo, float hi, float ta, float tb) {
  if (tb < tOLo) return tOLo > lo ? max((tb - lo) / (tOLo - lo), 0.0f) : 1.0f;
  if (ta > tOHi) return hi > tOHi ? max((hi - ta) / (hi - tOHi), 0.0f) : 1.0f;
  return 1.0f;
}

// lightTriangleFloor for such a group, whose light triangles lie within [0, 1] on the axis: a
// bound from below of each one's weight at the near end of [ta, tb]. Past B (tOLo > 1) the
// weight (ta - h) / (tO - h) of a triangle over [lo', h] is monotone in h (rising where ta > tO,
// falling where ta < tO), so at least its value at h = 0 or h = 1, and each of those falls as tO
// grows (ta > 1; else the weight is at most 0 at h = 1): the least of the two at tOHi. Before A
// the same mirrored. Elsewhere 0 (some apex may lie within the light's span).
float groupTriangleFloor(float tOLo, float tOHi, float ta, float tb) {
  if (tOLo > 1.0f) return min(ta / tOHi, (ta - 1.0f) / (tOHi - 1.0f));
  if (tOHi < 0.0f) return min(tb / tOLo, (1.0f - tb) / (1.0f - tOLo));
  return 0.0f;
}

// Subtracts what the occluders listed in one cell hide, adds the occluders tested to tested and
// takes the entries passed from budget (one counter of each for all of a fragment's cells, so
// that no register holds a count per cell; the walk stops where the budget ends). The cell
// holds what lies within [ta, tb] on the axis (a slab of a sector, or all of a tile's list:
// -LINEA_HUGE, LINEA_HUGE). The list is sorted by distance to the axis, and no point of the
// light triangle within [ta, tb] is farther from the axis than lightTriangleReach over it times
// its apex's: the first entry beyond that ends the walk. Entries the cone test rules out are
// skipped; the triangle shrinks to the visible set's span [vs.lo[0], spanHi] as occluders hide
// its ends (spanHi is visibleSetEnd(vs), kept apart). tO is the apex's axial position, reach
// its distance to the axis (with margin). A box takes three steps of the walk, one per face
// turned towards O (hiddenByPiece, boxFace), so that the walk has one quad test and one
// subtraction for every kind of occluder (each inlined copy costs registers and instructions);
// the cracks that rounding opens between a box's faces are dropped as a mesh's are
// (LINEA_MIN_VISIBLE_PIECE). The occluders [skip.x, skip.x + skip.y) are passed by unread (the
// receiver's group: receiverSkip). Entries whose arc O's angle lies beyond are passed by
// (outsideSectorArc; `arc` from sectorArcOf).
void subtractCell(int cell, float ta, float tb, LightPlane lp, float tO, float reach, uint arc,
                  uvec2 skip, INOUT(VisibleSet) vs, INOUT(float) spanHi, INOUT(int) budget,
                  INOUT(int) tested, INOUT(bool) truncated) {
  GpuCell c = cellAt(cell);
  uint count = min(c.count, uint(max(budget, 0)));
  bool cut = c.count > count;
  // Entries by their index in the buffer, up to last; the budget is charged for those passed
  // (what it holds plus first, less the index reached).
  uint i = c.first;
  uint last = c.first + count;
  budget += int(c.first);
  float slabReach =
      reach * (lightTriangleReach(tO, vs.lo[0], spanHi, ta, tb) + LINEA_CONE_SLACK);
  uint pieces = 0u;  // entry i's pieces still to test, as bits (0: entry i not begun)
  while (i < last) {
    if (pieces == 0u) {
      // The next entry worth a test, found by the cone test in a loop of its own: SIMD lanes
      // run a loop's body while any lane needs it, so a lane that skips an entry would
      // otherwise wait through another lane's test of it.
      bool found = false;
      // Made for each run of entries, not held through the test below (held, it cost 8 VGPRs
      // on RDNA2: docs/bench/shader-stats.md).
      LightCone cone = lightConeOf(tO, vs.lo[0], spanHi);
      for (; i < last; ++i) {
        GpuCellEntry e = cellEntryAt(int(i));
        if (e.axisDistance > slabReach) break;
#if LINEA_RECEIVER_GROUPS
        if ((e.occluder & LINEA_ENTRY_INDEX) - skip.x < skip.y) continue;
#endif
        if (outsideLightTriangle(e, cone, reach)) continue;
#if (LINEA_LINEAR_WALK & 1) != 0
        if (outsideSectorArc(e, arc, reach)) continue;
#endif
        ++tested;
#if LINEA_BOX_CELLS && (LINEA_LINEAR_WALK & 2) != 0
        // A box takes up to three steps of the walk (its faces): where the light plane passes
        // it by, none is taken. Only in the walk of tile lists with boxes, a software
        // rasteriser's (tile_lists.h), where it measured a gain (commit message); elsewhere
        // it cost more than it saved, or instructions a GPU program has no room for.
        if (!meetsLightPlane(lp, occluderAt(int(e.occluder & LINEA_ENTRY_INDEX)))) continue;
#endif
        found = true;
        break;
      }
      if (!found) break;
    }
    GpuCellEntry e = cellEntryAt(int(i));
    GpuOccluder o = occluderAt(int(e.occluder & LINEA_ENTRY_INDEX));
#if LINEA_BOX_CELLS
    if (pieces == 0u) pieces = entryPieces(e, o);
    int piece = findLSB(pieces);
    pieces &= pieces - 1u;
    vec2 h = hiddenByPiece(lp, o, piece);
#else
    vec2 h = hiddenByTriangleOrSphere(lp, o);  // the scene has no boxes: pieces stays 0
#endif
    if (pieces == 0u) ++i;
    if (h.x < h.y) {
      subtractHidden(vs, h.x, h.y);
      if (vs.count == 0) break;
      spanHi = visibleSetEnd(vs);
    }
  }
  // Cut by the bound (the reach and an empty set end the walk before last), where the first
  // entry cut off was within reach.
  if (cut && i == last && vs.count != 0 && cellEntryAt(int(last)).axisDistance <= slabReach)
    truncated = true;
  budget -= int(i);
}

// The sector's slabs that list anything, as bits (the mask cells after the slab cells,
// types.glsl).
// x: the cells of triangles and spheres, y: those walked first (boxes, long polygons).
uvec2 sectorSlabMasks(GpuLinearLight light, int sector) {
  GpuCell m = cellAt(light.cells.x + 2 * LINEA_SLABS * light.cells.y + sector);
  return uvec2(m.first, m.count);
}

// The bits of slabs kFirst..kLast (0 <= kFirst, kLast < LINEA_SLABS), as the masks hold them.
uint slabsFrom(int kFirst) { return 0xFFFFFFFFu << uint(kFirst); }
uint slabsThrough(int kLast) { return 0xFFFFFFFFu >> uint(31 - kLast); }

// True when a segment from O (axial position tO) to X (on the axis at tX) crosses an occluder
// listed in the cell; counts the tests. The segment is a light triangle with A' = B' = X.
bool cellBlocksSegment(int cell, int slab, float w, vec3 O, vec3 X, float tO, float tX,
                       float reach, INOUT(int) budget, INOUT(int) tested, INOUT(bool) truncated) {
  GpuCell c = cellAt(cell);
  LightCone cone = lightConeOf(tO, tX, tX);
  float slabReach =
      reach *
      (lightTriangleReach(cone, slabEdge(slab, w), slabEdge(slab + 1, w)) + LINEA_CONE_SLACK);
  // Bounded as subtractCell is: what lies beyond the bound is not tested (the ray passes).
  uint count = min(c.count, uint(max(budget, 0)));
  uint k = 0u;
  bool blocked = false;
  for (; k < count; ++k) {
    GpuCellEntry e = cellEntryAt(int(c.first + k));
    if (e.axisDistance > slabReach) break;
    if (outsideLightTriangle(e, cone, reach)) continue;
    ++tested;
    if (segmentHitsOccluder(O, X, occluderAt(int(e.occluder & LINEA_ENTRY_INDEX)))) {
      blocked = true;
      break;
    }
  }
  if (!blocked && k == count && c.count > count &&
      cellEntryAt(int(c.first + count)).axisDistance <= slabReach)
    truncated = true;
  budget -= int(k);
  return blocked;
}

// Subtracts from vs what the occluders listed in the fragment's cells hide (the light's own cells
// around O, or its tile's list: linearLightShadowedIn); counts as subtractCell.
void subtractCells(GpuLinearLight light, int sector, float tO, float reach, uint arc,
                   LightPlane lp, int tileCells, uvec2 skip, INOUT(VisibleSet) vs, INOUT(int) budget,
                   INOUT(int) tested, INOUT(bool) truncated) {
  if (vs.count == 0) return;
  // The set is one interval, [lp.t0, lp.t1].
  float spanHi = lp.t1;
#if (LINEA_LINEAR_WALK & 2) != 0
  if (tileCells >= 0) {
    subtractCell(tileCells, -LINEA_HUGE, LINEA_HUGE, lp, tO, reach, wholeSectorArc(), skip, vs,
                 spanHi, budget, tested, truncated);
    return;
  }
#endif
  int base = light.cells.x + LINEA_SLABS * sector;
  float w = light.e2.w;
#if (LINEA_LINEAR_WALK & 1) == 0
  // This program walks tile lists only.
#elif LINEA_FIRST_CELLS
  // The slabs the light triangle spans that list anything, from O's towards the light's far
  // end, as bits (LINEA_SLABS <= 32); the span shrinks with the visible set. The cells of boxes
  // and long polygons first (large, they hide the most and shrink the span soonest), then the
  // others, in one loop: the walk is compiled once.
  uint span = slabsFrom(slabOf(min(tO, lp.t0), w)) & slabsThrough(slabOf(max(tO, spanHi), w));
  uvec2 masks = sectorSlabMasks(light, sector);
  uint slabs = masks.y & span;
  uint later = masks.x & span;
  int cells = base + LINEA_SLABS * light.cells.y;
  for (int n = 0; n < 2 * LINEA_SLABS; ++n) {
    if (slabs == 0u) {
      slabs = later & span;
      if (slabs == 0u) break;
      later = 0u;
      cells = base;
    }
    int k = findLSB(slabs);
    slabs &= slabs - 1u;
    float before = spanHi;
    subtractCell(cells + k, slabEdge(k, w), slabEdge(k + 1, w), lp, tO, reach, arc, skip, vs,
                 spanHi, budget, tested, truncated);
    if (vs.count == 0) break;
    if (spanHi < before) {
      span &= slabsThrough(slabOf(max(tO, spanHi), w));
      slabs &= span;
    }
  }
#else
  // The slabs the light triangle spans, from O's towards the light's far end; the span shrinks
  // with the visible set.
  for (int k = slabOf(min(tO, lp.t0), w); k <= slabOf(max(tO, spanHi), w); ++k) {
    subtractCell(base + k, slabEdge(k, w), slabEdge(k + 1, w), lp, tO, reach, arc, skip, vs,
                 spanHi, budget, tested, truncated);
    if (vs.count == 0) break;
  }
#endif
}

// The occluders a walk may pass by unread, as [x, x + y): the receiver's group g where the light
// triangle O, X(t0), X(t1) (O = Q + offset) lies wholly above the group's band or wholly below
// it (a triangle is convex: beyond the band at its corners, it is beyond it everywhere, and
// meets no occluder within the band), else none. The corners' heights are compared with a
// margin for their rounding: a float dot product of the unit n with x, less d, is off by under
// 4e-7 (|d| + 2 max |x_i|), and X(t) by as much again. O's height is taken as Q's plus the
// offset's, the offset kept apart as the light plane keeps it.
uvec2 receiverSkip(GpuReceiverGroup g, vec3 Q, vec3 offset, LightAxis ax, float t0, float t1) {
  if (g.count == 0u) return uvec2(0u);
  vec3 n = vec3(g.plane);
  float d = g.plane.w;
  float margin =
      1e-6f * (abs(d) + 2.0f * max(maxAbsComponent(Q), max(maxAbsComponent(ax.A),
                                                           maxAbsComponent(ax.B))));
  float hO = (dot(n, Q) - d) + dot(n, offset);
  float h0 = dot(n, ax.A + t0 * ax.ab) - d;
  float h1 = dot(n, ax.A + t1 * ax.ab) - d;
  bool above = min(hO, min(h0, h1)) > g.hi + margin;
  bool below = max(hO, max(h0, h1)) < g.lo - margin;
  return above || below ? uvec2(g.first, g.count) : uvec2(0u);
}

// Subtracts from vs, the visible set of [t0, t1], what the occluders hide from Q (the lifted
// fragment, normal N) through its cells; counts as subtractCell. What depends on the window
// (the light plane's range) is found here, per walk, so that nothing of it is held while the
// visible pieces are integrated. `receiver` names the group of the fragment's own surface
// (receiverGroupAt; -1 for none): the group is read here, per walk, so that only its index is
// held through the light loop.
void subtractShadows(vec3 Q, vec3 N, GpuLinearLight light, float t0, float t1, int tileCells,
                     int receiver, INOUT(VisibleSet) vs, INOUT(int) budget, INOUT(int) tested,
                     INOUT(bool) truncated) {
  LightAxis ax = axisOf(light);
  vec3 offset = shadowOffset(Q, N, ax.A, ax.B);
  LightPlane lp;
  if (!lightPlaneFromShadow(Q, offset, ax, t0, t1, lp)) return;
  int region;
  float axisDistance;
  float within;
  int sector = lightSectorOf(light, Q + offset, region, axisDistance, within);
  float reach = axisDistance * (1.0f + LINEA_REACH_MARGIN);
  float tO = axialPosition(light, Q + offset);
  uint arc = sectorArcOf(light, Q + offset, within, axisDistance);
#if LINEA_RECEIVER_GROUPS
  uvec2 skip =
      receiver >= 0 ? receiverSkip(receiverGroupAt(receiver), Q, offset, ax, t0, t1) : uvec2(0u);
#else
  uvec2 skip = uvec2(0u);
#endif
  subtractCells(light, sector, tO, reach, arc, lp, tileCells, skip, vs, budget, tested,
                truncated);
}

// The most walks of a fragment's cells for one light (linearLightShadowedIn). A fragment that
// would need more keeps what its last walk found: darker than exact, and flagged.
const int LINEA_MAX_SHADOW_WALKS = 32;

// One linear light with shadows: x = diffuse, y = specular integral (linear_light.glsl, over
// the visible sub-intervals), z = occluders tested, w = 1 when the visible pieces did not fit in
// LINEA_MAX_SHADOW_WALKS walks, + 2 when the walks met more than LINEA_MAX_LIGHT_ENTRIES entries
// and stopped there.
// tileCells >= 0 names the cell of the fragment's screen tile for this light (tile_lists.h),
// walked instead of the light's own (LINEA_LINEAR_WALK, types.glsl); it lists every occluder
// that can hide anything of the tile's light triangles, so the result is the same. `receiver`
// names the group of the fragment's own surface (GpuReceiverGroup, types.glsl; -1 for none),
// whose occluders the walks pass by unread where the light triangle clears their band
// (receiverSkip): the result is the same.
// Exact beyond the visible set's capacity: a set that fills ends early (VisibleSet, types.glsl)
// and holds the exact visible pieces of [t0, end]; they are integrated, and the cells are walked
// again for [end, t1] (a fragment walks again when its set fills at some cut, which a light
// seen in 3 pieces or fewer can do, by the order of the cuts). Where a window ends, the light
// just before it is hidden, so the windows' pieces are the exact pieces whatever the order. The
// light plane and the frame are made again for each walk (holding the light plane across the
// loop measured no fewer registers on RDNA2: docs/bench/shader-stats.md); only fragments that
// walk again pay for that.
vec4 linearLightShadowedIn(vec3 P, vec3 N, vec3 R, GpuLinearLight light, ChebFit fit,
                           bool shadows, int tileCells, int receiver) {
  LightAxis ax = axisOf(light);
  if (!(ax.L > 0.0f)) return vec4(0.0f);
  vec3 Q = liftOffLightLine(P, N, ax);
  float t0;
  float t1;
  if (!tangentPlaneCut(Q, N, ax.A, ax.B, t0, t1)) return vec4(0.0f);
  vec2 sum = vec2(0.0f);
  int tested = 0;
  bool overflowed = false;
  bool truncated = false;
  int budget = LINEA_MAX_LIGHT_ENTRIES;  // entries left to visit, over all walks
  float from = t0;
  for (int walks = 1; walks <= LINEA_MAX_SHADOW_WALKS; ++walks) {
    // A walk with the budget spent would test nothing and find the rest lit: the rest is
    // dropped instead (darker), and flagged.
    if (shadows && budget <= 0) {
      truncated = true;
      break;
    }
    VisibleSet vs = visibleSetOf(from, t1);
    if (shadows)
      subtractShadows(Q, N, light, from, t1, tileCells, receiver, vs, budget, tested, truncated);
    LinearLightFrame frame = linearLightFrameOf(P, N, R, ax, emissionOf(light), fit);
    // Piece i read by selects over constant indices: an index that varies per lane made a SIMD
    // rasteriser load each lane's piece apart (llvmpipe: the cafeteria's lighting 5% slower,
    // with and without shadows; on RDNA2 the same VGPRs and waves).
    for (int i = 0; i < vs.count; ++i) {
      float lo = vs.lo[0];
      float hi = vs.hi[0];
      for (int k = 1; k < LINEA_MAX_VISIBLE; ++k) {
        lo = i == k ? vs.lo[k] : lo;
        hi = i == k ? vs.hi[k] : hi;
      }
      sum += linearLightSegment(frame, lo, hi, lo == t0 && t0 > 0.0f, hi == t1 && t1 < 1.0f, fit);
    }
    if (!vs.overflowed) break;
    overflowed = walks == LINEA_MAX_SHADOW_WALKS;
    from = windowEnd(vs, t1);
  }
  return vec4(sum, float(tested), (overflowed ? 1.0f : 0.0f) + (truncated ? 2.0f : 0.0f));
}

// The same, walking the light's own cells, with no receiver group.
vec4 linearLightShadowed(vec3 P, vec3 N, vec3 R, GpuLinearLight light, ChebFit fit,
                         bool shadows) {
  return linearLightShadowedIn(P, N, R, light, fit, shadows, -1, -1);
}

// Whether the point light is visible from O, and the occluders tested on the way. The light's
// shadow.x names the linear light record whose cells it walks: for points:N the linear light it
// stands for, whose cells list everything its light triangles can meet; for a scene point
// light a virtual segment through it (appendPointLightCells).
bool pointLightVisible(vec3 O, GpuPointLight light, INOUT(int) tested, INOUT(bool) truncated) {
  vec3 X = vec3(light.position);
  GpuLinearLight source = linearLightAt(light.shadow.x);
  int region;
  float axisDistance;
  float within;
  int sector = lightSectorOf(source, O, region, axisDistance, within);
  float reach = axisDistance * (1.0f + LINEA_REACH_MARGIN);
  int base = source.cells.x + LINEA_SLABS * sector;
  float w = source.e2.w;
  float tO = axialPosition(source, O);
  float tX = axialPosition(source, X);
  int budget = LINEA_MAX_LIGHT_ENTRIES;
#if LINEA_FIRST_CELLS
  uint span = slabsFrom(slabOf(min(tO, tX), w)) & slabsThrough(slabOf(max(tO, tX), w));
  uvec2 masks = sectorSlabMasks(source, sector);
  // Boxes and long polygons (y, in the cells after the others) first, as linearLightShadowed:
  // large, they end the ray soonest. Then the rest (x).
  for (int kind = 0; kind < 2; ++kind) {
    uint slabs = (kind == 0 ? masks.y : masks.x) & span;
    int cells = base + (kind == 0 ? LINEA_SLABS * source.cells.y : 0);
    while (slabs != 0u) {
      int k = findLSB(slabs);
      slabs &= slabs - 1u;
      if (cellBlocksSegment(cells + k, k, w, O, X, tO, tX, reach, budget, tested, truncated))
        return false;
    }
  }
#else
  for (int k = slabOf(min(tO, tX), w); k <= slabOf(max(tO, tX), w); ++k)
    if (cellBlocksSegment(base + k, k, w, O, X, tO, tX, reach, budget, tested, truncated))
        return false;
#endif
  return true;
}
