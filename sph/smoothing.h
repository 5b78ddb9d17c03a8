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

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <cmath>
#include <vector>

namespace sph {

/// The pair's kernel gradient and its smoothing length along the pair, or false outside the support.
template <int dim>
struct ScalarSmoothing {
  const double* h;

  bool pair(int i, int j, const Vec<dim>& xij, double r2, Vec<dim>& grad, double& hij,
            double* w = nullptr) const {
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
  bool pair(int i, int j, const Vec<dim>& xij, double r2, Vec<dim>& grad, double& hij,
            double* w = nullptr) const {
    using K = CubicSpline<dim>;
    // with y = G^2 x: |eta|^2 = x . y and G eta = y, one matrix-vector product per particle
    const Vec<dim> yi = G2[i] * xij, yj = G2[j] * xij;
    const double qi2 = xij.dot(yi), qj2 = xij.dot(yj);
    constexpr double s2 = K::support * K::support;
    if (qi2 >= s2 && qj2 >= s2) return false;
    const double qi = std::sqrt(qi2), qj = std::sqrt(qj2);
    const double inv_qi = qi > 0 ? 1.0 / qi : 0.0, inv_qj = qj > 0 ? 1.0 / qj : 0.0;
    const double ci = qi2 < s2 ? det_g[i] * K::df(qi) * inv_qi : 0.0;
    const double cj = qj2 < s2 ? det_g[j] * K::df(qj) * inv_qj : 0.0;
    grad = (0.5 * K::sigma()) * (ci * yi + cj * yj);
    if (w) *w = 0.5 * K::sigma() * (det_g[i] * K::f(qi) + det_g[j] * K::f(qj));
    // smoothing length along the pair: r / |G r| for each, averaged
    hij = (qi > 0 && qj > 0) ? 0.5 * std::sqrt(r2) * (inv_qi + inv_qj) : 1.0 / G[i].norm();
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
MatD<dim> smoothing_tensor_rate(const MatD<dim>& H, const MatD<dim>& L) {
  const MatD<dim> D = 0.5 * (L + L.transpose());
  const MatD<dim> W = 0.5 * (L - L.transpose());
  return 0.5 * (D * H + H * D) + W * H - H * W;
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

/// Clamp H's eigenvalues (symmetrising it first); returns the smallest and largest after clamping.
template <int dim>
std::pair<double, double> limit_smoothing_tensor(MatD<dim>& H, double h0, const SmoothingLimits& lim) {
  H = 0.5 * (H + H.transpose());
  Vec<dim> lambda;
  Eigen::SelfAdjointEigenSolver<MatD<dim>> es;
  if constexpr (dim == 1) {
    lambda[0] = H(0, 0);
  } else if constexpr (dim == 2) { // closed form: (a + d)/2 -+ sqrt(((a - d)/2)^2 + b^2)
    const double m = 0.5 * (H(0, 0) + H(1, 1)), q = 0.5 * (H(0, 0) - H(1, 1));
    const double r = std::sqrt(q * q + H(0, 1) * H(0, 1));
    lambda = Vec<dim>(m - r, m + r);
  } else {
    es.computeDirect(H, Eigen::EigenvaluesOnly);
    lambda = es.eigenvalues();
  }
  const double lo = lim.min_factor * h0, hi = lim.max_factor * h0;
  const double floor = std::min(lambda.maxCoeff(), hi) / lim.max_anisotropy;
  if (lambda.minCoeff() >= std::max(lo, floor) && lambda.maxCoeff() <= hi)
    return {lambda.minCoeff(), lambda.maxCoeff()};
  if constexpr (dim == 1) {
    H(0, 0) = std::clamp(H(0, 0), lo, hi);
    return {H(0, 0), H(0, 0)};
  }
  es.computeDirect(H, Eigen::ComputeEigenvectors); // only when a limit bites
  lambda = es.eigenvalues();
  for (int d = 0; d < dim; ++d) lambda[d] = std::clamp(lambda[d], std::max(lo, floor), hi);
  H = es.eigenvectors() * lambda.asDiagonal() * es.eigenvectors().transpose();
  return {lambda.minCoeff(), lambda.maxCoeff()};
}

} // namespace sph
