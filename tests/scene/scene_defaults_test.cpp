// Tests of the scene defaults: framing camera and default linear light.
#include "scene/scene_defaults.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "scene/gltf_loader.h"

namespace linea {
namespace {

Bounds box(glm::vec3 lo, glm::vec3 hi) {
  Bounds b;
  b.extend(lo);
  b.extend(hi);
  return b;
}

struct NamedBounds {
  const char* name;
  Bounds bounds;
};

std::vector<NamedBounds> testBounds() {
  return {
      {"unit cube", box(glm::vec3(-0.5f), glm::vec3(0.5f))},
      {"hotel room (mm, off origin)", box({6775, -66, -11129}, {13275, 2131, -1134})},
      {"flat floor (no Y extent)", box({-3, 0, -1}, {3, 0, 1})},
      {"deep along Z", box({0, 0, 0}, {1, 1, 20})},
      {"vertical line", box({2, 0, 2}, {2, 5, 2})},
      {"single point", box({1, 2, 3}, {1, 2, 3})},
      {"empty", Bounds{}},
  };
}

Bounds usableForTest(const Bounds& b) {
  return b.empty() ? box(glm::vec3(-0.5f), glm::vec3(0.5f)) : b;
}

std::vector<glm::vec3> corners(const Bounds& b) {
  std::vector<glm::vec3> c;
  for (int i = 0; i < 8; ++i)
    c.emplace_back(i & 1 ? b.hi.x : b.lo.x, i & 2 ? b.hi.y : b.lo.y, i & 4 ? b.hi.z : b.lo.z);
  return c;
}

void expectRigid(const glm::mat4& m) {
  const glm::vec3 x(m[0]), y(m[1]), z(m[2]);
  EXPECT_NEAR(glm::length(x), 1.0f, 1e-5f);
  EXPECT_NEAR(glm::length(y), 1.0f, 1e-5f);
  EXPECT_NEAR(glm::length(z), 1.0f, 1e-5f);
  EXPECT_NEAR(glm::dot(x, y), 0.0f, 1e-5f);
  EXPECT_NEAR(glm::dot(y, z), 0.0f, 1e-5f);
  EXPECT_NEAR(glm::dot(z, x), 0.0f, 1e-5f);
  EXPECT_NEAR(glm::dot(glm::cross(x, y), z), 1.0f, 1e-5f);  // right-handed
  EXPECT_EQ(m[0][3], 0.0f);
  EXPECT_EQ(m[3][3], 1.0f);
}

TEST(FramingCamera, SeesAllEightCornersOfTheBounds) {
  for (const NamedBounds& nb : testBounds())
    for (float aspect : {4.0f / 3.0f, 1.0f, 0.5f, 2.5f}) {
      SCOPED_TRACE(std::string(nb.name) + ", aspect " + std::to_string(aspect));
      const Camera cam = framingCamera(nb.bounds, aspect);
      expectRigid(cam.worldFromView);
      EXPECT_FLOAT_EQ(cam.yfov, 0.8f);
      EXPECT_FLOAT_EQ(cam.aspectRatio, aspect);
      EXPECT_GT(cam.znear, 0.0f);
      EXPECT_GT(cam.zfar, cam.znear);
      // Double precision here: the hotel room's millimetres are far from the origin.
      const glm::dmat4 viewFromWorld = glm::inverse(glm::dmat4(cam.worldFromView));
      const double tanY = std::tan(0.5 * cam.yfov);
      const double tanX = aspect * tanY;
      const Bounds b = usableForTest(nb.bounds);
      for (const glm::vec3& corner : corners(b)) {
        const glm::dvec4 v = viewFromWorld * glm::dvec4(glm::dvec3(corner), 1.0);
        const double depth = -v.z;
        EXPECT_GT(depth, cam.znear);
        EXPECT_LT(depth, cam.zfar);
        EXPECT_LE(std::abs(v.x), tanX * depth * (1.0 + 1e-5));
        EXPECT_LE(std::abs(v.y), tanY * depth * (1.0 + 1e-5));
      }
      // A three-quarter view from above: from the centre towards normalize(1, 0.7, 1.4).
      const glm::dvec3 eye(cam.worldFromView[3]);
      const glm::dvec3 dir = glm::normalize(eye - glm::dvec3(b.center()));
      const glm::dvec3 expected = glm::normalize(glm::dvec3(1.0, 0.7, 1.4));
      EXPECT_NEAR(dir.x, expected.x, 1e-4);
      EXPECT_NEAR(dir.y, expected.y, 1e-4);
      EXPECT_NEAR(dir.z, expected.z, 1e-4);
      EXPECT_NEAR(glm::dot(glm::dvec3(cam.worldFromView[2]), expected), 1.0, 1e-5);  // looks at it
    }
}

TEST(FramingCamera, FitIsTightForTheBoundingSphere) {
  const Bounds b = box(glm::vec3(-1.0f), glm::vec3(1.0f));
  const Camera cam = framingCamera(b, 4.0f / 3.0f);
  const double radius = std::sqrt(3.0);
  const double distance = glm::length(glm::dvec3(cam.worldFromView[3]));
  EXPECT_NEAR(distance, radius / std::sin(0.4), 1e-4);  // vertical half-angle limits at 4:3
}

// Independent estimate of ∫ max(0, n·ω)/r² dl: composite Simpson on many intervals.
double simpsonDiffuse(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& p,
                      const glm::dvec3& n) {
  const int intervals = 20000;
  const double length = glm::length(b - a);
  auto f = [&](double t) {
    const glm::dvec3 d = a + t * (b - a) - p;
    const double r = glm::length(d);
    return std::max(0.0, glm::dot(n, d) / r) / (r * r);
  };
  double sum = f(0.0) + f(1.0);
  for (int i = 1; i < intervals; ++i) sum += (i % 2 ? 4.0 : 2.0) * f(double(i) / intervals);
  return sum * length / (3.0 * intervals);
}

// DESIGN.md section 2's closed form of the unclipped integral (both ends above the plane).
double closedFormDiffuse(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& p,
                         const glm::dvec3& n) {
  const glm::dvec3 l0 = a - p, l1 = b - p;
  const double r0 = glm::length(l0), r1 = glm::length(l1);
  return glm::length(b - a) * (glm::dot(n, l0) / r0 + glm::dot(n, l1) / r1) /
         (r0 * r1 + glm::dot(l0, l1));
}

// A one-sided triangle (counter-clockwise, so facing `normal`) of size 1 around `centre`.
Mesh triangleFacing(glm::vec3 centre, glm::vec3 normal) {
  const glm::vec3 n = glm::normalize(normal);
  const glm::vec3 u =
      glm::normalize(glm::cross(std::abs(n.y) < 0.9f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0), n));
  const glm::vec3 v = glm::cross(n, u);
  Mesh m;
  m.positions = {centre - 0.5f * u - 0.3f * v, centre + 0.5f * u - 0.3f * v, centre + 0.6f * v};
  m.normals = {n, n, n};
  m.indices = {0, 1, 2};
  return m;
}

// A camera looking at `target` from `eye`, its up +Y unless the view is vertical.
Camera cameraAt(glm::dvec3 eye, glm::dvec3 target) {
  const glm::dvec3 view = glm::normalize(target - eye);
  const glm::dvec3 up = std::abs(view.y) > 0.99 ? glm::dvec3(0, 0, 1) : glm::dvec3(0, 1, 0);
  return lookAtCamera(eye, target, up, 0.8f);
}

// For a triangle facing each of the six axis directions, seen from its front by a camera
// (straight on and from an angle), the default light lies above every corner's tangent plane
// over its whole length, behind the camera and above it, across its view; its normalisation
// (diffuse integral 1 at the centre of what is seen, facing the eye) is checked by Simpson's
// rule, not the midpoint rule that defines it.
TEST(DefaultLight, LightsAOneSidedTriangleFacingAnyAxisFromTheCameraSide) {
  for (int axis = 0; axis < 3; ++axis)
    for (float sign : {1.0f, -1.0f})
      for (int view = 0; view < 2; ++view) {
        glm::vec3 n(0.0f);
        n[axis] = sign;
        const glm::vec3 centre(2.0f, -1.0f, 0.5f);
        SCOPED_TRACE("normal (" + std::to_string(n.x) + ", " + std::to_string(n.y) + ", " +
                     std::to_string(n.z) + "), view " + std::to_string(view));
        Scene s;
        s.meshes.push_back(triangleFacing(centre, n));
        glm::vec3 side(0.0f);
        side[(axis + 1) % 3] = 1.0f;
        const glm::dvec3 eye = glm::dvec3(centre) + 3.0 * glm::dvec3(n) +
                               (view ? 2.0 * glm::dvec3(side) : glm::dvec3(0));
        const Camera cam = cameraAt(eye, glm::dvec3(centre));
        const LinearLight l = defaultLinearLight(s, cam);
        ASSERT_TRUE(std::isfinite(l.intensity.x));
        EXPECT_GT(l.intensity.x, 0.0f);
        for (const glm::vec3& p : s.meshes[0].positions)
          for (double t : {0.0, 0.5, 1.0}) {
            const glm::dvec3 x = glm::mix(glm::dvec3(l.a), glm::dvec3(l.b), t);
            EXPECT_GT(glm::dot(glm::dvec3(n), x - glm::dvec3(p)), 0.0) << "t " << t;
          }
        const glm::dvec3 mid = 0.5 * (glm::dvec3(l.a) + glm::dvec3(l.b));
        const glm::dvec3 back(cam.worldFromView[2]), up(cam.worldFromView[1]),
            right(cam.worldFromView[0]);
        EXPECT_GT(glm::dot(mid - eye, back), 0.0);  // behind the camera
        EXPECT_GT(glm::dot(mid - eye, up), 0.0);    // above it
        EXPECT_NEAR(std::abs(glm::dot(glm::normalize(glm::dvec3(l.b - l.a)), right)), 1.0, 1e-5);
        const glm::dvec3 seen(s.bounds().center());
        const double simpson =
            simpsonDiffuse(glm::dvec3(l.a), glm::dvec3(l.b), seen, glm::normalize(eye - seen));
        EXPECT_NEAR(l.intensity.x * simpson, 1.0, 1e-3);
        // The whole light is above that point's plane (it is behind the camera), so DESIGN.md's
        // closed form of the unclipped integral applies too.
        EXPECT_NEAR(l.intensity.x * closedFormDiffuse(glm::dvec3(l.a), glm::dvec3(l.b), seen,
                                                      glm::normalize(eye - seen)),
                    1.0, 1e-3);
      }
}

// What the camera does not see does not place the light: a far-away object outside the view
// leaves the light where it is for the seen object alone.
TEST(DefaultLight, PlacedForWhatTheCameraSees) {
  Scene near;
  near.meshes.push_back(triangleFacing({0, 0, 0}, {0, 0, 1}));
  Scene both = near;
  both.meshes.push_back(triangleFacing({500, 0, -300}, {0, 0, 1}));  // far off to the side
  const Camera cam = cameraAt({0, 0, 3}, {0, 0, 0});
  const LinearLight a = defaultLinearLight(near, cam), b = defaultLinearLight(both, cam);
  EXPECT_NEAR(glm::length(a.a - b.a), 0.0f, 1e-4f);
  EXPECT_NEAR(glm::length(a.b - b.b), 0.0f, 1e-4f);
  EXPECT_NEAR(a.intensity.x, b.intensity.x, 1e-4f * a.intensity.x);
  // Its length is at most the seen triangle's diameter, not the scene's.
  EXPECT_LT(glm::length(b.b - b.a), 2.0f);
}

// Every kind of bounds, a camera framing them: finite, positive, white, behind the camera.
TEST(DefaultLight, FiniteForEveryKindOfBounds) {
  for (const NamedBounds& nb : testBounds()) {
    SCOPED_TRACE(nb.name);
    Scene s;
    if (!nb.bounds.empty()) {
      Mesh m;
      for (const glm::vec3& c : corners(nb.bounds)) {
        m.positions.push_back(c);
        m.normals.push_back({0, 1, 0});
      }
      m.indices = {0, 1, 2, 4, 5, 6};
      s.meshes.push_back(m);
    }
    const Camera cam = framingCamera(nb.bounds, 4.0f / 3.0f);
    const LinearLight l = defaultLinearLight(s, cam);
    EXPECT_EQ(l.intensity.x, l.intensity.y);
    EXPECT_EQ(l.intensity.y, l.intensity.z);
    ASSERT_TRUE(std::isfinite(l.intensity.x) && std::isfinite(l.a.x) && std::isfinite(l.b.z));
    EXPECT_GT(l.intensity.x, 0.0f);
    EXPECT_GT(glm::length(l.b - l.a), 0.0f);
    EXPECT_GT(glm::dot(0.5f * (l.a + l.b) - glm::vec3(cam.worldFromView[3]),
                       glm::vec3(cam.worldFromView[2])),
              0.0f);
  }
}

// A box of six quads with normals facing in (a room) or out (a solid).
Mesh boxMesh(glm::vec3 lo, glm::vec3 hi, bool facingIn) {
  Mesh m;
  for (int axis = 0; axis < 3; ++axis)
    for (int side = 0; side < 2; ++side) {
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      glm::vec3 n(0.0f);
      n[axis] = (side ? 1.0f : -1.0f) * (facingIn ? -1.0f : 1.0f);
      const auto base = std::uint32_t(m.positions.size());
      for (int k = 0; k < 4; ++k) {
        glm::vec3 p;
        p[axis] = side ? hi[axis] : lo[axis];
        p[u] = (k == 1 || k == 2) ? hi[u] : lo[u];
        p[v] = (k >= 2) ? hi[v] : lo[v];
        m.positions.push_back(p);
        m.normals.push_back(n);
      }
      m.indices.insert(m.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
    }
  return m;
}

TEST(DefaultLight, InsideAClosedRoomUnderItsCeiling) {
  Scene room;
  room.meshes.push_back(boxMesh({-3, 0, -2}, {3, 2.5f, 2}, true));
  const Camera inside = cameraAt({2.5, 1.5, 1.5}, {-2, 1, -1});
  const LinearLight l = defaultLinearLight(room, inside);
  EXPECT_FLOAT_EQ(l.a.y, l.b.y);
  EXPECT_NEAR(l.a.y, 2.5f - 0.08f * 2.5f, 1e-4f);  // under the ceiling, inside
  EXPECT_NEAR(std::abs(l.b.x - l.a.x), 0.5f * 6.0f, 1e-4f);
  EXPECT_GT(l.intensity.x, 0.0f);

  // A closed solid seen from outside is no room: the light goes above it.
  Scene solid;
  solid.meshes.push_back(boxMesh({-3, 0, -2}, {3, 2.5f, 2}, false));
  const Camera outside = framingCamera(solid.bounds(), 4.0f / 3.0f);
  EXPECT_GT(defaultLinearLight(solid, outside).a.y, 2.5f);

  // A room whose ceiling is a thick slab (Cornell box style): under the slab's underside.
  Scene slab = room;
  slab.meshes.push_back(boxMesh({-3.2f, 2.5f, -2.2f}, {3.2f, 2.7f, 2.2f}, false));
  EXPECT_NEAR(defaultLinearLight(slab, inside).a.y, 2.5f - 0.08f * 2.5f, 1e-3f);
}

TEST(CompleteScene, EmptySceneGetsCameraAndLightAroundTheUnitCube) {
  Scene s;
  completeScene(s);
  ASSERT_EQ(s.cameras.size(), 1u);
  ASSERT_EQ(s.linearLights.size(), 1u);
  EXPECT_EQ(s.cameras[0].aspectRatio, 0.0f);  // the image's
  const glm::vec3 eye(s.cameras[0].worldFromView[3]);
  EXPECT_GT(glm::length(s.linearLights[0].a), glm::length(eye));  // behind the framing camera
  ASSERT_EQ(s.notes.size(), 2u);
  EXPECT_EQ(s.notes[0], "no camera: added a framing camera");
  EXPECT_EQ(s.notes[1].rfind("no light: added a default linear light", 0), 0u);
  EXPECT_NE(s.notes[1].find("above and behind camera 0 'framing', across its view"),
            std::string::npos)
      << s.notes[1];
}

// The light follows the camera that will be rendered.
TEST(CompleteScene, LightIsPlacedFromTheChosenCamera) {
  Scene s;
  s.meshes.push_back(triangleFacing({0, 0, 0}, {0, 0, 1}));
  s.cameras.push_back(cameraAt({0, 0, 3}, {0, 0, 0}));
  s.cameras.push_back(cameraAt({2, 0, 3}, {0, 0, 0}));
  Scene t = s;
  completeScene(s, 1);
  completeScene(t, 7);  // out of range: camera 0
  EXPECT_NEAR(glm::length(s.linearLights[0].a - defaultLinearLight(s, s.cameras[1]).a), 0.0f,
              1e-6f);
  EXPECT_NEAR(glm::length(t.linearLights[0].a - defaultLinearLight(t, t.cameras[0]).a), 0.0f,
              1e-6f);
  EXPECT_NE(s.notes.back().find("camera 1"), std::string::npos) << s.notes.back();
}

TEST(CompleteScene, SceneWithCameraAndLightIsUnchanged) {
  Scene s;
  s.cameras.push_back(Camera{});
  s.cameras[0].yfov = 0.5f;
  s.linearLights.push_back({"tube", {0, 1, 0}, {1, 1, 0}, {2, 2, 2}});
  s.notes.push_back("from the loader");
  completeScene(s);
  ASSERT_EQ(s.cameras.size(), 1u);
  EXPECT_EQ(s.cameras[0].yfov, 0.5f);
  ASSERT_EQ(s.linearLights.size(), 1u);
  EXPECT_EQ(s.linearLights[0].name, "tube");
  EXPECT_TRUE(s.pointLights.empty());
  EXPECT_EQ(s.notes, std::vector<std::string>{"from the loader"});
}

TEST(CompleteScene, PointLightCountsAsALight) {
  Scene s;
  s.pointLights.push_back({"bulb", {0, 2, 0}, {1, 1, 1}});
  completeScene(s);
  EXPECT_EQ(s.cameras.size(), 1u);
  EXPECT_TRUE(s.linearLights.empty());
  EXPECT_EQ(s.notes.size(), 1u);
}

TEST(CompleteScene, LoadedSampleIsFramedAndLit) {
  Scene s = loadGltf(std::string(LINEA_SHARED_DIR) + "/gltf-samples/Box.gltf");
  ASSERT_TRUE(s.cameras.empty());
  completeScene(s);
  ASSERT_EQ(s.cameras.size(), 1u);
  ASSERT_EQ(s.linearLights.size(), 1u);
  const glm::vec3 eye(s.cameras[0].worldFromView[3]);
  EXPECT_GT(glm::length(eye), std::sqrt(3.0f) * 0.5f);  // outside the bounding sphere
  EXPECT_GT(s.linearLights[0].a.y, 0.5f);               // above the box
}

}  // namespace
}  // namespace linea
