// Wigley double body with Baldwin-Lomax: cells, iterations, wall time, C_T, C_F, 1 + k, 1 - w_n,
// peak memory. Usage: bench_rans_wigley [RN] [THREADS] [MAX_ITERATIONS] [simple|simplec] [ALPHA_U]
// [ALPHA_P] [bl|laminar|sst] [N_GIRTH N_NORMAL]
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "../../tests/rans/grids.hpp"
#include "hullopt/rans/solver.hpp"

namespace hr = hullopt::rans;

int main(int argc, char** argv) {
  const double rn = argc > 1 ? std::atof(argv[1]) : 1e6;
  const int threads = argc > 2 ? std::atoi(argv[2]) : 1;
  const int iterations = argc > 3 ? std::atoi(argv[3]) : 3000;
  const std::string coupling = argc > 4 ? argv[4] : "simple";
  hr::test::WigleySpec ws;
  if (argc > 9) {
    ws.n_girth = std::atoi(argv[8]);
    ws.n_normal = std::atoi(argv[9]);
  }
  hr::Settings s;
  s.reynolds = rn;
  s.model = hr::TurbulenceModel::BaldwinLomax;
  s.threads = threads;
  if (coupling == "simple") {
    s.coupling = hr::Coupling::Simple;
    s.velocity_relaxation = 0.5;
    s.pressure_relaxation = 0.2;
  }
  if (argc > 5) s.velocity_relaxation = std::atof(argv[5]);
  if (argc > 6) s.pressure_relaxation = std::atof(argv[6]);
  if (argc > 7 && std::string(argv[7]) == "laminar") s.model = hr::TurbulenceModel::Laminar;
  if (argc > 7 && std::string(argv[7]) == "sst") s.model = hr::TurbulenceModel::KOmegaSST;
  if (argc > 10) s.convection_blend = std::atof(argv[10]);
  if (argc > 11) s.bounded_convection = std::atoi(argv[11]) != 0;
  if (argc > 13) {
    ws.n_up = std::atoi(argv[12]);
    ws.n_hull = std::atoi(argv[13]);
    ws.n_down = std::atoi(argv[14]);
  }
  if (argc > 15) s.bl_peak_drop = std::atof(argv[15]);
  if (argc > 16) s.eddy_viscosity_relaxation = s.bl_relaxation = std::atof(argv[16]);
  if (argc > 17) s.eddy_viscosity_freeze = std::atoi(argv[17]);
  if (argc > 18) s.implicit_symmetry = std::atoi(argv[18]) != 0;
  const auto g = hr::test::wigley(ws);
  hr::Solver solver(g, s);
  const auto t0 = std::chrono::steady_clock::now();
  hr::RunReport rep;
  try {
    // Chunks of 100 iterations, printing the residuals and C_T as it goes.
    int done = 0;
    while (done < iterations) {
      rep = solver.run(std::min(100, iterations - done));
      done += rep.iterations;
      const auto& h = rep.history.back();
      std::printf("it %5d  mass %.2e  mom %.2e %.2e %.2e  ct %.5e  p-it %d\n", h.iteration, h.mass,
                  h.momentum[0], h.momentum[1], h.momentum[2], h.ct, h.pressure_iterations);
      std::fflush(stdout);
      if (rep.converged) break;
    }
  } catch (const hr::DivergenceError& e) {
    std::printf("diverged: %s\n", e.what());
    return 1;
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const auto f = solver.forces();
  const double cf0 = 0.075 / std::pow(std::log10(rn) - 2.0, 2);
  hr::WakeSpec wk;
  wk.x = 0.9825;
  wk.z = -0.65 * ws.T;
  wk.radius = 0.25 * ws.T;
  wk.hub_radius = 0.2 * wk.radius;
  const auto wake = solver.nominal_wake(wk);
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  const double mb = static_cast<double>(ru.ru_maxrss) / 1024.0;
  std::printf(
      "Wigley double body, Rn %.3g, %s, %d threads: %zu cells, %d iterations (converged %s), %.1f "
      "s, "
      "%.3f s/iteration\n",
      rn, coupling.c_str(), threads, solver.cell_count(), rep.total_iterations,
      rep.converged ? "yes" : "no", wall, wall / std::max(1, rep.total_iterations));
  std::printf("C_T %.5e  C_F %.5e  C_P %.5e  C_Y %.2e  C_F0(ITTC) %.5e  1+k %.4f  1-w_n %.4f\n",
              f.ct, f.cf, f.cp, f.total.y(), cf0, f.ct / cf0, wake.mean_axial);
  std::printf("peak RSS %.1f MB (%.0f MB per million cells)\n", mb,
              mb / (static_cast<double>(solver.cell_count()) * 1e-6));
  return 0;
}
