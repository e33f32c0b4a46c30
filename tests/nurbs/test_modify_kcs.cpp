// Section shifting on a trimmed shipyard hull (KCS, 18 I-DEAS faces; two of them, the bottom plane
// and the side, span midship): the half-body Cp and the parallel-middle-body end measured on the
// modified surface, the other half and the midship section untouched, and the half-body split of
// the hydrostatics checked against the conservation identity fore + aft = whole face by face.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>

#include "hullopt/iges/iges.hpp"
#include "hullopt/nurbs/evaluate.hpp"
#include "hullopt/nurbs/frame.hpp"
#include "hullopt/nurbs/hull.hpp"
#include "hullopt/nurbs/modify_hull.hpp"

using namespace hullopt::nurbs;

namespace {

const std::filesystem::path kcs_file =
    std::filesystem::path(HULLOPT_SHARED_DIR) / "reference" / "hulls" / "kcs" / "ship_kcs.igs";

const HullSurface& kcs() {
  static const HullSurface h = [] {
    FrameOptions f;
    f.draft = 0.3418;  // T = 10.8 m at 1:31.6
    FrameReport report;
    return to_ship_frame(hullopt::iges::read_iges(kcs_file).patches, f, report);
  }();
  return h;
}

const Hydrostatics& kcs_hydrostatics() {
  static const Hydrostatics h = hydrostatics(kcs());
  return h;
}

class Kcs : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!std::filesystem::exists(kcs_file))
      GTEST_SKIP() << kcs_file << " is absent (../shared/reference is not beside this checkout)";
  }
};

}  // namespace

TEST_F(Kcs, HalfBodySplitConservesEachFace) {
  // Faces crossing midship (and faces cut by x_from/x_to) are split exactly: fore + aft equals the
  // whole face. Before, the flat bottom (one knot span over 90 % of the length) lost 0.038 m³ in
  // integrate(hull, Lpp/2, inf) and moved 0.002 m³ across midship in hydrostatics().
  const HullSurface& h = kcs();
  const double mid = 0.5 * h.lpp, inf = std::numeric_limits<double>::infinity();
  for (size_t k = 0; k < h.patches.size(); ++k) {
    HullSurface one = h;
    one.patches = {h.patches[k]};
    const double whole = integrate(one, -inf, inf).volume;
    const double fore = integrate(one, -inf, mid).volume, aft = integrate(one, mid, inf).volume;
    EXPECT_NEAR(fore + aft, whole, 1e-9 * h.lpp * h.lpp * h.lpp) << "face " << k;
  }
  const Hydrostatics& hs = kcs_hydrostatics();
  const HullIntegrals a = integrate(h, mid, inf);
  EXPECT_NEAR(a.volume / (hs.midship_area * mid), hs.cp_aft, 1e-9);
  // Published KCS ∇ 1.6489 m³ at this draft (SIMMAN 2008 model, 1:31.6): within 0.05 % now that
  // the bulb's top faces face outwards (measured 1.64872, −0.011 %).
  EXPECT_NEAR(hs.volume / 1.6489, 1.0, 5e-4);
}

TEST_F(Kcs, AfterBodyShiftMeetsCpAndLpAndLeavesTheForeBody) {
  const HullSurface& h = kcs();
  const Hydrostatics& h0 = kcs_hydrostatics();
  struct Case {
    double dcp, dlp;
  };
  // The corners of the default box (ΔCp_max 0.01, ΔLp_max 0.02) and one interior point.
  for (const Case c : {Case{0.01, 0.02}, Case{-0.01, -0.02}, Case{0.01, -0.02}, Case{-0.01, 0.02},
                       Case{0.005, 0.0}}) {
    SCOPED_TRACE(::testing::Message() << "ΔCp " << c.dcp << ", ΔLp " << c.dlp);
    const ShiftPlan plan = plan_shift(h, HalfBody::aft, c.dcp, c.dlp);
    // The bottom plane and the side face span midship: their cells reach ξ_m = 0.004 aft.
    EXPECT_GT(plan.curve.start, 0.0);
    EXPECT_LT(plan.curve.start, plan.curve.lp);
    const HullSurface m = apply_shift(h, plan);
    const Hydrostatics h1 = hydrostatics(m);
    // Measured on the modified surface (issue 3: Cp + ΔCp within 2e-4, Lp + ΔLp within 2e-3).
    EXPECT_NEAR(h1.cp_aft - h0.cp_aft, c.dcp, 2e-4);                      // measured within 4e-5
    EXPECT_NEAR(h1.pmb_fraction_aft - h0.pmb_fraction_aft, c.dlp, 2e-3);  // within 2.7e-4
    // Fore body and midship untouched: no pole they depend on moves. The faces are refined by
    // knot insertion first, so their points agree to round-off at equal (u, v), and the
    // quadrature runs on other cells (Cp_fwd agrees to 8e-9).
    EXPECT_NEAR(h1.cp_fwd, h0.cp_fwd, 1e-7);
    EXPECT_NEAR(h1.midship_area / h0.midship_area, 1.0, 1e-12);
    EXPECT_NEAR(h1.pmb_x_fwd, h0.pmb_x_fwd, 1e-9 * h.lpp);
    double moved = 0.0;
    for (size_t k = 0; k < h.patches.size(); ++k) {
      const Surface& a = h.patches[k].surface;
      const Surface& b = m.patches[k].surface;
      for (int i = 0; i <= 40; ++i)
        for (int j = 0; j <= 40; ++j) {
          const double u = a.u_min() + (a.u_max() - a.u_min()) * i / 40.0,
                       v = a.v_min() + (a.v_max() - a.v_min()) * j / 40.0;
          const Point3 p = point(a, u, v);
          if (p.x() <= 0.5 * h.lpp) moved = std::max(moved, (point(b, u, v) - p).norm());
        }
    }
    EXPECT_LT(moved, 1e-12 * h.lpp);
    // Both ends of the after body stay: the AP's section and the stern profile, the beam.
    EXPECT_NEAR(sectional_area(m, h.lpp, 12, 1e-9), sectional_area(h, h.lpp, 12, 1e-9), 1e-12);
    EXPECT_NEAR(h1.beam, h0.beam, 1e-6 * h0.beam);
    // ∇ changes by ΔCp A_M Lpp/2 (Eq. 14 integrated), a check on the total besides the split.
    EXPECT_NEAR((h1.volume - h0.volume) / (h0.midship_area * 0.5 * h.lpp), c.dcp, 2e-4);
  }
}

TEST_F(Kcs, ForeBodyShiftToo) {
  // The fore parallel middle body is only 0.024 of the half length; with the spanning faces'
  // knots refined across midship their cells reach ξ_m = 0.0045 into it.
  const HullSurface& h = kcs();
  const Hydrostatics& h0 = kcs_hydrostatics();
  const ShiftPlan plan = plan_shift(h, HalfBody::fore, 0.01, 0.0);
  EXPECT_LT(plan.curve.start, plan.curve.lp);
  const HullSurface m = apply_shift(h, plan);
  const Hydrostatics h1 = hydrostatics(m);
  EXPECT_NEAR(h1.cp_fwd - h0.cp_fwd, 0.01, 2e-4);  // measured −6e-6
  EXPECT_NEAR(h1.cp_aft, h0.cp_aft, 1e-7);
  EXPECT_NEAR(h1.pmb_fraction_fwd, h0.pmb_fraction_fwd, 2e-3);
}

TEST(ShiftAcrossMidship, RejectedWhenAFaceSpansMidshipWithoutAParallelMiddleBody) {
  // A Wigley hull as one biquadratic Bezier patch: its only cell reaches from bow to stern, so no
  // pole can move without moving the other half; the shift must say so, not move it.
  Surface s;
  s.degree_u = s.degree_v = 2;
  s.knots_u = s.knots_v = {0, 0, 0, 1, 1, 1};
  s.count_u = s.count_v = 3;
  const double L = 2.0, B = 0.2, T = 0.125;
  const double c[3] = {0.0, 2.0, 0.0}, d[3] = {0.0, 1.0, 1.0};  // y = B/2 · 4u(1−u) · (1 − (z/T)²)
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      s.poles.emplace_back(0.5 * L * i, 0.5 * B * c[i] * d[j], -T + 0.5 * T * j);
  HullSurface h;
  h.lpp = L;
  h.draft = T;
  h.patches.push_back({s, {}});
  orient_outward(h);
  try {
    ShiftOptions o;
    o.end = 0.9;  // past the automatic end's own rejection (the cell reaches the perpendicular too)
    (void)shift_sections(h, HalfBody::aft, 0.005, 0.0, o);
    FAIL() << "expected a ModifyError";
  } catch (const ModifyError& e) {
    EXPECT_NE(std::string(e.what()).find("midship"), std::string::npos) << e.what();
  }
}
