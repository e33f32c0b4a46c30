// Surface grid on the underwater hull. Stations between the two polar caps are x = const sections
// resampled by arc length; each cap (bulbous bow, stern bulb, aperture, transom) is the hull seen
// from ahead (behind): the cap's boundary section scaled towards the pole in the (y, z) plane and
// lifted onto the foremost (aftmost) hull point. All points end on the NURBS by projection.
#include "surface_grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "hullopt/grid/structured_grid.hpp"
#include "hullopt/nurbs/evaluate.hpp"
#include "hullopt/nurbs/intersect.hpp"

namespace hullopt::grid::detail {

HullProjector::HullProjector(const nurbs::HullSurface& hull) : hull_(&hull) {
  for (std::size_t p = 0; p < hull.patches.size(); ++p) {
    const auto& patch = hull.patches[p];
    trims_.push_back(nurbs::trim_polygons(patch));
    const auto& s = patch.surface;
    const int nu = std::max(24, 4 * (s.count_u - s.degree_u)),
              nv = std::max(24, 4 * (s.count_v - s.degree_v));
    for (int a = 0; a <= nu; ++a)
      for (int b = 0; b <= nv; ++b) {
        const double u = s.u_min() + (s.u_max() - s.u_min()) * a / nu;
        const double v = s.v_min() + (s.v_max() - s.v_min()) * b / nv;
        if (patch.trimmed() && !nurbs::inside_trim(trims_.back(), {u, v})) continue;
        samples_.push_back({nurbs::point(s, u, v), static_cast<int>(p), u, v});
      }
  }
  if (samples_.empty()) throw GridError("hull has no surface to grid (no patch samples)");
}

Point3 HullProjector::normal(int patch, double u, double v) const {
  const Point3 n = nurbs::normal(hull_->patches[static_cast<std::size_t>(patch)].surface, u, v);
  return n;
}

std::vector<int> HullProjector::nearest_samples(const Point3& q) const {
  // Best sample per patch, patches ordered by that distance.
  std::vector<std::pair<double, int>> best(hull_->patches.size(),
                                           {std::numeric_limits<double>::infinity(), -1});
  for (std::size_t n = 0; n < samples_.size(); ++n) {
    const double d = (samples_[n].p - q).squaredNorm();
    auto& b = best[static_cast<std::size_t>(samples_[n].patch)];
    if (d < b.first) b = {d, static_cast<int>(n)};
  }
  std::sort(best.begin(), best.end());
  std::vector<int> out;
  for (const auto& b : best)
    if (b.second >= 0) out.push_back(b.second);
  return out;
}

bool HullProjector::newton(const Point3& q, int patch, double& u, double& v) const {
  const auto& s = hull_->patches[static_cast<std::size_t>(patch)].surface;
  for (int it = 0; it < 50; ++it) {
    const auto d = nurbs::derivatives(s, u, v, 2);
    const Point3 r = d.s - q;
    const double f0 = r.dot(d.su), f1 = r.dot(d.sv);
    double a = d.su.dot(d.su) + r.dot(d.suu), b = d.su.dot(d.sv) + r.dot(d.suv),
           c = d.sv.dot(d.sv) + r.dot(d.svv);
    // Keep the step a descent step where the surface curves away (Gauss-Newton fallback).
    if (a <= 0 || c <= 0 || a * c - b * b <= 0) {
      a = d.su.dot(d.su);
      b = d.su.dot(d.sv);
      c = d.sv.dot(d.sv);
    }
    const double det = a * c - b * b;
    if (!(std::abs(det) > 0)) return false;
    const double du = -(c * f0 - b * f1) / det, dv = -(a * f1 - b * f0) / det;
    const double nu = std::clamp(u + du, s.u_min(), s.u_max()),
                 nv = std::clamp(v + dv, s.v_min(), s.v_max());
    const double step = std::abs(nu - u) + std::abs(nv - v);
    u = nu;
    v = nv;
    if (step < 1e-14 * (1.0 + std::abs(u) + std::abs(v))) return true;
  }
  return true;
}

HullProjector::Hit HullProjector::project(const Point3& q) const {
  const auto order = nearest_samples(q);
  Hit best;
  double best_d = std::numeric_limits<double>::infinity();
  for (std::size_t c = 0; c < order.size() && c < 4; ++c) {
    const Sample& smp = samples_[static_cast<std::size_t>(order[c])];
    double u = smp.u, v = smp.v;
    (void)newton(q, smp.patch, u, v);
    const auto& patch = hull_->patches[static_cast<std::size_t>(smp.patch)];
    if (patch.trimmed() && !nurbs::inside_trim(trims_[static_cast<std::size_t>(smp.patch)], {u, v}))
      continue;
    const Point3 p = nurbs::point(patch.surface, u, v);
    const double d = (p - q).norm();
    if (d < best_d) {
      best_d = d;
      best = {p, normal(smp.patch, u, v), smp.patch, u, v};
    }
  }
  if (best.patch < 0) {  // every Newton end left its trim: the nearest sample is on the surface
    const Sample& smp = samples_[static_cast<std::size_t>(order.front())];
    best = {smp.p, normal(smp.patch, smp.u, smp.v), smp.patch, smp.u, smp.v};
  }
  return best;
}

bool HullProjector::newton_constrained(const Point3& q, int patch, double& u, double& v, bool y0,
                                       bool z0) const {
  // Solve c(u, v) = 0 (one or two coordinates) and, with one constraint, (S - q)·t = 0 with t the
  // tangent of the constraint curve: the closest point on the curve hull ∩ plane.
  const auto& s = hull_->patches[static_cast<std::size_t>(patch)].surface;
  for (int it = 0; it < 60; ++it) {
    const auto d = nurbs::derivatives(s, u, v, 1);
    double f0, f1, a, b, c, e;
    if (y0 && z0) {
      f0 = d.s.y(), f1 = d.s.z();
      a = d.su.y(), b = d.sv.y(), c = d.su.z(), e = d.sv.z();
    } else {
      const int ax = y0 ? 1 : 2;
      Point3 n = d.su.cross(d.sv);
      Point3 t = Point3::Unit(ax).cross(n);
      if (t.norm() < 1e-300) return false;
      t.normalize();
      f0 = d.s[ax];
      f1 = (d.s - q).dot(t);
      a = d.su[ax], b = d.sv[ax], c = d.su.dot(t), e = d.sv.dot(t);
    }
    const double det = a * e - b * c;
    if (!(std::abs(det) > 1e-300)) return false;
    const double du = -(e * f0 - b * f1) / det, dv = -(a * f1 - c * f0) / det;
    const double nu = std::clamp(u + du, s.u_min(), s.u_max()),
                 nv = std::clamp(v + dv, s.v_min(), s.v_max());
    const double step = std::abs(nu - u) + std::abs(nv - v);
    u = nu;
    v = nv;
    if (step < 1e-15 * (1.0 + std::abs(u) + std::abs(v))) break;
  }
  const Point3 p = nurbs::point(s, u, v);
  const double tol = 1e-9 * std::max(1.0, hull_->lpp);
  return (!y0 || std::abs(p.y()) < tol) && (!z0 || std::abs(p.z()) < tol);
}

HullProjector::Hit HullProjector::project_constrained(const Point3& q, bool y0, bool z0) const {
  Point3 target = q;
  if (y0) target.y() = 0.0;
  if (z0) target.z() = 0.0;
  const auto order = nearest_samples(target);
  Hit best;
  double best_d = std::numeric_limits<double>::infinity();
  for (std::size_t c = 0; c < order.size() && c < 5; ++c) {
    const Sample& smp = samples_[static_cast<std::size_t>(order[c])];
    double u = smp.u, v = smp.v;
    (void)newton(target, smp.patch, u, v);
    if (!newton_constrained(target, smp.patch, u, v, y0, z0)) continue;
    const auto& patch = hull_->patches[static_cast<std::size_t>(smp.patch)];
    if (patch.trimmed() && !nurbs::inside_trim(trims_[static_cast<std::size_t>(smp.patch)], {u, v}))
      continue;
    Point3 p = nurbs::point(patch.surface, u, v);
    const double d = (p - target).norm();
    if (d < best_d) {
      best_d = d;
      if (y0) p.y() = 0.0;  // within 1e-9 Lpp already: make the mirror plane exact
      if (z0) p.z() = 0.0;
      best = {p, normal(smp.patch, u, v), smp.patch, u, v};
    }
  }
  if (best.patch < 0) {
    Hit h = project(target);
    if (y0) h.point.y() = 0.0;
    if (z0) h.point.z() = 0.0;
    return h;
  }
  return best;
}

namespace {

using Polyline2 = std::vector<Point2>;  // (y, z)

// Starboard section pieces at x, clipped to z <= 0.
std::vector<Polyline2> section_pieces(const nurbs::HullSurface& hull,
                                      const std::vector<std::vector<nurbs::TrimPolygon>>& trims,
                                      double x) {
  std::vector<Polyline2> out;
  for (std::size_t p = 0; p < hull.patches.size(); ++p)
    for (const auto& pl :
         nurbs::plane_section(hull.patches[p], {{x, 0, 0}, {1, 0, 0}}, 8, 0.0, &trims[p])) {
      Polyline2 cur;
      for (std::size_t k = 0; k < pl.points.size(); ++k) {
        const Point2 b(std::max(0.0, pl.points[k].y()), pl.points[k].z());
        if (k > 0) {
          const Point2 a(std::max(0.0, pl.points[k - 1].y()), pl.points[k - 1].z());
          if ((a.y() > 0) != (b.y() > 0)) {  // crossing z = 0
            const double t = a.y() / (a.y() - b.y());
            cur.push_back(a + t * (b - a));
            cur.back().y() = 0.0;
          }
        }
        if (b.y() <= 0) {
          cur.push_back(b);
        } else if (!cur.empty()) {
          if (cur.size() > 1) out.push_back(cur);
          cur.clear();
        }
      }
      if (cur.size() > 1) out.push_back(cur);
    }
  return out;
}

// Even-odd test with a ray towards +y: the centreplane and the waterplane close the pieces.
bool inside(const std::vector<Polyline2>& pieces, const Point2& q) {
  bool in = false;
  for (const auto& pl : pieces)
    for (std::size_t k = 1; k < pl.size(); ++k) {
      const Point2& a = pl[k - 1];
      const Point2& b = pl[k];
      if ((a.y() > q.y()) == (b.y() > q.y())) continue;
      const double t = (q.y() - a.y()) / (b.y() - a.y());
      if (a.x() + t * (b.x() - a.x()) > q.x()) in = !in;
    }
  return in;
}

struct Chain {
  Polyline2 points;  // keel (y = 0) to waterline (z = 0)
  double max_gap = 0.0;
  bool ok = false;
};

// Joins the pieces greedily from the waterline end; gaps are bridged and reported.
Chain chain_pieces(std::vector<Polyline2> pieces, double tol) {
  Chain c;
  if (pieces.empty()) return c;
  // Start: the endpoint nearest the waterline, outermost.
  std::size_t start = 0;
  bool rev = false;
  double best = -std::numeric_limits<double>::infinity();
  for (std::size_t p = 0; p < pieces.size(); ++p)
    for (int e = 0; e < 2; ++e) {
      const Point2& q = e == 0 ? pieces[p].front() : pieces[p].back();
      const double score = -std::abs(q.y()) * 1e3 + q.x();
      if (score > best) best = score, start = p, rev = e == 1;
    }
  std::vector<char> used(pieces.size(), 0);
  Polyline2 out = pieces[start];
  if (rev) std::reverse(out.begin(), out.end());
  used[start] = 1;
  for (;;) {
    double dmin = std::numeric_limits<double>::infinity();
    std::size_t next = 0;
    bool nrev = false;
    for (std::size_t p = 0; p < pieces.size(); ++p) {
      if (used[p]) continue;
      const double d0 = (pieces[p].front() - out.back()).norm(),
                   d1 = (pieces[p].back() - out.back()).norm();
      if (d0 < dmin) dmin = d0, next = p, nrev = false;
      if (d1 < dmin) dmin = d1, next = p, nrev = true;
    }
    if (!std::isfinite(dmin)) break;
    // A piece far away while we already reached the centreplane is not part of this girth.
    if (out.back().x() < tol && dmin > tol) break;
    c.max_gap = std::max(c.max_gap, dmin);
    Polyline2 piece = pieces[next];
    if (nrev) std::reverse(piece.begin(), piece.end());
    out.insert(out.end(), piece.begin() + (dmin < tol ? 1 : 0), piece.end());
    used[next] = 1;
  }
  std::reverse(out.begin(), out.end());
  c.ok = out.size() >= 2 && out.front().x() < tol && std::abs(out.back().y()) < tol;
  c.points = std::move(out);
  return c;
}

// n points at equal arc length along a polyline.
Polyline2 resample(const Polyline2& pl, int n) {
  std::vector<double> s(pl.size(), 0.0);
  for (std::size_t k = 1; k < pl.size(); ++k) s[k] = s[k - 1] + (pl[k] - pl[k - 1]).norm();
  Polyline2 out;
  std::size_t seg = 1;
  for (int q = 0; q < n; ++q) {
    const double target = s.back() * q / (n - 1);
    while (seg + 1 < pl.size() && s[seg] < target) ++seg;
    const double len = s[seg] - s[seg - 1];
    const double t = len > 0 ? std::clamp((target - s[seg - 1]) / len, 0.0, 1.0) : 0.0;
    out.push_back(pl[seg - 1] + t * (pl[seg] - pl[seg - 1]));
  }
  out.front() = pl.front();
  out.back() = pl.back();
  return out;
}

// Cubic Hermite map [0,1] -> [0,1] with end slopes s0, s1 (clamped so that it stays monotone).
double hermite01(double t, double s0, double s1) {
  s0 = std::clamp(s0, 0.0, 3.0);
  s1 = std::clamp(s1, 0.0, 3.0);
  const double t2 = t * t, t3 = t2 * t;
  return (3 * t2 - 2 * t3) + s0 * (t3 - 2 * t2 + t) + s1 * (t3 - t2);
}

struct Cap {
  double x_boundary = 0.0;  // station where the cap meets the x-sections
  Polyline2 boundary;       // its section, keel -> waterline, resampled
  std::vector<double> xs;   // cap sections, ordered from the pole end
  std::vector<std::vector<Polyline2>> pieces;
  Point3 pole;
};

}  // namespace

SurfaceGrid make_surface_grid(const nurbs::HullSurface& hull, const HullProjector& projector,
                              int ni, int nh, std::optional<double> x_cluster, int cap_sweeps) {
  const double L = hull.lpp;
  const double tol = 1e-3 * L;  // chaining gap: trimmed multi-patch files leave small seams
  if (ni < 8 || nh < 4)
    throw GridError("surface grid needs at least 8 stations and 4 half-girth points");
  std::vector<std::vector<nurbs::TrimPolygon>> trims;
  for (const auto& p : hull.patches) trims.push_back(nurbs::trim_polygons(p));

  // Extent of the underwater hull and the poles on the waterline at the centreplane.
  double xmin = std::numeric_limits<double>::infinity(), xmax = -xmin;
  for (double x = -0.2 * L; x <= 1.2 * L; x += 0.01 * L) {
    if (!section_pieces(hull, trims, x).empty()) xmin = std::min(xmin, x), xmax = std::max(xmax, x);
  }
  if (!std::isfinite(xmin))
    throw GridError("hull '" + hull.name + "' has no underwater sections (z <= 0)");
  // Refine the extremes by bisection on "has a section".
  auto refine_end = [&](double in, double out) {
    for (int it = 0; it < 30; ++it) {
      const double mid = 0.5 * (in + out);
      (section_pieces(hull, trims, mid).empty() ? out : in) = mid;
    }
    return in;
  };
  xmin = refine_end(xmin, xmin - 0.01 * L);
  xmax = refine_end(xmax, xmax + 0.01 * L);
  // Pole: the foremost (aftmost) x at which the point (0+, 0-) lies inside the section.
  auto pole_x = [&](double in_x, double out_x) {
    const Point2 probe(1e-7 * L, -1e-7 * L);
    for (int it = 0; it < 40; ++it) {
      const double mid = 0.5 * (in_x + out_x);
      (inside(section_pieces(hull, trims, mid), probe) ? in_x : out_x) = mid;
    }
    return in_x;
  };
  double bow_in = 0.5 * L, stern_in = 0.5 * L;
  if (!inside(section_pieces(hull, trims, bow_in), Point2(1e-7 * L, -1e-7 * L)))
    throw GridError("hull '" + hull.name +
                    "': the midship section does not reach the waterline at the centreplane");
  const Point3 bow_pole =
      projector.project_constrained({pole_x(bow_in, xmin - 1e-3 * L), 0, 0}, true, true).point;
  const Point3 stern_pole =
      projector.project_constrained({pole_x(stern_in, xmax + 1e-3 * L), 0, 0}, true, true).point;

  // Caps: the shortest candidate whose boundary section is one chain and which contains every
  // section between it and the pole (the cap is then a graph over its frontal projection).
  auto make_cap = [&](bool bow) -> Cap {
    const std::vector<double> lengths =
        bow ? std::vector<double>{0.02, 0.03, 0.015, 0.045, 0.06, 0.08}
            : std::vector<double>{0.05, 0.065, 0.04, 0.08, 0.1, 0.12};
    const double x_pole = bow ? bow_pole.x() : stern_pole.x();
    const double x_end = bow ? xmin : xmax;
    std::string why;
    for (double len : lengths) {
      Cap cap;
      cap.x_boundary = x_pole + (bow ? len : -len) * L;
      const auto pieces = section_pieces(hull, trims, cap.x_boundary);
      Chain ch = chain_pieces(pieces, tol);
      if (!ch.ok || ch.max_gap > tol) {
        why = "section at x/Lpp = " + std::to_string(cap.x_boundary / L) +
              " is not one curve from keel to waterline";
        continue;
      }
      cap.boundary = resample(ch.points, nh);
      const int nsec = 64;
      bool nested = true;
      for (int c = 0; c <= nsec && nested; ++c) {
        const double x = x_end + (cap.x_boundary - x_end) * c / nsec;
        cap.xs.push_back(x);
        cap.pieces.push_back(c == nsec ? pieces : section_pieces(hull, trims, x));
        for (const auto& pl : cap.pieces.back())
          for (const Point2& q : pl)
            if (q.x() > tol && q.y() < -tol && !inside(pieces, q * (1.0 - 2e-3))) nested = false;
      }
      if (!nested) {
        why = "sections beyond x/Lpp = " + std::to_string(cap.x_boundary / L) + " are not nested";
        continue;
      }
      cap.pole = bow ? bow_pole : stern_pole;
      return cap;
    }
    throw GridError("hull '" + hull.name + "': cannot build the " + (bow ? "bow" : "stern") +
                    " polar cap (" + why + ")");
  };
  const Cap bow = make_cap(true), stern = make_cap(false);

  // Stations: cap stations by effective length (depth + cap length, the stern weighted twice).
  const double e_bow = 1.5 * (std::abs(bow.boundary.front().y()) + (bow.x_boundary - xmin));
  const double e_stern = 2.0 * (std::abs(stern.boundary.front().y()) + (xmax - stern.x_boundary));
  const double e_mid = stern.x_boundary - bow.x_boundary;
  const int cells = ni - 1;
  int nb = std::max(3, static_cast<int>(std::lround(cells * e_bow / (e_bow + e_mid + e_stern))));
  int na = std::max(3, static_cast<int>(std::lround(cells * e_stern / (e_bow + e_mid + e_stern))));
  const int nm = cells - nb - na;  // middle cells
  if (nm < 2) throw GridError("too few stations along the ship for the caps; use more cells");

  SurfaceGrid g;
  g.ni = ni;
  g.nh = nh;
  g.bow_cap = nb;
  g.stern_cap = na;
  g.x_bow_cap = bow.x_boundary;
  g.x_stern_cap = stern.x_boundary;
  g.points.resize(static_cast<std::size_t>(ni * nh));
  g.normals.resize(g.points.size());
  auto set = [&](int i, int h, const HullProjector::Hit& hit) {
    g.points[static_cast<std::size_t>(i + ni * h)] = hit.point;
    g.normals[static_cast<std::size_t>(i + ni * h)] = hit.normal;
  };
  auto put = [&](int i, int h, const Point3& q) {
    set(i, h,
        h == 0        ? projector.project_constrained(q, true, false)
        : h == nh - 1 ? projector.project_constrained(q, false, true)
                      : projector.project(q));
  };

  // Cap stations: the boundary section scaled by s towards the pole, lifted onto the hull.
  auto fill_cap = [&](const Cap& cap, bool is_bow) {
    const int n = is_bow ? nb : na;
    for (int q = 0; q <= n; ++q) {
      const int i = is_bow ? q : ni - 1 - q;
      if (q == 0) {
        for (int h = 0; h < nh; ++h) {
          g.points[static_cast<std::size_t>(i + ni * h)] = cap.pole;
          g.normals[static_cast<std::size_t>(i + ni * h)] = Point3(is_bow ? -1.0 : 1.0, 0.0, 0.0);
        }
        continue;
      }
      const double s = static_cast<double>(q) / n;
      for (int h = 0; h < nh; ++h) {
        const Point2 yz = s * cap.boundary[static_cast<std::size_t>(h)];
        double x = cap.x_boundary;
        if (q < n) {
          // First cap section (from the pole end) that contains the point: bisection (nested).
          std::size_t lo = 0, hi = cap.xs.size() - 1;
          const Point2 probe(std::max(yz.x(), 1e-7 * L), std::min(yz.y(), -1e-7 * L));
          while (hi - lo > 1) {
            const std::size_t mid = (lo + hi) / 2;
            (inside(cap.pieces[mid], probe) ? hi : lo) = mid;
          }
          x = 0.5 * (cap.xs[lo] + cap.xs[hi]);
        }
        put(i, h, {x, yz.x(), yz.y()});
      }
    }
  };
  fill_cap(bow, true);
  fill_cap(stern, false);

  // Middle stations with spacing matched to the caps at both ends, clustered at x_cluster.
  const double d_bow = e_bow / nb / 1.5, d_stern = e_stern / na / 2.0;
  std::vector<double> xs(static_cast<std::size_t>(nm + 1));
  for (int m = 0; m <= nm; ++m) {
    const double t = static_cast<double>(m) / nm;
    xs[static_cast<std::size_t>(m)] =
        bow.x_boundary + e_mid * hermite01(t, d_bow * nm / e_mid, d_stern * nm / e_mid);
  }
  if (x_cluster && *x_cluster > bow.x_boundary && *x_cluster < stern.x_boundary) {
    // Pull stations towards the propeller with a smooth, monotone displacement.
    const double xc = *x_cluster, w = 0.05 * L;
    for (int m = 1; m < nm; ++m) {
      double& x = xs[static_cast<std::size_t>(m)];
      x -= 0.3 * w * std::tanh((x - xc) / w) * std::exp(-std::pow((x - xc) / (3 * w), 2));
    }
  }
  for (int m = 1; m < nm; ++m) {
    const double x = xs[static_cast<std::size_t>(m)];
    Chain ch = chain_pieces(section_pieces(hull, trims, x), tol);
    if (!ch.ok)
      throw GridError("hull '" + hull.name + "': section at x/Lpp = " + std::to_string(x / L) +
                      " does not run from the keel to the waterline");
    const Polyline2 girth = resample(ch.points, nh);
    for (int h = 0; h < nh; ++h)
      put(nb + m, h,
          {x, girth[static_cast<std::size_t>(h)].x(), girth[static_cast<std::size_t>(h)].y()});
  }
  // Laplace smoothing of the cap stations on the surface (re-projected each sweep): evens out the
  // jumps of the frontal lift where the hull is nearly parallel to x (stern bulb, forefoot).
  for (int sweep = 0; sweep < cap_sweeps; ++sweep)
    for (int pass = 0; pass < 2; ++pass) {
      const int i0 = pass == 0 ? 1 : ni - 1 - na, i1 = pass == 0 ? nb : ni - 2;
      for (int i = i0; i <= i1; ++i)
        for (int h = 0; h < nh; ++h) {
          Point3 below = h > 0 ? g.at(i, h - 1) : g.at(i, 1);
          if (h == 0) below.y() = -below.y();
          const Point3 above = h + 1 < nh ? g.at(i, h + 1) : g.at(i, h);
          const Point3 avg = h + 1 < nh
                                 ? Point3(0.25 * (g.at(i - 1, h) + g.at(i + 1, h) + below + above))
                                 : Point3(0.5 * (g.at(i - 1, h) + g.at(i + 1, h)));
          put(i, h, g.at(i, h) + 0.5 * (avg - g.at(i, h)));
        }
    }
  // Equal arc length along every cap girth after smoothing (keeps girth expansion ratios low).
  for (int pass = 0; pass < 2; ++pass) {
    const int i0 = pass == 0 ? 1 : ni - 1 - na, i1 = pass == 0 ? nb : ni - 2;
    for (int i = i0; i <= i1; ++i) {
      std::vector<Point3> line(static_cast<std::size_t>(nh));
      std::vector<double> s(static_cast<std::size_t>(nh), 0.0);
      for (int h = 0; h < nh; ++h) line[static_cast<std::size_t>(h)] = g.at(i, h);
      for (int h = 1; h < nh; ++h)
        s[static_cast<std::size_t>(h)] =
            s[static_cast<std::size_t>(h - 1)] +
            (line[static_cast<std::size_t>(h)] - line[static_cast<std::size_t>(h - 1)]).norm();
      std::size_t seg = 1;
      for (int h = 1; h + 1 < nh; ++h) {
        const double target = s.back() * h / (nh - 1);
        while (seg + 1 < s.size() && s[seg] < target) ++seg;
        const double len = s[seg] - s[seg - 1];
        const double t = len > 0 ? std::clamp((target - s[seg - 1]) / len, 0.0, 1.0) : 0.0;
        put(i, h, line[seg - 1] + t * (line[seg] - line[seg - 1]));
      }
    }
  }
  // Normals of the grid surface itself (consistent with its faces), signed by the NURBS normals.
  std::vector<Point3> gn(g.points.size());
  double vote = 0.0;
  for (int i = 1; i + 1 < ni; ++i)
    for (int h = 0; h < nh; ++h) {
      const Point3 ti = g.at(i + 1, h) - g.at(i - 1, h);
      Point3 below = h > 0 ? g.at(i, h - 1) : g.at(i, 1);
      if (h == 0) below.y() = -below.y();
      const Point3 th = (h + 1 < nh ? g.at(i, h + 1) : g.at(i, h)) - below;
      Point3 n = th.cross(ti);
      if (n.norm() > 0) n.normalize();
      gn[static_cast<std::size_t>(i + ni * h)] = n;
      vote += n.dot(g.normals[static_cast<std::size_t>(i + ni * h)]);
    }
  for (int i = 1; i + 1 < ni; ++i)
    for (int h = 0; h < nh; ++h)
      g.normals[static_cast<std::size_t>(i + ni * h)] =
          vote < 0 ? -gn[static_cast<std::size_t>(i + ni * h)]
                   : gn[static_cast<std::size_t>(i + ni * h)];
  return g;
}

}  // namespace hullopt::grid::detail
