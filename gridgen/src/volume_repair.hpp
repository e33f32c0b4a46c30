#pragma once
// Internal: repair of a hull volume grid that fails the cell or face-pyramid check, or has faces
// folded over themselves, off the wall.

#include "hullopt/grid/quality.hpp"
#include "hullopt/grid/structured_grid.hpp"

namespace hullopt::grid::detail {

/// Moves the points of failing cells (and of a few rings around them) above the first layer of
/// an O-O grid, j = nh - 1 the keel row in y = 0, j = nj - 1 (and its mirror j = 0) the waterline
/// rows in z = 0, port (j < nh - 1) the mirror of starboard, to raise the smallest corner
/// Jacobian of their cells and unfold their faces (the cells next to a face folded over itself
/// count as failing); wall (k = 0), first-layer (k = 1), polar and outer points stay put.
/// A grid without failing cells or folded faces is left as it is, and so are the columns (with
/// their neighbours) over a wall-layer cell (k = 0) failing the cell test (an inverted wall quad,
/// which no move above the first layer can cure; one failing only its face pyramids does not
/// count); failing cells elsewhere are still untangled. Returns the cells
/// still failing (cell test and, when the limits gate it, the face pyramids) plus the faces
/// still folded over themselves.
int untangle_off_wall(StructuredGrid& grid, int nh, const QualityLimits& limits);

/// Evens out grid lines whose neighbouring edges differ by more than 0.95 x the expansion limit,
/// above the first layer of an O-O grid laid out as for untangle_off_wall: each point where a
/// ratio exceeds that target moves towards the midpoint of its two neighbours on that line, a
/// little per sweep, until the ratio is down to it, never lowering its cells' corner Jacobians
/// below min(what they were, 0.3) nor raising any other ratio it changes above max(what that one
/// was, the target). Wall, first-layer, polar and outer points stay put. Returns the moves made,
/// or -1 (nothing moved) when a ratio over the limit sits at a point that stays put.
int relax_expansion_off_wall(StructuredGrid& grid, int nh, const QualityLimits& limits);

}  // namespace hullopt::grid::detail
