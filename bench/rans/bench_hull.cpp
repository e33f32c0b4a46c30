// A hull grid from `hullopt grid` (.vts with boundary tags): residual and force history every 50
// iterations, wall time, the final C_T, C_F, C_P, 1 + k (on ITTC-57). Usage:
// bench_rans_hull GRID.vts [RN] [sst|bl|laminar] [MAX_ITERATIONS] [RESIDUAL_DROP] [THREADS]
//                 [ALPHA_P] [FREEZE] [MOMENTUM_SWEEPS] [IMPLICIT_SYMMETRY]
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "hullopt/rans/solver.hpp"
#include "hullopt/rans/vts.hpp"

namespace hr = hullopt::rans;

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr,
                 "usage: bench_rans_hull GRID.vts [RN] [sst|bl|laminar] [MAX_IT] [DROP] "
                 "[THREADS] [ALPHA_P] [FREEZE] [SWEEPS] [IMPL_SYM]\n");
    return 2;
  }
  const auto grid = hr::read_grid_vts(argv[1]);
  hr::Settings s;
  s.reynolds = argc > 2 ? std::atof(argv[2]) : 3.11e6;
  const std::string model = argc > 3 ? argv[3] : "sst";
  s.model = model == "bl"        ? hr::TurbulenceModel::BaldwinLomax
            : model == "laminar" ? hr::TurbulenceModel::Laminar
                                 : hr::TurbulenceModel::KOmegaSST;
  const int iterations = argc > 4 ? std::atoi(argv[4]) : 2000;
  if (argc > 5) s.residual_drop = std::atof(argv[5]);
  s.threads = argc > 6 ? std::atoi(argv[6]) : 1;
  if (argc > 7) s.pressure_relaxation = std::atof(argv[7]);
  if (argc > 8) s.eddy_viscosity_freeze = std::atoi(argv[8]);
  if (argc > 9) s.momentum_sweeps = std::atoi(argv[9]);
  if (argc > 10) s.implicit_symmetry = std::atoi(argv[10]) != 0;
  const auto t0 = std::chrono::steady_clock::now();
  hr::Solver solver(grid, s);
  const double setup = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("%zu cells, setup (geometry, wall distance) %.2f s\n", solver.cell_count(), setup);
  hr::RunReport rep;
  int done = 0;
  try {
    while (done < iterations) {
      rep = solver.run(std::min(50, iterations - done));
      done += rep.iterations;
      const auto& h = rep.history.back();
      std::printf("it %5d mass %.2e mom %.2e %.2e %.2e k %.2e w %.2e ct %.5e cf %.5e cp %.5e\n",
                  h.iteration, h.mass, h.momentum[0], h.momentum[1], h.momentum[2], h.turbulence[0],
                  h.turbulence[1], h.ct, h.cf, h.cp);
      std::fflush(stdout);
      if (rep.converged) break;
    }
  } catch (const hr::DivergenceError& e) {
    std::printf("diverged: %s\n", e.what());
    return 1;
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const auto f = solver.forces();
  const double cf0 = 0.075 / std::pow(std::log10(s.reynolds) - 2.0, 2);
  std::printf(
      "%s Rn %.3g: %d iterations, converged %s, %.1f s; C_T %.5e C_F %.5e C_P %.5e C_Y "
      "%.2e 1+k %.4f y+ max %.2f\n",
      model.c_str(), s.reynolds, rep.total_iterations, rep.converged ? "yes" : "no", wall, f.ct,
      f.cf, f.cp, f.total.y(), f.ct / cf0, solver.wall_statistics().yplus_max);
  return 0;
}
