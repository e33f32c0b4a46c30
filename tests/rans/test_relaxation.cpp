// The automatic pressure relaxation: the stall rule on residual histories (a pure function) and
// the solver's single drop from 1 to Settings::stall_pressure_relaxation (docs/rans.md, "The fine
// O-O grid").
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <vector>

#include "grids.hpp"
#include "hullopt/rans/solver.hpp"

namespace hr = hullopt::rans;

namespace {

// A history of n iterations with continuity residual mass(iteration), iterations from 1.
std::vector<hr::IterationRecord> history(int n, const std::function<double(int)>& mass) {
  std::vector<hr::IterationRecord> h(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    h[static_cast<std::size_t>(i)].iteration = i + 1;
    h[static_cast<std::size_t>(i)].mass = mass(i + 1);
  }
  return h;
}

// The first history length at which the rule fires (0: never up to n).
int first_stall(int n, const std::function<double(int)>& mass, const hr::StallRule& rule = {}) {
  const auto h = history(n, mass);
  for (int k = 1; k <= n; ++k)
    if (hr::continuity_stalled(std::span(h).first(static_cast<std::size_t>(k)), rule)) return k;
  return 0;
}

// The fine grid's pattern at relaxation 1: a fall to ~0.15 by iteration 60, then oscillation
// between 0.1 and 0.25 (docs/rans.md).
double stalled_mass(int it) {
  const double base = it < 60 ? std::exp(-it * std::log(1.0 / 0.15) / 60.0) : 0.15;
  return it < 60 ? base : base + 0.1 * std::sin(0.7 * it) * (it % 3 == 0 ? -0.5 : 1.0);
}

// Measured normalised continuity residuals (residuals.csv, 3 digits), Baldwin-Lomax at Rn 3.11e6,
// relaxation 1, grids of `hullopt grid examples/hulls/tanker_v.igs --level L --prop
// 3.92,-0.1858,0.1233,0.0206` (docs/rans.md): the fine grid's first 150 iterations (stalling), the
// medium grid's first 300 (converged at 505).
const std::vector<double> kFineMass = {
    1,      1,      0.332,  0.174,  0.112,  0.0957, 0.0909, 0.0898, 0.0916, 0.0958, 0.1,    0.102,
    0.104,  0.104,  0.102,  0.104,  0.101,  0.105,  0.104,  0.109,  0.109,  0.114,  0.111,  0.112,
    0.107,  0.105,  0.097,  0.0931, 0.0847, 0.0819, 0.0771, 0.0779, 0.0785, 0.0812, 0.0811, 0.0826,
    0.0793, 0.0787, 0.0728, 0.0715, 0.0656, 0.0654, 0.062,  0.063,  0.0621, 0.0636, 0.0631, 0.0638,
    0.062,  0.0618, 0.0588, 0.0592, 0.0572, 0.0586, 0.0574, 0.0578, 0.056,  0.0555, 0.0532, 0.0522,
    0.0504, 0.0501, 0.0494, 0.0511, 0.052,  0.0546, 0.0548, 0.0558, 0.0545, 0.0537, 0.0509, 0.0485,
    0.0452, 0.0435, 0.0423, 0.0436, 0.0448, 0.0472, 0.0482, 0.049,  0.048,  0.0462, 0.0433, 0.0404,
    0.0377, 0.0362, 0.0359, 0.0363, 0.0363, 0.0364, 0.0358, 0.0346, 0.0333, 0.032,  0.0311, 0.0304,
    0.0309, 0.0317, 0.0333, 0.0352, 0.0369, 0.0387, 0.0404, 0.0417, 0.0429, 0.0442, 0.0456, 0.0473,
    0.0485, 0.0499, 0.0515, 0.0526, 0.054,  0.0554, 0.0572, 0.0579, 0.0598, 0.0605, 0.0608, 0.0608,
    0.0614, 0.0615, 0.0634, 0.0626, 0.0649, 0.0654, 0.0677, 0.0688, 0.0698, 0.0716, 0.0712, 0.0721,
    0.0737, 0.0764, 0.0777, 0.0776, 0.0788, 0.0794, 0.0805, 0.0837, 0.0859, 0.0877, 0.0888, 0.0887,
    0.0903, 0.0897, 0.0922, 0.0908, 0.0927, 0.0951,
};
const std::vector<double> kMediumMass = {
    1,        1,        0.368,    0.17,     0.0948,   0.0706,   0.0538,   0.0417,   0.0342,
    0.0299,   0.0242,   0.0219,   0.0186,   0.0166,   0.0146,   0.0131,   0.0118,   0.0108,
    0.00964,  0.00876,  0.00782,  0.00705,  0.00638,  0.00582,  0.0053,   0.00484,  0.00446,
    0.00416,  0.00391,  0.00366,  0.00342,  0.00328,  0.00304,  0.00295,  0.00279,  0.00276,
    0.00261,  0.0026,   0.0025,   0.0025,   0.00247,  0.00239,  0.00229,  0.00208,  0.00204,
    0.00187,  0.0018,   0.00182,  0.00181,  0.00174,  0.00177,  0.00173,  0.00169,  0.00161,
    0.00165,  0.00156,  0.00155,  0.00142,  0.00137,  0.0012,   0.00105,  0.000989, 0.00091,
    0.000821, 0.000756, 0.000692, 0.000631, 0.000568, 0.000544, 0.000505, 0.000503, 0.000471,
    0.000447, 0.000435, 0.000402, 0.000382, 0.000354, 0.000353, 0.00034,  0.000335, 0.000335,
    0.00034,  0.000311, 0.000303, 0.000299, 0.000293, 0.000283, 0.000279, 0.000284, 0.000298,
    0.000305, 0.000323, 0.000335, 0.000349, 0.000351, 0.000354, 0.000365, 0.000344, 0.000332,
    0.000319, 0.000304, 0.00029,  0.000286, 0.000281, 0.000283, 0.000282, 0.000274, 0.000259,
    0.000235, 0.000231, 0.000229, 0.000251, 0.000265, 0.000248, 0.000252, 0.000267, 0.000279,
    0.00029,  0.00029,  0.000258, 0.000234, 0.000206, 0.000187, 0.000172, 0.000165, 0.000159,
    0.000155, 0.000149, 0.000134, 0.000126, 0.000114, 0.000112, 0.000108, 0.000116, 0.000116,
    0.000113, 0.000113, 0.000115, 0.000122, 0.000118, 0.000109, 9.51e-05, 8.78e-05, 7.65e-05,
    6.98e-05, 6.89e-05, 6.74e-05, 7.03e-05, 7.36e-05, 7.34e-05, 7.11e-05, 6.93e-05, 6.26e-05,
    6.23e-05, 5.47e-05, 5.52e-05, 5.18e-05, 5.27e-05, 5.23e-05, 5.38e-05, 5.41e-05, 5.31e-05,
    6.38e-05, 4.97e-05, 4.68e-05, 4.27e-05, 4.04e-05, 3.8e-05,  3.47e-05, 3.75e-05, 4.44e-05,
    4.54e-05, 4.73e-05, 4.7e-05,  3.91e-05, 4.38e-05, 3.2e-05,  3.7e-05,  2.71e-05, 3.97e-05,
    3.05e-05, 3.4e-05,  3.06e-05, 3.89e-05, 3.3e-05,  2.68e-05, 2.77e-05, 2.78e-05, 3.62e-05,
    3.31e-05, 3.12e-05, 2.98e-05, 3.81e-05, 3.3e-05,  2.69e-05, 2.5e-05,  3.24e-05, 3.14e-05,
    2.82e-05, 3.26e-05, 4e-05,    3.31e-05, 2.88e-05, 3.12e-05, 3.47e-05, 2.9e-05,  2.08e-05,
    1.97e-05, 1.98e-05, 2.07e-05, 2.06e-05, 2.11e-05, 2.56e-05, 2.92e-05, 3.18e-05, 3.09e-05,
    3.03e-05, 2.98e-05, 2.15e-05, 2.02e-05, 1.98e-05, 2.44e-05, 2.9e-05,  2.74e-05, 3.29e-05,
    2.6e-05,  3.12e-05, 2.98e-05, 3.01e-05, 2.03e-05, 2.05e-05, 2.54e-05, 2.37e-05, 1.76e-05,
    2.1e-05,  2.81e-05, 2.59e-05, 2.02e-05, 2.38e-05, 2.73e-05, 2.53e-05, 1.75e-05, 2.02e-05,
    2.33e-05, 2.29e-05, 1.53e-05, 1.97e-05, 2.25e-05, 2.22e-05, 1.51e-05, 1.71e-05, 1.99e-05,
    2.04e-05, 1.34e-05, 1.51e-05, 2.02e-05, 1.94e-05, 1.4e-05,  1.73e-05, 1.73e-05, 1.84e-05,
    1.33e-05, 1.56e-05, 1.72e-05, 1.97e-05, 1.3e-05,  1.45e-05, 1.66e-05, 1.76e-05, 1.25e-05,
    1.43e-05, 1.63e-05, 1.73e-05, 1.42e-05, 1.35e-05, 1.57e-05, 1.71e-05, 1.24e-05, 1.27e-05,
    1.51e-05, 1.69e-05, 1.3e-05,  1.52e-05, 1.56e-05, 1.64e-05, 1.29e-05, 1.32e-05, 1.42e-05,
    1.55e-05, 1.32e-05, 1.51e-05, 1.44e-05, 1.77e-05, 1.33e-05, 1.52e-05, 1.3e-05,  1.56e-05,
    1.23e-05, 1.45e-05, 1.19e-05,
};

std::function<double(int)> measured(const std::vector<double>& m) {
  return [&m](int it) { return m[static_cast<std::size_t>(it - 1)]; };
}

hr::Settings laminar_plate_settings() {
  hr::Settings s;
  s.reynolds = 1e5;
  s.model = hr::TurbulenceModel::Laminar;
  return s;
}

// A rule that fires at iteration 20 on any history that has not fallen by 9 orders in a window.
hr::StallRule forced_rule() {
  hr::StallRule r;
  r.start = 20;
  r.window = 5;
  r.level = 0.0;
  r.progress = 1e-9;
  return r;
}

}  // namespace

TEST(RansRelaxation, StallRuleFiresOnAPlateauAtItsStartAndNotBefore) {
  EXPECT_EQ(first_stall(400, stalled_mass), 150);
  // The plateau's dips reach 0.05: above the level (0.01), so the rule holds through them.
  const auto h = history(400, stalled_mass);
  double lowest = 1.0;
  for (const auto& r : h) lowest = std::min(lowest, r.mass);
  EXPECT_GT(lowest, 0.03);
  EXPECT_LT(lowest, 0.1);
}

TEST(RansRelaxation, StallRuleOnTheMeasuredHullHistories) {
  // The fine grid stalls (fires as soon as the rule may, at 150: window minimum 3.7e-2 against a
  // level of 1e-2); the medium grid, converging, never comes near it (window minimum <= 6.7e-5).
  EXPECT_EQ(first_stall(static_cast<int>(kFineMass.size()), measured(kFineMass)), 150);
  EXPECT_EQ(first_stall(static_cast<int>(kMediumMass.size()), measured(kMediumMass)), 0);
  // ... and would not even with a level 100x lower.
  hr::StallRule low;
  low.level = 1e-4;
  EXPECT_EQ(first_stall(static_cast<int>(kMediumMass.size()), measured(kMediumMass), low), 0);
}

TEST(RansRelaxation, StallRuleLeavesConvergingHistoriesAlone) {
  // Two orders per 100 iterations (the converging hull runs) and a slower fall that still halves
  // in every window of 50 (exp(-it/50): x 0.37 per window).
  EXPECT_EQ(first_stall(600, [](int it) { return std::pow(10.0, -it / 50.0); }), 0);
  EXPECT_EQ(first_stall(600, [](int it) { return std::exp(-it / 50.0); }), 0);
  // A low plateau (Baldwin-Lomax's stern oscillation at ~1e-3 of the start) is not a stall of the
  // coupling: below the level.
  EXPECT_EQ(first_stall(600,
                        [](int it) {
                          return it < 100 ? std::pow(10.0, -it / 33.0)
                                          : 1e-3 * (1.5 + std::sin(it));
                        }),
            0);
}

TEST(RansRelaxation, StallRuleNeedsBothHighAndNotFalling) {
  // High but falling faster than the progress factor: no; the same level without the fall: yes.
  EXPECT_EQ(first_stall(160, [](int it) { return 0.9 * std::exp(-it / 60.0); }), 0);
  EXPECT_EQ(first_stall(160, [](int) { return 0.9; }), 150);
  // Falling too slowly (x 0.78 per window) while above the level counts as stalled.
  EXPECT_EQ(first_stall(160, [](int it) { return std::exp(-it / 200.0); }), 150);
  // The rule's own parameters: a lower level lets the same plateau fire, a higher one does not.
  hr::StallRule r;
  r.level = 0.3;
  EXPECT_EQ(first_stall(400, stalled_mass, r), 0);
  r.level = 0.03;
  r.start = 200;
  EXPECT_EQ(first_stall(400, stalled_mass, r), 200);
  EXPECT_FALSE(hr::continuity_stalled({}, hr::StallRule{}));
}

TEST(RansRelaxation, DefaultsOnAConvergingCaseAreTheExplicitOne) {
  // The automatic relaxation that never finds a stall is the relaxation-1 run, bitwise.
  const auto g = hr::test::flat_plate({});
  hr::Settings s = laminar_plate_settings();
  hr::Solver a(g, s);
  s.pressure_relaxation = 1.0;
  hr::Solver b(g, s);
  const auto ra = a.run(400), rb = b.run(400);
  EXPECT_TRUE(ra.converged);
  EXPECT_EQ(ra.iterations, rb.iterations);
  EXPECT_EQ(ra.pressure_relaxation_drop, 0);
  EXPECT_EQ(a.pressure_relaxation_drop(), 0);
  EXPECT_EQ(a.pressure_relaxation(), 1.0);
  for (std::size_t i = 0; i < ra.history.size(); ++i) {
    ASSERT_EQ(ra.history[i].mass, rb.history[i].mass) << i;
    ASSERT_EQ(ra.history[i].pressure_relaxation, 1.0) << i;
  }
  EXPECT_EQ(a.forces().ct, b.forces().ct);
}

TEST(RansRelaxation, StallDropsOnceAndAnExplicitValueIsKept) {
  const auto g = hr::test::flat_plate({});
  hr::Settings s = laminar_plate_settings();
  s.residual_drop = 1e-7;
  s.pressure_stall = forced_rule();
  hr::Solver autom(g, s);
  const auto ra = autom.run(1500);
  EXPECT_EQ(ra.pressure_relaxation_drop, 20);
  EXPECT_EQ(autom.pressure_relaxation_drop(), 20);
  EXPECT_EQ(autom.pressure_relaxation(), 0.5);
  ASSERT_GT(ra.history.size(), 21u);
  EXPECT_EQ(ra.history[19].pressure_relaxation, 1.0);  // iteration 20
  EXPECT_EQ(ra.history[20].pressure_relaxation, 0.5);  // iteration 21 on
  EXPECT_EQ(ra.history.back().pressure_relaxation, 0.5);
  EXPECT_TRUE(ra.converged);

  // Set explicitly, the same rule changes nothing: relaxation 1 throughout.
  hr::Settings e = s;
  e.pressure_relaxation = 1.0;
  hr::Solver expl(g, e);
  const auto re = expl.run(1500);
  EXPECT_EQ(re.pressure_relaxation_drop, 0);
  EXPECT_EQ(expl.pressure_relaxation(), 1.0);
  for (const auto& r : re.history) ASSERT_EQ(r.pressure_relaxation, 1.0) << r.iteration;
  EXPECT_TRUE(re.converged);

  // Both are the same discrete solution: the relaxation changes the path only.
  hr::Settings h = s;
  h.pressure_relaxation = 0.5;
  hr::Solver half(g, h);
  EXPECT_TRUE(half.run(1500).converged);
  std::printf("C_F auto %.10e (%d it.), 1: %.10e (%d), 0.5: %.10e\n", autom.forces().cf,
              ra.iterations, expl.forces().cf, re.iterations, half.forces().cf);
  EXPECT_NEAR(autom.forces().cf, expl.forces().cf, 1e-5 * expl.forces().cf);
  EXPECT_NEAR(autom.forces().cf, half.forces().cf, 1e-5 * half.forces().cf);
}

TEST(RansRelaxation, RestartAcrossTheDropIsTheContinuousRun) {
  const auto g = hr::test::flat_plate({});
  hr::Settings s = laminar_plate_settings();
  s.pressure_stall = forced_rule();
  hr::Solver a(g, s), b(g, s);
  a.run(40);
  b.run(30);  // dropped after 20
  hr::Solver c(g, s);
  c.set_state(b.state());
  EXPECT_EQ(c.pressure_relaxation(), 0.5);
  EXPECT_EQ(c.pressure_relaxation_drop(), 20);
  c.run(10);
  const auto ua = a.cell_velocities(), uc = c.cell_velocities();
  for (std::size_t i = 0; i < ua.size(); ++i) ASSERT_EQ(ua[i], uc[i]) << "cell " << i;
  // A solver with a set relaxation ignores the state's automatic one.
  hr::Settings e = s;
  e.pressure_relaxation = 0.8;
  hr::Solver d(g, e);
  d.set_state(b.state());
  EXPECT_EQ(d.pressure_relaxation(), 0.8);
  EXPECT_EQ(d.pressure_relaxation_drop(), 0);
}

TEST(RansRelaxation, BadSettingsAreRefused) {
  const auto g = hr::test::flat_plate({});
  hr::Settings s = laminar_plate_settings();
  s.pressure_relaxation = 0.0;
  EXPECT_THROW(hr::Solver(g, s), hr::SetupError);
  s.pressure_relaxation.reset();
  s.stall_pressure_relaxation = 1.5;
  EXPECT_THROW(hr::Solver(g, s), hr::SetupError);
  s.stall_pressure_relaxation = 0.5;
  s.pressure_stall.window = 0;
  EXPECT_THROW(hr::Solver(g, s), hr::SetupError);
}

// SIMPLE with velocity relaxation 0.8 on the laminar plate diverges at pressure relaxation 1
// (iteration 12) and 0.5 (iteration 63) and converges at 0.25 (measured): the pattern of KCS's
// stern cap at Rn 3.11e6 (docs/grid.md, "The RANS diverges on KCS's grids").
hr::Settings diverging_at_half() {
  hr::Settings s = laminar_plate_settings();
  s.coupling = hr::Coupling::Simple;
  s.velocity_relaxation = 0.8;
  return s;
}

TEST(RansRelaxation, ADivergedRunStartsAgainAtHalfThePressureRelaxation) {
  const auto g = hr::test::flat_plate({});
  const hr::Settings s = diverging_at_half();
  hr::Solver autom(g, s);
  const auto ra = autom.run(1000);
  EXPECT_TRUE(ra.converged);
  EXPECT_EQ(ra.divergence_restarts, 2);
  EXPECT_EQ(autom.divergence_restarts(), 2);
  EXPECT_EQ(autom.pressure_relaxation(), 0.25);
  ASSERT_FALSE(ra.history.empty());
  EXPECT_EQ(ra.history.front().iteration, 1);  // the last start is from the initial state
  EXPECT_EQ(static_cast<int>(ra.history.size()), ra.iterations);
  for (const auto& r : ra.history) ASSERT_EQ(r.pressure_relaxation, 0.25) << r.iteration;

  // The same run as one set to 0.25 from the start, bit for bit.
  hr::Settings q = s;
  q.pressure_relaxation = 0.25;
  hr::Solver quarter(g, q);
  const auto rq = quarter.run(1000);
  EXPECT_EQ(ra.iterations, rq.iterations);
  const auto ua = autom.cell_velocities(), uq = quarter.cell_velocities();
  for (std::size_t i = 0; i < ua.size(); ++i) ASSERT_EQ(ua[i], uq[i]) << "cell " << i;

  // A restart from its state keeps the lowered relaxation and the count.
  hr::Solver c(g, s);
  c.set_state(autom.state());
  EXPECT_EQ(c.pressure_relaxation(), 0.25);
  EXPECT_EQ(c.divergence_restarts(), 2);
}

TEST(RansRelaxation, DivergenceBelowTheLowestRelaxationOrWithASetOneReachesTheCaller) {
  const auto g = hr::test::flat_plate({});
  hr::Settings s = diverging_at_half();
  s.min_pressure_relaxation = 0.5;  // one restart (at 0.5), which diverges too
  hr::Solver a(g, s);
  try {
    (void)a.run(1000);
    ADD_FAILURE() << "no divergence";
  } catch (const hr::DivergenceError& e) {
    EXPECT_NE(std::string(e.what()).find("after 1 restart(s)"), std::string::npos) << e.what();
    EXPECT_EQ(e.iteration(), 63);
  }
  hr::Settings e = diverging_at_half();
  e.pressure_relaxation = 1.0;  // set: used as given, no restart
  hr::Solver b(g, e);
  EXPECT_THROW((void)b.run(1000), hr::DivergenceError);
  EXPECT_EQ(b.divergence_restarts(), 0);
  hr::Settings bad = diverging_at_half();
  bad.min_pressure_relaxation = 0.0;
  EXPECT_THROW(hr::Solver(g, bad), hr::SetupError);
}
