// The walkthrough's scene-side pieces: the free-fly camera against the look-at camera it is
// made from, camera paths (parsing, errors with their line, interpolation) and the light
// animation (what it must keep).
#include "scene/walkthrough.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "scene/scene_defaults.h"

namespace linea {
namespace {

glm::vec3 viewForward(const Camera& c) {
  return glm::normalize(-glm::vec3(c.worldFromView[2]));
}

TEST(FlyCamera, KeepsTheEyeAndDirectionOfTheCameraItIsMadeFrom) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 1000; ++i) {
    const glm::dvec3 eye(10 * u(rng), 10 * u(rng), 10 * u(rng));
    glm::dvec3 dir(u(rng), 0.9 * u(rng), u(rng));
    if (glm::length(glm::dvec3(dir.x, 0, dir.z)) < 0.05) continue;
    dir = glm::normalize(dir);
    const Camera c = lookAtCamera(eye, eye + 3.0 * dir, glm::dvec3(0, 1, 0), 0.9f);
    const Camera back = FlyCamera::from(c).camera();
    EXPECT_LT(glm::length(glm::vec3(back.worldFromView[3]) - glm::vec3(eye)), 1e-5f);
    EXPECT_LT(glm::length(viewForward(back) - glm::vec3(dir)), 1e-4f) << i;
    // Upright: the view's right axis stays horizontal and +Y is up on screen.
    EXPECT_NEAR(back.worldFromView[0].y, 0.0f, 1e-6f);
    EXPECT_GT(back.worldFromView[1].y, 0.0f);
    EXPECT_FLOAT_EQ(back.yfov, 0.9f);
  }
}

TEST(FlyCamera, LookingStraightDownKeepsTheHeadingOfTheImageTop) {
  Camera c;  // looking down -Y, the image's top towards +X
  c.worldFromView = glm::mat4(glm::vec4(0, 0, 1, 0), glm::vec4(1, 0, 0, 0), glm::vec4(0, 1, 0, 0),
                              glm::vec4(0, 5, 0, 1));
  const FlyCamera f = FlyCamera::from(c);
  EXPECT_NEAR(f.pitch, -glm::radians(89.0f), 1e-6f);
  EXPECT_NEAR(f.forward().x, std::sin(glm::radians(1.0f)), 1e-4f);  // tipped towards +X
  EXPECT_NEAR(f.forward().z, 0.0f, 1e-6f);
}

TEST(FlyCamera, MovesAlongItsAxesAndClampsPitch) {
  FlyCamera f;
  f.yaw = glm::radians(90.0f);  // looking down +X
  f.move(glm::vec3(0, 0, 1), 2.0f);
  EXPECT_NEAR(f.position.x, 2.0f, 1e-5f);
  f.move(glm::vec3(1, 0, 0), 1.0f);  // right of +X is +Z
  EXPECT_NEAR(f.position.z, 1.0f, 1e-5f);
  f.move(glm::vec3(0, -1, 0), 0.5f);
  EXPECT_NEAR(f.position.y, -0.5f, 1e-5f);
  f.move(glm::vec3(1, 0, 1), std::sqrt(2.0f));  // diagonal: the distance, not each axis's
  EXPECT_NEAR(f.position.x, 3.0f, 1e-5f);
  EXPECT_NEAR(f.position.z, 2.0f, 1e-5f);
  f.turn(0.0f, 10.0f);
  EXPECT_NEAR(f.pitch, glm::radians(89.0f), 1e-6f);
  f.turn(0.0f, -20.0f);
  EXPECT_NEAR(f.pitch, -glm::radians(89.0f), 1e-6f);
  const glm::vec3 before = f.position;
  f.move(glm::vec3(0, 0, 1), std::nanf(""));
  f.turn(std::nanf(""), 0.0f);
  EXPECT_EQ(f.position, before);
  EXPECT_TRUE(std::isfinite(f.yaw));
}

TEST(CameraPath, InterpolatesBetweenKeysAndHoldsOutside) {
  const CameraPath p =
      CameraPath::parse("# a walk\n0 0 1 0  0 1 -5\n\n2 4 1 0  4 1 -5 30 # the end\n", "walk.txt");
  ASSERT_EQ(p.keys().size(), 2u);
  EXPECT_DOUBLE_EQ(p.start(), 0.0);
  EXPECT_DOUBLE_EQ(p.end(), 2.0);
  const Camera mid = p.at(1.0, glm::radians(50.0f));
  EXPECT_NEAR(mid.worldFromView[3].x, 2.0f, 1e-5f);
  EXPECT_NEAR(mid.yfov, glm::radians(40.0f), 1e-5f);  // 50 (fallback) to 30
  EXPECT_NEAR(p.at(-3.0, 1.0f).worldFromView[3].x, 0.0f, 1e-6f);
  EXPECT_NEAR(p.at(9.0, 1.0f).worldFromView[3].x, 4.0f, 1e-6f);
  EXPECT_LT(glm::length(viewForward(p.at(2.0, 1.0f)) - glm::vec3(0, 0, -1)), 1e-5f);
  EXPECT_DOUBLE_EQ(p.frameTime(0, 5), 0.0);
  EXPECT_DOUBLE_EQ(p.frameTime(4, 5), 2.0);
  EXPECT_DOUBLE_EQ(p.frameTime(0, 1), 2.0);  // a single frame shows the end
}

TEST(CameraPath, BadFilesNameTheLine) {
  struct Case {
    const char* text;
    const char* says;
  };
  const Case cases[] = {
      {"", "no keyframe"},
      {"# only a comment\n", "no keyframe"},
      {"0 0 0 0 1 1\n", "line 1: expected TIME"},
      {"0 0 0 0 0 0 -1\n1 0 0 x 0 0 -1\n", "line 2: 'x' is not a finite number"},
      {"0 0 0 0 0 0 -1\n0 0 0 0 0 0 -2\n", "line 2: times must increase"},
      {"0 1 1 1 1 1 1\n", "line 1: the target must differ"},
      {"0 0 0 0 0 5 0\n", "straight above"},
      {"0 0 0 0 0 0 -1 180\n", "field of view"},
      {"0 0 0 0 0 0 -1 nan\n", "not a finite number"},
      {"0 0 0 1e39 0 0 -1\n",
       "line 1: the camera's position or target is not finite or has a coordinate beyond 1e9"},
      {"0 0 0 0 0 0 -2e9\n", "line 1: the camera's position or target"},
  };
  for (const Case& c : cases) {
    try {
      CameraPath::parse(c.text, "p.txt");
      ADD_FAILURE() << "accepted: " << c.text;
    } catch (const SceneError& e) {
      EXPECT_NE(std::string(e.what()).find(c.says), std::string::npos) << e.what();
      EXPECT_EQ(e.file(), "p.txt");
    }
  }
  EXPECT_THROW(CameraPath::load("/nonexistent/path.txt"), SceneError);
}

TEST(LightAnimation, KeepsLengthsAndIntensitiesAndMovesTheTubes) {
  std::vector<LinearLight> rest(3);
  rest[0].a = {0, 3, 0}, rest[0].b = {1.2f, 3, 0};
  rest[1].a = {2, 1, 1}, rest[1].b = {2, 2, 1};  // vertical: swings around X
  rest[2].a = {-1, 3, -1}, rest[2].b = {-1, 3, 1};
  for (auto& l : rest) l.intensity = {1, 2, 3};
  EXPECT_EQ(animateLights(rest, LightAnimation::off, 1.3)[0].a, rest[0].a);
  for (LightAnimation a : {LightAnimation::slide, LightAnimation::swing}) {
    bool moved = false;
    for (double t = 0.0; t < 6.0; t += 0.37) {
      const auto now = animateLights(rest, a, t);
      ASSERT_EQ(now.size(), rest.size());
      for (std::size_t i = 0; i < rest.size(); ++i) {
        const glm::vec3 axis0 = rest[i].b - rest[i].a, axis = now[i].b - now[i].a;
        EXPECT_NEAR(glm::length(axis), glm::length(axis0), 1e-5f) << lightAnimationName(a);
        EXPECT_EQ(now[i].intensity, rest[i].intensity);
        const glm::vec3 mid0 = 0.5f * (rest[i].a + rest[i].b), mid = 0.5f * (now[i].a + now[i].b);
        if (a == LightAnimation::slide) {  // along its own line, at most a quarter of L
          EXPECT_LT(glm::length(glm::cross(mid - mid0, axis0)), 1e-5f);
          EXPECT_LE(glm::length(mid - mid0), 0.25f * glm::length(axis0) + 1e-5f);
        } else {  // about its midpoint, in a horizontal plane (vertical tube: around X)
          EXPECT_LT(glm::length(mid - mid0), 1e-5f);
          if (i == 1)
            EXPECT_NEAR(axis.x, 0.0f, 1e-6f);
          else
            EXPECT_NEAR(axis.y, 0.0f, 1e-6f);
        }
        moved = moved || glm::length(now[i].a - rest[i].a) > 1e-3f;
      }
    }
    EXPECT_TRUE(moved) << lightAnimationName(a);
  }
}

}  // namespace
}  // namespace linea
