// Kijima et al. (1990) derivatives against hand values, the stern-shape term (sign and size), the
// mapping from hydrostatics and the ship built from a hull form.
#include <gtest/gtest.h>

#include <cmath>

#include "hullopt/zigzag/kijima.hpp"
#include "hullopt/zigzag/manoeuvre.hpp"

using namespace hullopt::zigzag;

namespace {

// The fields of hullopt::nurbs::Hydrostatics the mapping reads (zigzag must not include nurbs).
struct FakeHydrostatics {
  double lpp = 0.0, beam = 0.0, draft = 0.0, volume = 0.0, wetted_surface = 0.0, lcb = 0.0;
  double cb = 0.0, cm = 0.0, cp = 0.0, cwp = 0.0;
  double cp_aft = 0.0, cp_fwd = 0.0, cwp_aft = 0.0, cwp_fwd = 0.0;
};

// KVLCC2 7 m model particulars with a plausible tanker after body (C_wp,a 0.85 is a V-ish stern).
HullForm kvlcc2_form(double cp_aft, double cwp_aft, double cwp_fwd) {
  HullForm f;
  f.L = 7.0;
  f.B = 1.27;
  f.d = 0.46;
  f.volume = 3.27;
  f.Cb = 3.27 / (7.0 * 1.27 * 0.46);
  f.Cm = 0.998;
  f.cp_aft = cp_aft;
  f.cwp_aft = cwp_aft;
  f.Cwp = 0.5 * (cwp_aft + cwp_fwd);
  f.lcb_from_fp = 3.5 - 0.25;
  return f;
}

}  // namespace

TEST(ZigzagKijima, LinearDerivativesKvlcc2FullScale) {
  // physics.md §8: L 320, B 58, d 20.8 m, C_b 0.81, m' 0.2935 (m'_x 0.022): Y'_v −0.410,
  // Y'_R 0.095, N'_v −0.130, N'_R −0.053.
  const KijimaDerivatives K = kijima_1990(320.0, 58.0, 20.8, 0.81, 0.2935, 0.022);
  EXPECT_NEAR(K.Y_v, -0.410, 5e-4);
  EXPECT_NEAR(K.Y_r, 0.095, 5e-4);
  EXPECT_NEAR(K.N_v, -0.130, 5e-4);
  EXPECT_NEAR(K.N_r, -0.053, 5e-4);
}

TEST(ZigzagKijima, NonlinearDerivativesKvlcc2FullScale) {
  // By hand with d/B = 20.8/58 = 0.358621: Y'_ββ = 2.5·0.358621·0.19 + 0.5 = 0.670345;
  // Y'_rr = 0.343·0.358621·0.81 − 0.07 = 0.029636; Y'_ββr = 1.5·0.358621·0.81 − 0.65 = −0.214276;
  // Y'_βrr = 5.95·0.358621·0.19 = 0.405421; N'_ββ = −0.96·0.358621·0.19 + 0.066 = 0.000588.
  const KijimaDerivatives K = kijima_1990(320.0, 58.0, 20.8, 0.81, 0.2935, 0.022);
  EXPECT_NEAR(K.Y_bb, 0.670345, 1e-6);
  EXPECT_NEAR(K.Y_rr, 0.029636, 1e-6);
  EXPECT_NEAR(K.Y_bbr, -0.214276, 1e-6);
  EXPECT_NEAR(K.Y_brr, 0.405421, 1e-6);
  EXPECT_NEAR(K.N_bb, 0.000588, 1e-6);
}

TEST(ZigzagKijima, HullFormFromHydrostaticsMapsEveryField) {
  FakeHydrostatics h;
  h.lpp = 5.5172;
  h.beam = 1.0;
  h.draft = 0.3586;
  h.volume = 1.6023;
  h.lcb = 2.6;
  h.cb = 0.8098;
  h.cm = 0.998;
  h.cwp = 0.90;
  h.cp_aft = 0.78;
  h.cwp_aft = 0.84;
  const HullForm f = hull_form_from_hydrostatics(h);
  EXPECT_EQ(f.L, 5.5172);
  EXPECT_EQ(f.B, 1.0);
  EXPECT_EQ(f.d, 0.3586);
  EXPECT_EQ(f.volume, 1.6023);
  EXPECT_EQ(f.lcb_from_fp, 2.6);
  EXPECT_EQ(f.Cb, 0.8098);
  EXPECT_EQ(f.Cm, 0.998);
  EXPECT_EQ(f.Cwp, 0.90);
  EXPECT_EQ(f.cp_aft, 0.78);
  EXPECT_EQ(f.cwp_aft, 0.84);
  // In zigzag terms: the LCB 2.6 m aft of the FP is x_G = 5.5172/2 − 2.6 forward of midship.
  const Ship s = ship_from_hull_form(f, kvlcc2(), "kvlcc2 1:58");
  EXPECT_NEAR(s.x_G, 0.5 * 5.5172 - 2.6, 1e-15);
  EXPECT_NEAR(s.volume, 1.6023, 0);
  // The full-scale ship is taken as long as the reference's: λ = 320 / 5.5172 ≈ 58.
  EXPECT_NEAR(s.scale, 45.7 * 7.0 / 5.5172, 1e-12);
}

TEST(ZigzagKijima, SternFullnessIsTheAfterBodyVerticalPrismaticExcess) {
  // C_VP,a = 0.78·0.998/0.85 = 0.915812; C_VP = C_b/C_wp = 0.799628/0.90 = 0.888476.
  const HullForm f = kvlcc2_form(0.78, 0.85, 0.95);
  EXPECT_NEAR(stern_fullness(f), 0.78 * 0.998 / 0.85 - f.Cb / 0.90, 1e-15);
  EXPECT_NEAR(stern_fullness(f), 0.027336, 1e-6);
  HullForm unknown = f;
  unknown.cwp_aft = 0.0;
  EXPECT_EQ(stern_fullness(unknown), 0.0);
  EXPECT_EQ(stern_term(unknown).dN_v, 0.0);
}

TEST(ZigzagKijima, SternTermIsAStabilizingFinAtTheStern) {
  const HullForm f = kvlcc2_form(0.78, 0.80, 0.95);  // U-ish
  const double delta = stern_fullness(f);
  ASSERT_GT(delta, 0.0);
  const SternIncrement st = stern_term(f);
  const double k = 2.0 * 0.46 / 7.0;
  EXPECT_NEAR(st.dY_v, -kSternGain * k * delta, 1e-15);
  // A force at x' = −0.5: lever −0.5 for the moment, lateral velocity v' − 0.5 r'.
  EXPECT_NEAR(st.dN_v, -0.5 * st.dY_v, 1e-15);
  EXPECT_NEAR(st.dY_R, -0.5 * st.dY_v, 1e-15);
  EXPECT_NEAR(st.dN_R, 0.25 * st.dY_v, 1e-15);
}

TEST(ZigzagKijima, UShapedSternIsMoreCourseStableAtEqualMainDimensions) {
  // Same L, B, d, C_b, C_p,a and fore body; the after-body waterplane goes from full (V stern,
  // wide at the waterline) to fine (U stern, full low down).
  const Ship ref = kvlcc2();
  const HullForm v_stern = kvlcc2_form(0.78, 0.90, 0.95);
  const HullForm u_stern = kvlcc2_form(0.78, 0.80, 0.95);
  ASSERT_LT(stern_fullness(v_stern), stern_fullness(u_stern));
  const Ship sv = ship_from_hull_form(v_stern, ref, "V");
  const Ship su = ship_from_hull_form(u_stern, ref, "U");
  EXPECT_EQ(sv.L, su.L);
  EXPECT_EQ(sv.volume, su.volume);
  EXPECT_GT(hull_stability_index(su), hull_stability_index(sv));
  const ZigzagResult zv = zigzag(sv, 10, 10), zu = zigzag(su, 10, 10);
  ASSERT_TRUE(zv.complete && zu.complete);
  EXPECT_LT(zu.first_overshoot_deg, zv.first_overshoot_deg);
  EXPECT_LT(zu.second_overshoot_deg, zv.second_overshoot_deg);
}

TEST(ZigzagKijima, FullerAfterBodyIsMoreCourseStable) {
  // Fuller after body (C_p,a up) with the same waterplane: smaller first overshoot.
  const Ship ref = kvlcc2();
  const Ship fine = ship_from_hull_form(kvlcc2_form(0.74, 0.85, 0.95), ref, "fine aft");
  const Ship full = ship_from_hull_form(kvlcc2_form(0.82, 0.85, 0.95), ref, "full aft");
  EXPECT_LT(zigzag(full, 10, 10).first_overshoot_deg, zigzag(fine, 10, 10).first_overshoot_deg);
}

TEST(ZigzagKijima, NeutralSternLeavesKijimaAsItStands) {
  HullForm f = kvlcc2_form(0.78, 0.85, 0.95);
  f.cwp_aft = 0.0;  // no stern information
  const Ship s = ship_from_hull_form(f, kvlcc2(), "plain");
  const double mp = 3.27 / (0.5 * 49.0 * 0.46);
  const KijimaDerivatives K = kijima_1990(7.0, 1.27, 0.46, f.Cb, mp, s.m_x);
  EXPECT_DOUBLE_EQ(s.hull.Y_v, K.Y_v);
  EXPECT_DOUBLE_EQ(s.hull.Y_R, K.Y_r);
  EXPECT_DOUBLE_EQ(s.hull.N_v, K.N_v);
  EXPECT_DOUBLE_EQ(s.hull.N_R, K.N_r);
  // β|β| → −v'|v'|, β²r' → v'²r', βr'² → −v'r'².
  EXPECT_DOUBLE_EQ(s.hull.Y_vav, -K.Y_bb);
  EXPECT_DOUBLE_EQ(s.hull.Y_vvr, K.Y_bbr);
  EXPECT_DOUBLE_EQ(s.hull.Y_vrr, -K.Y_brr);
  EXPECT_DOUBLE_EQ(s.hull.N_vav, -K.N_bb);
}

TEST(ZigzagKijima, BorrowedDataIsScaledAndStated) {
  const Ship ref = kvlcc2();
  HullForm f = kvlcc2_form(0.78, 0.85, 0.95);
  f.L *= 2.0;
  f.B *= 2.0;
  f.d *= 2.0;
  f.volume *= 8.0;
  f.lcb_from_fp *= 2.0;
  const Ship s = ship_from_hull_form(f, ref, "twice");
  EXPECT_NEAR(s.propeller.diameter, 2.0 * 0.216, 1e-15);
  EXPECT_NEAR(s.rudder.area, 4.0 * 0.0539, 1e-15);
  EXPECT_NEAR(s.rudder.height, 2.0 * 0.345, 1e-15);
  EXPECT_NEAR(s.approach_speed, 1.179 * std::sqrt(2.0), 1e-12);  // same Froude number
  EXPECT_NEAR(s.rudder_rate_deg_s, 15.68 / std::sqrt(2.0), 1e-12);
  EXPECT_EQ(s.propeller.w_P0, ref.propeller.w_P0);
  EXPECT_GE(s.notes.size(), 3u);
  bool mentions = false;
  for (const auto& n : s.notes) mentions = mentions || n.find("scaled from") != std::string::npos;
  EXPECT_TRUE(mentions);
  // Clarke et al. (1983) for KVLCC2's proportions, by hand: m'_y = π·0.065714·1.185354 = 0.2447,
  // J'_z = π·0.065714·(1/12 + 0.017·0.799628·2.76087 − 0.33·0.181429) = 0.012592.
  const Ship k = ship_from_hull_form(kvlcc2_form(0.78, 0.85, 0.95), ref, "k");
  EXPECT_NEAR(k.m_y, 0.2447, 1e-4);
  EXPECT_NEAR(k.J_z, 0.012592, 1e-6);
}

TEST(ZigzagKijima, Kvlcc2FromParticularsIsPlausible) {
  const Ship s = ship_from_hull_form(kvlcc2_form(0.78, 0.85, 0.95), kvlcc2(), "k");
  const ZigzagResult z = zigzag(s, 10, 10);
  ASSERT_TRUE(z.complete);
  EXPECT_GT(z.first_overshoot_deg, 1.0);
  EXPECT_LT(z.first_overshoot_deg, 20.0);
  const TurnResult t = turning_circle(s, 35);
  ASSERT_TRUE(t.complete);
  EXPECT_GT(t.tactical_diameter_m / s.L, 2.0);
  EXPECT_LT(t.tactical_diameter_m / s.L, 5.0);
}

TEST(ZigzagKijima, BadHullFormThrows) {
  HullForm f = kvlcc2_form(0.78, 0.85, 0.95);
  f.Cb = 1.5;
  EXPECT_THROW((void)ship_from_hull_form(f, kvlcc2(), "bad"), std::invalid_argument);
}
