// What the population methods share: how they ask for evaluations, what they hand back, and the
// hook through which the study engine records each generation.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "hullopt/optimizer/evaluation.hpp"

namespace hullopt::opt {

// Evaluates a batch of designs and returns one Evaluation per design, in order. The study engine
// supplies it (cache, database, parallel evaluator); an algorithm never evaluates on its own.
using BatchFn = std::function<std::vector<Evaluation>(const std::vector<Vec>& xs)>;

// A member of a population: its design, outcome and constraint violation (+inf when it failed).
struct Individual {
  Vec x;
  Vec f;            // objectives; +inf each when the evaluation failed
  double cv = 0.0;  // total violation, 0 when feasible
  bool failed = false;
};

Individual make_individual(const Problem& p, const Evaluation& e);

// Called after each generation (0 = the initial population) with the population the next
// generation breeds from and the generator state from which it will breed.
using GenerationFn = std::function<void(int generation, const std::vector<Individual>& population,
                                        const std::string& rng_state)>;

struct PopulationResult {
  std::vector<Individual> population;  // the last generation's
  std::vector<Individual> pareto;      // feasible non-dominated set of every design evaluated
  long evaluations = 0;                // designs requested (cache hits included)
  int generations = 0;
};

// A simple archive of the feasible non-dominated designs seen so far.
void update_archive(std::vector<Individual>& archive, const Individual& ind);

}  // namespace hullopt::opt
