// Robustness of the grid generator over the design box of the paper's Table III (0 <= T <= 1,
// -1 <= dCp, dLp <= 1; blend then Lackenby shift of the afterbody by nurbs::modify): every design
// that the nurbs layer can build must get a coarse grid (and, built with
// HULLOPT_DESIGN_BOX_MEDIUM, a medium grid: the paper's optimization grid) through the quality
// gate with the default set-up (no per-design tuning).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "hullopt/grid/hull_grid.hpp"
#include "hullopt/nurbs/generate.hpp"
#include "hullopt/nurbs/modify_hull.hpp"

using namespace hullopt;

namespace {

const nurbs::HullSurface& parent(bool u) {
  static const nurbs::HullSurface v_hull = [] {
    nurbs::TankerParameters p;
    p.stern = 0.0;
    return nurbs::generate_tanker(p);
  }();
  static const nurbs::HullSurface u_hull = [] {
    nurbs::TankerParameters p;
    p.stern = 1.0;
    return nurbs::generate_tanker(p);
  }();
  return u ? u_hull : v_hull;
}

// Grids every design; returns how many were built (designs the nurbs layer rejects are skipped).
int grid_designs(const std::vector<nurbs::Design>& designs) {
  grid::GridSettings settings;
#ifdef HULLOPT_DESIGN_BOX_MEDIUM
  settings.cells = grid::cell_counts(grid::GridLevel::Medium);
#else
  settings.cells = grid::cell_counts(grid::GridLevel::Coarse);
#endif
  const nurbs::Parents parents{&parent(false), &parent(true)};
#if defined(HULLOPT_DESIGN_BOX_FULL) || defined(HULLOPT_DESIGN_BOX_MEDIUM)
  const grid::CapLayout reference = grid::cap_layout(parent(false), settings);
#endif
  int built = 0;
  for (const auto& d : designs) {
    const std::string name = "T " + std::to_string(d.t) + " dCp " + std::to_string(d.dcp) +
                             " dLp " + std::to_string(d.dlp);
    SCOPED_TRACE(name);
    nurbs::HullSurface hull;
    try {
      hull = nurbs::modify(parents, d);
    } catch (const std::exception& e) {
      ADD_FAILURE() << "design not buildable by nurbs::modify: " << e.what();
      continue;
    }
    try {
      const auto out = grid::generate_hull_grid(hull, settings);
      EXPECT_TRUE(out.report.passed);
      EXPECT_GT(out.report.min_jacobian, 0.0);
      EXPECT_LE(out.report.max_expansion_ratio, settings.limits.max_expansion_ratio);
      ++built;
#ifdef HULLOPT_DESIGN_BOX_POISSON
      // The Poisson step against the default Laplace one on the same design: it must pass the
      // gate with no worse wall angles and expansion; min Jacobians are printed (the wall
      // control turns the first k edge onto the discrete normal, which moves the wall cells'
      // corner Jacobians by ~1e-5).
      grid::GridSettings ps = settings;
      ps.elliptic = grid::EllipticMethod::Poisson;
      const auto po = grid::generate_hull_grid(hull, ps);
      const auto& a = out.report;
      const auto& b = po.report;
      EXPECT_TRUE(b.passed);
      EXPECT_LE(b.max_wall_angle_deg, a.max_wall_angle_deg);
      EXPECT_LE(b.mean_wall_angle_deg, a.mean_wall_angle_deg);
      EXPECT_LE(b.max_expansion_ratio, a.max_expansion_ratio * (1.0 + 1e-9));
      EXPECT_GT(b.min_jacobian, a.min_jacobian - 1e-4);
      std::printf(
          "%s: laplace | poisson: wall max %.4f | %.2e deg, mean %.5f | %.2e deg, max expansion "
          "%.5f | %.5f, min Jacobian %.6f | %.6f\n",
          name.c_str(), a.max_wall_angle_deg, b.max_wall_angle_deg, a.mean_wall_angle_deg,
          b.mean_wall_angle_deg, a.max_expansion_ratio, b.max_expansion_ratio, a.min_jacobian,
          b.min_jacobian);
#endif
    } catch (const std::exception& e) {
      ADD_FAILURE() << e.what();
    }
#if defined(HULLOPT_DESIGN_BOX_FULL) || defined(HULLOPT_DESIGN_BOX_MEDIUM)
    // As a study grids it: with the reference (V) parent's cap layout.
    try {
      grid::GridSettings study = settings;
      study.cap_layout = reference;
      const auto out = grid::generate_hull_grid(hull, study);
      EXPECT_TRUE(out.report.passed) << "with the V parent's cap layout";
      if (!(out.cap_layout == reference))  // a prescribed cap length that fails falls back
        std::printf("%s: the V parent's stern cap length %.3f Lpp does not fit, %.3f used\n",
                    name.c_str(), reference.stern_length, out.cap_layout.stern_length);
    } catch (const std::exception& e) {
      ADD_FAILURE() << "with the V parent's cap layout: " << e.what();
    }
#endif
  }
  return built;
}

}  // namespace

#if defined(HULLOPT_DESIGN_BOX_FULL) || defined(HULLOPT_DESIGN_BOX_MEDIUM)
TEST(DesignBox, FullFactorialOverTableThreePassesTheGate) {
  // 4 x 3 x 3 = 36 designs: T at the parents and two blends, dCp and dLp at both bounds and 0.
  std::vector<nurbs::Design> designs;
  for (double t : {0.0, 1.0 / 3.0, 2.0 / 3.0, 1.0})
    for (double dcp : {-1.0, 0.0, 1.0})
      for (double dlp : {-1.0, 0.0, 1.0}) designs.push_back({t, dcp, dlp});
  EXPECT_EQ(grid_designs(designs), static_cast<int>(designs.size()));
}
#else
TEST(DesignBox, CornersAndCentrePassTheGate) {
  // Six designs: opposite corners of the box, the centre and two mixed-sign points.
  const std::vector<nurbs::Design> designs = {{0.0, -1.0, -1.0}, {1.0, 1.0, 1.0}, {0.0, 1.0, -1.0},
                                              {1.0, -1.0, 1.0},  {0.5, 0.0, 0.0}, {0.5, 1.0, -1.0}};
  EXPECT_EQ(grid_designs(designs), static_cast<int>(designs.size()));
}
#endif

#if defined(HULLOPT_DESIGN_BOX_FULL)
// A design study grids every design with its reference parent's cap layout
// (GridSettings::cap_layout, app/src/study/pipeline.cpp), so that the grids of neighbouring
// designs share one topology: a station keeps its index and moves by a fraction of the station
// spacing when T moves by a fraction of its range. Left to itself the generator takes the
// shortest stern cap that works on each hull — on these parents 0.065 Lpp from the pole, on
// blends with T 0.25–0.57 0.05 — and rounds each hull's cap share to whole stations (11 or 9
// stern-cap cells), so between T 0.2 and 0.35 the stern stations jump (docs/grid.md), and the
// towed wake at the propeller with them (docs/rans.md).
TEST(DesignBox, OneTopologyPerStudyMovesStationsContinuously) {
  const nurbs::Parents parents{&parent(false), &parent(true)};
  grid::GridSettings settings;
  settings.cells = grid::cell_counts(grid::GridLevel::Coarse);
  const double lpp = parent(false).lpp, diameter = 9.86 / 320.0 * lpp;
  settings.propeller = grid::PropellerDisk{0.98 * lpp, -parent(false).draft + 0.6 * diameter,
                                           diameter, 0.167 * diameter};
  // The largest move of any wall point between two designs, in units of its i spacing.
  auto largest_move = [](const grid::StructuredGrid& a, const grid::StructuredGrid& b) {
    double worst = 0.0;
    for (int j = 0; j < a.nj; ++j)
      for (int i = 1; i + 1 < a.ni; ++i) {
        const double spacing = std::min((a.point(i + 1, j, 0) - a.point(i, j, 0)).norm(),
                                        (a.point(i, j, 0) - a.point(i - 1, j, 0)).norm());
        if (spacing > 1e-9 * a.lpp)
          worst = std::max(worst, (a.point(i, j, 0) - b.point(i, j, 0)).norm() / spacing);
      }
    return worst;
  };
  const grid::CapLayout reference = grid::cap_layout(parent(false), settings);
  auto grid_at = [&](double t, bool one_topology) {
    grid::GridSettings s = settings;
    if (one_topology) s.cap_layout = reference;
    return grid::generate_hull_grid(nurbs::modify(parents, {t, 0.0, 0.0}), s);
  };
  // The reference parent's own grid is the generator's.
  const auto v_auto = grid_at(0.0, false), v_pinned = grid_at(0.0, true);
  EXPECT_EQ(v_auto.cap_layout, reference);
  EXPECT_EQ(v_auto.grid.points, v_pinned.grid.points);

  // Steps of 0.05 in T: across the generator's switch (0.2 -> 0.25) and away from it.
  for (const auto& [t0, t1] :
       std::vector<std::pair<double, double>>{{0.2, 0.25}, {0.5, 0.55}, {0.95, 1.0}}) {
    SCOPED_TRACE("T " + std::to_string(t0) + " -> " + std::to_string(t1));
    const auto a0 = grid_at(t0, false), a1 = grid_at(t1, false);
    const auto p0 = grid_at(t0, true), p1 = grid_at(t1, true);
    EXPECT_EQ(p0.cap_layout, reference);
    EXPECT_EQ(p1.cap_layout, reference);
    EXPECT_TRUE(p0.report.passed);
    EXPECT_TRUE(p1.report.passed);
    const double move_auto = largest_move(a0.grid, a1.grid);
    const double move_pinned = largest_move(p0.grid, p1.grid);
    std::printf(
        "T %.2f -> %.2f: largest wall-point move %.3f station spacings with each hull's "
        "own cap layout (stern %d -> %d cells, %.3f -> %.3f Lpp), %.3f with the V "
        "parent's (%d, %d cells; %.3f, %.3f Lpp)\n",
        t0, t1, move_auto, a0.cap_layout.stern_cells, a1.cap_layout.stern_cells,
        a0.cap_layout.stern_length, a1.cap_layout.stern_length, move_pinned, reference.bow_cells,
        reference.stern_cells, reference.bow_length, reference.stern_length);
    EXPECT_LT(move_pinned, 0.25);
  }
}
#endif
