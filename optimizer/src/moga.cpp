#include "hullopt/optimizer/moga.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

#include "hullopt/optimizer/pareto.hpp"
#include "operators.hpp"
#include "random.hpp"

namespace hullopt::opt {
namespace {

void check(const MogaOptions& o) {
  auto bad = [](const std::string& what) { throw std::invalid_argument("moga: " + what); };
  if (o.pop < 2) bad("population size must be >= 2");
  if (o.generations < 1) bad("generations must be >= 1");
  if (o.crossover_rate < 0 || o.crossover_rate > 1) bad("crossover rate must be in [0, 1]");
  if (o.mutation_rate < 0 || o.mutation_rate > 1) bad("mutation rate must be in [0, 1]");
  if (o.blx_alpha < 0) bad("BLX alpha must be >= 0");
  if (o.mutation_sigma <= 0) bad("mutation sigma must be > 0");
  if (o.penalty < 0) bad("penalty must be >= 0");
  if (o.best_bonus < 0 || o.spread_bonus < 0) bad("sharing bonuses must be >= 0");
}

// The archive cut to at most n members, keeping the least crowded (extremes first).
std::vector<Individual> thin(const std::vector<Individual>& archive, std::size_t n) {
  if (archive.size() <= n) return archive;
  std::vector<double> d;
  const std::size_t m = archive.size();
  if (archive[0].f.size() == 2) {
    // update_archive keeps a 2-objective archive sorted by f0 (f1 descending): crowding in one
    // pass.
    const double r0 = archive[m - 1].f[0] - archive[0].f[0];
    const double r1 = archive[0].f[1] - archive[m - 1].f[1];
    d.assign(m, std::numeric_limits<double>::infinity());
    for (std::size_t i = 1; i + 1 < m; ++i)
      d[i] = (r0 > 0 ? (archive[i + 1].f[0] - archive[i - 1].f[0]) / r0 : 0.0) +
             (r1 > 0 ? (archive[i - 1].f[1] - archive[i + 1].f[1]) / r1 : 0.0);
  } else {
    std::vector<Vec> f;
    for (const auto& a : archive) f.push_back(a.f);
    std::vector<std::size_t> all(m);
    std::iota(all.begin(), all.end(), std::size_t{0});
    d = crowding_distance(f, all);
  }
  std::vector<std::size_t> order(m);
  std::iota(order.begin(), order.end(), std::size_t{0});
  // The n least crowded, ties to the earlier index; then in archive order.
  std::nth_element(
      order.begin(), order.begin() + static_cast<long>(n), order.end(),
      [&](std::size_t a, std::size_t b) { return d[a] != d[b] ? d[a] > d[b] : a < b; });
  order.resize(n);
  std::sort(order.begin(), order.end());
  std::vector<Individual> out;
  out.reserve(n);
  for (std::size_t k : order) out.push_back(archive[k]);
  return out;
}

}  // namespace

std::vector<double> moga_fitness(const std::vector<Individual>& pop, const MogaOptions& opt) {
  const std::size_t n = pop.size();
  std::vector<double> fit(n, 0.0);
  if (n == 0) return fit;
  std::vector<Vec> f;
  for (const auto& ind : pop) f.push_back(ind.f);
  // Ranks from the objectives alone: the paper handles constraints by the penalty of Eq. 7.
  const auto fronts = non_dominated_sort(f);
  std::vector<std::size_t> rank(n, 0);
  for (std::size_t k = 0; k < fronts.size(); ++k)
    for (std::size_t i : fronts[k]) rank[i] = k + 1;

  // Sharing on the first front: a bonus for the best in each objective and one for being far from
  // the nearest neighbour, in objectives normalized by the first front's ranges.
  const auto& first = fronts.front();
  const std::size_t m = f[first.front()].size();
  Vec lo(m, std::numeric_limits<double>::infinity()),
      hi(m, -std::numeric_limits<double>::infinity());
  for (std::size_t i : first)
    for (std::size_t k = 0; k < m; ++k) {
      lo[k] = std::min(lo[k], f[i][k]);
      hi[k] = std::max(hi[k], f[i][k]);
    }
  std::vector<double> gap(first.size(), 0.0);
  for (std::size_t a = 0; a < first.size(); ++a) {
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t b = 0; b < first.size(); ++b) {
      if (a == b) continue;
      double d2 = 0.0;
      for (std::size_t k = 0; k < m; ++k) {
        const double r = hi[k] > lo[k] ? hi[k] - lo[k] : 1.0;
        const double d = (f[first[a]][k] - f[first[b]][k]) / r;
        d2 += d * d;
      }
      best = std::min(best, d2);
    }
    gap[a] = std::isfinite(best) ? std::sqrt(best) : 0.0;
  }
  const double max_gap = *std::max_element(gap.begin(), gap.end());
  for (std::size_t a = 0; a < first.size(); ++a) {
    const std::size_t i = first[a];
    bool best_somewhere = false;
    for (std::size_t k = 0; k < m; ++k) best_somewhere = best_somewhere || f[i][k] == lo[k];
    double fs = best_somewhere ? opt.best_bonus : 0.0;
    if (max_gap > 0.0) fs += opt.spread_bonus * gap[a] / max_gap;
    fit[i] = fs;
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (pop[i].failed) {
      fit[i] = -std::numeric_limits<double>::infinity();
      continue;
    }
    fit[i] += 1.0 / static_cast<double>(rank[i]) - opt.penalty * pop[i].cv;  // Eq. 7
  }
  return fit;
}

PopulationResult moga(const Problem& p, const MogaOptions& opt, const BatchFn& eval,
                      const GenerationFn& on_generation) {
  validate(p);
  check(opt);
  detail::Rng rng(opt.seed);
  PopulationResult res;
  auto evaluate = [&](const std::vector<Vec>& xs) { return detail::evaluate_batch(p, eval, xs, res, "moga"); };

  std::vector<Vec> xs(opt.pop);
  for (auto& x : xs) x = detail::random_point(p, rng);
  std::vector<Individual> pop = evaluate(xs);
  if (on_generation) on_generation(0, pop, rng.state());

  for (int gen = 1; gen < opt.generations; ++gen) {
    std::vector<Individual> pool = pop;
    if (opt.elitist) {
      const auto elite = thin(res.pareto, opt.pop);
      pool.insert(pool.end(), elite.begin(), elite.end());
    }
    const auto fit = moga_fitness(pool, opt);
    // Roulette weights: fitness above zero; when penalties leave none, the least violating.
    std::vector<double> w(pool.size());
    double total = 0.0;
    for (std::size_t i = 0; i < pool.size(); ++i) total += (w[i] = std::max(0.0, fit[i]));
    if (!(total > 0.0)) {
      total = 0.0;
      for (std::size_t i = 0; i < pool.size(); ++i)
        total += (w[i] = pool[i].failed ? 0.0 : 1.0 / (1.0 + pool[i].cv));
    }
    if (!(total > 0.0)) {
      std::fill(w.begin(), w.end(), 1.0);
      total = static_cast<double>(w.size());
    }
    auto spin = [&]() {
      double r = rng.uniform() * total;
      for (std::size_t i = 0; i < w.size(); ++i) {
        r -= w[i];
        if (r < 0.0 && w[i] > 0.0) return i;
      }
      for (std::size_t i = w.size(); i-- > 0;)
        if (w[i] > 0.0) return i;
      return std::size_t{0};
    };
    std::vector<Vec> children;
    while (children.size() < opt.pop) {
      Vec c1 = pool[spin()].x;
      Vec c2 = pool[spin()].x;
      if (rng.uniform() < opt.crossover_rate) detail::blx(p, c1, c2, opt.blx_alpha, rng);
      detail::gaussian_mutation(p, c1, opt.mutation_rate, opt.mutation_sigma, rng);
      detail::gaussian_mutation(p, c2, opt.mutation_rate, opt.mutation_sigma, rng);
      children.push_back(std::move(c1));
      if (children.size() < opt.pop) children.push_back(std::move(c2));
    }
    pop = evaluate(children);
    if (on_generation) on_generation(gen, pop, rng.state());
  }
  res.population = std::move(pop);
  res.generations = opt.generations;
  return res;
}

}  // namespace hullopt::opt
