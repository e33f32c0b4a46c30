// Fairness measure of plane curves (sections, waterlines): the inflections a fairing batten
// would show, ignoring ripples far below drawing accuracy.
#pragma once

#include <vector>

#include "hullopt/nurbs/bspline.hpp"

namespace hullopt::nurbs {

// The polyline resampled at a fixed arc-length spacing (drawing resolution), so the uneven
// spacing of section points does not turn round-off into angles.
std::vector<Point3> resample(const std::vector<Point3>& points, double spacing);

// Inflections of a plane curve (in the plane normal to coordinate `axis`: 0 x, 1 y, 2 z) that
// bend it by at least `min_turn` radians each way. A spurious wiggle turns the curve one way and
// back; a hysteresis on the accumulated turning ignores ripples (round-off, straight runs).
int curvature_sign_changes(const std::vector<Point3>& points, int axis, double min_turn,
                           double spacing);

}  // namespace hullopt::nurbs
