#include "hullopt/selfprop/blade_element.hpp"

#include <fmt/format.h>
#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "hullopt/selfprop/roots.hpp"

namespace hullopt::selfprop {

namespace {

constexpr double pi = std::numbers::pi;

double table(const std::vector<double>& x, const std::vector<double>& y, double at) {
  if (at <= x.front()) return y.front();
  if (at >= x.back()) return y.back();
  const auto it = std::upper_bound(x.begin(), x.end(), at);
  const std::size_t i = static_cast<std::size_t>(it - x.begin());
  const double t = (at - x[i - 1]) / (x[i] - x[i - 1]);
  return y[i - 1] + t * (y[i] - y[i - 1]);
}

double outline(double x) {
  return std::sqrt(std::max(0.0, 1.0 - x)) * (0.5 + x);
}

}  // namespace

BladeSections default_blade_sections(const PropellerGeometry& g) {
  validate(g);
  BladeSections s;
  const int m = 41;
  const double xh = g.hub_ratio;
  // ∫ outline from hub to tip (Simpson on a fine grid), for the area scale.
  double integral = 0.0;
  const int q = 400;
  for (int i = 0; i <= q; ++i) {
    const double x = xh + (1.0 - xh) * i / q;
    const double w = (i == 0 || i == q) ? 1.0 : (i % 2 == 1 ? 4.0 : 2.0);
    integral += w * outline(x);
  }
  integral *= (1.0 - xh) / (3.0 * q);
  // Z ∫ c dr = Ae/Ao π R² with c = k D outline(r/R): k = (Ae/Ao) π / (2 Z ∫ outline d(r/R)).
  const double k = g.ae_a0 * pi / (2.0 * g.blades * integral);
  for (int i = 0; i < m; ++i) {
    const double x = xh + (1.0 - xh) * i / (m - 1);
    s.r.push_back(x);
    s.chord.push_back(k * outline(x));
    s.pitch.push_back(g.p_d);
  }
  return s;
}

void validate(const BladeSections& s) {
  auto fail = [](const std::string& m) { throw PropellerError("blade sections: " + m); };
  if (s.r.size() < 2 || s.chord.size() != s.r.size() || s.pitch.size() != s.r.size()) {
    fail("r, chord and pitch need the same number (at least 2) of values");
  }
  for (std::size_t i = 0; i < s.r.size(); ++i) {
    if (!(s.r[i] >= 0.0 && s.r[i] <= 1.0)) fail("r/R must lie in [0, 1]");
    if (i > 0 && !(s.r[i] > s.r[i - 1])) fail("r/R must increase");
    if (!(s.chord[i] >= 0.0) || !std::isfinite(s.chord[i])) fail("chord must be >= 0");
    if (!(s.pitch[i] > 0.0) || !std::isfinite(s.pitch[i])) fail("pitch must be positive");
  }
  if (!(s.lift_slope > 0.0) || !std::isfinite(s.lift_slope)) fail("lift_slope must be positive");
  if (!(s.drag >= 0.0) || !std::isfinite(s.drag)) fail("drag must be >= 0");
  if (!(s.drag_lift >= 0.0) || !std::isfinite(s.drag_lift)) fail("drag_lift must be >= 0");
  if (!(s.max_lift > 0.0)) fail("max_lift must be positive");
  if (!(std::abs(s.zero_lift_angle) < 0.5)) fail("zero_lift_angle must be within ±0.5 rad");
}

BladeElementModel::BladeElementModel(const PropellerGeometry& g, BladeSections s)
    : geometry_(g), sections_(std::move(s)) {
  selfprop::validate(geometry_);
  selfprop::validate(sections_);
}

double BladeElementModel::chord(double x) const {
  return table(sections_.r, sections_.chord, x);
}
double BladeElementModel::pitch(double x) const {
  return table(sections_.r, sections_.pitch, x);
}

SectionLoad BladeElementModel::section(double r, SectionInflow in, double n, double rho) const {
  const PropellerGeometry& g = geometry_;
  const BladeSections& s = sections_;
  const double d = g.diameter, z = g.blades;
  const double x = r / g.radius();
  const double c = chord(x) * d;
  const double beta = std::atan(pitch(x) * d / (2.0 * pi * r));
  const double omega_r = 2.0 * pi * n * r;
  struct State {
    double gamma_new, ua, ut, wa, vt, w, phi, alpha, cl;
  };
  auto state = [&](double gamma) {
    State st{};
    st.ut = z * gamma / (4.0 * pi * r);
    st.vt = omega_r - in.tangential - st.ut;
    const double pt = z * rho * gamma * st.vt / (2.0 * pi * r);
    const double disc = in.axial * in.axial + 2.0 * pt / rho;
    // Beyond the momentum limit (a braking load larger than the stream can take) the wake stalls.
    st.ua = disc > 0.0 ? 0.5 * (-in.axial + std::sqrt(disc)) : -0.5 * in.axial;
    st.wa = in.axial + st.ua;
    st.w = std::hypot(st.wa, st.vt);
    st.phi = std::atan2(st.wa, st.vt);
    st.alpha = beta - st.phi;
    const double cl =
        std::clamp(s.lift_slope * (st.alpha - s.zero_lift_angle), -s.max_lift, s.max_lift);
    st.gamma_new = 0.5 * c * st.w * cl;
    st.cl = cl;
    return st;
  };
  auto residual = [&](double gamma) { return state(gamma).gamma_new - gamma; };

  double gamma = 0.0;
  const double w0 = std::hypot(in.axial, omega_r - in.tangential);
  const double scale = 0.05 * c * w0 * s.lift_slope + 1e-300;
  if (c > 0.0 && w0 > 0.0) {
    const double f0 = residual(0.0);
    if (f0 != 0.0) {
      const double dir = f0 > 0.0 ? 1.0 : -1.0;
      double a = 0.0, step = scale;
      bool found = false;
      for (int k = 0; k < 100 && !found; ++k, step *= 2.0) {
        const double b = dir * step;
        if ((residual(b) > 0.0) != (f0 > 0.0)) {
          gamma = brent_root(residual, std::min(a, b), std::max(a, b), 1e-12 * scale);
          found = true;
        }
        a = b;
      }
      if (!found) {
        throw PropellerError(
            fmt::format("blade section at r = {:.4g} m: no circulation balances the section lift "
                        "(inflow {:.4g}, {:.4g} m/s, n {:.4g} 1/s)",
                        r, in.axial, in.tangential, n));
      }
    }
  }
  const State st = state(gamma);
  const double drag = 0.5 * rho * st.w * st.w * c * (s.drag + s.drag_lift * st.cl * st.cl);
  SectionLoad out;
  out.circulation = gamma;
  out.thrust_per_area = z * (rho * gamma * st.vt - drag * std::sin(st.phi)) / (2.0 * pi * r);
  out.torque_per_area = z * (rho * gamma * st.wa + drag * std::cos(st.phi)) / (2.0 * pi);
  out.induced_axial = st.ua;
  out.induced_tangential = st.ut;
  out.angle_of_attack = st.alpha;
  return out;
}

SectionLoad BladeElementModel::section_at(double r, SectionInflow in, double ua, double ut,
                                          double n, double rho) const {
  const PropellerGeometry& g = geometry_;
  const BladeSections& s = sections_;
  const double z = g.blades;
  const double x = r / g.radius();
  const double c = chord(x) * g.diameter;
  const double beta = std::atan(pitch(x) * g.diameter / (2.0 * pi * r));
  const double vt = 2.0 * pi * n * r - in.tangential - ut;
  const double wa = in.axial + ua;
  const double w = std::hypot(wa, vt);
  const double phi = std::atan2(wa, vt);
  const double alpha = beta - phi;
  const double cl = std::clamp(s.lift_slope * (alpha - s.zero_lift_angle), -s.max_lift, s.max_lift);
  const double gamma = 0.5 * c * w * cl;
  const double drag = 0.5 * rho * w * w * c * (s.drag + s.drag_lift * cl * cl);
  SectionLoad out;
  out.circulation = gamma;
  out.thrust_per_area = z * (rho * gamma * vt - drag * std::sin(phi)) / (2.0 * pi * r);
  out.torque_per_area = z * (rho * gamma * wa + drag * std::cos(phi)) / (2.0 * pi);
  out.induced_axial = ua;
  out.induced_tangential = ut;
  out.angle_of_attack = alpha;
  return out;
}

DiskCoefficients BladeElementModel::open_water(double j, int radial_panels) const {
  if (radial_panels < 1) throw PropellerError("open water: at least one radial panel is needed");
  const PropellerGeometry& g = geometry_;
  const double d = g.diameter, n = 1.0, rho = 1.0;
  const SectionInflow in{j * n * d, 0.0};
  const double rh = g.hub_radius(), rp = g.radius();
  double t = 0.0, q = 0.0;
  for (int i = 0; i < radial_panels; ++i) {
    const double ri = rh + (rp - rh) * i / radial_panels;
    const double ro = rh + (rp - rh) * (i + 1) / radial_panels;
    const SectionLoad l = section(0.5 * (ri + ro), in, n, rho);
    const double area = pi * (ro * ro - ri * ri);
    t += l.thrust_per_area * area;
    q += l.torque_per_area * area;
  }
  return {t / (rho * n * n * std::pow(d, 4)), q / (rho * n * n * std::pow(d, 5))};
}

Calibration calibrate(BladeSections& sections, const PropellerGeometry& g,
                      const OpenWaterModel& target, int radial_panels, double j_min, double j_max,
                      int points) {
  if (!(j_max > j_min) || !(j_min >= 0.0) || points < 4) {
    throw PropellerError("calibration: need 0 <= j_min < j_max and at least 4 points");
  }
  std::vector<double> js(static_cast<std::size_t>(points));
  for (int i = 0; i < points; ++i)
    js[static_cast<std::size_t>(i)] = j_min + (j_max - j_min) * i / (points - 1);
  using Vec = Eigen::Matrix<double, 5, 1>;
  using Mat = Eigen::Matrix<double, 5, 5>;
  // Parameters: lift slope, α_0, C_D0, C_D2, pitch factor; bounds keep them physical. The pitch
  // factor is held at 1: freed, it trades against α_0 (on B4-43 it ran to its bound 0.7 with
  // α_0 −7.6° for a K_T fit no better than at 1).
  Vec lo, hi;
  lo << 0.5, -0.3, 0.0, 0.0, 1.0;
  hi << 4.0 * pi, 0.3, 0.1, 0.5, 1.0;
  auto with = [&](const Vec& p) {
    BladeSections s = sections;
    s.lift_slope = p[0];
    s.zero_lift_angle = p[1];
    s.drag = p[2];
    s.drag_lift = p[3];
    for (double& v : s.pitch) v *= p[4];
    return s;
  };
  auto residuals = [&](const Vec& p) {
    const BladeElementModel m(g, with(p));
    Eigen::VectorXd r(2 * points);
    for (int i = 0; i < points; ++i) {
      const double j = js[static_cast<std::size_t>(i)];
      const DiskCoefficients k = m.open_water(j, radial_panels);
      r[2 * i] = k.kt - target.kt(j);
      r[2 * i + 1] = 10.0 * (k.kq - target.kq(j));
    }
    return r;
  };
  Vec p;
  p << sections.lift_slope, sections.zero_lift_angle, sections.drag, sections.drag_lift, 1.0;
  p = p.cwiseMax(lo).cwiseMin(hi);
  Eigen::VectorXd r = residuals(p);
  double cost = r.squaredNorm(), lambda = 1e-3;
  Vec h;
  h << 1e-5, 1e-6, 1e-6, 1e-6, 1e-6;
  for (int it = 0; it < 200; ++it) {
    Eigen::MatrixXd jac(r.size(), 5);
    for (int k = 0; k < 5; ++k) {
      Vec q = p;
      q[k] += h[k];
      jac.col(k) = (residuals(q) - r) / h[k];
    }
    const Mat jtj = jac.transpose() * jac;
    const Vec jtr = jac.transpose() * r;
    bool improved = false;
    for (int tries = 0; tries < 20 && !improved; ++tries) {
      Mat a = jtj;
      a.diagonal() += lambda * jtj.diagonal().cwiseMax(1e-12);
      const Vec step = a.ldlt().solve(-jtr);
      const Vec trial = (p + step).cwiseMax(lo).cwiseMin(hi);
      const Eigen::VectorXd rt = residuals(trial);
      const double ct = rt.squaredNorm();
      if (ct < cost) {
        const double gain = cost - ct;
        p = trial;
        r = rt;
        lambda = std::max(lambda / 3.0, 1e-9);
        improved = true;
        if (gain <= 1e-14 * cost) it = 1000;  // converged
        cost = ct;
      } else {
        lambda *= 4.0;
      }
    }
    if (!improved) break;
  }
  sections = with(p);
  Calibration c;
  c.lift_slope = p[0];
  c.zero_lift_angle = p[1];
  c.drag = p[2];
  c.drag_lift = p[3];
  c.pitch_factor = p[4];
  c.j_min = j_min;
  c.j_max = j_max;
  c.points = points;
  for (int i = 0; i < points; ++i) {
    const double et = std::abs(r[2 * i]), eq = std::abs(r[2 * i + 1]) / 10.0;
    c.kt_rms += et * et;
    c.kq_rms += eq * eq;
    c.kt_max = std::max(c.kt_max, et);
    c.kq_max = std::max(c.kq_max, eq);
  }
  c.kt_rms = std::sqrt(c.kt_rms / points);
  c.kq_rms = std::sqrt(c.kq_rms / points);
  if (!(c.kt_rms < 0.05)) {
    throw PropellerError(fmt::format(
        "calibration of the blade sections to '{}' failed: K_T rms error {:.3g} (give blade "
        "sections closer to the propeller, or the prescribed model)",
        target.describe(), c.kt_rms));
  }
  return c;
}

double PanelDisk::theta(int it) const {
  return (it + 0.5) * 2.0 * pi / n_theta;
}
double PanelDisk::radius(const PropellerGeometry& g, int ir) const {
  return g.hub_radius() + (ir + 0.5) * (g.radius() - g.hub_radius()) / n_r;
}
double PanelDisk::area(const PropellerGeometry& g, int ir) const {
  const double rh = g.hub_radius(), rp = g.radius();
  const double ri = rh + (rp - rh) * ir / n_r, ro = rh + (rp - rh) * (ir + 1) / n_r;
  return (ro * ro - ri * ri) * pi / n_theta;
}

DiskSolution solve_disk(const BladeElementModel& model, const PanelDisk& panels,
                        std::span<const SectionInflow> inflow, double n, double rho) {
  if (panels.n_theta < 1 || panels.n_r < 1 || inflow.size() != panels.size()) {
    throw PropellerError("panel disk: one inflow per panel is needed");
  }
  const PropellerGeometry& g = model.geometry();
  DiskSolution out;
  out.load.resize(panels.size());
  for (int ir = 0; ir < panels.n_r; ++ir) {
    const double r = panels.radius(g, ir), a = panels.area(g, ir);
    for (int it = 0; it < panels.n_theta; ++it) {
      const std::size_t p = static_cast<std::size_t>(it + panels.n_theta * ir);
      out.load[p] = model.section(r, inflow[p], n, rho);
      out.thrust += out.load[p].thrust_per_area * a;
      out.torque += out.load[p].torque_per_area * a;
    }
  }
  return out;
}

}  // namespace hullopt::selfprop
