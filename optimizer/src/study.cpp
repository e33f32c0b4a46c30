#include "hullopt/optimizer/study.hpp"

#include <cstdio>

namespace hullopt::opt {

FailurePolicy failure_policy_from_string(const std::string& s) {
  if (s == "infeasible") return FailurePolicy::infeasible;
  if (s == "retry") return FailurePolicy::retry_once;
  if (s == "stop") return FailurePolicy::stop;
  throw std::invalid_argument("unknown failure policy '" + s + "' (infeasible, retry, stop)");
}

std::string to_string(FailurePolicy p) {
  switch (p) {
    case FailurePolicy::infeasible:
      return "infeasible";
    case FailurePolicy::retry_once:
      return "retry";
    case FailurePolicy::stop:
      return "stop";
  }
  return "infeasible";
}

std::string population_to_json(const std::vector<Individual>& pop) {
  std::string s = "[";
  char buf[40];
  for (std::size_t i = 0; i < pop.size(); ++i) {
    const auto& ind = pop[i];
    if (i) s += ',';
    s += "{\"x\":" + vec_to_json(ind.x) + ",\"f\":" + (ind.failed ? "[]" : vec_to_json(ind.f));
    std::snprintf(buf, sizeof buf, "%.17g", ind.failed ? 0.0 : ind.cv);
    s += std::string(",\"cv\":") + buf + ",\"failed\":" + (ind.failed ? "true" : "false") + "}";
  }
  return s + "]";
}

Study::Study(const Problem& p, Evaluator& ev, StudyDb* db, FailurePolicy policy)
    : p_(p), ev_(ev), db_(db), policy_(policy) {
  if (db_) {
    for (auto& r : db_->evaluations()) {
      if (policy_ == FailurePolicy::stop && !r.e.ok()) continue;
      if (r.e.x.size() != p_.dim()) continue;
      r.e.cached = true;
      cache_[r.e.x] = std::move(r.e);
    }
  }
}

std::vector<Evaluation> Study::evaluate(const std::vector<Vec>& xs) {
  requested_ += static_cast<long>(xs.size());
  std::vector<Evaluation> out(xs.size());
  std::vector<Vec> todo;                          // distinct designs not in the cache
  std::map<Vec, std::vector<std::size_t>> where;  // design -> positions in xs
  for (std::size_t i = 0; i < xs.size(); ++i) {
    if (auto it = cache_.find(xs[i]); it != cache_.end()) {
      out[i] = it->second;
      out[i].cached = true;
      ++cached_;
      continue;
    }
    auto& pos = where[xs[i]];
    if (pos.empty()) todo.push_back(xs[i]);
    pos.push_back(i);
  }
  auto commit = [&](Evaluation e) {
    if (db_) db_->put_evaluation(e, generation_);
    ++computed_;
    const auto& pos = where.at(e.x);
    for (std::size_t k = 0; k < pos.size(); ++k) {
      out[pos[k]] = e;
      if (k > 0) {
        out[pos[k]].cached = true;
        ++cached_;
      }
    }
    cache_[e.x] = std::move(e);
  };
  std::vector<Vec> retry;
  std::string first_failure;
  ev_.run(p_, todo, [&](std::size_t i, Evaluation e) {
    if (!e.ok() && policy_ == FailurePolicy::retry_once) {
      retry.push_back(todo[i]);
      return;
    }
    if (!e.ok() && first_failure.empty())
      first_failure = "design " + vec_to_json(e.x) + ": " + e.error;
    commit(std::move(e));
  });
  if (!retry.empty()) {
    ev_.run(p_, retry, [&](std::size_t, Evaluation e) {
      e.attempts = 2;
      commit(std::move(e));
    });
  }
  for (const auto& e : out)
    if (!e.ok()) ++failed_;
  if (policy_ == FailurePolicy::stop && !first_failure.empty())
    throw StudyStopped("evaluation failed, stopping as the failure policy says: " + first_failure);
  return out;
}

GenerationFn Study::generation_recorder() {
  return [this](int gen, const std::vector<Individual>& pop, const std::string& rng_state) {
    generation_ = gen + 1;  // evaluations from now on are asked for by the next generation
    if (!db_) return;
    GenerationRecord rec{gen, population_to_json(pop), rng_state, requested_};
    if (auto old = db_->generation(gen)) {
      if (old->population != rec.population || old->rng_state != rec.rng_state)
        throw std::runtime_error("study database '" + db_->path() +
                                 "': the resumed run differs "
                                 "from the recorded one at generation " +
                                 std::to_string(gen) +
                                 " (was the problem, an option or the code changed?)");
      return;
    }
    db_->put_generation(rec);
  };
}

}  // namespace hullopt::opt
