/**
 * @file sph/particles.h
 * @brief Particle state as a struct of arrays, one contiguous typed array per quantity.
 *
 * Indices [0, n_real) are the material's particles; the ghost particles that mirror them across
 * rigid walls are appended behind, at [n_real, size()), and rebuilt every evaluation.
 */
#pragma once

#include "materials/tensor.h"

#include <Eigen/Core>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

namespace sph {

using materials::Mat3;

template <int dim>
using Vec = Eigen::Matrix<double, dim, 1>;

template <int dim>
using MatD = Eigen::Matrix<double, dim, dim>;

template <int dim>
struct Particles {
  // --- state that the integrator advances
  std::vector<Vec<dim>> x;  ///< position [m]
  std::vector<Vec<dim>> v;  ///< velocity [m/s]
  std::vector<double> rho;  ///< density [kg/m^3]
  std::vector<double> e;    ///< specific internal energy [J/kg]
  std::vector<double> h;    ///< smoothing length [m]
  std::vector<Mat3> s;      ///< deviatoric stress, always 3x3 (plane strain / uniaxial strain) [Pa]
  // --- history and constants
  std::vector<double> m;     ///< mass [kg]
  std::vector<double> eps_p; ///< equivalent plastic strain [-]
  std::vector<double> T;     ///< temperature [K]
  std::vector<int> material; ///< index into the scene's materials
  std::vector<int> origin;   ///< -1: born a particle; otherwise the element it was converted from
  std::vector<double> born;  ///< when it became a particle [s] (0 for the scene's own)
  std::vector<MatD<dim>> H; ///< ASPH smoothing tensor [m]; empty in SPH runs
  // --- derived each evaluation
  std::vector<double> p; ///< pressure [Pa]
  std::vector<double> c; ///< sound speed [m/s]

  std::size_t n_real = 0;

  std::size_t size() const { return x.size(); }

  /// Resize every array (real + ghost) to n entries, keeping what is there.
  void resize(std::size_t n) {
    x.resize(n);
    v.resize(n);
    rho.resize(n);
    e.resize(n);
    h.resize(n);
    s.resize(n, Mat3::Zero());
    m.resize(n);
    eps_p.resize(n);
    T.resize(n);
    material.resize(n);
    origin.resize(n, -1);
    born.resize(n, 0.0);
    p.resize(n);
    c.resize(n);
    if (!H.empty()) H.resize(n);
  }

  /// Copy particle `from` into slot `to` (used to make ghosts).
  void copy(std::size_t from, std::size_t to) { assign(to, *this, from); }

  /// Slot `to` takes particle `from` of `src` (H only if both carry it).
  void assign(std::size_t to, const Particles& src, std::size_t from) {
    x[to] = src.x[from];
    v[to] = src.v[from];
    rho[to] = src.rho[from];
    e[to] = src.e[from];
    h[to] = src.h[from];
    s[to] = src.s[from];
    m[to] = src.m[from];
    eps_p[to] = src.eps_p[from];
    T[to] = src.T[from];
    material[to] = src.material[from];
    origin[to] = src.origin[from];
    born[to] = src.born[from];
    p[to] = src.p[from];
    c[to] = src.c[from];
    if (!H.empty() && !src.H.empty()) H[to] = src.H[from];
  }
};

/// Time derivatives of the integrated state, for the real particles.
template <int dim>
struct Rates {
  std::vector<Vec<dim>> dv;
  std::vector<double> drho, de, dh;
  std::vector<MatD<dim>> dH; ///< ASPH only
  std::vector<Mat3> ds;
  std::vector<Mat3> grad_v;  ///< velocity gradient L (3x3 embedding), for strain rate and output
  std::vector<double> max_mu; ///< largest viscous mu_ij seen by the particle, for the time step
  std::vector<double> eq_rate; ///< equivalent strain rate sqrt(2/3 D':D') [1/s]

  void resize(std::size_t n) {
    dv.resize(n);
    drho.resize(n);
    de.resize(n);
    dh.resize(n);
    ds.resize(n);
    grad_v.resize(n);
    max_mu.resize(n);
    eq_rate.resize(n);
  }
  void resize_tensor(std::size_t n) { dH.resize(n); }
};

/// A non-finite or non-physical state, with the particle that has it.
class StateError : public std::runtime_error {
public:
  StateError(const std::string& what, long particle)
      : std::runtime_error(what), particle_(particle) {}
  long particle() const { return particle_; }

private:
  long particle_;
};

} // namespace sph
