// Constants and structures shared by the shaders and the C++ core (DESIGN.md section 5).
// Kept apart from the functions: in C++ the types are public, the functions TU-local.

const int LINEA_CHEB_MAX_DEGREE = 16;
const int LINEA_CHEB_MAX_COEFFS = LINEA_CHEB_MAX_DEGREE + 2;

struct ChebFit {
  float shininess;  // n
  float thetaC;     // cut-off angle, in (0, pi/2]
  int count;        // number of antiderivative coefficients used (degree + 2)
  float c[LINEA_CHEB_MAX_COEFFS];
  int tableBase;  // the lighting pass: the slot's first texel in the Chebyshev table, from which
                  // chebyshev.glsl reads the fit where it is used (LINEA_CHEB_COEFFICIENT)
};


// Emission models of a linear light (DESIGN.md section 2): every element an isotropic emitter
// (the paper's), or a Lambertian tube, each element emitting I sin(phi) about the axis.
const int LINEA_EMISSION_ISOTROPIC = 0;
const int LINEA_EMISSION_CYLINDER = 1;

// GPU buffer layouts (std430), one definition for both languages: the C++ side checks the
// sizes and offsets with static_assert in src/gpu/gpu_layouts.h.
struct GpuLinearLight {
  vec4 a;          // xyz: end point A
  vec4 b;          // xyz: end point B
  vec4 ab;         // xyz: B - A, w: |B - A|^2 (lightAxisOf, derived on the CPU: see LightAxis)
  vec4 u;          // xyz: (B - A) / L, w: L = |B - A|
  vec4 uErr;       // xyz: (B - A) exactly, minus u L; w: the clearance LINEA_LINE_CLEARANCE L
  vec4 intensity;  // rgb: intensity per unit length; w: emission model (LINEA_EMISSION_*)
  vec4 e1;         // xyz: unit, perpendicular to B - A: angle 0 of the sectors around the axis;
                   // w: the largest |coordinate| of the occluders and of A and B
                   // (occluderScale, gpuLinearLight; sectorArcOf)
  vec4 e2;         // xyz: unit, (B - A) / L x e1: angle pi/2; w: the width in t of the
                   // slabs next to A and B (endSlabWidth, light_buffer.h; slabEdge)
  ivec4 cells;     // x: index of the light's first cell (GpuCell), y: sector count S
};

struct GpuPointLight {
  vec4 position;   // xyz
  vec4 intensity;  // rgb; w: emission model of the linear light a points:N light stands for
                   // (cylinder: weighted by sin(phi) about that light's axis, shadow.x)
  ivec4 shadow;    // x: the linear light record whose cells shadow rays walk: the light a
                   // points:N light stands for, or the point light's own virtual segment
};

// Occluders, one array for all lights. Kind in p0.w (with a solid's index above it:
// occluderKind, visibility.glsl). A box is a convex solid (a closed mesh of 12 triangles with 8
// corners c +- e0 +- e1 +- e2, its edges orthogonal) tested as one occluder; a quad is two
// triangles of one mesh that share an edge and make a planar convex quadrilateral (a cylinder's
// side, a wall), tested as one.
const int LINEA_OCCLUDER_TRIANGLE = 0;
const int LINEA_OCCLUDER_SPHERE = 1;
const int LINEA_OCCLUDER_BOX = 2;
const int LINEA_OCCLUDER_QUAD = 3;
// p0.w = kind + LINEA_OCCLUDER_SOLID_STEP (solid index + 1) for a triangle or quad of a closed,
// outward-wound mesh (light_buffer.h, SolidBounds): exact in a float up to 2^21 solids; a
// power of two, so that the kind is its low bits.
const int LINEA_OCCLUDER_SOLID_STEP = 8;
// The kinds a program tests ("model only what a scene requires"): the lighting pass is built for
// those its scene has (src/gpu/renderer.cpp), so that it neither runs nor holds registers for
// the tests of the others (a SIMD rasteriser such as llvmpipe runs every branch of a loop body
// that any lane takes). LINEA_FIRST_CELLS has the walk visit the cells listed first (boxes, and
// polygons long along the axis) and skip empty slabs (the sector masks below); where those
// cells list nothing, the other cells are visited in the same order and the result is the same.
// The C++ build tests every kind.
#ifndef LINEA_SPHERES
#define LINEA_SPHERES 1
#endif
#ifndef LINEA_BOX_CELLS
#define LINEA_BOX_CELLS 1
#endif
#ifndef LINEA_QUADS
#define LINEA_QUADS 1
#endif
#ifndef LINEA_FIRST_CELLS
#define LINEA_FIRST_CELLS 1
#endif
// How linear lights find their occluders, as bits: 1, the cells of their own light buffer; 2,
// the lists of the fragment's screen tile (src/core/tile_lists.h); 3, either, as the caller
// says (the C++ build). A program has only the walk it uses.
#ifndef LINEA_LINEAR_WALK
#define LINEA_LINEAR_WALK 3
#endif
struct GpuOccluder {
  vec4 p0;  // triangle, quad: vertex 0; sphere, box: centre c. w: kind (and solid)
  vec4 p1;  // triangle, quad: vertex 1, w: a; sphere: x = radius; box: e0, w: lambda
  vec4 p2;  // triangle, quad: vertex 2, w: b; box: e1 (e2 = lambda (e0 x e1)), w: 0
};  // a quad's vertex 3 is v2 + a (v1 - v0) + b (v2 - v0) (quadFourthCorner); a triangle's a and
    // b are 0

// The linear light buffer (DESIGN.md section 3): per light, S sectors x 3 regions (before A,
// between A and B, after B), each region cut into slabs along the axis, so that a fragment
// walks only the slabs its light triangle spans, each with its own reach (light_buffer.glsl).
// In t (0 at A, 1 at B) the slabs' edges are -inf, -64 w, -32 w, ..., -2 w, -w | 0, 0.25, 0.5,
// 0.75 | 1, 1 + w, 1 + 2 w, ..., 1 + 64 w, +inf, w the light's end slab width (its record's e2.w;
// 0.25 unless the scene says otherwise: endSlabWidth, light_buffer.h; slabEdge); cell = first +
// 20 sector + slab, each a run of entries sorted by axisDistance, listing triangles and
// spheres. The next 20 S cells (cell + 20 S) list the boxes and the triangles and quads at least
// kLongAlongTheAxis of the light long along its axis (light_buffer.h), which a walk visits first
// (large, they hide the most and shrink the light triangle soonest). Then come S mask cells, one
// per sector (first + 40 S + sector): bit k of `first` (of `count`) is set when the sector's slab
// k lists any triangle or sphere (anything walked first), so that a walk visits only those (most
// of a room's cells are empty).
const int LINEA_REGION_BEFORE = 0;  // t < 0, before A
const int LINEA_REGION_CENTRE = 1;  // 0 <= t <= 1
const int LINEA_REGION_AFTER = 2;   // t > 1, after B
const int LINEA_SLABS_BEFORE = 8;
const int LINEA_SLABS_CENTRE = 4;
const int LINEA_SLABS = 20;  // per sector: 8 before A, 4 between, 8 after B
struct GpuCell {
  uint first;  // index of the first GpuCellEntry
  uint count;
};
struct GpuCellEntry {
  uint occluder;       // index into the occluder array (LINEA_ENTRY_INDEX bits); in a tile's
                       // list (src/core/tile_lists.h) the bits above name the pieces of the
                       // occluder worth testing (light_buffer.glsl, entryPieces)
  float axisDistance;  // a lower bound of the occluder's distance to the light's axis within
                       // the cell
  uint axialExtent;    // the occluder's extent along the axis within the cell (t: 0 at A, 1 at
                       // B), padded, as two half floats (packHalf2x16: lo, hi) rounded outwards
                       // (entryAxialExtent, light_buffer.glsl)
  uint farAndArc;  // low 16 bits: an upper bound of its distance to the axis within the cell,
                   // as the top half of a float's bits, rounded up (entryAxisDistanceMax);
                   // high 16: the bins [lo, hi] (8 bits each, hi above lo) of the cell's sector
                   // that its angles around the axis within the cell reach, the sector cut into
                   // LINEA_SECTOR_BINS bins (entryArc, light_buffer.glsl); all of them in a
                   // tile's list, which spans sectors
};
const int LINEA_SECTOR_BINS = 256;

// A receiver group (src/scene/occluders.h, ReceiverGroups): the occluders [first, first + count)
// of the array lie, every point of them, at heights n.x - d within [lo, hi] of the plane
// (n unit): two or more faces of a mesh in one plane (a floor's quads: a band about 0). The
// G-buffer names each pixel's triangle, and so its group; where the fragment's light triangle
// lies wholly above hi or below lo, it meets none of them, and the walk skips them without
// reading them (receiverSkip, light_buffer.glsl).
struct GpuReceiverGroup {
  vec4 plane;  // xyz: n, w: d
  uint first;
  uint count;
  float lo;
  float hi;
};
// Whether the lighting pass reads a receiver group per pixel (the scene has any: renderer.cpp).
#ifndef LINEA_RECEIVER_GROUPS
#define LINEA_RECEIVER_GROUPS 1
#endif

const uint LINEA_ENTRY_INDEX = 0x1FFFFFFFu;
const uint LINEA_ENTRY_PIECES_SHIFT = 29u;

// Bindings shared by the lighting pass and the renderer.
const int LINEA_SSBO_LINEAR_LIGHTS = 0;
const int LINEA_SSBO_POINT_LIGHTS = 1;
const int LINEA_SSBO_OCCLUDERS = 2;
const int LINEA_SSBO_CELLS = 3;
const int LINEA_SSBO_CELL_ENTRIES = 4;

// The visible part of a window [t0, t1] of a light's parameter range: at most
// LINEA_MAX_VISIBLE - 1 sorted, disjoint intervals (the last slot takes a split's extra piece).
// When a subtraction fills the last slot, the set gives up its last piece and ends where that
// piece began (end < t1, overflowed set; the piece's start stays in the last slot: windowEnd,
// visibility.glsl): what it holds stays exact over [t0, end], and the rest of the window is for
// another walk to take (linearLightShadowedIn, light_buffer.glsl).
const int LINEA_MAX_VISIBLE = 4;
struct VisibleSet {
  int count;
  bool overflowed;
  float lo[LINEA_MAX_VISIBLE];
  float hi[LINEA_MAX_VISIBLE];
};
const int LINEA_TEXTURE_UNIT_CHEB = 5;
// The occluders (3 RGBA32UI texels each), cells (RG32UI) and entries (RGBA32UI) as buffer
// textures, where the lighting pass reads them so (lighting.frag, LINEA_TEXEL_BUFFERS).
const int LINEA_TEXTURE_UNIT_OCCLUDERS = 6;
const int LINEA_TEXTURE_UNIT_CELLS = 7;
const int LINEA_TEXTURE_UNIT_ENTRIES = 8;
// The receiver groups (2 RGBA32UI texels each) and each triangle's group (R32I, -1 for none), in
// the lighting pass.
const int LINEA_TEXTURE_UNIT_RECEIVER_GROUPS = 9;
const int LINEA_TEXTURE_UNIT_TRIANGLE_GROUPS = 10;

// Per shininess slot, the Chebyshev table (a 1D R32F texture) holds: shininess, thetaC,
// coefficient count, then LINEA_CHEB_MAX_COEFFS coefficients.
const int LINEA_CHEB_TABLE_STRIDE = 3 + LINEA_CHEB_MAX_COEFFS;
