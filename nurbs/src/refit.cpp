#include "hullopt/nurbs/refit.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <unordered_map>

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

// One station from the keel (lowest point on the centreplane side) to the top: pieces from
// different faces chained by nearest end points (a gap becomes a straight bridge).
Polyline chain(std::vector<Polyline> pieces) {
  Polyline out;
  if (pieces.empty()) return out;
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
  // Distance from p to the chain so far, its end point left out.
  const auto to_chain = [&](const Point3& p) {
    double d = std::numeric_limits<double>::infinity();
    for (size_t k = 0; k + 1 < out.size(); ++k) d = std::min(d, (out[k] - p).norm());
    return d;
  };
  while (true) {
    Polyline piece = std::move(pieces[best]);
    pieces.erase(pieces.begin() + static_cast<std::ptrdiff_t>(best));
    if (reverse) std::reverse(piece.begin(), piece.end());
    const size_t skip = !out.empty() && (out.back() - piece.front()).norm() < 1e-12 ? 1 : 0;
    out.insert(out.end(), piece.begin() + static_cast<std::ptrdiff_t>(skip), piece.end());
    for (bool found = false; !found && !pieces.empty();) {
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
      // A piece both of whose ends lie far closer to the chain already built than to its end is
      // a second branch of a cut that grazes a face (KCS's station at u = 4/240 cut a 5 cm stub
      // along the flat keel beside its own keel piece): appended, it closed the station with a
      // bridge from the top back down to the keel, and the turn-back filter below then ate the
      // stem piece from the top down, leaving a straight cut through the bulb on the
      // centreplane. Dropped.
      const Polyline& c = pieces[best];
      found = !(to_chain(c.front()) < 0.5 * gap && to_chain(c.back()) < 0.5 * gap);
      if (!found) pieces.erase(pieces.begin() + static_cast<std::ptrdiff_t>(best));
    }
    if (pieces.empty()) break;
  }
  if (out.front().z() > out.back().z()) std::reverse(out.begin(), out.end());
  // Faces overlap a little at their seams, so the chain can run back over a stub: drop points
  // where it turns back (no fair station turns by more than a right angle).
  for (bool again = true; again && out.size() > 2;) {
    again = false;
    for (size_t k = 1; k + 1 < out.size(); ++k) {
      const Point3 a = out[k] - out[k - 1], b = out[k + 1] - out[k];
      if (a.dot(b) < -0.1 * a.norm() * b.norm() || a.norm() == 0.0) {
        out.erase(out.begin() + static_cast<std::ptrdiff_t>(k));
        again = true;
        break;
      }
    }
  }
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

// Where the station of parameter u lies between the end profile (u = 0 fore, 1 aft) and
// midship: the generator's spacing, crowded towards the profile.
double fore_blend(double u) {
  return 1.0 - std::cos(0.5 * pi * u);
}
double aft_blend(double u) {
  return std::sin(0.5 * pi * u);
}

// The end profile as functions of z, tabulated from the keel to the top and interpolated
// linearly: x(z) the foremost (aftmost) point of each waterline, w(z) the half-breadth of an end
// face there (a transom: the waterline runs along x = x(z) out to y = w; 0 at a stem).
// Stations are level sets of the longitudinal coordinate xi = x + sigma max(0, w(z) - y)
// (sigma = -1 fore, +1 aft), which carries on across an end face, so a transom becomes the last
// strip of stations instead of a jump of the edge.
struct Profile {
  double sigma = 1.0;
  std::vector<double> z, x, w;
  [[nodiscard]] size_t segment(double zz) const {
    const auto it = std::upper_bound(z.begin(), z.end(), zz);
    const auto k = static_cast<size_t>(std::distance(z.begin(), it));
    return std::clamp<size_t>(k, 1, z.size() - 1);
  }
  [[nodiscard]] double at(const std::vector<double>& t, double zz) const {
    zz = std::clamp(zz, z.front(), z.back());
    const size_t k = segment(zz);
    const double a = (zz - z[k - 1]) / (z[k] - z[k - 1]);
    return t[k - 1] + a * (t[k] - t[k - 1]);
  }
  [[nodiscard]] double slope(const std::vector<double>& t, double zz) const {
    if (zz < z.front() || zz > z.back()) return 0.0;
    const size_t k = segment(zz);
    return (t[k] - t[k - 1]) / (z[k] - z[k - 1]);
  }
  [[nodiscard]] double end_xi(double zz) const { return at(x, zz) + sigma * at(w, zz); }
  [[nodiscard]] double xi(const Point3& p) const {
    return p.x() + sigma * std::max(0.0, at(w, p.z()) - p.y());
  }
  // Range of end_xi and the largest w over [lo, hi].
  [[nodiscard]] std::array<double, 3> range(double lo, double hi) const {
    double a = std::min(end_xi(lo), end_xi(hi)), b = std::max(end_xi(lo), end_xi(hi));
    double m = std::max(at(w, lo), at(w, hi));
    for (size_t k = 0; k < z.size(); ++k)
      if (z[k] > lo && z[k] < hi) {
        a = std::min(a, x[k] + sigma * w[k]);
        b = std::max(b, x[k] + sigma * w[k]);
        m = std::max(m, w[k]);
      }
    return {a, b, m};
  }
};

struct Sectioner {
  const HullSurface& hull;
  std::vector<std::vector<TrimPolygon>> trims;
  double top;

  std::vector<std::array<Point3, 2>> boxes;  // of each patch's poles

  explicit Sectioner(const HullSurface& h, double t) : hull(h), top(t) {
    for (const Patch& p : hull.patches) {
      trims.push_back(trim_polygons(p));
      Point3 lo = p.surface.poles.front(), hi = lo;
      for (const Point3& q : p.surface.poles) {
        lo = lo.cwiseMin(q);
        hi = hi.cwiseMax(q);
      }
      boxes.push_back({lo, hi});
    }
  }

  // Marching cells per knot span for patch k: 6, and on a patch holding part of an end face
  // enough for cells of about 1e-3 Lpp. A station's level function has a kink where it crosses
  // the edge of the end face (y = w(z)), and in a coarse cell marching squares join its branches
  // wrongly: KCS's transom is one span, 6 cells of 0.08 m, and station 196 of the after body
  // turned back there and ran out along the transom's lower edge (KCS 1.8e-3 -> 4.8e-4 Lpp).
  // Finer cells on every patch upset KVLCC2's flat keel at the bow (5.9e-4 Lpp).
  [[nodiscard]] int resolution(size_t k, const Profile& end) const {
    const auto& [lo, hi] = boxes[k];
    const double tol = 1e-6 * hull.lpp;
    bool face = false;
    for (size_t i = 0; i < end.z.size() && !face; ++i)
      face = end.w[i] > 0.0 && end.x[i] >= lo.x() - tol && end.x[i] <= hi.x() + tol &&
             end.z[i] >= lo.z() && end.z[i] <= hi.z() && lo.y() < end.w[i];
    if (!face) return 6;
    const Surface& s = hull.patches[k].surface;
    const int spans = std::max({s.count_u - s.degree_u, s.count_v - s.degree_v, 1});
    const double cell = 1e-3 * hull.lpp;
    return std::clamp(static_cast<int>(std::ceil((hi - lo).norm() / (spans * cell))), 6, 64);
  }

  // A section's points with its end points moved onto the trim curve: marching squares keep a
  // segment whose midpoint is inside the trim, so an end can lie up to a cell outside. On
  // KCS's transom (one bilinear span) that made the end face's width w(z) a staircase of
  // 0.082 m steps, up to 0.04 m wide of the edge, and a station ran out along a step.
  [[nodiscard]] std::vector<Point3> trimmed_ends(size_t p, const SectionPolyline& pl) const {
    std::vector<Point3> out = pl.points;
    const size_t n = pl.uv.size();
    if (trims[p].empty() || n < 2 || n != out.size()) return out;
    const auto clip = [&](size_t end, size_t in) {
      if (inside_trim(trims[p], pl.uv[end]) || !inside_trim(trims[p], pl.uv[in])) return;
      // Along the chord (both ends lie on the cut, so its points do), bisected in parameters.
      double a = 0.0, b = 1.0;
      for (int it = 0; it < 40; ++it) {
        const double m = 0.5 * (a + b);
        (inside_trim(trims[p], pl.uv[in] + m * (pl.uv[end] - pl.uv[in])) ? a : b) = m;
      }
      out[end] = pl.points[in] + a * (pl.points[end] - pl.points[in]);
    };
    if (!pl.closed) {
      clip(0, 1);
      clip(n - 1, n - 2);
    }
    return out;
  }

  [[nodiscard]] Profile profile(bool fore, int count) const {
    Profile pr;
    pr.sigma = fore ? -1.0 : 1.0;
    const double keel = -hull.draft;
    // A waterline just above a flat keel meets the bottom tangentially, where marching squares
    // miss it: the table starts a little above the keel and is continued straight down.
    const double bottom = keel + 2e-3 * hull.draft;
    for (int k = 0; k <= count; ++k) {
      // Heights crowd towards the keel (forefoot and heel turn into the keel line) and the top.
      const double s = static_cast<double>(k) / count;
      const double z = bottom + (top - bottom) * (s * s * (3.0 - 2.0 * s) * 0.5 + 0.5 * s);
      double best =
          fore ? std::numeric_limits<double>::infinity() : -std::numeric_limits<double>::infinity();
      std::vector<Point3> pts;
      for (size_t p = 0; p < hull.patches.size(); ++p)
        for (const auto& pl :
             plane_section(hull.patches[p], {{0, 0, z}, {0, 0, 1}}, 6, 1e-7, &trims[p])) {
          // x from the points as marched (ends moved onto the trim shift a skeg's end and give
          // it a spurious width), the end face's width from the trimmed ends.
          for (const Point3& q : pl.points)
            best = fore ? std::min(best, q.x()) : std::max(best, q.x());
          for (const Point3& q : trimmed_ends(p, pl)) pts.push_back(q);
        }
      if (!std::isfinite(best)) continue;
      double width = 0.0;  // of an end face in the plane x = best
      for (const Point3& q : pts)
        if (std::abs(q.x() - best) <= 1e-6 * hull.lpp) width = std::max(width, q.y());
      pr.z.push_back(z);
      pr.x.push_back(best);
      pr.w.push_back(width);
    }
    if (pr.z.size() < 3)
      throw std::invalid_argument(
          "refit: " + hull.name +
          " has no waterlines between the keel and z = " + std::to_string(top) + " m");
    pr.z.insert(pr.z.begin(), keel);
    pr.x.insert(pr.x.begin(), pr.x.front());
    pr.w.insert(pr.w.begin(), pr.w.front());
    return pr;
  }

  // The station xi = (1 - g) xi_end(z) + g x_mid, from the keel to the top.
  [[nodiscard]] Polyline station(const Profile& end, double g, double x_mid) const {
    LevelFunction f;
    f.value = [&, g, x_mid](const Point3& p) {
      return end.xi(p) - ((1.0 - g) * end.end_xi(p.z()) + g * x_mid);
    };
    f.gradient = [&, g](const Point3& p) {
      const bool face = end.at(end.w, p.z()) > p.y();
      const double s = face ? end.sigma : 0.0;
      return Point3(
          1.0, -s,
          s * end.slope(end.w, p.z()) -
              (1.0 - g) * (end.slope(end.x, p.z()) + end.sigma * end.slope(end.w, p.z())));
    };
    f.may_cross = [&, g, x_mid](const Point3& lo, const Point3& hi) {
      const auto [a, b, m] = end.range(lo.z(), hi.z());
      const double xi_lo = lo.x() + std::min(0.0, end.sigma * m),
                   xi_hi = hi.x() + std::max(0.0, end.sigma * m);
      return xi_lo <= (1.0 - g) * b + g * x_mid && xi_hi >= (1.0 - g) * a + g * x_mid;
    };
    std::vector<Polyline> pieces;
    for (size_t k = 0; k < hull.patches.size(); ++k)
      for (auto& pl : level_section(hull.patches[k], f, resolution(k, end), 1e-6, &trims[k]))
        for (auto& c : clip_below(trimmed_ends(k, pl), top)) pieces.push_back(std::move(c));
    return chain(std::move(pieces));
  }
};

// The lowest height to which the hull reaches all along its length (an uneven deck edge would
// otherwise become the refit's top edge, which a uniform-knot patch can only ring along).
double lowest_top(const HullSurface& hull) {
  constexpr int bins = 80, n = 120;
  std::vector<double> x, z;
  for (const Patch& patch : hull.patches) {
    const Surface& s = patch.surface;
    const auto trims = trim_polygons(patch, 1e-5);
    for (int a = 0; a <= n; ++a)
      for (int b = 0; b <= n; ++b) {
        const Point2 uv(s.u_min() + (s.u_max() - s.u_min()) * a / n,
                        s.v_min() + (s.v_max() - s.v_min()) * b / n);
        if (!inside_trim(trims, uv)) continue;
        const Point3 p = point(s, uv.x(), uv.y());
        x.push_back(p.x());
        z.push_back(p.z());
      }
  }
  const auto [lo, hi] = std::minmax_element(x.begin(), x.end());
  const double x0 = *lo, dx = (*hi - *lo) / bins;
  std::vector<double> top(bins, -std::numeric_limits<double>::infinity());
  for (size_t k = 0; k < x.size(); ++k) {
    const auto b = static_cast<size_t>(std::clamp(static_cast<int>((x[k] - x0) / dx), 0, bins - 1));
    top[b] = std::max(top[b], z[k]);
  }
  // The end bins hold the tips of stem and stern, sampled coarsely.
  return *std::min_element(top.begin() + 4, top.end() - 4) - 1e-6 * hull.draft;
}

// The end profile itself as a station (u = 0 fore, u = 1 aft): from the keel up in the
// centreplane.
Polyline profile_station(const Profile& pr) {
  Polyline out;
  for (size_t k = 0; k < pr.z.size(); ++k) out.emplace_back(pr.x[k], 0.0, pr.z[k]);
  return out;
}

SurfaceFitOptions fit_options(const RefitLayout& layout) {
  SurfaceFitOptions opt;
  for (int i = 0; i < layout.stations; ++i)
    opt.params_u.push_back(static_cast<double>(i) / (layout.stations - 1));
  for (int j = 0; j < layout.girth_samples; ++j)
    opt.params_v.push_back(static_cast<double>(j) / (layout.girth_samples - 1));
  opt.knots_u = uniform_knots(3, layout.poles_u);
  opt.knots_v = uniform_knots(3, layout.poles_v);
  return opt;
}

// Keel line and end profile exactly in the centreplane (the fit leaves round-off there).
void pin_centreplane(Surface& s, int patch) {
  for (int i = 0; i < s.count_u; ++i) s.pole(i, s.count_v - 1).y() = 0.0;
  const int end = patch == 0 ? 0 : s.count_u - 1;
  for (int j = 0; j < s.count_v; ++j) s.pole(end, j).y() = 0.0;
}

// Two untrimmed patches, fore then aft, meeting along midship: the generator's topology.
bool in_layout_topology(const HullSurface& hull) {
  if (hull.patches.size() != 2 || hull.patches[0].trimmed() || hull.patches[1].trimmed())
    return false;
  const Surface& f = hull.patches[0].surface;
  const Surface& a = hull.patches[1].surface;
  const double tol = 1e-6 * hull.lpp;
  for (int k = 0; k <= 10; ++k) {
    const double t = k / 10.0;
    const Point3 pf = point(f, f.u_max(), f.v_min() + t * (f.v_max() - f.v_min()));
    const Point3 pa = point(a, a.u_min(), a.v_min() + t * (a.v_max() - a.v_min()));
    if ((pf - pa).norm() > tol || std::abs(pf.x() - 0.5 * hull.lpp) > tol) return false;
  }
  // Top edge at v = 0, keel at v = 1 on the centreplane.
  const Point3 top = point(f, 0.5 * (f.u_min() + f.u_max()), f.v_min());
  const Point3 keel = point(f, 0.5 * (f.u_min() + f.u_max()), f.v_max());
  return top.z() > keel.z() && std::abs(keel.y()) < tol;
}

}  // namespace

double refit_top(const HullSurface& hull, const RefitLayout& layout) {
  const double top = layout.top * hull.draft;
  return in_layout_topology(hull) ? top : std::min(top, lowest_top(hull));
}

HullSurface refit(const HullSurface& hull, const RefitLayout& layout) {
  if (layout.poles_u < 4 || layout.poles_v < 4 || layout.stations < layout.poles_u ||
      layout.girth_samples < layout.poles_v)
    throw std::invalid_argument(
        "refit layout: need at least 4 poles per direction and more samples than poles");
  const int rows = layout.stations, cols = layout.girth_samples;
  const SurfaceFitOptions opt = fit_options(layout);
  HullSurface out;
  out.lpp = hull.lpp;
  out.draft = hull.draft;
  out.half_body = hull.half_body;
  out.name = hull.name + " (refit)";
  std::array<PointGrid, 2> grids;
  for (PointGrid& g : grids) {
    g.rows = rows;
    g.cols = cols;
  }
  if (in_layout_topology(hull)) {
    // Already in the topology: sample at the hull's own parameters (no reparametrisation),
    // below the layout's top: where the hull reaches higher, each row starts where it crosses
    // z = top (then the refit is close to, not exactly, the hull).
    const double top = layout.top * hull.draft;
    for (int patch = 0; patch < 2; ++patch) {
      const Surface& s = hull.patches[static_cast<size_t>(patch)].surface;
      for (int i = 0; i < rows; ++i) {
        const double u = s.u_min() + (s.u_max() - s.u_min()) * opt.params_u[static_cast<size_t>(i)];
        double v0 = s.v_min();
        if (point(s, u, v0).z() > top + 1e-9 * hull.draft) {
          // March down from the top edge to the first point below the cut, then bisect.
          double a = v0, b = v0;
          constexpr int steps = 400;
          for (int k = 1; k <= steps; ++k) {
            b = s.v_min() + (s.v_max() - s.v_min()) * k / steps;
            if (point(s, u, b).z() <= top) break;
            a = b;
          }
          for (int it = 0; it < 60; ++it) {
            const double m = 0.5 * (a + b);
            (point(s, u, m).z() > top ? a : b) = m;
          }
          v0 = 0.5 * (a + b);
        }
        for (int j = 0; j < cols; ++j)
          grids[static_cast<size_t>(patch)].points.push_back(
              point(s, u, v0 + (s.v_max() - v0) * opt.params_v[static_cast<size_t>(j)]));
      }
    }
    // One midship section for both patches, so they meet exactly.
    for (int j = 0; j < cols; ++j) {
      Point3& f = grids[0].points[static_cast<size_t>((rows - 1) * cols + j)];
      Point3& a = grids[1].points[static_cast<size_t>(j)];
      f = a = 0.5 * (f + a);
    }
  } else {
    const double top = refit_top(hull, layout);
    const double mid = 0.5 * hull.lpp;
    const Sectioner cut(hull, top);
    const Profile bow = cut.profile(true, 240), stern = cut.profile(false, 240);
    const auto girth = [&](Polyline c, double u, bool aft) {
      if (c.size() < 2)
        throw std::invalid_argument(
            "refit: no station of " + hull.name + " at u = " + std::to_string(u) +
            (aft ? " (after body)" : " (fore body)") +
            "; the hull must be one body from the bow to the stern profile");
      auto pts = at_equal_girth(c, cols);
      std::reverse(pts.begin(), pts.end());  // top to keel: su x sv then points outward
      return pts;
    };
    const std::vector<Point3> midship = girth(cut.station(bow, 1.0, mid), 1.0, false);
    for (int patch = 0; patch < 2; ++patch) {
      PointGrid& g = grids[static_cast<size_t>(patch)];
      for (int i = 0; i < rows; ++i) {
        const double u = opt.params_u[static_cast<size_t>(i)];
        std::vector<Point3> pts;
        if ((patch == 0 && i == rows - 1) || (patch == 1 && i == 0))
          pts = midship;
        else if (patch == 0 && i == 0)
          pts = girth(profile_station(bow), u, false);
        else if (patch == 1 && i == rows - 1)
          pts = girth(profile_station(stern), u, true);
        else if (patch == 0)
          pts = girth(cut.station(bow, fore_blend(u), mid), u, false);
        else
          pts = girth(cut.station(stern, 1.0 - aft_blend(u), mid), u, true);
        g.points.insert(g.points.end(), pts.begin(), pts.end());
      }
    }
  }
  for (int patch = 0; patch < 2; ++patch) {
    Surface s =
        approximate(grids[static_cast<size_t>(patch)], 3, 3, layout.poles_u, layout.poles_v, opt);
    pin_centreplane(s, patch);
    out.patches.push_back({std::move(s), {}});
  }
  return out;
}

namespace {

// Dense samples of a hull (inside the trims) in a bucket grid, for closest-point seeds.
struct Cloud {
  struct Sample {
    Point3 p;
    Point2 uv;
    int patch;
  };
  std::vector<Sample> samples;
  double cell = 1.0;
  Point3 origin = Point3::Zero();
  std::unordered_map<long long, std::vector<int>> buckets;

  [[nodiscard]] long long key(long long i, long long j, long long k) const {
    return (i * 73856093LL) ^ (j * 19349663LL) ^ (k * 83492791LL);
  }
  [[nodiscard]] std::array<long long, 3> cell_of(const Point3& p) const {
    return {static_cast<long long>(std::floor((p.x() - origin.x()) / cell)),
            static_cast<long long>(std::floor((p.y() - origin.y()) / cell)),
            static_cast<long long>(std::floor((p.z() - origin.z()) / cell))};
  }
  void build(double c) {
    cell = c;
    origin = samples.empty() ? Point3::Zero() : samples.front().p;
    for (size_t k = 0; k < samples.size(); ++k) {
      const auto [i, j, l] = cell_of(samples[k].p);
      buckets[key(i, j, l)].push_back(static_cast<int>(k));
    }
  }
  // Indices of the nearest sample of every patch within the first rings that hold a sample.
  [[nodiscard]] std::vector<int> nearest_per_patch(const Point3& p, int patches) const {
    std::vector<int> best(static_cast<size_t>(patches), -1);
    std::vector<double> d2(static_cast<size_t>(patches), std::numeric_limits<double>::infinity());
    const auto [ci, cj, ck] = cell_of(p);
    int found_ring = -1;
    for (int r = 0; r < 64; ++r) {
      for (long long i = ci - r; i <= ci + r; ++i)
        for (long long j = cj - r; j <= cj + r; ++j)
          for (long long k = ck - r; k <= ck + r; ++k) {
            if (std::max({std::abs(i - ci), std::abs(j - cj), std::abs(k - ck)}) != r) continue;
            const auto it = buckets.find(key(i, j, k));
            if (it == buckets.end()) continue;
            for (int s : it->second) {
              const Sample& q = samples[static_cast<size_t>(s)];
              const double e = (q.p - p).squaredNorm();
              if (e < d2[static_cast<size_t>(q.patch)]) {
                d2[static_cast<size_t>(q.patch)] = e;
                best[static_cast<size_t>(q.patch)] = s;
              }
            }
          }
      if (found_ring < 0 && std::any_of(best.begin(), best.end(), [](int b) { return b >= 0; }))
        found_ring = r;
      if (found_ring >= 0 && r >= found_ring + 1)
        break;  // one more ring: the true nearest may lie there
    }
    return best;
  }
};

Cloud sample_cloud(const HullSurface& hull, const std::vector<std::vector<TrimPolygon>>& trims,
                   int n) {
  Cloud c;
  for (size_t k = 0; k < hull.patches.size(); ++k) {
    const Surface& s = hull.patches[k].surface;
    for (int a = 0; a <= n; ++a)
      for (int b = 0; b <= n; ++b) {
        const Point2 uv(s.u_min() + (s.u_max() - s.u_min()) * a / n,
                        s.v_min() + (s.v_max() - s.v_min()) * b / n);
        if (!inside_trim(trims[k], uv)) continue;
        c.samples.push_back({point(s, uv.x(), uv.y()), uv, static_cast<int>(k)});
      }
  }
  c.build(0.01 * hull.lpp);
  return c;
}

// Closest point on one surface by Gauss–Newton from a seed, clamped to the parameter range.
std::pair<double, Point2> foot(const Surface& s, const Point3& p, Point2 uv) {
  for (int it = 0; it < 40; ++it) {
    const SurfaceDerivatives d = derivatives(s, uv.x(), uv.y(), 1);
    const Point3 r = d.s - p;
    const double a = d.su.dot(d.su), b = d.su.dot(d.sv), c = d.sv.dot(d.sv);
    const double det = a * c - b * b;
    if (!(det > 0)) break;
    const double gu = r.dot(d.su), gv = r.dot(d.sv);
    const double du = -(c * gu - b * gv) / det, dv = -(a * gv - b * gu) / det;
    const Point2 next(std::clamp(uv.x() + du, s.u_min(), s.u_max()),
                      std::clamp(uv.y() + dv, s.v_min(), s.v_max()));
    const double step = (next - uv).lpNorm<1>();
    uv = next;
    if (step < 1e-14) break;
  }
  return {(point(s, uv.x(), uv.y()) - p).norm(), uv};
}

struct Distance {
  double d;
  bool projected;
};

// Distance from p to the trimmed hull: the feet on every nearby patch that land inside its trim;
// when none does (a point beyond a trim edge), the nearest sample.
Distance distance_to(const HullSurface& hull, const std::vector<std::vector<TrimPolygon>>& trims,
                     const Cloud& cloud, const Point3& p) {
  const auto seeds = cloud.nearest_per_patch(p, static_cast<int>(hull.patches.size()));
  double best = std::numeric_limits<double>::infinity(), fallback = best;
  for (size_t k = 0; k < seeds.size(); ++k) {
    if (seeds[k] < 0) continue;
    const Cloud::Sample& s = cloud.samples[static_cast<size_t>(seeds[k])];
    fallback = std::min(fallback, (s.p - p).norm());
    const auto [d, uv] = foot(hull.patches[k].surface, p, s.uv);
    // A foot on a trim edge (a seam between faces) counts as inside.
    const Surface& f = hull.patches[k].surface;
    const double du = 1e-4 * (f.u_max() - f.u_min()), dv = 1e-4 * (f.v_max() - f.v_min());
    if (inside_trim(trims[k], uv) || inside_trim(trims[k], uv + Point2(du, 0)) ||
        inside_trim(trims[k], uv - Point2(du, 0)) || inside_trim(trims[k], uv + Point2(0, dv)) ||
        inside_trim(trims[k], uv - Point2(0, dv)))
      best = std::min(best, d);
  }
  if (std::isfinite(best)) return {std::min(best, fallback), true};
  return {fallback, false};
}

}  // namespace

RefitReport refit_deviation(const HullSurface& original, const HullSurface& refitted,
                            const RefitLayout& layout, int samples) {
  RefitReport r;
  // The refit's own top (refit() lowers it to the hull's lowest deck edge).
  const double top = refit_top(original, layout);
  std::vector<std::vector<TrimPolygon>> trims_o, trims_r;
  for (const Patch& p : original.patches) trims_o.push_back(trim_polygons(p, 1e-6));
  for (const Patch& p : refitted.patches) trims_r.push_back(trim_polygons(p, 1e-6));
  const Cloud cloud_o = sample_cloud(original, trims_o, 4 * samples);
  const Cloud cloud_r = sample_cloud(refitted, trims_r, 4 * samples);
  double sum_o = 0.0, sum_r = 0.0;
  int n_o = 0, n_r = 0;
  const auto note = [&](double d, const Point3& p) {
    if (d > r.max_deviation) {
      r.max_deviation = d;
      r.worst = p;
    }
  };
  // Original to refit: samples of the original inside its trims, below the refit's top.
  for (size_t k = 0; k < original.patches.size(); ++k) {
    const Surface& s = original.patches[k].surface;
    for (int a = 0; a <= samples; ++a)
      for (int b = 0; b <= samples; ++b) {
        const Point2 uv(s.u_min() + (s.u_max() - s.u_min()) * a / samples,
                        s.v_min() + (s.v_max() - s.v_min()) * b / samples);
        if (!inside_trim(trims_o[k], uv)) continue;
        const Point3 p = point(s, uv.x(), uv.y());
        if (p.z() > top) continue;
        const double d = distance_to(refitted, trims_r, cloud_r, p).d;
        r.max_original_to_refit = std::max(r.max_original_to_refit, d);
        sum_o += d * d;
        ++n_o;
        note(d, p);
      }
  }
  // Refit to original.
  for (const Patch& q : refitted.patches) {
    const Surface& s = q.surface;
    for (int a = 0; a <= samples; ++a)
      for (int b = 0; b <= samples; ++b) {
        const Point3 p = point(s, s.u_min() + (s.u_max() - s.u_min()) * a / samples,
                               s.v_min() + (s.v_max() - s.v_min()) * b / samples);
        const Distance d = distance_to(original, trims_o, cloud_o, p);
        if (!d.projected) ++r.unprojected;
        r.max_refit_to_original = std::max(r.max_refit_to_original, d.d);
        sum_r += d.d * d.d;
        ++n_r;
        note(d.d, p);
      }
  }
  r.samples = n_o + n_r;
  r.rms_original_to_refit = n_o > 0 ? std::sqrt(sum_o / n_o) : 0.0;
  r.rms_refit_to_original = n_r > 0 ? std::sqrt(sum_r / n_r) : 0.0;
  r.rms_deviation = r.samples > 0 ? std::sqrt((sum_o + sum_r) / r.samples) : 0.0;
  const Hydrostatics h0 = hydrostatics(original), h1 = hydrostatics(refitted);
  r.volume_change = h1.volume / h0.volume - 1.0;
  r.wetted_surface_change = h1.wetted_surface / h0.wetted_surface - 1.0;
  r.lcb_change = (h1.lcb - h0.lcb) / original.lpp;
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
