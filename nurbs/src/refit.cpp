#include "hullopt/nurbs/refit.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include "hullopt/nurbs/evaluate.hpp"
#include "hullopt/nurbs/fit.hpp"
#include "hullopt/nurbs/intersect.hpp"

namespace hullopt::nurbs {
namespace {

constexpr double pi = std::numbers::pi;

using Polyline = std::vector<Point3>;

// Parts of a polyline at or below z = top, cut exactly at the crossings.
std::vector<Polyline> clip_below(const Polyline& pl, double top) {
  std::vector<Polyline> out;
  Polyline cur;
  for (size_t k = 0; k < pl.size(); ++k) {
    const Point3& p = pl[k];
    if (k > 0) {
      const Point3& q = pl[k - 1];
      if ((q.z() <= top) != (p.z() <= top)) {
        const double t = (top - q.z()) / (p.z() - q.z());
        cur.push_back(q + t * (p - q));
        if (p.z() > top) {
          out.push_back(std::move(cur));
          cur.clear();
        }
      }
    }
    if (p.z() <= top) cur.push_back(p);
  }
  if (cur.size() >= 2) out.push_back(std::move(cur));
  std::erase_if(out, [](const Polyline& l) { return l.size() < 2; });
  return out;
}

// One section from the keel (lowest point on the centreplane side) to the top: pieces chained by
// nearest end points; a gap between pieces becomes a straight bridge (it lies in the centreplane
// for an aperture, so it adds no volume).
Polyline chain(std::vector<Polyline> pieces) {
  Polyline out;
  if (pieces.empty()) return out;
  // Start: the end point with the lowest z among ends nearest the centreplane.
  size_t best = 0;
  bool reverse = false;
  double key = std::numeric_limits<double>::infinity();
  for (size_t k = 0; k < pieces.size(); ++k)
    for (int e = 0; e < 2; ++e) {
      const Point3& p = e == 0 ? pieces[k].front() : pieces[k].back();
      const double score = p.z() + 10.0 * std::abs(p.y());
      if (score < key) {
        key = score;
        best = k;
        reverse = e == 1;
      }
    }
  while (true) {
    Polyline piece = std::move(pieces[best]);
    pieces.erase(pieces.begin() + static_cast<std::ptrdiff_t>(best));
    if (reverse) std::reverse(piece.begin(), piece.end());
    const size_t skip = !out.empty() && (out.back() - piece.front()).norm() < 1e-12 ? 1 : 0;
    out.insert(out.end(), piece.begin() + static_cast<std::ptrdiff_t>(skip), piece.end());
    if (pieces.empty()) break;
    double gap = std::numeric_limits<double>::infinity();
    for (size_t k = 0; k < pieces.size(); ++k)
      for (int e = 0; e < 2; ++e) {
        const double d = ((e == 0 ? pieces[k].front() : pieces[k].back()) - out.back()).norm();
        if (d < gap) {
          gap = d;
          best = k;
          reverse = e == 1;
        }
      }
  }
  // Keel to top.
  if (out.front().z() > out.back().z()) std::reverse(out.begin(), out.end());
  return out;
}

// `count` points at equal girth along a polyline.
std::vector<Point3> at_equal_girth(const Polyline& pl, int count) {
  std::vector<double> s(pl.size(), 0.0);
  for (size_t k = 1; k < pl.size(); ++k) s[k] = s[k - 1] + (pl[k] - pl[k - 1]).norm();
  std::vector<Point3> out;
  size_t seg = 1;
  for (int i = 0; i < count; ++i) {
    const double target = s.back() * i / (count - 1);
    while (seg + 1 < pl.size() && s[seg] < target) ++seg;
    const double len = s[seg] - s[seg - 1];
    const double t = len > 0 ? std::clamp((target - s[seg - 1]) / len, 0.0, 1.0) : 0.0;
    out.push_back(pl[seg - 1] + t * (pl[seg] - pl[seg - 1]));
  }
  return out;
}

std::vector<double> uniform_knots(int degree, int count) {
  std::vector<double> k(static_cast<size_t>(degree + 1), 0.0);
  for (int i = 1; i < count - degree; ++i) k.push_back(static_cast<double>(i) / (count - degree));
  k.insert(k.end(), static_cast<size_t>(degree + 1), 1.0);
  return k;
}

// Extreme x of the hull below z = top (inside the trims).
std::pair<double, double> x_extent(const HullSurface& hull, double top) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const Patch& patch : hull.patches) {
    const Surface& s = patch.surface;
    const auto trims = trim_polygons(patch, 1e-5);
    constexpr int n = 200;
    for (int a = 0; a <= n; ++a)
      for (int b = 0; b <= n; ++b) {
        const double u = s.u_min() + (s.u_max() - s.u_min()) * a / n,
                     v = s.v_min() + (s.v_max() - s.v_min()) * b / n;
        if (!inside_trim(trims, {u, v})) continue;
        const Point3 p = point(s, u, v);
        if (p.z() > top) continue;
        lo = std::min(lo, p.x());
        hi = std::max(hi, p.x());
      }
  }
  return {lo, hi};
}

// Closest point on a surface by Gauss–Newton from the nearest point of a sample grid.
struct Sampled {
  const Surface* s;
  int n_u, n_v;
  std::vector<Point3> pts;
};

Sampled sample(const Surface& s, int n_u, int n_v) {
  Sampled out{&s, n_u, n_v, {}};
  for (int a = 0; a <= n_u; ++a)
    for (int b = 0; b <= n_v; ++b)
      out.pts.push_back(point(s, s.u_min() + (s.u_max() - s.u_min()) * a / n_u,
                              s.v_min() + (s.v_max() - s.v_min()) * b / n_v));
  return out;
}

double distance_to(const Sampled& g, const Point3& p) {
  size_t best = 0;
  double d2 = std::numeric_limits<double>::infinity();
  for (size_t k = 0; k < g.pts.size(); ++k) {
    const double e = (g.pts[k] - p).squaredNorm();
    if (e < d2) {
      d2 = e;
      best = k;
    }
  }
  const Surface& s = *g.s;
  double u = s.u_min() + (s.u_max() - s.u_min()) *
                             static_cast<double>(best / static_cast<size_t>(g.n_v + 1)) / g.n_u;
  double v = s.v_min() + (s.v_max() - s.v_min()) *
                             static_cast<double>(best % static_cast<size_t>(g.n_v + 1)) / g.n_v;
  double dist = std::sqrt(d2);
  for (int it = 0; it < 30; ++it) {
    const SurfaceDerivatives d = derivatives(s, u, v, 1);
    const Point3 r = d.s - p;
    dist = std::min(dist, r.norm());
    const double a = d.su.dot(d.su), b = d.su.dot(d.sv), c = d.sv.dot(d.sv);
    const double det = a * c - b * b;
    if (!(det > 0)) break;
    const double gu = r.dot(d.su), gv = r.dot(d.sv);
    const double du = -(c * gu - b * gv) / det, dv = -(a * gv - b * gu) / det;
    u = std::clamp(u + du, s.u_min(), s.u_max());
    v = std::clamp(v + dv, s.v_min(), s.v_max());
    if (std::abs(du) + std::abs(dv) < 1e-14) break;
  }
  return std::min(dist, (point(s, u, v) - p).norm());
}

}  // namespace

HullSurface refit(const HullSurface& hull, const RefitLayout& layout) {
  if (layout.poles_u < 4 || layout.poles_v < 4 || layout.stations < layout.poles_u ||
      layout.girth_samples < layout.poles_v)
    throw std::invalid_argument(
        "refit layout: need at least 4 poles per direction and more samples than poles");
  const double top = layout.top * hull.draft;
  const double mid = 0.5 * hull.lpp;
  const auto [x_lo, x_hi] = x_extent(hull, top);
  // Stay a hair inside the extremes, where the section shrinks to a point.
  const double inset = 1e-5 * hull.lpp;
  std::vector<std::vector<TrimPolygon>> trims;
  for (const Patch& p : hull.patches) trims.push_back(trim_polygons(p));
  const auto section_at = [&](double x) {
    std::vector<Polyline> pieces;
    for (size_t k = 0; k < hull.patches.size(); ++k)
      for (auto& pl : plane_section(hull.patches[k], {{x, 0, 0}, {1, 0, 0}}, 6, 1e-6, &trims[k]))
        for (auto& c : clip_below(pl.points, top)) pieces.push_back(std::move(c));
    return chain(std::move(pieces));
  };
  // At the extremes the sampled extent may overshoot the hull a little: step inwards until the
  // plane meets it.
  const auto section = [&](double x) {
    Polyline c = section_at(x);
    const double inward = x < mid ? 1.0 : -1.0;
    for (double d = 1e-5 * hull.lpp; c.size() < 2 && d < 1e-2 * hull.lpp; d *= 2.0)
      c = section_at(x + inward * d);
    if (c.size() < 2)
      throw std::invalid_argument("refit: no section of " + hull.name +
                                  " at x = " + std::to_string(x) +
                                  " m; the hull must be one body from x = " + std::to_string(x_lo) +
                                  " to " + std::to_string(x_hi) + " m");
    auto pts = at_equal_girth(c, layout.girth_samples);
    std::reverse(pts.begin(), pts.end());  // top to keel: su x sv then points outward
    return pts;
  };
  HullSurface out;
  out.lpp = hull.lpp;
  out.draft = hull.draft;
  out.half_body = hull.half_body;
  out.name = hull.name + " (refit)";
  const int rows = layout.stations, cols = layout.girth_samples;
  SurfaceFitOptions opt;
  for (int i = 0; i < rows; ++i) opt.params_u.push_back(static_cast<double>(i) / (rows - 1));
  for (int j = 0; j < cols; ++j) opt.params_v.push_back(static_cast<double>(j) / (cols - 1));
  opt.knots_u = uniform_knots(3, layout.poles_u);
  opt.knots_v = uniform_knots(3, layout.poles_v);
  const std::vector<Point3> midship = section(mid);
  for (int patch = 0; patch < 2; ++patch) {
    PointGrid g;
    g.rows = rows;
    g.cols = cols;
    for (int i = 0; i < rows; ++i) {
      const double u = opt.params_u[static_cast<size_t>(i)];
      // Stations crowd quadratically towards the ends, where sections shrink to a point.
      const double x = patch == 0
                           ? (x_lo + inset) + (mid - x_lo - inset) * (1.0 - std::cos(0.5 * pi * u))
                           : mid + (x_hi - inset - mid) * std::sin(0.5 * pi * u);
      const std::vector<Point3> pts =
          (patch == 0 && i == rows - 1) || (patch == 1 && i == 0) ? midship : section(x);
      g.points.insert(g.points.end(), pts.begin(), pts.end());
    }
    Surface s = approximate(g, 3, 3, layout.poles_u, layout.poles_v, opt);
    for (int i = 0; i < s.count_u; ++i)
      s.pole(i, s.count_v - 1).y() = 0.0;  // keel and end profiles
    const int end = patch == 0 ? 0 : s.count_u - 1;
    for (int j = 0; j < s.count_v; ++j) s.pole(end, j).y() = 0.0;
    out.patches.push_back({std::move(s), {}});
  }
  return out;
}

RefitReport refit_deviation(const HullSurface& original, const HullSurface& refitted,
                            const RefitLayout& layout, int samples) {
  RefitReport r;
  const double top = layout.top * original.draft;
  double sum2 = 0.0;
  std::vector<Sampled> grids;
  for (const Patch& q : refitted.patches) grids.push_back(sample(q.surface, 120, 60));
  for (const Patch& patch : original.patches) {
    const Surface& s = patch.surface;
    const auto trims = trim_polygons(patch, 1e-5);
    for (int a = 0; a <= samples; ++a)
      for (int b = 0; b <= samples; ++b) {
        const double u = s.u_min() + (s.u_max() - s.u_min()) * a / samples;
        const double v = s.v_min() + (s.v_max() - s.v_min()) * b / samples;
        if (!inside_trim(trims, {u, v})) continue;
        const Point3 p = point(s, u, v);
        if (p.z() > top) continue;
        double d = std::numeric_limits<double>::infinity();
        for (const Sampled& g : grids) d = std::min(d, distance_to(g, p));
        if (d > r.max_deviation) {
          r.max_deviation = d;
          r.worst = p;
        }
        sum2 += d * d;
        ++r.samples;
      }
  }
  r.rms_deviation = r.samples > 0 ? std::sqrt(sum2 / r.samples) : 0.0;
  const Hydrostatics h0 = hydrostatics(original), h1 = hydrostatics(refitted);
  r.volume_change = h1.volume / h0.volume - 1.0;
  r.wetted_surface_change = h1.wetted_surface / h0.wetted_surface - 1.0;
  if (refitted.patches.size() == 2) {
    const Surface& f = refitted.patches[0].surface;
    const Surface& a = refitted.patches[1].surface;
    for (int k = 0; k <= 200; ++k)
      r.midship_gap = std::max(
          r.midship_gap, (point(f, f.u_max(), k / 200.0) - point(a, a.u_min(), k / 200.0)).norm());
  }
  return r;
}

}  // namespace hullopt::nurbs
