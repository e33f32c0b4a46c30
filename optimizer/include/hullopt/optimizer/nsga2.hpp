// NSGA-II (Deb, Pratap, Agarwal, Meyarivan 2002) with constrained domination: binary tournament
// on (rank, crowding), simulated binary crossover, polynomial mutation, (mu + lambda) survival.
#pragma once

#include <cstdint>

#include "hullopt/optimizer/algorithm.hpp"

namespace hullopt::opt {

struct Nsga2Options {
  std::size_t pop = 100;  // population size, >= 4
  int generations = 100;  // including the initial population: evaluations = pop * generations
  std::uint64_t seed = 1;
  double crossover_rate = 0.9;  // per pair
  double eta_c = 15.0;          // SBX distribution index
  double mutation_rate = -1.0;  // per variable; < 0 means 1 / dim
  double eta_m = 20.0;          // polynomial mutation distribution index
};

// Throws std::invalid_argument naming a bad option.
PopulationResult nsga2(const Problem& p, const Nsga2Options& opt, const BatchFn& eval,
                       const GenerationFn& on_generation = {});

}  // namespace hullopt::opt
