// Laminar flat plate against Blasius (computed here by shooting).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "grids.hpp"
#include "hullopt/rans/solver.hpp"

namespace hr = hullopt::rans;
using hr::test::Blasius;

TEST(RansLaminar, FlatPlateMatchesBlasius) {
  const double re = 1e5;
  hr::test::PlateSpec ps;
  const auto g = hr::test::flat_plate(ps);
  hr::Settings s;
  s.reynolds = re;
  s.model = hr::TurbulenceModel::Laminar;
  s.residual_drop = 1e-5;
  hr::Solver solver(g, s);
  const auto rep = solver.run(3000);
  const auto& h = rep.history.back();
  std::printf("iterations %d converged %d mass %.3e mom %.3e %.3e ct %.6e cf %.6e\n",
              rep.iterations, rep.converged, h.mass, h.momentum[0], h.momentum[2], h.ct, h.cf);
  const auto f = solver.forces();
  const double blasius = 1.328 / std::sqrt(re);
  std::printf("C_F %.6e Blasius %.6e ratio %.4f\n", f.cf, blasius, f.cf / blasius);
  EXPECT_TRUE(rep.converged);
  EXPECT_NEAR(f.cf / blasius, 1.0, 0.03);

  // Profile at x = 0.5 against the similarity curve f'(eta), eta = z sqrt(Re / x).
  const Blasius bl;
  EXPECT_NEAR(bl.fpp0(), 0.332, 1e-3);  // the shooting itself, against the classical value
  const auto xc = solver.cell_centres();
  const auto u = solver.cell_velocities();
  double xbest = 1e9;
  for (const auto& x : xc)
    if (std::abs(x.x() - 0.5) < std::abs(xbest - 0.5)) xbest = x.x();
  double worst = 0.0;
  int n = 0;
  for (std::size_t c = 0; c < xc.size(); ++c) {
    if (xc[c].x() != xbest) continue;
    const double eta = xc[c].z() * std::sqrt(re / xbest);
    if (eta > 8.0) continue;
    worst = std::max(worst, std::abs(u[c].x() - bl.fprime(eta)));
    ++n;
  }
  std::printf("profile at x = %.4f: %d cells below eta = 8, max |u - f'| = %.4f\n", xbest, n,
              worst);
  EXPECT_GT(n, 15);
  EXPECT_LT(worst, 0.02);
}
