#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <set>
#include <thread>

#include "hullopt/optimizer/evaluator.hpp"
#include "hullopt/optimizer/test_problems.hpp"

using namespace hullopt::opt;

namespace {

std::vector<Vec> grid(std::size_t n, std::size_t dim) {
  std::vector<Vec> xs;
  for (std::size_t i = 0; i < n; ++i) xs.push_back(Vec(dim, static_cast<double>(i) / n));
  return xs;
}

}  // namespace

TEST(Evaluator, PoolGivesTheSerialResultsInOrder) {
  const auto p = make_test_problem("zdt1", 3);
  const auto xs = grid(37, 3);
  ThreadPoolEvaluator serial(1), pool(4);
  const auto a = evaluate_all(serial, p, xs);
  const auto b = evaluate_all(pool, p, xs);
  ASSERT_EQ(b.size(), xs.size());
  std::set<int> workers;
  for (std::size_t i = 0; i < xs.size(); ++i) {
    EXPECT_EQ(b[i].x, xs[i]);
    EXPECT_EQ(a[i].out.f, b[i].out.f);
    EXPECT_TRUE(b[i].ok());
    workers.insert(b[i].worker);
  }
  for (int w : workers) EXPECT_TRUE(w >= 0 && w < 4);
  EXPECT_THROW(ThreadPoolEvaluator(0), std::invalid_argument);
}

TEST(Evaluator, ExceptionsAndNonFiniteResultsAreFailuresWithReasons) {
  auto p = make_test_problem("zdt1", 2);
  p.evaluate = [](std::span<const double> x, const EvalContext&) -> Outcome {
    if (x[0] < 0.3) throw std::runtime_error("grid quality gate failed");
    if (x[0] < 0.6) return Outcome{{1.0, std::nan("")}, {}, {}, {}};
    return Outcome{{1.0}, {}, {}, {}};
  };
  ThreadPoolEvaluator pool(2);
  const auto r = evaluate_all(pool, p, {{0.1, 0}, {0.5, 0}, {0.9, 0}});
  EXPECT_EQ(r[0].status, EvalStatus::failed);
  EXPECT_EQ(r[0].error, "grid quality gate failed");
  EXPECT_EQ(r[1].error, "non-finite objective 1");
  EXPECT_NE(r[2].error.find("1 objectives returned, the problem has 2"), std::string::npos);
}

TEST(Evaluator, TimeoutMarksTheEvaluationAndRaisesItsCancelFlag) {
  auto p = make_test_problem("zdt1", 2);
  auto inner = p.evaluate;
  p.evaluate = [inner](std::span<const double> x, const EvalContext& c) {
    if (x[0] > 0.5) {
      // A well-behaved slow code: gives up when asked to.
      for (int i = 0; i < 1000 && !c.cancelled(); ++i)
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
      if (c.cancelled()) throw std::runtime_error("cancelled");
    }
    return inner(x, c);
  };
  ThreadPoolEvaluator pool(2, 0.3);
  const auto r = evaluate_all(pool, p, {{0.1, 0}, {0.9, 0}, {0.2, 0}});
  EXPECT_TRUE(r[0].ok());
  EXPECT_EQ(r[1].status, EvalStatus::timeout);
  EXPECT_NE(r[1].error.find("timed out"), std::string::npos);
  EXPECT_TRUE(r[2].ok());
}

TEST(Evaluator, CallbackExceptionPropagates) {
  const auto p = make_test_problem("zdt1", 2);
  ThreadPoolEvaluator pool(2);
  EXPECT_THROW(pool.run(p, grid(6, 2),
                        [](std::size_t, Evaluation) { throw std::runtime_error("disk full"); }),
               std::runtime_error);
}

TEST(Evaluator, PoolRunsEvaluationsConcurrently) {
  // Each evaluation waits until all four have started: only a pool that runs four at once lets
  // every one of them see the others (the wait gives up after 10 s so a failure cannot hang).
  auto arrived = std::make_shared<std::atomic<int>>(0);
  auto p = make_test_problem("zdt1", 2);
  auto inner = p.evaluate;
  p.evaluate = [inner, arrived](std::span<const double> x, const EvalContext& c) {
    ++*arrived;
    for (int i = 0; i < 10000 && *arrived < 4; ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    if (*arrived < 4) throw std::runtime_error("ran alone");
    return inner(x, c);
  };
  ThreadPoolEvaluator pool(4);
  for (const auto& e : evaluate_all(pool, p, grid(4, 2))) EXPECT_TRUE(e.ok()) << e.error;
}
