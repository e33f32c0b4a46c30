// Friction line, SFC (Eq. 17), thrust identity and propulsive factors against hand computation
// on a curve with a closed-form inverse.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "hullopt/selfprop/powering.hpp"

using namespace hullopt::selfprop;

namespace {

// The MMG thrust fit of KVLCC2's KP458 (physics.md §4) and a linear torque curve.
class QuadraticCurve final : public OpenWaterModel {
 public:
  double kt(double j) const override { return 0.2931 - 0.2753 * j - 0.1385 * j * j; }
  double kq(double j) const override { return 0.035 - 0.025 * j; }
  std::string describe() const override { return "quadratic"; }
};

}  // namespace

TEST(Friction, Ittc57MatchesTabulatedValues) {
  // physics.md §3.
  EXPECT_NEAR(ittc57(1e6), 4.6875e-3, 1e-7);
  EXPECT_NEAR(ittc57(3.11e6), 3.7156e-3, 1e-7);
  EXPECT_NEAR(ittc57(4.6e6), 3.4497e-3, 1e-7);
  EXPECT_NEAR(ittc57(1.4e7), 2.8320e-3, 1e-7);
  EXPECT_THROW((void)ittc57(-1.0), PropellerError);
}

TEST(Friction, RoughnessAllowance) {
  // [105 (150e-6/320)^(1/3) − 0.64]·1e-3 by hand: (150e-6/320)^(1/3) = 7.7681e-3 → 0.17565e-3.
  EXPECT_NEAR(ittc78_roughness_allowance(320.0), 0.17565e-3, 1e-8);
}

TEST(Friction, SkinFrictionCorrectionEq17) {
  // ½·1000·1.5²·10·[1.2·(4e-3 − 1.5e-3) − 0.2e-3] = 11250·2.8e-3 = 31.5 N.
  EXPECT_NEAR(skin_friction_correction(1000.0, 1.5, 10.0, 1.2, 4e-3, 1.5e-3, 0.2e-3), 31.5, 1e-9);
}

TEST(PropulsiveFactors, ThrustIdentityByHand) {
  const QuadraticCurve ow;
  const double rho = 1000.0, d = 0.17, n = 10.0, u = 1.0;
  const double kt = 0.18, kq = 0.024;
  const double thrust = kt * rho * n * n * std::pow(d, 4);
  const double torque = kq * rho * n * n * std::pow(d, 5);
  const double rt_tow = 10.0, sfc = 2.0;
  const PropulsiveFactors f = propulsive_factors(ow, kt, kq, n, d, u, rt_tow, sfc, thrust, torque);
  // 0.1385 J² + 0.2753 J − 0.1131 = 0.
  const double jt = (-0.2753 + std::sqrt(0.2753 * 0.2753 + 4 * 0.1385 * 0.1131)) / (2 * 0.1385);
  EXPECT_NEAR(f.j_t, jt, 1e-10);
  EXPECT_NEAR(f.one_minus_wt, jt * n * d / u, 1e-10);
  EXPECT_NEAR(f.kq0, 0.035 - 0.025 * jt, 1e-12);
  EXPECT_NEAR(f.eta0, jt * kt / (2 * std::numbers::pi * (0.035 - 0.025 * jt)), 1e-10);
  EXPECT_NEAR(f.eta_r, (0.035 - 0.025 * jt) / kq, 1e-10);
  EXPECT_NEAR(f.one_minus_t, (rt_tow - sfc) / thrust, 1e-12);
  EXPECT_NEAR(f.dhp_w, 2 * std::numbers::pi * n * torque, 1e-9);
  EXPECT_NEAR(f.dhp_ps, f.dhp_w / 735.49875, 1e-12);
  // η_D from its factors equals effective over delivered power, P_E/P_D = (R_T − SFC) U/(2π n Q).
  EXPECT_NEAR(f.eta_d, (rt_tow - sfc) * u / f.dhp_w, 1e-10);
}

TEST(PropulsiveFactors, KtAboveTheCurveIsAnError) {
  const QuadraticCurve ow;
  EXPECT_THROW((void)propulsive_factors(ow, 0.4, 0.03, 10, 0.2, 1, 1, 0, 1, 1), PropellerError);
}
