#include "hullopt/nurbs/modify_hull.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "hullopt/nurbs/blend.hpp"
#include "hullopt/nurbs/evaluate.hpp"
#include "hullopt/nurbs/measure.hpp"
#include "hullopt/nurbs/modify.hpp"

namespace hullopt::nurbs {
namespace {

// ξ of a ship-frame x for a half body, and back.
double xi_of(HalfBody half, double mid, double x) {
  return half == HalfBody::aft ? (x - mid) / mid : (mid - x) / mid;
}
double x_of(HalfBody half, double mid, double xi) {
  return half == HalfBody::aft ? mid + xi * mid : mid - xi * mid;
}

const char* half_name(HalfBody half) {
  return half == HalfBody::aft ? "after body" : "fore body";
}

// Lowest z of the wetted hull (inside the trims) in x bins over one half body: the keel line.
// The end profile begins where the keel rises from the baseline.
double profile_start(const HullSurface& hull, HalfBody half, double lp) {
  constexpr int bins = 120;
  const double mid = 0.5 * hull.lpp;
  std::vector<double> low(bins + 1, std::numeric_limits<double>::infinity());
  for (const Patch& patch : hull.patches) {
    const Surface& s = patch.surface;
    const auto trims = trim_polygons(patch, 1e-4);
    constexpr int nu = 240, nv = 24;  // dense along the length: every bin sees the keel
    for (int a = 0; a <= nu; ++a)
      for (int b = 0; b <= nv; ++b) {
        const double u = s.u_min() + (s.u_max() - s.u_min()) * a / nu,
                     v = s.v_min() + (s.v_max() - s.v_min()) * b / nv;
        if (!inside_trim(trims, {u, v})) continue;
        const Point3 p = point(s, u, v);
        const double xi = xi_of(half, mid, p.x());
        if (xi < 0.0 || xi > 1.2) continue;
        const int k = std::clamp(static_cast<int>(std::lround(xi / 1.2 * bins)), 0, bins);
        low[static_cast<size_t>(k)] = std::min(low[static_cast<size_t>(k)], p.z());
      }
  }
  const double keel = -hull.draft;
  const double tol = 2e-3 * hull.draft;
  for (int k = 0; k <= bins; ++k) {
    const double xi = 1.2 * k / bins;
    if (xi <= lp || std::isinf(low[static_cast<size_t>(k)])) continue;
    if (low[static_cast<size_t>(k)] > keel + tol) return std::min(1.0, 1.2 * (k - 1) / bins);
  }
  return 1.0;
}

// The ξ range of the poles of cell (i, j) (its first pole indices): the cell lies within it.
std::pair<double, double> cell_xi_range(const Surface& s, HalfBody half, double mid, int i, int j) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (int a = 0; a <= s.degree_u; ++a)
    for (int b = 0; b <= s.degree_v; ++b) {
      const double xi = xi_of(half, mid, s.pole(i + a, j + b).x());
      lo = std::min(lo, xi);
      hi = std::max(hi, xi);
    }
  return {lo, hi};
}

// Largest ξ_e that leaves the hull at ξ >= xi_fixed (here the perpendicular's section) exactly
// as it is: a knot-span cell can reach ξ >= xi_fixed only if one of its poles
// does (convex hull), and poles at ξ >= ξ_e do not move, so every pole of such a cell must lie
// at or beyond ξ_e.
double fixed_region_limit(const HullSurface& hull, HalfBody half, double xi_fixed) {
  const double mid = 0.5 * hull.lpp;
  double limit = xi_fixed;
  for (const Patch& patch : hull.patches) {
    const Surface& s = patch.surface;
    for (int i = 0; i + s.degree_u < s.count_u; ++i)
      for (int j = 0; j + s.degree_v < s.count_v; ++j) {
        const auto [lo, hi] = cell_xi_range(s, half, mid, i, j);
        if (hi >= xi_fixed) limit = std::min(limit, lo);
      }
  }
  return limit;
}

// Smallest ξ_m that leaves the hull at ξ <= 0 (the other half and the midship section) exactly as
// it is: a cell reaches ξ < 0 only if one of its poles does, and poles at ξ <= ξ_m do not move, so
// every pole of such a cell must lie at or inside ξ_m. 0 when midship is a patch edge (the cells
// of the shifted half only touch it).
double midship_fixed_limit(const HullSurface& hull, HalfBody half) {
  const double mid = 0.5 * hull.lpp;
  const double eps = 1e-12;
  double limit = 0.0;
  for (const Patch& patch : hull.patches) {
    const Surface& s = patch.surface;
    for (int i = 0; i + s.degree_u < s.count_u; ++i)
      for (int j = 0; j + s.degree_v < s.count_v; ++j) {
        const auto [lo, hi] = cell_xi_range(s, half, mid, i, j);
        if (lo < -eps && hi > eps) limit = std::max(limit, hi);
      }
  }
  return limit;
}

// Inserts knots so that no knot span is longer in x than `h` (sampled along the span), in the
// spans that reach into [x_lo, x_hi].
void refine_for_shift(Surface& s, double h, double x_lo = -std::numeric_limits<double>::infinity(),
                      double x_hi = std::numeric_limits<double>::infinity()) {
  for (const Direction dir : {Direction::u, Direction::v}) {
    const std::vector<double>& k = dir == Direction::u ? s.knots_u : s.knots_v;
    const int p = dir == Direction::u ? s.degree_u : s.degree_v;
    std::vector<double> extra;
    for (size_t i = static_cast<size_t>(p); i + 1 < k.size() - static_cast<size_t>(p); ++i) {
      if (k[i + 1] <= k[i]) continue;
      double extent = 0.0, span_lo = std::numeric_limits<double>::infinity(), span_hi = -span_lo;
      for (int m = 0; m <= 8; ++m) {
        const double o = dir == Direction::u ? s.v_min() + (s.v_max() - s.v_min()) * m / 8.0
                                             : s.u_min() + (s.u_max() - s.u_min()) * m / 8.0;
        double lo = std::numeric_limits<double>::infinity(), hi = -lo;
        for (int t = 0; t <= 4; ++t) {
          const double w = k[i] + (k[i + 1] - k[i]) * t / 4.0;
          const double x = dir == Direction::u ? point(s, w, o).x() : point(s, o, w).x();
          lo = std::min(lo, x);
          hi = std::max(hi, x);
        }
        extent = std::max(extent, hi - lo);
        span_lo = std::min(span_lo, lo);
        span_hi = std::max(span_hi, hi);
      }
      if (span_hi < x_lo || span_lo > x_hi) continue;
      const int n = std::min(64, static_cast<int>(std::ceil(extent / h)) - 1);
      for (int j = 1; j <= n; ++j) extra.push_back(k[i] + (k[i + 1] - k[i]) * j / (n + 1));
    }
    if (!extra.empty()) s = refine_knots(s, dir, extra);
  }
}

// Trimmed faces of shipyard files often have coarse nets (a bottom plane of 2 x 2 poles over the
// whole length) that cannot follow the shift, and their neighbours would part from them. Knot
// insertion (exact: geometry and trims unchanged) first makes every span short in x.
HullSurface prepared_for_shift(const HullSurface& hull) {
  HullSurface out = hull;
  for (Patch& p : out.patches)
    if (p.trimmed()) {
      const double mid = 0.5 * hull.lpp;
      refine_for_shift(p.surface, 0.02 * mid);
      // Finer still across midship, so that the cells of a face spanning it reach little into the
      // shifted half (ξ_m, below): KCS's fore parallel middle body is only 0.024 long.
      refine_for_shift(p.surface, 0.002 * mid, 0.97 * mid, 1.03 * mid);
    }
  return out;
}

std::string design_text(double dcp, double dlp) {
  return fmt::format("ΔCp = {:.6g}, ΔLp = {:.6g}", dcp, dlp);
}

}  // namespace

double ShiftPlan::delta(double xi) const {
  const double lp = curve.lp, e = curve.end, m = curve.start;
  if (xi <= m || xi >= e) return 0.0;
  if (xi < lp) {
    // The parallel middle body is a cylinder: any monotone map of its sections gives the same
    // shape, so a cubic that leaves ξ_m with zero slope and meets Eq. 12 at Lp with its slope
    // keeps the map C1 (no kink for the control net to smear).
    const double t = (xi - m) / (lp - m);
    return dlp * t * t * (3.0 - 2.0 * t) + slope_lp * (lp - m) * t * t * (t - 1.0);
  }
  const double w = (e - xi) / (e - lp);
  return w * (dlp + beta * (xi - lp));
}

namespace {

ShiftPlan plan_on(const HullSurface& hull, const AreaCurve& base, double dcp, double dlp,
                  const ShiftOptions& options);

}  // namespace

AreaCurve measure_area_curve(const HullSurface& hull, HalfBody half, double pmb_tolerance) {
  AreaCurve c;
  c.half = half;
  const double mid = 0.5 * hull.lpp;
  constexpr double inf = std::numeric_limits<double>::infinity();
  c.midship_area = sectional_area(hull, mid, 4, 1e-6);
  const bool aft = half == HalfBody::aft;
  const HullIntegrals in = aft ? integrate(hull, mid, inf) : integrate(hull, -inf, mid);
  c.cp = in.volume / (c.midship_area * mid);
  c.lp = std::abs(parallel_middle_body_end(hull, c.midship_area, aft, pmb_tolerance) - mid) / mid;
  return c;
}

ShiftPlan plan_shift(const HullSurface& hull, HalfBody half, double dcp, double dlp,
                     const ShiftOptions& options) {
  if (dcp == 0.0 && dlp == 0.0) {
    ShiftPlan plan;
    plan.curve.half = half;
    return plan;
  }
  return plan_on(hull, measure_area_curve(hull, half), dcp, dlp, options);
}

ShiftPlan plan_shift(const HullSurface& hull, const Hydrostatics& h, HalfBody half, double dcp,
                     double dlp, const ShiftOptions& options) {
  AreaCurve c;
  c.half = half;
  c.cp = half == HalfBody::aft ? h.cp_aft : h.cp_fwd;
  c.lp = half == HalfBody::aft ? h.pmb_fraction_aft : h.pmb_fraction_fwd;
  c.midship_area = h.midship_area;
  return plan_on(hull, c, dcp, dlp, options);
}

namespace {

ShiftPlan plan_on(const HullSurface& hull, const AreaCurve& base, double dcp, double dlp,
                  const ShiftOptions& options) {
  const HalfBody half = base.half;
  if (!std::isfinite(dcp) || !std::isfinite(dlp))
    throw ModifyError("section shift: " + design_text(dcp, dlp) + " is not a number");
  ShiftPlan plan;
  plan.dcp = dcp;
  plan.dlp = dlp;
  plan.curve = base;
  AreaCurve& c = plan.curve;
  if (dcp == 0.0 && dlp == 0.0) return plan;  // nothing moves; no area curve needed
  if (dlp != 0.0 && c.lp <= 1e-6)
    throw ModifyError(fmt::format(
        "section shift of the {}: {} moves the end of the parallel middle body, but the hull "
        "has none (Lp = 0); use ΔLp = 0",
        half_name(half), design_text(dcp, dlp)));
  c.end = std::isnan(options.end)
              ? std::min(profile_start(hull, half, c.lp), fixed_region_limit(hull, half, 1.0))
              : options.end;
  if (!(c.end > c.lp + 1e-3 && c.end <= 1.2))
    throw ModifyError(fmt::format(
        "section shift of the {}: the shifted range [Lp, ξ_e] = [{:.4f}, {:.4f}] is empty; "
        "give an end ξ_e above Lp",
        half_name(half), c.lp, c.end));
  // The poles that move are those of the refined net apply_shift works on.
  c.start = midship_fixed_limit(prepared_for_shift(hull), half);
  if (c.start > c.lp)
    throw ModifyError(fmt::format(
        "section shift of the {}: {} would move the other half body and the midship section: "
        "faces span midship with knot-span cells reaching to ξ = {:.4f}, beyond the parallel "
        "middle body end Lp = {:.4f} (only a cylinder may be remapped there)",
        half_name(half), design_text(dcp, dlp), c.start, c.lp));
  const double mid = 0.5 * hull.lpp, lp = c.lp, e = c.end;
  const auto y = [&](double xi) {
    return sectional_area(hull, x_of(half, mid, xi), 4, 1e-5) / c.midship_area;
  };
  c.y_lp = lp > 0.0 ? y(lp) : 1.0;
  // ΔCp = ∫ δ (−y') dξ = δ(Lp) y(Lp) + ∫ δ' y dξ over [Lp, ξ_e] (δ(ξ_e) = 0); δ is linear in β.
  const GaussRule& g = gauss_legendre(std::max(4, options.stations));
  double i_w = 0.0, i_beta = 0.0;
  const double half_width = 0.5 * (e - lp);
  for (size_t k = 0; k < g.nodes.size(); ++k) {
    const double xi = lp + half_width * (1.0 + g.nodes[k]);
    const double yy = y(xi) * g.weights[k] * half_width;
    i_w += -1.0 / (e - lp) * yy;                    // w' y
    i_beta += (e + lp - 2.0 * xi) / (e - lp) * yy;  // (w (ξ − Lp))' y
  }
  plan.beta = (dcp - dlp * (c.y_lp + i_w)) / i_beta;
  // Slope of ξ + δ: δ' is linear on [Lp, ξ_e], quadratic (the cubic) on the parallel middle body.
  const auto slope = [&](double xi) {
    return 1.0 + (-(dlp + plan.beta * (xi - lp)) + (e - xi) * plan.beta) / (e - lp);
  };
  plan.slope_lp = slope(lp) - 1.0;
  plan.min_slope = std::min(slope(lp), slope(e));
  const double m = c.start;
  for (int k = 0; k < 64 && lp > m; ++k) {
    const double a = m + (lp - m) * k / 64.0, b = m + (lp - m) * (k + 1) / 64.0;
    plan.min_slope =
        std::min(plan.min_slope,
                 1.0 + (plan.delta(std::min(b, lp * (1 - 1e-12))) - plan.delta(a)) / (b - a));
  }
  return plan;
}

}  // namespace

HullSurface apply_shift(const HullSurface& hull, const ShiftPlan& plan) {
  if (plan.dcp == 0.0 && plan.dlp == 0.0) return hull;
  if (!(plan.min_slope > 0.0))
    throw ModifyError(
        fmt::format("section shift of the {}: {} would make sections cross (the map ξ → ξ + δξ has "
                    "slope {:.4g} <= 0); reduce |ΔCp| or |ΔLp|",
                    half_name(plan.curve.half), design_text(plan.dcp, plan.dlp), plan.min_slope));
  HullSurface out = prepared_for_shift(hull);
  const double mid = 0.5 * hull.lpp;
  const double sign = plan.curve.half == HalfBody::aft ? 1.0 : -1.0;
  // Each pole moves with the section its x belongs to; equal poles stay equal, so shared patch
  // edges stay shared, and the spline space (smoothness, trims in (u, v)) is untouched.
  for (Patch& p : out.patches)
    for (Point3& q : p.surface.poles)
      q.x() += sign * mid * plan.delta(xi_of(plan.curve.half, mid, q.x()));
  return out;
}

HullSurface shift_sections(const HullSurface& hull, HalfBody half, double dcp, double dlp,
                           const ShiftOptions& options) {
  if (dcp == 0.0 && dlp == 0.0) return hull;
  return apply_shift(hull, plan_shift(hull, half, dcp, dlp, options));
}

namespace {

void check_design(const Parents& parents, const Design& d, const DesignLimits& limits) {
  if (parents.a == nullptr) throw ModifyError("modify: parent A is missing");
  const auto bad = [&](const std::string& what) {
    throw ModifyError(
        fmt::format("design T = {:.6g}, dCp = {:.6g}, dLp = {:.6g}: {}", d.t, d.dcp, d.dlp, what));
  };
  if (!std::isfinite(d.t) || !std::isfinite(d.dcp) || !std::isfinite(d.dlp))
    bad("a variable is not a number");
  if (parents.b == nullptr && d.t != 0.0) bad("T needs a second parent (parent B)");
  if (!limits.allow_extrapolation) {
    if (d.t < 0.0 || d.t > 1.0) bad("T must lie in [0, 1]");
    if (std::abs(d.dcp) > 1.0 || std::abs(d.dlp) > 1.0) bad("dCp and dLp must lie in [-1, 1]");
  }
  if (!(limits.dcp_max >= 0.0) || !(limits.dlp_max >= 0.0))
    bad("the maxima ΔCp_max and ΔLp_max must be >= 0");
}

HullSurface blended(const Parents& parents, const Design& d, const DesignLimits& limits) {
  if (parents.b == nullptr) return *parents.a;
  return blend(*parents.a, *parents.b, d.t, limits.allow_extrapolation);
}

ShiftPlan plan_for(const HullSurface& hull, const Design& d, const DesignLimits& limits) {
  return plan_shift(hull, limits.half, d.dcp * limits.dcp_max, d.dlp * limits.dlp_max,
                    limits.shift);
}

std::string rejection(const Design& d, const DesignLimits& limits, const std::string& why) {
  return fmt::format(
      "design T = {:.6g}, dCp = {:.6g}, dLp = {:.6g} (ΔCp = {:.6g}, ΔLp = {:.6g}): {}", d.t, d.dcp,
      d.dlp, d.dcp * limits.dcp_max, d.dlp * limits.dlp_max, why);
}

}  // namespace

HullSurface modify(const Parents& parents, const Design& design, const DesignLimits& limits) {
  check_design(parents, design, limits);
  HullSurface hull = blended(parents, design, limits);
  if (design.dcp == 0.0 && design.dlp == 0.0) return hull;
  try {
    return apply_shift(hull, plan_for(hull, design, limits));
  } catch (const ModifyError& e) {
    throw ModifyError(rejection(design, limits, e.what()));
  }
}

MainDimensions main_dimensions(const HullSurface& hull, const Hydrostatics& h) {
  MainDimensions m;
  m.lpp = hull.lpp;
  m.beam = h.beam;
  m.draft = hull.draft;
  double top = -std::numeric_limits<double>::infinity();
  for (const Patch& patch : hull.patches) {
    const Surface& s = patch.surface;
    const auto trims = trim_polygons(patch, 1e-4);
    constexpr int n = 40;
    for (int a = 0; a <= n; ++a)
      for (int b = 0; b <= n; ++b) {
        const double u = s.u_min() + (s.u_max() - s.u_min()) * a / n,
                     v = s.v_min() + (s.v_max() - s.v_min()) * b / n;
        if (inside_trim(trims, {u, v})) top = std::max(top, point(s, u, v).z());
      }
  }
  m.depth = top + hull.draft;
  return m;
}

GeometricConstraints geometric_constraints(const MainDimensions& ref, double reference_volume,
                                           const MainDimensions& dims, double volume,
                                           double section_order,
                                           const ConstraintSettings& settings) {
  GeometricConstraints c;
  c.displacement = volume / reference_volume - settings.min_volume_ratio;
  const auto rel = [](double a, double b) {
    return b != 0.0 ? std::abs(a / b - 1.0) : std::abs(a);
  };
  const double change = std::max({rel(dims.lpp, ref.lpp), rel(dims.beam, ref.beam),
                                  rel(dims.draft, ref.draft), rel(dims.depth, ref.depth)});
  c.main_dimensions = settings.dimension_tolerance - change;
  c.section_order = section_order;
  return c;
}

Reference make_reference(const HullSurface& hull) {
  return make_reference(hull, hydrostatics(hull));
}

Reference make_reference(const HullSurface& hull, const Hydrostatics& h) {
  return {main_dimensions(hull, h), h.volume};
}

DesignEvaluation evaluate_design(const Parents& parents, const Design& design,
                                 const Reference& reference, const DesignLimits& limits,
                                 const ConstraintSettings& settings) {
  DesignEvaluation out;
  check_design(parents, design, limits);
  HullSurface hull = blended(parents, design, limits);
  double order = 1.0;
  if (design.dcp != 0.0 || design.dlp != 0.0) {
    ShiftPlan plan;
    try {
      plan = plan_for(hull, design, limits);
    } catch (const ModifyError& e) {
      out.rejected = rejection(design, limits, e.what());
      out.constraints.section_order = 0.0;
      return out;
    }
    order = plan.min_slope;
    if (!(order > 0.0)) {
      out.rejected = rejection(
          design, limits,
          fmt::format("sections would cross (the map ξ → ξ + δξ has slope {:.4g} <= 0)", order));
      out.constraints.section_order = order;
      return out;
    }
    hull = apply_shift(hull, plan);
  }
  out.hydrostatics = hydrostatics(hull);
  out.constraints = geometric_constraints(reference.dims, reference.volume,
                                          main_dimensions(hull, out.hydrostatics),
                                          out.hydrostatics.volume, order, settings);
  out.hull = std::move(hull);
  return out;
}

}  // namespace hullopt::nurbs
