#include "hullopt/optimizer/evaluator.hpp"

#include <chrono>
#include <condition_variable>
#include <deque>
#include <map>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>

namespace hullopt::opt {
namespace {

using Clock = std::chrono::steady_clock;

struct Task {
  std::size_t index = 0;
  int worker = 0;
  std::atomic<bool> cancel{false};
  bool abandoned = false;  // guarded by Shared::m
  Clock::time_point deadline;
  double started = 0.0;
};

struct Shared {
  std::mutex m;
  std::condition_variable cv;
  std::deque<std::pair<std::shared_ptr<Task>, Evaluation>> done;
};

}  // namespace

ThreadPoolEvaluator::ThreadPoolEvaluator(int workers, double timeout_s)
    : workers_(workers), timeout_s_(timeout_s) {
  if (workers < 1) throw std::invalid_argument("evaluator: workers must be >= 1");
}

void ThreadPoolEvaluator::run(const Problem& p, const std::vector<Vec>& xs, const DoneFn& done) {
  if (workers_ == 1 && timeout_s_ <= 0.0) {
    for (std::size_t i = 0; i < xs.size(); ++i) {
      EvalContext ctx;
      ctx.eval_id = static_cast<long>(i);
      done(i, evaluate_once(p, xs[i], ctx));
    }
    return;
  }
  // Threads own copies of what they touch, so an abandoned one can outlive this call.
  auto prob = std::make_shared<const Problem>(p);
  auto shared = std::make_shared<Shared>();
  std::map<int, std::shared_ptr<Task>> active;  // by worker slot
  std::size_t next = 0;
  const auto timeout = std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>(timeout_s_ > 0.0 ? timeout_s_ : 0.0));

  auto cancel_all = [&] {
    std::lock_guard lock(shared->m);
    for (auto& [slot, t] : active) {
      t->abandoned = true;
      t->cancel = true;
    }
  };
  try {
    while (next < xs.size() || !active.empty()) {
      for (int slot = 0; slot < workers_ && next < xs.size(); ++slot) {
        if (active.count(slot)) continue;
        auto t = std::make_shared<Task>();
        t->index = next;
        t->worker = slot;
        t->deadline = Clock::now() + timeout;
        t->started = unix_now();
        active[slot] = t;
        std::thread([prob, shared, t, x = xs[next]] {
          EvalContext ctx;
          ctx.worker = t->worker;
          ctx.eval_id = static_cast<long>(t->index);
          ctx.cancel = &t->cancel;
          Evaluation e = evaluate_once(*prob, x, ctx);
          std::lock_guard lock(shared->m);
          if (t->abandoned) return;
          shared->done.emplace_back(t, std::move(e));
          shared->cv.notify_one();
        }).detach();
        ++next;
      }
      std::deque<std::pair<std::shared_ptr<Task>, Evaluation>> finished;
      std::vector<std::shared_ptr<Task>> expired;
      {
        std::unique_lock lock(shared->m);
        auto ready = [&] { return !shared->done.empty(); };
        if (timeout_s_ > 0.0) {
          auto first = Clock::time_point::max();
          for (auto& [slot, t] : active) first = std::min(first, t->deadline);
          shared->cv.wait_until(lock, first, ready);
        } else {
          shared->cv.wait(lock, ready);
        }
        finished.swap(shared->done);
        const auto now = Clock::now();
        for (auto& [slot, t] : active) {
          bool is_done = false;
          for (auto& f : finished) is_done = is_done || f.first == t;
          if (!is_done && timeout_s_ > 0.0 && now >= t->deadline) {
            t->abandoned = true;
            t->cancel = true;
            expired.push_back(t);
          }
        }
      }
      for (auto& [t, e] : finished) {
        active.erase(t->worker);
        done(t->index, std::move(e));
      }
      for (auto& t : expired) {
        active.erase(t->worker);
        Evaluation e;
        e.x = xs[t->index];
        e.status = EvalStatus::timeout;
        e.error = "timed out after " + std::to_string(timeout_s_) + " s";
        e.worker = t->worker;
        e.started = t->started;
        e.finished = unix_now();
        e.wall_s = e.finished - e.started;
        done(t->index, std::move(e));
      }
    }
  } catch (...) {
    cancel_all();
    throw;
  }
}

std::vector<Evaluation> evaluate_all(Evaluator& ev, const Problem& p, const std::vector<Vec>& xs) {
  std::vector<Evaluation> out(xs.size());
  ev.run(p, xs, [&](std::size_t i, Evaluation e) { out[i] = std::move(e); });
  return out;
}

}  // namespace hullopt::opt
