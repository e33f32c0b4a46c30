// A problem is bounds, objective and constraint counts, and a function that may fail or be slow.
// Conventions: every objective is minimized; inequality constraints are feasible when g(x) <= 0,
// equality constraints when h(x) == 0 (the paper's H_i >= 0 is g = -H).
#pragma once

#include <atomic>
#include <cstddef>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace hullopt::opt {

using Vec = std::vector<double>;

// What one call of the problem function hands back.
struct Outcome {
  Vec f;                 // objectives, n_obj values
  Vec g;                 // inequality constraints, n_ineq values, feasible when <= 0
  Vec h;                 // equality constraints, n_eq values, feasible when == 0
  std::string artifact;  // optional path of files the evaluation left behind
};

// Passed to the problem function: who runs it and whether it should give up (timeout, stop).
struct EvalContext {
  int worker = 0;
  long eval_id = 0;
  const std::atomic<bool>* cancel = nullptr;
  bool cancelled() const { return cancel != nullptr && cancel->load(); }
};

// Throws on failure (any exception is a failed evaluation, recorded with its message).
using EvalFn = std::function<Outcome(std::span<const double> x, const EvalContext& ctx)>;

struct Problem {
  std::string name;
  Vec lower, upper;
  std::size_t n_obj = 1;
  std::size_t n_ineq = 0;
  std::size_t n_eq = 0;
  EvalFn evaluate;
  std::optional<Vec> x0;  // a starting point for local methods (SQP); bounds' centre otherwise

  std::size_t dim() const { return lower.size(); }
};

// Throws std::invalid_argument naming what is wrong (empty bounds, lower > upper, no function).
void validate(const Problem& p);

// The tolerance within which an equality constraint counts as met by the population methods.
inline constexpr double kEqualityTolerance = 1e-4;

// Total constraint violation: sum of max(0, g_j) + sum of max(0, |h_j| - tol).
double violation(const Outcome& o, double eq_tol = kEqualityTolerance);

}  // namespace hullopt::opt
