#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <tuple>

#include "bracket_root.hpp"
#include "hullopt/nurbs/evaluate.hpp"
#include "hullopt/nurbs/hull.hpp"
#include "hullopt/nurbs/intersect.hpp"
#include "hullopt/nurbs/measure.hpp"

namespace hullopt::nurbs {
namespace {

// Membership of a parameter point: -1 outside (trimmed away, above the waterline, outside
// [x_from, x_to]); else the bin: 0 forward of x_split, 1 aft of it.
struct Domain {
  const Surface& s;
  const std::vector<TrimPolygon>& trims;  // as trim_polygons gives them
  double x_from, x_to, x_split;
  // Bin ignoring the trim (for points known to be inside it).
  [[nodiscard]] int bin_untrimmed(const Point3& p) const {
    if (p.z() > 0.0 || p.x() < x_from || p.x() > x_to) return -1;
    return p.x() < x_split ? 0 : 1;
  }
  [[nodiscard]] int bin(double u, double v, const Point3& p) const {
    const int k = bin_untrimmed(p);
    return k < 0 || !inside_trim(trims, {u, v}) ? -1 : k;
  }
  // Trim edges bucketed on a uniform grid over the parameter rectangle, so that asking whether a
  // trim crosses a cell looks at nearby edges only.
  struct Edge {
    Point2 a, b;
  };
  std::vector<std::vector<Edge>> buckets;
  int grid = 0;
  double bu0 = 0, bv0 = 0, bdu = 1, bdv = 1;
  void index_trims() {
    if (trims.empty()) return;
    grid = 64;
    bu0 = s.u_min();
    bv0 = s.v_min();
    bdu = (s.u_max() - s.u_min()) / grid;
    bdv = (s.v_max() - s.v_min()) / grid;
    buckets.assign(static_cast<size_t>(grid * grid), {});
    for (const TrimPolygon& poly : trims) {
      const size_t n = poly.points.size();
      for (size_t i = 0, j = n - 1; i < n; j = i++) {
        const Edge e{poly.points[j], poly.points[i]};
        const auto [i0, j0] = bucket(std::min(e.a.x(), e.b.x()), std::min(e.a.y(), e.b.y()));
        const auto [i1, j1] = bucket(std::max(e.a.x(), e.b.x()), std::max(e.a.y(), e.b.y()));
        for (int bi = i0; bi <= i1; ++bi)
          for (int bj = j0; bj <= j1; ++bj)
            buckets[static_cast<size_t>(bi * grid + bj)].push_back(e);
      }
    }
  }
  [[nodiscard]] std::pair<int, int> bucket(double u, double v) const {
    return {std::clamp(static_cast<int>(std::floor((u - bu0) / bdu)), 0, grid - 1),
            std::clamp(static_cast<int>(std::floor((v - bv0) / bdv)), 0, grid - 1)};
  }
  // Does any trim edge pass through the cell?
  [[nodiscard]] bool trim_crosses(double u0, double u1, double v0, double v1) const {
    const auto orient = [](const Point2& p, const Point2& q, const Point2& r) {
      return (q.x() - p.x()) * (r.y() - p.y()) - (q.y() - p.y()) * (r.x() - p.x());
    };
    const auto [i0, j0] = bucket(u0, v0);
    const auto [i1, j1] = bucket(u1, v1);
    for (int bi = i0; bi <= i1; ++bi)
      for (int bj = j0; bj <= j1; ++bj)
        for (const Edge& e : buckets[static_cast<size_t>(bi * grid + bj)]) {
          const Point2& a = e.a;
          const Point2& b = e.b;
          if (std::max(a.x(), b.x()) < u0 || std::min(a.x(), b.x()) > u1 ||
              std::max(a.y(), b.y()) < v0 || std::min(a.y(), b.y()) > v1)
            continue;
          const auto in_cell = [&](const Point2& q) {
            return q.x() >= u0 && q.x() <= u1 && q.y() >= v0 && q.y() <= v1;
          };
          if (in_cell(a) || in_cell(b)) return true;
          const auto crosses = [&](const Point2& c, const Point2& d) {
            const double o1 = orient(a, b, c), o2 = orient(a, b, d), o3 = orient(c, d, a),
                         o4 = orient(c, d, b);
            return ((o1 > 0) != (o2 > 0)) && ((o3 > 0) != (o4 > 0));
          };
          const Point2 c00(u0, v0), c10(u1, v0), c11(u1, v1), c01(u0, v1);
          if (crosses(c00, c10) || crosses(c10, c11) || crosses(c11, c01) || crosses(c01, c00))
            return true;
        }
    return false;
  }
};

// Clips a closed polygon to the rectangle [u0,u1] x [v0,v1] (Sutherland–Hodgman: the window is
// convex, so the result is exact, up to zero-width bridges along the window that cancel in the
// boundary integrals below).
std::vector<Point2> clip(const std::vector<Point2>& poly, double u0, double u1, double v0,
                         double v1) {
  std::vector<Point2> out = poly, in;
  const auto pass = [&](auto inside, auto cut) {
    in.swap(out);
    out.clear();
    if (in.empty()) return;
    Point2 prev = in.back();
    for (const Point2& cur : in) {
      const bool ci = inside(cur), pi = inside(prev);
      if (ci) {
        if (!pi) out.push_back(cut(prev, cur));
        out.push_back(cur);
      } else if (pi) {
        out.push_back(cut(prev, cur));
      }
      prev = cur;
    }
  };
  const auto at_u = [](double u) {
    return [u](const Point2& a, const Point2& b) {
      const double t = (u - a.x()) / (b.x() - a.x());
      return Point2(u, a.y() + t * (b.y() - a.y()));
    };
  };
  const auto at_v = [](double v) {
    return [v](const Point2& a, const Point2& b) {
      const double t = (v - a.y()) / (b.y() - a.y());
      return Point2(a.x() + t * (b.x() - a.x()), v);
    };
  };
  pass([u0](const Point2& p) { return p.x() >= u0; }, at_u(u0));
  pass([u1](const Point2& p) { return p.x() <= u1; }, at_u(u1));
  pass([v0](const Point2& p) { return p.y() >= v0; }, at_v(v0));
  pass([v1](const Point2& p) { return p.y() <= v1; }, at_v(v1));
  return out;
}

void add_point(const SurfaceDerivatives& d, double w, HullIntegrals& o) {
  const Point3 n = d.su.cross(d.sv);  // outward, |n| = dA / (du dv)
  const Point3& p = d.s;
  o.area += w * n.norm();
  o.volume += w * p.z() * n.z();
  o.moment_x += w * p.x() * p.z() * n.z();
  o.moment_z += w * 0.5 * p.z() * p.z() * n.z();
  o.waterplane -= w * n.z();
  o.waterplane_moment_x -= w * p.x() * n.z();
  o.max_half_breadth = std::max(o.max_half_breadth, std::abs(p.y()));
}

// A cell cut by the waterline only: Gauss in the direction along which z varies least, and for
// every outer node Gauss over the exact sub-interval of the inner line where z <= 0 (its end
// found by regula falsi), so the curved cut costs no bisection. False when the cut is not a
// single crossing per line (the caller then bisects).
bool integrate_waterline_cut(const Domain& dom, double u0, double u1, double v0, double v1,
                             const HydrostaticsOptions& opt, int bin, HullIntegrals* out) {
  const Surface& s = dom.s;
  const double dz_u =
      std::abs(point(s, u1, 0.5 * (v0 + v1)).z() - point(s, u0, 0.5 * (v0 + v1)).z());
  const double dz_v =
      std::abs(point(s, 0.5 * (u0 + u1), v1).z() - point(s, 0.5 * (u0 + u1), v0).z());
  const bool inner_v = dz_v >= dz_u;
  const double o0 = inner_v ? u0 : v0, o1 = inner_v ? u1 : v1;
  const double i0 = inner_v ? v0 : u0, i1 = inner_v ? v1 : u1;
  const auto at = [&](double outer, double inner) {
    return inner_v ? point(s, outer, inner) : point(s, inner, outer);
  };
  const GaussRule& g = gauss_legendre(opt.gauss_points);
  const double ho = 0.5 * (o1 - o0);
  struct Line {
    double a, b;  // inner sub-interval below the waterline
  };
  std::vector<Line> lines;
  for (double node : g.nodes) {
    const double t = o0 + ho * (1.0 + node);
    const double za = at(t, i0).z(), zm = at(t, 0.5 * (i0 + i1)).z(), zb = at(t, i1).z();
    const int changes = ((za > 0) != (zm > 0)) + ((zm > 0) != (zb > 0));
    if (changes > 1) return false;
    if (za > 0 && zb > 0) {
      lines.push_back({0, 0});
      continue;
    }
    if (za <= 0 && zb <= 0) {
      lines.push_back({i0, i1});
      continue;
    }
    const double root = detail::bracket_root([&](double i) { return at(t, i).z(); }, i0, i1, za, zb,
                                             1e-15 * (i1 - i0));
    lines.push_back(za <= 0 ? Line{i0, root} : Line{root, i1});
  }
  for (size_t k = 0; k < g.nodes.size(); ++k) {
    const double t = o0 + ho * (1.0 + g.nodes[k]);
    const Line& l = lines[k];
    if (l.b <= l.a) continue;
    const double hi = 0.5 * (l.b - l.a);
    for (size_t m = 0; m < g.nodes.size(); ++m) {
      const double r = l.a + hi * (1.0 + g.nodes[m]);
      const SurfaceDerivatives d = inner_v ? derivatives(s, t, r, 1) : derivatives(s, r, t, 1);
      add_point(d, g.weights[k] * g.weights[m] * ho * hi, out[bin]);
    }
  }
  return true;
}

// Where the line s ↦ at(s), s from u0 to u1, crosses a bin boundary of `dom` (the planes x_split,
// x_from, x_to where finite, and the waterline z = 0): sign changes between three samples, each
// solved by regula falsi (Illinois). Returns the number of break points written to `cuts`, the
// ends included, in order along the line; 2 when nothing crosses.
template <class At>
int line_cuts(const Domain& dom, double u0, double u1, const At& at, double (&cuts)[8]) {
  const Point3 p[3] = {at(u0), at(0.5 * (u0 + u1)), at(u1)};
  const double t[3] = {u0, 0.5 * (u0 + u1), u1};
  int n = 0;
  cuts[n++] = u0;
  const auto level = [&](int which, const Point3& q) {
    switch (which) {
      case 0:
        return q.x() - dom.x_split;
      case 1:
        return q.x() - dom.x_from;
      case 2:
        return q.x() - dom.x_to;
      default:
        return q.z();
    }
  };
  for (int which = 0; which < 4; ++which) {
    const double plane = which == 0 ? dom.x_split : which == 1 ? dom.x_from : dom.x_to;
    if (which < 3 && !std::isfinite(plane)) continue;
    for (int k = 0; k < 2 && n < 7; ++k) {
      const double fa = level(which, p[k]), fb = level(which, p[k + 1]);
      if ((fa > 0) == (fb > 0) || fa == 0.0 || fb == 0.0) continue;
      cuts[n++] = detail::bracket_root([&](double u) { return level(which, at(u)); }, t[k],
                                       t[k + 1], fa, fb, 1e-14 * std::abs(u1 - u0));
    }
  }
  cuts[n++] = u1;
  // Insertion sort along the line (at most eight entries).
  const double dir = u1 >= u0 ? 1.0 : -1.0;
  for (int i = 1; i < n; ++i)
    for (int j = i; j > 0 && dir * cuts[j] < dir * cuts[j - 1]; --j)
      std::swap(cuts[j], cuts[j - 1]);
  return n;
}

// A cell (inside the trim) that an x bin boundary crosses: Gauss across, and along every line
// Gauss on the pieces between the boundaries (line_cuts), each piece in the bin of its middle, so
// the cut costs no bisection and carries no step inside a Gauss rule. The lines run along the
// parameter in which x varies most (they cross the planes, not run along them).
void integrate_cut_cell(const Domain& dom, double u0, double u1, double v0, double v1,
                        const HydrostaticsOptions& opt, HullIntegrals* out) {
  const Surface& s = dom.s;
  const double dx_u =
      std::abs(point(s, u1, 0.5 * (v0 + v1)).x() - point(s, u0, 0.5 * (v0 + v1)).x());
  const double dx_v =
      std::abs(point(s, 0.5 * (u0 + u1), v1).x() - point(s, 0.5 * (u0 + u1), v0).x());
  const bool inner_v = dx_v >= dx_u;
  const double o0 = inner_v ? u0 : v0, o1 = inner_v ? u1 : v1;
  const double i0 = inner_v ? v0 : u0, i1 = inner_v ? v1 : u1;
  const GaussRule& g = gauss_legendre(opt.gauss_points);
  const double ho = 0.5 * (o1 - o0);
  for (size_t k = 0; k < g.nodes.size(); ++k) {
    const double t = o0 + ho * (1.0 + g.nodes[k]);
    const auto at = [&](double r) { return inner_v ? point(s, t, r) : point(s, r, t); };
    double cuts[8];
    const int ncut = line_cuts(dom, i0, i1, at, cuts);
    for (int c = 0; c + 1 < ncut; ++c) {
      const double hi = 0.5 * (cuts[c + 1] - cuts[c]);
      if (hi == 0.0) continue;
      const int bin = dom.bin_untrimmed(at(cuts[c] + hi));
      if (bin < 0) continue;
      for (size_t m = 0; m < g.nodes.size(); ++m) {
        const double r = cuts[c] + hi * (1.0 + g.nodes[m]);
        const SurfaceDerivatives d = inner_v ? derivatives(s, t, r, 1) : derivatives(s, r, t, 1);
        add_point(d, g.weights[k] * g.weights[m] * ho * hi, out[bin]);
      }
    }
  }
}

// A cell known to lie wholly inside its patch's trim (the caller has checked): only the
// waterline and the x bins can cut it.
void accumulate_untrimmed(const Domain& dom, double u0, double u1, double v0, double v1, int depth,
                          const HydrostaticsOptions& opt, HullIntegrals* out) {
  // Classify the cell by a 3 x 3 sample; uniform cells are integrated whole.
  int first = -2, first_dry = -2;
  bool uniform = true, uniform_ignoring_waterline = true;
  // A cell edge lying on x_split (a patch edge at midship) belongs to the cell's side of it:
  // otherwise round-off there would bisect the cell to the last level for nothing.
  // The same for x_from and x_to (measure_area_curve integrates from a midship patch edge).
  const auto on_plane = [](double x, double plane) {
    return std::isfinite(plane) && std::abs(x - plane) <= 1e-12 * (1.0 + std::abs(plane));
  };
  const double centre_x = point(dom.s, 0.5 * (u0 + u1), 0.5 * (v0 + v1)).x();
  for (int a = 0; a <= 2; ++a)
    for (int b = 0; b <= 2; ++b) {
      const double u = u0 + (u1 - u0) * a / 2.0, v = v0 + (v1 - v0) * b / 2.0;
      Point3 p = point(dom.s, u, v);
      if (on_plane(p.x(), dom.x_split) || on_plane(p.x(), dom.x_from) || on_plane(p.x(), dom.x_to))
        p.x() = centre_x;
      const int k = dom.bin(u, v, p);
      p.z() = std::min(p.z(), 0.0);
      const int k_dry = dom.bin(u, v, p);
      if (first == -2) first = k;
      if (first_dry == -2) first_dry = k_dry;
      uniform = uniform && k == first;
      uniform_ignoring_waterline = uniform_ignoring_waterline && k_dry == first_dry;
    }
  if (uniform && first == -1 && depth > 0) return;
  // Cut only by the waterline (one x bin): exact cut, no bisection.
  if (!uniform && uniform_ignoring_waterline && first_dry >= 0 && depth >= 1 &&
      integrate_waterline_cut(dom, u0, u1, v0, v1, opt, first_dry, out))
    return;
  // Cut by an x bin boundary (a plane that is not a patch edge, e.g. midship across a shipyard
  // face): exact cut along lines once the cell is small enough for three samples per line.
  if (!uniform_ignoring_waterline && first_dry >= -1 && depth >= 2) {
    integrate_cut_cell(dom, u0, u1, v0, v1, opt, out);
    return;
  }
  if (!uniform && depth < opt.max_depth) {
    const double um = 0.5 * (u0 + u1), vm = 0.5 * (v0 + v1);
    accumulate_untrimmed(dom, u0, um, v0, vm, depth + 1, opt, out);
    accumulate_untrimmed(dom, um, u1, v0, vm, depth + 1, opt, out);
    accumulate_untrimmed(dom, u0, um, vm, v1, depth + 1, opt, out);
    accumulate_untrimmed(dom, um, u1, vm, v1, depth + 1, opt, out);
    return;
  }
  const GaussRule& g = gauss_legendre(opt.gauss_points);
  const double hu = 0.5 * (u1 - u0), hv = 0.5 * (v1 - v0);
  const bool check_each = !uniform || depth == 0;
  const int n = static_cast<int>(g.nodes.size());
  constexpr int kGrid = 16;  // the tensor-grid evaluation shares the basis functions
  if (n <= kGrid) {
    double us[kGrid], vs[kGrid];
    for (int a = 0; a < n; ++a) {
      us[a] = u0 + hu * (1.0 + g.nodes[static_cast<size_t>(a)]);
      vs[a] = v0 + hv * (1.0 + g.nodes[static_cast<size_t>(a)]);
    }
    SurfaceDerivatives ds[kGrid * kGrid];
    derivatives_grid(dom.s, us, n, vs, n, ds);
    for (int a = 0; a < n; ++a)
      for (int b = 0; b < n; ++b) {
        const SurfaceDerivatives& d = ds[a * n + b];
        const int k = check_each ? dom.bin(us[a], vs[b], d.s) : first;
        if (k < 0) continue;
        add_point(d,
                  g.weights[static_cast<size_t>(a)] * g.weights[static_cast<size_t>(b)] * hu * hv,
                  out[k]);
      }
    return;
  }
  for (size_t a = 0; a < g.nodes.size(); ++a)
    for (size_t b = 0; b < g.nodes.size(); ++b) {
      const double u = u0 + hu * (1.0 + g.nodes[a]), v = v0 + hv * (1.0 + g.nodes[b]);
      const SurfaceDerivatives d = derivatives(dom.s, u, v, 1);
      const int k = check_each ? dom.bin(u, v, d.s) : first;
      if (k < 0) continue;
      add_point(d, g.weights[a] * g.weights[b] * hu * hv, out[k]);
    }
}

// Integral over (trim region ∩ cell) by Green's theorem in the parameter plane:
// ∫∫ f du dv = ∮ F dv with F(u, v) = ∫ from u0 to u of f(s, v) ds, both by Gauss rules, on the
// trim loops clipped to the cell, each loop taken with the orientation that makes outer loops
// count positive and holes negative. Exact for the polygonal trim; the waterline and the x bins
// are applied point by point (the caller bisects cells that the waterline also crosses).
void integrate_trimmed_cell(const Domain& dom, double u0, double u1, double v0, double v1,
                            const HydrostaticsOptions& opt, HullIntegrals* out) {
  const GaussRule& g = gauss_legendre(opt.gauss_points);
  const double cell = std::hypot(u1 - u0, v1 - v0);
  for (const TrimPolygon& poly : dom.trims) {
    double area2 = 0.0;  // twice the signed area: orientation of the loop
    for (size_t i = 0, j = poly.points.size() - 1; i < poly.points.size(); j = i++)
      area2 += poly.points[j].x() * poly.points[i].y() - poly.points[i].x() * poly.points[j].y();
    const double sign = ((area2 > 0) == poly.outer) ? 1.0 : -1.0;
    const std::vector<Point2> piece = clip(poly.points, u0, u1, v0, v1);
    const size_t n = piece.size();
    for (size_t i = 0; i < n; ++i) {
      const Point2& a = piece[i];
      const Point2& b = piece[(i + 1) % n];
      const double dv = b.y() - a.y();
      if (dv == 0.0) continue;
      // F varies on the scale of the cell: a short edge of the flattened trim needs few nodes.
      const int nt =
          std::clamp(static_cast<int>(std::ceil(opt.gauss_points * (b - a).norm() / cell)), 2,
                     opt.gauss_points);
      const GaussRule& gt = gauss_legendre(nt);
      for (size_t k = 0; k < gt.nodes.size(); ++k) {
        const double t = 0.5 * (1.0 + gt.nodes[k]);
        const double u = a.x() + t * (b.x() - a.x()), v = a.y() + t * dv;
        if (u == u0) continue;
        // F(u, v) on the line from u0 to u, in pieces between the bin boundaries (x_split,
        // x_from, x_to, the waterline): a point-by-point bin inside one Gauss rule integrates a
        // step, which on the long cells of a coarse trimmed face (KCS's flat bottom: one span
        // over 90 % of the length) moved 0.3 % of the half-body volume across midship.
        double cuts[8];
        const int ncut = line_cuts(
            dom, u0, u, [&](double su) { return point(dom.s, su, v); }, cuts);
        for (int c = 0; c + 1 < ncut; ++c) {
          const double a0 = cuts[c], a1 = cuts[c + 1];
          const double hs = 0.5 * (a1 - a0);
          if (hs == 0.0) continue;
          const int bin = ncut > 2 ? dom.bin_untrimmed(point(dom.s, a0 + hs, v)) : -2;
          if (bin == -1) continue;
          for (size_t m = 0; m < g.nodes.size(); ++m) {
            const double su = a0 + hs * (1.0 + g.nodes[m]);
            const SurfaceDerivatives d = derivatives(dom.s, su, v, 1);
            const int to = bin == -2 ? dom.bin_untrimmed(d.s) : bin;
            if (to < 0) continue;
            add_point(d, sign * 0.5 * gt.weights[k] * dv * g.weights[m] * hs, out[to]);
          }
        }
      }
    }
  }
}

void accumulate(const Domain& dom, double u0, double u1, double v0, double v1, int depth,
                const HydrostaticsOptions& opt, HullIntegrals* out) {
  if (!dom.trims.empty() && dom.trim_crosses(u0, u1, v0, v1)) {
    // Bisect while the cell is large or the waterline crosses it too; then Green's theorem.
    bool wet = false, dry = false;
    for (int a = 0; a <= 2; ++a)
      for (int b = 0; b <= 2; ++b) {
        const double z = point(dom.s, u0 + (u1 - u0) * a / 2.0, v0 + (v1 - v0) * b / 2.0).z();
        (z <= 0.0 ? wet : dry) = true;
      }
    if ((depth < 2 || (wet && dry)) && depth < opt.max_depth) {
      const double um = 0.5 * (u0 + u1), vm = 0.5 * (v0 + v1);
      accumulate(dom, u0, um, v0, vm, depth + 1, opt, out);
      accumulate(dom, um, u1, v0, vm, depth + 1, opt, out);
      accumulate(dom, u0, um, vm, v1, depth + 1, opt, out);
      accumulate(dom, um, u1, vm, v1, depth + 1, opt, out);
      return;
    }
    integrate_trimmed_cell(dom, u0, u1, v0, v1, opt, out);
    return;
  }
  if (!dom.trims.empty() && !inside_trim(dom.trims, {0.5 * (u0 + u1), 0.5 * (v0 + v1)})) return;
  // From here the cell lies wholly inside the trim: only the waterline and the x bins cut it.
  static const std::vector<TrimPolygon> none;
  const Domain untrimmed{dom.s, none, dom.x_from, dom.x_to, dom.x_split, {}, 0, 0, 0, 1, 1};
  accumulate_untrimmed(untrimmed, u0, u1, v0, v1, depth, opt, out);
}

// Largest |y| below the waterline inside the trim: grid search, then a shrinking pattern search.
double max_half_breadth(const HullSurface& hull) {
  double best = 0.0;
  for (const Patch& patch : hull.patches) {
    const Surface& s = patch.surface;
    const auto trims = trim_polygons(patch);
    const auto value = [&](double u, double v) {
      if (u < s.u_min() || u > s.u_max() || v < s.v_min() || v > s.v_max() ||
          !inside_trim(trims, {u, v}))
        return -1.0;
      const Point3 p = point(s, u, v);
      return p.z() <= 0.0 ? std::abs(p.y()) : -1.0;
    };
    constexpr int n = 40;
    double bu = 0, bv = 0, bval = -1.0;
    for (int a = 0; a <= n; ++a)
      for (int b = 0; b <= n; ++b) {
        const double u = s.u_min() + (s.u_max() - s.u_min()) * a / n,
                     v = s.v_min() + (s.v_max() - s.v_min()) * b / n;
        const double f = value(u, v);
        if (f > bval) {
          bval = f;
          bu = u;
          bv = v;
        }
      }
    if (bval < 0) continue;
    double hu = (s.u_max() - s.u_min()) / n, hv = (s.v_max() - s.v_min()) / n;
    for (int it = 0; it < 200 && (hu > 1e-13 || hv > 1e-13); ++it) {
      bool moved = false;
      for (const auto& [du, dv] : {std::pair{hu, 0.0}, {-hu, 0.0}, {0.0, hv}, {0.0, -hv}}) {
        const double f = value(bu + du, bv + dv);
        if (f > bval) {
          bval = f;
          bu += du;
          bv += dv;
          moved = true;
        }
      }
      if (!moved) {
        hu *= 0.5;
        hv *= 0.5;
      }
    }
    best = std::max(best, bval);
  }
  return best;
}

// Integrals forward of (out[0]) and aft of (out[1]) x_split in one pass.
std::array<HullIntegrals, 2> integrate_split(const HullSurface& hull, double x_from, double x_to,
                                             double x_split, const HydrostaticsOptions& opt) {
  std::array<HullIntegrals, 2> total;
  for (const Patch& patch : hull.patches) {
    const Surface& s = patch.surface;
    const auto trims = trim_polygons(patch);
    Domain dom{s, trims, x_from, x_to, x_split, {}, 0, 0, 0, 1, 1};
    dom.index_trims();
    const auto count_spans = [](const std::vector<double>& k, int degree) {
      int n = 0;
      for (size_t i = static_cast<size_t>(degree); i + 1 < k.size() - static_cast<size_t>(degree);
           ++i)
        n += k[i + 1] > k[i];
      return n;
    };
    const int spans_u = count_spans(s.knots_u, s.degree_u),
              spans_v = count_spans(s.knots_v, s.degree_v);
    const auto pu = static_cast<size_t>(s.degree_u), pv = static_cast<size_t>(s.degree_v);
    for (size_t i = pu; i + 1 < s.knots_u.size() - pu; ++i) {
      if (s.knots_u[i + 1] <= s.knots_u[i]) continue;
      for (size_t j = pv; j + 1 < s.knots_v.size() - pv; ++j) {
        if (s.knots_v[j + 1] <= s.knots_v[j]) continue;
        // Convex hull: a span whose poles all lie above the waterline or outside [x_from, x_to]
        // holds no point that counts (nothing is skipped that the quadrature would have added).
        double z_lo = std::numeric_limits<double>::infinity(), x_lo = z_lo, x_hi = -z_lo;
        for (size_t a = i - pu; a <= i; ++a)
          for (size_t b = j - pv; b <= j; ++b) {
            const Point3& q = s.pole(static_cast<int>(a), static_cast<int>(b));
            z_lo = std::min(z_lo, q.z());
            x_lo = std::min(x_lo, q.x());
            x_hi = std::max(x_hi, q.x());
          }
        if (z_lo > 0.0 || x_hi < x_from || x_lo > x_to) continue;
        // Patches with few spans get two sub-cells per span and direction (a long span holds more
        // shape than one Gauss rule resolves); finely knotted patches one cell per span.
        const int nu = spans_u < 8 ? 2 : 1, nv = spans_v < 8 ? 2 : 1;
        for (int a = 0; a < nu; ++a)
          for (int b = 0; b < nv; ++b) {
            const double du = (s.knots_u[i + 1] - s.knots_u[i]) / nu,
                         dv = (s.knots_v[j + 1] - s.knots_v[j]) / nv;
            accumulate(dom, s.knots_u[i] + a * du, s.knots_u[i] + (a + 1) * du,
                       s.knots_v[j] + b * dv, s.knots_v[j] + (b + 1) * dv, 0, opt, total.data());
          }
      }
    }
  }
  if (hull.half_body)
    for (HullIntegrals& t : total)
      for (double* v :
           {&t.area, &t.volume, &t.moment_x, &t.moment_z, &t.waterplane, &t.waterplane_moment_x})
        *v *= 2.0;
  return total;
}

HullIntegrals sum(const HullIntegrals& a, const HullIntegrals& b) {
  HullIntegrals s;
  s.area = a.area + b.area;
  s.volume = a.volume + b.volume;
  s.moment_x = a.moment_x + b.moment_x;
  s.moment_z = a.moment_z + b.moment_z;
  s.waterplane = a.waterplane + b.waterplane;
  s.waterplane_moment_x = a.waterplane_moment_x + b.waterplane_moment_x;
  s.max_half_breadth = std::max(a.max_half_breadth, b.max_half_breadth);
  return s;
}

}  // namespace

HullIntegrals integrate(const HullSurface& hull, double x_from, double x_to,
                        const HydrostaticsOptions& opt) {
  const auto halves = integrate_split(hull, x_from, x_to, x_to, opt);
  return sum(halves[0], halves[1]);
}

std::vector<std::vector<Point3>> section_curves(const HullSurface& hull, double x, int resolution) {
  std::vector<std::vector<Point3>> out;
  for (const Patch& p : hull.patches)
    for (auto& pl : plane_section(p, {{x, 0, 0}, {1, 0, 0}}, resolution))
      out.push_back(std::move(pl.points));
  return out;
}

std::vector<std::vector<Point3>> waterline_curves(const HullSurface& hull, double z,
                                                  int resolution) {
  std::vector<std::vector<Point3>> out;
  for (const Patch& p : hull.patches)
    for (auto& pl : plane_section(p, {{0, 0, z}, {0, 0, 1}}, resolution))
      out.push_back(std::move(pl.points));
  return out;
}

namespace {

double sectional_area_with(const HullSurface& hull,
                           const std::vector<std::vector<TrimPolygon>>& trims, double x,
                           int resolution, double chord_tolerance, double* slope = nullptr);

}  // namespace

double sectional_area(const HullSurface& hull, double x, int resolution, double chord_tolerance) {
  std::vector<std::vector<TrimPolygon>> trims;
  for (const Patch& p : hull.patches) trims.push_back(trim_polygons(p));
  return sectional_area_with(hull, trims, x, resolution, chord_tolerance);
}

namespace {

// The point of the section x = const between two section points: the parameter midpoint moved
// onto the plane by Newton along the gradient of x in (u, v).
Point3 section_midpoint(const Surface& s, double x, const Point2& a, const Point2& b) {
  Point2 uv = 0.5 * (a + b);
  Point3 p = point(s, uv.x(), uv.y());
  for (int it = 0; it < 8; ++it) {
    const SurfaceDerivatives d = derivatives(s, uv.x(), uv.y(), 1);
    p = d.s;
    const double r = x - p.x();
    const Point2 g(d.su.x(), d.sv.x());
    if (std::abs(r) < 1e-14 * (1.0 + std::abs(x)) || g.squaredNorm() == 0.0) break;
    uv += r * g / g.squaredNorm();
    uv.x() = std::clamp(uv.x(), s.u_min(), s.u_max());
    uv.y() = std::clamp(uv.y(), s.v_min(), s.v_max());
  }
  return p;
}

// ∫ y dz along the parabola through a, m, b in the (y, z) plane (m at chord-length parameter
// τ), over t in [0, t_end] — exact for the parabola by 2-point Gauss (y z' is cubic in t).
double parabola_y_dz(const Point3& a, const Point3& m, const Point3& b, double t_end) {
  const double ta = (m - a).norm(), tb = (b - m).norm();
  const double tau = ta + tb > 0 ? ta / (ta + tb) : 0.5;
  if (!(tau > 1e-6 && tau < 1.0 - 1e-6))  // degenerate: the chord
    return (b.z() - a.z()) * (a.y() * t_end + 0.5 * (b.y() - a.y()) * t_end * t_end);
  // Lagrange basis on nodes 0, τ, 1 and its derivative.
  const auto value = [&](double t, double fa, double fm, double fb) {
    return fa * (t - tau) * (t - 1.0) / tau + fm * t * (t - 1.0) / (tau * (tau - 1.0)) +
           fb * t * (t - tau) / (1.0 - tau);
  };
  const auto slope = [&](double t, double fa, double fm, double fb) {
    return fa * (2.0 * t - tau - 1.0) / tau + fm * (2.0 * t - 1.0) / (tau * (tau - 1.0)) +
           fb * (2.0 * t - tau) / (1.0 - tau);
  };
  double sum = 0.0;
  for (const double g : {-1.0 / std::sqrt(3.0), 1.0 / std::sqrt(3.0)}) {
    const double t = 0.5 * t_end * (1.0 + g);
    sum += 0.5 * t_end * value(t, a.y(), m.y(), b.y()) * slope(t, a.z(), m.z(), b.z());
  }
  return sum;
}

// Parameter in [0, 1] where the parabola's z crosses 0 (a and b on opposite sides).
double parabola_root(const Point3& a, const Point3& m, const Point3& b) {
  const double ta = (m - a).norm(), tb = (b - m).norm();
  const double tau = ta + tb > 0 ? ta / (ta + tb) : 0.5;
  const auto z = [&](double t) {
    return a.z() * (t - tau) * (t - 1.0) / tau + m.z() * t * (t - 1.0) / (tau * (tau - 1.0)) +
           b.z() * t * (t - tau) / (1.0 - tau);
  };
  double lo = 0.0, hi = 1.0;
  const bool up = b.z() > a.z();
  for (int it = 0; it < 60; ++it) {
    const double mid = 0.5 * (lo + hi);
    ((z(mid) > 0) == up ? hi : lo) = mid;
  }
  return 0.5 * (lo + hi);
}

// slope (optional): dA/dx. Moving the plane by dx moves the contour within it by −n_x/|n_yz| dx
// along its outward normal (n the unit surface normal), so dA/dx = −∮ n_x/|n_yz| ds over the hull
// contour below the waterline (the waterline and the centreplane do not move): trapezoids on the
// section polygon, enough for Newton steps on A(x).
double sectional_area_with(const HullSurface& hull,
                           const std::vector<std::vector<TrimPolygon>>& trims, double x,
                           int resolution, double chord_tolerance, double* slope) {
  // Green's theorem in the section plane: A = ∮ y n_y ds over the outward-oriented contour; the
  // centreplane (y = 0) and the waterline (n_y = 0) add nothing, so the hull contour suffices.
  // Each chord of the section polygon is replaced by the parabola through its ends and the
  // section point between them (O(h^4) instead of the chord's O(h^2)), so a coarse polygon is
  // accurate.
  double area = 0.0, dadx = 0.0;
  const auto speed = [](const Point3& n) {
    const double t = std::hypot(n.y(), n.z());
    return t > 0.0 ? -n.x() / t : 0.0;
  };
  for (size_t pi = 0; pi < hull.patches.size(); ++pi) {
    const Surface& s = hull.patches[pi].surface;
    for (const SectionPolyline& pl : plane_section(hull.patches[pi], {{x, 0, 0}, {1, 0, 0}},
                                                   resolution, chord_tolerance, &trims[pi]))
      for (size_t k = 1; k < pl.points.size(); ++k) {
        const Point3& a = pl.points[k - 1];
        const Point3& b = pl.points[k];
        if (a.z() > 0 && b.z() > 0) continue;
        // The chord test of the refinement solved this midpoint already.
        const bool have_mid = k - 1 < pl.midpoints.size() && std::isfinite(pl.midpoints[k - 1].x());
        const Point3 m =
            have_mid ? pl.midpoints[k - 1] : section_midpoint(s, x, pl.uv[k - 1], pl.uv[k]);
        // In-plane normal of the segment, oriented like the surface normal.
        const double dy = b.y() - a.y(), dz = b.z() - a.z();
        const Point3 n = pl.normals[k - 1] + pl.normals[k];
        const double orient = Point3(0.0, dz, -dy).dot(n) < 0 ? -1.0 : 1.0;
        double piece = 0.0, wet = 1.0;
        if (a.z() <= 0 && b.z() <= 0) {
          piece = parabola_y_dz(a, m, b, 1.0);
        } else if (a.z() <= 0) {  // clip at the waterline on the parabola
          wet = parabola_root(a, m, b);
          piece = parabola_y_dz(a, m, b, wet);
        } else {
          wet = parabola_root(b, m, a);
          piece = -parabola_y_dz(b, m, a, wet);
        }
        area += orient * piece;
        if (slope)
          dadx += 0.5 * (speed(pl.normals[k - 1]) + speed(pl.normals[k])) * wet * (b - a).norm();
      }
  }
  if (slope) *slope = hull.half_body ? 2.0 * dadx : dadx;
  return hull.half_body ? 2.0 * area : area;
}

// x where A(x)/A_M falls to 1 - tolerance going from midship towards `outer` (an end of the hull).
double pmb_edge(const HullSurface& hull, const std::vector<std::vector<TrimPolygon>>& trims,
                double midship_area, double outer, double tolerance, bool midship_full = false) {
  // Parallel middle body: where A(x)/A_M falls to 1 - tol, marching out from midship on coarse
  // sections (1e-7 relative is plenty to tell which side of the threshold a station lies), then
  // Illinois regula falsi on finer ones: A(x) is smooth there.
  const double mid = 0.5 * hull.lpp;
  const double target = 1.0 - tolerance;
  const auto excess = [&](double x, double chord) {
    return sectional_area_with(hull, trims, x, 4, chord) / midship_area - target;
  };
  double a = mid, b = outer, fa = midship_full ? tolerance : excess(mid, 1e-5), fb = 0.0;
  if (fa < 0.0) return mid;
  bool found = false;
  // March first so the root search does not jump over a dip in A(x).
  constexpr int steps = 12;
  for (int k = 1; k <= steps; ++k) {
    const double x = mid + (outer - mid) * k / steps;
    const double f = excess(x, 1e-3);
    if (f < 0.0) {
      b = x;
      fb = f;
      found = true;
      break;
    }
    a = x;
    fa = f;
  }
  if (!found) return outer;
  // Newton with dA/dx from the same section, from the first station outside the parallel middle
  // body (A(x) is concave there, so the steps approach the root from that side): on coarse
  // sections to a step of 1e-5 Lpp/2, then on fine ones to 1e-10 Lpp/2 (quadratic: the last
  // step's error is far below that). Two fine sections where the bracketing search below
  // needs about ten; it remains the fallback.
  {
    const double lo = std::min(mid, outer), hi = std::max(mid, outer);
    double x = b;
    bool ok = true;
    for (const auto& [chord, stop, iterations] :
         {std::tuple{1e-4, 1e-5, 30}, std::tuple{1e-6, 1e-10, 12}}) {
      ok = false;
      for (int it = 0; it < iterations; ++it) {
        double dadx = 0.0;
        const double f =
            sectional_area_with(hull, trims, x, 4, chord, &dadx) / midship_area - target;
        const double d = dadx / midship_area;
        if (!(std::abs(d) > 0.0) || !std::isfinite(f)) break;
        const double step = -f / d;
        x += step;
        if (!(x > lo && x < hi)) break;  // left the half body: the bracketing search decides
        if (std::abs(step) < stop * mid) {
          ok = true;
          break;
        }
      }
      if (!ok) break;
    }
    if (ok) return x;
  }
  fa = excess(a, 1e-6);
  fb = excess(b, 1e-6);
  // The coarse march may misjudge a station next to the threshold: move the bracket.
  const double step = (outer - mid) / steps;
  while (fa < 0.0 && std::abs(a - mid) > 0.5 * std::abs(step)) {
    b = a;
    fb = fa;
    a -= step;
    fa = excess(a, 1e-6);
  }
  while (fb >= 0.0 && std::abs(outer - b) > 0.5 * std::abs(step)) {
    a = b;
    fa = fb;
    b += step;
    fb = excess(b, 1e-6);
  }
  if (fa < 0.0 || fb >= 0.0) return fa < 0.0 ? mid : outer;
  int side = 0;
  const double stop = 1e-7 * mid;
  for (int it = 0; it < 40 && std::abs(b - a) > stop; ++it) {
    const double m = (a * fb - b * fa) / (fb - fa);
    const double fm = excess(m, 1e-6);
    if (fm >= 0.0) {
      a = m;
      fa = fm;
      if (side == 1) fb *= 0.5;
      side = 1;
    } else {
      b = m;
      fb = fm;
      if (side == -1) fa *= 0.5;
      side = -1;
    }
    if (std::abs(fm) < 1e-9) return m;
  }
  return 0.5 * (a + b);
}

}  // namespace

double parallel_middle_body_end(const HullSurface& hull, double midship_area, bool aft,
                                double tolerance) {
  std::vector<std::vector<TrimPolygon>> trims;
  for (const Patch& p : hull.patches) trims.push_back(trim_polygons(p));
  return pmb_edge(hull, trims, midship_area, aft ? hull.lpp : 0.0, tolerance);
}

Hydrostatics hydrostatics(const HullSurface& hull, const HydrostaticsOptions& opt) {
  std::vector<std::vector<TrimPolygon>> trims;
  for (const Patch& p : hull.patches) trims.push_back(trim_polygons(p));
  constexpr double inf = std::numeric_limits<double>::infinity();
  const double L = hull.lpp, mid = 0.5 * L;
  const auto halves = integrate_split(hull, -inf, inf, mid, opt);
  const HullIntegrals& fwd = halves[0];
  const HullIntegrals& aft = halves[1];
  const HullIntegrals all = sum(fwd, aft);
  Hydrostatics h;
  h.lpp = L;
  h.draft = hull.draft;
  h.patches = static_cast<int>(hull.patches.size());
  h.volume = all.volume;
  h.wetted_surface = all.area;
  h.lcb = all.moment_x / all.volume;
  h.kb = hull.draft + all.moment_z / all.volume;
  h.beam = 2.0 * max_half_breadth(hull);  // symmetric hull: beam = twice the starboard half-breadth
  h.waterplane_area = all.waterplane;
  h.lcf = all.waterplane_moment_x / all.waterplane;
  // Parabolic arcs between section points: 1e-6 chords give A_M to about 1e-11 relative.
  h.midship_area = sectional_area_with(hull, trims, mid, 4, 1e-6);
  const double T = hull.draft, B = h.beam;
  h.cb = h.volume / (L * B * T);
  h.cm = h.midship_area / (B * T);
  h.cp = h.volume / (h.midship_area * L);
  h.cwp = h.waterplane_area / (L * B);
  h.cp_aft = aft.volume / (h.midship_area * mid);
  h.cp_fwd = fwd.volume / (h.midship_area * mid);
  h.cwp_aft = aft.waterplane / (mid * B);
  h.cwp_fwd = fwd.waterplane / (mid * B);
  // midship_area is the section at midship itself, so midship counts as full.
  h.pmb_x_fwd = pmb_edge(hull, trims, h.midship_area, 0.0, opt.pmb_tolerance, true);
  h.pmb_x_aft = pmb_edge(hull, trims, h.midship_area, L, opt.pmb_tolerance, true);
  h.pmb_fraction_fwd = (mid - h.pmb_x_fwd) / mid;
  h.pmb_fraction_aft = (h.pmb_x_aft - mid) / mid;
  return h;
}

}  // namespace hullopt::nurbs
