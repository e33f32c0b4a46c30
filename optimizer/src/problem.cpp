#include "hullopt/optimizer/problem.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <stdexcept>
#include <string>

#include "hullopt/optimizer/algorithm.hpp"
#include "hullopt/optimizer/evaluation.hpp"
#include "hullopt/optimizer/pareto.hpp"

namespace hullopt::opt {

void validate(const Problem& p) {
  const std::string who = "problem '" + p.name + "': ";
  if (p.lower.empty()) throw std::invalid_argument(who + "no design variables (empty bounds)");
  if (p.lower.size() != p.upper.size())
    throw std::invalid_argument(who + "lower and upper bounds differ in length");
  for (std::size_t i = 0; i < p.dim(); ++i) {
    if (!std::isfinite(p.lower[i]) || !std::isfinite(p.upper[i]) || p.lower[i] > p.upper[i])
      throw std::invalid_argument(who + "bad bounds for variable " + std::to_string(i) + ": [" +
                                  std::to_string(p.lower[i]) + ", " + std::to_string(p.upper[i]) +
                                  "]");
  }
  if (p.n_obj == 0) throw std::invalid_argument(who + "no objectives");
  if (!p.evaluate) throw std::invalid_argument(who + "no evaluation function");
  if (p.x0 && p.x0->size() != p.dim())
    throw std::invalid_argument(who + "x0 has " + std::to_string(p.x0->size()) +
                                " values, the problem has " + std::to_string(p.dim()));
}

double violation(const Outcome& o, double eq_tol) {
  double v = 0.0;
  for (double g : o.g) v += std::max(0.0, g);
  for (double h : o.h) v += std::max(0.0, std::abs(h) - eq_tol);
  return v;
}

std::string_view to_string(EvalStatus s) {
  switch (s) {
    case EvalStatus::ok:
      return "ok";
    case EvalStatus::failed:
      return "failed";
    case EvalStatus::timeout:
      return "timeout";
  }
  return "failed";
}

EvalStatus eval_status_from_string(std::string_view s) {
  if (s == "ok") return EvalStatus::ok;
  if (s == "failed") return EvalStatus::failed;
  if (s == "timeout") return EvalStatus::timeout;
  throw std::invalid_argument("unknown evaluation status '" + std::string(s) + "'");
}

std::string check_outcome(const Problem& p, const Outcome& o) {
  auto count = [](const char* what, std::size_t got, std::size_t want) {
    return std::to_string(got) + " " + what + " returned, the problem has " + std::to_string(want);
  };
  if (o.f.size() != p.n_obj) return count("objectives", o.f.size(), p.n_obj);
  if (o.g.size() != p.n_ineq) return count("inequality constraints", o.g.size(), p.n_ineq);
  if (o.h.size() != p.n_eq) return count("equality constraints", o.h.size(), p.n_eq);
  auto finite = [](const char* what, const Vec& v) -> std::string {
    for (std::size_t i = 0; i < v.size(); ++i)
      if (!std::isfinite(v[i])) return std::string("non-finite ") + what + " " + std::to_string(i);
    return {};
  };
  if (auto e = finite("objective", o.f); !e.empty()) return e;
  if (auto e = finite("inequality constraint", o.g); !e.empty()) return e;
  return finite("equality constraint", o.h);
}

double unix_now() {
  using namespace std::chrono;
  return duration<double>(system_clock::now().time_since_epoch()).count();
}

Evaluation evaluate_once(const Problem& p, std::span<const double> x, const EvalContext& ctx) {
  Evaluation e;
  e.x.assign(x.begin(), x.end());
  e.worker = ctx.worker;
  e.started = unix_now();
  const auto t0 = std::chrono::steady_clock::now();
  try {
    e.out = p.evaluate(x, ctx);
    e.error = check_outcome(p, e.out);
    e.status = e.error.empty() ? EvalStatus::ok : EvalStatus::failed;
  } catch (const std::exception& ex) {
    e.status = EvalStatus::failed;
    e.error = ex.what();
    if (e.error.empty()) e.error = "exception without a message";
  } catch (...) {
    e.status = EvalStatus::failed;
    e.error = "unknown exception";
  }
  e.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  e.finished = unix_now();
  return e;
}

Individual make_individual(const Problem& p, const Evaluation& e) {
  Individual ind;
  ind.x = e.x;
  if (e.ok()) {
    ind.f = e.out.f;
    ind.cv = violation(e.out);
  } else {
    ind.f.assign(p.n_obj, std::numeric_limits<double>::infinity());
    ind.cv = std::numeric_limits<double>::infinity();
    ind.failed = true;
  }
  return ind;
}

void update_archive(std::vector<Individual>& archive, const Individual& ind) {
  if (ind.failed || ind.cv > 0.0) return;
  if (ind.f.size() == 2) {
    // Two objectives: the archive is kept sorted by f0 ascending, so f1 descends strictly and a
    // new design is placed and checked by binary search (a run keeps tens of thousands).
    auto it = std::lower_bound(archive.begin(), archive.end(), ind.f[0],
                               [](const Individual& a, double v) { return a.f[0] < v; });
    if (it != archive.begin() && std::prev(it)->f[1] <= ind.f[1]) return;
    if (it != archive.end() && it->f[0] == ind.f[0] && it->f[1] <= ind.f[1]) return;
    auto last = it;
    while (last != archive.end() && last->f[1] >= ind.f[1]) ++last;
    it = archive.erase(it, last);
    archive.insert(it, ind);
    return;
  }
  for (const auto& a : archive)
    if (a.f == ind.f || dominates(a.f, ind.f)) return;
  std::erase_if(archive, [&](const Individual& a) { return dominates(ind.f, a.f); });
  archive.push_back(ind);
}

}  // namespace hullopt::opt
