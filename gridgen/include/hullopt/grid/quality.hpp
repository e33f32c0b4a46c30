#pragma once
// Quality gate of a structured grid: positive cells (polar wedges included), wall orthogonality,
// expansion ratios, folded wall faces.

#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "hullopt/grid/structured_grid.hpp"

namespace hullopt::grid {

struct QualityLimits {
  double min_jacobian = 0.0;         ///< every cell's min scaled corner Jacobian must exceed this
  double max_wall_angle_deg = 15.0;  ///< deviation of the first k edge from the wall normal
  double max_expansion_ratio = 4.0;  ///< ratio of neighbouring edge lengths along a grid line
};

struct QualityReport {
  std::size_t cells = 0;
  double min_jacobian = 0.0;  ///< min over cells of the scaled corner Jacobian (-1..1)
  double min_volume = 0.0;    ///< smallest cell volume (m^3)
  double max_wall_angle_deg = 0.0, mean_wall_angle_deg = 0.0;
  double max_expansion_ratio = 0.0;
  std::string max_expansion_at;    ///< where the largest ratio is
  double first_cell_height = 0.0;  ///< mean wall distance of the first k point (m)
  std::size_t negative_cells = 0, folded_faces = 0, polar_cells = 0;
  std::size_t propeller_disk_cells = 0;
  bool passed = false;
  std::vector<std::string> failures;  ///< which cells and why (first few of each kind)
};

/// Measures the grid. Wall faces are those tagged Boundary::Wall on side KMin.
QualityReport assess_quality(const StructuredGrid& grid, const QualityLimits& limits = {});

/// Throws GridError with the report's failures unless it passed.
void require_passed(const QualityReport& report);

nlohmann::json to_json(const QualityReport& report);

/// Signed volume of cell (i, j, k) from 24 tetrahedra about its face and cell centres (exact for
/// trilinear cells with planar faces; zero-area polar faces contribute nothing). Positive for a
/// cell whose (i, j, k) edges are right-handed; multiply by handedness(grid) for the geometric
/// volume. The hull O-O grid (i aft, j port -> starboard, k outward) is left-handed: -1.
double cell_volume(const StructuredGrid& grid, int i, int j, int k);
/// +1 or -1: the sign of the summed cell volumes (the grid's index orientation).
int handedness(const StructuredGrid& grid);

}  // namespace hullopt::grid
