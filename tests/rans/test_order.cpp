// Observed order of accuracy: manufactured steady Taylor-Green cell u = sin(pi x) cos(pi y),
// v = -cos(pi x) sin(pi y), p = -(cos 2pi x + cos 2pi y)/4 on the unit square. It satisfies the
// symmetry conditions on all four sides and the Navier-Stokes equations with the body force
// f = 2 pi^2 nu u. The grid is smoothly distorted inside (non-orthogonal cells), boundaries
// straight.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "grids.hpp"
#include "hullopt/rans/solver.hpp"

namespace hr = hullopt::rans;

namespace {

Eigen::Vector3d exact(const Eigen::Vector3d& x) {
  return {std::sin(M_PI * x.x()) * std::cos(M_PI * x.y()),
          -std::cos(M_PI * x.x()) * std::sin(M_PI * x.y()), 0.0};
}

// RMS velocity error on an n x n grid.
double error_on(int n, double re, bool bounded) {
  std::vector<double> x(static_cast<std::size_t>(n) + 1);
  for (int i = 0; i <= n; ++i) x[static_cast<std::size_t>(i)] = static_cast<double>(i) / n;
  auto g = hr::test::box(x, x, {0.0, 0.1});
  for (auto& p : g.points) {
    const double a = 0.04 * std::sin(M_PI * p.x()) * std::sin(2 * M_PI * p.y());
    const double b = 0.04 * std::sin(2 * M_PI * p.x()) * std::sin(M_PI * p.y());
    p = Eigen::Vector3d(p.x() + a, p.y() + b, p.z());
  }
  hr::Settings s;
  s.reynolds = re;
  s.model = hr::TurbulenceModel::Laminar;
  s.residual_drop = 1e-7;
  s.min_iterations = 20;
  s.bounded_convection = bounded;
  hr::Solver solver(g, s);
  std::vector<Eigen::Vector3d> f;
  for (const auto& c : solver.cell_centres()) f.push_back(2.0 * M_PI * M_PI / re * exact(c));
  solver.set_body_force(f);
  const auto rep = solver.run(4000);
  EXPECT_TRUE(rep.converged) << "n = " << n;
  double e2 = 0.0, vol = 0.0;
  const auto xc = solver.cell_centres();
  const auto u = solver.cell_velocities();
  const auto v = solver.cell_volumes();
  for (std::size_t c = 0; c < xc.size(); ++c) {
    e2 += v[c] * (u[c] - exact(xc[c])).squaredNorm();
    vol += v[c];
  }
  return std::sqrt(e2 / vol);
}

}  // namespace

TEST(RansOrder, ManufacturedSolutionIsSecondOrder) {
  // Three grids with r = sqrt(2): 16, 23 (22.6), 32 cells per side.
  const std::array<int, 3> n{16, 23, 32};
  for (bool bounded : {false, true}) {
    std::array<double, 3> e{};
    const double re = 10.0;  // cell Peclet numbers of 0.3-0.6: the asymptotic range on these grids
    for (std::size_t i = 0; i < 3; ++i) e[i] = error_on(n[i], re, bounded);
    const double p1 = std::log(e[0] / e[1]) / std::log(static_cast<double>(n[1]) / n[0]);
    const double p2 = std::log(e[1] / e[2]) / std::log(static_cast<double>(n[2]) / n[1]);
    std::printf("%s: errors %.4e %.4e %.4e, observed order %.3f %.3f\n",
                bounded ? "bounded" : "linear upwind", e[0], e[1], e[2], p1, p2);
    EXPECT_GT(p2, bounded ? 1.6 : 1.8);
    EXPECT_LT(p2, 2.4);
  }
}
