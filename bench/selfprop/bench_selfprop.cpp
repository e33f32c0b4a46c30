// Self-propulsion of a generated tanker parent (V or U stern) at model scale: grid, towed RANS,
// self-propulsion loop; prints the ship point and the cost (iterations and wall time of the towed
// and the self-propelled parts). Usage: bench_selfprop [stern 0..1] [cells] [towed its]
// [its/update]
#include <fmt/format.h>

#include <chrono>
#include <cstdlib>
#include <iostream>

#include "hullopt/grid/hull_grid.hpp"
#include "hullopt/nurbs/generate.hpp"
#include "hullopt/rans/solver.hpp"
#include "hullopt/selfprop/rans_flow.hpp"
#include "hullopt/selfprop/result_io.hpp"
#include "hullopt/selfprop/self_propulsion.hpp"

namespace sp = hullopt::selfprop;

int main(int argc, char** argv) {
  const double stern = argc > 1 ? std::atof(argv[1]) : 0.0;
  const long cells = argc > 2 ? std::atol(argv[2]) : 30000;
  const int towed = argc > 3 ? std::atoi(argv[3]) : 400;
  const int per_update = argc > 4 ? std::atoi(argv[4]) : 50;
  const int max_updates = argc > 5 ? std::atoi(argv[5]) : 20;
  const double rn = 3.11e6;  // the paper's tanker point (Table III)

  hullopt::nurbs::TankerParameters tp;
  tp.stern = stern;
  const hullopt::nurbs::HullSurface hull = hullopt::nurbs::generate_tanker(tp);
  const sp::Propeller prop = sp::default_tanker_propeller(hull.lpp, hull.draft);
  hullopt::grid::GridSettings gs;
  gs.cells = hullopt::grid::cell_counts(cells);
  gs.reynolds = rn;
  gs.propeller = hullopt::grid::PropellerDisk{prop.geometry.centre.x(), prop.geometry.centre.z(),
                                              prop.geometry.diameter,
                                              prop.geometry.diameter * prop.geometry.hub_ratio};
  using clock = std::chrono::steady_clock;
  auto t0 = clock::now();
  const auto hg = hullopt::grid::generate_hull_grid(hull, gs);
  const double t_grid = std::chrono::duration<double>(clock::now() - t0).count();

  hullopt::rans::Settings rs;
  rs.reynolds = rn;
  rs.model = hullopt::rans::TurbulenceModel::BaldwinLomax;
  hullopt::rans::Solver solver(hg.grid, rs);
  sp::RansFlow flow(solver, hg.grid);
  sp::Conditions c;
  c.reynolds = rn;
  c.scale_ratio = 320.0 / hull.lpp;  // a 320 m ship
  sp::Settings ss;
  ss.towed_iterations = towed;
  ss.iterations_per_update = per_update;
  ss.max_updates = max_updates;
  double t_towed = 0.0;
  t0 = clock::now();
  auto last = t0;
  const sp::SelfPropulsionResult r =
      sp::run_self_propulsion(flow, prop, c, ss, [&](const std::string& m) {
        const auto now = clock::now();
        if (m.rfind("towed:", 0) == 0) t_towed = std::chrono::duration<double>(now - t0).count();
        std::cerr << fmt::format("[{:7.1f} s] {}\n",
                                 std::chrono::duration<double>(now - t0).count(), m);
        last = now;
      });
  const double t_total = std::chrono::duration<double>(clock::now() - t0).count();
  fmt::print("tanker stern {:.2f}, grid {} cells ({:.1f} s), Rn {:.3g}\n", stern,
             hg.grid.cell_count(), t_grid, rn);
  fmt::print(
      "towed: {} iterations (converged {}), {:.1f} s; self-propelled: {} iterations, {} updates, "
      "{:.1f} s (converged {})\n",
      r.towed_iterations, r.towed_converged, t_towed, r.sp_iterations, r.updates, t_total - t_towed,
      r.converged);
  fmt::print("{}\n", sp::to_json(r).dump(2));
  return 0;
}
