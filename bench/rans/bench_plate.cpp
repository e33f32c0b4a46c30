// Turbulent flat plate (SST or Baldwin-Lomax): C_F against Schoenherr, local c_f against the local
// Schoenherr value, and the boundary-layer profile at x = 0.8 in wall units against the log law,
// with k, omega and nu_t in log-layer units (k sqrt(beta*)/u_tau^2, omega kappa sqrt(beta*)
// y/u_tau, nu_t/(kappa u_tau y)), all 1 in the equilibrium log layer. Usage: bench_rans_plate [RN]
// [sst|bl] [N_PLATE] [N_NORMAL] [FIRST_Z] [HEIGHT] [MAX_ITERATIONS]
//        [PROFILE_X] [SST_TU] [SST_VISCOSITY_RATIO]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "../../tests/rans/grids.hpp"
#include "hullopt/rans/solver.hpp"

namespace hr = hullopt::rans;

namespace {

double schoenherr_local(double rx) {
  const double h = 1e-3 * rx;
  return ((rx + h) * hr::test::schoenherr(rx + h) - (rx - h) * hr::test::schoenherr(rx - h)) /
         (2.0 * h);
}

}  // namespace

int main(int argc, char** argv) {
  const double re = argc > 1 ? std::atof(argv[1]) : 3.11e6;
  const std::string model = argc > 2 ? argv[2] : "sst";
  hr::test::PlateSpec ps;
  ps.n_plate = argc > 3 ? std::atoi(argv[3]) : 60;
  ps.n_normal = argc > 4 ? std::atoi(argv[4]) : 60;
  ps.first_z = argc > 5 ? std::atof(argv[5]) : 2e-6 * 3.11e6 / re;
  ps.height = argc > 6 ? std::atof(argv[6]) : 0.08;
  ps.first_x = 1e-3;
  const int iterations = argc > 7 ? std::atoi(argv[7]) : 4000;
  const double xp = argc > 8 ? std::atof(argv[8]) : 0.8;
  hr::Settings s;
  s.reynolds = re;
  s.model = model == "bl" ? hr::TurbulenceModel::BaldwinLomax : hr::TurbulenceModel::KOmegaSST;
  if (argc > 9) s.sst_freestream_intensity = std::atof(argv[9]);
  if (argc > 10) s.sst_freestream_viscosity_ratio = std::atof(argv[10]);
  hr::Solver solver(hr::test::flat_plate(ps), s);
  const auto t0 = std::chrono::steady_clock::now();
  const auto rep = solver.run(iterations);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const auto f = solver.forces();
  const double cs = hr::test::schoenherr(re);
  const auto& h = rep.history.back();
  std::printf(
      "Rn %.3g %s %zu cells: %d iterations converged %d (mass %.1e mom %.1e k %.1e omega %.1e) "
      "%.1f s\n",
      re, model.c_str(), solver.cell_count(), rep.iterations, rep.converged, h.mass, h.momentum[0],
      h.turbulence[0], h.turbulence[1], wall);
  std::printf("C_F %.5e Schoenherr %.5e ratio %.4f y+ max %.2f\n", f.cf, cs, f.cf / cs,
              solver.wall_statistics().yplus_max);

  const auto xc = solver.cell_centres();
  const auto u = solver.cell_velocities();
  auto column = [&](double x0) {
    double xb = 1e9;
    for (const auto& x : xc)
      if (std::abs(x.x() - x0) < std::abs(xb - x0)) xb = x.x();
    std::vector<std::size_t> out;
    for (std::size_t c = 0; c < xc.size(); ++c)
      if (xc[c].x() == xb) out.push_back(c);
    std::sort(out.begin(), out.end(),
              [&](std::size_t a, std::size_t b) { return xc[a].z() < xc[b].z(); });
    return out;
  };
  for (double x0 : {0.1, 0.33, 0.6, 0.8, 0.95}) {
    const auto col = column(x0);
    const double x = xc[col[0]].x();
    const double cf = 2.0 * u[col[0]].x() / xc[col[0]].z() / re;
    std::printf("  Rx %.3e c_f %.4e Schoenherr local %.4e ratio %.4f\n", re * x, cf,
                schoenherr_local(re * x), cf / schoenherr_local(re * x));
  }
  const auto col = column(xp);
  const double utau = std::sqrt(u[col[0]].x() / xc[col[0]].z() / re);
  const auto k = solver.turbulent_kinetic_energy();
  const auto w = solver.specific_dissipation();
  const auto nut = solver.eddy_viscosity();
  const double kappa = 0.41, sb = 0.3;
  std::printf("profile at x = %.4f, u_tau %.5f\n", xc[col[0]].x(), utau);
  std::printf("      y+      u+  loglaw   err%%    k*      w*     nut*\n");
  for (std::size_t c : col) {
    const double y = xc[c].z(), yp = y * utau * re;
    if (yp > 3000.0) break;
    const double up = u[c].x() / utau, ll = std::log(yp) / kappa + 5.0;
    const double ks = k.empty() ? 0.0 : k[c] * sb / (utau * utau);
    const double ws = w.empty() ? 0.0 : w[c] * kappa * sb * y / utau;
    const double ns = nut[c] / (kappa * utau * y);
    std::printf("%8.2f %7.3f %7.3f %6.2f %7.3f %7.3f %7.3f\n", yp, up, ll, 100.0 * (up - ll) / ll,
                ks, ws, ns);
  }
  return 0;
}
