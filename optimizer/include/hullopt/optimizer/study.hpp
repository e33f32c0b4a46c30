// The study engine between an algorithm and an evaluator: serves designs already evaluated from
// the cache (and the study database), runs the rest on the evaluator, commits each result the
// moment it finishes, applies the failure policy, and records generations.
#pragma once

#include <map>
#include <stdexcept>
#include <string>

#include "hullopt/optimizer/algorithm.hpp"
#include "hullopt/optimizer/evaluator.hpp"
#include "hullopt/optimizer/study_db.hpp"

namespace hullopt::opt {

// infeasible: a failed design is kept as infeasible (worst of all); retry_once: it is run once
// more, then treated as infeasible; stop: the study stops (after the batch's other evaluations
// finish and are committed) with StudyStopped.
enum class FailurePolicy { infeasible, retry_once, stop };
FailurePolicy failure_policy_from_string(const std::string& s);  // throws std::invalid_argument
std::string to_string(FailurePolicy p);

struct StudyStopped : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Population text stored per generation (see GenerationRecord).
std::string population_to_json(const std::vector<Individual>& pop);

class Study {
 public:
  // db may be null (no persistence, in-memory cache only). With a db, its evaluations fill the
  // cache: identical design vectors are never computed again. Under the stop policy a cached
  // failure is computed again (the user has presumably fixed the cause).
  Study(const Problem& p, Evaluator& ev, StudyDb* db, FailurePolicy policy);

  std::vector<Evaluation> evaluate(const std::vector<Vec>& xs);
  BatchFn batch_fn() {
    return [this](const std::vector<Vec>& xs) { return evaluate(xs); };
  }
  // Stores each generation; when the database already holds that generation (a resumed run
  // replaying), checks that the replay matches it and throws std::runtime_error if not.
  GenerationFn generation_recorder();

  // The stored result for x (from the database or computed earlier in this run), or null.
  const Evaluation* stored(const Vec& x) const {
    const auto it = cache_.find(x);
    return it == cache_.end() ? nullptr : &it->second;
  }

  long computed() const { return computed_; }  // evaluations run in this session
  long cached() const { return cached_; }      // requests served from the cache
  long failed() const { return failed_; }      // failed results handed to the algorithm
  long requested() const { return requested_; }

 private:
  const Problem& p_;
  Evaluator& ev_;
  StudyDb* db_;
  FailurePolicy policy_;
  std::map<Vec, Evaluation> cache_;
  int generation_ = 0;
  long computed_ = 0, cached_ = 0, failed_ = 0, requested_ = 0;
};

}  // namespace hullopt::opt
