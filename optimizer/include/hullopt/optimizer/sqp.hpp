// SQP for one objective with inequality and equality constraints and bounds: NLopt's SLSQP with
// gradients by finite differences (second-order central by default), the stencil of one gradient
// evaluated as one batch (so in parallel when the batch function is parallel).
#pragma once

#include <string>

#include "hullopt/optimizer/algorithm.hpp"

namespace hullopt::opt {

// Central: (F(x + h) - F(x - h)) / 2h, second order, 2 N evaluations per gradient (the paper's).
// Forward: (F(x + h) - F(x)) / h, first order, N evaluations (backward at an upper bound).
enum class FdScheme { central, forward };

struct SqpOptions {
  Vec x0;  // empty: the problem's x0, else the centre of the bounds
  FdScheme scheme = FdScheme::central;
  double fd_step = 1e-6;  // relative step: h_i = fd_step * max(1, |x_i|)
  double ftol_rel = 1e-12;
  double xtol_rel = 1e-10;
  // Absolute step tolerance in every variable's own units (0: off). xtol_rel alone never stops an
  // iterate that creeps along a variable near 0, where each step still costs a whole stencil.
  double xtol_abs = 0.0;
  long max_evaluations = 2000;  // designs requested, stencils included
};

struct SqpResult {
  Vec x;
  double f = 0.0;
  double cv = 0.0;       // constraint violation at x (equalities with no tolerance)
  long evaluations = 0;  // designs requested (cache hits included)
  int iterations = 0;    // gradient evaluations
  std::string stop_reason;
};

// Throws std::invalid_argument for a bad problem (more than one objective) or option.
SqpResult sqp(const Problem& p, const SqpOptions& opt, const BatchFn& eval);

}  // namespace hullopt::opt
