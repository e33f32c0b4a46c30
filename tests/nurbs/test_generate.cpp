// The generated tanker parents: watertight, fair, V and U differing only aft of midship at
// (nearly) equal displacement, and the requested main dimensions.
#include <gtest/gtest.h>
#include "parents.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "hullopt/nurbs/evaluate.hpp"
#include "hullopt/nurbs/fairness.hpp"
#include "hullopt/nurbs/generate.hpp"
#include "hullopt/nurbs/hull.hpp"
#include "hullopt/nurbs/intersect.hpp"

using namespace hullopt::nurbs;

namespace {

using test::parent;

}  // namespace

TEST(Generate, MainDimensionsAndCoefficients) {
  const HullSurface h = parent(0.0);
  const Hydrostatics hs = hydrostatics(h);
  EXPECT_NEAR(hs.lpp / hs.beam, 5.5, 0.01);
  EXPECT_NEAR(hs.beam / hs.draft, 2.8, 0.01);
  EXPECT_GT(hs.cb, 0.78);
  EXPECT_LT(hs.cb, 0.83);
  const double pmb = 0.5 * (hs.pmb_fraction_fwd + hs.pmb_fraction_aft);  // of Lpp
  EXPECT_GT(pmb, 0.30);
  EXPECT_LT(pmb, 0.40);
  // LCB forward of midship, as on a full tanker.
  EXPECT_LT(hs.lcb / hs.lpp, 0.5);
}

TEST(Generate, WatertightEdges) {
  // Fore and after body share the midship edge; keel and end profiles lie on the centreplane.
  for (double stern : {0.0, 1.0}) {
    const HullSurface h = parent(stern);
    const Surface& f = h.patches[0].surface;
    const Surface& a = h.patches[1].surface;
    double gap = 0.0, off_centre = 0.0;
    for (int k = 0; k <= 200; ++k) {
      const double v = k / 200.0;
      gap = std::max(gap, (point(f, 1.0, v) - point(a, 0.0, v)).norm());
      off_centre =
          std::max({off_centre, std::abs(point(f, 0.0, v).y()), std::abs(point(a, 1.0, v).y())});
      for (const Surface* s : {&f, &a})
        off_centre = std::max(off_centre, std::abs(point(*s, v, 1.0).y()));
    }
    EXPECT_LT(gap, 1e-7 * h.lpp);
    EXPECT_LT(off_centre, 1e-7 * h.lpp);
  }
}

TEST(Generate, VAndUDifferOnlyAftWithNearlyEqualDisplacement) {
  const HullSurface v = parent(0.0), u = parent(1.0);
  ASSERT_EQ(v.patches.size(), u.patches.size());
  const Surface& fv = v.patches[0].surface;
  const Surface& fu = u.patches[0].surface;
  ASSERT_EQ(fv.poles.size(), fu.poles.size());
  for (size_t i = 0; i < fv.poles.size(); ++i)
    EXPECT_EQ(fv.poles[i], fu.poles[i]);  // fore body bit-identical
  const Surface& av = v.patches[1].surface;
  const Surface& au = u.patches[1].surface;
  EXPECT_EQ(av.knots_u, au.knots_u);
  EXPECT_EQ(av.knots_v, au.knots_v);
  double diff = 0.0;
  for (size_t i = 0; i < av.poles.size(); ++i)
    diff = std::max(diff, (av.poles[i] - au.poles[i]).norm());
  EXPECT_GT(diff, 1e-3 * v.lpp);  // the sterns really differ
  const Hydrostatics hv = hydrostatics(v), hu = hydrostatics(u);
  EXPECT_LT(std::abs(hv.volume / hu.volume - 1.0), 0.01);
  // U sections: fuller bottom, finer waterline aft than V at equal area.
  EXPECT_LT(hu.cwp_aft, hv.cwp_aft);
}

// The stern parameter keeps every station's area (the V parent's): the compensation is the
// station's own area integral (the waterline factor varies with height through the end profile),
// so V and U measured by the hydrostatics code agree. The section-family factor it replaced left
// U 0.22 % short in displacement and 1.1 % short in area at x/Lpp 0.90. With the boss common to
// all sterns (the compensation scales the fine run only) the stations agree to 4e-6 of their own
// area up to 0.90 and 1e-4 of A_M everywhere (measured); before, U's fat boss left up to 1.2e-2
// of the station's area (1.1e-3 of A_M) for the fit to miss aft of 0.9.
TEST(Generate, VAndUHaveEqualSectionalAreas) {
  const HullSurface v = parent(0.0), u = parent(1.0);
  const Hydrostatics hv = hydrostatics(v), hu = hydrostatics(u);
  EXPECT_LT(std::abs(hu.volume / hv.volume - 1.0), 1e-4);
  EXPECT_LT(std::abs(hu.lcb - hv.lcb), 1e-4 * v.lpp);
  const double am = hv.midship_area;
  for (int k = 0; k <= 12; ++k) {  // forward of 0.7 every section has the midship exponents
    const double xf = 0.7 + 0.025 * k;
    const double av = sectional_area(v, xf * v.lpp), au = sectional_area(u, xf * v.lpp);
    if (xf <= 0.9 + 1e-9) {
      EXPECT_LT(std::abs(au - av), 1e-4 * av) << "x/Lpp " << xf;
    }
    if (xf <= 0.95 + 1e-9) {
      EXPECT_LT(std::abs(au - av), 1e-3 * av) << "x/Lpp " << xf;
    }
    EXPECT_LT(std::abs(au - av), 3e-4 * am) << "x/Lpp " << xf;
  }
}

// In the parallel middle body every section is the midship section, whatever the sampling, also
// on the knot lines and patch edges there (x = Lpp/2 is one).
TEST(Generate, ParallelMiddleBodySectionsAreTheMidshipSection) {
  for (double stern : {0.0, 1.0}) {
    const HullSurface h = parent(stern);
    const Hydrostatics hs = hydrostatics(h);
    for (int resolution : {4, 8, 12, 16})
      for (double xi :
           {0.4, 0.45, 0.49, 0.499999, 0.5, -0.04 + 1.08 * 60 / 120, 0.500001, 0.51, 0.55, 0.6}) {
        const double a = sectional_area(h, xi * h.lpp, resolution);
        EXPECT_NEAR(a / hs.midship_area, 1.0, 1e-5)
            << "stern " << stern << " resolution " << resolution << " x/Lpp " << xi;
      }
  }
}

TEST(Generate, FairWaterlinesAndSections) {
  for (double stern : {0.0, 0.5, 1.0}) {
    const HullSurface h = parent(stern);
    const double L = h.lpp, T = h.draft;
    // Waterlines: at most 2 inflections over the whole length, stern included. (Until the boss
    // was made common to all sterns, U's closing waterline at z/T -0.1 had 4 aft of x/Lpp 0.97:
    // the area compensation dipped and rose by 15 % over the boss stations.)
    for (double zf : {-0.9, -0.7, -0.5, -0.3, -0.1}) {
      for (const Patch& p : h.patches)
        for (const auto& pl : plane_section(p, {{0, 0, zf * T}, {0, 0, 1}}, 16))
          EXPECT_LE(curvature_sign_changes(pl.points, 2, 0.01, 0.005 * L), 2)
              << "waterline z/T " << zf << " stern " << stern;
    }
    // Stations: at most 4 (the bulb and boss sections are designed with a bulge and a neck), from
    // the bow to the counter: 0.05-0.85, then every 0.005 Lpp aft of 0.88 through heel, boss and
    // counter. Measured on the default 33 girth poles: 2 at 0.88-0.93, 4 at 0.935-0.945 (V) or
    // 0.94-0.945 (U, middle), 3 at 0.95, 4 at 0.96 (the boss neck), 0-2 aft of it.
    std::vector<double> stations = {0.05, 0.15, 0.3, 0.7, 0.85};
    for (int k = 0; k <= 23; ++k) stations.push_back(0.88 + 0.005 * k);
    for (double xf : stations) {
      for (const Patch& p : h.patches)
        for (const auto& pl : plane_section(p, {{xf * L, 0, 0}, {1, 0, 0}}, 16)) {
          std::vector<Point3> under;
          for (const Point3& q : pl.points)
            if (q.z() < 0) under.push_back(q);
          EXPECT_LE(curvature_sign_changes(under, 0, 0.01, 0.01 * T), 4)
              << "station x/L " << xf << " stern " << stern;
        }
    }
  }
}

// Why the default net has 33 girth poles (issue 2): with 18 the stern stations ring (V 8
// inflections at x/Lpp 0.94, U 6) -- the girthwise least-squares fit cannot follow the
// heel/boss/counter sections; 60 instead of 30 poles along the length change nothing. 33 poles
// (30 spans, nested in the refit layout's 60) are the fair default tested above.
TEST(Generate, CoarseGirthNetRingsAtTheStern) {
  for (double stern : {0.0, 1.0}) {
    TankerParameters p;
    p.stern = stern;
    p.poles_v = 18;
    const HullSurface h = generate_tanker(p);
    int worst = 0;
    for (const Patch& patch : h.patches)
      for (const auto& pl : plane_section(patch, {{0.94 * h.lpp, 0, 0}, {1, 0, 0}}, 16)) {
        std::vector<Point3> under;
        for (const Point3& q : pl.points)
          if (q.z() < 0) under.push_back(q);
        worst = std::max(worst, curvature_sign_changes(under, 0, 0.01, 0.01 * h.draft));
      }
    EXPECT_GT(worst, 4) << "stern " << stern;
  }
}

TEST(Generate, RejectsAbsurdParameters) {
  TankerParameters p;
  p.stern = 1.5;
  EXPECT_THROW(generate_tanker(p), std::invalid_argument);
  p = {};
  p.lpp = -1.0;
  EXPECT_THROW(generate_tanker(p), std::invalid_argument);
}
