// The fine level (113 x 68 x 74 cells), the third grid of the grid-convergence study (`hullopt
// verify`), through the whole quality gate on the generated V and U parents. Before the marching
// reach grew with the girth cells (docs/grid.md, "Fine level") the lines off the bow's concave
// neck crossed at k 43 (V 774 failing cells, U 918) and the stern pole had a j expansion of 4.4.
#include <gtest/gtest.h>

#include "hullopt/grid/hull_grid.hpp"
#include "hullopt/nurbs/generate.hpp"

using namespace hullopt;

namespace {

class FineParents : public ::testing::TestWithParam<double> {};

TEST_P(FineParents, FineGridPassesTheWholeGate) {
  nurbs::TankerParameters p;
  p.stern = GetParam();
  const auto hull = nurbs::generate_tanker(p);
  grid::GridSettings st;
  st.cells = grid::cell_counts(grid::GridLevel::Fine);
  const auto out = grid::build_hull_grid_unchecked(hull, st);
  const auto& r = out.report;
  for (const auto& f : r.failures) ADD_FAILURE() << f;
  EXPECT_TRUE(r.passed);
  EXPECT_TRUE(r.fv_passed);
  EXPECT_EQ(r.negative_cells, 0u);
  EXPECT_EQ(r.negative_pyramids, 0u);
  EXPECT_EQ(r.folded_faces, 0u);
  EXPECT_GT(r.min_jacobian, 0.0);
  EXPECT_LE(r.max_wall_angle_deg, 15.0);
  EXPECT_LE(r.max_expansion_ratio, 4.0);
  EXPECT_EQ(out.grid.cell_count(), static_cast<std::size_t>(st.cells.total()));
  EXPECT_NO_THROW(grid::require_passed(r));
}

INSTANTIATE_TEST_SUITE_P(VAndU, FineParents, ::testing::Values(0.0, 1.0));

}  // namespace
