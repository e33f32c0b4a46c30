// Variation operators shared by the population methods.
#pragma once

#include <string_view>

#include "hullopt/optimizer/algorithm.hpp"
#include "hullopt/optimizer/problem.hpp"
#include "random.hpp"

namespace hullopt::opt::detail {

Vec random_point(const Problem& p, Rng& rng);

// Evaluates a batch through `eval`, turns the results into individuals, folds them into the
// result's Pareto archive and counts them. `who` names the algorithm in the error message.
std::vector<Individual> evaluate_batch(const Problem& p, const BatchFn& eval, const std::vector<Vec>& xs,
                                       PopulationResult& res, std::string_view who);

// Simulated binary crossover (Deb & Agrawal 1995), bounded form, per variable with probability 1/2.
void sbx(const Problem& p, Vec& a, Vec& b, double eta, Rng& rng);

// Polynomial mutation (Deb), bounded form, each variable with probability rate.
void polynomial_mutation(const Problem& p, Vec& x, double rate, double eta, Rng& rng);

// Blend crossover BLX-alpha: each child variable uniform on the parents' interval widened by alpha
// of its length on both sides, clipped to the bounds.
void blx(const Problem& p, Vec& a, Vec& b, double alpha, Rng& rng);

// Gaussian mutation: each variable with probability rate moves by sigma * range * N(0, 1), clipped.
void gaussian_mutation(const Problem& p, Vec& x, double rate, double sigma, Rng& rng);

}  // namespace hullopt::opt::detail
