// The golden tolerance: when a render matches another render of the same scene and camera.
// It admits what another driver or GPU changes (rounding in the last bits, a few edge pixels
// rasterised differently) and not what a shading or shadow bug does (GoldenCompare.* shows both
// sides). Used by the golden renders and by linea view's window-against-headless test.
#pragma once

#include <algorithm>
#include <cmath>
#include <ostream>

#include "io/image_io.h"

namespace clitest {

// A pixel differs when one of its channels moved by more than 8/255; a render matches its
// golden when at most 0.5% of its pixels differ and the mean difference stays under 1.5/255.
constexpr double kPixelTolerance = 8.0 / 255.0;
constexpr double kMaxDifferingFraction = 0.005;
constexpr double kMaxMeanDifference = 1.5 / 255.0;

struct Verdict {
  double differingFraction = 1.0;
  double meanDifference = 1.0;
  bool sameSize = false;
  bool matches() const {
    return sameSize && differingFraction <= kMaxDifferingFraction &&
           meanDifference <= kMaxMeanDifference;
  }
};

inline std::ostream& operator<<(std::ostream& os, const Verdict& v) {
  if (!v.sameSize) return os << "the images differ in size";
  return os << 100.0 * v.differingFraction << "% of pixels differ by more than 8/255 (at most "
            << 100.0 * kMaxDifferingFraction << "%), mean difference " << 255.0 * v.meanDifference
            << "/255 (at most " << 255.0 * kMaxMeanDifference << ")";
}

// RGB only: the PNGs' alpha is always opaque.
inline Verdict compareToGolden(const linea::ImageF& actual, const linea::ImageF& golden) {
  Verdict v;
  v.sameSize = actual.width == golden.width && actual.height == golden.height &&
               actual.channels >= 3 && golden.channels >= 3;
  if (!v.sameSize) return v;
  const int n = actual.width * actual.height;
  long differing = 0;
  double sum = 0.0;
  for (int i = 0; i < n; ++i) {
    double worst = 0.0;
    for (int k = 0; k < 3; ++k) {
      const double d = std::abs(double(actual.pixels[std::size_t(i * actual.channels + k)]) -
                                double(golden.pixels[std::size_t(i * golden.channels + k)]));
      worst = std::max(worst, std::isfinite(d) ? d : 1.0);
      sum += std::isfinite(d) ? d : 1.0;
    }
    differing += worst > kPixelTolerance;
  }
  v.differingFraction = double(differing) / n;
  v.meanDifference = sum / (3.0 * n);
  return v;
}

}  // namespace clitest
