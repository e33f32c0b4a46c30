// Hydrostatics against the Wigley hull's closed forms (physics.md §1), on an exact biquadratic
// NURBS representation, trimmed and untrimmed, with the convergence of the cut-cell quadrature.
#include <gtest/gtest.h>

#include <cmath>

#include "hullopt/nurbs/frame.hpp"
#include "hullopt/nurbs/hull.hpp"

using namespace hullopt::nurbs;

namespace {

// Wigley y = (B/2)(1 - (2ξ)²)(1 - (z/T)²) for z from -T up to z_top, as one Bezier patch:
// u along x (FP at u = 0), v from the keel upwards; exact because y is biquadratic in (x, z).
Surface wigley(double L, double B, double T, double z_top = 0.0) {
  Surface s;
  s.degree_u = 2;
  s.degree_v = 2;
  s.knots_u = {0, 0, 0, 1, 1, 1};
  s.knots_v = {0, 0, 0, 1, 1, 1};
  s.count_u = 3;
  s.count_v = 3;
  const double H = T + z_top;  // z = -T + H v
  // g(v) = 1 - (z/T)^2 with z = -T + H v: Bernstein coefficients from values and end slopes.
  const double g0 = 0.0, g2 = 1.0 - (z_top / T) * (z_top / T);
  const double slope0 = 2.0 * H / T;  // dg/dv at v = 0
  const double g1 = g0 + slope0 / 2.0;
  const double c[3] = {0.0, 2.0, 0.0};  // 4u(1 - u)
  const double d[3] = {g0, g1, g2};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) s.poles.emplace_back(0.5 * L * i, 0.5 * B * c[i] * d[j], -T + 0.5 * H * j);
  return s;
}

HullSurface wigley_hull(double z_top = 0.0) {
  HullSurface h;
  h.lpp = 2.0;
  h.draft = 0.125;
  h.half_body = true;
  h.patches.push_back({wigley(2.0, 0.2, 0.125, z_top), {}});
  orient_outward(h);
  return h;
}

void expect_wigley(const Hydrostatics& h, double tol) {
  const double L = 2.0, B = 0.2, T = 0.125;
  EXPECT_NEAR(h.volume / (4.0 / 9.0 * L * B * T), 1.0, tol);
  EXPECT_NEAR(h.midship_area / (2.0 / 3.0 * B * T), 1.0, tol);
  EXPECT_NEAR(h.cb, 4.0 / 9.0, tol);
  EXPECT_NEAR(h.cp, 2.0 / 3.0, tol);
  EXPECT_NEAR(h.cm, 2.0 / 3.0, tol);
  EXPECT_NEAR(h.cwp, 2.0 / 3.0, tol);
  EXPECT_NEAR(h.cp_aft, 2.0 / 3.0, tol);
  EXPECT_NEAR(h.cp_fwd, 2.0 / 3.0, tol);
  EXPECT_NEAR(h.lcb / L, 0.5, tol);
  EXPECT_NEAR(h.kb / T, 0.625, tol);
  EXPECT_NEAR(h.beam, B, tol);
}

}  // namespace

TEST(Hydrostatics, WigleyClosedForms) {
  const Hydrostatics h = hydrostatics(wigley_hull());
  expect_wigley(h, 1e-6);
  // Parallel middle body with tolerance 1e-3: A/A_M = 1 - 4ξ² >= 0.999, so Lp = sqrt(1e-3).
  EXPECT_NEAR(h.pmb_fraction_aft, std::sqrt(1e-3), 2e-4);
  EXPECT_NEAR(h.pmb_fraction_fwd, std::sqrt(1e-3), 2e-4);
}

TEST(Hydrostatics, OrientationDoesNotMatter) {
  HullSurface h = wigley_hull();
  h.patches[0] = reverse_u(h.patches[0]);
  orient_outward(h);
  expect_wigley(hydrostatics(h), 1e-6);
}

TEST(Hydrostatics, WaterlineCutConvergesWithDepth) {
  // The patch reaches above the waterline; the cut at z = 0 is resolved by cell bisection.
  const HullSurface h = wigley_hull(0.05);
  double previous = 1.0;
  for (int depth : {2, 4, 6, 8}) {
    HydrostaticsOptions opt;
    opt.max_depth = depth;
    const double err = std::abs(hydrostatics(h, opt).volume / (4.0 / 9.0 * 2.0 * 0.2 * 0.125) - 1.0);
    // Converges with depth, or is exact to round-off already (the exact waterline cut).
    EXPECT_TRUE(err < previous || err < 1e-12) << "depth " << depth << " error " << err;
    previous = err;
  }
  EXPECT_LT(previous, 1e-4);
  expect_wigley(hydrostatics(h), 2e-4);
}

TEST(Hydrostatics, DiagonalTrimsOfOnePatchAddUpToTheWhole) {
  // Two copies of the surface, trimmed by the diagonal u + v = 1 into complementary triangles.
  const auto line = [](Point3 a, Point3 b) {
    Curve c;
    c.degree = 1;
    c.knots = {0, 0, 1, 1};
    c.poles = {a, b};
    return c;
  };
  HullSurface h;
  h.lpp = 2.0;
  h.draft = 0.125;
  const Surface s = wigley(2.0, 0.2, 0.125);
  Patch lower{s, {{{line({0, 0, 0}, {1, 0, 0}), line({1, 0, 0}, {0, 1, 0}), line({0, 1, 0}, {0, 0, 0})}, true}}};
  Patch upper{s, {{{line({1, 0, 0}, {1, 1, 0}), line({1, 1, 0}, {0, 1, 0}), line({0, 1, 0}, {1, 0, 0})}, true}}};
  h.patches = {lower, upper};
  orient_outward(h);
  const Hydrostatics full = hydrostatics(wigley_hull());
  const Hydrostatics split = hydrostatics(h);
  EXPECT_NEAR(split.volume / full.volume, 1.0, 1e-4);
  EXPECT_NEAR(split.wetted_surface / full.wetted_surface, 1.0, 1e-4);
  EXPECT_NEAR(split.cp, 2.0 / 3.0, 2e-4);
}
