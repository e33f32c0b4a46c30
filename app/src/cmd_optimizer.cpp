// `hullopt optimize`: runs MOGA, NSGA-II or SQP on a test problem or an external program, with a
// study database that makes every run resumable (docs/optimizer.md).
#include <fmt/format.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "hullopt/app/commands.hpp"
#include "hullopt/optimizer/exec_problem.hpp"
#include "hullopt/optimizer/export.hpp"
#include "hullopt/optimizer/moga.hpp"
#if defined(HULLOPT_OPT_HAVE_MPI)
#include "hullopt/optimizer/mpi_evaluator.hpp"
#endif
#include "hullopt/optimizer/nsga2.hpp"
#include "hullopt/optimizer/pareto.hpp"
#include "hullopt/optimizer/sqp.hpp"
#include "hullopt/optimizer/study.hpp"
#include "hullopt/optimizer/test_problems.hpp"

namespace hullopt::app {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;
using opt::Vec;

// Everything that decides the result of a run; stored in the study database so that a resumed run
// is the same run. Workers, timeout and output options are not part of it.
struct RunConfig {
  std::string problem;       // test problem name or exec:PROGRAM
  std::string problem_file;  // absolute path of a TOML problem file, or empty
  std::size_t dim = 0;
  std::string lower, upper;  // exec bounds as typed (comma lists)
  std::size_t objectives = 1, ineq = 0, eq = 0;
  std::string algorithm;
  std::size_t pop = 0;
  int gens = 0;
  long budget = 0;
  std::uint64_t seed = 1;
  std::string on_failure = "infeasible";
  double fd_step = 1e-6;
  std::string fd_scheme = "central";
  std::string x0;

  json to_json() const {
    return json{{"problem", problem},
                {"problem_file", problem_file},
                {"dim", dim},
                {"lower", lower},
                {"upper", upper},
                {"objectives", objectives},
                {"inequalities", ineq},
                {"equalities", eq},
                {"algorithm", algorithm},
                {"pop", pop},
                {"gens", gens},
                {"budget", budget},
                {"seed", seed},
                {"on_failure", on_failure},
                {"fd_step", fd_step},
                {"fd_scheme", fd_scheme},
                {"x0", x0}};
  }
  static RunConfig from_json(const json& j) {
    RunConfig c;
    j.at("problem").get_to(c.problem);
    j.at("problem_file").get_to(c.problem_file);
    j.at("dim").get_to(c.dim);
    j.at("lower").get_to(c.lower);
    j.at("upper").get_to(c.upper);
    j.at("objectives").get_to(c.objectives);
    j.at("inequalities").get_to(c.ineq);
    j.at("equalities").get_to(c.eq);
    j.at("algorithm").get_to(c.algorithm);
    j.at("pop").get_to(c.pop);
    j.at("gens").get_to(c.gens);
    j.at("budget").get_to(c.budget);
    j.at("seed").get_to(c.seed);
    j.at("on_failure").get_to(c.on_failure);
    j.at("fd_step").get_to(c.fd_step);
    j.at("fd_scheme").get_to(c.fd_scheme);
    j.at("x0").get_to(c.x0);
    return c;
  }
};

struct Args {
  RunConfig cfg;
  std::string db;
  bool resume = false;
  bool as_json = false;
  int workers = 1;
  double timeout_s = 0.0;
  std::string csv_dir, svg, ref_point, workdir, pick_weights;
  bool keep_runs = false;
  int delay_ms = 0;
  bool mpi = false;
};

// Testing aid: every evaluation sleeps first, to imitate a slow code.
void apply_delay(opt::Problem& p, int ms) {
  if (ms <= 0) return;
  auto inner = p.evaluate;
  p.evaluate = [inner, ms](std::span<const double> x, const opt::EvalContext& ctx) {
    std::this_thread::sleep_for(std::chrono::milliseconds(ms));
    return inner(x, ctx);
  };
}

Vec parse_list(const std::string& text, const std::string& flag) {
  Vec v;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    char* end = nullptr;
    const double d = std::strtod(item.c_str(), &end);
    if (item.empty() || end == item.c_str() || *end != '\0')
      throw UserError(fmt::format("{} '{}': '{}' is not a number", flag, text, item));
    v.push_back(d);
  }
  if (v.empty()) throw UserError(fmt::format("{}: empty list", flag));
  return v;
}

Vec bounds(const std::string& text, const std::string& flag, std::size_t dim) {
  Vec v = parse_list(text, flag);
  if (v.size() == 1 && dim > 1) v.assign(dim, v[0]);
  if (dim != 0 && v.size() != dim)
    throw UserError(fmt::format("{} has {} values, --dim is {}", flag, v.size(), dim));
  return v;
}

opt::Problem build_problem(const RunConfig& c, const Args& a) {
  try {
    if (!c.problem_file.empty()) {
      auto spec = opt::load_exec_spec(c.problem_file);
      if (!a.workdir.empty()) spec.workdir = a.workdir;
      spec.keep = spec.keep || a.keep_runs;
      return opt::make_exec_problem(spec);
    }
    if (c.problem.rfind("exec:", 0) == 0) {
      opt::ExecSpec spec;
      spec.program = c.problem.substr(5);
      if (c.lower.empty() || c.upper.empty())
        throw UserError("--problem exec:PROGRAM needs --lower and --upper (or use --problem-file)");
      spec.lower = bounds(c.lower, "--lower", c.dim);
      spec.upper = bounds(c.upper, "--upper", spec.lower.size());
      spec.n_obj = c.objectives;
      spec.n_ineq = c.ineq;
      spec.n_eq = c.eq;
      spec.workdir =
          a.workdir.empty()
              ? (fs::path(a.db).parent_path() / (fs::path(a.db).stem().string() + "-runs")).string()
              : a.workdir;
      if (spec.workdir.empty()) spec.workdir = "hullopt-runs";
      spec.keep = a.keep_runs;
      return opt::make_exec_problem(spec);
    }
    return opt::make_test_problem(c.problem, c.dim);
  } catch (const std::invalid_argument& e) {
    throw UserError(e.what());
  }
}

// The user's explicit options must agree with the study being resumed.
void check_resume(const RunConfig& stored, const RunConfig& given, const CLI::App& cmd,
                  const std::string& db) {
  const json s = stored.to_json(), g = given.to_json();
  const std::pair<const char*, const char*> flags[] = {{"--problem", "problem"},
                                                       {"--problem-file", "problem_file"},
                                                       {"--dim", "dim"},
                                                       {"--lower", "lower"},
                                                       {"--upper", "upper"},
                                                       {"--objectives", "objectives"},
                                                       {"--ineq", "inequalities"},
                                                       {"--eq", "equalities"},
                                                       {"--algorithm", "algorithm"},
                                                       {"--pop", "pop"},
                                                       {"--gens", "gens"},
                                                       {"--budget", "budget"},
                                                       {"--seed", "seed"},
                                                       {"--on-failure", "on_failure"},
                                                       {"--fd-step", "fd_step"},
                                                       {"--fd-scheme", "fd_scheme"},
                                                       {"--x0", "x0"}};
  for (const auto& [flag, key] : flags) {
    if (cmd.count(flag) == 0) continue;
    if (s.at(key) != g.at(key))
      throw UserError(
          fmt::format("{} {} differs from the study in '{}' ({}); leave it out to "
                      "resume that study, or start a new one with another --db",
                      flag, g.at(key).dump(), db, s.at(key).dump()));
  }
}

json vec_json(const Vec& v) {
  json j = json::array();
  for (double d : v) j.push_back(d);
  return j;
}

// Fills in the algorithm's defaults, so that the stored config is complete.
void fill_defaults(RunConfig& c, const CLI::App& cmd) {
  if (c.fd_scheme != "central" && c.fd_scheme != "forward")
    throw UserError(fmt::format("--fd-scheme '{}': use central or forward", c.fd_scheme));
  if (c.algorithm != "moga" && c.algorithm != "nsga2" && c.algorithm != "sqp")
    throw UserError(fmt::format("--algorithm '{}': use moga, nsga2 or sqp", c.algorithm));
  const bool has_pop = cmd.count("--pop") > 0, has_gens = cmd.count("--gens") > 0;
  const bool has_budget = cmd.count("--budget") > 0;
  if (c.algorithm == "sqp") {
    if (has_pop || has_gens) throw UserError("--pop and --gens do not apply to sqp; use --budget");
    if (!has_budget) c.budget = 2000;
    if (c.budget < 1) throw UserError(fmt::format("--budget {} must be >= 1", c.budget));
  } else {
    if (has_gens && has_budget) throw UserError("give --gens or --budget, not both");
    if (has_budget && c.budget < 2)
      throw UserError(fmt::format("--budget {} is too small", c.budget));
    if (!has_pop)
      c.pop = has_budget ? std::clamp<std::size_t>(static_cast<std::size_t>(c.budget / 10), 8, 100)
                         : (c.algorithm == "moga" ? 20 : 100);
    if (has_budget)
      c.gens = static_cast<int>(c.budget / static_cast<long>(c.pop));
    else if (!has_gens)
      c.gens = c.algorithm == "moga" ? 10 : 100;
    if (c.gens < 1)
      throw UserError(
          fmt::format("--budget {} is less than one population of {}", c.budget, c.pop));
  }
}

#if defined(HULLOPT_OPT_HAVE_MPI)
// Ranks other than 0: receive the run from rank 0, then evaluate until told to stop.
void serve_mpi(const opt::MpiSession& mpi, const Args& a) {
  const std::string msg = mpi.broadcast("");
  if (msg.empty()) return;  // rank 0 stopped before the run started (it reports why)
  const json j = json::parse(msg);
  Args mine = a;
  mine.workdir = j.at("workdir").get<std::string>();
  mine.keep_runs = j.at("keep").get<bool>();
  opt::Problem p = build_problem(RunConfig::from_json(j.at("config")), mine);
  apply_delay(p, j.at("delay_ms").get<int>());
  opt::mpi_worker_loop(p);
}

// Rank 0 must broadcast exactly once, or the workers wait forever: an empty text when it fails.
struct BroadcastGuard {
  const opt::MpiSession* s = nullptr;
  bool sent = false;
  ~BroadcastGuard() {
    if (s && !sent) s->broadcast("");
  }
};
#endif

void run(Args& a, const CLI::App& cmd) {
#if defined(HULLOPT_OPT_HAVE_MPI)
  std::optional<opt::MpiSession> mpi;
  BroadcastGuard mpi_guard;
  if (a.mpi) {
    mpi.emplace();
    if (mpi->rank() != 0) return serve_mpi(*mpi, a);
    mpi_guard.s = &*mpi;
    if (mpi->size() < 2)
      throw UserError("--mpi needs at least 2 ranks: mpirun -np 3 hullopt optimize ... --mpi");
  }
#else
  if (a.mpi)
    throw UserError(
        "--mpi: this hullopt was built without MPI (install libopenmpi-dev and "
        "configure with -DHULLOPT_WITH_MPI=ON)");
#endif
  RunConfig c = a.cfg;
  if (!c.problem_file.empty()) {
    if (cmd.count("--problem")) throw UserError("give --problem or --problem-file, not both");
    c.problem_file = fs::absolute(c.problem_file).string();
    c.problem = "file:" + c.problem_file;
  }
  if (!a.resume && c.problem.empty()) throw UserError("--problem or --problem-file is required");
  if (!a.resume && c.algorithm.empty()) throw UserError("--algorithm is required");
  if (a.workers < 1) throw UserError(fmt::format("--workers {} must be >= 1", a.workers));

  std::unique_ptr<opt::StudyDb> db;
  auto open_db = [&] {
    try {
      db = std::make_unique<opt::StudyDb>(a.db);
    } catch (const std::runtime_error& e) {
      throw UserError(e.what());
    }
  };
  std::optional<std::string> stored;
  if (a.resume) {
    if (!fs::exists(a.db))
      throw UserError(fmt::format("--resume: study database '{}' does not exist", a.db));
    open_db();
    stored = db->meta("config");
    if (!stored) throw UserError(fmt::format("--resume: '{}' holds no study to resume", a.db));
    const RunConfig old = RunConfig::from_json(json::parse(*stored));
    check_resume(old, c, cmd, a.db);
    c = old;
  } else {
    fill_defaults(c, cmd);
  }
  opt::FailurePolicy policy;
  try {
    policy = opt::failure_policy_from_string(c.on_failure);
  } catch (const std::invalid_argument& e) {
    throw UserError(std::string("--on-failure: ") + e.what());
  }
  // exec: run folders default to <db stem>-runs beside the database (a problem file names its own).
  if (a.workdir.empty() && c.problem_file.empty())
    a.workdir =
        fs::absolute(fs::path(a.db).parent_path() / (fs::path(a.db).stem().string() + "-runs"))
            .string();
  // The problem is checked before a new database file is made, so bad input leaves nothing behind.
  opt::Problem p = build_problem(c, a);
  if (c.algorithm == "sqp" && p.n_obj != 1)
    throw UserError(
        fmt::format("--algorithm sqp needs one objective; '{}' has {}", c.problem, p.n_obj));
  if (c.algorithm != "sqp" && p.n_obj < 2)
    throw UserError(
        fmt::format("--algorithm {} needs two or more objectives; '{}' has one (use sqp)",
                    c.algorithm, c.problem));
  if (!c.x0.empty() && parse_list(c.x0, "--x0").size() != p.dim())
    throw UserError(fmt::format("--x0 has {} values, the problem has {} variables",
                                parse_list(c.x0, "--x0").size(), p.dim()));
  if (!a.resume) {
    open_db();
    if (db->meta("config"))
      throw UserError(
          fmt::format("'{}' already holds a study; pass --resume to continue it, or "
                      "choose another --db",
                      a.db));
  }
  apply_delay(p, a.delay_ms);
  std::unique_ptr<opt::Evaluator> ev;
#if defined(HULLOPT_OPT_HAVE_MPI)
  if (mpi) {
    // From here on the workers serve evaluations until the evaluator's destructor stops them.
    mpi_guard.sent = true;
    mpi->broadcast(json{
        {"config", c.to_json()},
        {"workdir", a.workdir},
        {"keep", a.keep_runs},
        {"delay_ms",
         a.delay_ms}}.dump());
    ev = std::make_unique<opt::MpiEvaluator>(*mpi, a.timeout_s);
  }
#endif
  if (!ev) ev = std::make_unique<opt::ThreadPoolEvaluator>(a.workers, a.timeout_s);
  if (!stored) {
    db->set_meta("config", c.to_json().dump());
    db->set_meta("problem", json{{"name", p.name},
                                 {"lower", vec_json(p.lower)},
                                 {"upper", vec_json(p.upper)},
                                 {"objectives", p.n_obj},
                                 {"inequalities", p.n_ineq},
                                 {"equalities", p.n_eq}}
                                .dump());
    db->set_meta("code_version", std::string("hullopt ") + HULLOPT_VERSION);
    db->set_meta("created", std::to_string(opt::unix_now()));
  }
  db->set_meta("status", "running");

  opt::Study study(p, *ev, db.get(), policy);
  json out;
  out["problem"] = c.problem;
  out["algorithm"] = c.algorithm;
  out["seed"] = c.seed;
  out["db"] = a.db;
  out["resumed"] = a.resume;
  try {
    if (c.algorithm == "sqp") {
      opt::SqpOptions o;
      o.fd_step = c.fd_step;
      if (c.fd_scheme == "forward")
        o.scheme = opt::FdScheme::forward;
      else if (c.fd_scheme != "central")
        throw UserError(fmt::format("--fd-scheme '{}': use central or forward", c.fd_scheme));
      o.max_evaluations = c.budget;
      if (!c.x0.empty()) o.x0 = parse_list(c.x0, "--x0");
      const auto r = opt::sqp(p, o, study.batch_fn());
      out["best_f"] = r.f;
      out["best_x"] = vec_json(r.x);
      out["cv"] = r.cv;
      out["feasible"] = r.cv <= 1e-6;
      out["iterations"] = r.iterations;
      out["stop_reason"] = r.stop_reason;
      out["evaluations"] = r.evaluations;
    } else {
      opt::PopulationResult r;
      if (c.algorithm == "nsga2") {
        opt::Nsga2Options o;
        o.pop = c.pop;
        o.generations = c.gens;
        o.seed = c.seed;
        r = opt::nsga2(p, o, study.batch_fn(), study.generation_recorder());
      } else {
        opt::MogaOptions o;
        o.pop = c.pop;
        o.generations = c.gens;
        o.seed = c.seed;
        r = opt::moga(p, o, study.batch_fn(), study.generation_recorder());
      }
      std::vector<Vec> front;
      for (const auto& ind : r.pareto) front.push_back(ind.f);
      std::optional<Vec> ref = opt::hypervolume_reference(p.name);
      if (!a.ref_point.empty()) ref = parse_list(a.ref_point, "--ref-point");
      if (ref && ref->size() != p.n_obj)
        throw UserError(fmt::format("--ref-point has {} values, the problem has {} objectives",
                                    ref->size(), p.n_obj));
      out["evaluations"] = r.evaluations;
      out["generations"] = r.generations;
      out["pop"] = c.pop;
      out["hypervolume"] = ref ? json(opt::hypervolume(front, *ref)) : json(nullptr);
      out["hypervolume_reference"] = ref ? vec_json(*ref) : json(nullptr);
      const auto true_front = opt::analytic_front(p.name, 1000);
      out["igd"] =
          true_front.empty() || front.empty() ? json(nullptr) : json(opt::igd(front, true_front));
      out["pareto_size"] = front.size();
      json pareto = json::array();
      for (const auto& ind : r.pareto)
        pareto.push_back({{"x", vec_json(ind.x)}, {"f", vec_json(ind.f)}});
      out["pareto"] = pareto;
      if (!front.empty()) {
        const auto& pick = r.pareto[opt::pick_nearest_utopia(front)];
        out["pick"] = {{"x", vec_json(pick.x)}, {"f", vec_json(pick.f)}};
        if (!a.pick_weights.empty()) {
          const Vec w = parse_list(a.pick_weights, "--pick-weights");
          if (w.size() != p.n_obj)
            throw UserError(fmt::format(
                "--pick-weights has {} values, the problem has {} objectives", w.size(), p.n_obj));
          const auto& wp = r.pareto[opt::pick_weighted(front, w)];
          out["pick_weighted"] = {
              {"x", vec_json(wp.x)}, {"f", vec_json(wp.f)}, {"weights", vec_json(w)}};
        }
      }
    }
  } catch (const std::invalid_argument& e) {
    throw UserError(e.what());
  }
  out["computed"] = study.computed();
  out["cached"] = study.cached();
  out["failed"] = study.failed();
  db->set_meta("status", "finished");

  const auto evs = db->evaluations();
  out["stored_evaluations"] = evs.size();
  if (!a.csv_dir.empty()) {
    fs::create_directories(a.csv_dir);
    opt::write_evaluations_csv(evs, (fs::path(a.csv_dir) / "evaluations.csv").string());
    opt::write_pareto_csv(evs, (fs::path(a.csv_dir) / "pareto.csv").string());
  }
  if (!a.svg.empty()) {
    try {
      opt::write_front_svg(evs, a.svg,
                           fmt::format("{} on {} (seed {})", c.algorithm, c.problem, c.seed));
    } catch (const std::invalid_argument& e) {
      throw UserError(std::string("--svg: ") + e.what());
    }
  }

  if (a.as_json) {
    std::cout << out.dump() << '\n';
    return;
  }
  std::cout << fmt::format(
      "{} on {}: {} evaluations requested, {} computed now, {} from the "
      "study database, {} failed\n",
      c.algorithm, c.problem, out["evaluations"].get<long>(), study.computed(), study.cached(),
      study.failed());
  if (c.algorithm == "sqp") {
    std::cout << fmt::format("best f = {:.10g} at x = {} (violation {:.3g}; {})\n",
                             out["best_f"].get<double>(), out["best_x"].dump(),
                             out["cv"].get<double>(), out["stop_reason"].get<std::string>());
  } else {
    std::cout << fmt::format("Pareto set: {} designs", out["pareto_size"].get<std::size_t>());
    if (!out["hypervolume"].is_null())
      std::cout << fmt::format("; hypervolume {:.6f} (reference {})",
                               out["hypervolume"].get<double>(),
                               out["hypervolume_reference"].dump());
    if (!out["igd"].is_null()) std::cout << fmt::format("; IGD {:.6f}", out["igd"].get<double>());
    std::cout << '\n';
  }
  std::cout << fmt::format("study database: {}\n", a.db);
}

}  // namespace

void add_optimizer_commands(CLI::App& app) {
  auto args = std::make_shared<Args>();
  auto* cmd = app.add_subcommand(
      "optimize", "Run MOGA, NSGA-II or SQP on a test problem or an external program (resumable)");
  auto& c = args->cfg;
  std::string names;
  for (const auto& n : opt::test_problem_names()) names += (names.empty() ? "" : "|") + n;
  cmd->add_option("--problem", c.problem, "Test problem (" + names + ") or exec:PROGRAM");
  cmd->add_option("--problem-file", c.problem_file,
                  "TOML file describing an external-program problem (docs/optimizer.md)");
  cmd->add_option("--dim", c.dim, "Number of design variables (test problems with a free size)");
  cmd->add_option("--lower", c.lower, "exec: lower bounds, comma-separated (one value: all)");
  cmd->add_option("--upper", c.upper, "exec: upper bounds, comma-separated (one value: all)");
  cmd->add_option("--objectives", c.objectives, "exec: number of objectives")
      ->capture_default_str();
  cmd->add_option("--ineq", c.ineq, "exec: number of inequality constraints g <= 0");
  cmd->add_option("--eq", c.eq, "exec: number of equality constraints h = 0");
  cmd->add_option("--algorithm", c.algorithm, "moga | nsga2 | sqp");
  cmd->add_option("--pop", c.pop, "Population size (moga default 20, nsga2 100)");
  cmd->add_option("--gens", c.gens,
                  "Generations including the initial one: evaluations = pop * gens "
                  "(moga default 10, nsga2 100)");
  cmd->add_option("--budget", c.budget, "Evaluation budget (replaces --gens; sqp default 2000)");
  cmd->add_option("--seed", c.seed, "Random seed")->capture_default_str();
  cmd->add_option("--on-failure", c.on_failure,
                  "Failed evaluation: infeasible | retry (once, then infeasible) | stop")
      ->capture_default_str();
  cmd->add_option("--fd-step", c.fd_step, "sqp: relative central-difference step")
      ->capture_default_str();
  cmd->add_option("--fd-scheme", c.fd_scheme,
                  "sqp: central (second order, the paper's) or forward differences")
      ->capture_default_str();
  cmd->add_option("--x0", c.x0, "sqp: starting point, comma-separated");
  cmd->add_option("--db", args->db, "Study database (SQLite), created or resumed")->required();
  cmd->add_flag("--resume", args->resume, "Continue the study in --db where it stopped");
  cmd->add_flag("--json", args->as_json, "Print one JSON object on stdout");
  cmd->add_option("--workers", args->workers, "Evaluations run in parallel")->capture_default_str();
  cmd->add_option("--timeout", args->timeout_s, "Per-evaluation timeout in seconds (0: none)");
  cmd->add_option("--csv", args->csv_dir, "Write evaluations.csv and pareto.csv into this folder");
  cmd->add_option("--svg", args->svg, "Write a plot of the front (two objectives) to this file");
  cmd->add_option("--pick-weights", args->pick_weights,
                  "Also pick the Pareto design with the smallest weighted sum of normalized "
                  "objectives (comma-separated weights)");
  cmd->add_option("--ref-point", args->ref_point, "Hypervolume reference point, comma-separated");
  cmd->add_option("--workdir", args->workdir,
                  "exec: folder for per-evaluation run folders (default: next to --db)");
  cmd->add_flag("--keep-runs", args->keep_runs, "exec: keep run folders of successful evaluations");
  cmd->add_flag("--mpi", args->mpi,
                "Evaluate on MPI ranks 1..n-1 (run under mpirun; needs an MPI build)");
  cmd->add_option("--eval-delay-ms", args->delay_ms,
                  "Testing: sleep this long in every evaluation, to imitate a slow code");
  cmd->callback([args, cmd] { run(*args, *cmd); });
}

}  // namespace hullopt::app
