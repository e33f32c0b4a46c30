#include "hullopt/selfprop/vortex_induction.hpp"

#include <fmt/format.h>
#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace hullopt::selfprop {

namespace {

constexpr double pi = std::numbers::pi;
using Vec3 = Eigen::Vector3d;

// Straight vortex segment A → B of unit circulation at P; zero within a tiny core (a point on
// the line) so that the sum stays finite off the panel centres.
Vec3 segment(const Vec3& p, const Vec3& a, const Vec3& b, double core2) {
  const Vec3 r0 = b - a, r1 = p - a, r2 = p - b;
  const Vec3 c = r1.cross(r2);
  const double c2 = c.squaredNorm();
  if (c2 <= core2 * r0.squaredNorm()) return Vec3::Zero();
  const double k = r0.dot(r1 / r1.norm() - r2 / r2.norm()) / (4.0 * pi * c2);
  return k * c;
}

// Semi-infinite line from A along the unit vector e (sense: away from A), unit circulation.
Vec3 semi_infinite(const Vec3& p, const Vec3& a, const Vec3& e, double core2) {
  const Vec3 r1 = p - a;
  const Vec3 c = e.cross(r1);
  const double c2 = c.squaredNorm();
  if (c2 <= core2) return Vec3::Zero();
  return (1.0 + e.dot(r1) / r1.norm()) / (4.0 * pi * c2) * c;
}

Vec3 at(double x, double r, double psi) {
  return {x, r * std::cos(psi), r * std::sin(psi)};
}

}  // namespace

VortexInduction::VortexInduction(const PropellerGeometry& g, const PanelDisk& panels,
                                 VortexWakeSettings w)
    : geometry_(g), panels_(panels), wake_(w) {
  validate(geometry_);
  if (panels_.n_theta < 1 || panels_.n_r < 1) {
    throw PropellerError("vortex induction: the panel disk needs at least 1 x 1 panels");
  }
  if (w.sub_angles < 2 || w.sub_angles % 2 != 0 || !(w.length > 0.0) || !(w.first_step > 0.0) ||
      !(w.growth >= 1.0)) {
    throw PropellerError(
        "vortex induction: sub_angles must be even (>= 2), length, first_step > 0, growth >= 1");
  }
  const Vec3 axis = g.shaft_direction.normalized();
  sense_ = g.spin_axis().dot(axis) < 0.0 ? 1 : -1;
  const double rp = g.radius(), rh = g.hub_radius();
  for (int i = 0; i <= panels_.n_r; ++i) edges_.push_back(rh + (rp - rh) * i / panels_.n_r);
  // Ring planes: midpoints of geometrically growing intervals up to the wake length.
  for (double x = 0.0, dx = w.first_step * rp; x < w.length * rp; dx *= w.growth) {
    const double e = std::min(x + dx, w.length * rp);
    ring_x_.push_back(0.5 * (x + e));
    ring_dx_.push_back(e - x);
    x = e;
  }
  const int nt = panels_.n_theta, nr = panels_.n_r;
  const std::size_t cells = static_cast<std::size_t>(nt) * nr * nr;
  hs_.assign(cells, {});
  ring_.assign(cells, {});
  const double dpsi = 2.0 * pi / nt;
  for (int d = 0; d < nt; ++d) {
    const double psi = d * dpsi;
    const Vec3 tangential(0.0, -std::sin(psi), std::cos(psi));
    for (int i = 0; i < nr; ++i) {
      const Vec3 p = at(0.0, panels_.radius(g, i), psi);
      for (int j = 0; j < nr; ++j) {
        const std::size_t s = (static_cast<std::size_t>(d) * nr + i) * nr + j;
        // Source: panel column 0, radial panel j, sector centred on ψ = 0.
        const double a = edges_[static_cast<std::size_t>(j)];
        const double b = edges_[static_cast<std::size_t>(j + 1)];
        const int k = w.sub_angles;
        const double core2 = 1e-12 * rp * rp;
        Vec3 uh = Vec3::Zero(), ur = Vec3::Zero();
        const Vec3 ex = Vec3::UnitX();
        for (int m = 0; m < k; ++m) {
          const double pm = -0.5 * dpsi + (m + 0.5) * dpsi / k;
          const Vec3 out = at(0.0, b, pm), in = at(0.0, a, pm);
          const double strength = g.blades * (dpsi / k) / (2.0 * pi);
          uh += strength * (segment(p, out, in, core2) - semi_infinite(p, out, ex, core2) +
                            semi_infinite(p, in, ex, core2));
        }
        for (std::size_t q = 0; q < ring_x_.size(); ++q) {
          const double x = ring_x_[q];
          Vec3 u = Vec3::Zero();
          for (int m = 0; m < k; ++m) {
            const double p0 = -0.5 * dpsi + m * dpsi / k, p1 = p0 + dpsi / k;
            u += segment(p, at(x, b, p0), at(x, b, p1), core2);  // outer arc, +φ
            u -= segment(p, at(x, a, p0), at(x, a, p1), core2);  // inner arc, −φ
          }
          u += segment(p, at(x, b, 0.5 * dpsi), at(x, a, 0.5 * dpsi), core2);    // stopping
          u += segment(p, at(x, a, -0.5 * dpsi), at(x, b, -0.5 * dpsi), core2);  // starting
          ur += ring_dx_[q] * u;
        }
        hs_[s] = {uh.x(), uh.dot(tangential)};
        ring_[s] = {ur.x(), ur.dot(tangential)};
      }
    }
  }
}

std::size_t VortexInduction::slot(std::size_t p, std::size_t q) const {
  const int nt = panels_.n_theta, nr = panels_.n_r;
  const int it = static_cast<int>(p) % nt, ir = static_cast<int>(p) / nt;
  const int jt = static_cast<int>(q) % nt, jr = static_cast<int>(q) / nt;
  const int d = ((sense_ * (it - jt)) % nt + nt) % nt;
  return (static_cast<std::size_t>(d) * nr + ir) * nr + jr;
}

InducedVelocity VortexInduction::horseshoe(std::size_t p, std::size_t q) const {
  return hs_[slot(p, q)];
}
InducedVelocity VortexInduction::rings(std::size_t p, std::size_t q) const {
  return ring_[slot(p, q)];
}

void VortexInduction::induced(std::span<const double> gamma, std::span<const double> factor,
                              std::span<double> axial, std::span<double> tangential) const {
  const std::size_t np = panels_.size();
  if (gamma.size() != np || factor.size() != np || axial.size() != np || tangential.size() != np) {
    throw PropellerError("vortex induction: one value per panel is needed");
  }
  for (std::size_t p = 0; p < np; ++p) {
    double ua = 0.0, ut = 0.0;
    for (std::size_t q = 0; q < np; ++q) {
      const std::size_t s = slot(p, q);
      ua += (hs_[s].axial + factor[q] * ring_[s].axial) * gamma[q];
      ut += (hs_[s].tangential + factor[q] * ring_[s].tangential) * gamma[q];
    }
    axial[p] = ua;
    tangential[p] = ut;
  }
}

InducedVelocity VortexInduction::velocity_at(double x, double r, double psi,
                                             std::span<const double> gamma,
                                             std::span<const double> factor) const {
  const PropellerGeometry& g = geometry_;
  const int nt = panels_.n_theta, nr = panels_.n_r, k = wake_.sub_angles;
  const double dpsi = 2.0 * pi / nt, rp = g.radius(), core2 = 1e-12 * rp * rp;
  const Vec3 p = at(x, r, psi), ex = Vec3::UnitX();
  Vec3 u = Vec3::Zero();
  for (int jr = 0; jr < nr; ++jr) {
    const double a = edges_[static_cast<std::size_t>(jr)];
    const double b = edges_[static_cast<std::size_t>(jr + 1)];
    for (int jt = 0; jt < nt; ++jt) {
      const std::size_t q = static_cast<std::size_t>(jt + nt * jr);
      if (gamma[q] == 0.0) continue;
      const double c = sense_ * jt * dpsi;
      Vec3 uh = Vec3::Zero(), ur = Vec3::Zero();
      for (int m = 0; m < k; ++m) {
        const double pm = c - 0.5 * dpsi + (m + 0.5) * dpsi / k;
        const Vec3 out = at(0.0, b, pm), in = at(0.0, a, pm);
        uh += (g.blades * (dpsi / k) / (2.0 * pi)) *
              (segment(p, out, in, core2) - semi_infinite(p, out, ex, core2) +
               semi_infinite(p, in, ex, core2));
      }
      for (std::size_t s = 0; s < ring_x_.size(); ++s) {
        const double xs = ring_x_[s];
        Vec3 v = Vec3::Zero();
        for (int m = 0; m < k; ++m) {
          const double p0 = c - 0.5 * dpsi + m * dpsi / k, p1 = p0 + dpsi / k;
          v += segment(p, at(xs, b, p0), at(xs, b, p1), core2);
          v -= segment(p, at(xs, a, p0), at(xs, a, p1), core2);
        }
        v += segment(p, at(xs, b, c + 0.5 * dpsi), at(xs, a, c + 0.5 * dpsi), core2);
        v += segment(p, at(xs, a, c - 0.5 * dpsi), at(xs, b, c - 0.5 * dpsi), core2);
        ur += ring_dx_[s] * v;
      }
      u += gamma[q] * (uh + factor[q] * ur);
    }
  }
  const Vec3 tangential(0.0, -std::sin(psi), std::cos(psi));
  return {u.x(), u.dot(tangential)};
}

double VortexInduction::wake_factor(double r, SectionInflow in, double ua, double ut,
                                    double n) const {
  const double omega_r = 2.0 * pi * n * r;
  // A wake moving upstream has no moderately-loaded helix; keep the pitch positive.
  const double wa = std::max(in.axial + ua, 1e-3 * std::abs(omega_r));
  return geometry_.blades * (omega_r - in.tangential - ut) / (2.0 * pi * r * wa);
}

DiskSolution solve_disk_vortex(const BladeElementModel& model, const VortexInduction& vi,
                               std::span<const SectionInflow> inflow, double n, double rho,
                               VortexSolveInfo* info) {
  const PanelDisk& panels = vi.panels();
  const std::size_t np = panels.size();
  const auto ni = static_cast<Eigen::Index>(np);
  if (inflow.size() != np) throw PropellerError("panel disk: one inflow per panel is needed");
  const PropellerGeometry& g = model.geometry();
  std::vector<double> radius(np), area(np);
  for (std::size_t p = 0; p < np; ++p) {
    const int ir = static_cast<int>(p) / panels.n_theta;
    radius[p] = panels.radius(g, ir);
    area[p] = panels.area(g, ir);
  }
  // u = H Γ + R σ with σ = f Γ the ring density: linear in the unknowns (Γ, σ); the section
  // lift and the wake pitch f(u) are the two nonlinear residuals, solved together by Newton.
  Eigen::MatrixXd ha(ni, ni), ht(ni, ni), ra(ni, ni), rt(ni, ni);
  for (std::size_t p = 0; p < np; ++p) {
    for (std::size_t q = 0; q < np; ++q) {
      const InducedVelocity h = vi.horseshoe(p, q), r = vi.rings(p, q);
      const auto a = static_cast<Eigen::Index>(p), b = static_cast<Eigen::Index>(q);
      ha(a, b) = h.axial;
      ht(a, b) = h.tangential;
      ra(a, b) = r.axial;
      rt(a, b) = r.tangential;
    }
  }
  // Start: the strip-momentum solution, its circulations and wake pitches.
  const DiskSolution start = solve_disk(model, panels, inflow, n, rho);
  Eigen::VectorXd x(2 * ni);
  for (std::size_t p = 0; p < np; ++p) {
    const SectionLoad& l = start.load[p];
    const auto k = static_cast<Eigen::Index>(p);
    x[k] = l.circulation;
    x[ni + k] = l.circulation *
                vi.wake_factor(radius[p], inflow[p], l.induced_axial, l.induced_tangential, n);
  }
  double gscale = x.head(ni).cwiseAbs().maxCoeff();
  for (std::size_t p = 0; p < np; ++p) {
    const double c = model.chord(radius[p] / g.radius()) * g.diameter;
    gscale = std::max(gscale, 1e-3 * c * std::hypot(inflow[p].axial, 2.0 * pi * n * radius[p]));
  }
  const double sscale = std::max(x.tail(ni).cwiseAbs().maxCoeff(), 1e-300) + gscale / g.radius();
  Eigen::VectorXd ua(ni), ut(ni);
  // Residuals scaled to O(1): (Γ − ½ c W C_L)/gscale, (σ − f Γ)/sscale.
  auto residual = [&](const Eigen::VectorXd& y, Eigen::VectorXd& res) {
    ua = ha * y.head(ni) + ra * y.tail(ni);
    ut = ht * y.head(ni) + rt * y.tail(ni);
    res.resize(2 * ni);
    for (std::size_t p = 0; p < np; ++p) {
      const auto k = static_cast<Eigen::Index>(p);
      res[k] = (y[k] - model.section_at(radius[p], inflow[p], ua[k], ut[k], n, rho).circulation) /
               gscale;
      res[ni + k] =
          (y[ni + k] - vi.wake_factor(radius[p], inflow[p], ua[k], ut[k], n) * y[k]) / sscale;
    }
  };
  Eigen::VectorXd res;
  residual(x, res);
  int it = 0;
  double err = res.cwiseAbs().maxCoeff();
  for (; it < 40 && !(err < 1e-11); ++it) {
    // Jacobian: per panel ∂(½ c W C_L)/∂u and ∂f/∂u by central differences, times ∂u/∂(Γ, σ).
    Eigen::MatrixXd jac = Eigen::MatrixXd::Identity(2 * ni, 2 * ni);
    for (std::size_t p = 0; p < np; ++p) {
      const auto k = static_cast<Eigen::Index>(p);
      const double h = 1e-6 * (std::abs(inflow[p].axial) + 2.0 * pi * std::abs(n) * radius[p]);
      auto gam = [&](double da, double dt) {
        return model.section_at(radius[p], inflow[p], ua[k] + da, ut[k] + dt, n, rho).circulation;
      };
      auto fac = [&](double da, double dt) {
        return vi.wake_factor(radius[p], inflow[p], ua[k] + da, ut[k] + dt, n);
      };
      const double ga = (gam(h, 0.0) - gam(-h, 0.0)) / (2.0 * h);
      const double gt = (gam(0.0, h) - gam(0.0, -h)) / (2.0 * h);
      const double fa = x[k] * (fac(h, 0.0) - fac(-h, 0.0)) / (2.0 * h);
      const double ft = x[k] * (fac(0.0, h) - fac(0.0, -h)) / (2.0 * h);
      jac.row(k).head(ni) -= ga * ha.row(k) + gt * ht.row(k);
      jac.row(k).tail(ni) -= (ga * ra.row(k) + gt * rt.row(k)) * (sscale / gscale);
      jac.row(ni + k).head(ni) -= (fa * ha.row(k) + ft * ht.row(k)) * (gscale / sscale);
      jac(ni + k, k) -= fac(0.0, 0.0) * gscale / sscale;
      jac.row(ni + k).tail(ni) -= fa * ra.row(k) + ft * rt.row(k);
    }
    // In scaled unknowns (Γ/gscale, σ/sscale).
    Eigen::VectorXd step = jac.partialPivLu().solve(-res);
    step.head(ni) *= gscale;
    step.tail(ni) *= sscale;
    const double before = res.norm();
    double lambda = 1.0;
    Eigen::VectorXd trial = x + step, rt_;
    residual(trial, rt_);
    for (int k = 0; k < 12 && !(rt_.norm() < before); ++k) {
      lambda *= 0.5;
      trial = x + lambda * step;
      residual(trial, rt_);
    }
    x = trial;  // ua, ut now belong to x
    res = rt_;
    err = res.cwiseAbs().maxCoeff();
  }
  if (!(err < 1e-8)) {
    throw PropellerError(fmt::format(
        "vortex induction: the panel circulations did not converge (residual {:.3g} after {} "
        "Newton iterations, n {:.4g} 1/s)",
        err, it, n));
  }
  DiskSolution out;
  out.load.resize(np);
  for (std::size_t p = 0; p < np; ++p) {
    const auto k = static_cast<Eigen::Index>(p);
    out.load[p] = model.section_at(radius[p], inflow[p], ua[k], ut[k], n, rho);
    out.thrust += out.load[p].thrust_per_area * area[p];
    out.torque += out.load[p].torque_per_area * area[p];
  }
  if (info != nullptr) {
    info->iterations = it;
    info->residual = err;
  }
  return out;
}

}  // namespace hullopt::selfprop
