// A ship for the MMG standard method (Yasukawa & Yoshimura 2015, J Mar Sci Technol 20:37-52):
// particulars, hull derivatives, propeller and rudder data, and the test condition.
//
// MMG frame (DESIGN.md §4): origin at midship, x forward, y starboard, z down. Non-dimensional
// values (primed in the paper) use ½ρLdU² for forces, ½ρL²dU² for moments, ½ρL²d for masses and
// ½ρL⁴d for the yaw inertia; lengths marked "/L" are fractions of L.
#pragma once

#include <string>
#include <vector>

namespace hullopt::zigzag {

// Hull forces X'_H, Y'_H, N'_H as polynomials in v' = v_m/U and r' = rL/U (physics.md §7).
// The |v|v terms hold Kijima's form (physics.md §8); a captive-test set leaves them zero.
struct HullDerivatives {
  double R0 = 0.0;  // R'_0, straight-ahead resistance
  double X_vv = 0.0, X_vr = 0.0, X_rr = 0.0, X_vvvv = 0.0;
  double Y_v = 0.0, Y_R = 0.0, Y_vvv = 0.0, Y_vvr = 0.0, Y_vrr = 0.0, Y_rrr = 0.0;
  double N_v = 0.0, N_R = 0.0, N_vvv = 0.0, N_vvr = 0.0, N_vrr = 0.0, N_rrr = 0.0;
  double Y_vav = 0.0, Y_rar = 0.0;  // Y' += Y_vav v'|v'| + Y_rar r'|r'|
  double N_vav = 0.0, N_rar = 0.0;  // N' += N_vav v'|v'| + N_rar r'|r'|
};

struct Propeller {
  double diameter = 0.0;                // D_P (m)
  double x_P = 0.0;                     // x'_P, longitudinal position / L (negative aft)
  double t_P = 0.0;                     // thrust deduction in manoeuvring
  double w_P0 = 0.0;                    // wake fraction at the propeller in straight motion
  double k0 = 0.0, k1 = 0.0, k2 = 0.0;  // open water K_T(J) = k0 + k1 J + k2 J²
  double C1 = 0.0;                      // wake change with β_P
  double C2_pos = 1.0, C2_neg = 1.0;    // C_2 for β_P > 0 and β_P < 0
};

struct Rudder {
  double area = 0.0;          // A_R (m²)
  double height = 0.0;        // H_R (m)
  double aspect_ratio = 0.0;  // Λ
  double f_alpha = 0.0;       // lift-slope f_α; 0 means 6.13Λ/(Λ + 2.25)
  double t_R = 0.0, a_H = 0.0;
  double x_H = 0.0, x_R = 0.0;  // x'_H, x'_R (/L, negative aft)
  double epsilon = 0.0, kappa = 0.0;
  double l_R = 0.0;                         // l'_R, effective longitudinal position of the rudder
  double gamma_neg = 0.0, gamma_pos = 0.0;  // flow straightening γ_R for β_R < 0 and β_R > 0
  double max_angle_deg = 35.0;              // hard-over angle
};

struct Ship {
  std::string name;
  double rho = 1000.0;      // water density (kg/m³)
  double L = 0.0;           // length between perpendiculars (m)
  double B = 0.0, d = 0.0;  // breadth and draft (m)
  double volume = 0.0;      // displacement volume ∇ (m³)
  double x_G = 0.0;         // centre of gravity forward of midship (m)
  double k_zz = 0.0;        // yaw radius of gyration (m)
  double scale = 1.0;       // λ = full-scale L / model L (1 for a full-scale ship); IMO uses it
  double m_x = 0.0, m_y = 0.0, J_z = 0.0;  // m'_x, m'_y, J'_z
  HullDerivatives hull;
  Propeller propeller;
  Rudder rudder;
  double approach_speed = 0.0;     // U0 (m/s)
  double rudder_rate_deg_s = 0.0;  // steering-gear rate at this scale (°/s)
  std::vector<std::string> notes;  // where data came from when not the ship's own

  // Derived values.
  [[nodiscard]] double mass() const { return rho * volume; }
  [[nodiscard]] double f_alpha() const;  // f_alpha or, when 0, from Λ
  [[nodiscard]] double eta() const { return propeller.diameter / rudder.height; }  // D_P / H_R
};

// The KVLCC2 7 m model of physics.md §7 (Yasukawa & Yoshimura 2015, Tables 1-3), with its test
// condition U0 = 1.179 m/s and a rudder rate of 15.68 °/s.
[[nodiscard]] Ship kvlcc2();

// The same ship with the port/starboard asymmetry terms made symmetric: C_2 and γ_R take their
// β > 0 values on both sides, so that a manoeuvre to port mirrors the one to starboard exactly.
[[nodiscard]] Ship without_asymmetry(Ship ship);

// w_P0 and t_P from a self-propulsion result (CFD or model test) in place of the defaults.
[[nodiscard]] Ship with_self_propulsion(Ship ship, double w_P0, double t_P,
                                        const std::string& source);

// Throws std::invalid_argument naming the first value that cannot describe a ship.
void validate(const Ship& ship);

// Ship frame (x aft from the FP, DESIGN.md §4) to MMG frame (x forward from midship), in metres.
[[nodiscard]] constexpr double mmg_x_from_ship_x(double x_ship, double lpp) {
  return 0.5 * lpp - x_ship;
}

}  // namespace hullopt::zigzag
