// Baldwin-Lomax's outer-layer scales per wall line on a hull grid (docs/rans.md, "BL wake along
// T"): runs the towed flow like the study's towed stage, prints C_T, C_F, C_P and the nominal wake
// 1 - w_n over the propeller disk, and writes one CSV row per wall line aft of x/Lpp XMIN (F_max
// location, F_max, F_wake, Klebanoff cut-off, inner/outer crossover). Usage:
// bench_rans_bl_lines GRID.vts LINES.csv WAKE_X WAKE_Z WAKE_R WAKE_HUB [key=value ...]
//   WAKE_*: disk centre x, z, radius, hub radius [m]; keys: rn, iterations, xmin, threads, model
//   (bl|sst), peak_drop, peak_band, peak_fraction, search_fraction, max_distance, relaxation,
//   implicit_symmetry, profile=I:J (print F(y) of the wall line from cell (I, J, 0); repeatable).
#include <cstdio>
#include <cstdlib>
#include <string>
#include <utility>
#include <vector>

#include "hullopt/rans/solver.hpp"
#include "hullopt/rans/vts.hpp"

namespace hr = hullopt::rans;

int main(int argc, char** argv) {
  if (argc < 7) {
    std::fprintf(stderr,
                 "usage: bench_rans_bl_lines GRID.vts LINES.csv WAKE_X WAKE_Z WAKE_R WAKE_HUB "
                 "[key=value ...]\n");
    return 2;
  }
  const auto grid = hr::read_grid_vts(argv[1]);
  hr::Settings s;
  s.reynolds = 3.11e6;
  s.threads = 1;
  int iterations = 800;
  double xmin = 0.9;
  std::vector<std::pair<int, int>> profiles;
  hr::WakeSpec ws;
  ws.x = std::atof(argv[3]);
  ws.z = std::atof(argv[4]);
  ws.radius = std::atof(argv[5]);
  ws.hub_radius = std::atof(argv[6]);
  for (int a = 7; a < argc; ++a) {
    const std::string arg = argv[a];
    const auto eq = arg.find('=');
    if (eq == std::string::npos) {
      std::fprintf(stderr, "argument %s: give key=value\n", argv[a]);
      return 2;
    }
    const std::string key = arg.substr(0, eq);
    const double v = std::atof(arg.c_str() + eq + 1);
    if (key == "rn") {
      s.reynolds = v;
    } else if (key == "iterations") {
      iterations = static_cast<int>(v);
    } else if (key == "xmin") {
      xmin = v;
    } else if (key == "threads") {
      s.threads = static_cast<int>(v);
    } else if (key == "model") {
      s.model = arg.substr(eq + 1) == "sst" ? hr::TurbulenceModel::KOmegaSST
                                            : hr::TurbulenceModel::BaldwinLomax;
    } else if (key == "peak_drop") {
      s.bl_peak_drop = v;
    } else if (key == "peak_fraction") {
      s.bl_peak_fraction = v;
    } else if (key == "peak_band") {
      s.bl_peak_band = v;
    } else if (key == "search_fraction") {
      s.bl_search_fraction = v;
    } else if (key == "max_distance") {
      s.bl_max_distance = v;
    } else if (key == "relaxation") {
      s.bl_relaxation = v;
    } else if (key == "profile") {
      const std::string v2 = arg.substr(eq + 1);
      const auto colon = v2.find(':');
      profiles.emplace_back(std::atoi(v2.c_str()), std::atoi(v2.c_str() + colon + 1));
    } else if (key == "implicit_symmetry") {
      s.implicit_symmetry = v != 0.0;
    } else {
      std::fprintf(stderr, "unknown key %s\n", key.c_str());
      return 2;
    }
  }
  hr::Solver solver(grid, s);
  // In chunks of 100 like the study's towed stage (the stop criterion is checked per call).
  hr::RunReport rep;
  int done = 0;
  while (done < iterations) {
    rep = solver.run(std::min(100, iterations - done));
    done += std::max(1, rep.iterations);
    if (rep.converged) break;
  }
  const auto f = solver.forces();
  const auto wake = solver.nominal_wake(ws);
  std::printf("%d iterations, converged %s: C_T %.5e C_F %.5e C_P %.5e 1-w_n %.5f\n",
              rep.total_iterations, rep.converged ? "yes" : "no", f.ct, f.cf, f.cp,
              wake.mean_axial);
  std::FILE* out = std::fopen(argv[2], "w");
  if (out == nullptr) {
    std::fprintf(stderr, "cannot write %s\n", argv[2]);
    return 1;
  }
  std::fprintf(out,
               "i,j,k,dir,wake,x,y,z,yplus1,candidates,peak_index,peak_weight,y_max,f_max,f_wake,"
               "y_kleb,crossover_index,y_crossover,nut_crossover,nut_max\n");
  for (const auto& L : solver.baldwin_lomax_lines()) {
    for (const auto& [pi, pj] : profiles)
      if (!L.wake && L.wall_cell[0] == pi && L.wall_cell[1] == pj) {
        std::printf("profile i %d j %d (y_max %.4g, peak %d, weight %.3f):", pi, pj, L.y_max,
                    L.peak_index, L.peak_weight);
        for (std::size_t t = 0; t < L.y.size(); ++t) std::printf(" %.4g:%.4g", L.y[t], L.f[t]);
        std::printf("\n");
      }
    if (L.wall_point.x() < xmin) continue;
    std::fprintf(
        out,
        "%d,%d,%d,%d,%d,%.6f,%.6f,%.6f,%.4g,%d,%d,%.4f,%.6g,%.6g,%.6g,%.6g,%d,%.6g,%.6g,%.6g\n",
        L.wall_cell[0], L.wall_cell[1], L.wall_cell[2], L.direction, L.wake ? 1 : 0,
        L.wall_point.x(), L.wall_point.y(), L.wall_point.z(), L.yplus1, L.candidates, L.peak_index,
        L.peak_weight, L.y_max, L.f_max, L.f_wake, L.y_kleb, L.crossover_index, L.y_crossover,
        L.nut_crossover, L.nut_max);
  }
  std::fclose(out);
  return 0;
}
