// Pareto tools: domination, non-dominated sorting, crowding, hypervolume, IGD, a designer's pick.
// All objectives are minimized.
#pragma once

#include <cstddef>
#include <vector>

#include "hullopt/optimizer/problem.hpp"

namespace hullopt::opt {

// a dominates b: no worse in every objective and better in at least one.
bool dominates(const Vec& a, const Vec& b);

// Deb's constrained domination: a feasible point beats an infeasible one, of two infeasible ones
// the smaller violation wins, of two feasible ones plain domination decides.
bool constrained_dominates(const Vec& fa, double cva, const Vec& fb, double cvb);

// Fronts of indices into f, best first. With cv (same length as f) the sort uses constrained
// domination; cv empty means all feasible.
std::vector<std::vector<std::size_t>> non_dominated_sort(const std::vector<Vec>& f,
                                                         const std::vector<double>& cv = {});

// Crowding distance of each member of one front (indices into f), in the front's order.
// Boundary points of each objective get +infinity.
std::vector<double> crowding_distance(const std::vector<Vec>& f,
                                      const std::vector<std::size_t>& front);

// Indices of the non-dominated points of f (duplicates kept once, the first).
std::vector<std::size_t> non_dominated(const std::vector<Vec>& f);

// Exact hypervolume dominated by points (2 objectives) and bounded by ref. Points not strictly
// better than ref in both objectives contribute nothing.
double hypervolume_2d(const std::vector<Vec>& points, const Vec& ref);

// Exact hypervolume in any number of objectives (slicing by the last objective, down to 2-D);
// cost grows like n^(m-1), fine for fronts of a few hundred points in 3 or 4 objectives.
double hypervolume(const std::vector<Vec>& points, const Vec& ref);

// Inverted generational distance: mean over the reference front of the Euclidean distance to the
// nearest point of the approximation.
double igd(const std::vector<Vec>& approximation, const std::vector<Vec>& reference);

// Decision-maker's picks from a front (indices into front). Objectives are normalized to [0, 1]
// by the front's own ideal and nadir points.
// Nearest to the utopia (ideal) point, Euclidean distance in normalized objectives.
std::size_t pick_nearest_utopia(const std::vector<Vec>& front);
// Smallest weighted sum of normalized objectives; weights need not sum to one.
std::size_t pick_weighted(const std::vector<Vec>& front, const Vec& weights);

}  // namespace hullopt::opt
