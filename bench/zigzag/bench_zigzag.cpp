// Times the KVLCC2 10/10 zigzag (the second objective of a study, run thousands of times) and a
// 35° turning circle, and prints the manoeuvring figures recorded in docs/benchmarks.md.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <vector>

#include "hullopt/zigzag/imo.hpp"
#include "hullopt/zigzag/manoeuvre.hpp"

namespace {

template <class F>
double best_ms(F&& f, int repeats) {
  std::vector<double> t;
  for (int i = 0; i < repeats; ++i) {
    const auto a = std::chrono::steady_clock::now();
    f();
    const auto b = std::chrono::steady_clock::now();
    t.push_back(std::chrono::duration<double, std::milli>(b - a).count());
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];  // median
}

}  // namespace

int main() {
  using namespace hullopt::zigzag;
  const Ship ship = kvlcc2();
  const double L = ship.L;
  std::printf("ship: %s, L/U0 = %.3f s (full scale %.1f s), equilibrium n = %.4f rps\n",
              ship.name.c_str(), L / ship.approach_speed, full_scale_l_over_u(ship),
              equilibrium_rpm(ship, ship.approach_speed));

  ZigzagResult prev10, prev20;
  for (double dt_factor : {1.0, 0.5, 0.25}) {
    SimOptions o;
    o.dt = dt_factor * L / ship.approach_speed / 100.0;
    const ZigzagResult z10 = zigzag(ship, 10, 10, +1, o);
    const ZigzagResult z20 = zigzag(ship, 20, 20, +1, o);
    std::printf(
        "dt = %.5f s: 10/10 stbd: OS1 %.6f OS2 %.6f deg, t_exec1 %.5f s, period %.5f s | "
        "20/20: OS1 %.6f OS2 %.6f deg\n",
        o.dt, z10.first_overshoot_deg, z10.second_overshoot_deg, z10.time_to_first_execute_s,
        z10.period_s, z20.first_overshoot_deg, z20.second_overshoot_deg);
    if (dt_factor < 1.0) {
      std::printf(
          "  change from the step twice as long: 10/10 OS1 %.2e OS2 %.2e deg, 20/20 OS1 "
          "%.2e OS2 %.2e deg\n",
          std::abs(z10.first_overshoot_deg - prev10.first_overshoot_deg),
          std::abs(z10.second_overshoot_deg - prev10.second_overshoot_deg),
          std::abs(z20.first_overshoot_deg - prev20.first_overshoot_deg),
          std::abs(z20.second_overshoot_deg - prev20.second_overshoot_deg));
    }
    prev10 = z10;
    prev20 = z20;
  }
  const ZigzagResult zp = zigzag(ship, 10, 10, -1);
  std::printf("10/10 port first: OS1 %.4f OS2 %.4f deg\n", zp.first_overshoot_deg,
              zp.second_overshoot_deg);
  for (double delta : {35.0, -35.0}) {
    const TurnResult t = turning_circle(ship, delta);
    std::printf(
        "turn %+.0f: advance %.3f L, transfer %.3f L, tactical diameter %.3f L, steady diameter "
        "%.3f L, r %.4f deg/s (r' %.4f), speed loss %.1f %%, drift %.2f deg\n",
        delta, t.advance_m / L, t.transfer_m / L, t.tactical_diameter_m / L,
        t.steady_diameter_m / L, t.steady_turning_rate_deg_s,
        t.steady_turning_rate_deg_s * 3.14159265358979 / 180.0 * L / t.steady_speed,
        100.0 * t.speed_loss, t.steady_drift_deg);
  }

  volatile double sink = 0.0;
  const double ms10 = best_ms([&] { sink = zigzag(ship, 10, 10).first_overshoot_deg; }, 201);
  const double ms20 = best_ms([&] { sink = zigzag(ship, 20, 20).first_overshoot_deg; }, 101);
  const double msT = best_ms([&] { sink = turning_circle(ship, 35).advance_m; }, 51);
  const ZigzagResult z = zigzag(ship, 10, 10);
  std::printf(
      "timing (median): 10/10 zigzag %.3f ms (%.1f s simulated), 20/20 %.3f ms, "
      "35 deg turn to 720 deg %.3f ms\n",
      ms10, z.events.back().t, ms20, msT);
  (void)sink;
  return 0;
}
