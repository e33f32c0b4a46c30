#include "operators.hpp"

#include <stdexcept>
#include <string>

#include <algorithm>
#include <cmath>
#include <utility>

namespace hullopt::opt::detail {

Vec random_point(const Problem& p, Rng& rng) {
  Vec x(p.dim());
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = rng.uniform(p.lower[i], p.upper[i]);
  return x;
}

namespace {

double spread_factor(double beta, double eta, double u) {
  const double alpha = 2.0 - std::pow(beta, -(eta + 1.0));
  return u <= 1.0 / alpha ? std::pow(u * alpha, 1.0 / (eta + 1.0))
                          : std::pow(1.0 / (2.0 - u * alpha), 1.0 / (eta + 1.0));
}

}  // namespace

void sbx(const Problem& p, Vec& a, Vec& b, double eta, Rng& rng) {
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double u_do = rng.uniform();
    const double u = rng.uniform();
    const double u_swap = rng.uniform();
    if (u_do >= 0.5 || std::abs(a[i] - b[i]) <= 1e-14) continue;
    const double lo = p.lower[i], hi = p.upper[i];
    const double y1 = std::min(a[i], b[i]), y2 = std::max(a[i], b[i]);
    // The spread is limited on each side so that the children stay inside the bounds.
    const double bq1 = spread_factor(1.0 + 2.0 * (y1 - lo) / (y2 - y1), eta, u);
    const double bq2 = spread_factor(1.0 + 2.0 * (hi - y2) / (y2 - y1), eta, u);
    double c1 = std::clamp(0.5 * ((y1 + y2) - bq1 * (y2 - y1)), lo, hi);
    double c2 = std::clamp(0.5 * ((y1 + y2) + bq2 * (y2 - y1)), lo, hi);
    if (u_swap < 0.5) std::swap(c1, c2);
    a[i] = c1;
    b[i] = c2;
  }
}

void polynomial_mutation(const Problem& p, Vec& x, double rate, double eta, Rng& rng) {
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (rng.uniform() >= rate) continue;
    const double u = rng.uniform();
    const double lo = p.lower[i], hi = p.upper[i];
    const double range = hi - lo;
    if (!(range > 0.0)) continue;
    const double d1 = (x[i] - lo) / range, d2 = (hi - x[i]) / range;
    const double pw = 1.0 / (eta + 1.0);
    double dq = 0.0;
    if (u < 0.5) {
      const double v = 2.0 * u + (1.0 - 2.0 * u) * std::pow(1.0 - d1, eta + 1.0);
      dq = std::pow(v, pw) - 1.0;
    } else {
      const double v = 2.0 * (1.0 - u) + 2.0 * (u - 0.5) * std::pow(1.0 - d2, eta + 1.0);
      dq = 1.0 - std::pow(v, pw);
    }
    x[i] = std::clamp(x[i] + dq * range, lo, hi);
  }
}

void blx(const Problem& p, Vec& a, Vec& b, double alpha, Rng& rng) {
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double lo = std::min(a[i], b[i]), hi = std::max(a[i], b[i]);
    const double w = alpha * (hi - lo);
    const double u1 = rng.uniform(), u2 = rng.uniform();
    a[i] = std::clamp(lo - w + u1 * (hi - lo + 2 * w), p.lower[i], p.upper[i]);
    b[i] = std::clamp(lo - w + u2 * (hi - lo + 2 * w), p.lower[i], p.upper[i]);
  }
}

void gaussian_mutation(const Problem& p, Vec& x, double rate, double sigma, Rng& rng) {
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (rng.uniform() >= rate) continue;
    const double step = sigma * (p.upper[i] - p.lower[i]) * rng.normal();
    x[i] = std::clamp(x[i] + step, p.lower[i], p.upper[i]);
  }
}

std::vector<Individual> evaluate_batch(const Problem& p, const BatchFn& eval, const std::vector<Vec>& xs,
                                       PopulationResult& res, std::string_view who) {
  const auto evs = eval(xs);
  if (evs.size() != xs.size()) throw std::logic_error(std::string(who) + ": batch returned a wrong count");
  std::vector<Individual> out;
  for (const auto& e : evs) {
    out.push_back(make_individual(p, e));
    update_archive(res.pareto, out.back());
  }
  res.evaluations += static_cast<long>(xs.size());
  return out;
}

}  // namespace hullopt::opt::detail
