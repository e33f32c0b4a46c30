// `study run`: the ship pipeline as an optimizer Problem, evaluated through the optimizer's study
// engine (cache, SQLite database committed per evaluation, resume by replay). Design folders are
// numbered in the order the algorithm first asks for a design; because a resumed run replays the
// same requests, a design keeps its number across a resume.
#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include "hullopt/optimizer/export.hpp"
#if defined(HULLOPT_OPT_HAVE_MPI)
#include "hullopt/optimizer/mpi_evaluator.hpp"
#endif
#include "hullopt/optimizer/moga.hpp"
#include "hullopt/optimizer/nsga2.hpp"
#include "hullopt/optimizer/pareto.hpp"
#include "hullopt/optimizer/sqp.hpp"
#include "hullopt/optimizer/study.hpp"
#include "hullopt/study/study.hpp"

namespace hullopt::study {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;
using opt::Vec;

std::string duration_text(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  if (s < 90) return fmt::format("{:.0f} s", s);
  if (s < 5400) return fmt::format("{:.0f} min", s / 60);
  return fmt::format("{:.1f} h", s / 3600);
}

// Thread-safe design numbering: first request order.
class Numbering {
 public:
  int number(const Vec& x) {
    std::lock_guard<std::mutex> l(m_);
    auto [it, fresh] = n_.try_emplace(x, static_cast<int>(n_.size()) + 1);
    (void)fresh;
    return it->second;
  }
  std::optional<int> find(const Vec& x) const {
    std::lock_guard<std::mutex> l(m_);
    if (auto it = n_.find(x); it != n_.end()) return it->second;
    return std::nullopt;
  }

 private:
  mutable std::mutex m_;
  std::map<Vec, int> n_;
};

// A design as the numbered problem takes it: [its number, x...].
Vec with_number(Numbering& n, const Vec& x) {
  Vec t{static_cast<double>(n.number(x))};
  t.insert(t.end(), x.begin(), x.end());
  return t;
}

// Progress of a run: counts, timing, best values; printed as each evaluation is committed.
struct Progress {
  const StudyConfig* c = nullptr;
  bool json_lines = false;
  std::ostream* os = nullptr;
  long total = 0;
  int generation = 0, generations = 1;
  long computed = 0, failed = 0, infeasible = 0, cached = 0;
  long in_batch = 0, done_in_batch = 0;
  double wall_sum = 0;
  int workers = 1;
  std::vector<double> best;
  std::chrono::steady_clock::time_point t0 = std::chrono::steady_clock::now();

  std::set<Vec> counted;  // designs whose outcome is in the counts and the best values

  // Designs stopped at the geometric gate reach the optimizer as failures; count them apart.
  static bool gated(const opt::Evaluation& e) {
    return !e.ok() && e.error.rfind("infeasible", 0) == 0;
  }

  void count_outcome(const opt::Evaluation& e) {
    if (!counted.insert(e.x).second) return;
    if (gated(e))
      ++infeasible;
    else if (!e.ok())
      ++failed;
    if (e.ok() && opt::violation(e.out) == 0.0) {
      if (best.empty()) best.assign(e.out.f.size(), HUGE_VAL);
      for (std::size_t i = 0; i < e.out.f.size(); ++i) best[i] = std::min(best[i], e.out.f[i]);
    }
  }

  // A request answered from the database before the batch runs (a resumed study): it counts as
  // done, and its outcome enters the counts and the best values, without a line of its own.
  void restored(const opt::Evaluation& e) {
    ++cached;
    count_outcome(e);
  }

  void done(const opt::Evaluation& e, int number) {
    ++computed;
    ++done_in_batch;
    wall_sum += e.wall_s;
    const bool stopped_at_gate = gated(e);
    count_outcome(e);
    const long finished = computed + cached;
    const double mean = wall_sum / static_cast<double>(computed);
    const double eta = static_cast<double>(std::max(0L, total - finished)) * mean / workers;
    const long running = std::max(0L, std::min<long>(workers, in_batch - done_in_batch));
    if (json_lines) {
      json j{{"event", "evaluation"},
             {"design", number},
             {"status", std::string(opt::to_string(e.status))},
             {"wall_s", e.wall_s},
             {"generation", generation},
             {"generations", generations},
             {"done", finished},
             {"total", total},
             {"running", running},
             {"failed", failed},
             {"infeasible", infeasible},
             {"cached", cached},
             {"mean_wall_s", mean},
             {"eta_s", eta}};
      if (!e.ok()) j["error"] = e.error;
      if (!best.empty()) j["best"] = best;
      *os << j.dump() << std::endl;
      return;
    }
    std::string b;
    for (std::size_t i = 0; i < best.size() && i < c->objectives.size(); ++i)
      b += fmt::format(" {} {:.5g}", c->objectives[i], best[i]);
    *os << fmt::format(
        "gen {}/{} | done {}/{} running {} infeasible {} failed {} | design {:04d} {} {:.1f} s | "
        "{:.1f} s/eval, ETA {} | best{}\n",
        generation + 1, generations, finished, total, running, infeasible, failed, number,
        stopped_at_gate ? "infeasible"
        : e.ok()        ? (opt::violation(e.out) > 0 ? "infeasible" : "ok")
                        : "FAILED",
        e.wall_s, mean, duration_text(eta), b.empty() ? " -" : b);
    if (!e.ok()) *os << "    " << e.error << "\n";
    os->flush();
  }
};

// Passes each result on to the study engine (which commits it) and then reports it. The inner
// evaluator runs the numbered problem: each design travels as [number, x...], so that an
// evaluation on another MPI rank writes into the folder this process assigned.
class ProgressEvaluator final : public opt::Evaluator {
 public:
  ProgressEvaluator(opt::Evaluator& inner, const opt::Problem& numbered, Progress& p, Numbering& n)
      : inner_(inner), numbered_(numbered), p_(p), n_(n) {}
  void run(const opt::Problem&, const std::vector<Vec>& xs, const opt::DoneFn& done) override {
    p_.in_batch = static_cast<long>(xs.size());
    p_.done_in_batch = 0;
    std::vector<Vec> tagged;
    tagged.reserve(xs.size());
    for (const auto& x : xs) {
      tagged.push_back(with_number(n_, x));
    }
    inner_.run(numbered_, tagged, [&](std::size_t i, opt::Evaluation e) {
      e.x = xs[i];
      const opt::Evaluation copy = e;
      done(i, std::move(e));
      p_.done(copy, n_.find(copy.x).value_or(0));
    });
  }
  int workers() const override { return inner_.workers(); }

 private:
  opt::Evaluator& inner_;
  const opt::Problem& numbered_;
  Progress& p_;
  Numbering& n_;
};

// The ship pipeline as a problem of [design number, x...] (see ProgressEvaluator). Holds only
// shared or copied state: a timed-out evaluation may finish after the run returns.
opt::Problem numbered_problem(const StudyConfig& c, std::shared_ptr<Pipeline> pipeline,
                              int delay_ms) {
  const auto vars = c.free_variables();
  const bool sqp = c.optimizer.algorithm == "sqp";
  std::size_t sqp_index = 0;
  for (std::size_t i = 0; i < c.objectives.size(); ++i)
    if (c.objectives[i] == c.optimizer.objective) sqp_index = i;
  opt::Problem p;
  p.name = "study:" + c.name + " (numbered)";
  p.lower.push_back(1);
  p.upper.push_back(std::numeric_limits<int>::max());
  for (const auto& v : vars) {
    p.lower.push_back(v.lower);
    p.upper.push_back(v.upper);
  }
  p.n_obj = sqp ? 1 : c.objectives.size();
  p.n_ineq = c.constraints.size();
  const fs::path designs = c.output / "designs";
  p.evaluate = [pipeline, designs, delay_ms, sqp, sqp_index](std::span<const double> tagged,
                                                             const opt::EvalContext& ctx) {
    const StudyConfig& cfg = pipeline->config();
    if (delay_ms > 0) std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
    const int n = static_cast<int>(tagged[0]);
    const auto x = tagged.subspan(1);
    const Vec xv(x.begin(), x.end());
    const fs::path folder = designs / design_folder_name(n);
    const DesignPoint d = design_from_vector(cfg, x);
    const EvaluationResult r = pipeline->evaluate(d, folder, ctx.cancel);
    json dj{{"number", n},  {"x", xv},      {"T", d.t},
            {"dCp", d.dcp}, {"dLp", d.dlp}, {"key", opt::design_key(xv)}};
    try {
      write_file_atomic(folder / "design.json", dj.dump(2));
    } catch (const std::exception&) {
    }
    if (r.status != "ok") throw std::runtime_error(r.reason);
    opt::Outcome outcome;
    outcome.f = sqp ? Vec{r.objectives.at(sqp_index)} : r.objectives;
    outcome.g = r.constraints;
    return outcome;
  };
  return p;
}

StudyConfig load_with_overrides(const fs::path& study_file, const RunOptions& o) {
  StudyConfig c = load_study(study_file);
  if (o.workers) {
    if (*o.workers < 1) throw StudyError(fmt::format("--workers {} must be >= 1", *o.workers));
    c.optimizer.workers = *o.workers;
  }
  if (o.output) {
    if (o.output->empty()) throw StudyError("--output needs a folder name");
    c.output = fs::absolute(*o.output);
  }
  if (o.mpi) c.optimizer.mpi = true;
  return c;
}

#if defined(HULLOPT_OPT_HAVE_MPI)
// Ranks 1..n-1: wait for rank 0 to accept the study, then evaluate designs until it says stop.
// Each rank loads the study file itself (every rank must see the same files, as the design
// folders need anyway); rank 0 sends the file and the output folder it settled on.
void serve_study(const opt::MpiSession& mpi) {
  const std::string msg = mpi.broadcast("");
  if (msg.empty()) return;  // rank 0 refused the study and says why
  const json j = json::parse(msg);
  RunOptions o;
  o.output = fs::path(j.at("output").get<std::string>());
  const StudyConfig c = load_with_overrides(j.at("file").get<std::string>(), o);
  auto pipeline = std::make_shared<Pipeline>(c, load_parents(c));
  opt::mpi_worker_loop(numbered_problem(c, pipeline, j.at("delay_ms").get<int>()));
}

// Rank 0 must broadcast exactly once, or the other ranks wait forever: an empty text on failure.
struct BroadcastGuard {
  const opt::MpiSession* session = nullptr;
  bool sent = false;
  void send(const std::string& text) {
    sent = true;
    session->broadcast(text);
  }
  BroadcastGuard() = default;
  BroadcastGuard(const BroadcastGuard&) = delete;
  BroadcastGuard& operator=(const BroadcastGuard&) = delete;
  ~BroadcastGuard() {
    if (session && !sent) session->broadcast("");
  }
};
#endif

std::string read_text(const fs::path& f) {
  std::ifstream in(f, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Which top-level part of two configurations differs, for the resume error.
std::string first_difference(const json& a, const json& b) {
  for (auto it = a.begin(); it != a.end(); ++it)
    if (!b.contains(it.key()) || b.at(it.key()) != it.value()) return it.key();
  for (auto it = b.begin(); it != b.end(); ++it)
    if (!a.contains(it.key())) return it.key();
  return "";
}

}  // namespace

std::string design_folder_name(int number) {
  return fmt::format("{:04d}", number);
}

json run_study(const fs::path& study_file, const RunOptions& o) {
  std::ostream& out = o.out ? *o.out : std::cout;
  std::ostream& err = o.json ? out : (o.err ? *o.err : std::cerr);
#if defined(HULLOPT_OPT_HAVE_MPI)
  std::optional<opt::MpiSession> mpi;
  BroadcastGuard mpi_guard;
  if (o.mpi) {
    mpi.emplace();
    if (mpi->rank() != 0) {
      serve_study(*mpi);
      return json{{"mpi_rank", mpi->rank()}};
    }
    mpi_guard.session = &*mpi;
    if (mpi->size() < 2)
      throw StudyError(
          "--mpi needs at least 2 ranks (rank 0 runs the study, the others evaluate): "
          "mpirun -np 3 hullopt study run STUDY.toml --mpi");
  }
#endif
  StudyConfig c = load_with_overrides(study_file, o);
#if defined(HULLOPT_OPT_HAVE_MPI)
  if (c.optimizer.mpi && !mpi)
    throw StudyError(c.file.string() +
                     ": optimizer.mpi = true: start the study under MPI with --mpi: mpirun -np "
                     "3 hullopt study run STUDY.toml --mpi");
#else
  if (c.optimizer.mpi)
    throw StudyError(c.file.string() +
                     ": optimizer.mpi: this hullopt was built without MPI (install "
                     "libopenmpi-dev and configure with -DHULLOPT_WITH_MPI=ON); use workers = N");
#endif
  // Refuse a study that needs a stage this build lacks: every evaluation would be a failure,
  // and those failures would be served from the database after a rebuild.
  for (Stage s : needed_stages(c)) {
    if (s == Stage::towed || s == Stage::selfprop) {
      const auto why = stage_unavailable(s == Stage::towed ? "towed" : "selfprop");
      if (why) {
        std::string users;
        for (const auto& q : c.objectives)
          if (find_quantity(q)->stage >= Stage::towed && find_quantity(q)->stage <= s)
            users += " " + q;
        throw StudyError(
            c.file.string() + ": the objectives and constraints need the " + to_string(s) +
            " stage (" + (users.empty() ? "constraints" : "objectives" + users) + "): " + *why +
            "; choose objectives from the stages that are (e.g. OSA and wetted_surface)");
      }
    }
  }

  fs::create_directories(c.output / "designs");
  const fs::path db_path = c.output / "study.sqlite";
  const std::string config_json = result_defining_json(c);
  const bool exists = fs::exists(db_path);
  std::unique_ptr<opt::StudyDb> db;
  try {
    db = std::make_unique<opt::StudyDb>(db_path.string());
  } catch (const std::exception& e) {
    throw StudyError(e.what());
  }
  const auto stored = db->meta("config");
  if (stored && !o.resume)
    throw StudyError(
        fmt::format("'{}' already holds this study's results; pass --resume to continue it, or "
                    "set study.output to another folder",
                    c.output.string()));
  if (!stored && o.resume && exists && db->count_evaluations() > 0)
    throw StudyError(db_path.string() + ": --resume: the database holds no study configuration");
  if (stored && *stored != config_json) {
    const json was = json::parse(*stored), now = json::parse(config_json);
    const std::string key = first_difference(was, now);
    // A parent file rewritten under the same name: say which, since the study file is unchanged.
    if (key == "parents" && was.at("parents").size() == now.at("parents").size())
      for (std::size_t i = 0; i < now.at("parents").size(); ++i) {
        json a = was.at("parents")[i], b = now.at("parents")[i];
        if (a.value("content", "") == b.value("content", "")) continue;
        a.erase("content");
        b.erase("content");
        if (a == b)
          throw StudyError(fmt::format(
              "{}: --resume: the parent file '{}' has changed since the study in '{}' started; "
              "its results belong to the old file: restore it, or start a new study with another "
              "study.output",
              c.file.string(), b.at("file").get<std::string>(), db_path.string()));
      }
    throw StudyError(fmt::format(
        "{}: --resume: the study file's [{}] differs from the study stored in '{}'; "
        "resume with the file as it was, or start a new study with another study.output",
        c.file.string(), key, db_path.string()));
  }

  const Parents parents = load_parents(c);
  auto pipeline = std::make_shared<Pipeline>(c, parents);
  const auto vars = c.free_variables();
  const bool sqp = c.optimizer.algorithm == "sqp";
  auto numbering_ptr = std::make_shared<Numbering>();
  Numbering& numbering = *numbering_ptr;
  const opt::Problem numbered = numbered_problem(c, pipeline, o.delay_ms);

  // What the algorithm sees: the design variables only; evaluations go through `numbered`.
  opt::Problem p;
  p.name = "study:" + c.name;
  p.lower.assign(numbered.lower.begin() + 1, numbered.lower.end());
  p.upper.assign(numbered.upper.begin() + 1, numbered.upper.end());
  p.n_obj = numbered.n_obj;
  p.n_ineq = numbered.n_ineq;
  p.evaluate = [numbered, numbering_ptr](std::span<const double> x, const opt::EvalContext& ctx) {
    return numbered.evaluate(with_number(*numbering_ptr, Vec(x.begin(), x.end())), ctx);
  };
  if (sqp)
    p.x0 = c.optimizer.x0.empty() ? std::optional<Vec>{} : std::optional<Vec>{c.optimizer.x0};

  opt::FailurePolicy policy = opt::failure_policy_from_string(c.optimizer.on_failure);
  std::unique_ptr<opt::Evaluator> inner;
#if defined(HULLOPT_OPT_HAVE_MPI)
  if (mpi) {
    // From here on the other ranks evaluate until the evaluator's destructor stops them.
    mpi_guard.send(json{
        {"file", fs::absolute(c.file).string()},
        {"output", c.output.string()},
        {"delay_ms",
         o.delay_ms}}.dump());
    inner = std::make_unique<opt::MpiEvaluator>(*mpi, c.optimizer.timeout_s);
  }
#endif
  if (!inner)
    inner = std::make_unique<opt::ThreadPoolEvaluator>(c.optimizer.workers, c.optimizer.timeout_s);
  Progress prog;
  prog.c = &c;
  prog.json_lines = o.json;
  prog.os = &err;
  prog.workers = inner->workers();
  const auto parent_points = parent_designs(c);
  const long n_parents = c.optimizer.evaluate_parents ? static_cast<long>(parent_points.size()) : 0;
  prog.total = sqp ? c.optimizer.max_evaluations + n_parents
                   : static_cast<long>(c.optimizer.pop) * c.optimizer.generations + n_parents;
  prog.generations = sqp ? 1 : c.optimizer.generations;
  ProgressEvaluator ev(*inner, numbered, prog, numbering);

  if (!stored) {
    db->set_meta("config", config_json);
    db->set_meta("study_file", c.file.string());
    db->set_meta("study_toml", read_text(c.file));
    db->set_meta("problem", json{{"name", p.name},
                                 {"lower", p.lower},
                                 {"upper", p.upper},
                                 {"objectives", p.n_obj},
                                 {"inequalities", p.n_ineq}}
                                .dump());
    db->set_meta("code_version", std::string("hullopt ") + HULLOPT_VERSION);
    db->set_meta("created", std::to_string(opt::unix_now()));
  }
  db->set_meta("status", "running");
  std::vector<std::string> names;
  for (const auto& v : vars) names.push_back(v.name);
  db->set_meta("variables", json(names).dump());

  opt::Study st(p, ev, db.get(), policy);
  auto batch = [&](const std::vector<Vec>& xs) {
    for (const auto& x : xs) numbering.number(x);
    // Count what the database already answers before the batch runs, so that the progress
    // lines of a resumed study show its whole state (done, infeasible, best), not this run's.
    std::set<Vec> distinct;
    long restored = 0;
    for (const auto& x : xs)
      if (distinct.insert(x).second)
        if (const opt::Evaluation* e = st.stored(x)) {
          prog.restored(*e);
          ++restored;
        }
    const long cached_before = st.cached();
    auto r = st.evaluate(xs);
    prog.cached += st.cached() - cached_before - restored;
    return r;
  };
  auto record = st.generation_recorder();
  auto on_gen = [&](int gen, const std::vector<opt::Individual>& pop, const std::string& rng) {
    record(gen, pop, rng);
    prog.generation = gen + 1;
  };
  if (!o.json)
    err << fmt::format(
        "study '{}': {} {} variable(s) [{}], objectives [{}], {} evaluations planned, {} "
        "worker(s); output {}\n",
        c.name, c.optimizer.algorithm, vars.size(), fmt::join(names, ", "),
        fmt::join(c.objectives, ", "), prog.total,
        fmt::format("{}{}", inner->workers(), c.optimizer.mpi ? " MPI" : ""), c.output.string());
  if (o.resume && stored) {
    const long n_stored = db->count_evaluations();
    if (o.json)
      err << json{{"event", "resumed"}, {"stored_evaluations", n_stored}}.dump() << std::endl;
    else
      err << fmt::format(
          "resuming: {} evaluation(s) stored; they are served from the database as the run "
          "reaches them\n",
          n_stored);
  }

  json summary{{"study", c.name},
               {"output", c.output.string()},
               {"algorithm", c.optimizer.algorithm},
               {"seed", c.optimizer.seed},
               {"resumed", o.resume && stored.has_value()}};
  std::vector<std::string> stage_names;
  for (Stage s : needed_stages(c)) stage_names.push_back(to_string(s));
  summary["stages"] = stage_names;
  if (n_parents > 0) {
    std::vector<Vec> xs;
    for (const auto& d : parent_points) xs.push_back(vector_from_design(c, d));
    batch(xs);
  }
  if (sqp) {
    opt::SqpOptions so;
    so.fd_step = c.optimizer.fd_step;
    so.scheme =
        c.optimizer.fd_scheme == "forward" ? opt::FdScheme::forward : opt::FdScheme::central;
    so.max_evaluations = c.optimizer.max_evaluations;
    so.xtol_abs = c.optimizer.xtol_abs;
    if (!c.optimizer.x0.empty()) so.x0 = c.optimizer.x0;
    const auto r = opt::sqp(p, so, batch);
    summary["best"] = {
        {"x", r.x}, {"f", r.f}, {"cv", r.cv}, {"design", numbering.find(r.x).value_or(0)}};
    summary["stop_reason"] = r.stop_reason;
    summary["evaluations"] = r.evaluations;
  } else {
    opt::PopulationResult r;
    if (c.optimizer.algorithm == "nsga2") {
      opt::Nsga2Options no;
      no.pop = static_cast<std::size_t>(c.optimizer.pop);
      no.generations = c.optimizer.generations;
      no.seed = c.optimizer.seed;
      no.crossover_rate = c.optimizer.crossover_rate;
      no.mutation_rate = c.optimizer.mutation_rate;
      r = opt::nsga2(p, no, batch, on_gen);
    } else {
      opt::MogaOptions mo;
      mo.pop = static_cast<std::size_t>(c.optimizer.pop);
      mo.generations = c.optimizer.generations;
      mo.seed = c.optimizer.seed;
      mo.crossover_rate = c.optimizer.crossover_rate;
      mo.mutation_rate = c.optimizer.mutation_rate;
      mo.elitist = c.optimizer.elitist;
      r = opt::moga(p, mo, batch, on_gen);
    }
    summary["pareto"] = json::array();  // filled below from every stored design
    summary["evaluations"] = r.evaluations + n_parents;
  }
  summary["computed"] = st.computed();
  summary["cached"] = st.cached();
  summary["failed"] = prog.failed;
  summary["infeasible"] = prog.infeasible;
  db->set_meta("status", "finished");
  const auto evs = db->evaluations();
  summary["stored_evaluations"] = evs.size();
  if (summary.contains("pareto")) {
    // The front of everything evaluated, the parents included (they are evaluated before the
    // optimizer starts, so its own archive does not hold them).
    json pareto = json::array();
    for (const auto& se : opt::pareto_set(evs))
      pareto.push_back(
          {{"design", numbering.find(se.e.x).value_or(0)}, {"x", se.e.x}, {"f", se.e.out.f}});
    // By design number, so that the listing does not depend on which worker finished first.
    std::sort(pareto.begin(), pareto.end(), [](const json& a, const json& b) {
      return a.at("design").get<int>() < b.at("design").get<int>();
    });
    summary["pareto"] = pareto;
  }
  opt::write_evaluations_csv(evs, (c.output / "evaluations.csv").string());
  opt::write_pareto_csv(evs, (c.output / "pareto.csv").string());
  write_file_atomic(c.output / "summary.json", summary.dump(2));
  if (o.json) {
    json fin = summary;
    fin["event"] = "finished";
    out << fin.dump() << std::endl;
  } else {
    out << fmt::format(
        "study '{}' finished: {} evaluations requested; {} designs computed now ({} infeasible "
        "at the geometric gate, {} failed), {} requests served from the database\n",
        c.name, summary["evaluations"].get<long>(), st.computed(), prog.infeasible, prog.failed,
        st.cached());
    if (summary.contains("pareto")) {
      out << fmt::format("Pareto set: {} design(s)\n", summary["pareto"].size());
      for (const auto& d : summary["pareto"])
        out << fmt::format("  design {:04d}  x = {}  f = {}\n", d["design"].get<int>(),
                           d["x"].dump(), d["f"].dump());
    } else {
      out << fmt::format("best: design {:04d} x = {} f = {} ({})\n",
                         summary["best"]["design"].get<int>(), summary["best"]["x"].dump(),
                         summary["best"]["f"].dump(), summary["stop_reason"].get<std::string>());
    }
    out << "results in " << c.output.string() << " (hullopt study report " << c.output.string()
        << ")\n";
  }
  return summary;
}

}  // namespace hullopt::study
