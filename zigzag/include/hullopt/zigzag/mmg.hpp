// The MMG standard method: hull, propeller and rudder forces and the 3-DOF equations of motion at
// midship (Yasukawa & Yoshimura 2015; physics.md §7).
#pragma once

#include "hullopt/zigzag/ship.hpp"

namespace hullopt::zigzag {

// Motion state. u, v are surge and sway velocities of the midship point in the body frame, r the
// yaw rate; (x0, y0) is the midship position in the earth frame (x0 along the approach course,
// y0 to starboard of it) and psi the heading; dist is the distance run along the track (for the
// IMO initial-turning criterion). SI units and radians.
struct State {
  double u = 0.0, v = 0.0, r = 0.0;
  double x0 = 0.0, y0 = 0.0, psi = 0.0;
  double dist = 0.0;
};

// Time derivative of State.
struct StateRate {
  double du = 0.0, dv = 0.0, dr = 0.0;
  double dx0 = 0.0, dy0 = 0.0, dpsi = 0.0;
  double ddist = 0.0;
};

// Dimensional forces (N) and moments (N m) about midship, by component.
struct Forces {
  double X_H = 0.0, Y_H = 0.0, N_H = 0.0;
  double X_P = 0.0;
  double X_R = 0.0, Y_R = 0.0, N_R = 0.0;
  // Intermediate values, for checks and output.
  double beta = 0.0;  // drift angle at midship atan(-v/u)
  double w_P = 0.0;   // effective wake fraction at the propeller
  double J_P = 0.0, K_T = 0.0, thrust = 0.0;
  double u_R = 0.0, v_R = 0.0, alpha_R = 0.0, F_N = 0.0;

  [[nodiscard]] double X() const { return X_H + X_P + X_R; }
  [[nodiscard]] double Y() const { return Y_H + Y_R; }
  [[nodiscard]] double N() const { return N_H + N_R; }
};

// Forces at state s, rudder angle delta (rad, positive turns the ship to starboard) and propeller
// speed n (rev/s). Requires s.u > 0.
[[nodiscard]] Forces mmg_forces(const Ship& ship, const State& s, double delta, double n);

// The equations of motion solved for the accelerations, plus the kinematics
// dx0/dt = u cos ψ − v sin ψ, dy0/dt = u sin ψ + v cos ψ, dψ/dt = r, d(dist)/dt = U.
[[nodiscard]] StateRate mmg_rates(const Ship& ship, const State& s, double delta, double n);

// Propeller speed (rev/s) at which the ship is in surge equilibrium going straight at speed u with
// the rudder amidships: (1 − t_P) ρ n² D⁴ K_T(J) = ½ρLdu² R'_0, solved in closed form (a quadratic
// in n). Throws std::invalid_argument when no positive root exists.
[[nodiscard]] double equilibrium_rpm(const Ship& ship, double u);

// Linear course-stability index C = Y'_v (N'_r − x'_G m') − N'_v (Y'_r − m' − m'_x) of the hull
// alone (> 0: stable). A check of the derivatives, not used in the simulation.
[[nodiscard]] double hull_stability_index(const Ship& ship);

}  // namespace hullopt::zigzag
