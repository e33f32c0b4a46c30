#include "hullopt/selfprop/result_io.hpp"

#include <fmt/format.h>

#include <fstream>

namespace hullopt::selfprop {

nlohmann::json to_json(const SelfPropulsionResult& r) {
  const PropulsiveFactors& f = r.factors;
  nlohmann::json j{
      {"propeller", r.propeller},
      {"propeller_model", r.model == PropellerModel::Interactive ? "interactive" : "prescribed"},
      {"thrust_open_water", r.thrust_open_water},
      {"converged", r.converged},
      {"towed_converged", r.towed_converged},
      {"speed", r.speed},
      {"rho", r.rho},
      {"lpp", r.lpp},
      {"s0", r.s0},
      {"diameter", r.diameter},
      {"n", r.n},
      {"J", r.j},
      {"kt", r.kt},
      {"kq", r.kq},
      {"thrust", r.thrust},
      {"torque", r.torque},
      {"ct_tow", r.ct_tow},
      {"ct_sp", r.ct_sp},
      {"rt_tow", r.rt_tow},
      {"rt_sp", r.rt_sp},
      {"cf0_model", r.cf0_model},
      {"cf0_ship", r.cf0_ship},
      {"form_factor", r.form_factor},
      {"delta_cf", r.delta_cf},
      {"sfc", r.sfc},
      {"thrust_deduction", 1.0 - f.one_minus_t},
      {"one_minus_t", f.one_minus_t},
      {"wake_fraction_taylor", 1.0 - f.one_minus_wt},
      {"one_minus_wt", f.one_minus_wt},
      {"one_minus_wn", r.one_minus_wn},
      {"one_minus_we", r.one_minus_we},
      {"J_T", f.j_t},
      {"kq0", f.kq0},
      {"eta0", f.eta0},
      {"etaR", f.eta_r},
      {"etaD", f.eta_d},
      {"dhp_w", f.dhp_w},
      {"dhp_ps", f.dhp_ps},
      {"body_force_axial_scale", r.axial_scale},
      {"body_force_tangential_scale", r.tangential_scale},
      {"towed_iterations", r.towed_iterations},
      {"sp_iterations", r.sp_iterations},
      {"updates", r.updates},
      {"balance_error", r.balance_error},
      {"rate_change", r.rate_change},
      {"flow_change", r.flow_change},
      {"flow_window_iterations", r.flow_window_iterations},
      {"disk_cells", r.disk.size()},
  };
  // Written only when it is not the default, so that default runs keep their file as it was.
  if (r.model == PropellerModel::Interactive && r.induction == Induction::Vortex) {
    j["propeller_induction"] = "vortex";
  }
  nlohmann::json h = nlohmann::json::array();
  for (const UpdateRecord& u : r.history) {
    h.push_back({{"flow_iterations", u.flow_iterations},
                 {"n", u.n},
                 {"J", u.j},
                 {"thrust", u.thrust},
                 {"torque", u.torque},
                 {"rt_sp", u.rt_sp},
                 {"residual", u.residual},
                 {"va", u.va},
                 {"kt", u.kt},
                 {"kq", u.kq}});
  }
  j["history"] = std::move(h);
  if (r.calibration) {
    const Calibration& c = *r.calibration;
    j["calibration"] = {{"lift_slope", c.lift_slope},
                        {"zero_lift_angle_deg", c.zero_lift_angle * 57.29577951308232},
                        {"drag", c.drag},
                        {"drag_lift", c.drag_lift},
                        {"kt_rms", c.kt_rms},
                        {"kt_max", c.kt_max},
                        {"kq_rms", c.kq_rms},
                        {"kq_max", c.kq_max},
                        {"j_min", c.j_min},
                        {"j_max", c.j_max}};
  }
  return j;
}

namespace {

std::ofstream open_out(const std::filesystem::path& file) {
  std::ofstream out(file);
  if (!out) throw PropellerError(file.string() + ": cannot write (check the output folder)");
  out.precision(9);
  return out;
}

}  // namespace

void write_disk_csv(const std::filesystem::path& file, const SelfPropulsionResult& r) {
  std::ofstream out = open_out(file);
  out << "x,y,z,r,theta_deg,u_nominal,u_total,u_induced,u_effective,u_swirl,f_axial,volume\n";
  for (const DiskSample& d : r.disk) {
    out << fmt::format(
        "{:.9g},{:.9g},{:.9g},{:.9g},{:.6g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g}\n",
        d.position.x(), d.position.y(), d.position.z(), d.radius,
        d.theta * 180.0 / 3.14159265358979323846, d.u_nominal, d.u_total, d.u_induced,
        d.u_effective, d.tangential_velocity, d.f_axial, d.volume);
  }
}

void write_disk_vtk(const std::filesystem::path& file, const SelfPropulsionResult& r) {
  std::ofstream out = open_out(file);
  const std::size_t n = r.disk.size();
  out << "# vtk DataFile Version 3.0\nhullopt selfprop disk fields (velocities / U0, force N/m^3)\n"
         "ASCII\nDATASET POLYDATA\n";
  out << "POINTS " << n << " double\n";
  for (const DiskSample& d : r.disk) {
    out << d.position.x() << ' ' << d.position.y() << ' ' << d.position.z() << '\n';
  }
  out << "VERTICES " << n << ' ' << 2 * n << '\n';
  for (std::size_t i = 0; i < n; ++i) out << "1 " << i << '\n';
  out << "POINT_DATA " << n << '\n';
  auto field = [&](const char* name, auto get) {
    out << "SCALARS " << name << " double 1\nLOOKUP_TABLE default\n";
    for (const DiskSample& d : r.disk) out << get(d) << '\n';
  };
  field("u_nominal", [](const DiskSample& d) { return d.u_nominal; });
  field("u_total", [](const DiskSample& d) { return d.u_total; });
  field("u_induced", [](const DiskSample& d) { return d.u_induced; });
  field("u_effective", [](const DiskSample& d) { return d.u_effective; });
  field("u_swirl", [](const DiskSample& d) { return d.tangential_velocity; });
  field("f_axial", [](const DiskSample& d) { return d.f_axial; });
}

}  // namespace hullopt::selfprop
