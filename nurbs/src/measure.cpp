#include "hullopt/nurbs/measure.hpp"

#include <cmath>
#include <map>
#include <mutex>
#include <numbers>

#include "hullopt/nurbs/evaluate.hpp"

namespace hullopt::nurbs {

const GaussRule& gauss_legendre(int n) {
  static std::mutex mutex;
  static std::map<int, GaussRule> cache;
  const std::lock_guard lock(mutex);
  auto it = cache.find(n);
  if (it != cache.end()) return it->second;
  GaussRule rule;
  rule.nodes.resize(static_cast<size_t>(n));
  rule.weights.resize(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    double x = std::cos(std::numbers::pi * (i + 0.75) / (n + 0.5));
    double dp = 0.0;
    for (int iter = 0; iter < 100; ++iter) {
      double p0 = 1.0, p1 = x;
      for (int k = 2; k <= n; ++k) {
        const double pk = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = pk;
      }
      dp = n * (x * p1 - p0) / (x * x - 1.0);
      const double dx = p1 / dp;
      x -= dx;
      if (std::abs(dx) < 1e-16) break;
    }
    rule.nodes[static_cast<size_t>(i)] = x;
    rule.weights[static_cast<size_t>(i)] = 2.0 / ((1.0 - x * x) * dp * dp);
  }
  return cache.emplace(n, std::move(rule)).first->second;
}

namespace {

double gauss_length(const Curve& c, double a, double b) {
  const GaussRule& g = gauss_legendre(10);
  const double h = 0.5 * (b - a), m = 0.5 * (a + b);
  double sum = 0.0;
  for (size_t k = 0; k < g.nodes.size(); ++k) sum += g.weights[k] * derivatives(c, m + h * g.nodes[k], 1)[1].norm();
  return sum * h;
}

double adaptive_length(const Curve& c, double a, double b, double whole, double tol, int depth) {
  const double m = 0.5 * (a + b);
  const double left = gauss_length(c, a, m), right = gauss_length(c, m, b);
  if (depth >= 30 || std::abs(left + right - whole) <= tol * std::max(1e-300, std::abs(left + right)))
    return left + right;
  return adaptive_length(c, a, m, left, tol, depth + 1) + adaptive_length(c, m, b, right, tol, depth + 1);
}

}  // namespace

double arc_length(const Curve& curve, double a, double b, double tolerance) {
  double total = 0.0;
  const size_t p = static_cast<size_t>(curve.degree);
  for (size_t i = p; i + 1 < curve.knots.size() - p; ++i) {
    const double lo = std::max(a, curve.knots[i]), hi = std::min(b, curve.knots[i + 1]);
    if (hi <= lo) continue;
    total += adaptive_length(curve, lo, hi, gauss_length(curve, lo, hi), tolerance, 0);
  }
  return total;
}

double arc_length(const Curve& curve, double tolerance) {
  return arc_length(curve, curve.first_param(), curve.last_param(), tolerance);
}

double surface_area(const Surface& s, int points, int subdivisions) {
  const GaussRule& g = gauss_legendre(points);
  double area = 0.0;
  const auto pu = static_cast<size_t>(s.degree_u), pv = static_cast<size_t>(s.degree_v);
  for (size_t i = pu; i + 1 < s.knots_u.size() - pu; ++i) {
    if (s.knots_u[i + 1] <= s.knots_u[i]) continue;
    for (size_t j = pv; j + 1 < s.knots_v.size() - pv; ++j) {
      if (s.knots_v[j + 1] <= s.knots_v[j]) continue;
      const double hu = (s.knots_u[i + 1] - s.knots_u[i]) / subdivisions;
      const double hv = (s.knots_v[j + 1] - s.knots_v[j]) / subdivisions;
      for (int a = 0; a < subdivisions; ++a)
        for (int b = 0; b < subdivisions; ++b) {
          const double mu = s.knots_u[i] + (a + 0.5) * hu, mv = s.knots_v[j] + (b + 0.5) * hv;
          for (size_t ku = 0; ku < g.nodes.size(); ++ku)
            for (size_t kv = 0; kv < g.nodes.size(); ++kv) {
              const auto d = derivatives(s, mu + 0.5 * hu * g.nodes[ku], mv + 0.5 * hv * g.nodes[kv], 1);
              area += g.weights[ku] * g.weights[kv] * d.su.cross(d.sv).norm() * 0.25 * hu * hv;
            }
        }
    }
  }
  return area;
}

}  // namespace hullopt::nurbs
