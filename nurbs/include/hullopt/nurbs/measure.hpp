// Arc length, surface area and the Gauss–Legendre rules behind them.
#pragma once

#include <vector>

#include "hullopt/nurbs/bspline.hpp"

namespace hullopt::nurbs {

struct GaussRule {
  std::vector<double> nodes;    // on [-1, 1]
  std::vector<double> weights;
};
// n-point Gauss–Legendre rule (Newton on the Legendre polynomial; exact to round-off).
const GaussRule& gauss_legendre(int n);

// Arc length between parameters a and b (defaults: the whole curve), Gauss per knot span with
// adaptive bisection until two levels agree to `tolerance` relative.
double arc_length(const Curve& curve, double tolerance = 1e-12);
double arc_length(const Curve& curve, double a, double b, double tolerance = 1e-12);

// Area of the untrimmed surface: Gauss rule of `points` per direction on every knot-span cell,
// `subdivisions` sub-cells per span and direction.
double surface_area(const Surface& surface, int points = 8, int subdivisions = 2);

}  // namespace hullopt::nurbs
