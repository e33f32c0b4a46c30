// Shape-preserving changes of representation: knot insertion and refinement, degree elevation.
#pragma once

#include <vector>

#include "hullopt/nurbs/bspline.hpp"

namespace hullopt::nurbs {

enum class Direction { u, v };

// Inserts knot `u` `times` times (The NURBS Book A5.1, in homogeneous coordinates).
Curve insert_knot(const Curve& curve, double u, int times = 1);
Surface insert_knot(const Surface& surface, Direction dir, double t, int times = 1);

// Inserts all of `new_knots` (sorted, each inside the parameter range).
Curve refine_knots(const Curve& curve, const std::vector<double>& new_knots);
Surface refine_knots(const Surface& surface, Direction dir, const std::vector<double>& new_knots);

// Raises the degree by `times`, raising every distinct knot's multiplicity by `times` so the
// geometry is unchanged. Solved exactly in the elevated spline space by collocation at its
// Greville abscissae (the elevated space contains the original curve, so the fit is exact up
// to round-off) on homogeneous coordinates.
Curve elevate_degree(const Curve& curve, int times = 1);
Surface elevate_degree(const Surface& surface, Direction dir, int times = 1);

}  // namespace hullopt::nurbs
