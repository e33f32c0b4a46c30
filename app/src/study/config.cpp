// Reading the study file: each table is read through a Section that remembers which keys it
// consumed, so that any key left over is reported as unknown, with its line.
#include "hullopt/study/config.hpp"

#include <toml++/toml.h>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "hullopt/study/quantities.hpp"

namespace hullopt::study {
namespace {

namespace fs = std::filesystem;

class Section {
 public:
  Section(const toml::table* t, std::string name, const fs::path& file)
      : t_(t), name_(std::move(name)), file_(file) {}

  [[noreturn]] void fail(const toml::node* at, const std::string& key,
                         const std::string& msg) const {
    std::string where = file_.string();
    const toml::node* n = at != nullptr ? at : t_;
    if (n != nullptr && n->source().begin.line > 0)
      where += ":" + std::to_string(n->source().begin.line);
    throw StudyError(where + ": key '" + qualified(key) + "': " + msg);
  }
  std::string qualified(const std::string& key) const {
    return name_.empty() ? key : key.empty() ? name_ : name_ + "." + key;
  }
  const toml::node* node(const std::string& key) {
    used_.insert(key);
    return t_ != nullptr ? t_->get(key) : nullptr;
  }
  bool has(const std::string& key) const { return t_ != nullptr && t_->contains(key); }

  void number(const std::string& key, double& v, double lo = -HUGE_VAL, double hi = HUGE_VAL,
              bool open_lo = false) {
    const toml::node* n = node(key);
    if (n == nullptr) return;
    if (!n->is_number()) fail(n, key, "must be a number");
    const double d = n->value<double>().value();
    if (!std::isfinite(d) || d < lo || d > hi || (open_lo && d <= lo))
      fail(n, key, range_text(d, lo, hi, open_lo));
    v = d;
  }
  void number(const std::string& key, std::optional<double>& v, double lo = -HUGE_VAL,
              double hi = HUGE_VAL, bool open_lo = false) {
    if (!has(key)) {
      node(key);
      return;
    }
    double d = 0.0;
    number(key, d, lo, hi, open_lo);
    v = d;
  }
  template <class I>
  void integer(const std::string& key, I& v, long long lo, long long hi) {
    const toml::node* n = node(key);
    if (n == nullptr) return;
    if (!n->is_integer()) fail(n, key, "must be an integer");
    const long long d = n->value<long long>().value();
    if (d < lo || d > hi)
      fail(n, key,
           std::to_string(d) + " is out of range [" + std::to_string(lo) + ", " +
               std::to_string(hi) + "]");
    v = static_cast<I>(d);
  }
  void boolean(const std::string& key, bool& v) {
    const toml::node* n = node(key);
    if (n == nullptr) return;
    if (!n->is_boolean()) fail(n, key, "must be true or false");
    v = n->value<bool>().value();
  }
  void text(const std::string& key, std::string& v, const std::vector<std::string>& allowed = {}) {
    const toml::node* n = node(key);
    if (n == nullptr) return;
    if (!n->is_string()) fail(n, key, "must be a string");
    const std::string s = n->value<std::string>().value();
    if (!allowed.empty()) {
      bool ok = false;
      std::string list;
      for (const auto& a : allowed) {
        ok = ok || a == s;
        list += (list.empty() ? "" : ", ") + a;
      }
      if (!ok) fail(n, key, "'" + s + "' is not one of: " + list);
    }
    v = s;
  }
  void path(const std::string& key, fs::path& v) {
    std::string s;
    const bool present = has(key);
    text(key, s);
    if (!present) return;
    if (s.empty()) fail(node(key), key, "must not be empty");
    v = fs::path(s).is_absolute() ? fs::path(s) : (file_.parent_path() / s).lexically_normal();
  }
  void numbers(const std::string& key, std::vector<double>& v) {
    const toml::node* n = node(key);
    if (n == nullptr) return;
    const toml::array* a = n->as_array();
    if (a == nullptr) fail(n, key, "must be an array of numbers");
    v.clear();
    for (const auto& e : *a) {
      if (!e.is_number()) fail(&e, key, "must be an array of numbers");
      const double d = e.value<double>().value();
      if (!std::isfinite(d)) fail(&e, key, "holds a value that is not finite");
      v.push_back(d);
    }
  }
  void strings(const std::string& key, std::vector<std::string>& v) {
    const toml::node* n = node(key);
    if (n == nullptr) return;
    const toml::array* a = n->as_array();
    if (a == nullptr) fail(n, key, "must be an array of strings");
    v.clear();
    for (const auto& e : *a) {
      if (!e.is_string()) fail(&e, key, "must be an array of strings");
      v.push_back(e.value<std::string>().value());
    }
  }
  // Either a number (fixed value) or [lower, upper].
  void variable(const std::string& key, Variable& v, double lo, double hi) {
    const toml::node* n = node(key);
    if (n == nullptr) return;
    if (n->is_number()) {
      const double d = n->value<double>().value();
      if (!std::isfinite(d) || d < lo || d > hi) fail(n, key, range_text(d, lo, hi, false));
      v.lower = v.upper = d;
      return;
    }
    const toml::array* a = n->as_array();
    if (a == nullptr || a->size() != 2 || !(*a)[0].is_number() || !(*a)[1].is_number())
      fail(n, key, "must be a fixed value or a range [lower, upper]");
    v.lower = (*a)[0].value<double>().value();
    v.upper = (*a)[1].value<double>().value();
    if (!(v.lower <= v.upper)) fail(n, key, "lower bound above upper bound");
    if (v.lower < lo || v.upper > hi)
      fail(n, key, "the range must lie within [" + fmt_num(lo) + ", " + fmt_num(hi) + "]");
  }
  // Every key of the table must have been read.
  void finish() const {
    if (t_ == nullptr) return;
    for (const auto& [k, n] : *t_) {
      const std::string key(k.str());
      if (!used_.contains(key)) fail(&n, key, "unknown key (see docs/study.md)");
    }
  }
  const toml::table* table() const { return t_; }

  static std::string fmt_num(double d) {
    std::ostringstream s;
    s << d;
    return s.str();
  }

 private:
  static std::string range_text(double d, double lo, double hi, bool open_lo) {
    std::string r = fmt_num(d) + " is not allowed: must be ";
    if (std::isfinite(lo) && std::isfinite(hi))
      return r + "in " + (open_lo ? "(" : "[") + fmt_num(lo) + ", " + fmt_num(hi) + "]";
    if (std::isfinite(lo)) return r + (open_lo ? "> " : ">= ") + fmt_num(lo);
    if (std::isfinite(hi)) return r + "<= " + fmt_num(hi);
    return r + "finite";
  }
  const toml::table* t_;
  std::string name_;
  fs::path file_;
  std::set<std::string> used_;
};

// A sub-table of the root: a missing one reads as empty; a non-table is an error.
const toml::table* sub(Section& root, const std::string& key) {
  const toml::node* n = root.node(key);
  if (n == nullptr) return nullptr;
  if (!n->is_table()) root.fail(n, key, "must be a table ([" + key + "])");
  return n->as_table();
}

const toml::array* array_of_tables(Section& root, const std::string& key) {
  const toml::node* n = root.node(key);
  if (n == nullptr) return nullptr;
  const toml::array* a = n->as_array();
  if (a == nullptr || !a->is_array_of_tables())
    root.fail(n, key, "must be an array of tables ([[" + key + "]])");
  return a;
}

void check_quantity(Section& s, const std::string& key, const std::string& q) {
  if (find_quantity(q) == nullptr) {
    std::string list;
    for (const auto& d : all_quantities()) list += (list.empty() ? "" : ", ") + d.name;
    s.fail(s.table() ? s.table()->get(key) : nullptr, key,
           "unknown quantity '" + q + "' (known: " + list + ")");
  }
}

}  // namespace

std::vector<Variable> StudyConfig::free_variables() const {
  std::vector<Variable> v;
  for (const Variable* p : {&design.t, &design.dcp, &design.dlp})
    if (p->free()) v.push_back(*p);
  return v;
}

StudyConfig load_study(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw StudyError(file.string() + ": cannot read the study file (does it exist?)");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_study(ss.str(), fs::absolute(file).lexically_normal());
}

StudyConfig parse_study(const std::string& text, const fs::path& file) {
  toml::table root_table;
  try {
    root_table = toml::parse(text, file.string());
  } catch (const toml::parse_error& e) {
    throw StudyError(file.string() + ":" + std::to_string(e.source().begin.line) + ": " +
                     std::string(e.description()));
  }
  StudyConfig c;
  c.file = file;
  c.name = file.stem().string();
  c.output = file.parent_path() / ("out-" + file.stem().string());
  Section root(&root_table, "", file);

  {
    Section s(sub(root, "study"), "study", file);
    s.text("name", c.name);
    s.path("output", c.output);
    s.finish();
  }
  {
    const toml::array* a = array_of_tables(root, "parents");
    if (a == nullptr || a->empty())
      root.fail(nullptr, "parents",
                "a study needs one or two [[parents]] tables, each with file = \"HULL.igs\"");
    if (a->size() > 2)
      root.fail(&(*a)[2], "parents", "at most two parents (blending, Eq. 11, takes two)");
    int reference = -1;
    for (std::size_t i = 0; i < a->size(); ++i) {
      Section s((*a)[i].as_table(), "parents[" + std::to_string(i) + "]", file);
      ParentSpec p;
      if (!s.has("file")) s.fail(nullptr, "file", "missing: the parent's IGES file");
      s.path("file", p.file);
      p.name = p.file.stem().string();
      s.text("name", p.name);
      s.text("unit", p.unit, {"file", "m", "mm", "cm", "in", "ft"});
      s.text("axes", p.axes);
      s.text("body", p.body, {"auto", "half", "full"});
      s.number("draft", p.draft, 0.0, HUGE_VAL, true);
      s.number("waterline", p.waterline);
      s.number("lpp", p.lpp, 0.0, HUGE_VAL, true);
      s.number("ap", p.ap);
      if (p.draft && p.waterline)
        s.fail(s.table()->get("waterline"), "waterline", "give draft or waterline, not both");
      bool is_ref = false;
      s.boolean("reference", is_ref);
      if (is_ref) {
        if (reference >= 0)
          s.fail(s.table()->get("reference"), "reference", "only one parent can be the reference");
        reference = static_cast<int>(i);
      }
      s.finish();
      c.parents.push_back(std::move(p));
    }
    c.reference_parent = reference < 0 ? 0 : reference;
  }
  {
    Section s(sub(root, "design"), "design", file);
    auto& d = c.design;
    s.boolean("allow_extrapolation", d.allow_extrapolation);
    const double tlim = d.allow_extrapolation ? 2.0 : 1.0;
    s.variable("T", d.t, d.allow_extrapolation ? -1.0 : 0.0, tlim);
    s.variable("dCp", d.dcp, -1.0, 1.0);
    s.variable("dLp", d.dlp, -1.0, 1.0);
    s.number("dCp_max", d.dcp_max, 0.0, 0.2);
    s.number("dLp_max", d.dlp_max, 0.0, 0.5);
    s.text("body", d.body, {"aft", "fore"});
    s.finish();
    if (c.parents.size() == 1) {
      if (!s.has("T")) d.t.lower = d.t.upper = 0.0;
      if (d.t.lower != 0.0 || d.t.upper != 0.0)
        s.fail(s.table() ? s.table()->get("T") : nullptr, "T",
               "blending needs two parents; with one parent leave T out (or T = 0)");
    }
    if (c.free_variables().empty())
      s.fail(nullptr, "", "no free design variable: give at least one of T, dCp, dLp a range");
  }
  {
    Section s(sub(root, "condition"), "condition", file);
    auto& m = c.condition;
    s.number("reynolds", m.reynolds, 0.0, HUGE_VAL, true);
    s.number("lpp", m.lpp, 0.0);
    s.number("rho", m.rho, 0.0, HUGE_VAL, true);
    s.number("nu", m.nu, 0.0, HUGE_VAL, true);
    s.number("scale", m.scale, 1.0);
    s.number("delta_cf", m.delta_cf, -0.01, 0.01);
    s.finish();
  }
  {
    Section s(sub(root, "propeller"), "propeller", file);
    auto& p = c.propeller;
    s.text("model", p.model, {"wageningen-b", "table"});
    s.path("table", p.table);
    if (p.model == "table" && p.table.empty())
      s.fail(nullptr, "table", "model = \"table\" needs table = \"OPEN_WATER.csv\" (J, KT, KQ)");
    s.number("diameter", p.diameter, 0.0);
    s.number("pitch_ratio", p.pitch_ratio, 0.5, 1.4);
    s.number("area_ratio", p.area_ratio, 0.3, 1.05);
    s.integer("blades", p.blades, 2, 7);
    s.number("hub_ratio", p.hub_ratio, 0.0, 0.5);
    s.number("x", p.x, 0.5, 1.2);
    s.number("z", p.z);
    s.finish();
  }
  {
    Section s(sub(root, "grid"), "grid", file);
    auto& g = c.grid;
    s.text("level", g.level, {"coarse", "medium", "fine"});
    s.integer("ni", g.ni, 0, 2000);
    s.integer("nj", g.nj, 0, 2000);
    s.integer("nk", g.nk, 0, 2000);
    s.number("y_plus", g.y_plus, 0.0, 300.0, true);
    s.number("far_field", g.far_field, 0.5, 20.0);
    s.number("min_quality", g.min_quality, -1.0, 1.0);
    s.finish();
  }
  {
    Section s(sub(root, "rans"), "rans", file);
    auto& r = c.rans;
    s.text("turbulence", r.turbulence, {"laminar", "baldwin-lomax", "k-omega-sst"});
    s.integer("max_iterations", r.max_iterations, 1, 10000000);
    s.number("residual_drop", r.residual_drop, 0.0, 1.0, true);
    s.number("force_tolerance", r.force_tolerance, 0.0, 1.0, true);
    s.integer("threads", r.threads, 0, 4096);
    s.number("pressure_relaxation", r.pressure_relaxation, 0.0, 1.0, true);
    s.integer("freeze_eddy_viscosity", r.freeze_eddy_viscosity, 0, 10000000);
    s.finish();
  }
  {
    Section s(sub(root, "selfprop"), "selfprop", file);
    auto& p = c.selfprop;
    s.integer("max_iterations", p.max_iterations, 1, 1000);
    s.number("thrust_tolerance", p.thrust_tolerance, 0.0, 1.0, true);
    s.integer("rans_iterations", p.rans_iterations, 1, 10000000);
    s.number("flow_tolerance", p.flow_tolerance, 0.0, 1.0, true);
    s.integer("flow_window", p.flow_window, 1, 10000000);
    s.text("propeller_model", p.propeller_model, {"prescribed", "interactive"});
    s.text("propeller_induction", p.propeller_induction, {"momentum", "vortex"});
    // The induction is a part of the interactive model; with the prescribed one it would be
    // silently ignored.
    if (p.propeller_induction != "momentum" && p.propeller_model != "interactive")
      s.fail(s.node("propeller_induction"), "propeller_induction",
             "applies to propeller_model = \"interactive\" only; set that too, or remove it");
    s.number("load_relaxation", p.load_relaxation, 0.0, 1.0, true);
    s.finish();
  }
  {
    Section s(sub(root, "manoeuvring"), "manoeuvring", file);
    auto& m = c.manoeuvring;
    s.text("test", m.test);
    {
      const auto slash = m.test.find('/');
      char* e1 = nullptr;
      char* e2 = nullptr;
      const double a = slash == std::string::npos ? 0 : std::strtod(m.test.c_str(), &e1);
      const double b =
          slash == std::string::npos ? 0 : std::strtod(m.test.c_str() + slash + 1, &e2);
      if (slash == std::string::npos || e1 != m.test.c_str() + slash || *e2 != '\0' || !(a > 0) ||
          !(b > 0) || a > 35)
        s.fail(s.table() ? s.table()->get("test") : nullptr, "test",
               "'" + m.test + "' is not a zigzag δ/ψ such as \"10/10\" or \"20/20\"");
    }
    s.integer("first_side", m.first_side, -1, 1);
    if (m.first_side == 0)
      s.fail(s.table()->get("first_side"), "first_side", "must be 1 (starboard) or -1 (port)");
    s.text("reference_ship", m.reference_ship);
    s.text("wake", m.wake, {"auto", "selfprop", "model"});
    s.finish();
  }
  {
    Section s(sub(root, "objectives"), "objectives", file);
    if (s.has("minimize")) s.strings("minimize", c.objectives);
    s.finish();
    if (c.objectives.empty())
      s.fail(s.table()->get("minimize"), "minimize", "needs at least one objective");
    for (const auto& q : c.objectives) check_quantity(s, "minimize", q);
  }
  bool has_displacement_bound = false;
  if (const toml::array* a = array_of_tables(root, "constraints")) {
    for (std::size_t i = 0; i < a->size(); ++i) {
      Section s((*a)[i].as_table(), "constraints[" + std::to_string(i) + "]", file);
      ConstraintSpec k;
      if (!s.has("quantity")) s.fail(nullptr, "quantity", "missing: which quantity is bounded");
      s.text("quantity", k.quantity);
      check_quantity(s, "quantity", k.quantity);
      s.number("min", k.min);
      s.number("max", k.max);
      if (!k.min && !k.max) s.fail(nullptr, "", "give min, max or both");
      if (k.min && k.max && *k.min > *k.max) s.fail(s.table()->get("max"), "max", "below min");
      s.finish();
      has_displacement_bound = has_displacement_bound || k.quantity == "displacement_ratio";
      c.constraints.push_back(k);
    }
  }
  if (!has_displacement_bound)
    c.constraints.insert(c.constraints.begin(), {"displacement_ratio", 0.998, std::nullopt});
  if (const toml::array* a = array_of_tables(root, "correlation")) {
    std::set<std::string> seen;
    for (std::size_t i = 0; i < a->size(); ++i) {
      Section s((*a)[i].as_table(), "correlation[" + std::to_string(i) + "]", file);
      CorrelationSpec k;
      if (!s.has("quantity")) s.fail(nullptr, "quantity", "missing: which quantity is corrected");
      s.text("quantity", k.quantity);
      check_quantity(s, "quantity", k.quantity);
      if (!seen.insert(k.quantity).second)
        s.fail(s.table()->get("quantity"), "quantity", "a second curve for '" + k.quantity + "'");
      s.numbers("computed", k.computed);
      s.numbers("measured", k.measured);
      s.text("form", k.form, {"linear", "proportional"});
      s.finish();
      if (k.computed.size() != k.measured.size())
        s.fail(s.table()->get("measured"), "measured",
               std::to_string(k.measured.size()) + " values for " +
                   std::to_string(k.computed.size()) +
                   " computed ones: give one measured value per computed value");
      if (k.computed.empty())
        s.fail(nullptr, "computed", "needs at least one (computed, measured) pair");
      if (k.form == "linear" && k.computed.size() >= 2) {
        bool distinct = false;
        for (double v : k.computed) distinct = distinct || v != k.computed[0];
        if (!distinct)
          s.fail(s.table()->get("computed"), "computed",
                 "a linear fit needs at least two different computed values (or form = "
                 "\"proportional\")");
      }
      if (k.form == "proportional" || k.computed.size() == 1) {
        double sc = 0;
        for (double v : k.computed) sc += v * v;
        if (!(sc > 0))
          s.fail(s.table()->get("computed"), "computed", "all zero: no proportional fit");
      }
      c.correlations.push_back(k);
    }
  }
  {
    Section s(sub(root, "optimizer"), "optimizer", file);
    auto& o = c.optimizer;
    s.text("algorithm", o.algorithm, {"moga", "nsga2", "sqp"});
    if (o.algorithm == "nsga2") {
      o.crossover_rate = 0.9;
      o.mutation_rate = -1.0;
    }
    s.integer("pop", o.pop, 2, 100000);
    s.integer("generations", o.generations, 1, 100000);
    s.integer("seed", o.seed, 0, std::numeric_limits<long long>::max());
    s.number("crossover_rate", o.crossover_rate, 0.0, 1.0);
    s.number("mutation_rate", o.mutation_rate, o.algorithm == "nsga2" ? -1.0 : 0.0, 1.0);
    s.boolean("elitist", o.elitist);
    s.text("objective", o.objective);
    s.numbers("x0", o.x0);
    s.number("fd_step", o.fd_step, 0.0, 0.5, true);
    s.text("fd_scheme", o.fd_scheme, {"central", "forward"});
    s.number("xtol_abs", o.xtol_abs, 0.0);
    s.integer("max_evaluations", o.max_evaluations, 1, 100000000);
    s.integer("workers", o.workers, 1, 4096);
    s.boolean("mpi", o.mpi);
    s.number("timeout_s", o.timeout_s, 0.0);
    s.text("on_failure", o.on_failure, {"infeasible", "retry", "stop"});
    s.boolean("evaluate_parents", o.evaluate_parents);
    o.gate_infeasible = o.algorithm != "sqp";
    s.boolean("gate_infeasible", o.gate_infeasible);
    s.finish();
    if (o.algorithm == "nsga2" && o.pop < 4)
      s.fail(s.table()->get("pop"), "pop", "nsga2 needs pop >= 4");
    if (o.algorithm != "sqp" && c.objectives.size() < 2)
      s.fail(s.table() ? s.table()->get("algorithm") : nullptr, "algorithm",
             o.algorithm + " needs two or more objectives; with one use algorithm = \"sqp\"");
    if (o.algorithm == "sqp") {
      if (o.objective.empty()) o.objective = c.objectives.front();
      bool found = false;
      for (const auto& q : c.objectives) found = found || q == o.objective;
      if (!found)
        s.fail(s.table()->get("objective"), "objective",
               "'" + o.objective + "' is not among objectives.minimize");
      if (!o.x0.empty() && o.x0.size() != c.free_variables().size())
        s.fail(s.table()->get("x0"), "x0",
               std::to_string(o.x0.size()) + " values for " +
                   std::to_string(c.free_variables().size()) + " free design variables");
    }
  }
  root.finish();
  return c;
}

namespace {

// FNV-1a (64 bit) of a file's bytes: tells a resumed study that a parent file changed under
// the same name (not a security hash). Empty when the file cannot be read.
std::string content_fingerprint(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return "";
  std::uint64_t h = 14695981039346656037ULL;
  char buf[1 << 16];
  while (in.read(buf, sizeof buf) || in.gcount() > 0) {
    for (std::streamsize i = 0; i < in.gcount(); ++i) {
      h ^= static_cast<unsigned char>(buf[i]);
      h *= 1099511628211ULL;
    }
    if (!in) break;
  }
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  return hex;
}

}  // namespace

std::string result_defining_json(const StudyConfig& c) {
  using nlohmann::json;
  auto opt_num = [](const std::optional<double>& v) { return v ? json(*v) : json(nullptr); };
  json j;
  json parents = json::array();
  for (const auto& p : c.parents)
    parents.push_back({{"name", p.name},
                       {"file", p.file.string()},
                       {"content", content_fingerprint(p.file)},
                       {"unit", p.unit},
                       {"axes", p.axes},
                       {"body", p.body},
                       {"draft", opt_num(p.draft)},
                       {"waterline", opt_num(p.waterline)},
                       {"lpp", opt_num(p.lpp)},
                       {"ap", opt_num(p.ap)}});
  j["parents"] = parents;
  j["reference_parent"] = c.reference_parent;
  const auto& d = c.design;
  auto var = [](const Variable& v) { return json::array({v.lower, v.upper}); };
  j["design"] = {{"T", var(d.t)},
                 {"dCp", var(d.dcp)},
                 {"dLp", var(d.dlp)},
                 {"dCp_max", d.dcp_max},
                 {"dLp_max", d.dlp_max},
                 {"body", d.body},
                 {"allow_extrapolation", d.allow_extrapolation}};
  const auto& m = c.condition;
  j["condition"] = {{"reynolds", m.reynolds}, {"lpp", m.lpp},          {"rho", m.rho}, {"nu", m.nu},
                    {"scale", m.scale},       {"delta_cf", m.delta_cf}};
  const auto& p = c.propeller;
  j["propeller"] = {{"model", p.model},
                    {"table", p.table.string()},
                    {"diameter", p.diameter},
                    {"pitch_ratio", p.pitch_ratio},
                    {"area_ratio", p.area_ratio},
                    {"blades", p.blades},
                    {"hub_ratio", p.hub_ratio},
                    {"x", p.x},
                    {"z", p.z}};
  const auto& g = c.grid;
  j["grid"] = {{"level", g.level},
               {"ni", g.ni},
               {"nj", g.nj},
               {"nk", g.nk},
               {"y_plus", g.y_plus},
               {"far_field", g.far_field},
               {"min_quality", g.min_quality}};
  const auto& r = c.rans;
  j["rans"] = {
      {"turbulence", r.turbulence},
      {"max_iterations", r.max_iterations},
      {"residual_drop", r.residual_drop},
      {"force_tolerance", r.force_tolerance},
      {"pressure_relaxation", r.pressure_relaxation ? json(*r.pressure_relaxation) : json("auto")},
      {"freeze_eddy_viscosity", r.freeze_eddy_viscosity}};
  j["selfprop"] = {{"max_iterations", c.selfprop.max_iterations},
                   {"thrust_tolerance", c.selfprop.thrust_tolerance},
                   {"rans_iterations", c.selfprop.rans_iterations},
                   {"flow_tolerance", c.selfprop.flow_tolerance},
                   {"flow_window", c.selfprop.flow_window}};
  // Only when not the default, so that the results of existing studies keep their key.
  if (c.selfprop.propeller_model != "prescribed")
    j["selfprop"]["propeller_model"] = c.selfprop.propeller_model;
  if (c.selfprop.propeller_induction != "momentum")
    j["selfprop"]["propeller_induction"] = c.selfprop.propeller_induction;
  if (c.selfprop.load_relaxation != 1.0)
    j["selfprop"]["load_relaxation"] = c.selfprop.load_relaxation;
  const auto& z = c.manoeuvring;
  j["manoeuvring"] = {{"test", z.test},
                      {"first_side", z.first_side},
                      {"reference_ship", z.reference_ship},
                      {"wake", z.wake}};
  j["objectives"] = c.objectives;
  json cons = json::array();
  for (const auto& k : c.constraints)
    cons.push_back({{"quantity", k.quantity}, {"min", opt_num(k.min)}, {"max", opt_num(k.max)}});
  j["constraints"] = cons;
  json corr = json::array();
  for (const auto& k : c.correlations)
    corr.push_back({{"quantity", k.quantity},
                    {"computed", k.computed},
                    {"measured", k.measured},
                    {"form", k.form}});
  j["correlation"] = corr;
  const auto& o = c.optimizer;
  j["optimizer"] = {{"algorithm", o.algorithm},
                    {"pop", o.pop},
                    {"generations", o.generations},
                    {"seed", o.seed},
                    {"crossover_rate", o.crossover_rate},
                    {"mutation_rate", o.mutation_rate},
                    {"elitist", o.elitist},
                    {"objective", o.objective},
                    {"x0", o.x0},
                    {"fd_step", o.fd_step},
                    {"fd_scheme", o.fd_scheme},
                    {"max_evaluations", o.max_evaluations},
                    {"on_failure", o.on_failure},
                    {"evaluate_parents", o.evaluate_parents},
                    {"gate_infeasible", o.gate_infeasible}};
  // Only when set, so that existing studies keep their stored configuration.
  if (o.xtol_abs > 0.0) j["optimizer"]["xtol_abs"] = o.xtol_abs;
  return j.dump();
}

}  // namespace hullopt::study
