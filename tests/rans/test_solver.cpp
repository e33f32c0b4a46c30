// Solver behaviour: actuator-disk momentum balance, restart, divergence detection, determinism,
// bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

#include "grids.hpp"
#include "hullopt/rans/solver.hpp"

namespace hr = hullopt::rans;

namespace {

// A channel x in [-1, 2], y and z in [-0.5, 0.5] with symmetry sides.
hr::test::StructuredGrid channel(int n) {
  std::vector<double> x, y;
  for (int i = 0; i <= 3 * n; ++i) x.push_back(-1.0 + 3.0 * i / (3 * n));
  for (int j = 0; j <= n; ++j) y.push_back(-0.5 + static_cast<double>(j) / n);
  auto g = hr::test::box(x, y, y);
  g.fill_tags(hr::test::Side::IMin, hr::test::Boundary::Inflow);
  g.fill_tags(hr::test::Side::IMax, hr::test::Boundary::Outflow);
  return g;
}

hr::Settings laminar(double re) {
  hr::Settings s;
  s.reynolds = re;
  s.model = hr::TurbulenceModel::Laminar;
  return s;
}

}  // namespace

TEST(RansSolver, ActuatorDiskMomentumBalanceCloses) {
  const auto g = channel(12);
  hr::Settings s = laminar(1e3);
  s.residual_drop = 1e-6;
  hr::Solver solver(g, s);
  // Uniform axial force density in a disk of radius 0.25, thickness 0.25 at x = 0 (cell centres).
  const auto xc = solver.cell_centres();
  const auto vol = solver.cell_volumes();
  std::vector<Eigen::Vector3d> f(xc.size(), Eigen::Vector3d::Zero());
  double thrust = 0.0;
  for (std::size_t c = 0; c < xc.size(); ++c)
    if (std::abs(xc[c].x()) < 0.125 && std::hypot(xc[c].y(), xc[c].z()) < 0.25) {
      f[c] = Eigen::Vector3d(0.4, 0.0, 0.0);
      thrust += 0.4 * vol[c];
    }
  solver.set_body_force(f);
  const auto rep = solver.run(2000);
  EXPECT_TRUE(rep.converged);
  // x-momentum through two planes of cells, upstream and downstream of the disk: the difference of
  // the integral of (u^2 + p) dA is the force on the fluid (symmetry sides carry no x-momentum;
  // viscous stresses on the planes are O(1/Re) and included).
  const auto u = solver.cell_velocities();
  const auto p = solver.cell_pressures();
  auto plane = [&](double x0) {
    double best = 1e9;
    for (const auto& x : xc)
      if (std::abs(x.x() - x0) < std::abs(best - x0)) best = x.x();
    double m = 0.0;
    const double a = 1.0 / (12.0 * 12.0);
    for (std::size_t c = 0; c < xc.size(); ++c)
      if (xc[c].x() == best) m += (u[c].x() * u[c].x() + p[c]) * a;
    return m;
  };
  const double m_in = plane(-0.7), m_out = plane(1.3);
  std::printf("thrust %.6f, momentum flux change %.6f, ratio %.5f\n", thrust, m_out - m_in,
              (m_out - m_in) / thrust);
  EXPECT_NEAR((m_out - m_in) / thrust, 1.0, 0.01);
  // Along the cells next to the axis the flow through a thin disk is smooth: u is continuous
  // across the force-carrying cells (the pressure jumps instead). Without the body force in the
  // Rhie-Chow face flux u jumped by ~0.18 U0 across them; allow a quarter of the far-wake
  // speed-up between neighbouring cells.
  std::vector<std::size_t> axis;
  for (std::size_t c = 0; c < xc.size(); ++c)
    if (std::abs(xc[c].y() - 1.0 / 24.0) < 1e-9 && std::abs(xc[c].z() - 1.0 / 24.0) < 1e-9)
      axis.push_back(c);
  ASSERT_GT(axis.size(), 10U);
  double jump = 0.0;
  for (std::size_t q = 0; q + 1 < axis.size(); ++q) {
    const std::size_t a = axis[q], b = axis[q + 1];
    std::printf("x %.4f u %.4f p %.4f\n", xc[a].x(), u[a].x(), p[a]);
    if (std::abs(xc[a].x()) < 0.5) jump = std::max(jump, std::abs(u[b].x() - u[a].x()));
  }
  const double wake = u[axis.back()].x() - u[axis.front()].x();
  std::printf("largest neighbour jump of u near the disk %.4f, far-wake speed-up %.4f\n", jump,
              wake);
  EXPECT_LT(jump, 0.25 * wake);
}

TEST(RansSolver, RestartEqualsContinuousRun) {
  const auto g = hr::test::flat_plate({});
  hr::Settings s = laminar(1e5);
  s.model = hr::TurbulenceModel::BaldwinLomax;
  hr::Solver a(g, s), b(g, s);
  a.run(60);
  b.run(25);
  const hr::State st = b.state();
  hr::Solver c(g, s);
  c.set_state(st);
  c.run(35);
  const auto ua = a.cell_velocities(), uc = c.cell_velocities();
  for (std::size_t i = 0; i < ua.size(); ++i) ASSERT_EQ(ua[i], uc[i]) << "cell " << i;
  EXPECT_EQ(a.forces().ct, c.forces().ct);
}

TEST(RansSolver, ImplicitSymmetryReachesTheSameSolution) {
  // implicit_symmetry changes only how the symmetry faces' tangential term is iterated, not the
  // discrete equations: both runs converged tightly must agree to the convergence level. The
  // plate grid has symmetry faces on both sides (j) and ahead of the plate (k = 0).
  hr::test::PlateSpec ps;
  ps.n_up = 6;
  ps.n_plate = 30;
  ps.n_normal = 20;
  const auto g = hr::test::flat_plate(ps);
  std::array<hr::RunReport, 2> rep;
  std::array<hr::Forces, 2> f;
  std::array<std::vector<Eigen::Vector3d>, 2> u;
  for (int k = 0; k < 2; ++k) {
    hr::Settings s = laminar(1e5);
    s.residual_drop = 1e-8;
    s.implicit_symmetry = k == 1;
    hr::Solver solver(g, s);
    rep[static_cast<std::size_t>(k)] = solver.run(4000);
    f[static_cast<std::size_t>(k)] = solver.forces();
    const auto v = solver.cell_velocities();
    u[static_cast<std::size_t>(k)].assign(v.begin(), v.end());
  }
  std::printf("lagged: %d iterations, C_F %.10e; implicit: %d iterations, C_F %.10e\n",
              rep[0].iterations, f[0].cf, rep[1].iterations, f[1].cf);
  EXPECT_TRUE(rep[0].converged);
  EXPECT_TRUE(rep[1].converged);
  EXPECT_NEAR(f[1].cf, f[0].cf, 1e-6 * f[0].cf);
  double du = 0.0;
  for (std::size_t c = 0; c < u[0].size(); ++c) du = std::max(du, (u[1][c] - u[0][c]).norm());
  EXPECT_LT(du, 1e-5);
}

TEST(RansSolver, BaldwinLomaxLinesDescribeTheModel) {
  // The diagnostic per wall line on a turbulent plate: one line per wall face, one F peak (an
  // attached boundary layer), the Klebanoff cut-off at y_max / C_Kleb, the inner/outer crossover
  // inside the layer, and nu_t as the solver holds it; bl_peak_fraction leaves a single-peak
  // line alone (the main peak keeps its weight), so the plate's C_F stays (the leading-edge and
  // wake lines may have minor peaks).
  hr::test::PlateSpec ps;
  ps.n_up = 6;
  ps.n_plate = 30;
  ps.n_normal = 30;
  ps.first_z = 1e-5;
  const auto g = hr::test::flat_plate(ps);
  std::array<double, 2> cf{};
  for (int k = 0; k < 2; ++k) {
    hr::Settings s;
    s.reynolds = 1e6;
    s.model = hr::TurbulenceModel::BaldwinLomax;
    s.bl_relaxation = 1.0;
    s.bl_peak_fraction = k == 0 ? 0.0 : 0.3;
    hr::Solver solver(g, s);
    solver.run(150);
    cf[static_cast<std::size_t>(k)] = solver.forces().cf;
    if (k == 1) continue;
    const auto lines = solver.baldwin_lomax_lines();
    std::size_t wall = 0;
    const auto nut = solver.eddy_viscosity();
    for (const auto& L : lines) {
      if (L.wake) continue;
      ++wall;
      if (L.wall_point.x() < 0.2) continue;  // the leading edge is not yet a boundary layer
      EXPECT_EQ(L.candidates, 1) << "x " << L.wall_point.x();
      // Below 1 by the sublayer damping 1 - exp(-y+/A+) of the peak's weight (y+ ~ 100 here).
      EXPECT_GT(L.peak_weight, 0.98);
      EXPECT_NEAR(L.y_kleb, L.y_max / 0.3, 1e-12 * L.y_kleb);
      EXPECT_GT(L.crossover_index, 0);
      EXPECT_LT(L.y_crossover, L.y_kleb);
      EXPECT_GT(L.nut_max, 10.0);  // turbulent: nu_t well above nu
      // The line's largest nu_t is the solver's (relaxation 1: nu_t is the last evaluation;
      // eddy_viscosity() is nu_t on U0 L, so times Rn).
      double nmax = 0.0;
      for (int t = 0; t < 30; ++t)
        nmax = std::max(nmax, nut[L.wall_cell[0] + static_cast<std::size_t>(t) * 36] * 1e6);
      EXPECT_NEAR(nmax, L.nut_max, 0.05 * L.nut_max) << "x " << L.wall_point.x();
    }
    EXPECT_EQ(wall, 30u);
  }
  std::printf("C_F %.10e (bl_peak_fraction 0), %.10e (0.3)\n", cf[0], cf[1]);
  EXPECT_NEAR(cf[1], cf[0], 1e-3 * cf[0]);
}

TEST(RansSolver, SameThreadCountGivesIdenticalResults) {
  const auto g = channel(16);  // 12288 cells: large enough to run in parallel
  for (int threads : {1, 2}) {
    hr::Settings s = laminar(1e3);
    s.threads = threads;
    hr::Solver a(g, s), b(g, s);
    a.run(6);
    b.run(6);
    const auto ua = a.cell_velocities(), ub = b.cell_velocities();
    for (std::size_t i = 0; i < ua.size(); ++i)
      ASSERT_EQ(ua[i], ub[i]) << threads << " threads, cell " << i;
  }
}

TEST(RansSolver, DivergenceIsReportedWithIterationAndCell) {
  const auto g = channel(8);
  hr::Settings s = laminar(1e3);
  hr::Solver solver(g, s);
  // A force density that accelerates the fluid without bound in a closed-off region is not a
  // blow-up the solver can absorb: 1e6 per unit volume against a free stream of 1.
  std::vector<Eigen::Vector3d> f(solver.cell_count(), Eigen::Vector3d::Zero());
  f[solver.cell_count() / 2] = Eigen::Vector3d(0.0, 1e7, 0.0);
  solver.set_body_force(f);
  try {
    solver.run(200);
    FAIL() << "no divergence reported";
  } catch (const hr::DivergenceError& e) {
    std::printf("%s\n", e.what());
    EXPECT_GT(e.iteration(), 0);
    EXPECT_NE(std::string(e.what()).find("iteration"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("cell ("), std::string::npos);
  }
}

TEST(RansSolver, BadInputIsRejected) {
  auto g = hr::test::flat_plate({});
  hr::Settings s = laminar(1e5);
  s.reynolds = -1.0;
  EXPECT_THROW(hr::Solver(g, s), hr::SetupError);
  s.reynolds = 1e5;
  s.max_iterations = -3;
  EXPECT_THROW(hr::Solver(g, s), hr::SetupError);
  s.max_iterations = 10;
  auto folded = g;
  std::swap(folded.point(3, 0, 3), folded.point(3, 0, 4));  // a cell turned inside out
  std::swap(folded.point(3, 1, 3), folded.point(3, 1, 4));
  EXPECT_THROW(hr::Solver(folded, s), hr::SetupError);
  auto untagged = g;
  untagged.tags[0].clear();
  EXPECT_THROW(hr::Solver(untagged, s), std::exception);
  hr::Solver ok(g, s);
  EXPECT_THROW(ok.set_body_force(std::vector<Eigen::Vector3d>(3)), hr::SetupError);
}
