#pragma once
// Quality gate of a structured grid: positive cells (polar wedges included), wall orthogonality,
// expansion ratios, folded wall faces.

#include <array>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "hullopt/grid/structured_grid.hpp"

namespace hullopt::grid {

struct QualityLimits {
  double min_jacobian = 0.0;  ///< every cell's min scaled corner Jacobian must exceed this
  /// Deviation of the first k edge from the wall normal; on the waterline rows (symmetry rows in
  /// z = 0) from the wall normal projected into z = 0, as their grid lines must stay in z = 0.
  double max_wall_angle_deg = 15.0;
  double max_expansion_ratio = 4.0;  ///< ratio of neighbouring edge lengths along a grid line
  /// Finite-volume limit: the angle between an internal face's area vector and the line joining
  /// the two cell centres must stay below this (90: the centres on the wrong sides of the face).
  double max_non_orthogonality_deg = 90.0;
  /// A face is folded when one of its fan triangles (about the point average, as checkMesh
  /// builds the face) faces this far or further from the face's area vector: at 90 the face
  /// turns back over itself. Part of `passed` always (hullopt's own solver diverged in such a
  /// region of a grid that passed the rest of the gate: KVLCC2 medium, docs/grid.md).
  double max_face_warp_deg = 90.0;
  /// Whether the finite-volume check (face pyramids, non-orthogonality) is part of `passed`.
  /// On by default: the generated coarse and medium grids pass it (the generator thickens the
  /// first layers where a twisted wall quad would fail it, docs/grid.md); `hullopt grid
  /// --no-fv-gate` turns it off (for grids only hullopt's own solver reads, which works on the
  /// hexahedra the rest of the gate checks).
  bool face_pyramids_in_gate = true;
};

struct QualityReport {
  std::size_t cells = 0;
  double min_jacobian = 0.0;  ///< min over cells of the scaled corner Jacobian (-1..1)
  double min_volume = 0.0;    ///< smallest cell volume (m^3)
  /// First k edge vs the wall normal, gated: the waterline rows (wall points of a symmetry row in
  /// z = 0) against the normal projected into z = 0, every other wall point against the normal.
  double max_wall_angle_deg = 0.0, mean_wall_angle_deg = 0.0;
  /// The same against the wall normal itself everywhere (waterline rows included), not gated:
  /// where the hull meets the waterplane at an angle, no line in z = 0 can get below it.
  double max_wall_angle_raw_deg = 0.0, mean_wall_angle_raw_deg = 0.0;
  double max_expansion_ratio = 0.0;
  std::string max_expansion_at;    ///< where the largest ratio is
  double first_cell_height = 0.0;  ///< mean wall distance of the first k point (m)
  std::size_t negative_cells = 0, folded_faces = 0, polar_cells = 0;
  std::size_t propeller_disk_cells = 0;
  /// Set by the hull grid generator: the largest local first-cell height over the target one
  /// (1: none thickened) and the wall points whose first layers were thickened so that the
  /// finite-volume check passes there (the local y+ is that factor times the target).
  double max_first_layer_factor = 1.0;
  std::size_t thickened_wall_points = 0;
  // Finite-volume validity as OpenFOAM's checkMesh measures it on the polyhedral cells (polar
  // points merged, zero-area faces dropped): face centres and area vectors from the triangle fan
  // about the point average, cell centres from the face-pyramid decomposition. A face pyramid
  // (face centre to the centre of a cell it bounds) must have positive volume on both sides.
  /// Faces with a non-positive pyramid on either side (or non-orthogonality at its limit).
  std::size_t negative_pyramids = 0;
  double min_pyramid_ratio = 0.0;  ///< min pyramid volume / its cell's volume
  /// Internal faces: angle between the area vector and the line of the two cell centres; the
  /// mean as checkMesh averages it (acos of the mean cosine).
  double max_non_orthogonality_deg = 0.0, mean_non_orthogonality_deg = 0.0;
  std::size_t severe_non_orthogonal_faces = 0;  ///< internal faces above 70 deg (checkMesh's "*")
  double min_face_flatness = 1.0;  ///< |area vector| / sum of fan-triangle areas (checkMesh)
  double max_face_warp_deg = 0.0;  ///< max angle between a fan triangle's normal and its face's
  std::string max_face_warp_at;    ///< where the most warped face is
  std::size_t warped_faces = 0;    ///< faces folded over themselves (warp at or above the limit)
  bool fv_passed = false;          ///< no non-positive pyramid, non-orthogonality below its limit
  std::vector<std::string> fv_failures;  ///< where the finite-volume check fails (first few)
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
/// Volume of the pyramid from each face centre to the centre of cell (i, j, k) (six faces, order
/// IMin, IMax, JMin, JMax, KMin, KMax; zero for a face collapsed at a polar line), with the cell
/// centre and face geometry as OpenFOAM computes them, relative to the grid's handedness: all
/// six are positive for a valid finite-volume cell.
std::array<double, 6> face_pyramids(const StructuredGrid& grid, int i, int j, int k);
/// Per cell (i fastest, then j, k): 1 when every face pyramid of the cell (zero-area polar
/// faces skipped) is positive, as face_pyramids measures it; 0 where the finite-volume check
/// fails on one of its faces.
std::vector<char> pyramid_valid_cells(const StructuredGrid& grid);
/// Per cell (i fastest, then j, k): 1 when the cell passes the gate's cell test (min scaled
/// corner Jacobian above min_jacobian, polar corners skipped, and positive volume), else 0.
std::vector<char> positive_cells(const StructuredGrid& grid, double min_jacobian = 0.0);
/// +1 or -1: the sign of the summed cell volumes (the grid's index orientation).
int handedness(const StructuredGrid& grid);

}  // namespace hullopt::grid
