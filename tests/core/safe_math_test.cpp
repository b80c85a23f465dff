// The numerically careful helpers of shaders/lib/safe_math.glsl (their C++ build) against
// double precision.
#include <cmath>
#include <cstdio>
#include <random>

#include <gtest/gtest.h>

#include "core/shared_math.h"

namespace linea {
namespace {

// preciseAtan2 stays within LINEA_ATAN2_ERROR of atan2 in double at the same float inputs: on
// every octant's boundaries (the axes, x = +-y), at random directions and scales from 1e-30 to
// 1e30, and where x and y differ by up to 1e30 in scale.
TEST(SafeMath, PreciseAtan2IsWithinItsBound) {
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  double worst = 0.0;
  auto check = [&](float y, float x) {
    const double exact = std::atan2(double(y), double(x));
    const float got = shared::preciseAtan2(y, x);
    ASSERT_TRUE(std::isfinite(got)) << y << " " << x;
    // y = -0 with x < 0 is pi here, -pi in atan2: the same direction.
    double err = std::abs(double(got) - exact);
    err = std::min(err, std::abs(err - 2.0 * M_PI));
    worst = std::max(worst, err);
    ASSERT_LE(err, double(shared::LINEA_ATAN2_ERROR)) << "atan2(" << y << ", " << x << ")";
  };
  for (float s : {1e-30f, 1e-3f, 1.0f, 7.0f, 1e4f, 1e30f})
    for (int sx = -1; sx <= 1; ++sx)
      for (int sy = -1; sy <= 1; ++sy) check(float(sy) * s, float(sx) * s);
  for (int i = 0; i < 2000000; ++i) {
    const double phi = (2.0 * U(rng) - 1.0) * M_PI;
    const double scale = std::pow(10.0, -30.0 + 60.0 * U(rng));
    check(float(scale * std::sin(phi)), float(scale * std::cos(phi)));
  }
  for (int i = 0; i < 200000; ++i) {
    const double a = std::pow(10.0, -15.0 + 30.0 * U(rng)),
                 b = std::pow(10.0, -15.0 + 30.0 * U(rng));
    check(float(U(rng) < 0.5 ? -a : a), float(U(rng) < 0.5 ? -b : b));
  }
  EXPECT_EQ(shared::preciseAtan2(0.0f, 0.0f), 0.0f);
  std::printf("preciseAtan2: worst error %.3g rad\n", worst);
}

}  // namespace
}  // namespace linea
