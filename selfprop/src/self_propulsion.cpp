#include "hullopt/selfprop/self_propulsion.hpp"

#include "hullopt/selfprop/interactive.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>

namespace hullopt::selfprop {

namespace {

Eigen::Vector3d axis_of(const PropellerGeometry& g) {
  return g.shaft_direction.normalized();
}

double weighted_mean(const DiskCells& disk, const std::vector<double>& v) {
  double s = 0.0;
  for (std::size_t m = 0; m < v.size(); ++m) s += disk.disk_volume[m] * v[m];
  return s / disk.total_volume;
}

}  // namespace

double disk_mean_axial_velocity(const PropellerGeometry& g, const DiskCells& disk,
                                std::span<const Eigen::Vector3d> velocities) {
  const Eigen::Vector3d e = axis_of(g);
  std::vector<double> u(disk.cell.size());
  for (std::size_t m = 0; m < disk.cell.size(); ++m) u[m] = velocities[disk.cell[m]].dot(e);
  return weighted_mean(disk, u);
}

EffectiveInflow effective_inflow(const PropellerGeometry& g, const DiskCells& disk,
                                 std::span<const Eigen::Vector3d> velocities, double thrust,
                                 double rho, double speed) {
  const Eigen::Vector3d e = axis_of(g);
  const HoughOrdway load(g, disk.thickness, thrust, 0.0);
  EffectiveInflow out;
  const std::size_t nd = disk.cell.size();
  out.u_total.resize(nd);
  out.u_induced.resize(nd);
  out.u_effective.resize(nd);
  const double q = rho * speed * speed;
  for (std::size_t m = 0; m < nd; ++m) {
    const double ut =
        disk.upstream.empty()
            ? velocities[disk.cell[m]].dot(e)
            : 0.5 * (velocities[disk.upstream[m]].dot(e) + velocities[disk.downstream[m]].dot(e));
    const double tau = load.axial(disk.radius[m]) * disk.thickness / q;  // τ/(ρU²)
    // A reversed or stalled cell (ut ≤ 0) gets no induced part rather than a singular one.
    const double up = ut > 1e-6 ? tau / (2.0 * ut) : 0.0;
    out.u_total[m] = ut;
    out.u_induced[m] = up;
    out.u_effective[m] = ut - up;
  }
  out.mean_total = weighted_mean(disk, out.u_total);
  out.mean_effective = weighted_mean(disk, out.u_effective);
  return out;
}

double rate_for_thrust(const OpenWaterModel& ow, double thrust, double va, double rho,
                       double diameter) {
  if (!(va > 0.0)) {
    throw PropellerError(fmt::format("advance speed {:.4g} m/s at the disk is not positive", va));
  }
  const double j = j_from_kt_over_j2(ow, thrust / (rho * va * va * diameter * diameter));
  return va / (j * diameter);
}

SelfPropulsionResult run_self_propulsion(FlowModel& flow, const Propeller& prop,
                                         const Conditions& c, const Settings& s,
                                         const Progress& progress) {
  auto say = [&](const std::string& m) {
    if (progress) progress(m);
  };
  if (!prop.open_water)
    throw PropellerError("propeller '" + prop.name + "' has no open-water model");
  if (!(c.reynolds > 0.0) || !(c.rho > 0.0) || !(c.nu > 0.0) || !(c.nu_ship > 0.0) ||
      !(c.scale_ratio > 0.0)) {
    throw PropellerError(
        "self-propulsion: Rn, rho, nu, nu_ship and the scale ratio must be positive");
  }
  if (s.iterations_per_update < 1 || s.max_updates < 1 || !(s.disk_thickness_ratio > 0.0)) {
    throw PropellerError(
        "self-propulsion: iterations per update, updates and the disk thickness must be positive");
  }
  if (!(s.load_relaxation > 0.0 && s.load_relaxation <= 1.0)) {
    throw PropellerError(fmt::format("self-propulsion: the load relaxation {} must be in (0, 1]",
                                     s.load_relaxation));
  }
  const PropellerGeometry& g = prop.geometry;
  validate(g);
  const OpenWaterModel& ow = *prop.open_water;
  SelfPropulsionResult r;
  r.propeller = prop.name + ": " + ow.describe();
  r.lpp = flow.reference_length();
  r.speed = c.reynolds * c.nu / r.lpp;
  r.rho = c.rho;
  r.s0 = flow.wetted_surface();
  r.diameter = g.diameter;
  const double d = g.diameter, rho = c.rho, u0 = r.speed;
  const double qs = 0.5 * rho * u0 * u0 * r.s0;
  const double to_nd = r.lpp / (rho * u0 * u0);

  DiskCells disk = find_disk_cells(
      g, s.disk_thickness_ratio * d,
      CellSet{flow.cell_centres(), flow.cell_volumes(), flow.cell_half_extents()}, s.disk_samples);
  if (disk.cell.empty()) {
    throw PropellerError(fmt::format(
        "propeller disk (centre {:.4g}, {:.4g}, {:.4g} m, D {:.4g} m) covers no grid cell: check "
        "the propeller position against the grid",
        g.centre.x(), g.centre.y(), g.centre.z(), d));
  }

  attach_inflow_sampling(disk, g, flow.cell_centres(), flow.cell_volumes(),
                         s.inflow_sampling_offset * d);

  // Towed state.
  say("towed flow");
  flow.set_body_force({});
  const FlowStep tow = flow.iterate(s.towed_iterations);
  r.towed_iterations = tow.iterations;
  r.towed_converged = tow.converged;
  r.ct_tow = flow.resistance_coefficient();
  r.rt_tow = r.ct_tow * qs;
  const Eigen::Vector3d e = axis_of(g);
  std::vector<double> u_nominal(disk.cell.size());
  {
    const auto vel = flow.cell_velocities();
    for (std::size_t m = 0; m < disk.cell.size(); ++m) u_nominal[m] = vel[disk.cell[m]].dot(e);
  }
  r.one_minus_wn = weighted_mean(disk, u_nominal);

  // Skin-friction correction (Eq. 17); ship Rn from Froude scaling.
  r.cf0_model = ittc57(c.reynolds);
  // λ = 1: no extrapolation, the ship is the model (SFC = −½ρU²S0 ΔC_F).
  const double rn_ship = c.scale_ratio == 1.0
                             ? c.reynolds
                             : c.reynolds * std::pow(c.scale_ratio, 1.5) * c.nu / c.nu_ship;
  r.cf0_ship = ittc57(rn_ship);
  r.form_factor = c.form_factor.value_or(r.ct_tow / r.cf0_model);
  r.delta_cf = c.delta_cf;
  r.sfc =
      skin_friction_correction(rho, u0, r.s0, r.form_factor, r.cf0_model, r.cf0_ship, c.delta_cf);
  const double t0 = r.rt_tow - r.sfc;
  say(fmt::format("towed: C_T {:.5g} (R_T {:.5g} N), 1 - w_n {:.4f}, SFC {:.5g} N", r.ct_tow,
                  r.rt_tow, r.one_minus_wn, r.sfc));
  if (!(t0 > 0.0)) {
    throw PropellerError(fmt::format(
        "the towed resistance {:.5g} N less the skin-friction correction {:.5g} N leaves no thrust "
        "to find: check the scale ratio, the form factor and delta C_F",
        r.rt_tow, r.sfc));
  }

  // Start: thrust = towed resistance less SFC (t = 0) at the nominal advance speed.
  double n = rate_for_thrust(ow, t0, u0 * r.one_minus_wn, rho, d);
  const double j_end = ow.j_zero_thrust();
  auto thrust_at = [&](double rate, double va) {
    const double j = std::clamp(va / (rate * d), 0.0, j_end);
    return std::array<double, 3>{j, rho * rate * rate * std::pow(d, 4) * ow.kt(j),
                                 rho * rate * rate * std::pow(d, 5) * ow.kq(j)};
  };

  // The interactive model: blade sections (calibrated to the open-water curves on the same
  // radial panels) solved panel by panel in the local effective inflow.
  r.model = s.propeller_model;
  std::optional<InteractiveDisk> panels;
  if (s.propeller_model == PropellerModel::Interactive) {
    BladeSections bs = prop.sections ? *prop.sections : default_blade_sections(g);
    if (prop.calibrate_sections) {
      r.calibration = calibrate(bs, g, ow, s.panels_r, 0.1 * j_end, 0.9 * j_end, 12);
      say(fmt::format(
          "interactive propeller: sections fitted to {} (K_T rms {:.2g}, K_Q rms "
          "{:.2g}): lift slope {:.4g}/rad, alpha_0 {:.3g} deg, C_D {:.3g} + {:.3g} "
          "C_L^2",
          ow.describe(), r.calibration->kt_rms, r.calibration->kq_rms, r.calibration->lift_slope,
          r.calibration->zero_lift_angle * 180 / std::numbers::pi, r.calibration->drag,
          r.calibration->drag_lift));
    }
    panels.emplace(BladeElementModel(g, std::move(bs)), PanelDisk{s.panels_theta, s.panels_r}, disk,
                   flow.cell_centres(), s.induction);
    r.induction = s.induction;
  }

  double thrust_on_disk = 0.0;  // the thrust of the body force now in the flow
  double torque_on_disk = 0.0;
  BodyForce applied;
  EffectiveInflow inflow;
  // Effective inflow of the flow as it is now, less the induction of the load in it.
  auto read_inflow = [&] {
    if (panels) {
      panels->read_inflow(flow.cell_velocities(), u0);
    } else {
      inflow = effective_inflow(g, disk, flow.cell_velocities(), thrust_on_disk, rho, u0);
    }
  };
  auto mean_effective = [&] { return panels ? panels->mean_effective() : inflow.mean_effective; };
  // J, T, Q at rate n in the inflow read last.
  auto evaluate = [&](double rate) {
    if (!panels) return thrust_at(rate, u0 * inflow.mean_effective);
    const DiskSolution sol = panels->solve(rate, rho);
    return std::array<double, 3>{u0 * panels->mean_effective() / (rate * d), sol.thrust,
                                 sol.torque};
  };
  std::array<double, 3> op{};
  double n_run = n;  // the rate the flow has been computed with
  for (int update = 1; update <= s.max_updates; ++update) {
    // Propeller performance at the current effective inflow, then the body force.
    read_inflow();
    op = evaluate(n);
    // Under-relaxed load (ω = load_relaxation after the first update): the flow lags the load,
    // and a new load in full can overshoot the ship point from update to update.
    const double w = update == 1 ? 1.0 : s.load_relaxation;
    const double t_apply = w == 1.0 ? op[1] : thrust_on_disk + w * (op[1] - thrust_on_disk);
    torque_on_disk = w == 1.0 ? op[2] : torque_on_disk + w * (op[2] - torque_on_disk);
    applied =
        panels ? panels->apply(panels->solve(n, rho), flow.cell_centres().size(),
                               flow.cell_volumes(), u0, w)
               : hough_ordway_body_force(g, disk, flow.cell_centres().size(), flow.cell_centres(),
                                         flow.cell_volumes(), t_apply, torque_on_disk);
    std::vector<Eigen::Vector3d> f_nd(applied.density.size());
    for (std::size_t i = 0; i < f_nd.size(); ++i) f_nd[i] = applied.density[i] * to_nd;
    flow.set_body_force(std::move(f_nd));
    thrust_on_disk = t_apply;
    n_run = n;
    // All of an update's iterations run: the solver's own stop test, met by the towed flow
    // already, would end each call after an iteration or two, before the new load has moved the
    // flow (the loop's flow-settled test needs iterations, not calls).
    FlowStep step;
    while (step.iterations < s.iterations_per_update) {
      const FlowStep part = flow.iterate(s.iterations_per_update - step.iterations);
      if (part.iterations <= 0) break;
      step.iterations += part.iterations;
      step.converged = part.converged;
    }
    r.sp_iterations += step.iterations;

    read_inflow();
    const double va = u0 * mean_effective();
    op = evaluate(n);
    r.rt_sp = flow.resistance_coefficient() * qs;
    const double residual = op[1] - (r.rt_sp - r.sfc);
    const double kt = op[1] / (rho * n * n * std::pow(d, 4));
    const double kq = op[2] / (rho * n * n * std::pow(d, 5));
    r.history.push_back({r.sp_iterations, n, op[0], op[1], op[2], r.rt_sp, residual, va, kt, kq});
    r.updates = update;

    // Next rate: a Newton step on g(n) = T − (R_T(SP) − SFC) with a model slope instead of a
    // secant. R_T(SP) of an unconverged flow is noisy and still drifting, which makes secant
    // slopes and brackets from earlier updates wrong; the model slope is not: at fixed V_A,
    // dT/dn from the open-water curve, and R_T(SP) follows T by the thrust deduction, so
    // dg/dn = (1 − t) dT/dn with t from the current point (held in [0, 0.5]).
    const double t_hat = std::clamp(1.0 - t0 / op[1], 0.0, 0.5);
    const double slope =
        (1.0 - t_hat) * (evaluate(1.001 * n)[1] - evaluate(0.999 * n)[1]) / (0.002 * n);
    const double limit = s.max_rate_step * n;
    double next = slope > 0.0 ? n - std::clamp(residual / slope, -limit, limit) : n;
    if (!(next > 0.0)) next = 0.5 * n;

    // Flow settling: the spread of R_T(SP), K_T, K_Q over the updates of the last flow_window
    // iterations (the window reaches back to the first update at or before its start).
    std::size_t first = r.history.size() - 1;
    while (first > 0 && r.history[first].flow_iterations > r.sp_iterations - s.flow_window) --first;
    double spread = 0.0;
    const UpdateRecord& now = r.history.back();
    for (std::size_t k = first; k + 1 < r.history.size(); ++k) {
      const UpdateRecord& u = r.history[k];
      spread = std::max({spread, std::abs(u.rt_sp - now.rt_sp) / std::abs(now.rt_sp),
                         std::abs(u.kt - now.kt) / std::abs(now.kt),
                         std::abs(u.kq - now.kq) / std::abs(now.kq)});
    }
    const int span =
        r.sp_iterations -
        (first + 1 < r.history.size() ? r.history[first].flow_iterations : r.sp_iterations);
    r.balance_error = residual / op[1];
    r.rate_change = (next - n) / n;
    r.flow_change = spread;
    r.flow_window_iterations = span;
    say(
        fmt::format("update {:3d} ({:5d} its): n {:.5g} 1/s, J {:.4f}, T {:.5g} N, R_T(SP) {:.5g} "
                    "N, balance {:+.2e}, dn/n {:+.2e}, flow spread {:.2e} over {} its",
                    update, r.sp_iterations, n, op[0], op[1], r.rt_sp, r.balance_error,
                    r.rate_change, spread, span));
    const bool force_ok = std::abs(residual) <= s.force_tolerance * op[1];
    const bool rate_ok = std::abs(next - n) <= s.rate_tolerance * n;
    // Settled: the band holds over a full window, or the solver's own steady-state test passed
    // (it then stops after an iteration or so) and nothing moved since the last update.
    const bool flow_ok = spread <= s.flow_tolerance &&
                         (span >= s.flow_window || (step.converged && r.history.size() >= 2));
    if (update >= s.min_updates && force_ok && rate_ok && flow_ok) {
      r.converged = true;
      break;
    }
    n = next;
  }

  n = n_run;
  r.n = n;
  r.j = op[0];
  r.thrust = op[1];
  r.torque = op[2];
  r.kt = r.thrust / (rho * n * n * std::pow(d, 4));
  r.kq = r.torque / (rho * n * n * std::pow(d, 5));
  r.ct_sp = r.rt_sp / qs;
  r.one_minus_we = mean_effective();
  r.thrust_open_water = thrust_at(n, u0 * r.one_minus_we)[1];
  r.axial_scale = applied.axial_scale;
  r.tangential_scale = applied.tangential_scale;
  r.factors = propulsive_factors(ow, r.kt, r.kq, n, d, u0, r.rt_tow, r.sfc, r.thrust, r.torque);

  const auto vel = flow.cell_velocities();
  const auto centres = flow.cell_centres();
  const Eigen::Vector3d spin = g.spin_axis();
  r.disk.resize(disk.cell.size());
  for (std::size_t m = 0; m < disk.cell.size(); ++m) {
    const std::size_t cell = disk.cell[m];
    DiskSample& ds = r.disk[m];
    ds.position = centres[cell];
    ds.radius = disk.radius[m];
    ds.theta = disk.theta[m];
    ds.volume = disk.disk_volume[m];
    ds.u_nominal = u_nominal[m];
    ds.u_total = panels ? panels->u_total()[m] : inflow.u_total[m];
    ds.u_induced = panels ? panels->u_induced()[m] : inflow.u_induced[m];
    ds.u_effective = panels ? panels->u_effective()[m] : inflow.u_effective[m];
    ds.f_axial = applied.density[cell].dot(e);
    Eigen::Vector3d rad = centres[cell] - g.centre;
    rad -= rad.dot(e) * e;
    ds.tangential_velocity = rad.norm() > 0.0 ? vel[cell].dot(spin.cross(rad.normalized())) : 0.0;
  }
  say(fmt::format(
      "self-propelled{}: n {:.5g} 1/s, J {:.4f}, K_T {:.4f}, 10K_Q {:.4f}, 1 - t {:.4f}, "
      "1 - w_T {:.4f}, DHP {:.5g} W",
      r.converged ? "" : " (NOT converged)", r.n, r.j, r.kt, 10 * r.kq, r.factors.one_minus_t,
      r.factors.one_minus_wt, r.factors.dhp_w));
  return r;
}

}  // namespace hullopt::selfprop
