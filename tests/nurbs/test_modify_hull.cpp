// Section shifting (physics.md §2.2, Eq. 12–14), blend-then-shift and the geometric constraints,
// measured on the modified surfaces (hydrostatics, sectional areas, section curves).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "hullopt/nurbs/blend.hpp"
#include "hullopt/nurbs/evaluate.hpp"
#include "hullopt/nurbs/fairness.hpp"
#include "hullopt/nurbs/generate.hpp"
#include "hullopt/nurbs/hull.hpp"
#include "hullopt/nurbs/intersect.hpp"
#include "hullopt/nurbs/modify_hull.hpp"

using namespace hullopt::nurbs;

namespace {

const HullSurface& parent(int which) {
  static const HullSurface v = [] {
    TankerParameters p;
    p.stern = 0.0;
    return generate_tanker(p);
  }();
  static const HullSurface u = [] {
    TankerParameters p;
    p.stern = 1.0;
    return generate_tanker(p);
  }();
  return which == 0 ? v : u;
}

const Hydrostatics& parent_hydrostatics(int which) {
  static const Hydrostatics hv = hydrostatics(parent(0));
  static const Hydrostatics hu = hydrostatics(parent(1));
  return which == 0 ? hv : hu;
}

// Largest distance between the section curves of two hulls at x (points of one projected onto the
// polylines of the other), both ways.
double section_distance(const HullSurface& a, const HullSurface& b, double x) {
  const auto ca = section_curves(a, x, 16), cb = section_curves(b, x, 16);
  const auto dist = [](const std::vector<std::vector<Point3>>& from,
                       const std::vector<std::vector<Point3>>& to) {
    double worst = 0.0;
    for (const auto& pl : from)
      for (const Point3& p : pl) {
        double best = std::numeric_limits<double>::infinity();
        for (const auto& ql : to)
          for (size_t k = 1; k < ql.size(); ++k) {
            const Point3 d = ql[k] - ql[k - 1];
            const double t =
                std::clamp((p - ql[k - 1]).dot(d) / std::max(d.squaredNorm(), 1e-300), 0.0, 1.0);
            best = std::min(best, (p - (ql[k - 1] + t * d)).norm());
          }
        worst = std::max(worst, best);
      }
    return worst;
  };
  if (ca.empty() && cb.empty()) return 0.0;
  if (ca.empty() || cb.empty()) return std::numeric_limits<double>::infinity();
  return std::max(dist(ca, cb), dist(cb, ca));
}

}  // namespace

TEST(ShiftSections, ZeroShiftReturnsTheHullUnchanged) {
  const HullSurface& h = parent(0);
  const HullSurface s = shift_sections(h, HalfBody::aft, 0.0, 0.0);
  ASSERT_EQ(s.patches.size(), h.patches.size());
  for (size_t k = 0; k < h.patches.size(); ++k)
    EXPECT_EQ(s.patches[k].surface.poles, h.patches[k].surface.poles);
  const Parents one{&h, nullptr};
  const HullSurface m = modify(one, {});
  for (size_t k = 0; k < h.patches.size(); ++k)
    EXPECT_EQ(m.patches[k].surface.poles, h.patches[k].surface.poles);
}

TEST(ShiftSections, MeasuredCpAndParallelMiddleBodyMoveAsAsked) {
  for (const HalfBody half : {HalfBody::aft, HalfBody::fore}) {
    for (const auto& [dcp, dlp] : {std::pair{0.01, 0.0},
                                   {-0.01, 0.0},
                                   {0.0, 0.02},
                                   {0.0, -0.02},
                                   {0.01, 0.02},
                                   {-0.01, -0.02},
                                   {0.01, -0.02}}) {
      const HullSurface& h = parent(0);
      const Hydrostatics& h0 = parent_hydrostatics(0);
      const HullSurface s = shift_sections(h, half, dcp, dlp);
      const Hydrostatics h1 = hydrostatics(s);
      const bool aft = half == HalfBody::aft;
      const std::string what = std::string(aft ? "aft" : "fore") + " dCp " + std::to_string(dcp) +
                               " dLp " + std::to_string(dlp);
      EXPECT_NEAR((aft ? h1.cp_aft : h1.cp_fwd) - (aft ? h0.cp_aft : h0.cp_fwd), dcp, 2e-4) << what;
      EXPECT_NEAR((aft ? h1.pmb_fraction_aft : h1.pmb_fraction_fwd) -
                      (aft ? h0.pmb_fraction_aft : h0.pmb_fraction_fwd),
                  dlp, 2e-3)
          << what;
      // The other half body does not move at all.
      EXPECT_NEAR(aft ? h1.cp_fwd : h1.cp_aft, aft ? h0.cp_fwd : h0.cp_aft, 1e-12) << what;
      EXPECT_NEAR(h1.midship_area, h0.midship_area, 1e-12 * h0.midship_area) << what;
      EXPECT_NEAR(h1.beam, h0.beam, 1e-12 * h0.beam) << what;
      // Midship and perpendicular sections stay.
      EXPECT_LT(section_distance(h, s, 0.5 * h.lpp), 1e-9 * h.lpp) << what;
      EXPECT_LT(section_distance(h, s, aft ? h.lpp : 0.0), 1e-9 * h.lpp) << what;
    }
  }
}

TEST(ShiftSections, StaysWatertightAndKeepsTheProfile) {
  const HullSurface& h = parent(1);
  const HullSurface s = shift_sections(h, HalfBody::aft, 0.01, -0.02);
  const Surface& f = s.patches[0].surface;
  const Surface& a = s.patches[1].surface;
  double gap = 0.0;
  for (int k = 0; k <= 200; ++k)
    gap = std::max(gap, (point(f, 1.0, k / 200.0) - point(a, 0.0, k / 200.0)).norm());
  EXPECT_LT(gap, 1e-7 * h.lpp);
  // Only x changes: y and z of every pole are bit-identical.
  for (size_t k = 0; k < h.patches.size(); ++k)
    for (size_t i = 0; i < h.patches[k].surface.poles.size(); ++i) {
      EXPECT_EQ(s.patches[k].surface.poles[i].y(), h.patches[k].surface.poles[i].y());
      EXPECT_EQ(s.patches[k].surface.poles[i].z(), h.patches[k].surface.poles[i].z());
    }
  // The stern profile (aft of where the keel rises, ξ_e) stays: its sections move only within the
  // support of the last moved poles (two knot spans), and not at all from there on.
  const ShiftPlan plan = plan_shift(h, HalfBody::aft, 0.01, -0.02);
  EXPECT_GT(plan.curve.end, 0.85);
  EXPECT_LT(plan.curve.end, 0.92);
  EXPECT_LT(section_distance(h, s, 0.5 * h.lpp * (1.0 + plan.curve.end + 0.02)), 2e-4 * h.lpp);
  EXPECT_LT(section_distance(h, s, 0.5 * h.lpp * 1.95), 2e-6 * h.lpp);
  EXPECT_LT(section_distance(h, s, 0.5 * h.lpp * 1.98), 1e-9 * h.lpp);
}

TEST(ShiftSections, CrossingSectionsAreRejectedNamingTheValues) {
  const HullSurface& h = parent(0);
  const ShiftPlan plan = plan_shift(h, HalfBody::aft, 0.2, 0.0);
  EXPECT_LT(plan.min_slope, 0.0);
  try {
    (void)shift_sections(h, HalfBody::aft, 0.2, 0.0);
    FAIL() << "a crossing design was accepted";
  } catch (const ModifyError& e) {
    EXPECT_NE(std::string(e.what()).find("ΔCp = 0.2"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("cross"), std::string::npos) << e.what();
  }
  DesignLimits limits;
  limits.dcp_max = 0.2;
  const Parents one{&h, nullptr};
  try {
    (void)modify(one, {0.0, 1.0, 0.0}, limits);
    FAIL() << "a crossing design was accepted";
  } catch (const ModifyError& e) {
    EXPECT_NE(std::string(e.what()).find("dCp = 1"), std::string::npos) << e.what();
  }
  // The study sees the value instead of an exception.
  const DesignEvaluation ev = evaluate_design(one, {0.0, 1.0, 0.0}, make_reference(h), limits);
  EXPECT_FALSE(ev.hull.has_value());
  EXPECT_LE(ev.constraints.section_order, 0.0);
  EXPECT_FALSE(ev.constraints.feasible());
  EXPECT_NE(ev.rejected.find("dCp = 1"), std::string::npos);
}

TEST(Modify, BadDesignsAreRejected) {
  const Parents both{&parent(0), &parent(1)};
  const Parents one{&parent(0), nullptr};
  EXPECT_THROW((void)modify(both, {1.5, 0.0, 0.0}), std::invalid_argument);
  EXPECT_THROW((void)modify(both, {0.5, 1.5, 0.0}), ModifyError);
  EXPECT_THROW((void)modify(one, {0.5, 0.0, 0.0}), ModifyError);
  EXPECT_THROW((void)modify(both, {0.5, std::nan(""), 0.0}), ModifyError);
}

TEST(Modify, IsBlendThenShift) {
  const Parents both{&parent(0), &parent(1)};
  const Design d{0.3, 0.5, -0.5};
  const DesignLimits limits;
  const HullSurface m = modify(both, d, limits);
  const HullSurface expected = shift_sections(blend(parent(0), parent(1), 0.3), HalfBody::aft,
                                              0.5 * limits.dcp_max, -0.5 * limits.dlp_max);
  for (size_t k = 0; k < m.patches.size(); ++k)
    EXPECT_EQ(m.patches[k].surface.poles, expected.patches[k].surface.poles);
  // T alone: the blend, bit for bit.
  const HullSurface t_only = modify(both, {0.3, 0.0, 0.0});
  const HullSurface b = blend(parent(0), parent(1), 0.3);
  for (size_t k = 0; k < b.patches.size(); ++k)
    EXPECT_EQ(t_only.patches[k].surface.poles, b.patches[k].surface.poles);
}

TEST(Modify, FairOverTheWholeDesignBox) {
  // Corners, edge midpoints and centre of the Table III box: every design builds and stays as fair
  // as the parents are required to be (test_generate's measure and limits).
  const Parents both{&parent(0), &parent(1)};
  for (double t : {0.0, 0.5, 1.0})
    for (double dcp : {-1.0, 0.0, 1.0})
      for (double dlp : {-1.0, 0.0, 1.0}) {
        const HullSurface h = modify(both, {t, dcp, dlp});
        const double L = h.lpp, T = h.draft;
        const std::string what = "T " + std::to_string(t) + " dCp " + std::to_string(dcp) +
                                 " dLp " + std::to_string(dlp);
        // test_generate's limit: at most 2 inflections along every waterline, stern included.
        for (double zf : {-0.9, -0.5, -0.3, -0.1})
          for (const Patch& p : h.patches)
            for (const auto& pl : plane_section(p, {{0, 0, zf * T}, {0, 0, 1}}, 16))
              EXPECT_LE(curvature_sign_changes(pl.points, 2, 0.01, 0.005 * L), 2)
                  << what << " waterline z/T " << zf;
        for (double xf : {0.7, 0.78, 0.85})
          for (const Patch& p : h.patches)
            for (const auto& pl : plane_section(p, {{xf * L, 0, 0}, {1, 0, 0}}, 16)) {
              std::vector<Point3> under;
              for (const Point3& q : pl.points)
                if (q.z() < 0) under.push_back(q);
              EXPECT_LE(curvature_sign_changes(under, 0, 0.01, 0.01 * T), 4)
                  << what << " station x/L " << xf;
            }
      }
}

TEST(Constraints, ValuesMeasuredOnTheModifiedHull) {
  const HullSurface& v = parent(0);
  const Reference ref = make_reference(v);
  const Parents both{&parent(0), &parent(1)};
  const DesignEvaluation zero = evaluate_design(both, {}, ref);
  ASSERT_TRUE(zero.hull.has_value());
  EXPECT_NEAR(zero.constraints.displacement, 1.0 - 0.998, 1e-12);
  EXPECT_NEAR(zero.constraints.main_dimensions, ConstraintSettings{}.dimension_tolerance, 1e-15);
  EXPECT_EQ(zero.constraints.section_order, 1.0);
  EXPECT_TRUE(zero.constraints.feasible());
  // A fuller or finer after body changes ∇ by ΔCp A_M Lpp/2 (Eq. 14 integrated); the shift keeps B,
  // D, Lpp.
  for (double dcp : {-1.0, 1.0}) {
    const DesignEvaluation e = evaluate_design(both, {0.0, dcp, 0.0}, ref);
    ASSERT_TRUE(e.hull.has_value());
    const double expected =
        1.0 + dcp * 0.01 * e.hydrostatics.midship_area * 0.5 * v.lpp / ref.volume - 0.998;
    EXPECT_NEAR(e.constraints.displacement, expected,
                2e-4 * e.hydrostatics.midship_area * 0.5 * v.lpp / ref.volume);
    EXPECT_GE(e.constraints.main_dimensions, 0.0);
    EXPECT_GT(e.constraints.section_order, 0.5);
  }
  // ΔCp = -0.01 aft removes about 0.8 % of ∇: below the 0.998 limit, a negative value.
  EXPECT_LT(evaluate_design(both, {0.0, -1.0, 0.0}, ref).constraints.displacement, 0.0);
  // Against a hull of another beam the main-dimension constraint is violated, by the relative
  // change.
  TankerParameters wider;
  wider.lpp_over_beam = 5.4;
  const HullSurface w = generate_tanker(wider);
  const DesignEvaluation e = evaluate_design({&w, nullptr}, {}, ref);
  EXPECT_NEAR(e.constraints.main_dimensions,
              ConstraintSettings{}.dimension_tolerance - (5.5 / 5.4 - 1.0), 1e-4);
}
