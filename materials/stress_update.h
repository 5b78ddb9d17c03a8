/**
 * @file materials/stress_update.h
 * @brief Hypo-elastic deviatoric stress update: Jaumann rate (Eq. 5 of Liu, Liu & Lam 2006) and
 *        the radial return to the von Mises surface (the standard form; the paper's Eq. 8 is garbled).
 */
#pragma once

#include "materials/tensor.h"

#include <Eigen/LU>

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
 * One objective increment of the Jaumann rate over dt (Hughes & Winget 1980), for the explicit FE
 * update: the stress is turned by the exactly orthogonal Q = (I - dt W / 2)^-1 (I + dt W / 2),
 * then the elastic increment 2 G dev(D) dt is added. A pure spin keeps every invariant of s to
 * round-off (the rate form s + dt (W s - s W) changes them at O(dt^2) a step).
 */
inline Mat3 jaumann_increment(const Mat3& s, const Mat3& L, double shear_modulus, double dt) {
  const Mat3 half_spin = 0.5 * dt * skew(L);
  const Mat3 q = (Mat3::Identity() - half_spin).inverse() * (Mat3::Identity() + half_spin);
  return q * s * q.transpose() + 2.0 * shear_modulus * dt * deviator(sym(L));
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
