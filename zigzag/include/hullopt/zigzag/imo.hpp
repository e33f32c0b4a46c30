// IMO Standards for ship manoeuvrability, resolution MSC.137(76) (physics.md §9).
#pragma once

#include <string>
#include <vector>

#include "hullopt/zigzag/manoeuvre.hpp"

namespace hullopt::zigzag {

struct Criterion {
  std::string name;  // e.g. "10/10 first overshoot"
  double value = 0.0;
  double limit = 0.0;
  std::string unit;  // "deg" or "L"
  bool pass = false;
};

// Limits on the 10/10 overshoots as functions of L/U (s) at full scale.
[[nodiscard]] double imo_first_overshoot_limit_10(double l_over_u_s);
[[nodiscard]] double imo_second_overshoot_limit_10(double l_over_u_s);
inline constexpr double kImoFirstOvershootLimit20 = 25.0;  // deg
inline constexpr double kImoAdvanceLimit = 4.5;            // L
inline constexpr double kImoInitialTurningLimit = 2.5;     // L travelled to a 10° heading change
inline constexpr double kImoTacticalDiameterLimit = 5.0;   // L

// L/U at full scale: the criteria are for the ship, so a model's L/U is scaled by √λ (Froude).
[[nodiscard]] double full_scale_l_over_u(const Ship& ship);

// The criteria that apply to a manoeuvre: 10/10 gives three (first and second overshoot, and the
// initial turning ability: distance run until the heading has changed by 10° with 10° rudder),
// 20/20 one, a turn at hard over two;
// any other zigzag or rudder angle gives none (the IMO tests are those).
[[nodiscard]] std::vector<Criterion> imo_criteria(const Ship& ship, const ZigzagResult& z);
[[nodiscard]] std::vector<Criterion> imo_criteria(const Ship& ship, const TurnResult& t);

}  // namespace hullopt::zigzag
