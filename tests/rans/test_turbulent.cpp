// Turbulent flat plate at Rn = 3.11e6 with Baldwin-Lomax: C_F against Schoenherr (solved here) and
// the log law u+ = ln(y+)/0.41 + 5.0 in the boundary-layer profile.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "grids.hpp"
#include "hullopt/rans/solver.hpp"

namespace hr = hullopt::rans;

TEST(RansTurbulent, BaldwinLomaxFlatPlateMatchesSchoenherrAndLogLaw) {
  const double re = 3.11e6;
  EXPECT_NEAR(hr::test::schoenherr(re), 3.5770e-3, 2e-6);  // physics.md §3
  hr::test::PlateSpec ps;
  ps.n_plate = 60;
  ps.n_normal = 50;
  ps.first_z = 4e-6;
  ps.height = 0.08;
  ps.first_x = 1e-3;
  const auto g = hr::test::flat_plate(ps);
  hr::Settings s;
  s.reynolds = re;
  s.model = hr::TurbulenceModel::BaldwinLomax;
  s.residual_drop = 1e-4;
  hr::Solver solver(g, s);
  const auto rep = solver.run(4000);
  const auto& h = rep.history.back();
  const auto f = solver.forces();
  const double cs = hr::test::schoenherr(re);
  const auto ws = solver.wall_statistics();
  std::printf(
      "iterations %d converged %d mass %.2e C_F %.5e Schoenherr %.5e ratio %.4f y+ mean %.2f max "
      "%.2f\n",
      rep.iterations, rep.converged, h.mass, f.cf, cs, f.cf / cs, ws.yplus_mean, ws.yplus_max);
  EXPECT_TRUE(rep.converged);
  EXPECT_NEAR(f.cf / cs, 1.0, 0.05);
  EXPECT_LT(ws.yplus_max, 2.0);

  // Log law at x ~ 0.8 for 30 < y+ < 0.15 delta+ (u_tau from the wall cell).
  const auto xc = solver.cell_centres();
  const auto u = solver.cell_velocities();
  double xbest = 1e9;
  for (const auto& x : xc)
    if (std::abs(x.x() - 0.8) < std::abs(xbest - 0.8)) xbest = x.x();
  std::size_t wall = 0;
  double zmin = 1e9;
  for (std::size_t c = 0; c < xc.size(); ++c)
    if (xc[c].x() == xbest && xc[c].z() < zmin) {
      zmin = xc[c].z();
      wall = c;
    }
  const double utau = std::sqrt(u[wall].x() / zmin / re);
  int n = 0;
  double worst = 0.0;
  for (std::size_t c = 0; c < xc.size(); ++c) {
    if (xc[c].x() != xbest) continue;
    const double yp = xc[c].z() * utau * re;
    if (yp < 40.0 || yp > 400.0) continue;
    const double uplus = u[c].x() / utau;
    const double loglaw = std::log(yp) / 0.41 + 5.0;
    std::printf("  y+ %8.1f  u+ %6.2f  log law %6.2f\n", yp, uplus, loglaw);
    worst = std::max(worst, std::abs(uplus - loglaw) / loglaw);
    ++n;
  }
  EXPECT_GE(n, 4);
  EXPECT_LT(worst, 0.05);
}
