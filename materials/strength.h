/**
 * @file materials/strength.h
 * @brief Strength models: shear modulus and flow stress as functions of the point's history.
 *
 * Liu, Liu & Lam (2006) Sect. 2 use elastic–perfectly plastic for the Taylor plate and cite
 * Johnson & Cook (1983) for the flow stress. The caller owns the history (plastic strain,
 * temperature); these are pure functions.
 */
#pragma once

#include <string>

namespace materials {

/// What a flow stress depends on.
struct FlowState {
  double eps_p;    ///< equivalent plastic strain [-]
  double eps_rate; ///< equivalent strain rate [1/s]
  double T;        ///< temperature [K]
};

class StrengthModel {
public:
  virtual ~StrengthModel() = default;
  virtual double shear_modulus() const = 0;
  /// Flow (yield) stress in uniaxial tension, sigma_y [Pa].
  virtual double yield_stress(const FlowState& st) const = 0;
  virtual std::string name() const = 0;
};

/// A fluid: no shear stress.
class NoStrength final : public StrengthModel {
public:
  double shear_modulus() const override { return 0.0; }
  double yield_stress(const FlowState&) const override { return 0.0; }
  std::string name() const override { return "none"; }
};

/// Constant shear modulus and yield stress.
class ElasticPerfectlyPlastic final : public StrengthModel {
public:
  ElasticPerfectlyPlastic(double shear_modulus, double yield_stress);
  double shear_modulus() const override { return g_; }
  double yield_stress(const FlowState&) const override { return y0_; }
  std::string name() const override { return "elastic_perfectly_plastic"; }

private:
  double g_, y0_;
};

/// Johnson & Cook (1983): sigma_y = (A + B eps_p^n)(1 + C ln eps_rate*)(1 - T*^m), with
/// eps_rate* = max(eps_rate / eps_rate0, 1) and T* = (T - T_ref) / (T_melt - T_ref) clipped to [0, 1].
class JohnsonCook final : public StrengthModel {
public:
  struct Parameters {
    double shear_modulus, A, B, n, C, m, T_ref, T_melt, eps_rate0;
  };
  explicit JohnsonCook(const Parameters& prm);
  double shear_modulus() const override { return prm_.shear_modulus; }
  double yield_stress(const FlowState& st) const override;
  std::string name() const override { return "johnson_cook"; }

private:
  Parameters prm_;
};

} // namespace materials
