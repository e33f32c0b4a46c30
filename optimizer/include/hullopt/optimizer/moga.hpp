// The paper's MOGA (Tahara et al., §2.1.2): fitness f_O = 1/R_P + f_s from Pareto rank R_P and an
// additive sharing fitness f_s, penalty for constraints (Eq. 7), fitness-proportional (roulette)
// selection, crossover and mutation. Real-coded; see docs/optimizer.md for the operators.
#pragma once

#include <cstdint>

#include "hullopt/optimizer/algorithm.hpp"

namespace hullopt::opt {

struct MogaOptions {
  std::size_t pop = 20;  // population size, >= 2
  int generations = 10;  // including the initial population: evaluations = pop * generations
  std::uint64_t seed = 1;
  double crossover_rate = 1.0;  // the paper's
  double mutation_rate = 0.02;  // per variable, the paper's
  double blx_alpha = 0.5;       // blend crossover BLX-alpha
  double mutation_sigma = 0.1;  // Gaussian mutation step, as a fraction of each variable's range
  double penalty = 10.0;        // r of Eq. 7, times the total violation
  double best_bonus = 0.5;      // f_s for the best individual in each objective (rank 1 only)
  double spread_bonus = 0.5;    // f_s, scaled by normalized gap to the nearest neighbour (rank 1)
  bool elitist = true;          // breed from the current population plus the archive's best
};

// Fitness of each individual (higher is better; may be negative when penalized). Exposed for tests.
std::vector<double> moga_fitness(const std::vector<Individual>& pop, const MogaOptions& opt);

// Throws std::invalid_argument naming a bad option.
PopulationResult moga(const Problem& p, const MogaOptions& opt, const BatchFn& eval,
                      const GenerationFn& on_generation = {});

}  // namespace hullopt::opt
