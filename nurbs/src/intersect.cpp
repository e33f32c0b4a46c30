#include "hullopt/nurbs/intersect.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <utility>

#include "bracket_root.hpp"
#include "hullopt/nurbs/evaluate.hpp"

namespace hullopt::nurbs {
namespace {

std::vector<double> grid_params(const std::vector<double>& knots, int degree, int resolution) {
  std::vector<double> out;
  const auto p = static_cast<size_t>(degree);
  for (size_t i = p; i + 1 < knots.size() - p; ++i) {
    if (knots[i + 1] <= knots[i]) continue;
    for (int k = 0; k < resolution; ++k)
      out.push_back(knots[i] + (knots[i + 1] - knots[i]) * k / resolution);
  }
  out.push_back(knots[knots.size() - 1 - p]);
  return out;
}

struct Crossing {
  Point3 point, normal;
  Point2 uv;
};

// Marching squares on the zero set of a level function L: L.value(P), L.gradient(P), and
// L.may_cross(lo, hi) (false when no point of the box of a span's poles can be on the zero set).
template <class Level>
std::vector<SectionPolyline> level_section_impl(const Patch& patch, const Level& level,
                                                int resolution, double refine_tolerance,
                                                const std::vector<TrimPolygon>* trims) {
  const Surface& s = patch.surface;
  const auto us = grid_params(s.knots_u, s.degree_u, resolution);
  const auto vs = grid_params(s.knots_v, s.degree_v, resolution);
  const size_t nu = us.size(), nv = vs.size();
  // Convex-hull property: a knot-span cell whose poles all lie on one side of the plane cannot
  // cross it, so only cells of straddling spans are sampled (a large saving for sections).
  const auto spans = [](const std::vector<double>& knots, int degree) {
    std::vector<int> out;  // span index of every grid interval
    const auto p = static_cast<size_t>(degree);
    for (size_t i = p; i + 1 < knots.size() - p; ++i)
      if (knots[i + 1] > knots[i]) out.push_back(static_cast<int>(i));
    return out;
  };
  const auto span_u = spans(s.knots_u, s.degree_u), span_v = spans(s.knots_v, s.degree_v);
  // The pole box of span (a, b) in two passes: over the span's poles along v for every pole row,
  // then over the rows of span a (the same minima and maxima, a third of the comparisons).
  std::vector<char> active(span_u.size() * span_v.size(), 0);
  std::vector<char> row_active(span_u.size(), 0);  // any active span in u span a
  {
    const auto nrow = static_cast<size_t>(s.count_u);
    std::vector<Point3> row_lo(nrow * span_v.size()), row_hi(nrow * span_v.size());
    for (size_t b = 0; b < span_v.size(); ++b)
      for (int i = 0; i < s.count_u; ++i) {
        Point3 lo = s.pole(i, span_v[b] - s.degree_v), hi = lo;
        for (int j = span_v[b] - s.degree_v + 1; j <= span_v[b]; ++j) {
          lo = lo.cwiseMin(s.pole(i, j));
          hi = hi.cwiseMax(s.pole(i, j));
        }
        row_lo[b * nrow + static_cast<size_t>(i)] = lo;
        row_hi[b * nrow + static_cast<size_t>(i)] = hi;
      }
    for (size_t a = 0; a < span_u.size(); ++a)
      for (size_t b = 0; b < span_v.size(); ++b) {
        const size_t first = b * nrow + static_cast<size_t>(span_u[a] - s.degree_u);
        Point3 lo = row_lo[first], hi = row_hi[first];
        for (int i = 1; i <= s.degree_u; ++i) {
          lo = lo.cwiseMin(row_lo[first + static_cast<size_t>(i)]);
          hi = hi.cwiseMax(row_hi[first + static_cast<size_t>(i)]);
        }
        const char on = level.may_cross(lo, hi) ? 1 : 0;
        active[a * span_v.size() + b] = on;
        row_active[a] = static_cast<char>(row_active[a] | on);
      }
  }
  const auto row_any = [&](size_t i) {
    return row_active[std::min(i / static_cast<size_t>(resolution), span_u.size() - 1)] != 0;
  };
  const auto cell_active = [&](size_t i, size_t j) {
    const size_t a = std::min(i / static_cast<size_t>(resolution), span_u.size() - 1);
    const size_t b = std::min(j / static_cast<size_t>(resolution), span_v.size() - 1);
    return active[a * span_v.size() + b] != 0;
  };
  const double size = [&] {
    Point3 lo = s.poles.front(), hi = s.poles.front();
    for (const Point3& q : s.poles) {
      lo = lo.cwiseMin(q);
      hi = hi.cwiseMax(q);
    }
    return (hi - lo).norm();
  }();
  std::vector<double> f(nu * nv, std::numeric_limits<double>::quiet_NaN());
  const auto node = [&](size_t i, size_t j) {
    double& d = f[i * nv + j];
    if (std::isnan(d)) {
      d = level.value(point(s, us[i], vs[j]));
      // Points on the plane to round-off count as above it, so a patch edge that lies in the
      // plane (fore and after body meeting at midship) is found once, not in pieces.
      if (std::abs(d) <= 1e-12 * size) d = 1e-300;
    }
    return d;
  };
  std::vector<TrimPolygon> own;
  if (!trims) own = trim_polygons(patch);
  const std::vector<TrimPolygon>& polygons = trims ? *trims : own;
  const auto dist = [&](double u, double v) { return level.value(point(s, u, v)); };

  // Crossings on grid edges, keyed by edge: (i, j, 0) along u from (i,j), (i, j, 1) along v.
  std::map<std::tuple<size_t, size_t, int>, int> edge_id;
  std::vector<Crossing> crossings;
  const auto crossing_on = [&](size_t i, size_t j, int dir) -> int {
    const auto key = std::make_tuple(i, j, dir);
    if (auto it = edge_id.find(key); it != edge_id.end()) return it->second;
    const double u0 = us[i], v0 = vs[j];
    const double u1 = dir == 0 ? us[i + 1] : u0, v1 = dir == 0 ? v0 : vs[j + 1];
    const double fa = node(i, j), fb = dir == 0 ? node(i + 1, j) : node(i, j + 1);
    // Exact points on the plane along the edge.
    const double t =
        detail::bracket_root([&](double w) { return dist(u0 + (u1 - u0) * w, v0 + (v1 - v0) * w); },
                             0.0, 1.0, fa, fb, 1e-15);
    const double u = u0 + (u1 - u0) * t, v = v0 + (v1 - v0) * t;
    const auto d = derivatives(s, u, v, 1);
    const Point3 nn = d.su.cross(d.sv);
    crossings.push_back({d.s, nn.norm() > 0 ? Point3(nn.normalized()) : Point3::Zero(), {u, v}});
    const int id = static_cast<int>(crossings.size()) - 1;
    edge_id.emplace(key, id);
    return id;
  };

  // Segments per cell (marching squares; saddles resolved by the cell-centre value).
  std::vector<std::pair<int, int>> segments;
  for (size_t i = 0; i + 1 < nu; ++i) {
    if (!row_any(i)) continue;  // the same cells in the same order, without visiting every one
    for (size_t j = 0; j + 1 < nv; ++j) {
      if (!cell_active(i, j)) continue;
      const double c00 = node(i, j), c10 = node(i + 1, j);
      const double c11 = node(i + 1, j + 1), c01 = node(i, j + 1);
      std::vector<int> ids;  // edges in order: bottom (v=j), right (u=i+1), top (v=j+1), left (u=i)
      if ((c00 > 0) != (c10 > 0)) ids.push_back(crossing_on(i, j, 0));
      if ((c10 > 0) != (c11 > 0)) ids.push_back(crossing_on(i + 1, j, 1));
      if ((c01 > 0) != (c11 > 0)) ids.push_back(crossing_on(i, j + 1, 0));
      if ((c00 > 0) != (c01 > 0)) ids.push_back(crossing_on(i, j, 1));
      if (ids.size() == 2) {
        segments.emplace_back(ids[0], ids[1]);
      } else if (ids.size() == 4) {
        const double centre = dist(0.5 * (us[i] + us[i + 1]), 0.5 * (vs[j] + vs[j + 1]));
        if ((centre > 0) == (c00 > 0)) {
          segments.emplace_back(ids[0], ids[1]);
          segments.emplace_back(ids[2], ids[3]);
        } else {
          segments.emplace_back(ids[0], ids[3]);
          segments.emplace_back(ids[1], ids[2]);
        }
      }
    }
  }

  // Drop segments outside the trim, then chain the rest through shared crossings.
  std::vector<std::vector<int>> links(crossings.size());
  for (const auto& [a, b] : segments) {
    const Point2 mid =
        0.5 * (crossings[static_cast<size_t>(a)].uv + crossings[static_cast<size_t>(b)].uv);
    if (!inside_trim(polygons, mid)) continue;
    links[static_cast<size_t>(a)].push_back(b);
    links[static_cast<size_t>(b)].push_back(a);
  }
  std::vector<bool> used(crossings.size(), false);
  std::vector<SectionPolyline> out;
  const auto walk = [&](int start) {
    SectionPolyline pl;
    int prev = -1, cur = start;
    while (cur >= 0 && !used[static_cast<size_t>(cur)]) {
      used[static_cast<size_t>(cur)] = true;
      const Crossing& c = crossings[static_cast<size_t>(cur)];
      pl.points.push_back(c.point);
      pl.normals.push_back(c.normal);
      pl.uv.push_back(c.uv);
      int next = -1;
      for (int l : links[static_cast<size_t>(cur)])
        if (l != prev && !used[static_cast<size_t>(l)]) {
          next = l;
          break;
        }
      if (next < 0)
        for (int l : links[static_cast<size_t>(cur)])
          if (l == start && l != prev && pl.points.size() > 2) pl.closed = true;
      prev = cur;
      cur = next;
    }
    if (pl.points.size() >= 2) out.push_back(std::move(pl));
  };
  // Open chains first (start at ends), then closed loops.
  for (size_t k = 0; k < crossings.size(); ++k)
    if (!used[k] && links[k].size() == 1) walk(static_cast<int>(k));
  for (size_t k = 0; k < crossings.size(); ++k)
    if (!used[k] && !links[k].empty()) walk(static_cast<int>(k));

  // Refine: insert points at parameter midpoints, solved back onto the plane by Newton in the
  // direction of the distance gradient, until every chord deviates less than the tolerance.
  const double tol = refine_tolerance * size;
  const auto onto_plane = [&](Point2 uv, Crossing& c) {
    for (int it = 0; it < 20; ++it) {
      const auto d = derivatives(s, uv.x(), uv.y(), 1);
      const double dist_to_plane = level.value(d.s);
      const Point3 n = level.gradient(d.s);
      const Point2 g(d.su.dot(n), d.sv.dot(n));
      if (g.squaredNorm() == 0.0) return false;
      uv -= dist_to_plane * g / g.squaredNorm();
      uv.x() = std::clamp(uv.x(), s.u_min(), s.u_max());
      uv.y() = std::clamp(uv.y(), s.v_min(), s.v_max());
      if (std::abs(dist_to_plane) < 1e-15 * size) break;
    }
    const auto d = derivatives(s, uv.x(), uv.y(), 1);
    const Point3 nn = d.su.cross(d.sv);
    c = {d.s, nn.norm() > 0 ? Point3(nn.normalized()) : Point3::Zero(), uv};
    return std::abs(level.value(d.s)) < 1e-9 * size;
  };
  if (refine_tolerance > 0.0)
    for (SectionPolyline& pl : out) {
      std::vector<Crossing> pts;
      for (size_t k = 0; k < pl.points.size(); ++k)
        pts.push_back({pl.points[k], pl.normals[k], pl.uv[k]});
      if (pl.closed) pts.push_back(pts.front());
      std::vector<Crossing> refined{pts.front()};
      // The accepted chords' midpoints on the curve are kept: sectional areas integrate each
      // chord as the parabola through them, so they need not be solved again.
      constexpr double nan = std::numeric_limits<double>::quiet_NaN();
      std::vector<Point3> mids;
      for (size_t k = 1; k < pts.size(); ++k) {
        // Depth-first bisection of the segment pts[k-1] -> pts[k].
        std::vector<std::pair<Crossing, int>> stack{{pts[k], 0}};
        Crossing a = pts[k - 1];
        while (!stack.empty()) {
          auto [b, depth] = stack.back();
          Crossing m;
          const bool solved = depth < 12 && onto_plane(0.5 * (a.uv + b.uv), m);
          if (solved && (m.point - 0.5 * (a.point + b.point)).norm() > tol) {
            stack.back().second = depth + 1;
            stack.emplace_back(m, depth + 1);
            continue;
          }
          mids.push_back(solved ? m.point : Point3(nan, nan, nan));
          refined.push_back(b);
          a = b;
          stack.pop_back();
        }
      }
      if (pl.closed) refined.pop_back();
      pl.points.clear();
      pl.normals.clear();
      pl.uv.clear();
      for (const Crossing& c : refined) {
        pl.points.push_back(c.point);
        pl.normals.push_back(c.normal);
        pl.uv.push_back(c.uv);
      }
      pl.midpoints = std::move(mids);
    }
  return out;
}

}  // namespace

std::vector<SectionPolyline> plane_section(const Patch& patch, const Plane& plane, int resolution,
                                           double refine_tolerance,
                                           const std::vector<TrimPolygon>* trims) {
  struct PlaneLevel {
    Point3 origin, n;
    [[nodiscard]] double value(const Point3& p) const { return (p - origin).dot(n); }
    [[nodiscard]] Point3 gradient(const Point3& /*p*/) const { return n; }
    // Convex-hull property: a span whose pole box lies on one side cannot cross the plane. The
    // margin keeps spans whose edge lies in the plane to round-off: the node test counts those
    // points as on it, and a plane one ulp past a patch edge at midship must still find it.
    [[nodiscard]] bool may_cross(const Point3& lo, const Point3& hi) const {
      double a = 0.0, b = 0.0;
      for (int k = 0; k < 3; ++k) {
        a += std::min(n[k] * (lo[k] - origin[k]), n[k] * (hi[k] - origin[k]));
        b += std::max(n[k] * (lo[k] - origin[k]), n[k] * (hi[k] - origin[k]));
      }
      const double margin = 1e-9 * (1.0 + (hi - lo).norm() + origin.norm());
      return a <= margin && b >= -margin;
    }
  };
  return level_section_impl(patch, PlaneLevel{plane.origin, plane.normal.normalized()}, resolution,
                            refine_tolerance, trims);
}

std::vector<SectionPolyline> level_section(const Patch& patch, const LevelFunction& level,
                                           int resolution, double refine_tolerance,
                                           const std::vector<TrimPolygon>* trims) {
  struct Wrap {
    const LevelFunction& f;
    [[nodiscard]] double value(const Point3& p) const { return f.value(p); }
    [[nodiscard]] Point3 gradient(const Point3& p) const { return f.gradient(p); }
    [[nodiscard]] bool may_cross(const Point3& lo, const Point3& hi) const {
      return !f.may_cross || f.may_cross(lo, hi);
    }
  };
  return level_section_impl(patch, Wrap{level}, resolution, refine_tolerance, trims);
}

}  // namespace hullopt::nurbs
