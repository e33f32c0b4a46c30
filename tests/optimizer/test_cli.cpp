// The `hullopt optimize` command, run as a user would: JSON output, errors, export, and a study
// killed with SIGKILL mid-generation and resumed.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <cstdlib>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "hullopt/optimizer/study_db.hpp"
#include "test_support.hpp"

extern char** environ;

using namespace hullopt::opt;
namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

const std::string kBinary = std::string(HULLOPT_BINARY_DIR) + "/bin/hullopt";

struct Proc {
  pid_t pid = 0;
  fs::path out, err;
};

// Runs `hullopt optimize ARGS` (after a launcher such as mpirun, when given) in dir.
Proc spawn(const std::vector<std::string>& args, const fs::path& dir,
           const std::vector<std::string>& launcher = {}) {
  std::vector<std::string> all = launcher;
  all.push_back(kBinary);
  all.push_back("optimize");
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  Proc p{0, dir / "stdout.txt", dir / "stderr.txt"};
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addchdir_np(&fa, dir.c_str());
  posix_spawn_file_actions_addopen(&fa, 1, p.out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&fa, 2, p.err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  const int rc = posix_spawn(&p.pid, all[0].c_str(), &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  EXPECT_EQ(rc, 0) << "cannot start " << kBinary;
  return p;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

struct Done {
  int code = -1;
  std::string out, err;
};

Done finish(const Proc& p) {
  int status = 0;
  waitpid(p.pid, &status, 0);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(p.out), slurp(p.err)};
}

Done run(const std::vector<std::string>& args, const fs::path& dir) {
  return finish(spawn(args, dir));
}

fs::path fresh_dir(const std::string& name) {
  const auto d = support::temp_path(name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

#define HULLOPT_REQUIRE_BINARY() \
  if (!fs::exists(kBinary)) GTEST_SKIP() << kBinary << " not built"

}  // namespace

TEST(Cli, JsonForMultiObjectiveRuns) {
  HULLOPT_REQUIRE_BINARY();
  const auto dir = fresh_dir("cli-json");
  const auto r = run({"--problem", "zdt1", "--dim", "10", "--algorithm", "nsga2", "--pop", "20",
                      "--gens", "20", "--db", "s.sqlite", "--json", "--pick-weights", "1,0"},
                     dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = json::parse(r.out);  // exactly one JSON object on stdout
  EXPECT_EQ(j.at("evaluations").get<long>(), 400);
  // No approximation can beat the true front's 0.876667 (physics.md §10).
  EXPECT_LT(j.at("hypervolume").get<double>(), 0.876667);
  EXPECT_GT(j.at("hypervolume").get<double>(), 0.1);
  EXPECT_GT(j.at("igd").get<double>(), 0.0);
  // Weights (1, 0) pick the design with the least f1 on the front.
  double f1_min = 1e300;
  for (const auto& d : j.at("pareto")) f1_min = std::min(f1_min, d.at("f")[0].get<double>());
  EXPECT_EQ(j.at("pick_weighted").at("f")[0].get<double>(), f1_min);
}

TEST(Cli, JsonForSqp) {
  HULLOPT_REQUIRE_BINARY();
  const auto dir = fresh_dir("cli-sqp");
  const auto r = run(
      {"--problem", "hs71", "--algorithm", "sqp", "--db", "s.sqlite", "--json", "--workers", "3"},
      dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = json::parse(r.out);
  EXPECT_NEAR(j.at("best_f").get<double>(), 17.0140173, 1e-6);
  EXPECT_EQ(j.at("best_x").size(), 4u);
}

TEST(Cli, BadInputExitsWithTwoAndNamesIt) {
  HULLOPT_REQUIRE_BINARY();
  const auto dir = fresh_dir("cli-bad");
  auto r = run({"--problem", "zdt7", "--algorithm", "nsga2", "--db", "s.sqlite"}, dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("zdt7"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "s.sqlite"));  // nothing left behind
  r = run({"--problem", "zdt1", "--algorithm", "simplex", "--db", "s.sqlite"}, dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("simplex"), std::string::npos) << r.err;
  r = run({"--problem", "hs71", "--algorithm", "sqp", "--x0", "1,2", "--db", "s.sqlite"}, dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--x0"), std::string::npos) << r.err;
  r = run({"--db", "missing.sqlite", "--resume"}, dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("missing.sqlite"), std::string::npos) << r.err;
  ASSERT_EQ(run({"--problem", "t1", "--algorithm", "moga", "--db", "s.sqlite"}, dir).code, 0);
  r = run({"--problem", "t1", "--algorithm", "moga", "--db", "s.sqlite"}, dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--resume"), std::string::npos) << r.err;
  r = run({"--db", "s.sqlite", "--resume", "--seed", "7"}, dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--seed"), std::string::npos) << r.err;
}

TEST(Cli, ExportWritesCsvAndSvg) {
  HULLOPT_REQUIRE_BINARY();
  const auto dir = fresh_dir("cli-export");
  const auto r = run({"--problem", "binh-korn", "--algorithm", "nsga2", "--pop", "20", "--gens",
                      "5", "--db", "s.sqlite", "--csv", "out", "--svg", "front.svg"},
                     dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto csv = slurp(dir / "out" / "evaluations.csv");
  EXPECT_EQ(csv.rfind("id,generation,status,x0,x1,f0,f1,g0,g1,cv", 0), 0u) << csv.substr(0, 80);
  std::size_t lines = 0;
  for (char ch : csv) lines += ch == '\n';
  StudyDb db((dir / "s.sqlite").string());
  EXPECT_EQ(static_cast<long>(lines), db.count_evaluations() + 1);
  EXPECT_TRUE(fs::exists(dir / "out" / "pareto.csv"));
  EXPECT_NE(slurp(dir / "front.svg").find("<svg"), std::string::npos);
}

TEST(Cli, ExternalProgramProblem) {
  HULLOPT_REQUIRE_BINARY();
  const auto dir = fresh_dir("cli-exec");
  {
    std::ofstream d(dir / "sphere.sh");
    d << "#!/bin/sh\nawk 'NR>2{s+=($1-0.3)^2} END{printf \"f %.17g\\n\", s}' \"$1\" > \"$2\"\n";
  }
  fs::permissions(dir / "sphere.sh", fs::perms::owner_all);
  const auto r = run({"--problem", "exec:./sphere.sh", "--lower", "-1", "--upper", "1", "--dim",
                      "3", "--algorithm", "sqp", "--db", "s.sqlite", "--json", "--workers", "2"},
                     dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = json::parse(r.out);
  for (const auto& v : j.at("best_x")) EXPECT_NEAR(v.get<double>(), 0.3, 1e-5);
}

TEST(Cli, ProblemFileRunsAndItsFailuresAreRecorded) {
  HULLOPT_REQUIRE_BINARY();
  const auto dir = fresh_dir("cli-problem-file");
  fs::create_directories(dir / "model");
  {
    // Two objectives and one constraint g = 0.5 - x1 - x2 <= 0; designs with x1 > 0.7 fail.
    std::ofstream d(dir / "model" / "driver.sh");
    d << "#!/bin/sh\nawk 'NR>2{x[NR-3]=$1} END{ if (x[0] > 0.7) { print \"fail unstable\"; exit }"
         " printf \"f %.17g\\nf %.17g\\ng %.17g\\n\", x[0], 1 - x[1], 0.5 - x[0] - x[1] }'"
         " \"$1\" > \"$2\"\n";
  }
  fs::permissions(dir / "model" / "driver.sh", fs::perms::owner_all);
  std::ofstream(dir / "model" / "problem.toml")
      << "program = \"./driver.sh\"\nlower = [0, 0]\nupper = [1, 1]\nobjectives = 2\n"
         "inequalities = 1\nworkdir = \"runs\"\n";
  const auto r = run({"--problem-file", "model/problem.toml", "--algorithm", "nsga2", "--pop", "12",
                      "--gens", "4", "--db", "s.sqlite", "--json", "--workers", "2"},
                     dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = json::parse(r.out);
  EXPECT_EQ(j.at("evaluations").get<long>(), 48);
  for (const auto& d : j.at("pareto")) {
    const double x1 = d.at("x")[0].get<double>(), x2 = d.at("x")[1].get<double>();
    EXPECT_LE(x1, 0.7);
    EXPECT_GE(x1 + x2, 0.5);  // feasible
  }
  bool saw_failure = false;
  for (const auto& e : StudyDb((dir / "s.sqlite").string()).evaluations())
    if (!e.e.ok()) {
      saw_failure = true;
      EXPECT_NE(e.e.error.find("unstable"), std::string::npos) << e.e.error;
    }
  EXPECT_TRUE(saw_failure);
  // Resuming the finished study recomputes nothing.
  const auto again = run({"--db", "s.sqlite", "--resume", "--json"}, dir);
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_EQ(json::parse(again.out).at("computed").get<long>(), 0);
  EXPECT_EQ(json::parse(again.out).at("pareto"), j.at("pareto"));
}

TEST(Cli, KilledMidGenerationThenResumedGivesTheUninterruptedResult) {
  HULLOPT_REQUIRE_BINARY();
  const auto dir = fresh_dir("cli-kill");
  const std::vector<std::string> study = {"--problem",   "zdt3",  "--dim",  "6",
                                          "--algorithm", "nsga2", "--pop",  "12",
                                          "--gens",      "8",     "--seed", "11"};
  auto with = [&](std::vector<std::string> extra) {
    auto a = study;
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  };
  const auto whole = run(with({"--db", "whole.sqlite", "--json"}), dir);
  ASSERT_EQ(whole.code, 0) << whole.err;

  // Slow evaluations on two workers; SIGKILL once generation 2 is part-way done.
  auto victim = spawn(with({"--db", "cut.sqlite", "--workers", "2", "--eval-delay-ms", "40"}), dir);
  long committed = 0;
  for (int i = 0; i < 4000 && committed < 12 * 2 + 5; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    if (!fs::exists(dir / "cut.sqlite")) continue;
    try {
      committed = StudyDb((dir / "cut.sqlite").string()).count_evaluations();
    } catch (const std::exception&) {
      // the file is being created
    }
  }
  kill(victim.pid, SIGKILL);
  int status = 0;
  waitpid(victim.pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the run finished before it could be killed";
  committed = StudyDb((dir / "cut.sqlite").string()).count_evaluations();
  EXPECT_LT(committed, 12 * 8);

  const auto resumed = run({"--db", "cut.sqlite", "--resume", "--json", "--workers", "3"}, dir);
  ASSERT_EQ(resumed.code, 0) << resumed.err;
  const auto a = json::parse(whole.out), b = json::parse(resumed.out);
  for (const char* key : {"evaluations", "hypervolume", "igd", "pareto", "pick", "pareto_size"})
    EXPECT_EQ(a.at(key), b.at(key)) << key;
  // Nothing computed twice: the resumed run computed exactly what the killed one had not committed.
  EXPECT_EQ(b.at("computed").get<long>() + committed, a.at("computed").get<long>());
  EXPECT_EQ(b.at("stored_evaluations"), a.at("stored_evaluations"));
}

#if defined(HULLOPT_TEST_MPIEXEC)
TEST(Cli, MpiMasterWorkerGivesTheThreadPoolResult) {
  HULLOPT_REQUIRE_BINARY();
  const auto dir = fresh_dir("cli-mpi");
  const std::vector<std::string> study = {"--problem", "zdt3", "--dim",  "6", "--algorithm", "moga",
                                          "--pop",     "12",   "--gens", "5", "--json"};
  auto with = [&](std::vector<std::string> extra) {
    auto a = study;
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  };
  const auto local = run(with({"--db", "local.sqlite"}), dir);
  ASSERT_EQ(local.code, 0) << local.err;
  // OpenMPI refuses root unless told; the test may run as root in a container.
  setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 1);
  setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 1);
  // OpenMPI's runtime leaks at exit, from plug-ins unloaded before LeakSanitizer reports (so no
  // suppression can name them). Under a sanitizer build, leak checking is off for the ranks only;
  // every other AddressSanitizer check stays on, and our code's leaks are covered by the other tests.
  if (const char* asan = std::getenv("ASAN_OPTIONS")) {
    std::string options = asan;
    options += ":detect_leaks=0";
    setenv("ASAN_OPTIONS", options.c_str(), 1);
  }
  const auto mpi = finish(spawn(with({"--db", "mpi.sqlite", "--mpi"}), dir,
                                {HULLOPT_TEST_MPIEXEC, "-np", "3", "--oversubscribe"}));
  ASSERT_EQ(mpi.code, 0) << mpi.err;
  const auto a = json::parse(local.out), b = json::parse(mpi.out);
  for (const char* key : {"evaluations", "hypervolume", "igd", "pareto", "computed"})
    EXPECT_EQ(a.at(key), b.at(key)) << key;
  // The evaluations ran on ranks 1 and 2.
  for (const auto& r : StudyDb((dir / "mpi.sqlite").string()).evaluations())
    EXPECT_TRUE(r.e.worker == 1 || r.e.worker == 2) << r.e.worker;
}
#endif
