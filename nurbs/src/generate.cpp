#include "hullopt/nurbs/generate.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <tuple>

#include "hullopt/nurbs/fit.hpp"
#include "hullopt/nurbs/measure.hpp"

namespace hullopt::nurbs {
namespace {

constexpr double pi = std::numbers::pi;
constexpr double kWaterlineGirth = 0.8;  // girth parameter v of the waterline

double sigmoid(double t) {
  return 0.5 * (1.0 + std::tanh(t));
}

// ∫ f over [a, b] by 5-point Gauss–Legendre with bisection until the halves agree with the whole
// to `tol` (absolute): the integrands below have kinks where a section leaves the end profile.
template <class F>
double adaptive_gauss(const F& f, double a, double b, double tol, int depth = 0) {
  const GaussRule& g = gauss_legendre(5);
  const auto rule = [&](double lo, double hi) {
    double sum = 0.0;
    for (size_t k = 0; k < g.nodes.size(); ++k)
      sum += g.weights[k] * f(0.5 * (lo + hi) + 0.5 * (hi - lo) * g.nodes[k]);
    return 0.5 * (hi - lo) * sum;
  };
  const double m = 0.5 * (a + b);
  const double whole = rule(a, b), halves = rule(a, m) + rule(m, b);
  if (std::abs(whole - halves) <= tol || depth >= 30) return halves;
  return adaptive_gauss(f, a, m, 0.5 * tol, depth + 1) +
         adaptive_gauss(f, m, b, 0.5 * tol, depth + 1);
}

struct Shape {
  const TankerParameters& P;
  double L, B, T;
  Shape(const TankerParameters& p, double l, double b, double t) : P(p), L(l), B(b), T(t) {
    tabulate_compensation();
  }

  // Bow profile: x of the stem at height z (ship frame, m), bulb nose ahead of the FP.
  [[nodiscard]] double bulb(double z) const {
    const double d = (z / T - P.bulb_height) / 0.28;
    return std::exp(-d * d);
  }
  [[nodiscard]] double bow_end(double z) const {
    const double zeta = std::clamp(-z / T, 0.0, 1.0);
    return L * (0.012 * zeta * zeta - P.bulb_length * bulb(z));
  }
  // Stern profile: keel heel, cut-up to the boss, aperture, counter over the propeller.
  [[nodiscard]] double boss(double z) const {
    const double r = 0.5 * P.propeller_diameter * L;
    const double d = (z - P.shaft_height * T) / (0.45 * r);
    return std::exp(-d * d);
  }
  [[nodiscard]] double stern_end(double z) const {
    const double r = 0.5 * P.propeller_diameter * L;
    const double zs = P.shaft_height * T;
    const double heel = 0.925, counter = 1.012;
    const double below = 1.0 - sigmoid((z - (zs - 1.05 * r)) / (0.25 * T));
    const double above = sigmoid((z - (zs + 1.75 * r)) / (0.12 * T));
    return L * (P.boss_end + (heel - P.boss_end) * below + (counter - P.boss_end) * above);
  }
  // Section exponents (p, q) at x for a stern parameter.
  // Section exponents (p, q) at x for a stern parameter; they leave the midship value with zero
  // slope and curvature (cubic blends) so the section shape changes fairly along the length.
  [[nodiscard]] std::pair<double, double> exponents(double x, double stern) const {
    const double n = P.midship_exponent;
    const double xf = P.pmb_fwd * L, xa = P.pmb_aft * L;
    if (x <= xf) {
      const double x_bow = -(P.bulb_length + 0.01) * L;  // ahead of every point of the hull
      const double s = std::clamp((x - x_bow) / (xf - x_bow), 0.0, 1.0);
      const double e = 2.4 + (n - 2.4) * (1.0 - std::pow(1.0 - s, 3.0));
      return {e, e};
    }
    if (x < xa) return {n, n};
    // From the parallel middle body to the boss end; constant aft of it (smoothstep has zero
    // slope at both ends, so the exponents stay C1 along the length).
    const double s = std::clamp((x - xa) / (P.boss_end * L - xa), 0.0, 1.0);
    const double p_end = 1.25 + (4.0 - 1.25) * stern, q_end = 1.15 + (2.6 - 1.15) * stern;
    const double w = 1.0 - s * s * (3.0 - 2.0 * s);  // smoothstep: zero slope at both ends
    return {p_end + (n - p_end) * w, q_end + (n - q_end) * w};
  }
  // Waterline half-breadth factor along a level: 0 at the end, 1 on the parallel middle body.
  // `round` blends a fine end (F) with a round one (√F, bulb nose or boss). Stations crowd
  // towards the ends quadratically in u, so both F and √F are smooth in u there: no fractional
  // powers for the fit to ring on.
  // run_parts gives the two terms apart: (1 − w) F and w √F.
  [[nodiscard]] static std::pair<double, double> run_parts(double s, double m, double round) {
    s = std::clamp(s, 0.0, 1.0);
    const double f = 1.0 - std::pow(1.0 - s, m);
    const double w = round * std::exp(-(s / 0.08) * (s / 0.08));  // roundness only near the end
    return {(1.0 - w) * f, w * std::sqrt(f)};
  }
  [[nodiscard]] static double run(double s, double m, double round) {
    const auto [fine, rounded] = run_parts(s, m, round);
    return fine + rounded;
  }
  // The section family Y(ζ) = (1 - ζ^p)^(1/q).
  [[nodiscard]] static double family(double zeta, double p, double q) {
    return std::pow(std::max(0.0, 1.0 - std::pow(zeta, p)), 1.0 / q);
  }

  // Point of the section family Y = (1 - ζ^p)^(1/q) (Y = y/b, ζ = -z/T) on the ray at polar
  // angle φ from the keel: an even spread of girth around the bilge for any exponents.
  [[nodiscard]] static std::pair<double, double> section_point(double phi, double p, double q) {
    const double s = std::sin(phi), c = std::cos(phi);
    double lo = 0.0, hi = 1.0 / std::max(std::max(s, c), 1e-12);
    for (int it = 0; it < 60; ++it) {
      const double r = 0.5 * (lo + hi);
      const double g = std::pow(r * s, q) + std::pow(r * c, p) - 1.0;
      (g > 0 ? hi : lo) = r;
    }
    const double r = 0.5 * (lo + hi);
    return {r * s, r * c};  // (Y, ζ)
  }

  [[nodiscard]] Point3 at(int patch, double u, double v) const {
    const bool underwater = v <= kWaterlineGirth;
    const double phi = 0.5 * pi * std::min(v / kWaterlineGirth, 1.0);
    // x depends on the height (end profiles) and the height on the section exponents at x:
    // fixed-point sweeps settle both, to round-off (four sweeps left points near the stern, where
    // the profile is steep in z, off the shape by up to 1e-3 of the station area).
    double x = 0.5 * L, z = 0.0, Y = 1.0, factor = 1.0, fine = 1.0, rounded = 0.0, Y_boss = 1.0;
    for (int sweep = 0; sweep < 100; ++sweep) {
      const double x_before = x;
      const auto [p, q] = exponents(x, patch == 0 ? 0.0 : P.stern);
      if (underwater) {
        const auto [Yp, zeta] = section_point(phi, p, q);
        Y = Yp;
        z = -T * zeta;
        // The boss is the V parent's at every stern (see aft_breadth).
        const auto [pv, qv] = exponents(x, 0.0);
        Y_boss = pv == p && qv == q ? Y : family(zeta, pv, qv);
      } else {
        Y = Y_boss = 1.0;
        z = P.freeboard * T * (v - kWaterlineGirth) / (1.0 - kWaterlineGirth);
      }
      const double zl = std::min(z, 0.0);  // above the waterline the hull is wall-sided
      if (patch == 0) {
        const double x0 = bow_end(zl), x1 = 0.5 * L;
        x = x0 + (x1 - x0) * (1.0 - std::cos(0.5 * pi * u));
        factor = run((x - x0) / (P.pmb_fwd * L - x0), P.entrance_fullness, bulb(zl));
      } else {
        const double x0 = 0.5 * L, x1 = stern_end(zl);
        x = x0 + (x1 - x0) * std::sin(0.5 * pi * u);
        std::tie(fine, rounded) =
            run_parts((x1 - x) / (x1 - P.pmb_aft * L), P.run_fullness, boss(zl));
      }
      if (sweep > 0 && std::abs(x - x_before) <= 1e-13 * L) break;
    }
    if (patch == 0) return {x, 0.5 * B * factor * Y, z};
    const double c = area_compensation(x);
    // Same family for run and boss (the V parent, and every stern forward of the after body's
    // blend): the product as it always was, so the V parent is bit for bit what it was.
    if (Y_boss == Y) return {x, 0.5 * B * (c * fine + rounded) * Y, z};
    return {x, 0.5 * B * aft_breadth(fine, rounded, Y, Y_boss, c), z};
  }

  // Half-breadth over B/2 of the after body: the fine run F (1 − w) on the stern's section family
  // Y, scaled by the area compensation c, plus the boss roundness w √F on the V family: the
  // propeller boss (a narrow bulge at shaft height) is the same for every stern. Taking the boss
  // through U's full section family made it 2.2 times as wide at shaft height, and c(x), which
  // then had to take that out again, dipped and rose by 15 % over the boss stations (x/Lpp
  // 0.955–0.97): U's closing waterline at z/T −0.1, scaled by c, had two spurious inflections.
  [[nodiscard]] static double aft_breadth(double fine, double rounded, double Y, double Y_boss,
                                          double c) {
    return c * fine * Y + rounded * Y_boss;
  }
  // ∫₀¹ F (1 − w) Y dζ at station x for a stern parameter: the part of the sectional area (over
  // B T) that the compensation scales; the boss part is the same at every stern. ζ = 1 - t²
  // resolves the steep bilge end of the section family.
  [[nodiscard]] double station_area(double x, double stern) const {
    const auto [p, q] = exponents(x, stern);
    const auto f = [&](double t) {
      const double zeta = 1.0 - t * t;
      const double z = -T * zeta, x1 = stern_end(z);
      const double fine_part =
          run_parts((x1 - x) / (x1 - P.pmb_aft * L), P.run_fullness, boss(z)).first;
      return fine_part * family(zeta, p, q) * 2.0 * t;
    };
    return adaptive_gauss(f, 0.0, 1.0, 1e-11);
  }
  // Scale c of the fine run's breadth that gives station x the area of the V stern (stern 0, the
  // reference) at every stern parameter: a U section gets a narrower waterline. The boss part is
  // common, so c is the ratio of the fine parts' area integrals (station_area). The waterline
  // factor varies with height through the end profile, so the ratio is the station's own area
  // integral, not the section family's area fraction. (A middle reference, stern 0.5, widens V and
  // makes U's stern fuller; the coarse grid's gate then fails near x/Lpp 0.97 on U.) Tabulated
  // along x (two integrals per surface point would dominate the generator's time) and interpolated
  // by cubic Lagrange (the table's error is far below the fit's).
  [[nodiscard]] double area_compensation(double x) const {
    if (x <= P.pmb_aft * L || compensation.empty()) return 1.0;  // one section at every stern
    const double t = (x - P.pmb_aft * L) / compensation_step;
    const auto n = static_cast<int>(compensation.size());
    const int i = std::clamp(static_cast<int>(t) - 1, 0, n - 4);
    const double r = t - i;
    const auto c = [&](int k) { return compensation[static_cast<size_t>(i + k)]; };
    return -c(0) * (r - 1) * (r - 2) * (r - 3) / 6.0 + c(1) * r * (r - 2) * (r - 3) / 2.0 -
           c(2) * r * (r - 1) * (r - 3) / 2.0 + c(3) * r * (r - 1) * (r - 2) / 6.0;
  }
  std::vector<double> compensation;  // at x = xa + k step, from xa to aft of the whole profile
  double compensation_step = 0.0;
  void tabulate_compensation() {
    compensation.clear();
    if (P.stern == 0.0) return;  // the reference itself
    constexpr int nodes = 384;
    const double xa = P.pmb_aft * L, x_end = 1.05 * L;
    compensation_step = (x_end - xa) / (nodes - 1);
    double last = 1.0;
    for (int k = 0; k < nodes; ++k) {
      const double x = xa + k * compensation_step;
      const double a = station_area(x, P.stern);
      // Aft of the whole underwater profile there is no area to keep: hold the last ratio.
      if (a > 1e-10) last = station_area(x, 0.0) / a;
      compensation.push_back(last);
    }
  }
};

void check(const TankerParameters& p) {
  const auto bad = [](const std::string& what) {
    throw std::invalid_argument("tanker parameters: " + what);
  };
  if (!(p.lpp > 0.0 && p.lpp < 1000.0)) bad("lpp must be in (0, 1000) m");
  if (!(p.lpp_over_beam >= 3.0 && p.lpp_over_beam <= 12.0)) bad("Lpp/B must be in [3, 12]");
  if (!(p.beam_over_draft >= 1.5 && p.beam_over_draft <= 6.0)) bad("B/T must be in [1.5, 6]");
  if (!(p.stern >= 0.0 && p.stern <= 1.0)) bad("stern must be in [0, 1] (0 = V, 1 = U)");
  if (!(p.pmb_fwd > 0.1 && p.pmb_fwd < 0.5 && p.pmb_aft > 0.5 && p.pmb_aft < 0.85))
    bad("the parallel middle body must lie within x/Lpp 0.1 to 0.85 around midship");
  if (p.poles_u < 6 || p.poles_v < 6) bad("at least 6 poles per direction");
}

}  // namespace

Point3 tanker_shape(const TankerParameters& parameters, int patch, double u, double v) {
  check(parameters);
  const double L = parameters.lpp, B = L / parameters.lpp_over_beam,
               T = B / parameters.beam_over_draft;
  return Shape(parameters, L, B, T).at(patch, u, v);
}

HullSurface generate_tanker(const TankerParameters& parameters) {
  check(parameters);
  const double L = parameters.lpp, B = L / parameters.lpp_over_beam,
               T = B / parameters.beam_over_draft;
  const Shape shape(parameters, L, B, T);
  constexpr int rows = 121, cols = 71;
  SurfaceFitOptions opt;
  for (int i = 0; i < rows; ++i) opt.params_u.push_back(static_cast<double>(i) / (rows - 1));
  for (int j = 0; j < cols; ++j) opt.params_v.push_back(static_cast<double>(j) / (cols - 1));
  // Uniform clamped knots: one layout for every generated hull.
  const auto uniform = [](int degree, int count) {
    std::vector<double> k(static_cast<size_t>(degree + 1), 0.0);
    for (int i = 1; i < count - degree; ++i) k.push_back(static_cast<double>(i) / (count - degree));
    k.insert(k.end(), static_cast<size_t>(degree + 1), 1.0);
    return k;
  };
  opt.knots_u = uniform(3, parameters.poles_u);
  opt.knots_v = uniform(3, parameters.poles_v);
  HullSurface hull;
  hull.lpp = L;
  hull.draft = T;
  hull.half_body = true;
  hull.name = "tanker (stern " + std::to_string(parameters.stern) + ")";
  for (int patch = 0; patch < 2; ++patch) {
    PointGrid g;
    g.rows = rows;
    g.cols = cols;
    for (int i = 0; i < rows; ++i)
      for (int j = 0; j < cols; ++j)
        g.points.push_back(shape.at(patch, opt.params_u[static_cast<size_t>(i)],
                                    opt.params_v[static_cast<size_t>(j)]));
    Surface s = approximate(g, 3, 3, parameters.poles_u, parameters.poles_v, opt);
    // Keep the centreplane edges exactly on y = 0 (round-off of the fit otherwise leaves 1e-17).
    for (int i = 0; i < s.count_u; ++i) s.pole(i, 0).y() = 0.0;
    const int end = patch == 0 ? 0 : s.count_u - 1;
    for (int j = 0; j < s.count_v; ++j) s.pole(end, j).y() = 0.0;
    hull.patches.push_back({std::move(s), {}});
  }
  // u runs aft and v upwards: su x sv points to port on the starboard side; flip to outward.
  for (Patch& p : hull.patches) {
    Surface& s = p.surface;
    const Surface copy = s;
    for (int i = 0; i < s.count_u; ++i)
      for (int j = 0; j < s.count_v; ++j) s.pole(i, j) = copy.pole(i, s.count_v - 1 - j);
  }
  return hull;
}

}  // namespace hullopt::nurbs
