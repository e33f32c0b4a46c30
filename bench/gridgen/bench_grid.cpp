// Grid generation per level on the generated V and U parents (and optionally one design of the
// Table III box): quality figures of the gate and the time it took.
//   bench_grid [coarse|medium|fine|all] [v|u|both|box] [T dCp dLp]
// `box`: the 4 x 3 x 3 factorial over Table III (T in {0, 1/3, 2/3, 1}, dCp, dLp in {-1, 0, 1}).
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <string>
#include <vector>

#include "hullopt/grid/hull_grid.hpp"
#include "hullopt/nurbs/generate.hpp"
#include "hullopt/nurbs/modify_hull.hpp"

using namespace hullopt;

namespace {

double cpu_s() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

nurbs::HullSurface tanker(double stern) {
  nurbs::TankerParameters p;
  p.stern = stern;
  return nurbs::generate_tanker(p);
}

}  // namespace

int main(int argc, char** argv) {
  const std::string level = argc > 1 ? argv[1] : "all";
  const std::string which = argc > 2 ? argv[2] : "both";
  std::vector<std::pair<std::string, grid::GridLevel>> levels;
  if (level == "coarse" || level == "all") levels.emplace_back("coarse", grid::GridLevel::Coarse);
  if (level == "medium" || level == "all") levels.emplace_back("medium", grid::GridLevel::Medium);
  if (level == "fine" || level == "all") levels.emplace_back("fine", grid::GridLevel::Fine);
  const nurbs::HullSurface v = tanker(0.0), u = tanker(1.0);
  std::vector<std::pair<std::string, nurbs::HullSurface>> hulls;
  if (argc > 5) {
    const nurbs::Design d{std::atof(argv[3]), std::atof(argv[4]), std::atof(argv[5])};
    hulls.emplace_back("design T " + std::string(argv[3]) + " dCp " + argv[4] + " dLp " + argv[5],
                       nurbs::modify({&v, &u}, d));
  } else if (which == "box") {
    for (double t : {0.0, 1.0 / 3.0, 2.0 / 3.0, 1.0})
      for (double dcp : {-1.0, 0.0, 1.0})
        for (double dlp : {-1.0, 0.0, 1.0}) {
          char name[64];
          std::snprintf(name, sizeof name, "design T %.2f dCp %+.0f dLp %+.0f", t, dcp, dlp);
          hulls.emplace_back(name, nurbs::modify({&v, &u}, {t, dcp, dlp}));
        }
  } else {
    if (which != "u") hulls.emplace_back("V parent", v);
    if (which != "v") hulls.emplace_back("U parent", u);
  }
  int failed = 0;
  for (const auto& [lname, lv] : levels)
    for (const auto& [hname, hull] : hulls) {
      grid::GridSettings st;
      st.cells = grid::cell_counts(lv);
      const double c0 = cpu_s();
      const auto w0 = std::chrono::steady_clock::now();
      const auto out = grid::build_hull_grid_unchecked(hull, st);
      const double wall =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
      const auto& r = out.report;
      std::printf(
          "%-7s %-28s %7zu cells  %s  min J %.4f  wall angle max %.2f mean %.3f deg  expansion "
          "%.3f  neg %zu folded %zu  pyramids %zu (min ratio %.3f) non-orth max %.1f deg  first "
          "layer x%.2f at %zu points  cpu %.2f s wall %.2f s\n",
          lname.c_str(), hname.c_str(), r.cells, r.passed ? "PASS" : "FAIL", r.min_jacobian,
          r.max_wall_angle_deg, r.mean_wall_angle_deg, r.max_expansion_ratio, r.negative_cells,
          r.folded_faces, r.negative_pyramids, r.min_pyramid_ratio, r.max_non_orthogonality_deg,
          r.max_first_layer_factor, r.thickened_wall_points, cpu_s() - c0, wall);
      if (!r.passed) {
        ++failed;
        for (const auto& f : r.failures) std::printf("    %s\n", f.c_str());
        std::printf("    max expansion at %s\n", r.max_expansion_at.c_str());
      }
    }
  std::printf("%d of %zu grids failed the gate\n", failed, levels.size() * hulls.size());
  return failed == 0 ? 0 : 1;
}
