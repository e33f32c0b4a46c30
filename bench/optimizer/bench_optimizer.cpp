// bench_optimizer: figures for docs/benchmarks.md.
//   fronts    hypervolume (reference (1.1, 1.1)) and IGD, median and IQR over seeds, for MOGA and
//             NSGA-II and, when built with it, pagmo2's NSGA-II, each at its best population size
//   sqp       SLSQP (central and forward differences) evaluations to reach 1e-6 on HS71 and
//             rosenbrock-c
//   overhead  cost per evaluation of the study engine, the thread pool and the database
// Usage: bench_optimizer [fronts|sqp|overhead|all] [--seeds N] [--budgets small|large|both]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "hullopt/optimizer/evaluator.hpp"
#include "hullopt/optimizer/moga.hpp"
#include "hullopt/optimizer/nsga2.hpp"
#include "hullopt/optimizer/pareto.hpp"
#include "hullopt/optimizer/sqp.hpp"
#include "hullopt/optimizer/study.hpp"
#include "hullopt/optimizer/test_problems.hpp"

#if defined(HULLOPT_HAVE_PAGMO)
#include <pagmo/algorithms/nsga2.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>
#endif

using namespace hullopt::opt;
namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

BatchFn direct(const Problem& p) {
  return [&p](const std::vector<Vec>& xs) {
    std::vector<Evaluation> out;
    out.reserve(xs.size());
    for (const auto& x : xs) out.push_back(evaluate_once(p, x, EvalContext{}));
    return out;
  };
}

std::vector<Vec> nondominated_of(const std::vector<Vec>& f) {
  std::vector<Vec> out;
  for (std::size_t i : non_dominated(f)) out.push_back(f[i]);
  return out;
}

struct Stats {
  double median = 0, q1 = 0, q3 = 0;
};

Stats stats(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  auto q = [&](double p) {
    const double pos = p * static_cast<double>(v.size() - 1);
    const auto lo = static_cast<std::size_t>(std::floor(pos));
    const auto hi = std::min(lo + 1, v.size() - 1);
    return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
  };
  return {q(0.5), q(0.25), q(0.75)};
}

std::vector<Vec> reference_front(const std::string& name) {
  const std::string upper = name == "zdt1" ? "ZDT1" : name == "zdt3" ? "ZDT3" : "ZDT6";
  std::ifstream in(fs::path(HULLOPT_SHARED_DIR) / "reference" / "zdt" / (upper + "_front1000.csv"));
  std::vector<Vec> out;
  std::string line;
  if (in) {
    std::getline(in, line);
    while (std::getline(in, line)) {
      double a = 0, b = 0;
      if (std::sscanf(line.c_str(), "%lf,%lf", &a, &b) == 2) out.push_back({a, b});
    }
  }
  if (out.empty()) out = analytic_front(name, 1000);
  return out;
}

// One run: the non-dominated set of every design evaluated (what a user of an expensive code
// keeps) and of the final population.
struct RunFronts {
  std::vector<Vec> archive, final_pop;
};

using Runner =
    std::function<RunFronts(const Problem&, std::size_t pop, long budget, unsigned seed)>;

RunFronts run_ours(const std::string& algo, const Problem& p, std::size_t pop, long budget,
                   unsigned seed) {
  PopulationResult r;
  const int gens = static_cast<int>(budget / static_cast<long>(pop));
  if (algo == "nsga2") {
    Nsga2Options o;
    o.pop = pop;
    o.generations = gens;
    o.seed = seed;
    r = nsga2(p, o, direct(p));
  } else {
    MogaOptions o;
    o.pop = pop;
    o.generations = gens;
    o.seed = seed;
    r = moga(p, o, direct(p));
  }
  RunFronts out;
  for (const auto& i : r.pareto) out.archive.push_back(i.f);
  std::vector<Vec> f;
  for (const auto& i : r.population) f.push_back(i.f);
  out.final_pop = nondominated_of(f);
  return out;
}

#if defined(HULLOPT_HAVE_PAGMO)
// Our ZDT functions behind pagmo's problem interface, recording every evaluation.
struct PagmoUdp {
  const Problem* p = nullptr;
  std::vector<Vec>* seen = nullptr;
  pagmo::vector_double fitness(const pagmo::vector_double& x) const {
    const auto o = p->evaluate(x, EvalContext{});
    seen->push_back(o.f);
    return o.f;
  }
  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const {
    return {p->lower, p->upper};
  }
  pagmo::vector_double::size_type get_nobj() const { return p->n_obj; }
};

RunFronts run_pagmo(const Problem& p, std::size_t pop, long budget, unsigned seed) {
  std::vector<Vec> seen;
  pagmo::problem prob{PagmoUdp{&p, &seen}};
  pagmo::population population{prob, pop, seed};
  const auto gens = static_cast<unsigned>(budget / static_cast<long>(pop) - 1);
  if (gens > 0) {
    pagmo::algorithm algo{pagmo::nsga2(gens, 0.95, 10., 0.01, 50., seed)};
    population = algo.evolve(population);
  }
  RunFronts out;
  out.archive = nondominated_of(seen);
  std::vector<Vec> f;
  for (const auto& v : population.get_f()) f.push_back(v);
  out.final_pop = nondominated_of(f);
  return out;
}
#endif

void fronts(int seeds, const std::string& budgets) {
  struct Case {
    std::string name;
    std::size_t dim;
  };
  const std::vector<Case> cases = {{"zdt1", 2}, {"zdt1", 30}, {"zdt3", 30}, {"zdt6", 10}};
  std::map<std::string, Runner> runners = {
    {"hullopt MOGA", [](const Problem& p, std::size_t pop, long b,
                        unsigned s) { return run_ours("moga", p, pop, b, s); }},
    {"hullopt NSGA-II", [](const Problem& p, std::size_t pop, long b,
                           unsigned s) { return run_ours("nsga2", p, pop, b, s); }},
#if defined(HULLOPT_HAVE_PAGMO)
    {"pagmo2 NSGA-II", run_pagmo},
#endif
  };
  // pagmo's NSGA-II wants 4k, k >= 2. At 25 000 evaluations the small populations are left out:
  // they never win there and their thousands of generations make the sweep slow.
  const std::vector<std::size_t> small_pops = {8, 12, 20, 40, 100}, large_pops = {20, 40, 100};
  const Vec ref = {1.1, 1.1};
  std::printf(
      "## fronts: %d seeds; HV of the non-dominated set of all evaluated designs (archive) "
      "and of the final population; IGD of the archive against the 1000-point reference "
      "front; each algorithm at the population size with the best median archive HV (of 8, "
      "12, 20, 40, 100 at 100 N evaluations, of 20, 40, 100 at 25 000)\n\n",
      seeds);
  std::printf(
      "| problem | N | budget | algorithm | pop | HV archive median [IQR] | HV final "
      "population median | IGD archive median [IQR] |\n|---|---|---|---|---|---|---|---|\n");
  for (const auto& c : cases) {
    const auto p = make_test_problem(c.name, c.dim);
    const auto front = reference_front(c.name);
    std::vector<long> bs;
    if (budgets != "large") bs.push_back(100 * static_cast<long>(c.dim));
    if (budgets != "small") bs.push_back(25000);
    for (long budget : bs) {
      for (const auto& [label, run] : runners) {
        Stats best_hv{-1, 0, 0}, best_final{}, best_igd{};
        std::size_t best_pop = 0;
        for (std::size_t pop : budget > 5000 ? large_pops : small_pops) {
          if (budget / static_cast<long>(pop) < 2) continue;
          std::vector<double> hv, hv_final, ig;
          for (int s = 1; s <= seeds; ++s) {
            const auto r = run(p, pop, budget, static_cast<unsigned>(s));
            hv.push_back(hypervolume_2d(r.archive, ref));
            hv_final.push_back(hypervolume_2d(r.final_pop, ref));
            ig.push_back(igd(r.archive, front));
          }
          const auto h = stats(hv);
          if (h.median > best_hv.median) {
            best_hv = h;
            best_final = stats(hv_final);
            best_igd = stats(ig);
            best_pop = pop;
          }
        }
        std::printf(
            "| %s | %zu | %ld | %s | %zu | %.5f [%.5f, %.5f] | %.5f | %.3e [%.3e, %.3e] |\n",
            c.name.c_str(), c.dim, budget, label.c_str(), best_pop, best_hv.median, best_hv.q1,
            best_hv.q3, best_final.median, best_igd.median, best_igd.q1, best_igd.q3);
        std::fflush(stdout);
      }
    }
  }
  std::printf("\n");
}

void sqp_counts() {
  std::printf(
      "## sqp: SLSQP with finite differences, evaluations until |f - f*| <= 1e-6 with "
      "violation <= 1e-6 (f* = 17.0140173 for hs71, 0 for rosenbrock-c)\n\n");
  std::printf(
      "| problem | differences | step | evaluations to 1e-6 | total evaluations | final |f - f*| | "
      "stop |\n|---|---|---|---|---|---|---|\n");
  for (const auto& [name, fstar] :
       {std::pair<std::string, double>{"hs71", 17.0140173}, {"rosenbrock-c", 0.0}}) {
    const auto p = make_test_problem(name);
    for (const auto& [scheme, step] :
         {std::pair{FdScheme::central, 1e-4}, std::pair{FdScheme::central, 1e-6},
          std::pair{FdScheme::central, 1e-8}, std::pair{FdScheme::forward, 1e-6},
          std::pair{FdScheme::forward, 1e-8}}) {
      long count = 0, reached = -1;
      BatchFn fn = [&](const std::vector<Vec>& xs) {
        std::vector<Evaluation> out;
        for (const auto& x : xs) {
          out.push_back(evaluate_once(p, x, EvalContext{}));
          ++count;
          const auto& e = out.back();
          if (reached < 0 && e.ok() && std::abs(e.out.f[0] - fstar) <= 1e-6 &&
              violation(e.out, 0.0) <= 1e-6)
            reached = count;
        }
        return out;
      };
      SqpOptions o;
      o.fd_step = step;
      o.scheme = scheme;
      const auto r = sqp(p, o, fn);
      std::printf("| %s | %s | %g | %ld | %ld | %.2e | %s |\n", name.c_str(),
                  scheme == FdScheme::central ? "central" : "forward", step, reached, r.evaluations,
                  std::abs(r.f - fstar), r.stop_reason.c_str());
    }
  }
  std::printf(
      "\n(hs71's f* is quoted to 8 digits; 'reached' counts any evaluated point, stencil "
      "points included.)\n\n");
}

void overhead() {
  std::printf(
      "## overhead: NSGA-II on zdt1 (N = 30), pop 100, 50 generations = 5000 evaluations; "
      "microseconds per evaluation, best of 3\n\n| configuration | us / evaluation |\n|---|---|\n");
  const auto p = make_test_problem("zdt1", 30);
  Nsga2Options o;
  o.pop = 100;
  o.generations = 50;
  const double n = 5000.0;
  auto best_of = [&](const std::function<void()>& f) {
    double best = 1e300;
    for (int i = 0; i < 3; ++i) {
      const auto t0 = Clock::now();
      f();
      best = std::min(best, seconds_since(t0));
    }
    return best;
  };
  const double raw = best_of([&] { nsga2(p, o, direct(p)); });
  std::printf("| algorithm alone (direct calls, no engine) | %.2f |\n", raw / n * 1e6);
  const double eng = best_of([&] {
    ThreadPoolEvaluator ev(1);
    Study s(p, ev, nullptr, FailurePolicy::infeasible);
    nsga2(p, o, s.batch_fn(), s.generation_recorder());
  });
  std::printf("| + study engine (cache, policy), 1 worker inline | %.2f |\n", eng / n * 1e6);
  const double pool = best_of([&] {
    ThreadPoolEvaluator ev(2);
    Study s(p, ev, nullptr, FailurePolicy::infeasible);
    nsga2(p, o, s.batch_fn(), s.generation_recorder());
  });
  std::printf("| + thread pool, 2 workers (one thread per evaluation) | %.2f |\n", pool / n * 1e6);
  const auto dir = fs::temp_directory_path() / "hullopt-bench-optimizer";
  fs::create_directories(dir);
  const double with_db = best_of([&] {
    const auto path = dir / "overhead.sqlite";
    fs::remove(path);
    fs::remove(path.string() + "-wal");
    fs::remove(path.string() + "-shm");
    StudyDb db(path.string());
    ThreadPoolEvaluator ev(2);
    Study s(p, ev, &db, FailurePolicy::infeasible);
    nsga2(p, o, s.batch_fn(), s.generation_recorder());
  });
  std::printf(
      "| + SQLite study database (WAL, synchronous=FULL, one commit per evaluation), %s | "
      "%.2f |\n",
      dir.c_str(), with_db / n * 1e6);
  std::printf("\n");
}

}  // namespace

int main(int argc, char** argv) {
  std::string what = "all", budgets = "both";
  int seeds = 31;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--seeds" && i + 1 < argc)
      seeds = std::atoi(argv[++i]);
    else if (a == "--budgets" && i + 1 < argc)
      budgets = argv[++i];
    else if (a == "fronts" || a == "sqp" || a == "overhead" || a == "all")
      what = a;
    else {
      std::fprintf(stderr,
                   "usage: bench_optimizer [fronts|sqp|overhead|all] [--seeds N] "
                   "[--budgets small|large|both]\n");
      return 2;
    }
  }
  if (seeds < 1) {
    std::fprintf(stderr, "bench_optimizer: --seeds must be >= 1\n");
    return 2;
  }
#if !defined(HULLOPT_HAVE_PAGMO)
  std::printf(
      "(built without pagmo2: install libpagmo-dev and reconfigure for the comparison)\n\n");
#endif
  const auto t0 = Clock::now();
  if (what == "sqp" || what == "all") sqp_counts();
  if (what == "overhead" || what == "all") overhead();
  if (what == "fronts" || what == "all") fronts(seeds, budgets);
  std::printf("(total %.1f s)\n", seconds_since(t0));
  return 0;
}
