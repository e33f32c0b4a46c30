// Standard manoeuvres on the MMG model: zigzag, turning circle, straight run.
//
// Time integration: classical 4th-order Runge–Kutta with a fixed step, shortened so that every
// kink of the rudder angle (the steering gear starting or reaching its command) falls on a step
// boundary, and with the state-dependent events (zigzag execute: ψ reaches ±ψ_c; heading extremes:
// r = 0; turning: ψ reaching 90°, 180°, ...) located inside the step by a bracketed root search on
// the step length, so they are exact up to the root tolerance, not "within a step".
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "hullopt/zigzag/mmg.hpp"

namespace hullopt::zigzag {

struct SimOptions {
  double dt = 0.0;            // time step (s); 0 means L / U0 / 100
  double t_max = 0.0;         // stop after this time (s); 0 means a manoeuvre-dependent default
  bool record = false;        // keep the time history
  double record_every = 0.0;  // minimum spacing of recorded samples (s); 0 records every step
  std::optional<double> rpm;  // propeller speed (rev/s); default: equilibrium at U0
};

struct Sample {
  double t = 0.0;
  State s;
  double delta = 0.0;  // rudder angle (rad)
  double n = 0.0;      // propeller speed (rev/s)
};

struct Event {
  double t = 0.0;
  State s;
  double delta = 0.0;
  std::string what;  // "execute", "peak", "heading 90", ...
};

struct ZigzagResult {
  double delta_deg = 0.0, psi_deg = 0.0;
  int first_side = +1;  // +1: rudder first to starboard, -1: to port
  bool complete = false;
  double first_overshoot_deg = 0.0;   // heading beyond ψ_c after the first reversal
  double second_overshoot_deg = 0.0;  // after the second reversal
  double third_overshoot_deg = 0.0;   // after the third reversal (0 when not reached)
  double time_to_first_execute_s = 0.0;
  double time_to_second_execute_s = 0.0;
  double distance_to_first_execute_m = 0.0;  // run along the track until the first reversal
  double period_s = 0.0;                     // from the first to the third execute (one full cycle)
  double rpm = 0.0;
  std::vector<double> execute_times;  // rudder reversal instants
  std::vector<Event> events;
  std::vector<Sample> history;
};

struct TurnResult {
  double delta_deg = 0.0;
  bool complete = false;
  double advance_m = 0.0;   // along the approach course when the heading has changed by 90°
  double transfer_m = 0.0;  // across it at 90°
  double tactical_diameter_m = 0.0;  // across it at 180°
  double steady_diameter_m = 0.0;    // 2 U / r in the steady turn
  double steady_turning_rate_deg_s = 0.0;
  double steady_speed = 0.0;      // U in the steady turn (m/s)
  double speed_loss = 0.0;        // 1 − U_steady / U0
  double steady_drift_deg = 0.0;  // drift angle at midship in the steady turn
  double time_to_90_s = 0.0, time_to_180_s = 0.0;
  double rpm = 0.0;
  std::vector<Event> events;
  std::vector<Sample> history;
};

struct StraightResult {
  double duration_s = 0.0;
  double max_heading_drift_rad = 0.0;
  double max_speed_change = 0.0;  // max |u − U0| (m/s)
  double max_lateral_drift_m = 0.0;
  double rpm = 0.0;
  std::vector<Sample> history;
};

// A δ/ψ zigzag (e.g. 10/10): rudder to first_side·δ at the steering-gear rate from t = 0; each
// time the heading passes ±ψ_c the rudder is reversed. Runs to the peak after the third reversal.
[[nodiscard]] ZigzagResult zigzag(const Ship& ship, double delta_deg, double psi_deg,
                                  int first_side = +1, const SimOptions& opt = {});

// Turning circle: rudder to delta_deg (sign gives the side) from t = 0; runs to a heading change
// of 720° (the steady values are those at 720°).
[[nodiscard]] TurnResult turning_circle(const Ship& ship, double delta_deg,
                                        const SimOptions& opt = {});

// Straight run with the rudder amidships for a given time.
[[nodiscard]] StraightResult straight_run(const Ship& ship, double duration_s,
                                          const SimOptions& opt = {});

// Track of a body moving with constant u, v, r from the origin at ψ = 0, in closed form
// (the kinematics the integrator must reproduce).
[[nodiscard]] State constant_velocity_track(double u, double v, double r, double t);

}  // namespace hullopt::zigzag
