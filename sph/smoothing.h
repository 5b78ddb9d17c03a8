/**
 * @file sph/smoothing.h
 * @brief The two smoothing policies of the pair loop: scalar h (SPH) and tensor H = G^-1 (ASPH),
 *        and the evolution and limits of H.
 *
 * The pair loop is a template on the policy, so an SPH run pays nothing for ASPH.
 *
 * SPH:  grad_i W_ij = W'(r, h_ij) x_ij / r with h_ij = (h_i + h_j) / 2.
 * ASPH: W_i(r) = |det G_i| sigma_d f(|G_i r|) (Liu, Liu & Lam 2006, Eq. 16–18, with the -2 kappa of
 *       Eq. 18), symmetrised as in Owen et al. (1998): W_ij = (W_i(x_ij) + W_j(x_ij)) / 2, so
 *       grad_i W_ij = 1/2 sum_{k=i,j} |det G_k| sigma_d f'(|eta_k|) G_k eta_k / |eta_k|, eta_k = G_k x_ij,
 *       which is odd in x_ij: pair forces stay antisymmetric. With G = I / h it is the SPH kernel.
 */
#pragma once

#include "sph/kernel.h"
#include "sph/particles.h"

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <cmath>
#include <vector>

namespace sph {

/// The pair's kernel gradient and its smoothing length along the pair, or false outside the support.
template <int dim>
struct ScalarSmoothing {
  const double* h;

  /// (`need_h` false: the caller does not use hij; the tensor policy then skips computing it.)
  bool pair(int i, int j, const Vec<dim>& xij, double r2, Vec<dim>& grad, double& hij,
            double* w = nullptr, [[maybe_unused]] bool need_h = true) const {
    using K = CubicSpline<dim>;
    hij = 0.5 * (h[i] + h[j]);
    if (r2 >= K::support * K::support * hij * hij) return false;
    // the kernel's derivative with two divisions: 1/h and 1/r
    const double inv_h = 1.0 / hij, r = std::sqrt(r2), q = r * inv_h;
    double norm = K::sigma() * inv_h;
    for (int d = 1; d < dim; ++d) norm *= inv_h;
    grad = r > 0 ? Vec<dim>((norm * inv_h * K::df(q) / r) * xij) : Vec<dim>::Zero();
    if (w) *w = norm * K::f(q);
    return true;
  }

  /// The kernel at the particle spacing dx = h_ij / (h/dx), the reference of the artificial stress.
  double at_spacing(int i, int j, double h_over_dx) const {
    const double hij = 0.5 * (h[i] + h[j]);
    return CubicSpline<dim>::value(hij / h_over_dx, hij);
  }
};

template <int dim>
struct TensorSmoothing {
  const MatD<dim>* G;  ///< G = H^-1 of every particle
  const double* det_g; ///< |det G|
  const MatD<dim>* G2; ///< G G (so that |G x|^2 = x . G2 x and G eta = G2 x)

  /// Gradient of particle k's own kernel W_k at x (with respect to x); eta = G_k x, q = |eta|.
  static Vec<dim> own_gradient(const MatD<dim>& g, double det, const Vec<dim>& eta, double q) {
    using K = CubicSpline<dim>;
    if (q <= 0 || q >= K::support) return Vec<dim>::Zero();
    return (det * K::sigma() * K::df(q) / q) * (g * eta);
  }

  /// As ScalarSmoothing::pair; if `w` is given it also receives the symmetrised kernel value.
  /// The two particles' kernels are evaluated side by side in a 2-wide array, branch-free, in the
  /// spline's form f = (2 - q)_+^3 / 4 - (1 - q)_+^3, f' = 3 (1 - q)_+^2 - 3/4 (2 - q)_+^2
  /// ((x)_+ = max(x, 0)): one vector sqrt and one vector division serve both particles.
  [[gnu::always_inline]] bool pair(int i, int j, const Vec<dim>& xij, double r2, Vec<dim>& grad,
                                   double& hij, double* w = nullptr, bool need_h = true) const {
    using K = CubicSpline<dim>;
    using A2 = Eigen::Array2d;
    // with y = G^2 x: |eta|^2 = x . y and G eta = y, one matrix-vector product per particle
    const Vec<dim> yi = G2[i] * xij, yj = G2[j] * xij;
    const A2 q2(xij.dot(yi), xij.dot(yj));
    constexpr double s2 = K::support * K::support;
    if ((q2 >= s2).all()) return false;
    const A2 q = q2.sqrt();
    // at q = 0 (x = 0) f' = 0 exactly and y = 0: the floor only keeps 1/q finite
    const A2 inv_q = q.max(1e-300).inverse();
    const A2 t2 = (2.0 - q).max(0.0), t1 = (1.0 - q).max(0.0);
    const A2 det(det_g[i], det_g[j]);
    const A2 c = det * (3.0 * t1 * t1 - 0.75 * t2 * t2) * inv_q;
    grad = (0.5 * K::sigma()) * (c[0] * yi + c[1] * yj);
    if (w) {
      const A2 f = 0.25 * t2 * t2 * t2 - t1 * t1 * t1;
      *w = 0.5 * K::sigma() * (det * f).sum();
    }
    // smoothing length along the pair: r / |G r| for each, averaged
    if (need_h) hij = r2 > 0 ? 0.5 * std::sqrt(r2) * inv_q.sum() : 1.0 / G[i].norm();
    return true;
  }

  double at_spacing(int i, int j, double h_over_dx) const {
    using K = CubicSpline<dim>;
    return 0.5 * K::sigma() * (det_g[i] + det_g[j]) * K::f(1.0 / h_over_dx);
  }

  /// The symmetrised kernel value (for tests and the G smoothing).
  double value(int i, int j, const Vec<dim>& xij) const {
    using K = CubicSpline<dim>;
    return 0.5 * (det_g[i] * K::sigma() * K::f((G[i] * xij).norm()) +
                  det_g[j] * K::sigma() * K::f((G[j] * xij).norm()));
  }
};

/**
 * Rate of the smoothing tensor for a velocity gradient L (L_ab = dv_a/dx_b): the ellipse is frozen
 * into the flow, eta = G r constant, i.e. dG/dt = -G L, kept symmetric by taking its rotation
 * exactly and its stretch symmetrically. With D = sym(L), W = skew(L):
 *   dG/dt = -(G D + D G) / 2 + W G - G W,   equivalently   dH/dt = (D H + H D) / 2 + W H - H W.
 * A rigid spin turns the axes and keeps the eigenvalues; a stretch along an axis of H scales that axis.
 */
template <int dim>
inline MatD<dim> smoothing_tensor_rate(const MatD<dim>& H, const MatD<dim>& L) {
  // = M H + (M H)^T with M = D/2 + W = (3 L - L^T) / 4: one matrix product, symmetric exactly
  const MatD<dim> MH = (0.75 * L - 0.25 * L.transpose()) * H;
  return MH + MH.transpose();
}

/**
 * The "ideal H" of a particle from its neighbours, in the spirit of Owen (2010): the second moment
 * of the neighbour directions in the particle's own normalised frame eta = G x,
 *   psi = sum_j f(|eta_j|) eta_j (x) eta_j / |eta_j|^2,
 * says along which axes the neighbours crowd (psi is isotropic when H matches the local spacing).
 * G is stretched by psi's unit-determinant square root, G' = sym(S G), S = (psi / det(psi)^(1/d))^(1/2),
 * and the result scaled to the particle's volume, det H = (h / dx)^d m / rho. Returns H_ideal.
 */
template <int dim>
MatD<dim> ideal_smoothing_tensor(const MatD<dim>& G, const MatD<dim>& psi, double volume,
                                 double h_over_dx) {
  Eigen::SelfAdjointEigenSolver<MatD<dim>> es(0.5 * (psi + psi.transpose()));
  Vec<dim> lam = es.eigenvalues().cwiseMax(1e-12 * es.eigenvalues().maxCoeff());
  const double geo = std::pow(lam.prod(), 1.0 / dim);
  const MatD<dim> S = es.eigenvectors() * (lam / geo).cwiseSqrt().asDiagonal() * es.eigenvectors().transpose();
  MatD<dim> g_new = S * G;
  g_new = 0.5 * (g_new + g_new.transpose());
  MatD<dim> h_new = g_new.inverse();
  // scale: det H = (h/dx)^d V
  const double det = std::abs(h_new.determinant());
  h_new *= std::pow(std::pow(h_over_dx, dim) * volume / det, 1.0 / dim);
  return h_new;
}

/// Limits of H's eigenvalues, as multiples of the particle's initial h, and of its anisotropy.
struct SmoothingLimits {
  double min_factor = 0.1;    ///< smallest eigenvalue >= min_factor h0
  double max_factor = 10.0;   ///< largest eigenvalue <= max_factor h0
  double max_anisotropy = 10; ///< largest / smallest eigenvalue
};

/// The smallest and largest eigenvalue of a symmetric matrix: closed form in 1D and 2D
/// ((a + d)/2 -+ sqrt(((a - d)/2)^2 + b^2)), Eigen's direct solver in 3D.
template <int dim>
inline std::pair<double, double> eigenvalue_range(const MatD<dim>& M) {
  if constexpr (dim == 1) {
    return {M(0, 0), M(0, 0)};
  } else if constexpr (dim == 2) {
    const double m = 0.5 * (M(0, 0) + M(1, 1)), q = 0.5 * (M(0, 0) - M(1, 1));
    const double r = std::sqrt(q * q + M(0, 1) * M(0, 1));
    return {m - r, m + r};
  } else {
    Eigen::SelfAdjointEigenSolver<MatD<dim>> es;
    es.computeDirect(M, Eigen::EigenvaluesOnly);
    return {es.eigenvalues().minCoeff(), es.eigenvalues().maxCoeff()};
  }
}

/// Clamp H's eigenvalues into [lo, hi] by its eigen-decomposition (the rare path of the limits).
template <int dim>
[[gnu::noinline]] std::pair<double, double> clamp_eigenvalues(MatD<dim>& H, double lo, double hi) {
  if constexpr (dim == 1) {
    H(0, 0) = std::clamp(H(0, 0), lo, hi);
    return {H(0, 0), H(0, 0)};
  } else {
    Eigen::SelfAdjointEigenSolver<MatD<dim>> es;
    es.computeDirect(H, Eigen::ComputeEigenvectors);
    Vec<dim> lambda = es.eigenvalues();
    for (int d = 0; d < dim; ++d) lambda[d] = std::clamp(lambda[d], lo, hi);
    H = es.eigenvectors() * lambda.asDiagonal() * es.eigenvectors().transpose();
    return {lambda.minCoeff(), lambda.maxCoeff()};
  }
}

/// Clamp H's eigenvalues (symmetrising it first); returns the smallest and largest after clamping.
template <int dim>
inline std::pair<double, double> limit_smoothing_tensor(MatD<dim>& H, double h0,
                                                        const SmoothingLimits& lim) {
  H = 0.5 * (H + H.transpose());
  const auto [l_min, l_max] = eigenvalue_range<dim>(H);
  const double lo = lim.min_factor * h0, hi = lim.max_factor * h0;
  // (the anisotropy test multiplied out: no division on this path, taken almost always)
  if (l_min >= lo && l_max <= hi && l_min * lim.max_anisotropy >= std::min(l_max, hi))
    return {l_min, l_max};
  const double floor = std::min(l_max, hi) / lim.max_anisotropy;
  return clamp_eigenvalues<dim>(H, std::max(lo, floor), hi);
}

} // namespace sph
