#include "hullopt/zigzag/imo.hpp"

#include <cmath>

namespace hullopt::zigzag {

double imo_first_overshoot_limit_10(double l_over_u_s) {
  if (l_over_u_s < 10.0) return 10.0;
  if (l_over_u_s >= 30.0) return 20.0;
  return 5.0 + 0.5 * l_over_u_s;
}

double imo_second_overshoot_limit_10(double l_over_u_s) {
  if (l_over_u_s < 10.0) return 25.0;
  if (l_over_u_s >= 30.0) return 40.0;
  return 17.5 + 0.75 * l_over_u_s;
}

double full_scale_l_over_u(const Ship& ship) {
  // L scales with λ and U with √λ.
  return ship.L / ship.approach_speed * std::sqrt(ship.scale);
}

namespace {

bool near(double a, double b) {
  return std::abs(a - b) < 1e-9;
}

Criterion make(const char* name, double value, double limit, const char* unit, bool complete) {
  return {name, value, limit, unit, complete && value <= limit};
}

}  // namespace

std::vector<Criterion> imo_criteria(const Ship& ship, const ZigzagResult& z) {
  std::vector<Criterion> out;
  const double lu = full_scale_l_over_u(ship);
  if (near(z.delta_deg, 10.0) && near(z.psi_deg, 10.0)) {
    out.push_back(make("10/10 first overshoot", z.first_overshoot_deg,
                       imo_first_overshoot_limit_10(lu), "deg", z.complete));
    out.push_back(make("10/10 second overshoot", z.second_overshoot_deg,
                       imo_second_overshoot_limit_10(lu), "deg", z.complete));
    out.push_back(make("initial turning (10/10)", z.distance_to_first_execute_m / ship.L,
                       kImoInitialTurningLimit, "L", !z.execute_times.empty()));
  } else if (near(z.delta_deg, 20.0) && near(z.psi_deg, 20.0)) {
    out.push_back(make("20/20 first overshoot", z.first_overshoot_deg, kImoFirstOvershootLimit20,
                       "deg", z.complete));
  }
  return out;
}

std::vector<Criterion> imo_criteria(const Ship& ship, const TurnResult& t) {
  std::vector<Criterion> out;
  if (std::abs(t.delta_deg) < ship.rudder.max_angle_deg - 1e-9) return out;
  out.push_back(make("turning advance", t.advance_m / ship.L, kImoAdvanceLimit, "L", t.complete));
  out.push_back(make("turning tactical diameter", t.tactical_diameter_m / ship.L,
                     kImoTacticalDiameterLimit, "L", t.complete));
  return out;
}

}  // namespace hullopt::zigzag
