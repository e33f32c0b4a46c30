// The record of one evaluation, as the evaluators produce it and the study database stores it.
#pragma once

#include <string>
#include <string_view>

#include "hullopt/optimizer/problem.hpp"

namespace hullopt::opt {

enum class EvalStatus { ok, failed, timeout };

std::string_view to_string(EvalStatus s);
EvalStatus eval_status_from_string(std::string_view s);  // throws std::invalid_argument

struct Evaluation {
  Vec x;
  Outcome out;
  EvalStatus status = EvalStatus::ok;
  std::string error;      // why it failed (empty when ok)
  double wall_s = 0.0;    // seconds the evaluation ran
  int worker = 0;         // which worker ran it
  double started = 0.0;   // Unix time, seconds
  double finished = 0.0;  // Unix time, seconds
  int attempts = 1;
  bool cached = false;  // served from the study database, not computed in this run

  bool ok() const { return status == EvalStatus::ok; }
};

// Checks counts and finiteness of an outcome against a problem; an empty string when fine.
std::string check_outcome(const Problem& p, const Outcome& o);

// Runs p.evaluate once, inline, turning an exception or a bad outcome into a failed Evaluation.
Evaluation evaluate_once(const Problem& p, std::span<const double> x, const EvalContext& ctx);

// Unix time now, in seconds.
double unix_now();

}  // namespace hullopt::opt
