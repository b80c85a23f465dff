// Template part of reference.h.
#pragma once

#include <cmath>
#include <queue>

namespace linea::reference {
namespace detail {

// Gauss-Kronrod 7-15 on [a, b]: the 15-point estimate and |K15 - G7| as its error.
template <typename F>
void gaussKronrod15(const F& f, double a, double b, double& value, double& error) {
  static const double xk[8] = {0.991455371120812639, 0.949107912342758525, 0.864864423359769073,
                               0.741531185599394440, 0.586087235467691130, 0.405845151377397167,
                               0.207784955007898468, 0.000000000000000000};
  static const double wk[8] = {0.022935322010529225, 0.063092092629978553, 0.104790010322250184,
                               0.140653259715525919, 0.169004726639267903, 0.190350578064785410,
                               0.204432940075298892, 0.209482141084727828};
  static const double wg[4] = {0.129484966168869693, 0.279705391489276668, 0.381830050505118945,
                               0.417959183673469388};
  const double c = 0.5 * (a + b);
  const double h = 0.5 * (b - a);
  const double fc = f(c);
  double k = fc * wk[7];
  double g = fc * wg[3];
  for (int j = 0; j < 7; ++j) {
    const double f1 = f(c - h * xk[j]);
    const double f2 = f(c + h * xk[j]);
    k += wk[j] * (f1 + f2);
    if (j % 2 == 1) g += wg[j / 2] * (f1 + f2);
  }
  value = k * h;
  error = std::abs((k - g) * h);
}

}  // namespace detail

// Global adaptive scheme (QUADPACK's QAG): keep splitting the piece with the largest error
// estimate until the summed estimate meets absTol, with a bounded number of pieces so that an
// unreachable tolerance (rounding) costs a fixed amount of work instead of hanging.
template <typename F>
double adaptiveIntegral(const F& f, double a, double b, double absTol, int maxPieces) {
  if (!(b > a)) return 0.0;
  struct Piece {
    double a, b, value, error;
    bool operator<(const Piece& o) const { return error < o.error; }
  };
  std::priority_queue<Piece> pieces;
  Piece whole{a, b, 0.0, 0.0};
  detail::gaussKronrod15(f, a, b, whole.value, whole.error);
  pieces.push(whole);
  double value = whole.value, error = whole.error;
  while (error > absTol && static_cast<int>(pieces.size()) < maxPieces) {
    const Piece worst = pieces.top();
    const double m = 0.5 * (worst.a + worst.b);
    if (!(m > worst.a && m < worst.b)) break;  // cannot split any further
    pieces.pop();
    Piece left{worst.a, m, 0.0, 0.0}, right{m, worst.b, 0.0, 0.0};
    detail::gaussKronrod15(f, left.a, left.b, left.value, left.error);
    detail::gaussKronrod15(f, right.a, right.b, right.value, right.error);
    value += left.value + right.value - worst.value;
    error += left.error + right.error - worst.error;
    pieces.push(left);
    pieces.push(right);
  }
  // Re-sum to shed the rounding of the running updates.
  double sum = 0.0;
  while (!pieces.empty()) {
    sum += pieces.top().value;
    pieces.pop();
  }
  return sum;
}

}  // namespace linea::reference
