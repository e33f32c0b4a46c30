#include "hullopt/zigzag/ship.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace hullopt::zigzag {

double Ship::f_alpha() const {
  if (rudder.f_alpha > 0.0) return rudder.f_alpha;
  // Fujii's formula, as in the MMG standard method.
  return 6.13 * rudder.aspect_ratio / (rudder.aspect_ratio + 2.25);
}

Ship kvlcc2() {
  // physics.md §7, which agrees with Yasukawa & Yoshimura (2015), Tables 1-3.
  Ship s;
  s.name = "KVLCC2 7 m model (Yasukawa & Yoshimura 2015)";
  s.rho = 1000.0;
  s.L = 7.00;
  s.B = 1.27;
  s.d = 0.46;
  s.volume = 3.27;
  s.x_G = 0.25;
  s.k_zz = 0.25 * s.L;  // physics.md: UNVERIFIED; SIMMAN 2020 case 1.2 states 0.24 L in air
  s.scale = 45.7;
  s.m_x = 0.022;
  s.m_y = 0.223;
  s.J_z = 0.011;

  HullDerivatives& h = s.hull;
  h.R0 = 0.022;
  h.X_vv = -0.040;
  h.X_vr = 0.002;
  h.X_rr = 0.011;
  h.X_vvvv = 0.771;
  h.Y_v = -0.315;
  h.Y_R = 0.083;
  h.Y_vvv = -1.607;
  h.Y_vvr = 0.379;
  h.Y_vrr = -0.391;
  h.Y_rrr = 0.008;
  h.N_v = -0.137;
  h.N_R = -0.049;
  h.N_vvv = -0.030;
  h.N_vvr = -0.294;
  h.N_vrr = 0.055;
  h.N_rrr = -0.013;

  Propeller& p = s.propeller;
  p.diameter = 0.216;
  p.x_P = -0.48;
  p.t_P = 0.220;
  p.w_P0 = 0.40;
  p.k0 = 0.2931;
  p.k1 = -0.2753;
  p.k2 = -0.1385;
  p.C1 = 2.0;
  p.C2_pos = 1.6;
  p.C2_neg = 1.1;

  Rudder& r = s.rudder;
  r.area = 0.0539;
  r.height = 0.345;
  r.aspect_ratio = 1.827;
  r.f_alpha = 2.747;
  r.t_R = 0.387;
  r.a_H = 0.312;
  r.x_H = -0.464;
  r.x_R = -0.500;
  r.epsilon = 1.09;
  r.kappa = 0.50;
  r.l_R = -0.710;
  r.gamma_neg = 0.395;
  r.gamma_pos = 0.640;
  r.max_angle_deg = 35.0;

  s.approach_speed = 1.179;     // Fn 0.142
  s.rudder_rate_deg_s = 15.68;  // 2.32 °/s at full scale
  return s;
}

Ship without_asymmetry(Ship ship) {
  ship.propeller.C2_neg = ship.propeller.C2_pos;
  ship.rudder.gamma_neg = ship.rudder.gamma_pos;
  ship.notes.push_back("asymmetry terms off: C_2 and gamma_R take their beta > 0 values");
  return ship;
}

Ship with_self_propulsion(Ship ship, double w_P0, double t_P, const std::string& source) {
  if (!(w_P0 >= 0.0 && w_P0 < 1.0)) {
    throw std::invalid_argument("self-propulsion w_P0 = " + std::to_string(w_P0) +
                                " is outside [0, 1)");
  }
  if (!(t_P >= 0.0 && t_P < 1.0)) {
    throw std::invalid_argument("self-propulsion t_P = " + std::to_string(t_P) +
                                " is outside [0, 1)");
  }
  ship.propeller.w_P0 = w_P0;
  ship.propeller.t_P = t_P;
  ship.notes.push_back("w_P0 = " + std::to_string(w_P0) + " and t_P = " + std::to_string(t_P) +
                       " from " + source);
  return ship;
}

namespace {

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("ship: " + what);
}

bool finite_positive(double x) {
  return std::isfinite(x) && x > 0.0;
}

}  // namespace

void validate(const Ship& s) {
  require(finite_positive(s.rho), "rho must be positive");
  require(finite_positive(s.L), "L must be positive");
  require(finite_positive(s.B), "B must be positive");
  require(finite_positive(s.d), "d must be positive");
  require(finite_positive(s.volume), "volume must be positive");
  require(s.volume <= s.L * s.B * s.d, "volume exceeds L*B*d");
  require(std::isfinite(s.x_G) && std::abs(s.x_G) < 0.5 * s.L, "|x_G| must be below L/2");
  require(finite_positive(s.k_zz) && s.k_zz < s.L, "k_zz must be in (0, L)");
  require(finite_positive(s.scale), "scale must be positive");
  require(std::isfinite(s.m_x) && s.m_x >= 0.0, "m_x must be >= 0");
  require(std::isfinite(s.m_y) && s.m_y >= 0.0, "m_y must be >= 0");
  require(std::isfinite(s.J_z) && s.J_z >= 0.0, "J_z must be >= 0");
  require(std::isfinite(s.hull.R0) && s.hull.R0 > 0.0, "hull R0 must be positive");
  const Propeller& p = s.propeller;
  require(finite_positive(p.diameter), "propeller D must be positive");
  require(p.w_P0 >= 0.0 && p.w_P0 < 1.0, "propeller w_P0 must be in [0, 1)");
  require(p.t_P >= 0.0 && p.t_P < 1.0, "propeller t_P must be in [0, 1)");
  require(p.k0 > 0.0, "propeller k0 must be positive");
  require(std::isfinite(p.C1) && p.C1 >= 0.0, "propeller C1 must be >= 0");
  require(finite_positive(p.C2_pos) && finite_positive(p.C2_neg),
          "propeller C2_pos and C2_neg must be positive");
  const Rudder& r = s.rudder;
  require(finite_positive(r.area), "rudder A_R must be positive");
  require(finite_positive(r.height), "rudder H_R must be positive");
  require(s.eta() <= 1.0, "propeller D must not exceed rudder H_R (eta = D/H_R <= 1)");
  require(finite_positive(r.aspect_ratio) || finite_positive(r.f_alpha),
          "rudder needs aspect_ratio or f_alpha");
  require(r.t_R >= 0.0 && r.t_R < 1.0, "rudder t_R must be in [0, 1)");
  require(finite_positive(r.epsilon), "rudder epsilon must be positive");
  require(r.kappa >= 0.0, "rudder kappa must be >= 0");
  require(r.gamma_neg >= 0.0 && r.gamma_pos >= 0.0, "rudder gamma_neg, gamma_pos must be >= 0");
  require(r.max_angle_deg > 0.0 && r.max_angle_deg <= 90.0,
          "rudder max_angle_deg must be in (0, 90]");
  require(finite_positive(s.approach_speed), "approach speed U0 must be positive");
  require(finite_positive(s.rudder_rate_deg_s), "rudder rate must be positive");
}

}  // namespace hullopt::zigzag
