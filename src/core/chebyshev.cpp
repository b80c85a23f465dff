#include "core/chebyshev.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace linea {

double chebEpsForDegree(int degree) {
  return std::pow(1.0 / 256.0, degree / 6.0);
}

double chebCutoffAngle(double n, double eps) {
  if (!(n > 0.0)) return std::numbers::pi / 2.0;
  // cos^n(thetaC) = eps  =>  thetaC = acos(eps^(1/n)).
  double c = std::pow(eps, 1.0 / n);
  return std::min(std::acos(std::clamp(c, 0.0, 1.0)), std::numbers::pi / 2.0);
}

ChebFit fitSpecularLobe(double shininess, const ChebSettings& settings) {
  const int degree = settings.degree;
  if (degree < 1 || degree > shared::LINEA_CHEB_MAX_DEGREE)
    throw std::invalid_argument("Chebyshev degree must be in [1, " +
                                std::to_string(shared::LINEA_CHEB_MAX_DEGREE) + "]");
  if (!(settings.eps > 0.0 && settings.eps < 1.0))
    throw std::invalid_argument("Chebyshev eps must be in (0, 1)");
  const double thetaC = chebCutoffAngle(shininess, settings.eps);

  // Interpolate f(theta) = cos^n(theta) on [0, thetaC] at the degree+1 Chebyshev nodes of
  // y = 2 theta / thetaC - 1:  f ~ sum_k a_k T_k(y).
  const int m = degree + 1;
  std::vector<double> a(m + 2, 0.0);
  for (int k = 0; k < m; ++k) {
    double sum = 0.0;
    for (int j = 0; j < m; ++j) {
      double phi = std::numbers::pi * (j + 0.5) / m;
      double theta = 0.5 * thetaC * (std::cos(phi) + 1.0);
      sum += std::pow(std::cos(theta), shininess) * std::cos(k * phi);
    }
    a[k] = sum * 2.0 / m;
  }
  a[0] *= 0.5;

  // Antiderivative in theta (dtheta = thetaC/2 dy): coefficient b_j of T_j is
  // (thetaC/2) (a'_{j-1} - a_{j+1}) / (2j), with a'_0 = 2 a_0 (Numerical Recipes' chint).
  const int count = degree + 2;
  std::vector<double> b(count, 0.0);
  for (int j = 1; j < count; ++j) {
    double prev = (j == 1) ? 2.0 * a[0] : a[j - 1];
    b[j] = 0.25 * thetaC * (prev - a[j + 1]) / j;
  }
  // Constant term so that G(0) = 0; theta = 0 is y = -1 where T_j = (-1)^j.
  double atZero = 0.0;
  for (int j = 1; j < count; ++j) atZero += (j % 2 == 0 ? b[j] : -b[j]);
  b[0] = -atZero;

  ChebFit fit{};
  fit.shininess = static_cast<float>(shininess);
  fit.thetaC = static_cast<float>(thetaC);
  fit.count = count;
  for (int j = 0; j < count; ++j) fit.c[j] = static_cast<float>(b[j]);
  return fit;
}

ChebFit fitSpecularLobe(double shininess, Emission emission, const ChebSettings& settings) {
  return fitSpecularLobe(emission == Emission::cylinder ? shininess + 1.0 : shininess, settings);
}

double cosPowerIntegral(double n, double x) {
  return cosPowerIntegral(n, 0.0, x);
}

double cosPowerIntegral(double n, double a, double b) {
  if (!(b > a)) return 0.0;
  const double x = b - a;
  // Composite 8-point Gauss-Legendre, panels no wider than pi/512: exact to ~1e-13 for n <= 1e4.
  static const double nodes[4] = {0.1834346424956498, 0.5255324099163290, 0.7966664774136267,
                                  0.9602898564975363};
  static const double weights[4] = {0.3626837833783620, 0.3137066458778873, 0.2223810344533745,
                                    0.1012285362903763};
  const int panels = std::max(1, static_cast<int>(std::ceil(x * 512.0 / std::numbers::pi)));
  double h = x / panels;
  double sum = 0.0;
  for (int p = 0; p < panels; ++p) {
    double mid = a + (p + 0.5) * h;
    for (int i = 0; i < 4; ++i) {
      for (double sgn : {-1.0, 1.0}) {
        double t = mid + sgn * 0.5 * h * nodes[i];
        sum += weights[i] * std::pow(std::max(std::cos(t), 0.0), n);
      }
    }
  }
  return sum * 0.5 * h;
}

std::vector<float> packChebTable(const std::vector<ChebFit>& fits) {
  const int stride = shared::LINEA_CHEB_TABLE_STRIDE;
  std::vector<float> table(fits.size() * stride, 0.0f);
  for (std::size_t s = 0; s < fits.size(); ++s) {
    float* row = &table[s * stride];
    row[0] = fits[s].shininess;
    row[1] = fits[s].thetaC;
    row[2] = float(fits[s].count);
    for (int k = 0; k < fits[s].count; ++k) row[3 + k] = fits[s].c[k];
  }
  return table;
}

std::vector<float> distinctShininess(const std::vector<float>& values) {
  std::vector<float> out(values);
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

}  // namespace linea
