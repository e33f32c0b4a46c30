// `hullopt study` end to end on a tiny, cheap study (objectives OSA and wetted surface, which need
// no CFD): a run killed with SIGKILL and resumed reaches the uninterrupted run's result without
// recomputing a finished evaluation; report, pick and export on the result.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <thread>

#include "hullopt/optimizer/problem.hpp"
#include "hullopt/optimizer/study_db.hpp"
#include "hullopt/study/pipeline.hpp"
#include "run_hullopt.hpp"

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

const std::string kBinary = std::string(HULLOPT_BINARY_DIR) + "/bin/hullopt";

using Result = hullopt::test::CommandResult;

Result run(const std::string& args) {
  return hullopt::test::run_hullopt(args);
}

// The last line of a --json run is the summary.
json summary_of(const std::string& out) {
  const auto end = out.find_last_not_of('\n');
  const auto start = out.rfind('\n', end);
  return json::parse(out.substr(start == std::string::npos ? 0 : start + 1, end + 1));
}

std::string fmt_number(int n) {
  char b[16];
  std::snprintf(b, sizeof b, "%04d", n);
  return b;
}

fs::path fresh(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / "hullopt_test_study_cli" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string hull(const char* name) {
  return std::string(HULLOPT_SOURCE_DIR) + "/examples/hulls/" + name;
}

fs::path write_study(const fs::path& dir, const std::string& output,
                     const std::string& extra = "") {
  const fs::path f = dir / (output + ".toml");
  std::ofstream(f) << "[study]\nname = \"tiny\"\noutput = \"" << output << "\"\n"
                   << "[[parents]]\nname = \"V\"\nfile = \"" << hull("tanker_v.igs") << "\"\n"
                   << "[[parents]]\nname = \"U\"\nfile = \"" << hull("tanker_u.igs") << "\"\n"
                   << "[design]\nT = [0.0, 1.0]\ndCp = 0.0\ndLp = 0.0\n"
                   << "[objectives]\nminimize = [\"OSA\", \"wetted_surface\"]\n"
                   << "[optimizer]\nalgorithm = \"moga\"\npop = 4\ngenerations = 4\nseed = 3\n"
                   << extra;
  return f;
}

// Each stored evaluation, by design vector: status and values.
std::map<std::vector<double>, std::string> rows(const fs::path& db) {
  std::map<std::vector<double>, std::string> m;
  for (const auto& r : hullopt::opt::StudyDb(db.string()).evaluations())
    m[r.e.x] = std::string(hullopt::opt::to_string(r.e.status)) +
               hullopt::opt::vec_to_json(r.e.out.f) + hullopt::opt::vec_to_json(r.e.out.g);
  return m;
}

}  // namespace

TEST(StudyCli, KilledMidRunThenResumedGivesTheUninterruptedResult) {
  const fs::path dir = fresh("kill");
  const auto whole = run("study run " + write_study(dir, "whole").string() + " --json --workers 2");
  ASSERT_EQ(whole.code, 0) << whole.err << whole.out;
  const json a = summary_of(whole.out);
  ASSERT_FALSE(a.at("pareto").empty());

  // The same study, slowed down, killed once some evaluations are committed.
  const fs::path cut_file = write_study(dir, "cut");
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const std::string f = cut_file.string();
    const int null = ::open("/dev/null", O_WRONLY);
    dup2(null, 1);
    dup2(null, 2);
    execl(kBinary.c_str(), kBinary.c_str(), "study", "run", f.c_str(), "--workers", "2",
          "--eval-delay-ms", "400", static_cast<char*>(nullptr));
    _exit(127);
  }
  const fs::path db = dir / "cut" / "study.sqlite";
  long committed = 0;
  for (int i = 0; i < 6000 && committed < 7; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    if (!fs::exists(db)) continue;
    try {
      committed = hullopt::opt::StudyDb(db.string()).count_evaluations();
    } catch (const std::exception&) {
      // being created
    }
  }
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the run ended before it was killed";
  committed = hullopt::opt::StudyDb(db.string()).count_evaluations();
  const auto before = rows(db);

  // Without --resume the folder is refused, naming the flag.
  const auto refused = run("study run " + cut_file.string());
  EXPECT_EQ(refused.code, 2);
  EXPECT_NE(refused.err.find("--resume"), std::string::npos) << refused.err;

  const auto resumed = run("study run " + cut_file.string() + " --resume --json --workers 1");
  ASSERT_EQ(resumed.code, 0) << resumed.err;
  const json b = summary_of(resumed.out);
  EXPECT_EQ(a.at("pareto"), b.at("pareto"));  // design numbers, x and f
  EXPECT_EQ(a.at("evaluations"), b.at("evaluations"));
  EXPECT_EQ(a.at("stored_evaluations"), b.at("stored_evaluations"));
  // Nothing finished was computed again: the resumed run computed only what was not committed.
  EXPECT_EQ(b.at("computed").get<long>() + committed, a.at("computed").get<long>());
  const auto after = rows(db);
  for (const auto& [x, v] : before) EXPECT_EQ(after.at(x), v);
  EXPECT_EQ(after, rows(dir / "whole" / "study.sqlite"));
  // Every progress line before the summary is JSON too.
  std::istringstream lines(resumed.out);
  std::string line;
  int events = 0, resumed_events = 0;
  json last_resumed;
  while (std::getline(lines, line))
    if (!line.empty()) {
      const auto j = json::parse(line);
      if (j.at("event") == "evaluation") {
        ++events;
        last_resumed = j;
      }
      if (j.at("event") == "resumed") {
        ++resumed_events;
        EXPECT_EQ(j.at("stored_evaluations").get<long>(), committed);
      }
    }
  EXPECT_EQ(events, b.at("computed").get<int>());
  EXPECT_EQ(resumed_events, 1);
  // The resumed run's progress counts what the database answered too: its last line shows the
  // uninterrupted run's state (done, infeasible, failed, best), not only this run's share.
  json last_whole;
  std::istringstream whole_lines(whole.out);
  while (std::getline(whole_lines, line))
    if (!line.empty()) {
      const auto j = json::parse(line);
      if (j.at("event") == "evaluation") last_whole = j;
    }
  ASSERT_FALSE(last_resumed.is_null());
  ASSERT_FALSE(last_whole.is_null());
  for (const char* key : {"done", "infeasible", "failed", "best"})
    EXPECT_EQ(last_resumed.at(key), last_whole.at(key)) << key;

  // A changed study is not resumed into the old results.
  const fs::path changed = write_study(dir, "cut", "mutation_rate = 0.1\n");
  const auto differs = run("study run " + changed.string() + " --resume");
  EXPECT_EQ(differs.code, 2);
  EXPECT_NE(differs.err.find("[optimizer]"), std::string::npos) << differs.err;
}

TEST(StudyCli, ReportPickAndExport) {
  const fs::path dir = fresh("results");
  const auto r = run("study run " + write_study(dir, "s").string() + " --workers 2");
  ASSERT_EQ(r.code, 0) << r.err;
  const fs::path out = dir / "s";

  // The summary's front is the non-dominated set of every stored feasible design, the parents
  // (evaluated before the optimizer starts) included: checked here by brute force.
  {
    std::ifstream sj(out / "summary.json");
    const json summary = json::parse(sj);
    std::vector<std::vector<double>> feasible;
    for (const auto& se : hullopt::opt::StudyDb((out / "study.sqlite").string()).evaluations())
      if (se.e.ok() && hullopt::opt::violation(se.e.out) == 0.0) feasible.push_back(se.e.out.f);
    std::set<std::vector<double>> front;
    for (const auto& a : feasible) {
      bool dominated = false;
      for (const auto& b : feasible)
        dominated = dominated || (b[0] <= a[0] && b[1] <= a[1] && b != a);
      if (!dominated) front.insert(a);
    }
    std::set<std::vector<double>> reported;
    for (const auto& m : summary.at("pareto"))
      reported.insert(m.at("f").get<std::vector<double>>());
    EXPECT_EQ(reported, front);
    bool parent_t0_evaluated = false;
    for (const auto& se : hullopt::opt::StudyDb((out / "study.sqlite").string()).evaluations())
      parent_t0_evaluated = parent_t0_evaluated || se.e.x == std::vector<double>{0.0};
    EXPECT_TRUE(parent_t0_evaluated);
  }

  const auto rep = run("study report " + out.string());
  ASSERT_EQ(rep.code, 0) << rep.err;
  std::ifstream in(out / "report.html");
  const std::string html((std::istreambuf_iterator<char>(in)), {});
  EXPECT_NE(html.find("<svg"), std::string::npos);
  EXPECT_NE(html.find("Pareto"), std::string::npos);
  EXPECT_NE(html.find(">V<"), std::string::npos);      // parents marked
  EXPECT_EQ(html.find("<script"), std::string::npos);  // self-contained: no scripts, no links out
  EXPECT_EQ(html.find("src="), std::string::npos);
  EXPECT_EQ(html.find("href="), std::string::npos);

  const auto pick = run("study pick " + out.string() + " --json");
  ASSERT_EQ(pick.code, 0) << pick.err;
  const json p = json::parse(pick.out);
  const int n = p.at("design").get<int>();
  bool on_front = false;
  for (const auto& m : p.at("pareto")) on_front = on_front || m.get<int>() == n;
  EXPECT_TRUE(on_front);
  const auto weighted = run("study pick " + out.string() + " --json --weights 0,1");
  ASSERT_EQ(weighted.code, 0) << weighted.err;
  // All weight on the wetted surface: the front's smallest S0.
  const json w = json::parse(weighted.out);
  double s_min = 1e300;
  for (const auto& m : p.at("pareto")) {
    std::ifstream f(out / "designs" / fmt_number(m.get<int>()) / "result.json");
    s_min = std::min(s_min, json::parse(f).at("objectives")[1].get<double>());
  }
  EXPECT_DOUBLE_EQ(w.at("objectives")[1].get<double>(), s_min);
  EXPECT_EQ(run("study pick " + out.string() + " --weights 1").code, 2);

  // The exported IGES, read back through the hull importer, has the design's displacement.
  const fs::path igs = dir / "picked.igs";
  const auto ex = run("study export " + out.string() + " --design " + std::to_string(n) + " -o " +
                      igs.string());
  ASSERT_EQ(ex.code, 0) << ex.err;
  const auto info = run("hull info " + igs.string() + " --json");
  ASSERT_EQ(info.code, 0) << info.err;
  std::ifstream hj(out / "designs" / fmt_number(n) / "hydrostatics.json");
  const double v_design = json::parse(hj).at("volume").get<double>();
  EXPECT_NEAR(json::parse(info.out).at("volume").get<double>(), v_design, 1e-6 * v_design);
  EXPECT_EQ(run("study export " + out.string() + " --design 999 -o " + igs.string()).code, 2);
}

TEST(StudyCli, StudiesNeedingAStageThisBuildLacksAreRefusedUpFront) {
  const fs::path dir = fresh("stage");
  const auto bad = run("study run " + write_study(dir, "bad", "workers = 0\n").string());
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("optimizer.workers"), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find("bad.toml:"), std::string::npos) << bad.err;
  if (!hullopt::study::stage_unavailable("towed")) GTEST_SKIP() << "this build has the CFD stages";
  const fs::path f = dir / "dhp.toml";
  std::ofstream(f) << "[[parents]]\nfile = \"" << hull("tanker_v.igs")
                   << "\"\n[[parents]]\nfile = \"" << hull("tanker_u.igs")
                   << "\"\n[design]\ndCp = 0.0\ndLp = 0.0\n";
  const auto r = run("study run " + f.string());
  EXPECT_EQ(r.code, 2);
  {
    EXPECT_NE(r.err.find("not available in this build"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir / "out-dhp" / "study.sqlite"));
  }
}

// SQP verifies a single-objective optimum (paper §5.1): the smallest wetted surface over T with
// ∇/∇_ref >= 0.998. Checked independently of SQP: the design found is feasible and no worse than
// its neighbours T ± 0.02 (a local minimum, or the bound is active there).
TEST(StudyCli, SqpFindsTheConstrainedSingleObjectiveOptimum) {
  const fs::path dir = fresh("sqp");
  const fs::path f = dir / "sqp.toml";
  std::ofstream(f) << "[[parents]]\nname = \"V\"\nfile = \"" << hull("tanker_v.igs")
                   << "\"\n[[parents]]\nname = \"U\"\nfile = \"" << hull("tanker_u.igs")
                   << "\"\n[design]\ndCp = 0.0\ndLp = 0.0\n"
                   << "[objectives]\nminimize = [\"wetted_surface\"]\n"
                   << "[optimizer]\nalgorithm = \"sqp\"\nx0 = [0.5]\nfd_step = "
                      "1e-4\nmax_evaluations = 40\nworkers = 2\n";
  const auto r = run("study run " + f.string() + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const json s = summary_of(r.out);
  EXPECT_LE(s.at("best").at("cv").get<double>(), 1e-9);
  const double t = s.at("best").at("x")[0].get<double>();
  namespace st = hullopt::study;
  const auto c = st::load_study(f);
  const st::Parents p = st::load_parents(c);
  auto measure = [&](double tt) {
    const auto h = hullopt::nurbs::hydrostatics(st::modify_stage(p, c.design, {tt, 0.0, 0.0}));
    return std::pair{h.wetted_surface, h.volume / p.hydrostatics[0].volume};
  };
  const auto [s0, ratio] = measure(t);
  EXPECT_GE(ratio, 0.998 - 1e-9);
  EXPECT_NEAR(s0, s.at("best").at("f").get<double>(), 1e-12 * s0);
  for (double dt : {-0.02, 0.02}) {
    if (t + dt < 0.0 || t + dt > 1.0) continue;
    const auto [s1, ratio1] = measure(t + dt);
    if (ratio1 >= 0.998) {
      EXPECT_LE(s0, s1) << "T = " << t + dt << " is better than the optimum T = " << t;
    }
  }
}

// The study under MPI (the paper's master-worker MOGA): rank 0 runs the algorithm and the
// database, ranks 1 and 2 evaluate. It must store exactly what the one-process run stores, each
// design in the folder of its number, and refuse a file that asks for MPI without it.
#if defined(HULLOPT_TEST_MPIEXEC)
TEST(StudyCli, MpiRanksGiveTheOneProcessResult) {
  const fs::path dir = fresh("mpi");
  const auto local = run("study run " + write_study(dir, "local").string() + " --json");
  ASSERT_EQ(local.code, 0) << local.err;
  // OpenMPI refuses root unless told; leak checking off for the ranks only (OpenMPI's runtime
  // leaks from plug-ins unloaded before LeakSanitizer reports; see the optimizer's MPI test).
  std::string env = "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 ";
  if (const char* asan = std::getenv("ASAN_OPTIONS"))
    env += std::string("ASAN_OPTIONS=") + asan + ":detect_leaks=0 ";
  const std::string cmd = env + HULLOPT_TEST_MPIEXEC + " -np 3 --oversubscribe " + kBinary +
                          " study run " + write_study(dir, "mpi").string() + " --mpi --json";
  std::string out;
  FILE* pipe = popen((cmd + " 2>/dev/null").c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::array<char, 4096> buf{};
  for (std::size_t n; (n = std::fread(buf.data(), 1, buf.size(), pipe)) > 0;)
    out.append(buf.data(), n);
  ASSERT_EQ(pclose(pipe), 0) << out;
  const json a = summary_of(local.out), b = summary_of(out);
  auto designs = [](const json& s) {
    std::set<std::string> d;
    for (const auto& e : s.at("pareto")) d.insert(e.dump());
    return d;
  };
  EXPECT_EQ(designs(a), designs(b));  // numbers, x and f; the order follows completion
  EXPECT_EQ(a.at("computed"), b.at("computed"));
  EXPECT_EQ(rows(dir / "local" / "study.sqlite"), rows(dir / "mpi" / "study.sqlite"));
  for (const auto& r :
       hullopt::opt::StudyDb((dir / "mpi" / "study.sqlite").string()).evaluations()) {
    EXPECT_TRUE(r.e.worker == 1 || r.e.worker == 2) << r.e.worker;
  }
  // Every design's folder holds the design that number names in rank 0's numbering.
  for (const auto& e : b.at("pareto")) {
    std::ifstream dj(dir / "mpi" / "designs" / fmt_number(e.at("design").get<int>()) /
                     "design.json");
    ASSERT_TRUE(dj.good()) << e.dump();
    EXPECT_EQ(json::parse(dj).at("x"), e.at("x"));
  }
  // Resumed under MPI: everything is served from the database, nothing is computed again.
  std::string again;
  FILE* resume = popen((cmd + " --resume 2>/dev/null").c_str(), "r");
  ASSERT_NE(resume, nullptr);
  for (std::size_t n; (n = std::fread(buf.data(), 1, buf.size(), resume)) > 0;)
    again.append(buf.data(), n);
  ASSERT_EQ(pclose(resume), 0) << again;
  const json c = summary_of(again);
  EXPECT_EQ(c.at("computed").get<long>(), 0);
  EXPECT_EQ(designs(c), designs(b));
  const auto refused = run("study run " + write_study(dir, "asks", "mpi = true\n").string());
  EXPECT_EQ(refused.code, 2);
  EXPECT_NE(refused.err.find("--mpi"), std::string::npos) << refused.err;
}
#endif

// A parent file rewritten under the same name after a study started: --resume refuses, naming the
// file, rather than mixing results of two hulls in one database.
TEST(StudyCli, ResumeRefusesAParentFileThatChanged) {
  const fs::path dir = fresh("changed-parent");
  const fs::path v = dir / "v.igs";
  fs::copy_file(hull("tanker_v.igs"), v);
  const fs::path f = dir / "s.toml";
  std::ofstream(f) << "[study]\noutput = \"out\"\n[[parents]]\nname = \"V\"\nfile = \""
                   << v.string() << "\"\n[[parents]]\nname = \"U\"\nfile = \""
                   << hull("tanker_u.igs") << "\"\n[design]\nT = [0.0, 1.0]\ndCp = 0.0\ndLp = 0.0\n"
                   << "[objectives]\nminimize = [\"OSA\", \"wetted_surface\"]\n"
                   << "[optimizer]\npop = 4\ngenerations = 1\n";
  ASSERT_EQ(run("study run " + f.string()).code, 0);
  ASSERT_EQ(run("study run " + f.string() + " --resume").code, 0);  // unchanged: resumes
  fs::copy_file(hull("tanker_u.igs"), v, fs::copy_options::overwrite_existing);
  const auto r = run("study run " + f.string() + " --resume");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("v.igs' has changed"), std::string::npos) << r.err;
}
