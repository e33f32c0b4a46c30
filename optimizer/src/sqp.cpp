#include "hullopt/optimizer/sqp.hpp"

#include <nlopt.hpp>

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <map>
#include <stdexcept>

namespace hullopt::opt {
namespace {

// Values and central-difference gradients at one point; gradients empty until asked for.
struct Point {
  Outcome out;
  std::vector<Vec> grad;  // rows: f, then each g, then each h; columns: variables
};

struct Stop {
  std::string reason;
};

class Driver {
 public:
  Driver(const Problem& p, const SqpOptions& o, const BatchFn& eval) : p_(p), o_(o), eval_(eval) {}

  const Point& at(const Vec& x, bool with_grad) {
    auto it = points_.find(x);
    if (it != points_.end() && (!with_grad || !it->second.grad.empty())) return it->second;
    const std::size_t n = p_.dim();
    std::vector<Vec> batch;
    if (it == points_.end()) batch.push_back(x);
    Vec lo(n), hi(n);
    const bool central = o_.scheme == FdScheme::central;
    if (with_grad) {
      for (std::size_t i = 0; i < n; ++i) {
        const double h = o_.fd_step * std::max(1.0, std::abs(x[i]));
        // Inside the bounds the stencil is as asked; at a bound it shrinks to the inside.
        if (central) {
          Vec xp = x, xm = x;
          xp[i] = hi[i] = std::min(x[i] + h, p_.upper[i]);
          xm[i] = lo[i] = std::max(x[i] - h, p_.lower[i]);
          batch.push_back(xp);
          batch.push_back(xm);
        } else {
          Vec xs = x;
          const bool back = x[i] + h > p_.upper[i];
          xs[i] = back ? std::max(x[i] - h, p_.lower[i]) : x[i] + h;
          lo[i] = back ? xs[i] : x[i];
          hi[i] = back ? x[i] : xs[i];
          batch.push_back(xs);
        }
      }
    }
    if (evaluations_ + static_cast<long>(batch.size()) > o_.max_evaluations)
      throw Stop{"evaluation budget of " + std::to_string(o_.max_evaluations) + " reached"};
    const auto evs = eval_(batch);
    evaluations_ += static_cast<long>(batch.size());
    for (const auto& e : evs)
      if (!e.ok()) throw Stop{"evaluation failed (" + e.error + ")"};
    std::size_t k = 0;
    if (it == points_.end()) {
      it = points_.emplace(x, Point{evs[0].out, {}}).first;
      k = 1;
      note_center(x, it->second.out);
    }
    if (with_grad) {
      ++iterations_;
      const std::size_t rows = 1 + p_.n_ineq + p_.n_eq;
      auto value = [&](const Outcome& out, std::size_t r) {
        if (r == 0) return out.f[0];
        if (r <= p_.n_ineq) return out.g[r - 1];
        return out.h[r - 1 - p_.n_ineq];
      };
      it->second.grad.assign(rows, Vec(n, 0.0));
      const Outcome& centre = it->second.out;
      for (std::size_t i = 0; i < n; ++i) {
        const double dx = hi[i] - lo[i];
        for (std::size_t r = 0; r < rows; ++r) {
          double d = 0.0;
          if (central) {
            d = value(evs[k].out, r) - value(evs[k + 1].out, r);
          } else {
            const bool back = lo[i] < x[i];
            d = back ? value(centre, r) - value(evs[k].out, r)
                     : value(evs[k].out, r) - value(centre, r);
          }
          it->second.grad[r][i] = dx > 0.0 ? d / dx : 0.0;
        }
        k += central ? 2 : 1;
      }
    }
    return it->second;
  }

  long evaluations() const { return evaluations_; }
  int iterations() const { return iterations_; }
  const Vec& best_x() const { return best_x_; }
  bool has_best() const { return !best_x_.empty(); }

 private:
  void note_center(const Vec& x, const Outcome& out) {
    const double cv = violation(out, 1e-8);
    const bool better = best_x_.empty() || cv < best_cv_ || (cv == best_cv_ && out.f[0] < best_f_);
    if (better) {
      best_x_ = x;
      best_cv_ = cv;
      best_f_ = out.f[0];
    }
  }

  const Problem& p_;
  const SqpOptions& o_;
  const BatchFn& eval_;
  std::map<Vec, Point> points_;
  long evaluations_ = 0;
  int iterations_ = 0;
  Vec best_x_;
  double best_cv_ = std::numeric_limits<double>::infinity();
  double best_f_ = std::numeric_limits<double>::infinity();
};

struct Ctx {
  Driver* d;
  const Problem* p;
  std::string* stop;
  std::exception_ptr error;  // anything else thrown inside a callback, rethrown after NLopt
};

template <class F>
auto guarded(Ctx* c, F&& f) {
  try {
    return f();
  } catch (const Stop& s) {
    *c->stop = s.reason;
    throw nlopt::forced_stop();
  } catch (...) {
    // NLopt's C++ wrapper would swallow it (a stop policy, a database error, a crash).
    c->error = std::current_exception();
    throw nlopt::forced_stop();
  }
}

double objective(unsigned n, const double* x, double* grad, void* data) {
  auto* c = static_cast<Ctx*>(data);
  return guarded(c, [&] {
    const auto& pt = c->d->at(Vec(x, x + n), grad != nullptr);
    if (grad) std::copy(pt.grad[0].begin(), pt.grad[0].end(), grad);
    return pt.out.f[0];
  });
}

template <bool kEquality>
void constraints(unsigned m, double* result, unsigned n, const double* x, double* grad,
                 void* data) {
  auto* c = static_cast<Ctx*>(data);
  guarded(c, [&] {
    const auto& pt = c->d->at(Vec(x, x + n), grad != nullptr);
    const std::size_t first = kEquality ? 1 + c->p->n_ineq : 1;
    for (unsigned j = 0; j < m; ++j) {
      result[j] = kEquality ? pt.out.h[j] : pt.out.g[j];
      if (grad) std::copy(pt.grad[first + j].begin(), pt.grad[first + j].end(), grad + j * n);
    }
    return 0;
  });
}

std::string describe(nlopt::result r) {
  switch (r) {
    case nlopt::SUCCESS:
      return "success";
    case nlopt::STOPVAL_REACHED:
      return "stopval reached";
    case nlopt::FTOL_REACHED:
      return "ftol reached";
    case nlopt::XTOL_REACHED:
      return "xtol reached";
    case nlopt::MAXEVAL_REACHED:
      return "maxeval reached";
    case nlopt::MAXTIME_REACHED:
      return "maxtime reached";
    default:
      return "nlopt result " + std::to_string(static_cast<int>(r));
  }
}

}  // namespace

SqpResult sqp(const Problem& p, const SqpOptions& opt, const BatchFn& eval) {
  validate(p);
  if (p.n_obj != 1)
    throw std::invalid_argument("sqp: problem '" + p.name + "' has " + std::to_string(p.n_obj) +
                                " objectives; SQP takes one");
  if (!(opt.fd_step > 0.0)) throw std::invalid_argument("sqp: finite-difference step must be > 0");
  if (!(opt.xtol_abs >= 0.0)) throw std::invalid_argument("sqp: xtol_abs must be >= 0");
  if (opt.max_evaluations < 1) throw std::invalid_argument("sqp: evaluation budget must be >= 1");
  const std::size_t n = p.dim();
  Vec x = opt.x0;
  if (x.empty() && p.x0) x = *p.x0;
  if (x.empty()) {
    x.resize(n);
    for (std::size_t i = 0; i < n; ++i) x[i] = 0.5 * (p.lower[i] + p.upper[i]);
  }
  if (x.size() != n)
    throw std::invalid_argument("sqp: x0 has " + std::to_string(x.size()) + " values, problem '" +
                                p.name + "' has " + std::to_string(n) + " variables");
  for (std::size_t i = 0; i < n; ++i) x[i] = std::clamp(x[i], p.lower[i], p.upper[i]);

  Driver d(p, opt, eval);
  std::string stop;
  Ctx ctx{&d, &p, &stop, nullptr};
  nlopt::opt o(nlopt::LD_SLSQP, static_cast<unsigned>(n));
  o.set_lower_bounds(p.lower);
  o.set_upper_bounds(p.upper);
  o.set_min_objective(objective, &ctx);
  if (p.n_ineq > 0) o.add_inequality_mconstraint(constraints<false>, &ctx, Vec(p.n_ineq, 1e-8));
  if (p.n_eq > 0) o.add_equality_mconstraint(constraints<true>, &ctx, Vec(p.n_eq, 1e-8));
  o.set_ftol_rel(opt.ftol_rel);
  o.set_xtol_rel(opt.xtol_rel);
  if (opt.xtol_abs > 0.0) o.set_xtol_abs(opt.xtol_abs);

  SqpResult r;
  Vec xf = x;
  try {
    double fval = 0.0;
    r.stop_reason = describe(o.optimize(xf, fval));
  } catch (const nlopt::forced_stop&) {
    if (ctx.error) std::rethrow_exception(ctx.error);
    r.stop_reason = stop.empty() ? "forced stop" : stop;
    xf = d.has_best() ? d.best_x() : x;
  } catch (const std::exception& e) {
    if (ctx.error) std::rethrow_exception(ctx.error);
    // SLSQP gives up (e.g. "more than 3*n iterations in LSQ subproblem"): keep the best point.
    r.stop_reason = std::string("nlopt: ") + e.what();
    xf = d.has_best() ? d.best_x() : x;
  }
  // The final point is normally cached already; when it is not, this costs one evaluation.
  try {
    const auto& pt = d.at(xf, false);
    r.f = pt.out.f[0];
    r.cv = violation(pt.out, 0.0);
  } catch (const Stop& s) {
    xf = d.has_best() ? d.best_x() : xf;
    if (d.has_best()) {
      const auto& pt = d.at(xf, false);
      r.f = pt.out.f[0];
      r.cv = violation(pt.out, 0.0);
    } else {
      r.stop_reason += "; " + s.reason;
      r.f = std::numeric_limits<double>::quiet_NaN();
      r.cv = std::numeric_limits<double>::infinity();
    }
  }
  r.x = xf;
  r.evaluations = d.evaluations();
  r.iterations = d.iterations();
  return r;
}

}  // namespace hullopt::opt
