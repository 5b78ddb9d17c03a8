/**
 * @file materials/tensor.h
 * @brief The small-tensor vocabulary shared by materials/ and sph/: Eigen fixed-size types.
 *
 * Material points always work with 3x3 tensors, whatever the dimension of the scene: in 2D plane
 * strain the out-of-plane deviatoric stress s_zz = -(s_xx + s_yy) is nonzero and enters the von Mises
 * stress; in 1D uniaxial strain s_yy = s_zz = -s_xx / 2 sets the Hugoniot elastic limit. A dim-D
 * velocity gradient is embedded in the upper-left block of a 3x3 one.
 */
#pragma once

#include <Eigen/Core>
#include <cmath>

namespace materials {

using Mat3 = Eigen::Matrix3d;

/// Deviatoric part of a 3x3 tensor.
inline Mat3 deviator(const Mat3& a) { return a - (a.trace() / 3.0) * Mat3::Identity(); }

/// Symmetric part (strain rate D from the velocity gradient L).
inline Mat3 sym(const Mat3& a) { return 0.5 * (a + a.transpose()); }

/// Antisymmetric part (spin W from the velocity gradient L), Eq. (6) / (21) of Liu, Liu & Lam 2006.
inline Mat3 skew(const Mat3& a) { return 0.5 * (a - a.transpose()); }

/// von Mises equivalent stress of a deviatoric stress s: sqrt(3/2 s:s).
inline double von_mises(const Mat3& s) { return std::sqrt(1.5 * s.cwiseProduct(s).sum()); }

/// Equivalent strain rate of a strain-rate tensor D: sqrt(2/3 D':D').
inline double equivalent_rate(const Mat3& d) {
  const Mat3 dd = deviator(d);
  return std::sqrt(2.0 / 3.0 * dd.cwiseProduct(dd).sum());
}

/// m += a b^T, summed column by column. (Not through a temporary: under AVX, Eigen packs a 2x2
/// matrix in one register, and a 2x2 temporary stored in halves and reloaded whole stalls store
/// forwarding on every term.)
template <class M, class A, class B>
inline void add_outer(M& m, const A& a, const B& b) {
  for (Eigen::Index c = 0; c < b.size(); ++c)
    m.col(c) += b[c] * a;
}

} // namespace materials
