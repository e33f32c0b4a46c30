// Surface grid on the underwater hull. Stations between the two polar caps are x = const sections
// resampled by arc length; each cap (bulbous bow, stern bulb, aperture, transom) is the hull seen
// from ahead (behind): a grid in the frontal (y, z) plane, rays from the pole through the cap's
// boundary section, lifted exactly along x onto the hull (Newton on S_y = y, S_z = z), then evened
// out by 3D arc length. All points end on the NURBS.
#include "surface_grid.hpp"

#include "cap_map.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <tuple>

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

std::optional<HullProjector::Hit> HullProjector::project_local(const Point3& q,
                                                               const Hit& start) const {
  if (start.patch < 0) return std::nullopt;
  double u = start.u, v = start.v;
  (void)newton(q, start.patch, u, v);
  const auto& patch = hull_->patches[static_cast<std::size_t>(start.patch)];
  if (patch.trimmed() && !nurbs::inside_trim(trims_[static_cast<std::size_t>(start.patch)], {u, v}))
    return std::nullopt;
  return Hit{nurbs::point(patch.surface, u, v), normal(start.patch, u, v), start.patch, u, v};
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

namespace {

enum class NewtonStep { singular, moved, converged };

// One Newton step on the 2 x 2 system J (du, dv) = -f, J = [a b; c e] row by row, clamped to the
// patch's parameter box; `converged` once the step is negligible.
NewtonStep newton_step(const nurbs::Surface& s, const std::array<double, 4>& jac,
                       const std::array<double, 2>& f, double& u, double& v) {
  const auto [a, b, c, e] = jac;
  const double det = a * e - b * c;
  if (!(std::abs(det) > 1e-300)) return NewtonStep::singular;
  const double du = -(e * f[0] - b * f[1]) / det, dv = -(a * f[1] - c * f[0]) / det;
  const double nu = std::clamp(u + du, s.u_min(), s.u_max()),
               nv = std::clamp(v + dv, s.v_min(), s.v_max());
  const double step = std::abs(nu - u) + std::abs(nv - v);
  u = nu;
  v = nv;
  return step < 1e-15 * (1.0 + std::abs(u) + std::abs(v)) ? NewtonStep::converged
                                                          : NewtonStep::moved;
}

}  // namespace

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
    const auto step = newton_step(s, {a, b, c, e}, {f0, f1}, u, v);
    if (step == NewtonStep::singular) return false;
    if (step == NewtonStep::converged) break;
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

bool HullProjector::newton_lift(double y, double z, int patch, double& u, double& v) const {
  // The line {S_y = y, S_z = z}: unit rows pick the components exactly, so this is the plain
  // (S_y, S_z)(u, v) = (y, z) solve bit for bit.
  return newton_line(Point3::UnitY(), y, Point3::UnitZ(), z, patch, u, v);
}

bool HullProjector::newton_line(const Point3& r0, double c0, const Point3& r1, double c1, int patch,
                                double& u, double& v) const {
  // Solve (r0 · S, r1 · S)(u, v) = (c0, c1) (r0, r1 unit and independent); backtracking keeps |F|
  // decreasing where the hull is nearly parallel to the line (the 2 x 2 Jacobian is then close
  // to singular).
  const auto& s = hull_->patches[static_cast<std::size_t>(patch)].surface;
  const double tol = 1e-11 * std::max(1.0, hull_->lpp);
  auto residual = [&](double uu, double vv) {
    const Point3 p = nurbs::point(s, uu, vv);
    return std::hypot(r0.dot(p) - c0, r1.dot(p) - c1);
  };
  double f = residual(u, v);
  for (int it = 0; it < 60 && f > tol; ++it) {
    const auto d = nurbs::derivatives(s, u, v, 1);
    const double f0 = r0.dot(d.s) - c0, f1 = r1.dot(d.s) - c1;
    const double a = r0.dot(d.su), b = r0.dot(d.sv), c = r1.dot(d.su), e = r1.dot(d.sv);
    const double det = a * e - b * c;
    if (!(std::abs(det) > 1e-300)) return false;
    const double du = -(e * f0 - b * f1) / det, dv = -(a * f1 - c * f0) / det;
    bool moved = false;
    for (double lam = 1.0; lam > 1e-4; lam *= 0.5) {
      const double nu = std::clamp(u + lam * du, s.u_min(), s.u_max()),
                   nv = std::clamp(v + lam * dv, s.v_min(), s.v_max());
      const double fn = residual(nu, nv);
      if (fn < f) {
        u = nu, v = nv, f = fn, moved = true;
        break;
      }
    }
    if (!moved) break;
  }
  return f <= 1e3 * tol;
}

std::optional<HullProjector::Hit> HullProjector::hit_in_trim(int patch, double u, double v) const {
  const auto& p = hull_->patches[static_cast<std::size_t>(patch)];
  if (p.trimmed() && !nurbs::inside_trim(trims_[static_cast<std::size_t>(patch)], {u, v}))
    return std::nullopt;
  return Hit{nurbs::point(p.surface, u, v), normal(patch, u, v), patch, u, v};
}

std::optional<HullProjector::Hit> HullProjector::lift_line(const Point3& r0, double c0,
                                                           const Point3& r1, double c1,
                                                           const Point3& guess,
                                                           const Hit* start) const {
  auto accept = [&](int patch, double u, double v) { return hit_in_trim(patch, u, v); };
  const double reach = 0.02 * hull_->lpp;
  if (start && start->patch >= 0) {
    double u = start->u, v = start->v;
    if (newton_line(r0, c0, r1, c1, start->patch, u, v))
      if (auto h = accept(start->patch, u, v); h && std::abs(h->point.x() - guess.x()) < reach)
        return h;
  }
  std::optional<Hit> best;
  for (int idx : nearest_samples(guess)) {
    const Sample& smp = samples_[static_cast<std::size_t>(idx)];
    const auto& sf = hull_->patches[static_cast<std::size_t>(smp.patch)].surface;
    const double eu = 0.02 * (sf.u_max() - sf.u_min()), ev = 0.02 * (sf.v_max() - sf.v_min());
    double u = std::clamp(smp.u, sf.u_min() + eu, sf.u_max() - eu),
           v = std::clamp(smp.v, sf.v_min() + ev, sf.v_max() - ev);
    if (!newton_line(r0, c0, r1, c1, smp.patch, u, v)) continue;
    if (auto h = accept(smp.patch, u, v); h && std::abs(h->point.x() - guess.x()) < 2.5 * reach)
      if (!best || std::abs(h->point.x() - guess.x()) < std::abs(best->point.x() - guess.x()))
        best = h;
  }
  return best;
}

bool HullProjector::newton_plane(const Point3& q, const Point3& n, int patch, double& u,
                                 double& v) const {
  // As newton_constrained with one constraint, for any plane through the x axis: S · n = 0 and
  // (S - q) · t = 0, t the tangent of the curve hull ∩ plane.
  const auto& s = hull_->patches[static_cast<std::size_t>(patch)].surface;
  for (int it = 0; it < 60; ++it) {
    const auto d = nurbs::derivatives(s, u, v, 1);
    Point3 t = n.cross(d.su.cross(d.sv));
    if (t.norm() < 1e-300) return false;
    t.normalize();
    const double f0 = d.s.dot(n), f1 = (d.s - q).dot(t);
    const double a = d.su.dot(n), b = d.sv.dot(n), c = d.su.dot(t), e = d.sv.dot(t);
    const auto step = newton_step(s, {a, b, c, e}, {f0, f1}, u, v);
    if (step == NewtonStep::singular) return false;
    if (step == NewtonStep::converged) break;
  }
  const Point3 p = nurbs::point(s, u, v);
  return std::abs(p.dot(n)) < 1e-9 * std::max(1.0, hull_->lpp);
}

std::optional<HullProjector::Hit> HullProjector::project_plane(const Point3& q, const Point3& n,
                                                               double reach,
                                                               const Hit* start) const {
  auto solve = [&](int patch, double u, double v) -> std::optional<Hit> {
    (void)newton(q, patch, u, v);
    if (!newton_plane(q, n, patch, u, v)) return std::nullopt;
    const auto& p = hull_->patches[static_cast<std::size_t>(patch)];
    if (p.trimmed() && !nurbs::inside_trim(trims_[static_cast<std::size_t>(patch)], {u, v}))
      return std::nullopt;
    const Point3 pt = nurbs::point(p.surface, u, v);
    if ((pt - q).norm() > reach) return std::nullopt;
    return Hit{pt, normal(patch, u, v), patch, u, v};
  };
  if (start && start->patch >= 0)
    if (auto h = solve(start->patch, start->u, start->v)) return h;
  std::optional<Hit> best;
  const auto order = nearest_samples(q);
  for (std::size_t c = 0; c < order.size() && c < 5; ++c) {
    const Sample& smp = samples_[static_cast<std::size_t>(order[c])];
    auto h = solve(smp.patch, smp.u, smp.v);
    if (h && (!best || (h->point - q).norm() < (best->point - q).norm())) best = h;
  }
  return best;
}

std::optional<HullProjector::Hit> HullProjector::lift(double y, double z, double x_guess,
                                                      const Hit* start) const {
  auto accept = [&](int patch, double u, double v) { return hit_in_trim(patch, u, v); };
  const double reach = 0.02 * hull_->lpp;  // a warm start must stay on the same sheet
  if (start && start->patch >= 0) {
    double u = start->u, v = start->v;
    if (newton_lift(y, z, start->patch, u, v))
      if (auto h = accept(start->patch, u, v); h && std::abs(h->point.x() - x_guess) < reach)
        return h;
  }
  std::optional<Hit> best;
  for (int idx : nearest_samples({x_guess, y, z})) {
    const Sample& smp = samples_[static_cast<std::size_t>(idx)];
    // Start off the patch edges: a hull end edge is often a degenerate parameter line (dS/du = 0
    // on the stern profile of the generated hulls), where the 2 x 2 Jacobian is singular.
    const auto& sf = hull_->patches[static_cast<std::size_t>(smp.patch)].surface;
    const double eu = 0.02 * (sf.u_max() - sf.u_min()), ev = 0.02 * (sf.v_max() - sf.v_min());
    double u = std::clamp(smp.u, sf.u_min() + eu, sf.u_max() - eu),
           v = std::clamp(smp.v, sf.v_min() + ev, sf.v_max() - ev);
    if (!newton_lift(y, z, smp.patch, u, v)) continue;
    // A patch running the whole length (KVLCC2) has the same (y, z) at the other end of the
    // ship: only a solution near the estimate is this cap's point.
    if (auto h = accept(smp.patch, u, v); h && std::abs(h->point.x() - x_guess) < 2.5 * reach)
      if (!best || std::abs(h->point.x() - x_guess) < std::abs(best->point.x() - x_guess)) best = h;
  }
  return best;
}

namespace {

// Largest weight of a neighbour in the cap smoothing (3D over frontal distance): bounds the pull
// of the steep spots (a blunt boss end) on their neighbours.
constexpr double kMaxFrontalStretch = 20.0;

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

}  // namespace

namespace {

// Distance from q to the segment ab.
double segment_distance(const Point2& q, const Point2& a, const Point2& b) {
  const Point2 ab = b - a;
  const double l2 = ab.squaredNorm();
  const double t = l2 > 0 ? std::clamp((q - a).dot(ab) / l2, 0.0, 1.0) : 0.0;
  return (q - (a + t * ab)).norm();
}

// Distance from q to the polyline.
double polyline_distance(const Point2& q, const Polyline2& pl) {
  double d = std::numeric_limits<double>::infinity();
  for (std::size_t k = 1; k < pl.size(); ++k)
    d = std::min(d, segment_distance(q, pl[k - 1], pl[k]));
  if (pl.size() == 1) d = (q - pl.front()).norm();
  return d;
}

}  // namespace

Chain chain_pieces(std::vector<Polyline2> pieces, double tol) {
  Chain c;
  // Trimmed multi-patch files (KVLCC2, KCS) give pieces that overlap or repeat where two faces
  // share a seam region: a piece lying within tol of another, longer piece adds nothing.
  std::sort(pieces.begin(), pieces.end(), [](const Polyline2& a, const Polyline2& b) {
    auto len = [](const Polyline2& p) {
      double l = 0;
      for (std::size_t k = 1; k < p.size(); ++k) l += (p[k] - p[k - 1]).norm();
      return l;
    };
    return len(a) > len(b);
  });
  {
    std::vector<Polyline2> kept;
    for (auto& pl : pieces) {
      bool covered = false;
      for (const auto& k : kept) {
        covered = std::all_of(pl.begin(), pl.end(),
                              [&](const Point2& q) { return polyline_distance(q, k) <= tol; });
        if (covered) break;
      }
      if (!covered) kept.push_back(std::move(pl));
    }
    pieces = std::move(kept);
  }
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
    Polyline2 piece = pieces[next];
    if (nrev) std::reverse(piece.begin(), piece.end());
    // A piece that overlaps the chain's end by more than tol without lying within tol of it
    // (KVLCC2's flat bottom running on under the bilge patch, which meets it tangentially) is
    // joined at its point nearest the chain's end: from its end the chain would double back
    // (a 28 mm zigzag at x 1.35 m, folding the wall quads of that station).
    if (dmin > tol) {
      std::size_t cut = 0;
      double dcut = dmin;
      Point2 at = piece.front();
      for (std::size_t k = 1; k < piece.size(); ++k) {
        const Point2 ab = piece[k] - piece[k - 1];
        const double l2 = ab.squaredNorm();
        const double t =
            l2 > 0 ? std::clamp((out.back() - piece[k - 1]).dot(ab) / l2, 0.0, 1.0) : 0;
        const Point2 q = piece[k - 1] + t * ab;
        if (const double d = (q - out.back()).norm(); d < dcut) dcut = d, cut = k, at = q;
      }
      if (cut > 0 && dcut < 0.5 * dmin) {
        piece.erase(piece.begin(), piece.begin() + static_cast<long>(cut));
        piece.insert(piece.begin(), at);
        dmin = dcut;
      }
    }
    // Overlap: the head of the next piece running back over the chain is dropped, so the joined
    // curve never doubles back (the resampling would put girth points on both strands).
    std::size_t first = 0;
    const Polyline2 tail(out.size() > 64 ? out.end() - 64 : out.begin(), out.end());
    while (first + 1 < piece.size() && polyline_distance(piece[first], tail) <= tol) ++first;
    c.max_gap = std::max(c.max_gap, first > 0 ? 0.0 : dmin);  // an overlap is no gap
    out.insert(out.end(), piece.begin() + static_cast<long>(first), piece.end());
    used[next] = 1;
  }
  std::reverse(out.begin(), out.end());
  // A flat bottom that stops short of the centreplane (a keel plate missing from the trimmed
  // faces, KVLCC2 and KCS aft of midship): closed horizontally when the keel end is the lowest
  // point of the section, its last segment runs flat and the gap is small.
  if (out.size() >= 2 && out.front().x() >= tol) {
    double zmin = std::numeric_limits<double>::infinity();
    for (const auto& q : out) zmin = std::min(zmin, q.y());
    const Point2 a = out[0], b = out[1];
    const bool flat = std::abs(a.y() - b.y()) <= 0.2 * std::abs(a.x() - b.x()) + 1e-12;
    if (a.y() <= zmin + tol && flat && a.x() <= 20.0 * tol) {
      out.insert(out.begin(), Point2(0.0, a.y()));
      c.keel_closed = a.x();
    }
  }
  c.ok = out.size() >= 2 && out.front().x() < tol && std::abs(out.back().y()) < tol;
  c.points = std::move(out);
  return c;
}

namespace {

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
  double length = 0.0;  // pole to boundary station (Lpp)
};

}  // namespace

namespace {
// A cap quad's corner is poor below this: the sine of the corner angle in 3D, signed by the
// grid's own normal (1 for a right angle, 0 for a straight corner, < 0 for a reflex one). The
// untangling starts only where a corner is reflex (no cap of the generated parents at any
// level, nor of the 36 designs of the box; KVLCC2's coarse stern bulb: 4 reflex, 8 poor, down
// to -0.17) and then runs until no corner is poor.
constexpr double kMinCapCorner = 0.15;
constexpr int kUntangleSweeps = 60;
// Sweeps of the surface-ray cap's stations along their rays.
constexpr int kRaySlideSweeps = 40;
// Image Laplace sweeps of a transom stern's perspective cap (checked every 5).
constexpr int kTransomImageSweeps = 40;
// Girth rows of a stern cap ring that follow its keel point when the keel row is evened by arc
// length. KCS medium with 2, 3, 4, 5, 6, 8 rows: 44, 22, 14, 0, 52, 70 non-positive cells
// (docs/grid.md, "Stern keel row by arc length"): the one value that works here, not a rule.
constexpr int kSternRingRows = 5;
// The harmonic caps: sub-quads per cap quad side of the mapped mesh, and passes.
constexpr int kHarmonicCapSubdivisions = 4;
constexpr int kHarmonicCapPasses = 2;
// Share of each ring's girth points moved from the radii to even girth fractions, in the order
// tried.
constexpr std::array<double, 3> kHarmonicGirthBlends{1.0, 0.5, 0.0};
}  // namespace

// The middle stations need not be filled yet (one-sided normals at the cap boundary stations).
CapTangle tangled_cap_quads(const SurfaceGrid& g, std::vector<char>* mark, int caps) {
  const int ni = g.ni, nh = g.nh;
  // The grid's own normal at a point (central differences, keel mirrored): the NURBS normals of
  // a shipyard file need not agree in sign between its patches.
  auto normal = [&](int i, int h) {
    // One-sided at the cap boundary stations (the middle stations are not there yet).
    const int ip = i == g.bow_cap ? i : std::min(i + 1, ni - 1),
              im = i == ni - 1 - g.stern_cap ? i : std::max(i - 1, 0);
    const Point3 ti = g.at(ip, h) - g.at(im, h);
    Point3 below = h > 0 ? g.at(i, h - 1) : g.at(i, 1);
    if (h == 0) below.y() = -below.y();
    const Point3 n = ((h + 1 < nh ? g.at(i, h + 1) : g.at(i, h)) - below).cross(ti);
    return n.norm() > 0 ? Point3(n.normalized()) : n;
  };
  auto corner = [&](int i, int h, int ia, int ha, int ib, int hb) {
    const Point3 p = g.at(i, h);
    const Point3 a = g.at(ia, ha) - p, b = g.at(ib, hb) - p;
    if (a.norm() <= 0 || b.norm() <= 0) return 0.0;
    return a.normalized().cross(b.normalized()).dot(normal(i, h));
  };
  auto quad_min = [&](int i, int h, double sign) {
    return std::min({sign * corner(i, h, i + 1, h, i, h + 1),
                     sign * corner(i + 1, h, i + 1, h + 1, i, h),
                     sign * corner(i + 1, h + 1, i, h + 1, i + 1, h),
                     sign * corner(i, h + 1, i, h, i + 1, h + 1)});
  };
  std::vector<int> rows;
  if (caps & 1)
    for (int i = 1; i + 1 <= g.bow_cap; ++i) rows.push_back(i);
  if (caps & 2)
    for (int i = ni - 1 - g.stern_cap; i + 2 < ni; ++i) rows.push_back(i);
  // With the grid's own normal (d/dh x d/di) a valid corner is negative.
  const double sign = -1.0;
  CapTangle n;
  for (int i : rows)
    for (int h = 0; h + 1 < nh; ++h)
      if (const double q = quad_min(i, h, sign); q < kMinCapCorner) {
        if (q < 0.0) ++n.reflex;
        ++n.poor;
        if (mark)  // its corners and one ring around them
          for (int di = -1; di <= 2; ++di)
            for (int dh = -1; dh <= 2; ++dh)
              if (i + di >= 0 && i + di < ni && h + dh >= 0 && h + dh < nh)
                (*mark)[static_cast<std::size_t>(i + di + ni * (h + dh))] = 1;
      }
  return n;
}

SurfaceGrid make_surface_grid(const nurbs::HullSurface& hull, const HullProjector& projector,
                              int ni, int nh, std::optional<double> x_cluster, int cap_sweeps,
                              bool untangle_caps, const std::optional<CapLayout>& layout,
                              CapRays cap_rays, bool perspective_caps, bool stern_keel_by_arc,
                              bool transom_keel_by_arc, bool harmonic_caps,
                              CapRings harmonic_rings) {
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
    std::vector<double> lengths = bow ? std::vector<double>{0.02, 0.03, 0.015, 0.045, 0.06, 0.08}
                                      : std::vector<double>{0.05, 0.065, 0.04, 0.08, 0.1, 0.12};
    // A prescribed length (a study's reference hull's) is tried first, and only once.
    if (const double given = !layout ? 0.0
                             : bow   ? layout->bow_length
                                     : layout->stern_length;
        given > 0) {
      std::erase(lengths, given);
      lengths.insert(lengths.begin(), given);
    }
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
      cap.length = len;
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
  if (layout && layout->bow_cells > 0) nb = std::max(3, layout->bow_cells);
  if (layout && layout->stern_cells > 0) na = std::max(3, layout->stern_cells);
  const int nm = cells - nb - na;  // middle cells
  if (nm < 2)
    throw GridError("too few stations along the ship for the caps (" + std::to_string(cells) +
                    " cells, caps " + std::to_string(nb) + " + " + std::to_string(na) +
                    "); use more cells");

  SurfaceGrid g;
  g.ni = ni;
  g.nh = nh;
  g.bow_cap = nb;
  g.stern_cap = na;
  g.x_bow_cap = bow.x_boundary;
  g.x_stern_cap = stern.x_boundary;
  g.layout = {nb, na, bow.length, stern.length};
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
  // A point of an x-section: its projection must stay in the section plane. On a flat keel
  // (KVLCC2) the closest point of the keel curve drifts along it, or the keel plate is missing
  // from the trimmed faces: the section point itself is kept there.
  auto put_section = [&](int i, int h, const Point3& q) {
    put(i, h, q);
    Point3& p = g.points[static_cast<std::size_t>(i + ni * h)];
    if (std::abs(p.x() - q.x()) > 1e-4 * L || (p - q).norm() > tol || (h == 0 && p.y() != 0.0) ||
        (h == nh - 1 && p.z() != 0.0)) {
      p = q;
      if (h == 0) p.y() = 0.0;  // the chain ends within tol of the planes: make them exact
      if (h == nh - 1) p.z() = 0.0;
    }
  };

  // Cap points are held by their frontal coordinates (y, z) and lifted along x onto the hull: a
  // cap is a graph over its frontal projection (checked by the nesting test above), so a valid
  // frontal grid gives a valid surface grid, and a point off the centreplane (y > 0) can never
  // land on the profile edge the way a closest-point projection lets it.
  std::vector<Point2> front(g.points.size(), Point2::Zero());
  std::vector<HullProjector::Hit> hits(g.points.size());
  // A cap's view: frontal (along x, the default) or central from an inner point C = (xc, 0, zc)
  // beyond the cap boundary (perspective caps, only for a cap the frontal view leaves tangled).
  // The central image (a, b) = (d0 y / d, zc + d0 (z - zc) / d), d = sdir (xc - x) the depth
  // from C and d0 that of the boundary station, so the boundary section is its own image.
  // waterline: for a cap whose waterline ends at a transom (a finite half-breadth at the
  // pole, KVLCC2's stern), the 3D waterline from the pole along the transom's top edge and
  // forward to the boundary station; empty otherwise.
  struct View {
    bool central = false;
    double xc = 0.0, zc = 0.0, d0 = 1.0, sdir = 1.0;
    std::vector<Point3> waterline;
  };
  std::array<View, 2> views{};
  auto view_of = [&](int i) -> const View& { return views[i <= nb ? 0 : 1]; };
  auto image = [](const View& v, const Point3& p) {
    if (!v.central) return Point2(p.y(), p.z());
    const double d = v.sdir * (v.xc - p.x());
    return Point2(v.d0 * p.y() / d, v.zc + v.d0 * (p.z() - v.zc) / d);
  };
  // The point of the ray from C through image f at x, and the hull on that ray nearest to it.
  auto ray_guess = [](const View& v, const Point2& f, double x) {
    const double d = v.sdir * (v.xc - x);
    return Point3(x, f.x() * d / v.d0, v.zc + (f.y() - v.zc) * d / v.d0);
  };
  auto ray_lift = [&](const View& v, const Point2& f, const Point3& guess,
                      const HullProjector::Hit* start) {
    Point3 r0(f.x() * v.sdir, v.d0, 0.0), r1((f.y() - v.zc) * v.sdir, 0.0, v.d0);
    const double c0 = f.x() * v.sdir * v.xc, c1 = v.d0 * v.zc + (f.y() - v.zc) * v.sdir * v.xc;
    const double n0 = r0.norm(), n1 = r1.norm();
    return projector.lift_line(r0 / n0, c0 / n0, r1 / n1, c1 / n1, guess, start);
  };
  // Central lift of image f: the hull on the ray from C (a waterline point: on z = 0 at the x
  // its b gives); frontal lifts below.
  auto put_central = [&](int i, int h, Point2 f, double x_guess) {
    const View& v = view_of(i);
    const std::size_t n = static_cast<std::size_t>(i + ni * h);
    const HullProjector::Hit* start = hits[n].patch >= 0 ? &hits[n] : nullptr;
    if (h == 0) f.x() = 0.0;
    std::optional<HullProjector::Hit> hit;
    Point3 guess;
    if (h == nh - 1) {
      const double d = -v.zc * v.d0 / std::max(f.y() - v.zc, 1e-9 * L);
      const double x = v.xc - v.sdir * d;
      if (!v.waterline.empty()) {
        // A transom's top edge lies at one depth from C, so its image is a segment at one b:
        // the waterline point whose image is f (x from b, y from a), on the waterline.
        guess = {x, std::max(f.x() * d / v.d0, 0.0), 0.0};
        hit = projector.project_constrained(guess, false, true);
      } else {
        guess = {x, std::max(g.at(i, h).y(), 0.0), 0.0};
        hit = projector.lift_line({1, 0, 0}, x, {0, 0, 1}, 0.0, guess, start);
      }
    } else {
      guess = ray_guess(v, f, x_guess);
      hit = ray_lift(v, f, guess, start);
    }
    if (!hit) {
      put(i, h, guess);
    } else {
      if (h == 0) hit->point.y() = 0.0;
      if (h == nh - 1) hit->point.z() = 0.0;
      hits[n] = *hit;
      set(i, h, *hit);
    }
    front[n] = h == nh - 1 || !hit ? image(v, g.points[n]) : f;
  };
  auto put_front = [&](int i, int h, Point2 f, double x_guess) {
    if (view_of(i).central) return put_central(i, h, f, x_guess);
    const std::size_t n = static_cast<std::size_t>(i + ni * h);
    if (h == 0) f.x() = 0.0;
    if (h == nh - 1) f.y() = 0.0;
    front[n] = f;
    auto hit = projector.lift(f.x(), f.y(), x_guess, hits[n].patch >= 0 ? &hits[n] : nullptr);
    if (!hit) {  // no exact lift (degenerate spot): closest point, constrained on the planes
      put(i, h, {x_guess, f.x(), f.y()});
      return;
    }
    if (h == 0) hit->point.y() = 0.0;  // within 1e-8 Lpp already: make the mirror plane exact
    if (h == nh - 1) hit->point.z() = 0.0;
    hits[n] = *hit;
    set(i, h, *hit);
  };

  // Transom stern (a central view whose waterline ends at a transom: KVLCC2's stern). Seen from
  // C the transom is seen face on and the counter under it at a glancing angle, so rings at
  // equal image fractions lie 3 cm from the pole on the transom but up to 11 cm on the counter
  // (ring 2 of 17 at medium size), and the cells between ring 2 on the counter and ring 1 on
  // the transom fold off the wall (48 cells, i 78, k 5-26). The first rings q < m (m = n / 4)
  // are put along each image ray at 3D arc lengths t(q) = delta q + (A - delta m) (q / m)^2 from
  // the pole: delta the waterline's ring spacing (rings next to the pole at a common distance
  // from it), A the arc length to ring m (which stays). The keel row by its arc along the
  // profile through its own points (a lift along the centreplane ray does not converge there).
  auto pole_rings_by_distance = [&](const Cap& cap, int n) {
    const View& v = views[1];
    const int m = n / 4;
    if (m < 2) return;
    const int im = ni - 1 - m;
    double total = 0.0;
    for (std::size_t k = 1; k < v.waterline.size(); ++k)
      total += (v.waterline[k] - v.waterline[k - 1]).norm();
    const double delta = total / n;
    // The arc length at ring q of a line of length A.
    auto target = [&](int q, double A) {
      const double sq = static_cast<double>(q) / m;
      return std::clamp(delta * q + (A - delta * m) * sq * sq, 0.0, A);
    };
    // The fraction a along segment seg - 1 .. seg of a polyline with arc lengths arc at t.
    auto locate = [](const std::vector<double>& arc, double t) {
      std::size_t seg = 1;
      while (seg + 1 < arc.size() && arc[seg] < t) ++seg;
      const double len = arc[seg] - arc[seg - 1];
      return std::pair{seg, len > 0 ? std::clamp((t - arc[seg - 1]) / len, 0.0, 1.0) : 0.0};
    };
    const Point2 p0 = image(v, cap.pole);
    {  // keel row: along the profile through the keel points of rings 0 .. m
      std::vector<Point3> kp;
      std::vector<double> ka;
      for (int q = 0; q <= m; ++q) {
        kp.push_back(g.at(ni - 1 - q, 0));
        ka.push_back(q == 0 ? 0.0 : ka.back() + (kp.back() - kp[kp.size() - 2]).norm());
      }
      std::vector<HullProjector::Hit> keel;
      double prev = 0.0;
      for (int q = 1; q < m; ++q) {
        prev = std::max(prev, target(q, ka.back()));
        const auto [seg, a] = locate(ka, prev);
        const Point3 pt = kp[seg - 1] + a * (kp[seg] - kp[seg - 1]);
        HullProjector::Hit hk = projector.project_constrained(pt, true, false);
        hk.point.y() = 0.0;
        if ((hk.point - pt).norm() > tol) hk.point = pt;
        keel.push_back(hk);
      }
      for (int q = 1; q < m; ++q) {
        const std::size_t id = static_cast<std::size_t>(ni - 1 - q);
        hits[id] = keel[static_cast<std::size_t>(q - 1)];
        set(ni - 1 - q, 0, hits[id]);
        front[id] = image(v, hits[id].point);
      }
    }
    // Girth rays (the waterline row is laid out by arc length already): sampled at 48 image
    // points from the pole to ring m, each lifted from the previous.
    const int samples = 48;
    for (int h = 1; h + 1 < nh; ++h) {
      const Point2 fm = front[static_cast<std::size_t>(im + ni * h)];
      const double xm = g.at(im, h).x();
      std::vector<Point2> fs{p0};
      std::vector<Point3> ps{cap.pole};
      std::vector<double> arc{0.0};
      std::optional<HullProjector::Hit> last;
      for (int k = 1; k <= samples; ++k) {
        const double t = static_cast<double>(k) / samples;
        const Point2 f = p0 + t * (fm - p0);
        last = ray_lift(v, f, ray_guess(v, f, cap.pole.x() + t * (xm - cap.pole.x())),
                        last ? &*last : nullptr);
        if (!last) break;
        arc.push_back(arc.back() + (last->point - ps.back()).norm());
        ps.push_back(last->point);
        fs.push_back(f);
      }
      if (!last) continue;  // the ray keeps its image-fraction rings
      double prev = 0.0;
      for (int q = 1; q < m; ++q) {
        prev = std::max(prev, target(q, arc.back()));
        const auto [seg, a] = locate(arc, prev);
        put_central(ni - 1 - q, h, fs[seg - 1] + a * (fs[seg] - fs[seg - 1]),
                    ps[seg - 1].x() + a * (ps[seg].x() - ps[seg - 1].x()));
      }
    }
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
          front[static_cast<std::size_t>(i + ni * h)] = image(views[is_bow ? 0 : 1], cap.pole);
        }
        continue;
      }
      const double s = static_cast<double>(q) / n;
      const View& v = views[is_bow ? 0 : 1];
      for (int h = 0; h < nh; ++h) {
        if (v.central && q < n) {
          // Image rays from the pole's image, bent (quadratically in h) onto the waterline's
          // image: a straight image ray is the image of a 3D chord, outside a hollow waterline.
          const Point2 p0 = image(v, cap.pole);
          const int ip = is_bow ? q - 1 : ni - q;  // the previous ring seeds the lift
          if (h == 0 && !v.waterline.empty()) {
            // Transom: the ring's waterline point at its fraction of the waterline's 3D arc
            // length (by depth alone every ring's would lie forward of the transom corner).
            const auto& wl = v.waterline;
            double total = 0.0;
            for (std::size_t k = 1; k < wl.size(); ++k) total += (wl[k] - wl[k - 1]).norm();
            double left = s * total;
            Point3 w = wl.back();
            for (std::size_t k = 1; k < wl.size(); ++k) {
              const double len = (wl[k] - wl[k - 1]).norm();
              if (left <= len) {
                w = wl[k - 1] + (len > 0 ? left / len : 0.0) * (wl[k] - wl[k - 1]);
                break;
              }
              left -= len;
            }
            put_central(i, nh - 1, image(v, w), w.x());
          } else if (h == 0) {
            put_central(i, nh - 1, p0 + s * (cap.boundary.back() - p0), g.at(ip, nh - 1).x());
          }
          const Point2 shift = front[static_cast<std::size_t>(i + ni * (nh - 1))] -
                               (p0 + s * (cap.boundary.back() - p0));
          const double w = std::pow(static_cast<double>(h) / (nh - 1), 2);
          // Stern: the keel point is lifted last, seeded by its ring's first girth point, so
          // that it lands on the same sheet (KCS: the sternpost, the ray's first crossing from
          // C) and not on the counter above the aperture, which the pole's seed picks: a keel
          // point 8 mm from the pole next to girth points 0.3 m away, whose wall cells are flat.
          const bool keel_last = !is_bow;
          if (h < nh - 1 && !(keel_last && h == 0))
            put_central(i, h, p0 + s * (cap.boundary[static_cast<std::size_t>(h)] - p0) + w * shift,
                        g.at(ip, h).x());
          if (keel_last && h == nh - 1)
            put_central(i, 0, p0 + s * (cap.boundary[0] - p0), g.at(i, 1).x());
          continue;
        }
        const Point2 yz = s * cap.boundary[static_cast<std::size_t>(h)];
        if (q == n) {  // the boundary station is the x-section itself
          put_section(i, h, {cap.x_boundary, yz.x(), yz.y()});
          front[static_cast<std::size_t>(i + ni * h)] = yz;
          continue;
        }
        // First cap section (from the pole end) that contains the point: bisection (nested);
        // it only seeds the exact lift.
        std::size_t lo = 0, hi = cap.xs.size() - 1;
        const Point2 probe(std::max(yz.x(), 1e-7 * L), std::min(yz.y(), -1e-7 * L));
        while (hi - lo > 1) {
          const std::size_t mid = (lo + hi) / 2;
          (inside(cap.pieces[mid], probe) ? hi : lo) = mid;
        }
        put_front(i, h, yz, 0.5 * (cap.xs[lo] + cap.xs[hi]));
      }
    }
    // Stern keel row: a keel point that repeats its pole-side neighbour (both lifts converged
    // to a corner of the profile, KCS medium's skeg foot) is put half way to its other
    // neighbour, on the profile (constrained projection), so no keel edge has zero length.
    if (!is_bow && views[1].central)
      for (int q = 1; q < n; ++q) {
        const int i = ni - 1 - q;
        if ((g.at(i, 0) - g.at(i + 1, 0)).norm() >= 1e-3 * L) continue;
        const Point3 mid = 0.5 * (g.at(i, 0) + g.at(i - 1, 0));
        HullProjector::Hit hk = projector.project_constrained(mid, true, false);
        hk.point.y() = 0.0;
        if ((hk.point - mid).norm() > tol) continue;
        hits[static_cast<std::size_t>(i)] = hk;
        set(i, 0, hk);
        front[static_cast<std::size_t>(i)] = image(views[1], hk.point);
      }
    if (!is_bow && views[1].central && !views[1].waterline.empty()) pole_rings_by_distance(cap, n);
  };
  fill_cap(bow, true);
  fill_cap(stern, false);

  // Smoothing of the cap stations in their frontal coordinates: a Laplace average whose
  // neighbour weights are the ratio of 3D to frontal distance, so that 3D spacing is evened out
  // where the hull is nearly parallel to x (stern bulb, counter, forefoot) while every point
  // stays a convex combination of its neighbours in the frontal plane (no folding, no point
  // onto the profile edge). The boundary station (an x-section) and the pole stay fixed.
  auto cap_rows = [&](int pass) {
    return pass == 0 ? std::pair{1, nb - 1} : std::pair{ni - na, ni - 2};
  };
  int active = 3;  // caps smoothed (1 bow, 2 stern): one cap alone when it is laid out again
  const double tiny = 1e-12 * L;
  auto laplace = [&](int sweeps) {
    for (int sweep = 0; sweep < sweeps; ++sweep)
      for (int pass = 0; pass < 2; ++pass) {
        if (!(active & (1 << pass))) continue;
        const auto [i0, i1] = cap_rows(pass);
        for (int i = i0; i <= i1; ++i)
          for (int h = 0; h < nh; ++h) {
            const Point3 p = g.at(i, h);
            const Point2 f = front[static_cast<std::size_t>(i + ni * h)];
            Point2 sum = Point2::Zero();
            double wsum = 0.0;
            auto add = [&](const Point3& pn, const Point2& fn) {
              const double w = std::clamp((pn - p).norm() / std::max((fn - f).norm(), tiny), 1.0,
                                          kMaxFrontalStretch);
              sum += w * fn;
              wsum += w;
            };
            auto neighbour = [&](int ii, int hh) {
              add(g.at(ii, hh), front[static_cast<std::size_t>(ii + ni * hh)]);
            };
            neighbour(i - 1, h);
            neighbour(i + 1, h);
            if (h + 1 < nh) {
              neighbour(i, h + 1);
              if (h > 0) {
                neighbour(i, h - 1);
              } else {  // keel: the port mirror of the first girth point
                Point3 pm = g.at(i, 1);
                Point2 fm = front[static_cast<std::size_t>(i + ni)];
                pm.y() = -pm.y();
                fm.x() = -fm.x();
                add(pm, fm);
              }
            }
            put_front(i, h, f + 0.5 * (sum / wsum - f), p.x());
          }
      }
  };
  // Equal 3D arc length along a grid line of the cap (ends fixed), interpolated in the frontal
  // coordinates and lifted.
  auto even_out = [&](const std::vector<std::pair<int, int>>& ids) {
    const std::size_t n = ids.size();
    std::vector<Point3> line(n);
    std::vector<Point2> fl(n);
    std::vector<double> s(n, 0.0);
    for (std::size_t k = 0; k < n; ++k) {
      line[k] = g.at(ids[k].first, ids[k].second);
      fl[k] = front[static_cast<std::size_t>(ids[k].first + ni * ids[k].second)];
      if (k > 0) s[k] = s[k - 1] + (line[k] - line[k - 1]).norm();
    }
    std::size_t seg = 1;
    for (std::size_t k = 1; k + 1 < n; ++k) {
      const double target = s.back() * static_cast<double>(k) / static_cast<double>(n - 1);
      while (seg + 1 < n && s[seg] < target) ++seg;
      const double len = s[seg] - s[seg - 1];
      const double t = len > 0 ? std::clamp((target - s[seg - 1]) / len, 0.0, 1.0) : 0.0;
      put_front(ids[k].first, ids[k].second, fl[seg - 1] + t * (fl[seg] - fl[seg - 1]),
                line[seg - 1].x() + t * (line[seg].x() - line[seg - 1].x()));
    }
  };
  // Girths (keeps girth expansion ratios low) and rays: a ray is a straight line from the pole
  // in the frontal plane, so evening it out keeps it straight and the frontal quads valid.
  auto even_girths = [&] {
    for (int pass = 0; pass < 2; ++pass) {
      if (!(active & (1 << pass))) continue;
      const auto [i0, i1] = cap_rows(pass);
      for (int i = i0; i <= i1; ++i) {
        std::vector<std::pair<int, int>> ids;
        for (int h = 0; h < nh; ++h) ids.emplace_back(i, h);
        even_out(ids);
      }
    }
  };
  auto even_rays = [&] {
    for (int pass = 0; pass < 2; ++pass)
      for (int h = 0; h < nh && (active & (1 << pass)); ++h) {
        std::vector<std::pair<int, int>> ids;
        if (pass == 0)
          for (int i = 0; i <= nb; ++i) ids.emplace_back(i, h);
        else
          for (int i = ni - 1; i >= ni - 1 - na; --i) ids.emplace_back(i, h);
        even_out(ids);
      }
  };
  // Untangling: a frontal grid seen on a surface nearly parallel to x (KVLCC2's stern bulb top
  // and aperture under a deep, narrow skeg section, where rays from the pole and the girths run
  // nearly parallel in the frontal plane) can lift into quads with a corner near 180 degrees or
  // reflex in 3D, and no marching direction gives the wall cells on them a positive volume.
  // Only there (the generated hulls have none), the corners of such quads and one ring around
  // them get surface Laplace sweeps in 3D, re-projected by Newton on the point's own patch (a
  // lift along x turns a small frontal step into a large x step on such a surface, and a global
  // closest point jumps across the aperture). Keel and waterline rows stay.
  auto untangle = [&]() -> bool {
    std::vector<char> mark(g.points.size(), 0);
    const auto points0 = g.points, normals0 = g.normals;
    const auto hits0 = hits;
    const auto front0 = front;
    for (int sweep = 0; sweep <= kUntangleSweeps; ++sweep) {
      std::fill(mark.begin(), mark.end(), 0);
      const CapTangle t = tangled_cap_quads(g, &mark, active);
      // Started only by a reflex corner; then on until no corner is poor. Kept only when no
      // corner is left reflex (KCS's bow cap and KVLCC2's at medium size are not cured this
      // way and stay as they were).
      if ((sweep == 0 && t.reflex == 0) || t.poor == 0) return true;
      if (sweep == kUntangleSweeps) {
        if (t.reflex == 0) return true;
        g.points = points0, g.normals = normals0, hits = hits0, front = front0;
        return false;
      }
      for (int pass = 0; pass < 2; ++pass) {
        if (!(active & (1 << pass))) continue;
        const auto [i0, i1] = cap_rows(pass);
        for (int i = i0; i <= i1; ++i)
          for (int h = 1; h + 1 < nh; ++h) {
            const std::size_t n = static_cast<std::size_t>(i + ni * h);
            if (!mark[n] || hits[n].patch < 0) continue;
            const Point3 p = g.points[n];
            const Point3 avg =
                0.25 * (g.at(i - 1, h) + g.at(i + 1, h) + g.at(i, h - 1) + g.at(i, h + 1));
            const auto hit = projector.project_local(p + 0.5 * (avg - p), hits[n]);
            if (!hit || !(hit->point.y() > 0.0) || hit->point.z() > 0.0) continue;
            hits[n] = *hit;
            set(i, h, *hit);
            front[n] = image(view_of(i), hit->point);
          }
      }
    }
    return true;
  };
  // Rays and girths evened out in turn (3D arc length), then the weighted Laplace and the girths
  // once more.
  auto even_caps = [&] {
    for (int round = 0; round < 3; ++round) {
      even_rays();
      even_girths();
    }
    laplace(cap_sweeps);
    even_girths();
  };
  even_caps();
  // Surface rays (CapRays; meant for a cap that the frontal lift leaves with reflex quads after
  // the untangling: KCS's bow, where the bulb lies ahead of and below the pole, so that the profile
  // x(z) is double-valued and no (y, z) grid lifted along x is one-to-one). Each ray is traced on
  // the hull in the half-plane through the x axis and its boundary point (the frontal ray
  // itself), from the pole to the boundary station, and the cap stations are put at equal
  // fractions of its 3D arc length instead of its frontal radius. Rays lie in distinct
  // half-planes and each is parametrised monotonically, so the cap cannot fold over itself.
  auto surface_rays = [&](const Cap& cap, bool is_bow) -> bool {
    const int n = is_bow ? nb : na;
    const int ib = is_bow ? nb : ni - 1 - na;
    const double ds = 5e-4 * L;  // tracing step
    // Ray h: the half-plane through the x axis and its boundary point (direction er in (y, z),
    // normal pn). The keel and waterline rays lie on the centreplane and the waterplane: the
    // constrained projections of those rows first (tolerant of a trim edge on the profile).
    auto direction = [&](int h) {
      return Point3(Point3(0.0, g.at(ib, h).y(), g.at(ib, h).z()).normalized());
    };
    auto trace = [&](int h, const Point3& q,
                     const HullProjector::Hit& near) -> std::optional<HullProjector::Hit> {
      const Point3 er = direction(h), pn(0.0, -er.z(), er.y());
      std::optional<HullProjector::Hit> hit;
      if (h == 0 || h == nh - 1) {
        hit = projector.project_constrained(q, h == 0, h == nh - 1);
        if ((hit->point - q).norm() > 3.0 * ds) hit.reset();
      }
      if (!hit) hit = projector.project_plane(q, pn, 3.0 * ds, &near);
      if (hit && h == 0) hit->point.y() = 0.0;
      if (hit && h == nh - 1) hit->point.z() = 0.0;
      return hit;
    };
    std::vector<std::vector<HullProjector::Hit>> rows(static_cast<std::size_t>(nh)),
        rays_h(static_cast<std::size_t>(nh));
    std::vector<std::vector<double>> arcs(static_cast<std::size_t>(nh)), ts(arcs.size());
    std::vector<char> gaps(arcs.size(), 0);
    for (int h = 0; h < nh; ++h) {
      const Point3 b = g.at(ib, h), er = direction(h), pn(0.0, -er.z(), er.y());
      const auto first = trace(h, cap.pole, HullProjector::Hit{});
      // The pole itself (its hit only seeds the next Newton solve).
      std::vector<HullProjector::Hit> ray{first ? *first : projector.project(cap.pole)};
      ray.front().point = cap.pole;
      Point3 dir = er;  // outward from the axis
      bool ended = false, gap = false;
      for (int step = 0; step < 8000 && !ended; ++step) {
        const auto& last = ray.back();
        Point3 t = pn.cross(last.normal);
        if (t.norm() > 0.3) {
          t.normalize();
          if (t.dot(dir) < 0) t = -t;
        } else {
          t = dir;
        }
        std::optional<HullProjector::Hit> hit;
        for (double f = 1.0; f > 0.03 && !hit; f *= 0.5)
          hit = trace(h, last.point + f * ds * t, last);
        if (!hit && h == 0 && (b - last.point).norm() < 0.05 * L) {
          // The profile ends short of the boundary keel point (a keel plate missing from the
          // trimmed faces: the boundary section's chain closes that gap in its plane too):
          // straight on to it, each point put on the hull as the frontal cap's keel points are.
          const Point3 c =
              last.point + std::min(ds, (b - last.point).norm()) * (b - last.point).normalized();
          HullProjector::Hit hc = last;
          hc.point = c;
          ended = (c - b).norm() < 1e-12 * L;
          if (ended) hc.point = b;
          ray.push_back(hc);
          gap = true;
          continue;
        }
        if (!hit || hit->point.dot(er) < -1e-9 * L || hit->point.z() > 1e-9 * L) return false;
        const Point3 d = hit->point - last.point;
        if (d.norm() < 0.005 * ds ||
            (ray.size() > 64 && (hit->point - ray[ray.size() - 64].point).norm() < 4.0 * ds))
          return false;  // stalled (an edge of the profile)
        dir = d.normalized();
        const bool past =
            is_bow ? hit->point.x() >= cap.x_boundary : hit->point.x() <= cap.x_boundary;
        if (past) {
          const double a = (cap.x_boundary - last.point.x()) / (hit->point.x() - last.point.x());
          const Point3 c = last.point + a * d;
          if ((c - b).norm() > 4.0 * ds) return false;  // crossed the boundary elsewhere
          hit->point = b;
          ended = true;
        }
        ray.push_back(*hit);
      }
      if (!ended) return false;
      std::vector<double> arc(ray.size(), 0.0);
      for (std::size_t k = 1; k < ray.size(); ++k)
        arc[k] = arc[k - 1] + (ray[k].point - ray[k - 1].point).norm();
      ts[static_cast<std::size_t>(h)].resize(static_cast<std::size_t>(n + 1));
      for (int q = 0; q <= n; ++q)
        ts[static_cast<std::size_t>(h)][static_cast<std::size_t>(q)] = arc.back() * q / n;
      rays_h[static_cast<std::size_t>(h)] = std::move(ray);
      arcs[static_cast<std::size_t>(h)] = std::move(arc);
      gaps[static_cast<std::size_t>(h)] = gap;
    }
    // The point at arc length t of ray h (polyline), and the arc length of the point of ray h
    // nearest to p between arc lengths lo and hi.
    auto at_arc = [&](int h, double t, std::size_t* segp = nullptr) {
      const auto& ray = rays_h[static_cast<std::size_t>(h)];
      const auto& arc = arcs[static_cast<std::size_t>(h)];
      const std::size_t seg = std::clamp<std::size_t>(
          static_cast<std::size_t>(std::upper_bound(arc.begin(), arc.end(), t) - arc.begin()), 1,
          arc.size() - 1);
      if (segp) *segp = seg;
      const double len = arc[seg] - arc[seg - 1];
      const double a = len > 0 ? std::clamp((t - arc[seg - 1]) / len, 0.0, 1.0) : 0.0;
      return Point3(ray[seg - 1].point + a * (ray[seg].point - ray[seg - 1].point));
    };
    auto nearest_arc = [&](int h, const Point3& p, double lo, double hi) {
      const auto& ray = rays_h[static_cast<std::size_t>(h)];
      const auto& arc = arcs[static_cast<std::size_t>(h)];
      double best = std::numeric_limits<double>::infinity(), tb = 0.5 * (lo + hi);
      for (std::size_t k = 1; k < ray.size(); ++k) {
        if (arc[k] < lo || arc[k - 1] > hi) continue;
        const Point3 ab = ray[k].point - ray[k - 1].point;
        const double l2 = ab.squaredNorm();
        const double a = l2 > 0 ? std::clamp((p - ray[k - 1].point).dot(ab) / l2, 0.0, 1.0) : 0.0;
        const double d = (ray[k - 1].point + a * ab - p).squaredNorm();
        if (d < best) best = d, tb = std::clamp(arc[k - 1] + a * (arc[k] - arc[k - 1]), lo, hi);
      }
      return tb;
    };
    // Stations slide along their rays (3D Laplace, each point kept on its own ray between its
    // ray neighbours): evens out the rings where neighbouring rays differ much in length (one
    // runs round the bulb, the next past it). Rays and their order stay, so the cap stays
    // one-to-one.
    auto ring_point = [&](int h, int q) {
      return at_arc(h, ts[static_cast<std::size_t>(h)][static_cast<std::size_t>(q)]);
    };
    for (int sweep = 0; sweep < kRaySlideSweeps; ++sweep)
      for (int q = 1; q < n; ++q)
        for (int h = 0; h < nh; ++h) {
          auto& t = ts[static_cast<std::size_t>(h)];
          Point3 sum = ring_point(h, q - 1) + ring_point(h, q + 1);
          int cnt = 2;
          if (h > 0) sum += ring_point(h - 1, q), ++cnt;
          if (h + 1 < nh) sum += ring_point(h + 1, q), ++cnt;
          if (h == 0) {
            Point3 m = ring_point(1, q);
            m.y() = -m.y();
            sum += m, ++cnt;
          }
          const Point3 avg = sum / cnt;
          const double qsp =
              0.25 * (t[static_cast<std::size_t>(q + 1)] - t[static_cast<std::size_t>(q - 1)]);
          const double lo = t[static_cast<std::size_t>(q - 1)] + 0.3 * qsp,
                       hi = t[static_cast<std::size_t>(q + 1)] - 0.3 * qsp;
          const double tn = nearest_arc(h, avg, lo, hi);
          double& tq = t[static_cast<std::size_t>(q)];
          tq = std::clamp(tq + 0.5 * (tn - tq), lo, hi);
        }
    for (int h = 0; h < nh; ++h) {
      const bool gap = gaps[static_cast<std::size_t>(h)];
      const auto& ray = rays_h[static_cast<std::size_t>(h)];
      for (int q = 1; q < n; ++q) {
        std::size_t seg = 1;
        const Point3 pt =
            at_arc(h, ts[static_cast<std::size_t>(h)][static_cast<std::size_t>(q)], &seg);
        auto hit = trace(h, pt, ray[seg - 1]);
        if (!hit && gap) {
          HullProjector::Hit hk = projector.project_constrained(pt, true, false);
          if (std::abs(hk.point.x() - pt.x()) > 1e-4 * L || (hk.point - pt).norm() > tol)
            hk.point = pt;  // as put_section: the point of the closed keel gap itself
          hk.point.y() = 0.0;
          hit = hk;
        }
        if (!hit) return false;
        rows[static_cast<std::size_t>(h)].push_back(*hit);
      }
    }
    for (int h = 0; h < nh; ++h)
      for (int q = 1; q < n; ++q) {
        const int i = is_bow ? q : ni - 1 - q;
        const auto& hit = rows[static_cast<std::size_t>(h)][static_cast<std::size_t>(q - 1)];
        hits[static_cast<std::size_t>(i + ni * h)] = hit;
        set(i, h, hit);
        front[static_cast<std::size_t>(i + ni * h)] = Point2(hit.point.y(), hit.point.z());
      }
    return true;
  };
  const bool frontal_ok = !untangle_caps || untangle();
  // Perspective caps: a cap that the untangling leaves with reflex quads (KCS's bow and
  // KVLCC2's at medium size, where the bulb ahead of and below the pole hides the neck behind it
  // from ahead, so no frontal grid lifted along x is one-to-one there) is laid out again in
  // central views from inner points C = (x_boundary + k reach, 0, f z_tip) beyond its boundary,
  // z_tip the height of the hull's extreme point (the bulb tip): seen from below, the neck
  // (facing aft and up) faces away from C. 16 candidates (f 1, 0.5, 0.25, 0.1; k 4, 2, 1, 0.5),
  // each as laid out and, if that has no reflex quad, smoothed; the cap is replaced only by one
  // without reflex quads (the frontal cap stays otherwise, KVLCC2's stern at medium size). The caps
  // of the generated parents and of the design box never get here (no reflex cap quad,
  // docs/grid.md).
  if (!frontal_ok && perspective_caps)
    for (int c = 0; c < 2; ++c) {
      const int mask = 1 << c;
      const bool is_bow = c == 0;
      if (tangled_cap_quads(g, nullptr, mask).reflex == 0) continue;
      const Cap& cap = is_bow ? bow : stern;
      const double x_end = is_bow ? xmin : xmax, sdir = is_bow ? 1.0 : -1.0;
      const double reach = std::abs(cap.x_boundary - x_end);
      // Height of the extreme point: mean z of the section just inside it, at least 0.02 Lpp
      // under the waterplane (the waterline's image needs z_c < 0).
      double z_tip = 0.0;
      int cnt = 0;
      for (const auto& pl : section_pieces(hull, trims, x_end + sdir * 2e-3 * L))
        for (const Point2& q : pl) z_tip += q.y(), ++cnt;
      z_tip = cnt > 0 ? std::min(z_tip / cnt, -0.02 * L) : -0.02 * L;
      // A transom at the waterline: the waterline keeps a half-breadth (beyond tol) at the pole.
      std::vector<Point3> waterline;
      {
        const int nw = 64;
        const double x_in = cap.pole.x() + sdir * 1e-6 * L;
        const auto corner = projector.lift_line({1, 0, 0}, x_in, {0, 0, 1}, 0.0, {x_in, 0, 0});
        if (corner && corner->point.y() > tol) {
          waterline.push_back(cap.pole);
          std::optional<HullProjector::Hit> last = corner;
          for (int w = 0; w <= nw && last; ++w) {
            const double x = x_in + (cap.x_boundary - x_in) * w / nw;
            if (w > 0)
              last = projector.lift_line({1, 0, 0}, x, {0, 0, 1}, 0.0, {x, last->point.y(), 0},
                                         &*last);
            if (last) waterline.push_back({last->point.x(), last->point.y(), 0.0});
          }
          if (!last)
            waterline.clear();
          else
            waterline.back() = {cap.x_boundary, cap.boundary.back().x(), 0.0};
        }
      }
      auto state = std::tuple{g.points, g.normals, hits, front, views};
      // Each view as laid out (straight image rays) and after the evening out and untangling:
      // only a cap without reflex quads replaces the frontal one; the fewest poor quads win,
      // a smoothed cap (even 3D spacing: smaller expansion ratios) before a raw one.
      int best_score = std::numeric_limits<int>::max();
      active = mask;
      auto consider = [&](bool smoothed) {
        const CapTangle t = tangled_cap_quads(g, nullptr, mask);
        if (t.reflex > 0) return;
        if (const int score = 2 * t.poor + (smoothed ? 0 : 1); score < best_score) {
          best_score = score;
          state = std::tuple{g.points, g.normals, hits, front, views};
        }
      };
      for (double zf : {1.0, 0.5, 0.25, 0.1})
        for (double k : {4.0, 2.0, 1.0, 0.5}) {
          if (best_score == 0) break;
          views[static_cast<std::size_t>(c)] = {
              true, cap.x_boundary + sdir * k * reach, zf * z_tip, k * reach, sdir, waterline};
          const int n = is_bow ? nb : na;
          for (int q = 1; q < n; ++q)
            for (int h = 0; h < nh; ++h)
              hits[static_cast<std::size_t>((is_bow ? q : ni - 1 - q) + ni * h)].patch = -1;
          fill_cap(cap, is_bow);
          consider(false);
          // Smoothed only from a valid layout (it rarely cures one, and costs most).
          if (tangled_cap_quads(g, nullptr, mask).reflex > 0) continue;
          even_caps();
          (void)untangle();
          consider(true);
        }
      std::tie(g.points, g.normals, hits, front, views) = state;
      active = 3;
      // Transom stern (KVLCC2): near the cap boundary the skeg and stern bulb are a deep narrow
      // slot in the image, and straight image rays run down it nearly parallel to its side
      // (poor quads, corner sines 0.001-0.15, and folded face pyramids off the wall above
      // them). A plain Laplace of the image grid, the boundary station, the rings next to the
      // pole (laid out by 3D distance), the keel and the waterline fixed, bends the rays across
      // the slot; kept only while no quad is reflex and the poor quads are fewer.
      if (!is_bow && views[1].central && !views[1].waterline.empty()) {
        const int n = na, m = n / 4;
        CapTangle best = tangled_cap_quads(g, nullptr, mask);
        auto kept = std::tuple{g.points, g.normals, hits, front};
        for (int sweep = 1; sweep <= kTransomImageSweeps; ++sweep) {
          for (int q = n - 1; q > m; --q) {
            const int i = ni - 1 - q;
            for (int h = 1; h + 1 < nh; ++h) {
              auto fr = [&](int ii, int hh) {
                return front[static_cast<std::size_t>(ii + ni * hh)];
              };
              const Point2 f = fr(i, h);
              const Point2 avg = 0.25 * (fr(i - 1, h) + fr(i + 1, h) + fr(i, h - 1) + fr(i, h + 1));
              put_central(i, h, f + 0.5 * (avg - f), g.at(i, h).x());
            }
          }
          if (sweep % 5 != 0) continue;
          const CapTangle t = tangled_cap_quads(g, nullptr, mask);
          if (t.reflex == 0 && t.poor < best.poor) {
            best = t;
            kept = std::tuple{g.points, g.normals, hits, front};
          }
        }
        std::tie(g.points, g.normals, hits, front) = kept;
      }
    }
  // Stern keel row evened by arc length (a central stern view whose waterline closes at the
  // pole: KCS). Each keel point is lifted along its own ray from C, and where the profile runs
  // back and forth in x over the skeg's foot they bunch (KCS coarse, rings i 51-56: x 7.052,
  // 6.982, 6.925, 6.928, 6.973, 7.059 m) and the wall-normal lines from them converge (i
  // expansion 21.5 at k 20). The keel points between a ring q0 and the pole ring are put at
  // equal 3D arc length along the keel polyline (both ends kept), each on the profile across
  // its chord; q0 is the outermost ring for which every chord has the profile across it. Each
  // moved ring follows its keel point: the image fraction of its first kSternRingRows girth
  // points moves by the keel's, by a share fading linearly up the girth, each lifted on its own
  // image ray (the keel point alone sheared the keel quads: medium 38 -> 72 non-positive cells).
  // Kept only without a reflex cap quad. The volume grid's global scales come from the points
  // as laid out (SurfaceGrid::scale_points, and the middle stations' end spacing below), so the
  // change stays local to the stern (before, it moved d_min by 2 mm and with it every line).
  std::vector<std::pair<std::size_t, Point3>> keel_laid_out;  // the points it moved, as laid out
  // A transom stern's cap (KVLCC2 at medium size; off by default, GridSettings): the keel row
  // from the skeg's aft corner (the first ring, going aft from the boundary, whose keel point
  // lies aft of both neighbours: the profile turns forward up the sternpost there) to the pole
  // ring, over the pole rings laid out by distance; half the girth rows follow.
  const bool transom = !views[1].waterline.empty();
  g.transom = transom;
  if (stern_keel_by_arc && !frontal_ok && perspective_caps && views[1].central &&
      (!transom || transom_keel_by_arc)) {
    const int rows = transom ? (nh - 1) / 2 : kSternRingRows;
    int q0max = na;
    for (int q = na - 1; transom && q > 3; --q)
      if (g.at(ni - 1 - q, 0).x() > g.at(ni - q, 0).x() &&
          g.at(ni - 1 - q, 0).x() > g.at(ni - 2 - q, 0).x()) {
        q0max = q;
        break;
      }
    const std::vector<Point3> laid_out = g.points;
    const auto state0 = std::tuple{g.points, g.normals, hits, front};
    const Point2 p0 = image(views[1], stern.pole);
    const Point2 b0 = stern.boundary[0] - p0;  // the keel's image ray
    for (int q0 = q0max; q0 > 2; --q0) {
      std::vector<Point3> row;  // ring q0 to the pole ring (q = 1)
      for (int q = q0; q >= 1; --q) row.push_back(g.at(ni - 1 - q, 0));
      std::vector<double> arc(row.size(), 0.0);
      for (std::size_t m = 1; m < row.size(); ++m)
        arc[m] = arc[m - 1] + (row[m] - row[m - 1]).norm();
      if (!(arc.back() > tol)) continue;
      std::vector<HullProjector::Hit> moved;
      bool ok = true;
      for (std::size_t m = 1; ok && m + 1 < row.size(); ++m) {
        const double at = arc.back() * static_cast<double>(m) / static_cast<double>(row.size() - 1);
        std::size_t sg = 1;
        while (sg + 1 < row.size() && arc[sg] < at) ++sg;
        const double len = arc[sg] - arc[sg - 1];
        const Point3 q =
            row[sg - 1] + (len > 0 ? (at - arc[sg - 1]) / len : 0.0) * (row[sg] - row[sg - 1]);
        // On the profile across the chord through q (y = 0, t . p = t . q): the closest point
        // would snap to the skeg foot's concave corner, which the chord bridges.
        const Point3 t = (row[sg] - row[sg - 1]) / std::max(len, 1e-12 * L);
        const int near = static_cast<int>(at - arc[sg - 1] < arc[sg] - at ? sg - 1 : sg);
        auto hk = projector.lift_line(Point3::UnitY(), 0.0, t, t.dot(q), q,
                                      &hits[static_cast<std::size_t>(ni - 1 - (q0 - near))]);
        if (!hk || (hk->point - q).norm() > 0.5 * len) {
          // No profile across the chord (the keel-plate gap of the flat keel): the closest
          // point, as the x-sections' keel points.
          hk = projector.project_constrained(q, true, false);
          if ((hk->point - q).norm() > tol) hk.reset();
        }
        ok = hk.has_value();
        if (!ok) break;
        hk->point.y() = 0.0;
        moved.push_back(*hk);
      }
      if (!ok) continue;  // a chord with no profile across it: a shorter row
      for (std::size_t m = 0; m < moved.size(); ++m) {
        const int i = ni - 1 - (q0 - 1 - static_cast<int>(m));
        hits[static_cast<std::size_t>(i)] = moved[m];
        set(i, 0, moved[m]);
        front[static_cast<std::size_t>(i)] = image(views[1], moved[m].point);
        const double ds = (front[static_cast<std::size_t>(i)] -
                           image(views[1], laid_out[static_cast<std::size_t>(i)]))
                              .dot(b0) /
                          std::max(b0.squaredNorm(), 1e-30);
        for (int h = 1; h <= rows && h < nh - 1; ++h) {
          const double share = 1.0 - static_cast<double>(h) / (rows + 1);
          const std::size_t n = static_cast<std::size_t>(i + ni * h);
          put_central(i, h,
                      front[n] + share * ds * (stern.boundary[static_cast<std::size_t>(h)] - p0),
                      g.at(i, h).x());
        }
      }
      if (tangled_cap_quads(g, nullptr, 2).reflex > 0) {
        std::tie(g.points, g.normals, hits, front) = state0;
        break;
      }
      for (int q = q0 - 1; q >= 2; --q)
        for (int h = 0; h <= rows && h < nh - 1; ++h) {
          const std::size_t id = static_cast<std::size_t>(ni - 1 - q + ni * h);
          keel_laid_out.emplace_back(id, laid_out[id]);
        }
      break;
    }
  }
  if (cap_rays == CapRays::Always || (cap_rays == CapRays::WhereFrontalFails && !frontal_ok))
    for (int c = 0; c < 2; ++c) {
      const int mask = c == 0 ? 1 : 2;
      const int before = tangled_cap_quads(g, nullptr, mask).reflex;
      if (before == 0 && cap_rays != CapRays::Always) continue;
      const auto points0 = g.points, normals0 = g.normals;
      const auto hits0 = hits;
      const auto front0 = front;
      const bool traced = surface_rays(c == 0 ? bow : stern, c == 0);
      if (traced) (void)untangle();
      if (!traced ||
          (cap_rays != CapRays::Always && tangled_cap_quads(g, nullptr, mask).reflex >= before))
        g.points = points0, g.normals = normals0, hits = hits0, front = front0;
    }
  // Harmonic caps (GridSettings::cap_map; by default only where the grid as laid out fails the
  // gate): a cap whose waterline closes at its pole mapped onto a half-disk and laid out again in
  // polar coordinates there, in two passes (the second maps the first's cap, whose quads are
  // closer to even). Each ring's girth points at the boundary station's girth fractions of the
  // ring, or half way from the radii to them, or on the radii: the first without a reflex cap
  // quad is kept (KCS medium's bow: one reflex quad with the full evening, none half way), else
  // the cap as laid out. The volume grid's global scales come from the rings as laid out
  // (scale_points), so that one cap's map does not move the other cap's volume grid.
  std::vector<Point3> before_harmonic;
  if (harmonic_caps)
    for (const bool is_bow : {true, false}) {
      if (!is_bow && transom) continue;  // no pole on the wall
      const int n = is_bow ? nb : na, mask = is_bow ? 1 : 2;
      const auto state0 = std::tuple{g.points, g.normals, hits, front};
      bool kept = false;
      for (const double blend : kHarmonicGirthBlends) {
        bool mapped = true;
        for (int pass = 0; pass < kHarmonicCapPasses && mapped; ++pass) {
          const auto moved =
              harmonic_cap_layout(g, projector, is_bow, kHarmonicCapSubdivisions,
                                  is_bow ? harmonic_rings.bow : harmonic_rings.stern, blend);
          mapped = moved.has_value();
          if (!mapped) break;
          for (int q = 1; q < n; ++q)
            for (int h = 0; h < nh; ++h) {
              const int i = is_bow ? q : ni - 1 - q;
              const std::size_t id = static_cast<std::size_t>(i + ni * h);
              hits[id] = (*moved)[static_cast<std::size_t>((q - 1) + (n - 1) * h)];
              set(i, h, hits[id]);
              front[id] = image(views[is_bow ? 0 : 1], hits[id].point);
            }
        }
        if (mapped && tangled_cap_quads(g, nullptr, mask).reflex == 0) {
          kept = true;
          break;
        }
        std::tie(g.points, g.normals, hits, front) = state0;
      }
      if (!kept) continue;
      if (before_harmonic.empty()) before_harmonic = std::get<0>(state0);
      (is_bow ? g.bow_cap_harmonic : g.stern_cap_harmonic) = true;
    }
  // Middle stations. Their end spacing is the geometric mean of the smallest and the largest
  // 3D spacing of the cap's last two stations over the girth, so the i expansion ratio at the
  // cap boundary is as small on the short lines (the waterline at a blunt stem) as on the long
  // ones (keel, bulb); clustered at x_cluster.
  // (From the stern cap as laid out, before its keel row was evened: that change stays local.)
  std::vector<Point3> laid = g.points;
  for (const auto& [id, p] : keel_laid_out) laid[id] = p;
  auto end_spacing = [&](int i_boundary, int i_inner) {
    double lo = std::numeric_limits<double>::infinity(), hi = 0.0;
    for (int h = 0; h < nh; ++h) {
      const double d = (laid[static_cast<std::size_t>(i_boundary + ni * h)] -
                        laid[static_cast<std::size_t>(i_inner + ni * h)])
                           .norm();
      lo = std::min(lo, d), hi = std::max(hi, d);
    }
    return std::sqrt(lo * hi);
  };
  const double d_bow = end_spacing(nb, nb - 1), d_stern = end_spacing(ni - 1 - na, ni - na);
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
      put_section(
          nb + m, h,
          {x, girth[static_cast<std::size_t>(h)].x(), girth[static_cast<std::size_t>(h)].y()});
  }
  // The cap boundary stations: Laplace on the surface (closest-point re-projection) between the
  // cap and the first middle station, evening out the kink where a section feature (the end of
  // a propeller boss) lies between the last middle station and the cap. Keel and waterline
  // points stay, so no point of these stations can move onto the profile edge from there.
  for (int sweep = 0; sweep < cap_sweeps; ++sweep)
    for (int i : {nb, ni - 1 - na})
      for (int h = 1; h + 1 < nh; ++h) {
        const Point3 avg =
            0.25 * (g.at(i - 1, h) + g.at(i + 1, h) + g.at(i, h - 1) + g.at(i, h + 1));
        put(i, h, g.at(i, h) + 0.5 * (avg - g.at(i, h)));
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
  if (!keel_laid_out.empty() || !before_harmonic.empty()) {
    g.scale_points = g.points;
    // The rings the harmonic maps moved, as laid out.
    for (int h = 0; h < nh && !before_harmonic.empty(); ++h) {
      for (int q = 1; g.bow_cap_harmonic && q < nb; ++q)
        g.scale_points[static_cast<std::size_t>(q + ni * h)] =
            before_harmonic[static_cast<std::size_t>(q + ni * h)];
      for (int q = 1; g.stern_cap_harmonic && q < na; ++q)
        g.scale_points[static_cast<std::size_t>(ni - 1 - q + ni * h)] =
            before_harmonic[static_cast<std::size_t>(ni - 1 - q + ni * h)];
    }
    for (const auto& [id, p] : keel_laid_out) g.scale_points[id] = p;
  }
  return g;
}

}  // namespace hullopt::grid::detail
