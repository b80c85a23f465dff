#include "scene/scene_generators.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <map>
#include <numbers>
#include <stdexcept>

namespace linea {

namespace {

using glm::quat;
using glm::vec3;
using shapes::MeshData;

constexpr float kPi = std::numbers::pi_v<float>;
const char* kGenerator = "linea scene (src/scene/scene_generators.cpp)";
const char* kCopyright = "CC0 1.0, made by the linea project";

quat yaw(float radians) {
  return glm::angleAxis(radians, vec3(0, 1, 0));
}

// One unit mesh per shape and material, instanced by nodes.
class Builder {
 public:
  Builder() : w(kGenerator, kCopyright) {}
  GltfWriter w;

  int material(const PhongDef& m) { return w.addMaterial(m); }

  // A box of the given half extents centred at `centre`, turned by `q`.
  void box(const std::string& name, int material, const vec3& centre, const vec3& half,
           const quat& q = quat(1, 0, 0, 0)) {
    NodeDef n;
    n.name = name;
    n.mesh = unitMesh("box", material, [] { return shapes::box(vec3(1.0f)); });
    n.translation = centre;
    n.rotation = q;
    n.scale = half;
    w.addNode(n);
  }
  // A tessellated sphere that shadows as an exact sphere.
  void sphere(const std::string& name, int material, const vec3& centre, float radius,
              int segments = 48) {
    NodeDef n;
    n.name = name;
    n.mesh = unitMesh("sphere" + std::to_string(segments), material,
                      [segments] { return shapes::uvSphere(segments, segments / 2); });
    n.translation = centre;
    n.scale = vec3(radius);
    n.sphere = glm::vec4(0, 0, 0, 1);
    w.addNode(n);
  }
  // An open cylinder standing on `base`.
  void cylinder(const std::string& name, int material, const vec3& base, float radius, float height,
                const quat& q = quat(1, 0, 0, 0)) {
    NodeDef n;
    n.name = name;
    n.mesh = unitMesh("cylinder", material, [] { return shapes::cone(1, 1, 1, 32); });
    n.translation = base;
    n.rotation = q;
    n.scale = vec3(radius, height, radius);
    w.addNode(n);
  }
  void mesh(const std::string& name, int material, const MeshData& m, const vec3& at = vec3(0.0f)) {
    NodeDef n;
    n.name = name;
    n.mesh = w.addMesh(name, m, material);
    n.translation = at;
    w.addNode(n);
  }
  // A floor (or any horizontal quad) of half size hx, hz at height y.
  void floor(const std::string& name, int material, float hx, float hz, float y = 0.0f) {
    MeshData m;
    m.addConvexPolygon({{-hx, y, hz}, {hx, y, hz}, {hx, y, -hz}, {-hx, y, -hz}});
    mesh(name, material, m);
  }

 private:
  std::map<std::pair<std::string, int>, int> meshes_;
  int unitMesh(const std::string& shape, int material, const std::function<MeshData()>& make) {
    const auto key = std::make_pair(shape, material);
    const auto it = meshes_.find(key);
    if (it != meshes_.end()) return it->second;
    const int index = w.addMesh(shape, make(), material);
    meshes_[key] = index;
    return index;
  }
};

PhongDef phong(const std::string& name, vec3 kd, vec3 ks, float n, bool twoSided = false) {
  PhongDef m;
  m.name = name;
  m.kd = kd;
  m.ks = ks;
  m.shininess = n;
  m.doubleSided = twoSided;
  return m;
}

// ---- The paper's Table I and plates 1-2 ------------------------------------------------------
// "A linear light source of length 10 is positioned at 5 units above a primitive located at 1
// unit above a plane. Each primitive has been scaled so the shadow area would cover a similar
// area. The specular coefficient n is 64 for the primitive and 32 for the plane."

enum class Primitive { kSquare, kCube, kSphere, kDisk, kPatch };

GltfWriter tableOneScene(Primitive p, int pointLights) {
  Builder b;
  const int plane = b.material(phong("plane", {0.75f, 0.72f, 0.68f}, {0.3f, 0.3f, 0.3f}, 32));
  const int prim =
      b.material(phong("primitive", {0.8f, 0.3f, 0.2f}, {0.5f, 0.5f, 0.5f}, 64,
                       p == Primitive::kSquare || p == Primitive::kDisk || p == Primitive::kPatch));
  b.floor("plane", plane, 12.0f, 12.0f);
  float top = 1.0f;  // height of the primitive's top; its bottom is at 1
  switch (p) {
    case Primitive::kSquare: {
      MeshData m = shapes::square();
      for (vec3& v : m.positions) v = vec3(v.x, 1.0f, v.z);  // 2 x 2 at y = 1
      b.mesh("square", prim, m);
      break;
    }
    case Primitive::kCube:
      b.box("cube", prim, {0, 1.8f, 0}, vec3(0.8f), yaw(0.4f));
      top = 2.6f;
      break;
    case Primitive::kSphere:
      b.sphere("sphere", prim, {0, 2.0f, 0}, 1.0f);
      top = 3.0f;
      break;
    case Primitive::kDisk: {
      MeshData m = shapes::disk(64);
      const float r = 2.0f / std::sqrt(kPi);  // the square's area
      for (vec3& v : m.positions) v = vec3(r * v.x, 1.0f, r * v.z);
      b.mesh("disk", prim, m);
      break;
    }
    case Primitive::kPatch: {
      std::array<vec3, 16> cp;
      const float h[16] = {0.0f, 0.3f, 0.3f, 0.0f, 0.2f, 0.9f, 0.6f, 0.1f,
                           0.1f, 0.7f, 1.0f, 0.3f, 0.0f, 0.2f, 0.4f, 0.0f};
      for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c)
          cp[std::size_t(r * 4 + c)] = vec3(-1.1f + 2.2f * float(c) / 3.0f, 1.0f + h[r * 4 + c],
                                            1.1f - 2.2f * float(r) / 3.0f);
      const MeshData m = shapes::bezierPatch(cp, 24);
      top = 1.0f;
      for (const vec3& v : m.positions) top = std::max(top, v.y);
      b.mesh("patch", prim, m);
      break;
    }
  }
  const vec3 a(-5.0f, top + 5.0f, 0.0f), c(5.0f, top + 5.0f, 0.0f);
  const float intensity = 3.0f;
  if (pointLights > 0) {
    for (int k = 0; k < pointLights; ++k)
      b.w.addPointLight("point " + std::to_string(k),
                        glm::mix(a, c, (float(k) + 0.5f) / float(pointLights)), vec3(1.0f),
                        intensity * 10.0f / float(pointLights));
  } else {
    b.w.addLinearLight("tube", a, c, vec3(1.0f), intensity);
  }
  b.w.addCamera("camera", {1.6f, 7.5f, 9.0f}, {0.0f, 0.6f, 0.0f}, {0, 1, 0}, 0.75f, 4.0f / 3.0f);
  return std::move(b.w);
}

// ---- Sphereflake (Haines' "balls") and the tetrahedral pyramid --------------------------------

// Nine children of a sphere, radius 1/3 of their parent's: six around its equator and three
// above, in the frame whose axis points away from the grandparent (Haines 1987).
void sphereflake(Builder& b, int material, const vec3& centre, float radius, const vec3& axis,
                 int depth) {
  b.sphere("ball", material, centre, radius, depth > 1 ? 48 : 24);
  if (depth <= 1) return;
  const vec3 t = std::abs(axis.y) < 0.9f ? vec3(0, 1, 0) : vec3(1, 0, 0);
  const vec3 u = glm::normalize(glm::cross(t, axis)), v = glm::cross(axis, u);
  const float child = radius / 3.0f;
  for (int k = 0; k < 9; ++k) {
    const bool ring = k < 6;
    const float az =
        ring ? 2.0f * kPi * float(k) / 6.0f : 2.0f * kPi * (float(k - 6) + 0.5f) / 3.0f;
    const float el = ring ? 0.0f : kPi / 3.0f;  // 60 degrees up from the equator
    const vec3 dir = std::cos(el) * (std::cos(az) * u + std::sin(az) * v) + std::sin(el) * axis;
    sphereflake(b, material, centre + (radius + child) * dir, child, dir, depth - 1);
  }
}

GltfWriter sphereflakeScene(int level) {
  Builder b;
  const int floorM = b.material(phong("floor", {0.7f, 0.7f, 0.65f}, {0.2f, 0.2f, 0.2f}, 16));
  const int ballM = b.material(phong("ball", {0.75f, 0.55f, 0.3f}, {0.6f, 0.6f, 0.6f}, 100));
  b.floor("square", floorM, 3.0f, 3.0f, 0.0f);
  sphereflake(b, ballM, {0, 0.5f, 0}, 0.5f, {0, 1, 0}, level);
  b.w.addLinearLight("tube", {-1.5f, 2.4f, -0.6f}, {1.5f, 2.6f, 0.6f}, vec3(1.0f, 0.97f, 0.9f),
                     2.0f);
  b.w.addCamera("camera", {2.1f, 1.7f, 2.6f}, {0, 0.45f, 0}, {0, 1, 0}, 0.8f, 4.0f / 3.0f);
  return std::move(b.w);
}

GltfWriter tetrahedronScene(int level) {
  Builder b;
  const int floorM = b.material(phong("floor", {0.7f, 0.7f, 0.7f}, {0.2f, 0.2f, 0.2f}, 16));
  const int tetM = b.material(phong("tetrahedron", {0.3f, 0.55f, 0.8f}, {0.5f, 0.5f, 0.5f}, 50));
  b.floor("floor", floorM, 3.0f, 3.0f, -1.0f / 3.0f);
  b.mesh("tetrahedron", tetM, shapes::sierpinskiTetrahedron(level));
  b.w.addLinearLight("tube", {-1.4f, 2.0f, 0.5f}, {1.4f, 2.3f, -0.5f}, vec3(1.0f), 2.0f);
  b.w.addCamera("camera", {1.6f, 1.3f, 2.6f}, {0, 0.1f, 0}, {0, 1, 0}, 0.8f, 4.0f / 3.0f);
  return std::move(b.w);
}

// ---- What the rooms share (the cafeteria and the library) ------------------------------------

// A hall's ceiling and four walls, every face turned in: x in [-X, X], z in [-Z, Z], H high.
void hallWalls(Builder& b, int material, float X, float Z, float H) {
  MeshData room;
  room.addConvexPolygon({{-X, H, -Z}, {X, H, -Z}, {X, H, Z}, {-X, H, Z}});    // ceiling
  room.addConvexPolygon({{-X, 0, -Z}, {-X, H, -Z}, {-X, H, Z}, {-X, 0, Z}});  // left
  room.addConvexPolygon({{X, 0, -Z}, {X, 0, Z}, {X, H, Z}, {X, H, -Z}});      // right
  room.addConvexPolygon({{-X, 0, -Z}, {X, 0, -Z}, {X, H, -Z}, {-X, H, -Z}});  // back
  room.addConvexPolygon({{-X, 0, Z}, {-X, H, Z}, {X, H, Z}, {X, 0, Z}});      // front
  b.mesh("walls", material, room);
}

// A chair on four thin legs, its seat's centre at `seat` (0.45 m up), its back on the side
// `side` (+1 or -1 along z).
void chair(Builder& b, int seatMaterial, int legMaterial, const vec3& seat, float side,
           const std::string& id) {
  b.box("chair seat " + id, seatMaterial, seat, {0.21f, 0.02f, 0.2f});
  b.box("chair back " + id, seatMaterial, seat + vec3(0, 0.3f, side * 0.19f),
        {0.21f, 0.2f, 0.015f});
  for (int l = 0; l < 4; ++l)
    b.box("chair leg " + id, legMaterial,
          seat + vec3(l % 2 ? 0.18f : -0.18f, -0.225f, l / 2 ? 0.17f : -0.17f),
          {0.015f, 0.225f, 0.015f});
}

// ---- The cafeteria (plate 3) ----------------------------------------------------------------
// A 20 m x 14 m hall, 3.2 m high, lit by 12 tubes in three ceiling rows; tables with trays,
// chairs, a serving counter along the back wall.

GltfWriter cafeteriaScene() {
  Builder b;
  const int floorM = b.material(phong("floor", {0.55f, 0.5f, 0.45f}, {0.35f, 0.35f, 0.35f}, 40));
  const int wallM = b.material(phong("wall", {0.78f, 0.76f, 0.7f}, {0.05f, 0.05f, 0.05f}, 4));
  const int tableM = b.material(phong("table", {0.6f, 0.42f, 0.25f}, {0.4f, 0.4f, 0.4f}, 60));
  const int metalM = b.material(phong("metal", {0.25f, 0.25f, 0.27f}, {0.7f, 0.7f, 0.7f}, 120));
  const int chairM = b.material(phong("chair", {0.2f, 0.35f, 0.6f}, {0.3f, 0.3f, 0.3f}, 30));
  const int trayM = b.material(phong("tray", {0.75f, 0.2f, 0.15f}, {0.5f, 0.5f, 0.5f}, 80));
  const int counterM = b.material(phong("counter", {0.45f, 0.45f, 0.42f}, {0.6f, 0.6f, 0.6f}, 200));
  const float X = 10.0f, Z = 7.0f, H = 3.2f;
  hallWalls(b, wallM, X, Z, H);
  b.floor("floor", floorM, X, Z);
  // Tables of 1.6 x 0.8 m, 0.75 m high, in a 4 x 3 grid, each with four chairs and two trays.
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 3; ++j) {
      const vec3 c(-6.75f + 4.5f * float(i), 0.0f, -2.5f + 3.6f * float(j));
      const std::string id = std::to_string(i) + std::to_string(j);
      b.box("table top " + id, tableM, c + vec3(0, 0.73f, 0), {0.8f, 0.02f, 0.4f});
      for (int k = 0; k < 4; ++k) {
        const vec3 leg(k % 2 ? 0.72f : -0.72f, 0.36f, k / 2 ? 0.32f : -0.32f);
        b.box("table leg " + id, metalM, c + leg, {0.025f, 0.36f, 0.025f});
      }
      for (int t = 0; t < 2; ++t)
        b.box("tray " + id, trayM, c + vec3(t ? 0.4f : -0.4f, 0.765f, t ? 0.12f : -0.12f),
              {0.22f, 0.015f, 0.16f}, yaw(t ? 0.15f : -0.1f));
      for (int k = 0; k < 4; ++k) {
        const float side = k / 2 ? 1.0f : -1.0f;  // which long side of the table
        const vec3 seat = c + vec3(k % 2 ? 0.4f : -0.4f, 0.45f, side * 0.62f);
        chair(b, chairM, metalM, seat, side, id + std::to_string(k));
      }
    }
  // The serving counter along the back wall, with a glass-less sneeze guard shelf above it.
  b.box("counter", counterM, {0.0f, 0.5f, -6.2f}, {6.0f, 0.5f, 0.45f});
  b.box("shelf", metalM, {0.0f, 1.45f, -6.35f}, {6.0f, 0.02f, 0.25f});
  for (int k = 0; k < 5; ++k)
    b.box("shelf post", metalM, {-6.0f + 3.0f * float(k), 1.22f, -6.45f}, {0.02f, 0.23f, 0.02f});
  // Twelve 1.5 m tubes, three rows of four, 0.2 m under the ceiling.
  for (int row = 0; row < 3; ++row)
    for (int k = 0; k < 4; ++k) {
      const float x = -7.5f + 5.0f * float(k), z = -4.0f + 4.0f * float(row);
      b.w.addLinearLight("tube " + std::to_string(row * 4 + k), {x - 0.75f, H - 0.2f, z},
                         {x + 0.75f, H - 0.2f, z}, vec3(1.0f, 0.97f, 0.92f), 6.0f);
    }
  b.w.addCamera("entrance", {8.5f, 1.65f, 6.2f}, {-2.0f, 0.8f, -3.0f}, {0, 1, 0}, 1.0f, 1.5f);
  b.w.addCamera("counter", {-8.0f, 1.6f, -5.0f}, {3.0f, 0.6f, 2.0f}, {0, 1, 0}, 1.0f, 1.5f);
  return std::move(b.w);
}

// ---- The library: a second room of the cafeteria's kind --------------------------------------
// A 16 m x 10 m reading room, 3 m high, under 16 tubes in four ceiling rows: bookcases along
// two walls, their shelves full of books (boxes of their own sizes, some leaning), reading
// tables on thin legs with chairs. Issue 12 asks the cafeteria's cost of shadows of every room
// of its kind; this is the one we measure beside it (linea bench, rooms).

// A deterministic sequence in [0, 1) (a 32-bit LCG, Numerical Recipes' constants): the same
// books on every machine.
class Sequence {
 public:
  float next() {
    state_ = state_ * 1664525u + 1013904223u;
    return float(state_ >> 8) / 16777216.0f;
  }
  float between(float lo, float hi) { return lo + (hi - lo) * next(); }

 private:
  std::uint32_t state_ = 12u;
};

GltfWriter libraryScene() {
  Builder b;
  const int floorM = b.material(phong("floor", {0.5f, 0.42f, 0.35f}, {0.3f, 0.3f, 0.3f}, 30));
  const int wallM = b.material(phong("wall", {0.8f, 0.77f, 0.7f}, {0.05f, 0.05f, 0.05f}, 4));
  const int woodM = b.material(phong("bookcase", {0.45f, 0.3f, 0.18f}, {0.35f, 0.35f, 0.3f}, 50));
  const int tableM = b.material(phong("table", {0.62f, 0.45f, 0.28f}, {0.4f, 0.4f, 0.4f}, 60));
  const int metalM = b.material(phong("metal", {0.25f, 0.25f, 0.27f}, {0.7f, 0.7f, 0.7f}, 120));
  const int chairM = b.material(phong("chair", {0.5f, 0.2f, 0.15f}, {0.3f, 0.3f, 0.3f}, 30));
  const vec3 bookColours[6] = {{0.55f, 0.1f, 0.1f},  {0.1f, 0.25f, 0.5f}, {0.15f, 0.4f, 0.2f},
                               {0.65f, 0.55f, 0.2f}, {0.3f, 0.18f, 0.4f}, {0.7f, 0.68f, 0.6f}};
  int bookM[6];
  for (int k = 0; k < 6; ++k)
    bookM[k] = b.material(phong("book " + std::to_string(k), bookColours[k], vec3(0.2f), 25));
  const float X = 8.0f, Z = 5.0f, H = 3.0f;
  hallWalls(b, wallM, X, Z, H);
  b.floor("floor", floorM, X, Z);
  Sequence random;
  // A bookcase 1.8 m wide, 0.35 m deep and 2.2 m high with its back at `back`, facing along
  // `out` (a unit vector in the floor's plane): two sides, a top, five shelves of books.
  auto bookcase = [&](const vec3& back, const vec3& out, const std::string& id) {
    const vec3 along(-out.z, 0.0f, out.x);
    const quat turn = yaw(std::atan2(out.x, out.z));  // the box's z along out
    const float halfW = 0.9f, depth = 0.35f, height = 2.2f;
    const vec3 mid = back + 0.5f * depth * out;
    for (int side = -1; side <= 1; side += 2)
      b.box("bookcase side " + id, woodM,
            mid + float(side) * (halfW - 0.015f) * along + vec3(0, 0.5f * height, 0),
            {0.015f, 0.5f * height, 0.5f * depth}, turn);
    b.box("bookcase top " + id, woodM, mid + vec3(0, height - 0.015f, 0),
          {halfW, 0.015f, 0.5f * depth}, turn);
    for (int shelf = 0; shelf < 5; ++shelf) {
      const float y = 0.08f + 0.42f * float(shelf);
      b.box("shelf " + id, woodM, mid + vec3(0, y, 0), {halfW - 0.03f, 0.012f, 0.5f * depth}, turn);
      // Books from the left side to the right, each its own thickness, height and depth; now
      // and then a gap, and a book leaning on its neighbour across it.
      float at = -halfW + 0.03f;
      while (true) {
        const float thick = random.between(0.02f, 0.06f), tall = random.between(0.22f, 0.34f),
                    deep = random.between(0.15f, 0.24f);
        const bool lean = random.next() < 0.08f;
        const float tilt = lean ? 0.45f : 0.0f;
        // Its footprint along the shelf.
        const float span = tall * std::sin(tilt) + thick * std::cos(tilt);
        if (at + span > halfW - 0.03f) break;
        const float x = at + 0.5f * span;
        const float lift = 0.5f * (tall * std::cos(tilt) + thick * std::sin(tilt));
        const vec3 c = mid + x * along + (0.5f * depth - 0.5f * deep - 0.01f) * out +
                       vec3(0, y + 0.012f + lift, 0);
        b.box("book " + id, bookM[int(random.next() * 6.0f) % 6], c,
              {0.5f * thick, 0.5f * tall, 0.5f * deep}, glm::angleAxis(-tilt, out) * turn);
        at += span + (random.next() < 0.1f ? random.between(0.03f, 0.1f) : 0.002f);
      }
    }
  };
  for (int k = 0; k < 7; ++k)  // along the back wall
    bookcase({-6.0f + 2.0f * float(k), 0.0f, -Z}, {0, 0, 1}, "b" + std::to_string(k));
  for (int k = 0; k < 4; ++k)  // along the left wall
    bookcase({-X, 0.0f, -3.0f + 2.0f * float(k)}, {1, 0, 0}, "l" + std::to_string(k));
  // Reading tables of 2.0 x 0.9 m on thin legs, three rows of two, six chairs each.
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 3; ++j) {
      const vec3 c(-0.5f + 4.0f * float(i), 0.0f, -1.8f + 2.6f * float(j));
      const std::string id = std::to_string(i) + std::to_string(j);
      b.box("table top " + id, tableM, c + vec3(0, 0.735f, 0), {1.0f, 0.015f, 0.45f});
      for (int k = 0; k < 4; ++k)
        b.box("table leg " + id, metalM,
              c + vec3(k % 2 ? 0.92f : -0.92f, 0.36f, k / 2 ? 0.38f : -0.38f),
              {0.018f, 0.36f, 0.018f});
      for (int k = 0; k < 6; ++k) {
        const float side = k / 3 ? 1.0f : -1.0f;
        const vec3 seat = c + vec3(-0.6f + 0.6f * float(k % 3), 0.45f, side * 0.7f);
        chair(b, chairM, metalM, seat, side, id + std::to_string(k));
      }
    }
  // Sixteen 1.2 m tubes, four rows of four, 0.15 m under the ceiling.
  for (int row = 0; row < 4; ++row)
    for (int k = 0; k < 4; ++k) {
      const float x = -5.4f + 3.6f * float(k), z = -3.6f + 2.4f * float(row);
      b.w.addLinearLight("tube " + std::to_string(row * 4 + k), {x - 0.6f, H - 0.15f, z},
                         {x + 0.6f, H - 0.15f, z}, vec3(1.0f, 0.97f, 0.92f), 6.0f);
    }
  b.w.addCamera("entrance", {7.0f, 1.65f, 4.2f}, {-3.0f, 0.9f, -3.0f}, {0, 1, 0}, 1.0f, 1.5f);
  b.w.addCamera("bookcases", {-3.6f, 1.5f, -1.6f}, {-7.0f, 1.0f, -4.6f}, {0, 1, 0}, 1.0f, 1.5f);
  return std::move(b.w);
}

// ---- The desk (plate 4) ---------------------------------------------------------------------
// A desk against a wall under a linear desk lamp: books, a pen holder, a paperweight sphere, and
// the lamp's arm, which stands between the tube and the back of the desk.

GltfWriter deskScene() {
  Builder b;
  const int floorM = b.material(phong("floor", {0.45f, 0.35f, 0.28f}, {0.2f, 0.2f, 0.2f}, 20));
  const int wallM = b.material(phong("wall", {0.75f, 0.73f, 0.68f}, {0.05f, 0.05f, 0.05f}, 4));
  const int deskM = b.material(phong("desk", {0.55f, 0.36f, 0.2f}, {0.45f, 0.45f, 0.4f}, 70));
  const int lampM = b.material(phong("lamp", {0.15f, 0.15f, 0.16f}, {0.7f, 0.7f, 0.7f}, 150));
  const int glassM = b.material(phong("paperweight", {0.3f, 0.5f, 0.7f}, {0.9f, 0.9f, 0.9f}, 400));
  const int holderM =
      b.material(phong("pen holder", {0.6f, 0.6f, 0.62f}, {0.8f, 0.8f, 0.8f}, 200, true));
  const vec3 bookColours[5] = {{0.6f, 0.1f, 0.1f},
                               {0.1f, 0.3f, 0.55f},
                               {0.15f, 0.45f, 0.2f},
                               {0.7f, 0.6f, 0.2f},
                               {0.35f, 0.2f, 0.45f}};
  int bookM[5];
  for (int k = 0; k < 5; ++k)
    bookM[k] = b.material(phong("book " + std::to_string(k), bookColours[k], vec3(0.25f), 30));
  b.floor("floor", floorM, 2.5f, 2.0f);
  MeshData wall;
  wall.addConvexPolygon(
      {{-2.5f, 0, -0.45f}, {2.5f, 0, -0.45f}, {2.5f, 2.6f, -0.45f}, {-2.5f, 2.6f, -0.45f}});
  b.mesh("wall", wallM, wall);
  // Desk: a 1.4 x 0.7 m top at 0.75 m on two side panels.
  b.box("desk top", deskM, {0, 0.735f, 0}, {0.7f, 0.015f, 0.35f});
  b.box("desk side", deskM, {-0.67f, 0.36f, 0}, {0.015f, 0.36f, 0.33f});
  b.box("desk side", deskM, {0.67f, 0.36f, 0}, {0.015f, 0.36f, 0.33f});
  const float top = 0.75f;
  // Books: a stack of three, one standing, one leaning on it.
  b.box("book", bookM[0], {0.35f, top + 0.02f, -0.12f}, {0.15f, 0.02f, 0.11f}, yaw(0.1f));
  b.box("book", bookM[1], {0.36f, top + 0.06f, -0.12f}, {0.13f, 0.02f, 0.1f}, yaw(-0.15f));
  b.box("book", bookM[2], {0.34f, top + 0.095f, -0.13f}, {0.12f, 0.015f, 0.09f}, yaw(0.3f));
  b.box("book", bookM[3], {0.58f, top + 0.12f, -0.2f}, {0.02f, 0.12f, 0.09f});
  b.box("book", bookM[4], {0.53f, top + 0.11f, -0.2f}, {0.018f, 0.115f, 0.085f},
        glm::angleAxis(0.35f, vec3(0, 0, 1)));
  // Pen holder with three pens.
  b.cylinder("pen holder", holderM, {-0.45f, top, -0.15f}, 0.04f, 0.11f);
  for (int k = 0; k < 3; ++k)
    b.cylinder("pen", bookM[k], {-0.45f + 0.015f * float(k - 1), top + 0.01f, -0.15f}, 0.005f,
               0.15f, glm::angleAxis(0.12f * float(k - 1), vec3(0, 0, 1)));
  // Paperweight.
  b.sphere("paperweight", glassM, {0.05f, top + 0.045f, 0.12f}, 0.045f);
  // Lamp: a base at the back left, an arm rising to a head over the desk's middle, the tube
  // under the head.
  b.cylinder("lamp base", lampM, {-0.35f, top, -0.25f}, 0.07f, 0.02f);
  const vec3 foot(-0.35f, top + 0.02f, -0.25f), elbow(-0.3f, top + 0.42f, -0.05f),
      head(0.0f, top + 0.45f, 0.05f);
  auto bar = [&](const vec3& p, const vec3& q, float r) {
    const vec3 d = q - p;
    const float len = glm::length(d);
    quat qq(1.0f + d.y / len, d.z / len, 0.0f, -d.x / len);  // +Y onto d
    b.cylinder("lamp arm", lampM, p, r, len, glm::normalize(qq));
  };
  bar(foot, elbow, 0.012f);
  bar(elbow, head, 0.012f);
  b.box("lamp head", lampM, head + vec3(0, 0.015f, 0), {0.26f, 0.012f, 0.035f});
  b.w.addLinearLight("desk tube", head + vec3(-0.23f, -0.02f, 0), head + vec3(0.23f, -0.02f, 0),
                     vec3(1.0f, 0.95f, 0.85f), 0.6f);
  b.w.addCamera("chair", {0.3f, 1.15f, 0.95f}, {0.0f, 0.86f, -0.15f}, {0, 1, 0}, 0.9f, 4.0f / 3.0f);
  return std::move(b.w);
}

// ---- The two emission models side by side ---------------------------------------------------
// Two identical bays, split by a wall: in each a tube along the depth axis above a sphere, its
// far end pointing at the back wall. The left tube is isotropic (the paper's model), the right
// one a Lambertian cylinder (DESIGN.md section 2): same broadside intensity, so the floor right
// below them matches, while the back wall, which sees the tubes end-on, is lit by the left one
// and dark behind the right one.
GltfWriter emissionScene() {
  Builder b;
  const int floorM = b.material(phong("floor", {0.7f, 0.7f, 0.68f}, {0.25f, 0.25f, 0.25f}, 24));
  const int wallM = b.material(phong("wall", {0.75f, 0.74f, 0.72f}, {0.05f, 0.05f, 0.05f}, 8));
  const int ballM = b.material(phong("ball", {0.3f, 0.45f, 0.75f}, {0.6f, 0.6f, 0.6f}, 80));
  b.floor("floor", floorM, 4.0f, 3.0f);
  b.box("back wall", wallM, {0.0f, 1.2f, -3.05f}, {4.0f, 1.2f, 0.05f});
  b.box("divider", wallM, {0.0f, 1.2f, -1.0f}, {0.03f, 1.2f, 2.0f});
  for (int side = 0; side < 2; ++side) {
    const float x = side == 0 ? -2.0f : 2.0f;
    b.sphere(side == 0 ? "ball isotropic" : "ball cylinder", ballM, {x, 0.35f, -0.4f}, 0.35f);
    b.w.addLinearLight(side == 0 ? "tube isotropic" : "tube cylinder", {x, 1.6f, 0.2f},
                       {x, 1.6f, -1.2f}, vec3(1.0f, 0.97f, 0.92f), 1.5f,
                       side == 0 ? Emission::isotropic : Emission::cylinder);
  }
  b.w.addCamera("camera", {0.0f, 2.6f, 5.5f}, {0.0f, 0.8f, -1.2f}, {0, 1, 0}, 0.75f, 4.0f / 3.0f);
  return std::move(b.w);
}

}  // namespace

const std::vector<SceneGenerator>& sceneGenerators() {
  static const std::vector<SceneGenerator> list = {
      {"plate1", "a sphere above a plane under 7 point lights (the paper's plate 1)"},
      {"plate2", "the same sphere under one linear light (plate 2)"},
      {"table1-square", "Table I: a square 1 unit above a plane, a tube of length 10 above"},
      {"table1-cube", "Table I: a cube"},
      {"table1-sphere", "Table I: a sphere"},
      {"table1-disk", "Table I: a disk"},
      {"table1-patch", "Table I: a bicubic patch"},
      {"cafeteria", "a hall with tables, chairs, trays and a counter under 12 tubes (plate 3)"},
      {"desk", "a desk under a linear desk lamp (plate 4)"},
      {"library", "a reading room with bookcases, tables and chairs under 16 tubes"},
      {"sphereflake", "Haines' sphereflake over a square, 91 spheres at level 3 (Tables II-III)",
       true, 3, 5},
      {"tetrahedron", "Haines' tetrahedral pyramid, 4^level triangles (4096 at 6)", true, 6, 8},
      {"emission", "two tubes side by side: isotropic emission (left), cylinder (right)"},
  };
  return list;
}

std::optional<GltfWriter> generateScene(const std::string& name, int level) {
  const SceneGenerator* g = nullptr;
  for (const SceneGenerator& s : sceneGenerators())
    if (s.name == name) g = &s;
  if (!g) return std::nullopt;
  if (level == 0) level = g->defaultLevel;
  if (g->hasLevel && (level < 1 || level > g->maxLevel))
    throw std::invalid_argument(name + ": level must be in [1, " + std::to_string(g->maxLevel) +
                                "]");
  if (name == "plate1") return tableOneScene(Primitive::kSphere, 7);
  if (name == "plate2") return tableOneScene(Primitive::kSphere, 0);
  if (name == "table1-square") return tableOneScene(Primitive::kSquare, 0);
  if (name == "table1-cube") return tableOneScene(Primitive::kCube, 0);
  if (name == "table1-sphere") return tableOneScene(Primitive::kSphere, 0);
  if (name == "table1-disk") return tableOneScene(Primitive::kDisk, 0);
  if (name == "table1-patch") return tableOneScene(Primitive::kPatch, 0);
  if (name == "cafeteria") return cafeteriaScene();
  if (name == "desk") return deskScene();
  if (name == "library") return libraryScene();
  if (name == "sphereflake") return sphereflakeScene(level);
  if (name == "tetrahedron") return tetrahedronScene(level);
  if (name == "emission") return emissionScene();
  return std::nullopt;
}

}  // namespace linea
