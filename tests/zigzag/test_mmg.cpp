// MMG forces and equations of motion against hand-computed values and identities.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "hullopt/zigzag/mmg.hpp"

using namespace hullopt::zigzag;

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
}

TEST(ZigzagMmg, Kvlcc2DerivedConstantsMatchPhysicsMd) {
  const Ship s = kvlcc2();
  // physics.md §7 lists f_α 2.747 and η 0.626 alongside the inputs they come from.
  EXPECT_NEAR(6.13 * 1.827 / (1.827 + 2.25), 2.747, 5e-4);
  EXPECT_DOUBLE_EQ(s.f_alpha(), 2.747);
  EXPECT_NEAR(s.eta(), 0.626, 5e-4);
  EXPECT_NO_THROW(validate(s));
}

TEST(ZigzagMmg, EquilibriumRpmIsTheSelfPropulsionPoint) {
  const Ship s = kvlcc2();
  const double n = equilibrium_rpm(s, s.approach_speed);
  // physics.md §7: ≈ 11.8 rps with R'_0 = 0.022 (not the 17.95 rps of some public codes). By
  // hand: T = ½·1000·7·0.46·1.179²·0.022/0.78 = 63.13 N, J-quadratic root n = 11.85 rps.
  EXPECT_NEAR(n, 11.85, 0.01);
  // Identity: at that speed the surge forces balance exactly, straight ahead.
  const State st{s.approach_speed, 0.0, 0.0, 0.0, 0.0, 0.0};
  const Forces f = mmg_forces(s, st, 0.0, n);
  EXPECT_NEAR(f.X() / f.X_P, 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(f.Y(), 0.0);
  EXPECT_DOUBLE_EQ(f.N(), 0.0);
}

TEST(ZigzagMmg, WakeIsWP0GoingStraight) {
  // The misplaced-bracket slip gives w_P = 0.16 here; the standard method gives w_P0 = 0.40.
  const Ship s = kvlcc2();
  const State st{1.179, 0.0, 0.0, 0.0, 0.0, 0.0};
  const Forces f = mmg_forces(s, st, 0.0, 11.8);
  EXPECT_NEAR(f.w_P, 0.40, 1e-15);
  EXPECT_NEAR(f.J_P, 1.179 * 0.6 / (11.8 * 0.216), 1e-14);
  // K_T with k2 = −0.1385 (not −0.1359).
  EXPECT_NEAR(f.K_T, 0.2931 - 0.2753 * f.J_P - 0.1385 * f.J_P * f.J_P, 1e-15);
}

TEST(ZigzagMmg, WakeCorrectionWithBetaP) {
  const Ship s = kvlcc2();
  const double U = 1.0;
  // Pure yaw at midship (v_m = 0): β = 0, β_P = −x'_P r' = 0.48 r'. r' = 0.2 → β_P = 0.096 > 0.
  const double r = 0.2 * U / s.L;
  const State st{U, 0.0, r, 0.0, 0.0, 0.0};
  const Forces f = mmg_forces(s, st, 0.0, 10.0);
  const double one_minus_wP = 0.6 * (1.0 + (1.0 - std::exp(-2.0 * 0.096)) * (1.6 - 1.0));
  EXPECT_NEAR(1.0 - f.w_P, one_minus_wP, 1e-14);
  EXPECT_NEAR(1.0 - f.w_P, 0.6 * 1.104816, 1e-6);  // hand: 1 − e^−0.192 = 0.174693
  // Opposite yaw: β_P < 0 uses C_2 = 1.1.
  const State st2{U, 0.0, -r, 0.0, 0.0, 0.0};
  const Forces f2 = mmg_forces(s, st2, 0.0, 10.0);
  EXPECT_NEAR(1.0 - f2.w_P, 0.6 * (1.0 + 0.174693 * 0.1), 1e-6);
}

TEST(ZigzagMmg, DriftAndNonDimensionalVelocitiesAreAtMidship) {
  // With x_G ≠ 0, a slip taking U and β at the centre of gravity would make v' = (v + x_G r)/U;
  // the hull sway force for v_m = 0 must then be the pure-yaw value Y'_R r' + Y'_rrr r'³.
  const Ship s = kvlcc2();
  const double U = 1.179, rp = 0.3;
  const State st{U, 0.0, rp * U / s.L, 0.0, 0.0, 0.0};
  const Forces f = mmg_forces(s, st, 0.0, 11.85);
  const double q = 0.5 * 1000.0 * 7.0 * 0.46 * U * U;
  EXPECT_DOUBLE_EQ(f.beta, 0.0);
  EXPECT_NEAR(f.Y_H / q, 0.083 * rp + 0.008 * rp * rp * rp, 1e-14);
  EXPECT_NEAR(f.N_H / (q * 7.0), -0.049 * rp - 0.013 * rp * rp * rp, 1e-14);
  EXPECT_NEAR(f.X_H / q, -0.022 + 0.011 * rp * rp, 1e-14);
}

TEST(ZigzagMmg, HullForceHandValueInDrift) {
  const Ship s = kvlcc2();
  const double U = 1.0, beta = 10.0 * kDeg;
  const State st{U * std::cos(beta), -U * std::sin(beta), 0.0, 0.0, 0.0, 0.0};
  const Forces f = mmg_forces(s, st, 0.0, 10.0);
  const double q = 0.5 * 1000.0 * 7.0 * 0.46;
  EXPECT_NEAR(f.beta, beta, 1e-15);
  // v' = −sin 10° = −0.173648; Y' = −0.315 v' − 1.607 v'³ = 0.054699 + 0.008414 = 0.063114 (hand).
  EXPECT_NEAR(f.Y_H / q, 0.063114, 2e-6);
  // X' = −0.022 − 0.040 v'² + 0.771 v'⁴ = −0.022 − 0.0012062 + 0.0007011 = −0.0225051.
  EXPECT_NEAR(f.X_H / q, -0.0225051, 2e-7);
}

TEST(ZigzagMmg, RudderForceHandValueStraightAhead) {
  // Straight run at U = 1.179 m/s, n = 11.85 rps, δ = 10°: every step by hand.
  const Ship s = kvlcc2();
  const double u = 1.179, n = 11.85, delta = 10.0 * kDeg;
  const State st{u, 0.0, 0.0, 0.0, 0.0, 0.0};
  const Forces f = mmg_forces(s, st, delta, n);
  const double J = u * 0.6 / (n * 0.216);  // 0.276371
  const double KT = 0.2931 - 0.2753 * J - 0.1385 * J * J;
  const double eta = 0.216 / 0.345;
  const double slip = 1.0 + 0.5 * (std::sqrt(1.0 + 8.0 * KT / (std::numbers::pi * J * J)) - 1.0);
  const double uR = 1.09 * u * 0.6 * std::sqrt(eta * slip * slip + 1.0 - eta);
  EXPECT_NEAR(f.u_R, uR, 1e-14);
  EXPECT_NEAR(f.u_R, 1.2536, 1e-4);  // hand, 5 digits
  EXPECT_DOUBLE_EQ(f.v_R, 0.0);
  const double FN = 0.5 * 1000.0 * 0.0539 * uR * uR * 2.747 * std::sin(delta);
  EXPECT_NEAR(f.F_N, FN, 1e-12);
  EXPECT_NEAR(f.Y_R, -1.312 * FN * std::cos(delta), 1e-12);
  // N_R = −(x_R + a_H x_H) F_N cos δ with x_R = −3.5 m and x_H = −3.248 m (dimensional).
  EXPECT_NEAR(f.N_R, (3.5 + 0.312 * 3.248) * FN * std::cos(delta), 1e-11);
  EXPECT_NEAR(f.X_R, -(1.0 - 0.387) * FN * std::sin(delta), 1e-12);
  EXPECT_GT(f.N_R, 0.0);  // positive rudder turns the ship to starboard
}

TEST(ZigzagMmg, GammaRSwitchesOnTheSignOfBetaR) {
  const Ship s = kvlcc2();
  const double U = 1.0, beta = 5.0 * kDeg;
  for (double sgn : {1.0, -1.0}) {
    const State st{U * std::cos(beta), -sgn * U * std::sin(beta), 0.0, 0.0, 0.0, 0.0};
    const Forces f = mmg_forces(s, st, 0.0, 10.0);
    const double gamma = sgn > 0 ? 0.640 : 0.395;  // β_R = β here
    EXPECT_NEAR(f.v_R, U * gamma * sgn * beta, 1e-15);
  }
}

TEST(ZigzagMmg, EquationsOfMotionResidualVanishes) {
  // Insert the rates back into the three equations of physics.md §7 (a different arrangement
  // from the solver's).
  const Ship s = kvlcc2();
  const State st{1.0, -0.08, 0.03, 0.0, 0.0, 0.4};
  const double delta = -12.0 * kDeg, n = 11.0;
  const StateRate d = mmg_rates(s, st, delta, n);
  const Forces f = mmg_forces(s, st, delta, n);
  const double m = 3270.0, h = 0.5 * 1000.0 * 49.0 * 0.46;
  const double mx = h * 0.022, my = h * 0.223, Jz = h * 49.0 * 0.011;
  const double Iz = m * std::pow(0.25 * 7.0, 2), xg = 0.25;
  const double scale = std::abs(f.Y());
  EXPECT_NEAR((m + mx) * d.du - (m + my) * st.v * st.r - xg * m * st.r * st.r - f.X(), 0.0,
              1e-12 * scale);
  EXPECT_NEAR((m + my) * d.dv + (m + mx) * st.u * st.r + xg * m * d.dr - f.Y(), 0.0, 1e-12 * scale);
  EXPECT_NEAR((Iz + xg * xg * m + Jz) * d.dr + xg * m * (d.dv + st.u * st.r) - f.N(), 0.0,
              1e-12 * scale * 7.0);
  EXPECT_NEAR(d.dx0, st.u * std::cos(0.4) - st.v * std::sin(0.4), 1e-15);
  EXPECT_NEAR(d.dy0, st.u * std::sin(0.4) + st.v * std::cos(0.4), 1e-15);
  EXPECT_DOUBLE_EQ(d.dpsi, st.r);
}

TEST(ZigzagMmg, MirrorSymmetryOfForcesWithoutAsymmetryTerms) {
  const Ship s = without_asymmetry(kvlcc2());
  const State a{1.1, -0.07, 0.02, 0.0, 0.0, 0.0};
  const State b{1.1, 0.07, -0.02, 0.0, 0.0, 0.0};
  const Forces fa = mmg_forces(s, a, 0.15, 11.0), fb = mmg_forces(s, b, -0.15, 11.0);
  EXPECT_EQ(fa.X(), fb.X());
  EXPECT_EQ(fa.Y(), -fb.Y());
  EXPECT_EQ(fa.N(), -fb.N());
  // With the KVLCC2 asymmetry terms the two differ.
  const Ship k = kvlcc2();
  EXPECT_NE(mmg_forces(k, a, 0.15, 11.0).N(), -mmg_forces(k, b, -0.15, 11.0).N());
}

TEST(ZigzagMmg, Kvlcc2HullIsCourseUnstableAlone) {
  // C = Y'_v (N'_r − x'_G m') − N'_v (Y'_r − m' − m'_x), by hand with m' = 2∇/(L²d) = 0.290150.
  const double mp = 2.0 * 3.27 / (49.0 * 0.46), xg = 0.25 / 7.0;
  const double c = -0.315 * (-0.049 - xg * mp) + 0.137 * (0.083 - mp - 0.022);
  EXPECT_NEAR(hull_stability_index(kvlcc2()), c, 1e-15);
  EXPECT_NEAR(c, -0.0127, 1e-4);  // KVLCC2 is known to be course-unstable (hull alone)
}

TEST(ZigzagMmg, ShipFrameToMmgFrame) {
  EXPECT_DOUBLE_EQ(mmg_x_from_ship_x(0.0, 7.0), 3.5);   // FP is forward of midship
  EXPECT_DOUBLE_EQ(mmg_x_from_ship_x(7.0, 7.0), -3.5);  // AP
  EXPECT_DOUBLE_EQ(mmg_x_from_ship_x(3.25, 7.0), 0.25);
}

TEST(ZigzagMmg, SelfPropulsionOverrideMovesTheRpm) {
  const Ship s = with_self_propulsion(kvlcc2(), 0.35, 0.20, "test");
  EXPECT_DOUBLE_EQ(s.propeller.w_P0, 0.35);
  EXPECT_DOUBLE_EQ(s.propeller.t_P, 0.20);
  const double n = equilibrium_rpm(s, 1.179);
  const double J = 1.179 * 0.65 / (n * 0.216);
  const double T = 1000.0 * n * n * std::pow(0.216, 4) * (0.2931 - 0.2753 * J - 0.1385 * J * J);
  EXPECT_NEAR(0.8 * T, 0.5 * 1000.0 * 7.0 * 0.46 * 1.179 * 1.179 * 0.022, 1e-9);
  EXPECT_THROW((void)with_self_propulsion(kvlcc2(), 1.2, 0.2, "x"), std::invalid_argument);
}
