#include "hullopt/selfprop/powering.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

namespace hullopt::selfprop {

double ittc57(double reynolds) {
  if (!(reynolds > 100.0) || !std::isfinite(reynolds)) {
    throw PropellerError(
        fmt::format("ITTC-1957 line: Reynolds number {} must be above 100", reynolds));
  }
  const double l = std::log10(reynolds) - 2.0;
  return 0.075 / (l * l);
}

double ittc78_roughness_allowance(double ship_length, double roughness) {
  if (!(ship_length > 0.0) || !(roughness > 0.0)) {
    throw PropellerError("roughness allowance: ship length and roughness must be positive");
  }
  return (105.0 * std::cbrt(roughness / ship_length) - 0.64) * 1e-3;
}

double skin_friction_correction(double rho, double speed, double wetted_surface, double form_factor,
                                double cf0_model, double cf0_ship, double delta_cf) {
  return 0.5 * rho * speed * speed * wetted_surface *
         (form_factor * (cf0_model - cf0_ship) - delta_cf);
}

PropulsiveFactors propulsive_factors(const OpenWaterModel& ow, double kt, double kq, double n,
                                     double diameter, double speed, double rt_tow, double sfc,
                                     double thrust, double torque) {
  PropulsiveFactors f;
  f.j_t = j_from_kt(ow, kt);
  f.one_minus_t = (rt_tow - sfc) / thrust;
  f.one_minus_wt = f.j_t * n * diameter / speed;
  f.kq0 = ow.kq(f.j_t);
  f.eta0 = f.j_t * kt / (2.0 * std::numbers::pi * f.kq0);
  f.eta_r = f.kq0 / kq;
  f.eta_d = f.one_minus_t / f.one_minus_wt * f.eta0 * f.eta_r;
  f.dhp_w = 2.0 * std::numbers::pi * n * torque;
  f.dhp_ps = f.dhp_w / kWattsPerPS;
  return f;
}

}  // namespace hullopt::selfprop
