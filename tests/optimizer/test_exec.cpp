#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "hullopt/optimizer/evaluator.hpp"
#include "hullopt/optimizer/exec_problem.hpp"
#include "hullopt/optimizer/test_problems.hpp"
#include "test_support.hpp"

using namespace hullopt::opt;
namespace fs = std::filesystem;

namespace {

// A user's driver: ZDT1 in two variables, in awk, failing on purpose for x1 > 0.95.
fs::path write_driver(const fs::path& dir, const std::string& body) {
  fs::create_directories(dir);
  const auto p = dir / "driver.sh";
  std::ofstream(p) << "#!/bin/sh\n" << body;
  fs::permissions(p, fs::perms::owner_all);
  return p;
}

const char* kZdt1Driver =
    "awk 'NR==2{n=$1} NR>2{x[NR-3]=$1} END{"
    " if (x[0] > 0.95) { print \"fail x1 out of the valid range\"; exit }"
    " g = 1 + 9 * x[1]; printf \"# ZDT1\\nf %.17g\\nf %.17g\\n\", x[0], g * (1 - sqrt(x[0] / g)) }'"
    " \"$1\" > \"$2\"\n";

}  // namespace

TEST(ExecFormats, DesignAndResultText) {
  EXPECT_EQ(format_design({0.5, 0.25}, 2, 1, 0), "hullopt-design 1\n2 2 1 0\n0.5\n0.25\n");
  const auto o = parse_result("# comment\nf 1.5\nf -2\n\ng 0.25\n", 2, 1, 0);
  EXPECT_EQ(o.f, (Vec{1.5, -2}));
  EXPECT_EQ(o.g, (Vec{0.25}));
  try {
    parse_result("fail mesh too coarse\n", 2, 0, 0);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("mesh too coarse"), std::string::npos);
  }
  EXPECT_THROW(parse_result("f 1\n", 2, 0, 0), std::runtime_error);
  EXPECT_THROW(parse_result("f one\nf 2\n", 2, 0, 0), std::runtime_error);
  EXPECT_THROW(parse_result("q 1\n", 1, 0, 0), std::runtime_error);
}

TEST(ExecProblem, RunsTheProgramAndMatchesTheInProcessProblem) {
  const auto dir = support::temp_path("exec-zdt1");
  ExecSpec spec;
  spec.program = write_driver(dir, kZdt1Driver).string();
  spec.lower = {0, 0};
  spec.upper = {1, 1};
  spec.n_obj = 2;
  spec.workdir = (dir / "runs").string();
  const auto p = make_exec_problem(spec);
  const auto ref = make_test_problem("zdt1", 2);
  ThreadPoolEvaluator pool(2);
  const std::vector<Vec> xs = {{0.1, 0.2}, {0.5, 0.0}, {0.99, 0.3}, {0.3, 0.7}};
  const auto r = evaluate_all(pool, p, xs);
  for (std::size_t i : {0u, 1u, 3u}) {
    ASSERT_TRUE(r[i].ok()) << r[i].error;
    const auto want = ref.evaluate(xs[i], EvalContext{});
    EXPECT_NEAR(r[i].out.f[0], want.f[0], 1e-14);
    EXPECT_NEAR(r[i].out.f[1], want.f[1], 1e-13);
  }
  EXPECT_EQ(r[2].status, EvalStatus::failed);
  EXPECT_NE(r[2].error.find("x1 out of the valid range"), std::string::npos) << r[2].error;
}

TEST(ExecProblem, TimeoutKillsTheProgram) {
  const auto dir = support::temp_path("exec-slow");
  ExecSpec spec;
  spec.program = write_driver(dir, "sleep 30\necho 'f 1' > \"$2\"\n").string();
  spec.lower = {0};
  spec.upper = {1};
  spec.workdir = (dir / "runs").string();
  const auto p = make_exec_problem(spec);
  ThreadPoolEvaluator pool(1, 0.3);
  const auto r = evaluate_all(pool, p, {{0.5}});
  EXPECT_EQ(r[0].status, EvalStatus::timeout);
}

TEST(ExecProblem, ExitStatusAndMissingProgramAreFailures) {
  const auto dir = support::temp_path("exec-bad");
  ExecSpec spec;
  spec.program = write_driver(dir, "echo 'solver diverged at step 12' >&2\nexit 3\n").string();
  spec.lower = {0};
  spec.upper = {1};
  spec.workdir = (dir / "runs").string();
  ThreadPoolEvaluator pool(1);
  auto r = evaluate_all(pool, make_exec_problem(spec), {{0.5}});
  EXPECT_NE(r[0].error.find("exited with status 3"), std::string::npos) << r[0].error;
  EXPECT_NE(r[0].error.find("solver diverged at step 12"), std::string::npos) << r[0].error;
  spec.program = (dir / "no-such-program").string();
  r = evaluate_all(pool, make_exec_problem(spec), {{0.5}});
  EXPECT_EQ(r[0].status, EvalStatus::failed);
  EXPECT_NE(r[0].error.find("no-such-program"), std::string::npos) << r[0].error;
}

TEST(ExecProblem, ProblemFile) {
  const auto dir = support::temp_path("exec-file");
  write_driver(dir, kZdt1Driver);
  const auto file = dir / "problem.toml";
  std::ofstream(file) << "program = \"./driver.sh\"\nlower = [0, 0]\nupper = [1, 1]\n"
                         "objectives = 2\nworkdir = \"runs\"\n";
  const auto spec = load_exec_spec(file.string());
  EXPECT_EQ(spec.program, (dir / "driver.sh").string());
  EXPECT_EQ(spec.n_obj, 2u);
  EXPECT_EQ(spec.upper, (Vec{1, 1}));
  std::ofstream(file) << "program = \"./driver.sh\"\nlower = [0, 0]\nupper = [1, 1]\n"
                         "objective = 2\n";
  try {
    load_exec_spec(file.string());
    FAIL();
  } catch (const std::invalid_argument& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("'objective'"), std::string::npos) << w;
    EXPECT_NE(w.find("line 4"), std::string::npos) << w;
    EXPECT_NE(w.find(file.string()), std::string::npos) << w;
  }
  std::ofstream(file) << "program = \"./driver.sh\"\nlower = [0, 0]\nupper = [1]\n";
  EXPECT_THROW(load_exec_spec(file.string()), std::invalid_argument);
}
