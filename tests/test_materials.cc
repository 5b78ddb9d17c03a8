/**
 * @file tests/test_materials.cc
 * @brief Unit tests of materials/: EOS values and sound speeds, radial return, Jaumann objectivity,
 *        Johnson–Cook limits.
 */
#include "materials/eos.h"
#include "materials/material.h"
#include "materials/strength.h"
#include "materials/stress_update.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdlib>
#include <limits>

using namespace materials;

namespace {
// Armco iron of the Taylor plate (PySPH's taylor_bar.py values)
MieGruneisen iron() { return MieGruneisen(7850.0, 3630.0, 1.8, 1.81); }

/// c^2 = dp/drho along an isentrope (de = p / rho^2 drho), by central differences.
double isentropic_c2(const EquationOfState& eos, double rho, double e) {
  const double p = eos.evaluate(rho, e).p;
  const double d = 1e-6 * rho;
  const double de = p / (rho * rho) * d;
  return (eos.evaluate(rho + d, e + de).p - eos.evaluate(rho - d, e - de).p) / (2 * d);
}
} // namespace

TEST(MieGruneisen, ValuesAgainstHandComputed) {
  const auto eos = iron();
  // rho = 1.1 rho0, e = 1e5 J/kg: mu = 0.1, p_H = k0 0.11 / 0.92^2, p = p_H (1 - 0.0905) + 1.81 rho e
  EXPECT_NEAR(eos.evaluate(1.1 * 7850.0, 1e5).p, 1.3789448752e10, 1e-9 * 1.4e10);
  // tension: rho = 0.95 rho0, e = 2e4: p_H = k0 (-0.05)
  EXPECT_NEAR(eos.evaluate(0.95 * 7850.0, 2e4).p, -5.1360017296e9, 1e-9 * 5.2e9);
  // reference state: zero pressure, bulk sound speed c0
  EXPECT_DOUBLE_EQ(eos.evaluate(7850.0, 0.0).p, 0.0);
  EXPECT_NEAR(eos.evaluate(7850.0, 0.0).c, 3630.0, 1e-9);
}

TEST(MieGruneisen, SoundSpeedMatchesFiniteDifference) {
  const auto eos = iron();
  // (not at eta = 1 itself: the Hugoniot's second derivative jumps there, checked above)
  for (double eta : {0.9, 0.97, 0.999, 1.001, 1.05, 1.2, 1.5})
    for (double e : {0.0, 1e4, 1e5, 1e6}) {
      const double rho = eta * 7850.0;
      const double c = eos.evaluate(rho, e).c;
      EXPECT_NEAR(c * c, isentropic_c2(eos, rho, e), 1e-6 * c * c) << "eta " << eta << " e " << e;
    }
}

TEST(MieGruneisen, TensionLimitAndSoundSpeedFloorInDeepTension) {
  // With a spall strength of 1.2 GPa the pressure stops there; milder tension and compression
  // are the textbook form's to the bit, and so is the sound speed (that of the formula before
  // the limit). At e = 0, c^2 = c0^2 [1 - G mu + G mu (1 - G mu / 2) / (1 + mu)] (G = Gamma0)
  // vanishes at rho = 0.587 rho0 and is negative beyond: floored at 0.01 c0 there.
  const auto plain = iron();
  const MieGruneisen spall(7850.0, 3630.0, 1.8, 1.81, 1.2e9);
  for (double eta : {0.999, 0.9999, 1.0, 1.01, 1.3})
    for (double e : {0.0, 1e5}) {
      EXPECT_EQ(spall.evaluate(eta * 7850, e).p, plain.evaluate(eta * 7850, e).p) << eta;
      EXPECT_EQ(spall.evaluate(eta * 7850, e).c, plain.evaluate(eta * 7850, e).c) << eta;
    }
  EXPECT_LT(plain.evaluate(0.98 * 7850, 0.0).p, -2e9); // mu = -0.02: -2.1 GPa
  EXPECT_EQ(spall.evaluate(0.98 * 7850, 0.0).p, -1.2e9);
  EXPECT_EQ(spall.evaluate(0.98 * 7850, 0.0).c, plain.evaluate(0.98 * 7850, 0.0).c);
  const double G = 1.81;
  for (double eta : {0.9, 0.7, 0.6}) {
    const double mu = eta - 1;
    const double c2 = 3630.0 * 3630.0 * (1 - G * mu + G * mu * (1 - G * mu / 2) / (1 + mu));
    ASSERT_GT(c2, 0) << eta;
    EXPECT_NEAR(plain.evaluate(eta * 7850, 0.0).c, std::sqrt(c2), 1e-9 * 3630) << eta;
  }
  for (double eta : {0.58, 0.5, 0.3}) {
    const double mu = eta - 1;
    ASSERT_LT(1 - G * mu + G * mu * (1 - G * mu / 2) / (1 + mu), 0) << eta;
    EXPECT_DOUBLE_EQ(plain.evaluate(eta * 7850, 0.0).c, 0.01 * 3630) << eta;
  }
}

TEST(OtherEos, ValuesAndSoundSpeeds) {
  IdealGas gas(1.4, 1.0);
  EXPECT_DOUBLE_EQ(gas.evaluate(2.0, 2.5).p, 0.4 * 2.0 * 2.5);
  EXPECT_NEAR(gas.evaluate(2.0, 2.5).c, std::sqrt(1.4 * 2.0 / 2.0), 1e-14);
  StiffenedGas water(4.4, 6e8, 1000.0);
  EXPECT_DOUBLE_EQ(water.evaluate(1000.0, 1e5).p, 3.4 * 1000.0 * 1e5 - 4.4 * 6e8);
  LinearEos lin(1000.0, 1500.0);
  EXPECT_DOUBLE_EQ(lin.evaluate(1010.0, 0.0).p, 1500.0 * 1500.0 * 10.0);
  for (const EquationOfState* eos : {static_cast<const EquationOfState*>(&gas),
                                     static_cast<const EquationOfState*>(&water),
                                     static_cast<const EquationOfState*>(&lin)}) {
    const double rho = 1.07 * eos->reference_density(), e = 1e6;
    const double c = eos->evaluate(rho, e).c;
    EXPECT_NEAR(c * c, isentropic_c2(*eos, rho, e), 1e-6 * c * c) << eos->name();
  }
}

TEST(Eos, NonPhysicalInputIsReportedNotClamped) {
  const auto eos = iron();
  EXPECT_THROW(eos.evaluate(0.0, 0.0), NonPhysicalState);
  EXPECT_THROW(eos.evaluate(-1.0, 0.0), NonPhysicalState);
  EXPECT_THROW(eos.evaluate(7850.0, std::numeric_limits<double>::quiet_NaN()), NonPhysicalState);
  EXPECT_THROW(eos.evaluate(std::numeric_limits<double>::infinity(), 0.0), NonPhysicalState);
  // beyond the Hugoniot's singularity mu = 1 / (s - 1)
  EXPECT_THROW(eos.evaluate(7850.0 * 2.3, 0.0), NonPhysicalState);
  IdealGas gas(1.4, 1.0);
  EXPECT_THROW(gas.evaluate(0.0, 1.0), NonPhysicalState);
}

TEST(RadialReturn, LandsExactlyOnTheYieldSurface) {
  Mat3 s;
  s << 3e8, 1e8, -2e7, 1e8, -1e8, 5e7, -2e7, 5e7, -2e8;
  const double y = 2e8, g = 80e9;
  const double seq0 = von_mises(s);
  ASSERT_GT(seq0, y);
  const Mat3 direction = s / seq0;
  const double d_eps = radial_return(s, y, g);
  EXPECT_NEAR(von_mises(s), y, 1e-12 * y);
  EXPECT_NEAR(d_eps, (seq0 - y) / (3 * g), 1e-15);
  EXPECT_LT((s / von_mises(s) - direction).norm(), 1e-14); // the flow direction is kept
  // an elastic state is left alone
  Mat3 small = 0.1 * s;
  const Mat3 before = small;
  EXPECT_EQ(radial_return(small, y, g), 0.0);
  EXPECT_EQ(small, before);
}

TEST(Jaumann, RigidRotationKeepsInvariants) {
  // a stressed point spun rigidly (L = W, D = 0) for a quarter turn must end as Q s0 Q^T
  Mat3 s0;
  s0 << 2e8, 5e7, 0, 5e7, -1.5e8, 3e7, 0, 3e7, -5e7;
  const double omega = 1e4; // rad/s about z
  Mat3 L = Mat3::Zero();
  L(0, 1) = -omega;
  L(1, 0) = omega;
  const double t_end = 0.5 * M_PI / omega;
  const int steps = 2000;
  const double dt = t_end / steps;
  Mat3 s = s0;
  for (int k = 0; k < steps; ++k) { // RK4 on ds/dt = jaumann_rate(s, L, G)
    const Mat3 k1 = jaumann_rate(s, L, 80e9);
    const Mat3 k2 = jaumann_rate(s + 0.5 * dt * k1, L, 80e9);
    const Mat3 k3 = jaumann_rate(s + 0.5 * dt * k2, L, 80e9);
    const Mat3 k4 = jaumann_rate(s + dt * k3, L, 80e9);
    s += dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  const Mat3 q = Eigen::AngleAxisd(omega * t_end, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  EXPECT_LT((s - q * s0 * q.transpose()).norm(), 1e-9 * s0.norm());
  EXPECT_NEAR(von_mises(s), von_mises(s0), 1e-10 * von_mises(s0));
  EXPECT_NEAR(s.determinant(), s0.determinant(), 1e-9 * std::abs(s0.determinant()));
  EXPECT_NEAR(s.trace(), 0.0, 1e-6);
}

TEST(Jaumann, ShearTermIsTwiceShearModulusTimesDeviatoricRate) {
  Mat3 L = Mat3::Zero();
  L(0, 0) = -1e3; // uniaxial compression rate
  const Mat3 rate = jaumann_rate(Mat3::Zero(), L, 45e9);
  EXPECT_NEAR(rate(0, 0), 2 * 45e9 * (-1e3 * 2.0 / 3.0), 1e-12 * 6e13);
  EXPECT_NEAR(rate(1, 1), 2 * 45e9 * (1e3 / 3.0), 1e-12 * 6e13);
  EXPECT_NEAR(rate.trace(), 0.0, 1e-12 * 6e13);
}

TEST(Jaumann, ClosedFormRotationIsTheHughesWingetCayleyTransform) {
  // for spins of every size (dt |W| from 1e-6 to 10) the closed form equals (I - A)^-1 (I + A),
  // A = dt W / 2, and is orthogonal with determinant 1
  std::srand(7);
  for (int k = 0; k < 200; ++k) {
    const Mat3 L = Mat3::Random() * 1e4;
    const Mat3 W = skew(L);
    const double dt = std::pow(10.0, -10.0 + 7.0 * k / 199.0);
    const Mat3 A = 0.5 * dt * W;
    const Mat3 reference = (Mat3::Identity() - A).inverse() * (Mat3::Identity() + A);
    const Mat3 q = half_step_rotation(W, dt);
    EXPECT_LT((q - reference).norm(), 1e-14) << "dt |W| = " << dt * W.norm();
    EXPECT_LT((q * q.transpose() - Mat3::Identity()).norm(), 1e-14);
    EXPECT_NEAR(q.determinant(), 1.0, 1e-14);
  }
}

TEST(Jaumann, IncrementEqualsTheRotatedStressPlusTheElasticStep) {
  // jaumann_increment against Q s Q^T + 2 G dt dev(D) with Q from the explicit inverse: a general
  // 3D L and s, and plane strain (L and s with no z shear), which takes the increment's 2D path
  std::srand(11);
  const double G = 80e9;
  for (int k = 0; k < 200; ++k) {
    Mat3 L = Mat3::Random() * 1e5, s = Mat3::Random() * 1e8;
    s = deviator(sym(s));
    if (k % 2) {
      L.row(2).setZero(), L.col(2).setZero();
      s(0, 2) = s(2, 0) = s(1, 2) = s(2, 1) = 0;
    }
    const double dt = std::pow(10.0, -9.0 + 4.0 * k / 199.0);
    const Mat3 A = 0.5 * dt * skew(L);
    const Mat3 q = (Mat3::Identity() - A).inverse() * (Mat3::Identity() + A);
    const Mat3 reference = q * s * q.transpose() + 2.0 * G * dt * deviator(sym(L));
    EXPECT_LT((jaumann_increment(s, L, G, dt) - reference).norm(), 1e-14 * reference.norm())
        << (k % 2 ? "plane strain" : "3D") << ", dt |W| = " << dt * skew(L).norm();
  }
}

TEST(Material, TemperatureFromPlasticWorkOrInternalEnergy) {
  Material m;
  m.specific_heat = 452.0;
  m.taylor_quinney = 0.9;
  m.initial_temperature = 273.0;
  // chi Y d_eps / (rho c_p): 0.9 * 175 MPa * 0.1 / (7890 * 452)
  EXPECT_NEAR(m.plastic_heating(175e6, 0.1, 7890.0), 0.9 * 175e6 * 0.1 / (7890.0 * 452.0), 1e-12);
  EXPECT_NEAR(m.temperature_of_energy(452.0 * 100.0), 373.0, 1e-12);
  m.specific_heat = 0.0; // no c_p: no heating
  EXPECT_EQ(m.plastic_heating(175e6, 0.1, 7890.0), 0.0);
}

TEST(JohnsonCook, ReducesToAAtReferenceState) {
  JohnsonCook jc({80e9, 175e6, 380e6, 0.32, 0.06, 0.55, 273.0, 1811.0, 1.0});
  EXPECT_DOUBLE_EQ(jc.yield_stress({0.0, 1.0, 273.0}), 175e6);
  // rates below the reference do not soften
  EXPECT_DOUBLE_EQ(jc.yield_stress({0.0, 1e-3, 273.0}), 175e6);
  // hardening, rate and thermal factors, each against its closed form
  EXPECT_NEAR(jc.yield_stress({0.5, 1.0, 273.0}), 175e6 + 380e6 * std::pow(0.5, 0.32), 1e-3);
  EXPECT_NEAR(jc.yield_stress({0.0, 1e4, 273.0}), 175e6 * (1 + 0.06 * std::log(1e4)), 1e-3);
  const double t_star = (1000.0 - 273.0) / (1811.0 - 273.0);
  EXPECT_NEAR(jc.yield_stress({0.0, 1.0, 1000.0}), 175e6 * (1 - std::pow(t_star, 0.55)), 1e-3);
  EXPECT_DOUBLE_EQ(jc.yield_stress({0.0, 1.0, 2000.0}), 0.0); // melted
}

namespace {
// Aluminium, Tillotson (1962) as in Spheral's material library (REFERENCES.md)
Tillotson::Parameters aluminium() {
  Tillotson::Parameters q;
  q.rho0 = 2700;
  q.a = 0.5;
  q.b = 1.63;
  q.A = 75.2e9;
  q.B = 65.0e9;
  q.alpha = 5;
  q.beta = 5;
  q.E0 = 5.0e6;
  q.E_iv = 2.7e6;
  q.E_cv = 14.1e6;
  return q;
}
} // namespace

TEST(Tillotson, LinearInCompressionAtSmallStrainAndZeroEnergy) {
  const Tillotson eos(aluminium());
  for (double mu : {1e-6, 1e-5, 1e-4}) {
    const double p = eos.evaluate(2700 * (1 + mu), 0.0).p;
    EXPECT_NEAR(p, 75.2e9 * mu, 65.0e9 * mu * mu * 1.01) << "mu " << mu; // A mu + B mu^2
  }
  EXPECT_DOUBLE_EQ(eos.evaluate(2700, 0.0).p, 0.0);
  EXPECT_NEAR(eos.evaluate(2700, 0.0).c, std::sqrt(75.2e9 / 2700), 1e-9);
}

TEST(Tillotson, ContinuousAcrossRegionBoundaries) {
  const Tillotson eos(aluminium());
  const double d = 1e-7;
  // rho = rho0 with the energy inside the blend: compressed branch meets the blended expanded one
  for (double e : {3e6, 8e6, 13e6}) {
    const double above = eos.evaluate(2700 * (1 + d), e).p, below = eos.evaluate(2700 * (1 - d), e).p;
    EXPECT_NEAR(above, below, 1e-5 * std::abs(above) + 1e3) << "e " << e;
  }
  // e = E_iv and e = E_cv in expansion
  for (double eta : {0.5, 0.8, 0.95})
    for (double edge : {2.7e6, 14.1e6}) {
      const double lo = eos.evaluate(2700 * eta, edge * (1 - d)).p;
      const double hi = eos.evaluate(2700 * eta, edge * (1 + d)).p;
      EXPECT_NEAR(lo, hi, 1e-5 * std::abs(lo) + 1e3) << "eta " << eta << " e " << edge;
    }
}

TEST(Tillotson, SoundSpeedPositiveAndMatchingFiniteDifference) {
  const Tillotson eos(aluminium());
  int checked = 0;
  for (double eta = 0.1; eta <= 3.0; eta += 0.1)
    for (double e = 0; e <= 50e6; e += 2.5e6) {
      const double rho = 2700 * eta;
      const auto st = eos.evaluate(rho, e);
      ASSERT_GT(st.c, 0.0) << "eta " << eta << " e " << e;
      ASSERT_TRUE(std::isfinite(st.p));
      // away from the floor and the region edges, c^2 is the isentropic derivative
      const bool near_edge = std::abs(eta - 1) < 0.02 || std::abs(e - 2.7e6) < 0.1e6 ||
                             std::abs(e - 14.1e6) < 0.1e6;
      // (at e = 1 kJ/kg for the e = 0 row: the cold-curve clamp below e = 0 is a kink at e = 0,
      // which the isentrope through e = 0 only leaves upwards, de = p / rho^2 drho >= 0)
      const double e_fd = std::max(e, 1e3);
      const double c_fd = eos.evaluate(rho, e_fd).c;
      if (st.c > 1.01 * 0.01 * std::sqrt(75.2e9 / 2700) && !near_edge) {
        EXPECT_NEAR(c_fd * c_fd, isentropic_c2(eos, rho, e_fd), 1e-5 * c_fd * c_fd)
            << "eta " << eta << " e " << e_fd;
        ++checked;
      }
    }
  EXPECT_GT(checked, 400);
}

TEST(Tillotson, ExpandedStatesTreatment) {
  auto q = aluminium();
  q.cut_ratio = 0.8;
  q.tension_limit = 1e9;
  const Tillotson eos(q);
  EXPECT_GE(eos.evaluate(2700 * 0.7, 0.0).p, 0.0);   // below the cut: no tension
  EXPECT_GE(eos.evaluate(2700 * 0.85, 0.0).p, -1e9); // tension limited
  EXPECT_LT(eos.evaluate(2700 * 0.99, 0.0).p, 0.0);  // small tension kept
  EXPECT_THROW(eos.evaluate(0.0, 1e6), NonPhysicalState);
}

TEST(Tillotson, NegativeEnergyFollowsTheColdCurve) {
  // Unclamped, omega = 1 + e / (E0 eta^2) vanishes at e = -E0 eta^2 and the pressure diverges (the
  // 4 TPa of an ASPH penetration run at eta 1.15, e = -6.7 MJ/kg); below e = 0 the cold curve holds.
  const Tillotson eos(aluminium());
  for (double eta : {0.7, 1.0, 1.15, 2.0}) {
    const auto cold = eos.evaluate(2700 * eta, 0.0);
    for (double e : {-1e3, -5e6, -5e6 * eta * eta, -50e6}) {
      const auto st = eos.evaluate(2700 * eta, e);
      EXPECT_DOUBLE_EQ(st.p, cold.p) << "eta " << eta << " e " << e;
      EXPECT_DOUBLE_EQ(st.c, cold.c) << "eta " << eta << " e " << e;
    }
  }
  // the compressed cold curve is A mu + B mu^2
  EXPECT_NEAR(eos.evaluate(2700 * 1.15, -6.7e6).p, 75.2e9 * 0.15 + 65.0e9 * 0.0225, 1e-3);
}

TEST(Material, FragmentedBelowTheFailureDensityCarriesNoDeviatoricStress) {
  materials::Material m;
  m.density = 2700;
  m.strength = std::make_shared<materials::ElasticPerfectlyPlastic>(27.6e9, 0.3e9);
  const materials::FlowState st{0.1, 1e3, 300};
  EXPECT_EQ(m.flow_stress(st, 100), 0.3e9); // off by default
  m.failure_density_ratio = 0.5;
  EXPECT_EQ(m.flow_stress(st, 1351), 0.3e9);
  EXPECT_EQ(m.flow_stress(st, 1349), 0.0);
}
