#include "hullopt/optimizer/pareto.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace hullopt::opt {

bool dominates(const Vec& a, const Vec& b) {
  bool better = false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i] > b[i]) return false;
    if (a[i] < b[i]) better = true;
  }
  return better;
}

bool constrained_dominates(const Vec& fa, double cva, const Vec& fb, double cvb) {
  const bool feas_a = cva <= 0.0;
  const bool feas_b = cvb <= 0.0;
  if (feas_a && feas_b) return dominates(fa, fb);
  if (feas_a != feas_b) return feas_a;
  return cva < cvb;
}

std::vector<std::vector<std::size_t>> non_dominated_sort(const std::vector<Vec>& f,
                                                         const std::vector<double>& cv) {
  const std::size_t n = f.size();
  if (!cv.empty() && cv.size() != n)
    throw std::invalid_argument("non_dominated_sort: cv and f differ in length");
  auto dom = [&](std::size_t a, std::size_t b) {
    return cv.empty() ? dominates(f[a], f[b]) : constrained_dominates(f[a], cv[a], f[b], cv[b]);
  };
  std::vector<std::vector<std::size_t>> beats(n);
  std::vector<std::size_t> beaten_by(n, 0);
  std::vector<std::vector<std::size_t>> fronts;
  std::vector<std::size_t> current;
  for (std::size_t a = 0; a < n; ++a) {
    for (std::size_t b = a + 1; b < n; ++b) {
      if (dom(a, b)) {
        beats[a].push_back(b);
        ++beaten_by[b];
      } else if (dom(b, a)) {
        beats[b].push_back(a);
        ++beaten_by[a];
      }
    }
  }
  for (std::size_t a = 0; a < n; ++a)
    if (beaten_by[a] == 0) current.push_back(a);
  while (!current.empty()) {
    std::vector<std::size_t> next;
    for (std::size_t a : current)
      for (std::size_t b : beats[a])
        if (--beaten_by[b] == 0) next.push_back(b);
    std::sort(next.begin(), next.end());
    fronts.push_back(std::move(current));
    current = std::move(next);
  }
  return fronts;
}

std::vector<double> crowding_distance(const std::vector<Vec>& f,
                                      const std::vector<std::size_t>& front) {
  const std::size_t n = front.size();
  std::vector<double> d(n, 0.0);
  if (n == 0) return d;
  const double inf = std::numeric_limits<double>::infinity();
  if (n <= 2) return std::vector<double>(n, inf);
  const std::size_t m = f[front[0]].size();
  std::vector<std::size_t> order(n);
  for (std::size_t k = 0; k < m; ++k) {
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return f[front[a]][k] < f[front[b]][k]; });
    const double lo = f[front[order.front()]][k];
    const double hi = f[front[order.back()]][k];
    d[order.front()] = inf;
    d[order.back()] = inf;
    const double range = hi - lo;
    if (!(range > 0.0) || !std::isfinite(range)) continue;
    for (std::size_t i = 1; i + 1 < n; ++i)
      d[order[i]] += (f[front[order[i + 1]]][k] - f[front[order[i - 1]]][k]) / range;
  }
  return d;
}

std::vector<std::size_t> non_dominated(const std::vector<Vec>& f) {
  std::vector<std::size_t> out;
  for (std::size_t a = 0; a < f.size(); ++a) {
    bool keep = true;
    for (std::size_t b = 0; b < f.size() && keep; ++b) {
      if (b == a) continue;
      if (dominates(f[b], f[a]) || (b < a && f[b] == f[a])) keep = false;
    }
    if (keep) out.push_back(a);
  }
  return out;
}

double hypervolume_2d(const std::vector<Vec>& points, const Vec& ref) {
  if (ref.size() != 2) throw std::invalid_argument("hypervolume_2d: reference point is not 2-D");
  std::vector<std::pair<double, double>> p;
  for (const auto& q : points) {
    if (q.size() != 2) throw std::invalid_argument("hypervolume_2d: a point is not 2-D");
    if (q[0] < ref[0] && q[1] < ref[1]) p.emplace_back(q[0], q[1]);
  }
  std::sort(p.begin(), p.end());
  double hv = 0.0;
  double best_y = ref[1];  // lowest f2 seen so far, sweeping f1 upwards
  for (const auto& [x, y] : p) {
    if (y < best_y) {
      hv += (ref[0] - x) * (best_y - y);
      best_y = y;
    }
  }
  return hv;
}

namespace {

// Slices along the last objective: between consecutive values the cross-section is the
// (m-1)-D hypervolume of the points at or below the slice.
double hv_recursive(std::vector<Vec> pts, const Vec& ref) {
  const std::size_t m = ref.size();
  if (pts.empty()) return 0.0;
  if (m == 1) {
    double lo = ref[0];
    for (const auto& q : pts) lo = std::min(lo, q[0]);
    return ref[0] - lo;
  }
  if (m == 2) return hypervolume_2d(pts, ref);
  std::sort(pts.begin(), pts.end(),
            [&](const Vec& a, const Vec& b) { return a[m - 1] < b[m - 1]; });
  const Vec sub_ref(ref.begin(), ref.end() - 1);
  std::vector<Vec> active;
  double hv = 0.0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    active.emplace_back(pts[i].begin(), pts[i].end() - 1);
    const double next = i + 1 < pts.size() ? pts[i + 1][m - 1] : ref[m - 1];
    const double depth = next - pts[i][m - 1];
    if (depth <= 0.0) continue;
    // Only the non-dominated part of the slice matters; dropping the rest keeps recursion small.
    std::vector<Vec> nd;
    for (std::size_t k : non_dominated(active)) nd.push_back(active[k]);
    active = nd;
    hv += depth * hv_recursive(active, sub_ref);
  }
  return hv;
}

}  // namespace

double hypervolume(const std::vector<Vec>& points, const Vec& ref) {
  if (ref.empty()) throw std::invalid_argument("hypervolume: empty reference point");
  std::vector<Vec> pts;
  for (const auto& q : points) {
    if (q.size() != ref.size())
      throw std::invalid_argument("hypervolume: a point and the reference differ in dimension");
    bool inside = true;
    for (std::size_t k = 0; k < q.size(); ++k) inside = inside && q[k] < ref[k];
    if (inside) pts.push_back(q);
  }
  return hv_recursive(std::move(pts), ref);
}

double igd(const std::vector<Vec>& approximation, const std::vector<Vec>& reference) {
  if (reference.empty()) throw std::invalid_argument("igd: empty reference front");
  if (approximation.empty()) return std::numeric_limits<double>::infinity();
  double sum = 0.0;
  for (const auto& r : reference) {
    double best = std::numeric_limits<double>::infinity();
    for (const auto& a : approximation) {
      if (a.size() != r.size()) throw std::invalid_argument("igd: points differ in dimension");
      double d2 = 0.0;
      for (std::size_t k = 0; k < r.size(); ++k) d2 += (a[k] - r[k]) * (a[k] - r[k]);
      best = std::min(best, d2);
    }
    sum += std::sqrt(best);
  }
  return sum / static_cast<double>(reference.size());
}

namespace {

std::vector<Vec> normalized(const std::vector<Vec>& front) {
  if (front.empty()) throw std::invalid_argument("decision pick: empty front");
  const std::size_t m = front[0].size();
  Vec lo(m, std::numeric_limits<double>::infinity()),
      hi(m, -std::numeric_limits<double>::infinity());
  for (const auto& q : front)
    for (std::size_t k = 0; k < m; ++k) {
      lo[k] = std::min(lo[k], q[k]);
      hi[k] = std::max(hi[k], q[k]);
    }
  std::vector<Vec> out = front;
  for (auto& q : out)
    for (std::size_t k = 0; k < m; ++k)
      q[k] = hi[k] > lo[k] ? (q[k] - lo[k]) / (hi[k] - lo[k]) : 0.0;
  return out;
}

}  // namespace

std::size_t pick_nearest_utopia(const std::vector<Vec>& front) {
  const auto n = normalized(front);
  std::size_t best = 0;
  double best_d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n.size(); ++i) {
    double d = 0.0;
    for (double v : n[i]) d += v * v;
    if (d < best_d) {
      best_d = d;
      best = i;
    }
  }
  return best;
}

std::size_t pick_weighted(const std::vector<Vec>& front, const Vec& weights) {
  const auto n = normalized(front);
  if (weights.size() != n[0].size())
    throw std::invalid_argument("pick_weighted: " + std::to_string(weights.size()) +
                                " weights for " + std::to_string(n[0].size()) + " objectives");
  std::size_t best = 0;
  double best_s = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n.size(); ++i) {
    double s = 0.0;
    for (std::size_t k = 0; k < weights.size(); ++k) s += weights[k] * n[i][k];
    if (s < best_s) {
      best_s = s;
      best = i;
    }
  }
  return best;
}

}  // namespace hullopt::opt
