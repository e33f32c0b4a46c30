// Section shifting (physics.md §2.2, Eq. 12–14), blend-then-shift and the geometric constraints,
// measured on the modified surfaces (hydrostatics, sectional areas, section curves).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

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
