/**
 * @file sph/kernel.h
 * @brief The cubic spline of Monaghan & Lattanzio (1985), Eq. (12)–(13) of Liu, Liu & Lam 2006.
 *
 * W(r, h) = sigma_d / h^d f(q), q = r / h, support 2h, with
 *   f = 1 - 1.5 q^2 + 0.75 q^3 (q < 1),  0.25 (2 - q)^3 (1 <= q < 2),  0 beyond,
 *   sigma_d = 2/3, 10/(7 pi), 1/pi in 1D, 2D, 3D.
 * The paper's form (2/3 - q^2 + q^3/2, (2-q)^3/6 with 1, 15/(7 pi), 3/(2 pi)) is the same kernel.
 */
#pragma once

#include <cmath>

namespace sph {

template <int dim>
struct CubicSpline {
  static constexpr double support = 2.0; ///< in units of h

  static constexpr double sigma() {
    if constexpr (dim == 1) return 2.0 / 3.0;
    else if constexpr (dim == 2) return 10.0 / (7.0 * M_PI);
    else return 1.0 / M_PI;
  }

  /// f(q): the kernel without its normalisation.
  static double f(double q) {
    if (q < 1.0) return 1.0 - 1.5 * q * q + 0.75 * q * q * q;
    if (q < 2.0) {
      const double t = 2.0 - q;
      return 0.25 * t * t * t;
    }
    return 0.0;
  }

  /// df/dq.
  static double df(double q) {
    if (q < 1.0) return q * (-3.0 + 2.25 * q);
    if (q < 2.0) {
      const double t = 2.0 - q;
      return -0.75 * t * t;
    }
    return 0.0;
  }

  /// sigma_d / h^d
  static double norm(double h) {
    if constexpr (dim == 1) return sigma() / h;
    else if constexpr (dim == 2) return sigma() / (h * h);
    else return sigma() / (h * h * h);
  }

  static double value(double r, double h) { return norm(h) * f(r / h); }

  /// dW/dr; the gradient with respect to x_i is dW/dr * (x_i - x_j) / r.
  static double derivative(double r, double h) { return norm(h) * df(r / h) / h; }
};

} // namespace sph
