#include <gtest/gtest.h>

#include <cmath>

#include "hullopt/optimizer/evaluator.hpp"
#include "hullopt/optimizer/sqp.hpp"
#include "hullopt/optimizer/study.hpp"
#include "hullopt/optimizer/test_problems.hpp"

using namespace hullopt::opt;

namespace {

struct Counting {
  const Problem& p;
  std::vector<std::size_t> batch_sizes;
  BatchFn fn() {
    return [this](const std::vector<Vec>& xs) {
      batch_sizes.push_back(xs.size());
      std::vector<Evaluation> out;
      for (const auto& x : xs) out.push_back(evaluate_once(p, x, EvalContext{}));
      return out;
    };
  }
};

}  // namespace

TEST(Sqp, Hs71ReachesTheKnownOptimum) {
  const auto p = make_test_problem("hs71");
  Counting c{p, {}};
  const auto r = sqp(p, SqpOptions{}, c.fn());
  // Hock & Schittkowski: f* = 17.0140173 at (1, 4.7429996, 3.8211499, 1.3794082).
  EXPECT_NEAR(r.f, 17.0140173, 1e-6) << r.stop_reason;
  EXPECT_NEAR(r.x[0], 1.0, 1e-5);
  EXPECT_NEAR(r.x[1], 4.7429996, 1e-5);
  EXPECT_NEAR(r.x[2], 3.8211499, 1e-5);
  EXPECT_NEAR(r.x[3], 1.3794082, 1e-5);
  EXPECT_LT(r.cv, 1e-6);
  // Every gradient's stencil arrives as one batch (2 n, plus the centre when it is new).
  bool saw_stencil = false;
  for (auto n : c.batch_sizes) saw_stencil = saw_stencil || n == 8 || n == 9;
  EXPECT_TRUE(saw_stencil);
}

TEST(Sqp, RosenbrockUnconstrainedAndConstrained) {
  const auto p = make_test_problem("rosenbrock", 2);
  Counting c{p, {}};
  const auto r = sqp(p, SqpOptions{}, c.fn());
  EXPECT_NEAR(r.x[0], 1.0, 1e-4) << r.stop_reason;
  EXPECT_NEAR(r.x[1], 1.0, 1e-4);
  EXPECT_LT(r.f, 1e-8);

  const auto pc = make_test_problem("rosenbrock-c");
  Counting cc{pc, {}};
  const auto rc = sqp(pc, SqpOptions{}, cc.fn());
  EXPECT_NEAR(rc.x[0], 1.0, 1e-4) << rc.stop_reason;
  EXPECT_NEAR(rc.x[1], 1.0, 1e-4);
  EXPECT_LT(rc.cv, 1e-6);
}

TEST(Sqp, SameResultWhateverTheNumberOfWorkers) {
  const auto p = make_test_problem("hs71");
  ThreadPoolEvaluator one(1), three(3);
  Study s1(p, one, nullptr, FailurePolicy::infeasible);
  Study s3(p, three, nullptr, FailurePolicy::infeasible);
  const auto a = sqp(p, SqpOptions{}, s1.batch_fn());
  const auto b = sqp(p, SqpOptions{}, s3.batch_fn());
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.evaluations, b.evaluations);
}

TEST(Sqp, BudgetAndFailuresStopCleanly) {
  const auto p = make_test_problem("hs71");
  SqpOptions o;
  o.max_evaluations = 20;
  Counting c{p, {}};
  const auto r = sqp(p, o, c.fn());
  EXPECT_LE(r.evaluations, 20);
  EXPECT_NE(r.stop_reason.find("budget"), std::string::npos) << r.stop_reason;

  auto bad = make_test_problem("rosenbrock", 2);
  bad.evaluate = [](std::span<const double> x, const EvalContext&) -> Outcome {
    if (x[0] > -1.0) throw std::runtime_error("mesh failed");
    return Outcome{{x[0] * x[0]}, {}, {}, {}};
  };
  Counting cb{bad, {}};
  const auto rb = sqp(bad, SqpOptions{}, cb.fn());
  EXPECT_NE(rb.stop_reason.find("mesh failed"), std::string::npos) << rb.stop_reason;
}

TEST(Sqp, BadInputThrows) {
  const auto p = make_test_problem("zdt1", 2);
  Counting c{p, {}};
  EXPECT_THROW(sqp(p, SqpOptions{}, c.fn()), std::invalid_argument);
  const auto h = make_test_problem("hs71");
  SqpOptions o;
  o.x0 = {1, 2};
  EXPECT_THROW(sqp(h, o, c.fn()), std::invalid_argument);
  o = {};
  o.fd_step = 0;
  EXPECT_THROW(sqp(h, o, c.fn()), std::invalid_argument);
}

TEST(Sqp, StopPolicyAndEngineErrorsPropagateThroughNlopt) {
  // NLopt's C++ wrapper swallows exceptions thrown in callbacks; ours must come through.
  auto p = make_test_problem("rosenbrock", 2);
  p.evaluate = [](std::span<const double>, const EvalContext&) -> Outcome {
    throw std::runtime_error("licence expired");
  };
  ThreadPoolEvaluator ev(1);
  Study s(p, ev, nullptr, FailurePolicy::stop);
  EXPECT_THROW(sqp(p, SqpOptions{}, s.batch_fn()), StudyStopped);
  const auto q = make_test_problem("hs71");
  BatchFn broken = [](const std::vector<Vec>&) -> std::vector<Evaluation> {
    throw std::runtime_error("database is locked");
  };
  EXPECT_THROW(sqp(q, SqpOptions{}, broken), std::runtime_error);
}

TEST(Sqp, ForwardDifferencesAlsoConvergeWithHalfTheStencil) {
  SqpOptions o;
  o.scheme = FdScheme::forward;
  const auto p = make_test_problem("hs71");
  Counting c{p, {}};
  const auto r = sqp(p, o, c.fn());
  EXPECT_NEAR(r.f, 17.0140173, 1e-5) << r.stop_reason;
  EXPECT_LT(r.cv, 1e-6);
  for (auto n : c.batch_sizes) EXPECT_LE(n, 5u);  // N stencil points plus the centre
  const auto pc = make_test_problem("rosenbrock-c");
  Counting cc{pc, {}};
  const auto rc = sqp(pc, o, cc.fn());
  EXPECT_NEAR(rc.x[0], 1.0, 1e-3) << rc.stop_reason;
  EXPECT_NEAR(rc.x[1], 1.0, 1e-3);
}

TEST(Sqp, AbsoluteStepToleranceStopsACreepingIterateEarlier) {
  const auto p = make_test_problem("rosenbrock", 2);
  Counting full{p, {}};
  const auto r_full = sqp(p, SqpOptions{}, full.fn());
  SqpOptions o;
  o.xtol_abs = 1e-3;
  Counting early{p, {}};
  const auto r = sqp(p, o, early.fn());
  EXPECT_EQ(r.stop_reason, "xtol reached");
  EXPECT_LT(r.evaluations, r_full.evaluations);
  // A step under 1e-3 in both variables near a superlinearly converging optimum: x is close.
  EXPECT_NEAR(r.x[0], 1.0, 1e-2);
  EXPECT_NEAR(r.x[1], 1.0, 2e-2);
  o.xtol_abs = -1.0;
  EXPECT_THROW(sqp(p, o, early.fn()), std::invalid_argument);
}
