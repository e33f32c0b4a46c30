#include <gtest/gtest.h>

#include <cmath>

#include "hullopt/optimizer/evaluator.hpp"
#include "hullopt/optimizer/moga.hpp"
#include "hullopt/optimizer/nsga2.hpp"
#include "hullopt/optimizer/pareto.hpp"
#include "hullopt/optimizer/study.hpp"
#include "hullopt/optimizer/test_problems.hpp"
#include "test_support.hpp"

using namespace hullopt::opt;

namespace {

BatchFn serial(const Problem& p) {
  return [&p](const std::vector<Vec>& xs) {
    std::vector<Evaluation> out;
    for (const auto& x : xs) out.push_back(evaluate_once(p, x, EvalContext{}));
    return out;
  };
}

std::vector<Vec> objectives(const std::vector<Individual>& v) {
  std::vector<Vec> f;
  for (const auto& i : v) f.push_back(i.f);
  return f;
}

// Binh-Korn's Pareto front in closed form: x = y = t on [0, 3], then y = 3, x on [3, 5].
std::vector<Vec> binh_korn_front() {
  std::vector<Vec> f;
  for (int i = 0; i <= 300; ++i) {
    const double t = 3.0 * i / 300.0;
    f.push_back({8 * t * t, 2 * (t - 5) * (t - 5)});
  }
  for (int i = 1; i <= 200; ++i) {
    const double x = 3.0 + 2.0 * i / 200.0;
    f.push_back({4 * x * x + 36, (x - 5) * (x - 5) + 4});
  }
  return f;
}

}  // namespace

TEST(Nsga2, BadOptionsThrow) {
  const auto p = make_test_problem("zdt1", 2);
  Nsga2Options o;
  o.pop = 2;
  EXPECT_THROW(nsga2(p, o, serial(p)), std::invalid_argument);
  o = {};
  o.generations = 0;
  EXPECT_THROW(nsga2(p, o, serial(p)), std::invalid_argument);
  o = {};
  o.crossover_rate = 1.5;
  EXPECT_THROW(nsga2(p, o, serial(p)), std::invalid_argument);
}

TEST(Nsga2, SameSeedSameRunOtherSeedOtherRun) {
  const auto p = make_test_problem("zdt1", 5);
  Nsga2Options o;
  o.pop = 20;
  o.generations = 10;
  const auto a = nsga2(p, o, serial(p));
  const auto b = nsga2(p, o, serial(p));
  EXPECT_EQ(objectives(a.population), objectives(b.population));
  EXPECT_EQ(a.evaluations, 200);
  o.seed = 2;
  EXPECT_NE(objectives(nsga2(p, o, serial(p)).population), objectives(a.population));
}

TEST(Nsga2, Zdt1ConvergesToTheTrueFront) {
  const auto p = make_test_problem("zdt1", 30);
  Nsga2Options o;
  o.pop = 100;
  o.generations = 250;
  const auto r = nsga2(p, o, serial(p));
  const auto f = objectives(r.pareto);
  // True front: 0.876667 (physics.md §10); NSGA-II at 25 000 evaluations gets within 1 %.
  EXPECT_GT(hypervolume_2d(f, {1.1, 1.1}), 0.868);
  EXPECT_LT(igd(f, analytic_front("zdt1", 1000)), 0.01);
  const auto ref = support::reference_front("ZDT1");
  HULLOPT_REQUIRE_FRONT(ref, "ZDT1");
  EXPECT_LT(igd(f, ref), 0.01);
}

TEST(Nsga2, ConstrainedBinhKornFindsTheClosedFormFront) {
  const auto p = make_test_problem("binh-korn");
  Nsga2Options o;
  o.pop = 60;
  o.generations = 60;
  const auto r = nsga2(p, o, serial(p));
  for (const auto& ind : r.pareto) {
    const auto out = p.evaluate(ind.x, EvalContext{});
    EXPECT_LE(violation(out), 0.0);
  }
  // Front spans f1 in [0, 136]: an IGD below 1 % of that range.
  EXPECT_LT(igd(objectives(r.pareto), binh_korn_front()), 1.0);
}

TEST(Nsga2, SameResultWhateverTheNumberOfWorkers) {
  const auto p = make_test_problem("zdt3", 10);
  Nsga2Options o;
  o.pop = 24;
  o.generations = 8;
  ThreadPoolEvaluator one(1), four(4);
  Study s1(p, one, nullptr, FailurePolicy::infeasible);
  Study s4(p, four, nullptr, FailurePolicy::infeasible);
  const auto a = nsga2(p, o, s1.batch_fn());
  const auto b = nsga2(p, o, s4.batch_fn());
  EXPECT_EQ(objectives(a.population), objectives(b.population));
  EXPECT_EQ(objectives(a.pareto), objectives(b.pareto));
}

TEST(Moga, SameResultWhateverTheNumberOfWorkers) {
  const auto p = make_test_problem("binh-korn");
  MogaOptions o;
  o.pop = 16;
  o.generations = 8;
  ThreadPoolEvaluator one(1), three(3);
  Study s1(p, one, nullptr, FailurePolicy::infeasible);
  Study s3(p, three, nullptr, FailurePolicy::infeasible);
  const auto a = moga(p, o, s1.batch_fn());
  const auto b = moga(p, o, s3.batch_fn());
  EXPECT_EQ(objectives(a.population), objectives(b.population));
  EXPECT_EQ(objectives(a.pareto), objectives(b.pareto));
}

TEST(Moga, FitnessByHand) {
  // A(0,1), B(.5,.5), C(1,0) form the first front, D(1,1) the second. Normalized gaps to the
  // nearest neighbour are all sqrt(0.5), so each gets the full spread bonus 0.5; A and C are best
  // in an objective (+0.5). D is rank 2: 1/2, minus the penalty 10 * 0.1.
  std::vector<Individual> pop(4);
  pop[0].f = {0, 1};
  pop[1].f = {0.5, 0.5};
  pop[2].f = {1, 0};
  pop[3].f = {1, 1};
  pop[3].cv = 0.1;
  const auto fit = moga_fitness(pop, MogaOptions{});
  EXPECT_DOUBLE_EQ(fit[0], 2.0);
  EXPECT_DOUBLE_EQ(fit[1], 1.5);
  EXPECT_DOUBLE_EQ(fit[2], 2.0);
  EXPECT_DOUBLE_EQ(fit[3], 0.5 - 1.0);
}

TEST(Moga, BadOptionsThrow) {
  const auto p = make_test_problem("t1");
  MogaOptions o;
  o.pop = 1;
  EXPECT_THROW(moga(p, o, serial(p)), std::invalid_argument);
  o = {};
  o.mutation_rate = -0.1;
  EXPECT_THROW(moga(p, o, serial(p)), std::invalid_argument);
}

TEST(Moga, DefaultsAreThePapers) {
  const MogaOptions o;
  EXPECT_DOUBLE_EQ(o.crossover_rate, 1.0);
  EXPECT_DOUBLE_EQ(o.mutation_rate, 0.02);
  EXPECT_EQ(o.pop, 10u * 2u);
}

TEST(Moga, SameSeedSameRun) {
  const auto p = make_test_problem("t1");
  MogaOptions o;
  const auto a = moga(p, o, serial(p));
  const auto b = moga(p, o, serial(p));
  EXPECT_EQ(objectives(a.pareto), objectives(b.pareto));
  EXPECT_EQ(a.evaluations, 200);
}

TEST(Moga, PaperT1AtThePapersBudget) {
  // T1 (ZDT1, N = 2) at 100 N = 200 evaluations, median over 11 seeds. The true front has
  // hypervolume 0.876667; 20 ideally spread points would reach 0.8529 (physics.md §10).
  const auto p = make_test_problem("t1");
  std::vector<double> hv;
  for (std::uint64_t seed = 1; seed <= 11; ++seed) {
    MogaOptions o;
    o.seed = seed;
    hv.push_back(hypervolume_2d(objectives(moga(p, o, serial(p)).pareto), {1.1, 1.1}));
  }
  std::sort(hv.begin(), hv.end());
  EXPECT_GT(hv[5], 0.80);
}

TEST(Moga, ConstrainedBinhKornKeepsOnlyFeasibleDesigns) {
  const auto p = make_test_problem("binh-korn");
  MogaOptions o;
  o.pop = 40;
  o.generations = 40;
  const auto r = moga(p, o, serial(p));
  ASSERT_FALSE(r.pareto.empty());
  for (const auto& ind : r.pareto) EXPECT_LE(violation(p.evaluate(ind.x, EvalContext{})), 0.0);
  EXPECT_LT(igd(objectives(r.pareto), binh_korn_front()), 3.0);
}

TEST(Algorithms, FailedEvaluationsAreInfeasibleNotCrashes) {
  auto p = make_test_problem("zdt1", 4);
  auto inner = p.evaluate;
  p.evaluate = [inner](std::span<const double> x, const EvalContext& c) {
    if (x[1] > 0.5) throw std::runtime_error("solver diverged");
    return inner(x, c);
  };
  Nsga2Options o;
  o.pop = 20;
  o.generations = 5;
  const auto r = nsga2(p, o, serial(p));
  for (const auto& ind : r.pareto) EXPECT_LE(ind.x[1], 0.5);
  MogaOptions m;
  const auto r2 = moga(p, m, serial(p));
  for (const auto& ind : r2.pareto) EXPECT_LE(ind.x[1], 0.5);
}

TEST(Nsga2, TanakaAndOsyFrontsAreFeasibleAndOnTheirKnownBoundaries) {
  const auto tanaka = make_test_problem("tanaka");
  Nsga2Options o;
  o.pop = 60;
  o.generations = 80;
  const auto rt = nsga2(tanaka, o, serial(tanaka));
  ASSERT_GT(rt.pareto.size(), 10u);
  for (const auto& ind : rt.pareto) {
    const auto out = tanaka.evaluate(ind.x, EvalContext{});
    EXPECT_LE(violation(out), 0.0);
    // Tanaka's front lies on the boundary of its first constraint, C1 = 0 (g0 = -C1).
    // C1 spans about [-1, 19] over the box; a converged front sits within 0.1 of zero.
    EXPECT_GT(out.g[0], -0.1) << ind.x[0] << ", " << ind.x[1];
  }
  const auto osy = make_test_problem("osy");
  o.pop = 100;
  o.generations = 200;
  const auto ro = nsga2(osy, o, serial(osy));
  double f1_min = 0.0;
  for (const auto& ind : ro.pareto) {
    EXPECT_LE(violation(osy.evaluate(ind.x, EvalContext{})), 0.0);
    f1_min = std::min(f1_min, ind.f[0]);
  }
  // OSY's front reaches f1 = -274 (at x = (5, 1, 5, 0, 5, 0)), the least feasible f1; its end is
  // hard to reach, so within 10 % of it, and never below it.
  EXPECT_LT(f1_min, -0.9 * 274.0);
  EXPECT_GE(f1_min, -274.0 - 1e-9);
}
