#pragma once
// Elliptic (Poisson) volume-grid solver with Hilgenstock-type wall control functions, on a block
// X[i + ni*(h + nh*k)] laid out as the hull grid's half (starboard) grid. See docs/grid.md.

#include <vector>

#include <Eigen/Core>

namespace hullopt::grid::detail {

/// Treatment of the rows h = 0 and h = nh - 1: fixed, or solved with the neighbour across the
/// row mirrored in the plane y = 0 (the hull grid's keel row) or z = 0 (its waterline row), the
/// row's points sliding in that plane.
enum class RowKind { Fixed, MirrorY, MirrorZ };

struct PoissonOptions {
  int sweeps = 120;         ///< k-line SOR sweeps
  double relaxation = 0.5;  ///< under-relaxation of each k-line solve
  /// Wall control (sources P, Q, R from the wall, updated from the k = 1 point's miss of the
  /// wall normal at the target first-cell spacing); off: none.
  bool wall_control = true;
  /// Thomas-Middlecoff sources from the initial grid at every interior point (keep its
  /// stretching along each grid line); off: only the wall control's sources.
  bool interior_sources = true;
  double max_interior_source = 1.0;  ///< |P_m| bound of those (kinked lines give spikes)
  double control_relaxation = 1.0;   ///< share of the k = 1 point's miss added to C per sweep
  double control_decay = 1.0;        ///< wall control at line k: f = exp(-decay (k - 1))
  RowKind h_min = RowKind::MirrorY, h_max = RowKind::MirrorZ;
  /// Per k (size nk, or empty: none): the share of the initial grid's own residual kept as a
  /// source there, so that where it is 1 the initial grid is a solution (held), fading to the
  /// Thomas-Middlecoff-sourced Poisson where it is 0.
  std::vector<double> hold;
  /// Sweeps after `sweeps` over the k lines from the wall to polish_layers only (the grid above
  /// them held): the wall control converges there without the outer field moving.
  int polish_sweeps = 0, polish_layers = 0;
};

struct PoissonResult {
  int sweeps = 0;
  double last_change = 0.0;  ///< max point move of the last sweep over the local k spacing
  /// At the end, over the solved wall points: max angle (deg) of the first k edge to the wall
  /// normal (as the solver aims it) and max |first k edge length / target - 1|.
  double max_wall_angle_deg = 0.0, max_spacing_error = 0.0;
  int worst_i = 0, worst_h = 0, worst_k = 0;  ///< where the last sweep moved a point most
};

/// Solves sum_mn g^mn r_mn + sum_m g^mm P_m r_m = 0 on the points 1 <= i <= ni-2, 1 <= k <= nk-2
/// (and the h rows as options say) in place; the wall k = 0, the outer boundary k = nk - 1 and
/// the rows i = 0, ni - 1 (the hull grid's polar lines) stay. wall_spacing[i + ni*h] is the
/// first-cell spacing to hold at each wall point (empty: the initial |r(k=1) - r(k=0)|).
PoissonResult poisson_smooth(std::vector<Eigen::Vector3d>& X, int ni, int nh, int nk,
                             const std::vector<double>& wall_spacing, const PoissonOptions& opt);

}  // namespace hullopt::grid::detail
