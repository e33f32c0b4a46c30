#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>

#include "hullopt/optimizer/moga.hpp"
#include "hullopt/optimizer/nsga2.hpp"
#include "hullopt/optimizer/sqp.hpp"
#include "hullopt/optimizer/study.hpp"
#include "hullopt/optimizer/study_db.hpp"
#include "hullopt/optimizer/test_problems.hpp"
#include "test_support.hpp"

using namespace hullopt::opt;
namespace fs = std::filesystem;

namespace {

std::vector<Vec> objectives(const std::vector<Individual>& v) {
  std::vector<Vec> f;
  for (const auto& i : v) f.push_back(i.f);
  return f;
}

// Counts calls of the problem function and can simulate a crash after a number of them.
struct Counted {
  Problem p;
  std::shared_ptr<std::atomic<long>> calls = std::make_shared<std::atomic<long>>(0);
  long crash_after = -1;
  explicit Counted(Problem base) : p(std::move(base)) {
    auto inner = p.evaluate;
    auto n = calls;
    p.evaluate = [inner, n](std::span<const double> x, const EvalContext& c) {
      ++*n;
      return inner(x, c);
    };
  }
};

struct Crash {};

}  // namespace

TEST(StudyDb, VectorsRoundTripExactly) {
  std::mt19937_64 g(7);
  Vec v;
  for (int i = 0; i < 200; ++i)
    v.push_back(std::bit_cast<double>(g() & 0x7fefffffffffffffULL) * (i % 2 ? 1 : -1));
  EXPECT_EQ(vec_from_json(vec_to_json(v)), v);
  EXPECT_EQ(vec_from_json("[]"), Vec{});
  EXPECT_THROW(vec_from_json("[1,"), std::invalid_argument);
  EXPECT_EQ(design_key({0.0}), design_key({-0.0}));
  EXPECT_NE(design_key({1.0}), design_key({std::nextafter(1.0, 2.0)}));
}

TEST(StudyDb, StoresEvaluationsMetaAndGenerations) {
  const auto path = support::temp_path("db-basic.sqlite");
  {
    StudyDb db(path.string());
    db.set_meta("problem", "zdt1");
    Evaluation e;
    e.x = {0.1, 0.2};
    e.out.f = {1, 2};
    e.worker = 3;
    db.put_evaluation(e, 0);
    Evaluation bad;
    bad.x = {0.3, 0.4};
    bad.status = EvalStatus::failed;
    bad.error = "diverged";
    db.put_evaluation(bad, 1);
    db.put_generation({0, "[]", "state", 2});
  }
  StudyDb db(path.string());
  EXPECT_EQ(db.meta("problem").value(), "zdt1");
  EXPECT_FALSE(db.meta("nothing"));
  const auto evs = db.evaluations();
  ASSERT_EQ(evs.size(), 2u);
  EXPECT_EQ(evs[0].e.out.f, (Vec{1, 2}));
  EXPECT_EQ(evs[0].e.worker, 3);
  EXPECT_EQ(evs[1].e.status, EvalStatus::failed);
  EXPECT_EQ(evs[1].e.error, "diverged");
  EXPECT_EQ(evs[1].generation, 1);
  EXPECT_EQ(db.generation(0)->rng_state, "state");
  EXPECT_FALSE(db.generation(1));
}

TEST(StudyDb, NotADatabaseIsAnErrorNamingTheFile) {
  const auto path = support::temp_path("not-a-db.sqlite");
  std::ofstream(path) << "this is a text file, not a study database, and it is long enough\n";
  try {
    StudyDb db(path.string());
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
  }
}

TEST(Study, IdenticalDesignsAreNeverComputedTwice) {
  Counted c(make_test_problem("zdt1", 2));
  ThreadPoolEvaluator ev(2);
  const auto path = support::temp_path("cache.sqlite");
  {
    StudyDb db(path.string());
    Study s(c.p, ev, &db, FailurePolicy::infeasible);
    const auto r = s.evaluate({{0.1, 0.1}, {0.2, 0.2}, {0.1, 0.1}});
    EXPECT_EQ(*c.calls, 2);
    EXPECT_EQ(r[0].out.f, r[2].out.f);
    EXPECT_EQ(s.cached(), 1);
  }
  StudyDb db(path.string());
  Study s(c.p, ev, &db, FailurePolicy::infeasible);
  s.evaluate({{0.2, 0.2}, {0.3, 0.3}});
  EXPECT_EQ(*c.calls, 3);
  EXPECT_EQ(s.computed(), 1);
  EXPECT_EQ(db.count_evaluations(), 3);
}

TEST(Study, ResumeAfterACrashMidGenerationGivesTheUninterruptedResult) {
  const auto base = make_test_problem("zdt3", 6);
  Nsga2Options o;
  o.pop = 16;
  o.generations = 6;
  o.seed = 42;
  ThreadPoolEvaluator ev(3);

  Counted full(base);
  Study plain(full.p, ev, nullptr, FailurePolicy::infeasible);
  const auto expected = nsga2(full.p, o, plain.batch_fn(), plain.generation_recorder());

  const auto path = support::temp_path("resume.sqlite");
  long committed = 0;
  {
    // The crash: the batch function dies part-way through generation 3 (after 3 * 16 + 5
    // requests), as a killed process would; what was committed stays in the database.
    StudyDb db(path.string());
    ThreadPoolEvaluator serial(1);
    Study s(base, serial, &db, FailurePolicy::infeasible);
    long seen = 0;
    BatchFn crashing = [&](const std::vector<Vec>& xs) {
      std::vector<Evaluation> out;
      for (const auto& x : xs) {
        if (seen == 16 * 3 + 5) throw Crash{};
        out.push_back(s.evaluate({x})[0]);
        ++seen;
      }
      return out;
    };
    EXPECT_THROW(nsga2(base, o, crashing, s.generation_recorder()), Crash);
    committed = db.count_evaluations();
    EXPECT_GT(committed, 16 * 3);
    EXPECT_EQ(db.generations().size(), 3u);
  }
  StudyDb db(path.string());
  Counted resumed(base);
  Study s(resumed.p, ev, &db, FailurePolicy::infeasible);
  const auto got = nsga2(resumed.p, o, s.batch_fn(), s.generation_recorder());
  EXPECT_EQ(objectives(got.population), objectives(expected.population));
  EXPECT_EQ(objectives(got.pareto), objectives(expected.pareto));
  EXPECT_EQ(*resumed.calls, *full.calls - committed);  // nothing computed twice
  EXPECT_EQ(db.generations().size(), 6u);
}

TEST(Study, ResumeWithChangedSettingsIsDetected) {
  const auto p = make_test_problem("t1");
  const auto path = support::temp_path("changed.sqlite");
  ThreadPoolEvaluator ev(1);
  MogaOptions o;
  o.generations = 3;
  {
    StudyDb db(path.string());
    Study s(p, ev, &db, FailurePolicy::infeasible);
    moga(p, o, s.batch_fn(), s.generation_recorder());
  }
  StudyDb db(path.string());
  Study s(p, ev, &db, FailurePolicy::infeasible);
  o.seed = 99;
  EXPECT_THROW(moga(p, o, s.batch_fn(), s.generation_recorder()), std::runtime_error);
}

TEST(Study, FailurePolicies) {
  auto p = make_test_problem("zdt1", 2);
  auto flaky_calls = std::make_shared<std::atomic<int>>(0);
  auto inner = p.evaluate;
  p.evaluate = [inner, flaky_calls](std::span<const double> x, const EvalContext& c) {
    if (x[0] > 0.5 && (*flaky_calls)++ == 0) throw std::runtime_error("licence server busy");
    if (x[0] > 0.8) throw std::runtime_error("always fails");
    return inner(x, c);
  };
  ThreadPoolEvaluator ev(2);
  {
    Study s(p, ev, nullptr, FailurePolicy::retry_once);
    const auto r = s.evaluate({{0.6, 0}, {0.1, 0}});
    EXPECT_TRUE(r[0].ok());
    EXPECT_EQ(r[0].attempts, 2);
  }
  {
    Study s(p, ev, nullptr, FailurePolicy::infeasible);
    const auto r = s.evaluate({{0.9, 0}});
    EXPECT_EQ(r[0].error, "always fails");
    EXPECT_EQ(s.failed(), 1);
  }
  const auto path = support::temp_path("stop.sqlite");
  StudyDb db(path.string());
  Study s(p, ev, &db, FailurePolicy::stop);
  try {
    s.evaluate({{0.95, 0}, {0.2, 0}});
    FAIL();
  } catch (const StudyStopped& e) {
    EXPECT_NE(std::string(e.what()).find("always fails"), std::string::npos);
  }
  EXPECT_EQ(db.count_evaluations(), 2);  // the failure and the good one are both recorded
  EXPECT_THROW(failure_policy_from_string("ignore"), std::invalid_argument);
}

namespace {

// Runs `algo` on a study database, crashing (an exception out of the batch function, as a killed
// process would stop) after `crash_at` requests; returns how many evaluations were committed.
template <class Algo>
long crash_run(const Problem& p, const fs::path& path, long crash_at, Algo algo) {
  StudyDb db(path.string());
  ThreadPoolEvaluator serial(1);
  Study s(p, serial, &db, FailurePolicy::infeasible);
  long seen = 0;
  BatchFn crashing = [&](const std::vector<Vec>& xs) {
    std::vector<Evaluation> out;
    for (const auto& x : xs) {
      if (seen == crash_at) throw Crash{};
      out.push_back(s.evaluate({x})[0]);
      ++seen;
    }
    return out;
  };
  EXPECT_THROW(algo(crashing, s.generation_recorder()), Crash);
  return db.count_evaluations();
}

}  // namespace

TEST(Study, SqpResumesByReplayingFromTheDatabase) {
  const auto base = make_test_problem("hs71");
  Counted full(base);
  ThreadPoolEvaluator ev(2);
  Study plain(full.p, ev, nullptr, FailurePolicy::infeasible);
  const auto expected = sqp(full.p, SqpOptions{}, plain.batch_fn());
  const auto path = support::temp_path("sqp-resume.sqlite");
  const long committed = crash_run(base, path, 23, [&](const BatchFn& fn, const GenerationFn&) {
    return sqp(base, SqpOptions{}, fn);
  });
  // x0 = (1, 5, 5, 1) sits on bounds, where stencil points coincide with the centre: the study
  // computes those once, so fewer than 23 distinct designs were committed.
  EXPECT_GT(committed, 10);
  EXPECT_LE(committed, 23);
  StudyDb db(path.string());
  Counted resumed(base);
  Study s(resumed.p, ev, &db, FailurePolicy::infeasible);
  const auto got = sqp(resumed.p, SqpOptions{}, s.batch_fn());
  EXPECT_EQ(got.x, expected.x);
  EXPECT_EQ(got.f, expected.f);
  EXPECT_EQ(*resumed.calls, *full.calls - committed);
}

TEST(Study, MogaResumesToTheUninterruptedResult) {
  const auto base = make_test_problem("t6");
  MogaOptions o;
  o.pop = 10;
  o.generations = 6;
  o.seed = 3;
  Counted full(base);
  ThreadPoolEvaluator ev(2);
  Study plain(full.p, ev, nullptr, FailurePolicy::infeasible);
  const auto expected = moga(full.p, o, plain.batch_fn());
  const auto path = support::temp_path("moga-resume.sqlite");
  const long committed = crash_run(base, path, 37, [&](const BatchFn& fn, const GenerationFn& g) {
    return moga(base, o, fn, g);
  });
  StudyDb db(path.string());
  Counted resumed(base);
  Study s(resumed.p, ev, &db, FailurePolicy::infeasible);
  const auto got = moga(resumed.p, o, s.batch_fn(), s.generation_recorder());
  EXPECT_EQ(objectives(got.pareto), objectives(expected.pareto));
  EXPECT_EQ(objectives(got.population), objectives(expected.population));
  EXPECT_EQ(*resumed.calls, *full.calls - committed);
}
