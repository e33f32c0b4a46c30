#include "hullopt/optimizer/nsga2.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "hullopt/optimizer/pareto.hpp"
#include "operators.hpp"
#include "random.hpp"

namespace hullopt::opt {
namespace {

struct Ranked {
  std::vector<std::size_t> rank;
  std::vector<double> crowd;
};

Ranked rank_population(const std::vector<Individual>& pop) {
  std::vector<Vec> f;
  std::vector<double> cv;
  for (const auto& ind : pop) {
    f.push_back(ind.f);
    cv.push_back(ind.cv);
  }
  Ranked r{std::vector<std::size_t>(pop.size()), std::vector<double>(pop.size())};
  const auto fronts = non_dominated_sort(f, cv);
  for (std::size_t k = 0; k < fronts.size(); ++k) {
    const auto d = crowding_distance(f, fronts[k]);
    for (std::size_t i = 0; i < fronts[k].size(); ++i) {
      r.rank[fronts[k][i]] = k;
      r.crowd[fronts[k][i]] = d[i];
    }
  }
  return r;
}

}  // namespace

PopulationResult nsga2(const Problem& p, const Nsga2Options& opt, const BatchFn& eval,
                       const GenerationFn& on_generation) {
  validate(p);
  if (opt.pop < 4) throw std::invalid_argument("nsga2: population size must be >= 4");
  if (opt.generations < 1) throw std::invalid_argument("nsga2: generations must be >= 1");
  if (opt.crossover_rate < 0 || opt.crossover_rate > 1)
    throw std::invalid_argument("nsga2: crossover rate must be in [0, 1]");
  if (opt.mutation_rate > 1) throw std::invalid_argument("nsga2: mutation rate must be <= 1");
  if (opt.eta_c <= 0 || opt.eta_m <= 0)
    throw std::invalid_argument("nsga2: distribution indices must be > 0");
  const std::size_t n = p.dim();
  const double pm = opt.mutation_rate < 0 ? 1.0 / static_cast<double>(n) : opt.mutation_rate;

  detail::Rng rng(opt.seed);
  PopulationResult res;
  auto evaluate = [&](const std::vector<Vec>& xs) { return detail::evaluate_batch(p, eval, xs, res, "nsga2"); };

  std::vector<Vec> xs(opt.pop);
  for (auto& x : xs) x = detail::random_point(p, rng);
  std::vector<Individual> pop = evaluate(xs);
  if (on_generation) on_generation(0, pop, rng.state());
  Ranked ranked = rank_population(pop);

  for (int gen = 1; gen < opt.generations; ++gen) {
    auto tournament = [&]() {
      const std::size_t a = rng.below(pop.size());
      const std::size_t b = rng.below(pop.size());
      if (ranked.rank[a] != ranked.rank[b]) return ranked.rank[a] < ranked.rank[b] ? a : b;
      if (ranked.crowd[a] != ranked.crowd[b]) return ranked.crowd[a] > ranked.crowd[b] ? a : b;
      return rng.uniform() < 0.5 ? a : b;
    };
    std::vector<Vec> children;
    while (children.size() < opt.pop) {
      Vec c1 = pop[tournament()].x;
      Vec c2 = pop[tournament()].x;
      if (rng.uniform() < opt.crossover_rate) detail::sbx(p, c1, c2, opt.eta_c, rng);
      detail::polynomial_mutation(p, c1, pm, opt.eta_m, rng);
      detail::polynomial_mutation(p, c2, pm, opt.eta_m, rng);
      children.push_back(std::move(c1));
      if (children.size() < opt.pop) children.push_back(std::move(c2));
    }
    std::vector<Individual> offspring = evaluate(children);

    // (mu + lambda) survival: whole fronts, then the least crowded of the last one.
    std::vector<Individual> merged = pop;
    merged.insert(merged.end(), offspring.begin(), offspring.end());
    std::vector<Vec> f;
    std::vector<double> cv;
    for (const auto& ind : merged) {
      f.push_back(ind.f);
      cv.push_back(ind.cv);
    }
    std::vector<Individual> next;
    for (const auto& front : non_dominated_sort(f, cv)) {
      if (next.size() + front.size() <= opt.pop) {
        for (std::size_t i : front) next.push_back(merged[i]);
        if (next.size() == opt.pop) break;
        continue;
      }
      const auto d = crowding_distance(f, front);
      std::vector<std::size_t> order(front.size());
      for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
      std::stable_sort(order.begin(), order.end(),
                       [&](std::size_t a, std::size_t b) { return d[a] > d[b]; });
      for (std::size_t k = 0; next.size() < opt.pop; ++k) next.push_back(merged[front[order[k]]]);
      break;
    }
    pop = std::move(next);
    ranked = rank_population(pop);
    if (on_generation) on_generation(gen, pop, rng.state());
  }
  res.population = std::move(pop);
  res.generations = opt.generations;
  return res;
}

}  // namespace hullopt::opt
