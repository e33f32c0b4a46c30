// Manoeuvres: straight run, mirror symmetry, step convergence, events, kinematics, KVLCC2
// plausibility and the IMO criteria.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "hullopt/zigzag/imo.hpp"
#include "hullopt/zigzag/manoeuvre.hpp"

using namespace hullopt::zigzag;

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
}

TEST(ZigzagManoeuvre, StraightRunKeepsSpeedAndHeading) {
  const Ship s = kvlcc2();
  const StraightResult r = straight_run(s, 100.0 * s.L / s.approach_speed);
  EXPECT_LT(r.max_heading_drift_rad, 1e-6);
  EXPECT_LT(r.max_speed_change, 1e-9 * s.approach_speed);
  EXPECT_LT(r.max_lateral_drift_m, 1e-9);
  SimOptions o;
  o.record = true;
  const StraightResult rr = straight_run(s, 10.0, o);
  EXPECT_NEAR(rr.history.back().s.dist, s.approach_speed * 10.0, 1e-9);
  EXPECT_NEAR(rr.history.back().s.x0, s.approach_speed * 10.0, 1e-9);
  EXPECT_NEAR(r.duration_s, 100.0 * s.L / s.approach_speed, 1e-9);
}

TEST(ZigzagManoeuvre, StraightRunOffEquilibriumAccelerates) {
  // Control: more rpm than the equilibrium speeds the ship up, so the check above has teeth.
  const Ship s = kvlcc2();
  SimOptions o;
  o.rpm = 1.1 * equilibrium_rpm(s, s.approach_speed);
  const StraightResult r = straight_run(s, 20.0, o);
  EXPECT_GT(r.max_speed_change, 1e-3);
  EXPECT_LT(r.max_heading_drift_rad, 1e-12);
}

TEST(ZigzagManoeuvre, PortFirstMirrorsStarboardFirstWithoutAsymmetry) {
  const Ship s = without_asymmetry(kvlcc2());
  SimOptions o;
  o.record = true;
  const ZigzagResult a = zigzag(s, 10, 10, +1, o);
  const ZigzagResult b = zigzag(s, 10, 10, -1, o);
  ASSERT_TRUE(a.complete);
  ASSERT_EQ(a.history.size(), b.history.size());
  for (std::size_t i = 0; i < a.history.size(); ++i) {
    const Sample &p = a.history[i], &q = b.history[i];
    ASSERT_EQ(p.t, q.t);
    EXPECT_NEAR(p.s.psi, -q.s.psi, 1e-14);
    EXPECT_NEAR(p.s.v, -q.s.v, 1e-14);
    EXPECT_NEAR(p.s.r, -q.s.r, 1e-14);
    EXPECT_NEAR(p.s.u, q.s.u, 1e-14);
    EXPECT_NEAR(p.s.y0, -q.s.y0, 1e-12);
    EXPECT_NEAR(p.delta, -q.delta, 1e-15);
  }
  EXPECT_NEAR(a.first_overshoot_deg, b.first_overshoot_deg, 1e-12);
  EXPECT_NEAR(a.second_overshoot_deg, b.second_overshoot_deg, 1e-12);
  EXPECT_NEAR(a.period_s, b.period_s, 1e-12);
}

TEST(ZigzagManoeuvre, Kvlcc2AsymmetryTermsMakeSidesDiffer) {
  const Ship s = kvlcc2();
  const ZigzagResult a = zigzag(s, 10, 10, +1), b = zigzag(s, 10, 10, -1);
  EXPECT_GT(std::abs(a.first_overshoot_deg - b.first_overshoot_deg), 0.1);
}

TEST(ZigzagManoeuvre, HalvingTheStepChangesOvershootsByLessThanAHundredthDegree) {
  const Ship s = kvlcc2();
  for (double angle : {10.0, 20.0}) {
    SimOptions o1, o2;
    o1.dt = s.L / s.approach_speed / 100.0;
    o2.dt = 0.5 * o1.dt;
    const ZigzagResult a = zigzag(s, angle, angle, +1, o1);
    const ZigzagResult b = zigzag(s, angle, angle, +1, o2);
    EXPECT_LT(std::abs(a.first_overshoot_deg - b.first_overshoot_deg), 0.01);
    EXPECT_LT(std::abs(a.second_overshoot_deg - b.second_overshoot_deg), 0.01);
    EXPECT_LT(std::abs(a.period_s - b.period_s), 1e-3);
    // A much coarser step (L/U0/10) still agrees to 0.01°: the error is far below the bound.
    SimOptions o3;
    o3.dt = 10.0 * o1.dt;
    const ZigzagResult c = zigzag(s, angle, angle, +1, o3);
    EXPECT_LT(std::abs(c.first_overshoot_deg - b.first_overshoot_deg), 0.01);
  }
}

TEST(ZigzagManoeuvre, RudderReversalsAreLocatedExactly) {
  const Ship s = kvlcc2();
  SimOptions o;
  o.record = true;
  const ZigzagResult z = zigzag(s, 10, 10, +1, o);
  ASSERT_TRUE(z.complete);
  int side = +1;
  int n_exec = 0;
  for (const Event& e : z.events) {
    if (e.what == "execute") {
      // The heading at each reversal is ±ψ_c to round-off, not to within a step.
      EXPECT_NEAR(e.s.psi, side * 10.0 * kDeg, 1e-12);
      side = -side;
      ++n_exec;
    } else {
      EXPECT_NEAR(e.s.r, 0.0, 1e-12);  // heading extremes
    }
  }
  EXPECT_GE(n_exec, 3);
  // The same instants with half the step: the events do not snap to the step grid (dt = 0.06 s);
  // what remains is the integration error of the heading, microseconds.
  SimOptions o2;
  o2.dt = s.L / s.approach_speed / 200.0;
  const ZigzagResult z2 = zigzag(s, 10, 10, +1, o2);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_NEAR(z.execute_times[i], z2.execute_times[i], 1e-4);
  }
}

TEST(ZigzagManoeuvre, SteeringGearMovesAtItsRate) {
  const Ship s = kvlcc2();
  SimOptions o;
  o.record = true;
  const ZigzagResult z = zigzag(s, 10, 10, +1, o);
  const double rate = 15.68;  // °/s
  const double t_reach = 10.0 / rate;
  for (const Sample& p : z.history) {
    if (p.t > z.execute_times[0]) break;
    const double expected = std::min(rate * p.t, 10.0);
    EXPECT_NEAR(p.delta / kDeg, expected, 1e-9) << "t = " << p.t;
  }
  // A sample lands exactly on the moment the rudder reaches 10°.
  bool found = false;
  for (const Sample& p : z.history) found = found || std::abs(p.t - t_reach) < 1e-12;
  EXPECT_TRUE(found);
  // After the first reversal the rudder swings 20° in 20/15.68 s.
  const double te = z.execute_times[0];
  for (const Sample& p : z.history) {
    if (p.t > te && p.t < te + 20.0 / rate) {
      EXPECT_NEAR(p.delta / kDeg, 10.0 - rate * (p.t - te), 1e-9);
    }
  }
}

TEST(ZigzagManoeuvre, TrackIsTheIntegralOfTheVelocities) {
  // Kinematics check without energy: integrate the recorded u, v, ψ by the trapezoid rule on a
  // fine history and compare with the track the simulator carried; ψ likewise from r.
  const Ship s = kvlcc2();
  SimOptions o;
  o.record = true;
  o.dt = s.L / s.approach_speed / 400.0;
  const TurnResult t = turning_circle(s, 35.0, o);
  double x = 0.0, y = 0.0, psi = 0.0, dist = 0.0;
  for (std::size_t i = 1; i < t.history.size(); ++i) {
    const Sample &a = t.history[i - 1], &b = t.history[i];
    const double h = b.t - a.t;
    auto xd = [](const Sample& p) { return p.s.u * std::cos(p.s.psi) - p.s.v * std::sin(p.s.psi); };
    auto yd = [](const Sample& p) { return p.s.u * std::sin(p.s.psi) + p.s.v * std::cos(p.s.psi); };
    x += 0.5 * h * (xd(a) + xd(b));
    y += 0.5 * h * (yd(a) + yd(b));
    psi += 0.5 * h * (a.s.r + b.s.r);
    dist += 0.5 * h * (std::hypot(a.s.u, a.s.v) + std::hypot(b.s.u, b.s.v));
  }
  const Sample& last = t.history.back();
  EXPECT_NEAR(x, last.s.x0, 1e-4 * s.L);
  EXPECT_NEAR(y, last.s.y0, 1e-4 * s.L);
  EXPECT_NEAR(psi, last.s.psi, 1e-5);
  EXPECT_NEAR(dist, last.s.dist, 1e-4 * s.L);
}

TEST(ZigzagManoeuvre, ConstantVelocityTrackIsACircleOfRadiusUOverR) {
  const double u = 1.0, v = -0.2, r = 0.05;
  const double R = std::hypot(u, v) / r;
  // Centre of the circle: at distance R from the start, perpendicular to the start velocity.
  const double cx = -v / r, cy = u / r;
  for (double t : {0.0, 10.0, 33.3, 125.6}) {
    const State s = constant_velocity_track(u, v, r, t);
    EXPECT_NEAR(std::hypot(s.x0 - cx, s.y0 - cy), R, 1e-12 * R);
    EXPECT_DOUBLE_EQ(s.psi, r * t);
  }
  const State full = constant_velocity_track(u, v, r, 2.0 * std::numbers::pi / r);
  EXPECT_NEAR(full.x0, 0.0, 1e-12);
  EXPECT_NEAR(full.y0, 0.0, 1e-12);
}

TEST(ZigzagManoeuvre, SteadyTurnTrackRadiusEqualsUOverR) {
  // In the steady turn the track between 360° and 720° is a circle of radius U/r.
  const Ship s = kvlcc2();
  SimOptions o;
  o.record = true;
  const TurnResult t = turning_circle(s, 35.0, o);
  ASSERT_TRUE(t.complete);
  double x_min = 1e9, x_max = -1e9, y_min = 1e9, y_max = -1e9;
  for (const Sample& p : t.history) {
    if (std::abs(p.s.psi) < 2.0 * std::numbers::pi) continue;
    x_min = std::min(x_min, p.s.x0);
    x_max = std::max(x_max, p.s.x0);
    y_min = std::min(y_min, p.s.y0);
    y_max = std::max(y_max, p.s.y0);
  }
  EXPECT_NEAR(0.5 * (x_max - x_min), 0.5 * t.steady_diameter_m, 0.01 * t.steady_diameter_m);
  EXPECT_NEAR(0.5 * (y_max - y_min), 0.5 * t.steady_diameter_m, 0.01 * t.steady_diameter_m);
}

TEST(ZigzagManoeuvre, Kvlcc2TenTenIsPlausible) {
  // Published KVLCC2 10/10 first overshoots are of a few degrees (docs/benchmarks.md).
  const Ship s = kvlcc2();
  for (int side : {+1, -1}) {
    const ZigzagResult z = zigzag(s, 10, 10, side);
    ASSERT_TRUE(z.complete);
    EXPECT_GT(z.first_overshoot_deg, 2.0);
    EXPECT_LT(z.first_overshoot_deg, 12.0);
    EXPECT_GT(z.second_overshoot_deg, z.first_overshoot_deg - 1.0);  // unstable hull: grows
    EXPECT_LT(z.second_overshoot_deg, 25.0);
    // Time to first execute: at least the rudder travel plus some heading build-up.
    EXPECT_GT(z.time_to_first_execute_s, 10.0 / 15.68);
    EXPECT_GT(z.period_s, 5.0 * s.L / s.approach_speed);
    EXPECT_LT(z.period_s, 30.0 * s.L / s.approach_speed);
  }
}

TEST(ZigzagManoeuvre, Kvlcc2TurningCircleIsPlausible) {
  const Ship s = kvlcc2();
  for (double delta : {35.0, -35.0}) {
    const TurnResult t = turning_circle(s, delta);
    ASSERT_TRUE(t.complete);
    EXPECT_GT(t.tactical_diameter_m / s.L, 2.5);  // "about 3 L" (issue 7)
    EXPECT_LT(t.tactical_diameter_m / s.L, 4.0);
    EXPECT_GT(t.advance_m / s.L, 2.5);
    EXPECT_LT(t.advance_m / s.L, 4.0);
    EXPECT_GT(t.transfer_m, 0.0);
    EXPECT_LT(t.transfer_m, t.tactical_diameter_m);
    EXPECT_LT(t.steady_diameter_m, t.tactical_diameter_m);
    EXPECT_GT(t.speed_loss, 0.2);
    EXPECT_LT(t.speed_loss, 0.8);
    EXPECT_NEAR(t.steady_diameter_m, 2.0 * t.steady_speed / (t.steady_turning_rate_deg_s * kDeg),
                1e-9);
  }
}

TEST(ZigzagManoeuvre, MoreRudderTurnsTighter) {
  const Ship s = kvlcc2();
  const TurnResult a = turning_circle(s, 15.0), b = turning_circle(s, 35.0);
  EXPECT_GT(a.tactical_diameter_m, b.tactical_diameter_m);
  EXPECT_LT(a.steady_turning_rate_deg_s, b.steady_turning_rate_deg_s);
}

TEST(ZigzagManoeuvre, BadArgumentsThrow) {
  const Ship s = kvlcc2();
  EXPECT_THROW((void)zigzag(s, 0, 10), std::invalid_argument);
  EXPECT_THROW((void)zigzag(s, 40, 10), std::invalid_argument);
  EXPECT_THROW((void)zigzag(s, 10, 10, 0), std::invalid_argument);
  EXPECT_THROW((void)turning_circle(s, 0), std::invalid_argument);
  EXPECT_THROW((void)straight_run(s, -1), std::invalid_argument);
  Ship bad = s;
  bad.L = -1;
  EXPECT_THROW((void)zigzag(bad, 10, 10), std::invalid_argument);
}

TEST(ZigzagImo, LimitsFollowMsc137) {
  // MSC.137(76): 10° below L/U = 10 s, 20° from 30 s, 5 + 0.5 L/U between; second overshoot
  // 25° / 40° / 17.5 + 0.75 L/U.
  EXPECT_DOUBLE_EQ(imo_first_overshoot_limit_10(5.0), 10.0);
  EXPECT_DOUBLE_EQ(imo_first_overshoot_limit_10(20.0), 15.0);
  EXPECT_DOUBLE_EQ(imo_first_overshoot_limit_10(40.0), 20.0);
  EXPECT_DOUBLE_EQ(imo_second_overshoot_limit_10(5.0), 25.0);
  EXPECT_DOUBLE_EQ(imo_second_overshoot_limit_10(20.0), 32.5);
  EXPECT_DOUBLE_EQ(imo_second_overshoot_limit_10(30.0), 40.0);
}

TEST(ZigzagImo, FullScaleLOverUForTheModel) {
  // KVLCC2 full scale: 320 m at 15.5 kn = 7.974 m/s → 40.1 s; the 7 m model at 1.179 m/s and
  // λ = 45.7 must give the same.
  const Ship s = kvlcc2();
  EXPECT_NEAR(full_scale_l_over_u(s), 7.0 / 1.179 * std::sqrt(45.7), 1e-12);
  EXPECT_NEAR(full_scale_l_over_u(s), 320.0 / (15.5 * 1852.0 / 3600.0), 0.1);
}

TEST(ZigzagImo, CriteriaReportedForTheStandardTests) {
  const Ship s = kvlcc2();
  const ZigzagResult z = zigzag(s, 10, 10);
  const auto c = imo_criteria(s, z);
  ASSERT_EQ(c.size(), 3u);
  EXPECT_DOUBLE_EQ(c[0].limit, 20.0);  // L/U ≥ 30 s at full scale
  EXPECT_DOUBLE_EQ(c[1].limit, 40.0);
  // Initial turning ability (MSC.137(76) 5.3.2): ≤ 2.5 L run to a 10° heading change.
  EXPECT_DOUBLE_EQ(c[2].limit, 2.5);
  EXPECT_DOUBLE_EQ(c[2].value, z.distance_to_first_execute_m / s.L);
  // The distance run is at least the straight-line distance from the start.
  const State& at = z.events.front().s;
  EXPECT_GE(z.distance_to_first_execute_m, std::hypot(at.x0, at.y0));
  EXPECT_LT(z.distance_to_first_execute_m, 1.001 * std::hypot(at.x0, at.y0));
  EXPECT_EQ(c[0].pass, z.first_overshoot_deg <= 20.0);
  EXPECT_EQ(imo_criteria(s, zigzag(s, 20, 20)).size(), 1u);
  EXPECT_TRUE(imo_criteria(s, zigzag(s, 15, 15)).empty());
  const TurnResult t = turning_circle(s, 35);
  const auto ct = imo_criteria(s, t);
  ASSERT_EQ(ct.size(), 2u);
  EXPECT_DOUBLE_EQ(ct[0].value, t.advance_m / s.L);
  EXPECT_DOUBLE_EQ(ct[1].limit, 5.0);
  EXPECT_TRUE(ct[1].pass);
}

TEST(ZigzagImo, FailingAndIncompleteRunsDoNotPass) {
  const Ship s = kvlcc2();
  ZigzagResult z;
  z.delta_deg = z.psi_deg = 10.0;
  z.complete = true;
  z.first_overshoot_deg = 20.5;  // above the 20° limit at L/U = 40 s
  z.second_overshoot_deg = 39.0;
  z.execute_times = {10.0};
  z.distance_to_first_execute_m = 2.6 * s.L;
  auto c = imo_criteria(s, z);
  ASSERT_EQ(c.size(), 3u);
  EXPECT_FALSE(c[0].pass);
  EXPECT_TRUE(c[1].pass);
  EXPECT_FALSE(c[2].pass);
  z.complete = false;  // stopped before the third reversal: nothing passes on a partial run
  z.first_overshoot_deg = 1.0;
  EXPECT_FALSE(imo_criteria(s, z)[0].pass);
  // A full-scale ship with L/U = 20 s: first-overshoot limit 15°.
  Ship fs = s;
  fs.scale = 1.0;
  fs.approach_speed = fs.L / 20.0;
  z.complete = true;
  z.first_overshoot_deg = 14.0;
  c = imo_criteria(fs, z);
  EXPECT_DOUBLE_EQ(c[0].limit, 15.0);
  EXPECT_TRUE(c[0].pass);
}

TEST(ZigzagManoeuvre, OvershootsConvergeAtFourthOrder) {
  // Rudder kinks, model kinks (γ_R, C_2 switching) and events all fall on step boundaries, so the
  // classical RK4 order 4 shows: halving the step divides the change by about 2⁴ = 16.
  const Ship s = kvlcc2();
  double os1[3], os2[3];
  for (int k = 0; k < 3; ++k) {
    SimOptions o;
    o.dt = s.L / s.approach_speed / (25.0 * (1 << k));
    const ZigzagResult z = zigzag(s, 10, 10, +1, o);
    os1[k] = z.first_overshoot_deg;
    os2[k] = z.second_overshoot_deg;
  }
  const double r1 = std::abs(os1[0] - os1[1]) / std::abs(os1[1] - os1[2]);
  const double r2 = std::abs(os2[0] - os2[1]) / std::abs(os2[1] - os2[2]);
  EXPECT_GT(r1, 10.0);
  EXPECT_LT(r1, 24.0);
  EXPECT_GT(r2, 10.0);
  EXPECT_LT(r2, 24.0);
}
