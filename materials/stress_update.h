/**
 * @file materials/stress_update.h
 * @brief Hypo-elastic deviatoric stress update: Jaumann rate (Eq. 5 of Liu, Liu & Lam 2006) and
 *        the radial return to the von Mises surface (the standard form; the paper's Eq. 8 is garbled).
 */
#pragma once

#include "materials/tensor.h"

namespace materials {

/**
 * Jaumann rate of the deviatoric stress for a velocity gradient L (L_ab = d v_a / d x_b):
 *   ds/dt = 2 G dev(D) + W s - s W,   D = sym(L), W = skew(L) (Eq. 6 / 21).
 * Eq. (5) writes the shear term as eta * dev(eps_dot): here eta = 2 G.
 */
inline Mat3 jaumann_rate(const Mat3& s, const Mat3& L, double shear_modulus) {
  const Mat3 w = skew(L);
  return 2.0 * shear_modulus * deviator(sym(L)) + w * s - s * w;
}

/**
 * The rotation of one Hughes–Winget step, Q = (I - A)^-1 (I + A) with A = dt W / 2, in closed form:
 * for a skew A with axial vector a (A x = a x x), A^2 = a a^T - |a|^2 I and the Cayley transform is
 *   Q = I + 2 (A + A^2) / (1 + |a|^2),
 * exactly orthogonal (to round-off) for any dt, with no matrix inverse.
 */
inline Mat3 half_step_rotation(const Mat3& W, double dt) {
  const Mat3 A = 0.5 * dt * W;
  const Eigen::Vector3d a(A(2, 1), A(0, 2), A(1, 0));
  const double a2 = a.squaredNorm();
  const Mat3 A2 = a * a.transpose() - a2 * Mat3::Identity();
  return Mat3::Identity() + (2.0 / (1.0 + a2)) * (A + A2);
}

/**
 * One objective increment of the Jaumann rate over dt (Hughes & Winget 1980), for the explicit FE
 * update: the stress is turned by the exactly orthogonal Q = (I - dt W / 2)^-1 (I + dt W / 2)
 * (half_step_rotation), then the elastic increment 2 G dev(D) dt is added. A pure spin keeps every
 * invariant of s to round-off (the rate form s + dt (W s - s W) changes them at O(dt^2) a step).
 */
inline Mat3 jaumann_increment(const Mat3& s, const Mat3& L, double shear_modulus, double dt) {
  Mat3 turned;
  const bool plane_strain =
      L(0, 2) == 0 && L(1, 2) == 0 && L(2, 0) == 0 && L(2, 1) == 0 && s(0, 2) == 0 && s(1, 2) == 0;
  if (plane_strain) {
    // (a 2D scene) Q turns the x-y block by c = (1 - t^2) / (1 + t^2), n = 2 t / (1 + t^2),
    // t = dt W_yx / 2, and keeps s_zz: the same Q as below, in fewer operations
    const double t = 0.25 * dt * (L(1, 0) - L(0, 1)), k = 1.0 / (1.0 + t * t);
    const double c = (1.0 - t * t) * k, n = 2.0 * t * k;
    const double a = s(0, 0), b = s(0, 1), d = s(1, 1);
    turned = Mat3::Zero();
    turned(0, 0) = c * c * a - 2.0 * c * n * b + n * n * d;
    turned(1, 1) = n * n * a + 2.0 * c * n * b + c * c * d;
    turned(0, 1) = turned(1, 0) = c * n * (a - d) + (c * c - n * n) * b;
    turned(2, 2) = s(2, 2);
  } else {
    const Mat3 q = half_step_rotation(skew(L), dt);
    turned = q * s * q.transpose();
  }
  return turned + 2.0 * shear_modulus * dt * deviator(sym(L));
}

/**
 * Radial return: if sqrt(3/2 s:s) exceeds the flow stress Y, scale s back onto the surface.
 * Returns the equivalent plastic strain increment (sigma_eq - Y) / (3 G), zero if elastic.
 */
inline double radial_return(Mat3& s, double yield_stress, double shear_modulus) {
  const double seq = von_mises(s);
  if (seq <= yield_stress || seq == 0.0) return 0.0;
  s *= yield_stress / seq;
  return shear_modulus > 0.0 ? (seq - yield_stress) / (3.0 * shear_modulus) : 0.0;
}

} // namespace materials
