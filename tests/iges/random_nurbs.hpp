// Random rational B-splines for the OCCT cross-checks and the benches: varied degrees,
// non-uniform clamped knots with interior multiplicities, weights in [0.5, 2]. Deterministic for
// a given generator state.
#pragma once

#include <algorithm>
#include <random>
#include <vector>

#include "hullopt/nurbs/bspline.hpp"

namespace hullopt::testing {

struct RandomSpec {
  int min_degree = 1;
  int max_degree = 5;
  int max_extra_poles = 6;    // poles beyond degree + 1
  int max_multiplicity = -1;  // interior multiplicity cap; -1: the degree (C0 joints allowed)
  bool rational = true;
  double min_knot_gap = 0.05;  // relative to the parameter range, keeps derivatives bounded
};

// Clamped knot vector for `count` poles of `degree` on [a, b].
inline std::vector<double> random_knots(std::mt19937& rng, int degree, int count, double a,
                                        double b, const RandomSpec& spec) {
  const int cap = spec.max_multiplicity < 0 ? degree : std::min(spec.max_multiplicity, degree);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  // Interior knots as runs of equal values; about one run in three is a repeated knot.
  std::vector<int> runs;
  for (int left = count - degree - 1; left > 0;) {
    int mult = 1;
    if (cap > 1 && unit(rng) < 0.3) mult = 2 + static_cast<int>(unit(rng) * (cap - 1));
    mult = std::min({mult, cap, left});
    runs.push_back(mult);
    left -= mult;
  }
  // Gaps between distinct knots, each at least min_knot_gap of the range.
  std::vector<double> gaps(runs.size() + 1);
  double total = 0.0;
  for (double& g : gaps) {
    g = spec.min_knot_gap + unit(rng);
    total += g;
  }
  std::vector<double> knots(static_cast<size_t>(degree + 1), a);
  double at = a;
  for (size_t r = 0; r < runs.size(); ++r) {
    at += (b - a) * gaps[r] / total;
    knots.insert(knots.end(), static_cast<size_t>(runs[r]), at);
  }
  knots.insert(knots.end(), static_cast<size_t>(degree + 1), b);
  return knots;
}

inline nurbs::Surface random_surface(std::mt19937& rng, const RandomSpec& spec = {}) {
  std::uniform_int_distribution<int> degree(spec.min_degree, spec.max_degree);
  std::uniform_int_distribution<int> extra(0, spec.max_extra_poles);
  std::uniform_real_distribution<double> coord(-2.0, 2.0);
  std::uniform_real_distribution<double> weight(0.5, 2.0);
  std::uniform_real_distribution<double> start(-3.0, 3.0);
  std::uniform_real_distribution<double> length(0.5, 4.0);
  nurbs::Surface s;
  s.degree_u = degree(rng);
  s.degree_v = degree(rng);
  s.count_u = s.degree_u + 1 + extra(rng);
  s.count_v = s.degree_v + 1 + extra(rng);
  const double u0 = start(rng), v0 = start(rng);
  s.knots_u = random_knots(rng, s.degree_u, s.count_u, u0, u0 + length(rng), spec);
  s.knots_v = random_knots(rng, s.degree_v, s.count_v, v0, v0 + length(rng), spec);
  // A gently wavy sheet over a grid, so projections have a well-defined nearest point.
  for (int i = 0; i < s.count_u; ++i) {
    for (int j = 0; j < s.count_v; ++j) {
      s.poles.emplace_back(1.5 * i + 0.3 * coord(rng), 1.5 * j + 0.3 * coord(rng), coord(rng));
      if (spec.rational) s.weights.push_back(weight(rng));
    }
  }
  return s;
}

inline nurbs::Curve random_curve(std::mt19937& rng, const RandomSpec& spec = {}) {
  std::uniform_int_distribution<int> degree(spec.min_degree, spec.max_degree);
  std::uniform_int_distribution<int> extra(0, spec.max_extra_poles);
  std::uniform_real_distribution<double> coord(-2.0, 2.0);
  std::uniform_real_distribution<double> weight(0.5, 2.0);
  nurbs::Curve c;
  c.degree = degree(rng);
  const int count = c.degree + 1 + extra(rng);
  c.knots = random_knots(rng, c.degree, count, -1.0, 2.0, spec);
  for (int i = 0; i < count; ++i) {
    c.poles.emplace_back(1.5 * i + coord(rng), coord(rng), coord(rng));
    if (spec.rational) c.weights.push_back(weight(rng));
  }
  return c;
}

}  // namespace hullopt::testing
