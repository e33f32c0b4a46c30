// Evaluators run a batch of designs of one problem: one after another, or on a pool of worker
// threads with a per-evaluation timeout. Results come back through a callback in the calling
// thread as each evaluation finishes, so that the caller can commit it at once.
#pragma once

#include <functional>
#include <memory>
#include <vector>

#include "hullopt/optimizer/evaluation.hpp"

namespace hullopt::opt {

using DoneFn = std::function<void(std::size_t index, Evaluation e)>;

class Evaluator {
 public:
  virtual ~Evaluator() = default;
  // Calls done(i, evaluation of xs[i]) exactly once for each i, in completion order, in the
  // calling thread. Never throws for a failed evaluation; exceptions from done propagate (the
  // evaluations still running are cancelled).
  virtual void run(const Problem& p, const std::vector<Vec>& xs, const DoneFn& done) = 0;
  virtual int workers() const = 0;
};

// workers >= 1; timeout_s <= 0 means no timeout. With one worker and no timeout the evaluations
// run inline in the calling thread. On a timeout the evaluation is recorded as timed out, its
// cancel flag is raised (an external program is killed) and its worker slot is reused; an
// in-process function that ignores the flag finishes in the background and its result is dropped.
class ThreadPoolEvaluator final : public Evaluator {
 public:
  explicit ThreadPoolEvaluator(int workers = 1, double timeout_s = 0.0);
  void run(const Problem& p, const std::vector<Vec>& xs, const DoneFn& done) override;
  int workers() const override { return workers_; }
  double timeout_s() const { return timeout_s_; }

 private:
  int workers_;
  double timeout_s_;
};

// Convenience: all results, in the order of xs.
std::vector<Evaluation> evaluate_all(Evaluator& ev, const Problem& p, const std::vector<Vec>& xs);

}  // namespace hullopt::opt
