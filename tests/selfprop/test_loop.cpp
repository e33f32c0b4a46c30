// The self-propulsion loop on cheap analytic flows whose ship point is known in closed form, and
// the root finders it uses.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <vector>

#include "hullopt/selfprop/result_io.hpp"
#include "hullopt/selfprop/roots.hpp"
#include "hullopt/selfprop/self_propulsion.hpp"

namespace fs = std::filesystem;
using namespace hullopt::selfprop;

TEST(Roots, BrentFindsBracketedRoots) {
  EXPECT_NEAR(brent_root([](double x) { return x * x - 2.0; }, 0.0, 2.0), std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(brent_root([](double x) { return std::cos(x) - x; }, 0.0, 1.0), 0.7390851332151607,
              1e-12);
  EXPECT_THROW((void)brent_root([](double x) { return x * x + 1.0; }, -1.0, 1.0),
               std::invalid_argument);
}

TEST(Roots, SafeguardedSecantConvergesAndStaysInTheBracket) {
  // g(x) = x³ − 8, root 2; a poor first slope.
  SafeguardedSecant s(1.0, 0.3);
  double x = 1.0;
  for (int i = 0; i < 60 && std::abs(x * x * x - 8.0) > 1e-12; ++i) x = s.next(x, x * x * x - 8.0);
  EXPECT_NEAR(x, 2.0, 1e-10);
  // Noisy g: still converges to within the noise.
  SafeguardedSecant n(3.0, 0.3);
  x = 3.0;
  for (int i = 0; i < 200; ++i) {
    const double noise = 1e-3 * std::sin(17.0 * i);
    x = n.next(x, 3.0 * (x - 1.5) + noise);
  }
  EXPECT_NEAR(x, 1.5, 2e-3);
  EXPECT_THROW(SafeguardedSecant(0.0), std::invalid_argument);
}

namespace {

// A flow that knows momentum theory: towed axial velocity 1 − w(r) at the disk, the propeller
// adds the induced velocity of an annulus-by-annulus actuator disk, the resistance grows with
// thrust by a fixed thrust-deduction fraction, and everything relaxes toward its equilibrium
// at a fixed rate per iteration (an unconverged "solver").
class AnalyticFlow final : public FlowModel {
 public:
  AnalyticFlow(const PropellerGeometry& g, double ct0, double t_deduction, double rho, double u0,
               double lpp, double relax)
      : g_(g), ct0_(ct0), t_(t_deduction), rho_(rho), u0_(u0), lpp_(lpp), relax_(relax) {
    const int nx = 4, ny = 24, nz = 24;
    const Eigen::Vector3d lo = g.centre - Eigen::Vector3d(0.02, 0.6 * g.diameter, 0.6 * g.diameter);
    const Eigen::Vector3d h =
        Eigen::Vector3d(0.04 / nx, 1.2 * g.diameter / ny, 1.2 * g.diameter / nz);
    for (int k = 0; k < nz; ++k)
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
          centres_.push_back(lo + h.cwiseProduct(Eigen::Vector3d(i + 0.5, j + 0.5, k + 0.5)));
          half_.push_back(0.5 * h);
          volumes_.push_back(h.prod());
        }
    disk_ = find_disk_cells(g, 0.1 * g.diameter, CellSet{centres_, volumes_, half_});
    radius_.assign(centres_.size(), 0.0);
    for (std::size_t m = 0; m < disk_.cell.size(); ++m) radius_[disk_.cell[m]] = disk_.radius[m];
    vel_.resize(centres_.size());
    for (std::size_t c = 0; c < centres_.size(); ++c) vel_[c] = Eigen::Vector3d(nominal(c), 0, 0);
    ct_ = ct0_;
  }
  double nominal(std::size_t c) const {
    const double r = radius_[c] > 0 ? radius_[c] : (centres_[c] - g_.centre).tail<2>().norm();
    return 0.55 + 0.35 * std::min(1.0, r / g_.radius());  // a wake deepest at the hub
  }
  std::span<const Eigen::Vector3d> cell_centres() const override { return centres_; }
  std::span<const double> cell_volumes() const override { return volumes_; }
  std::span<const Eigen::Vector3d> cell_half_extents() const override { return half_; }
  std::span<const Eigen::Vector3d> cell_velocities() const override { return vel_; }
  void set_body_force(std::vector<Eigen::Vector3d> f) override { force_ = std::move(f); }
  FlowStep iterate(int iterations) override {
    // Thrust of the force now applied, and the equilibrium it drives.
    double thrust = 0.0;
    for (std::size_t c = 0; c < force_.size(); ++c) thrust += force_[c].x() * volumes_[c];
    thrust *= rho_ * u0_ * u0_ / lpp_;
    const HoughOrdway load(g_, 0.1 * g_.diameter, thrust, 0.0);
    const double q = 0.5 * rho_ * u0_ * u0_ * s0_;
    const double ct_eq = ct0_ + t_ * thrust / q;
    for (int it = 0; it < iterations; ++it) {
      for (std::size_t c = 0; c < centres_.size(); ++c) {
        const double ue = nominal(c);
        double up = 0.0;
        if (radius_[c] > 0.0) {
          const double tau = load.axial(radius_[c]) * 0.1 * g_.diameter / (rho_ * u0_ * u0_);
          up = 0.5 * (-ue + std::sqrt(ue * ue + 2.0 * tau));  // τ = 2 u_p (u_e + u_p)
        }
        vel_[c].x() += relax_ * (ue + response_ * up - vel_[c].x());
      }
      ct_ += relax_ * (ct_eq - ct_);
      ++count_;
    }
    return {iterations, false};
  }
  // Optionally with a deterministic iteration-to-iteration wobble, as an unconverged RANS has.
  double resistance_coefficient() const override {
    return ct_ * (1.0 + noise_ * std::sin(0.7 * count_));
  }
  void set_noise(double relative) { noise_ = relative; }
  // The disk accelerates by this many times the momentum-theory induction (1: exactly), as a
  // RANS whose disk cells respond more strongly than the loop's subtracted induction assumes.
  void set_response(double factor) { response_ = factor; }
  double wetted_surface() const override { return s0_; }
  double reference_length() const override { return lpp_; }

  const DiskCells& disk() const { return disk_; }

 private:
  PropellerGeometry g_;
  double ct0_, t_, rho_, u0_, lpp_, relax_, s0_ = 8.0, ct_, noise_ = 0.0, response_ = 1.0;
  int count_ = 0;
  std::vector<Eigen::Vector3d> centres_, half_, vel_, force_;
  std::vector<double> volumes_, radius_;
  DiskCells disk_;
};

Propeller tanker_screw() {
  return default_tanker_propeller(5.5172, 0.3586);
}

// The interactive model with the loop's tolerances tight enough for the closed-form checks.
Settings tight_interactive_settings() {
  Settings s;
  s.propeller_model = PropellerModel::Interactive;
  s.iterations_per_update = 40;
  s.towed_iterations = 10;
  s.force_tolerance = 1e-4;
  s.rate_tolerance = 1e-5;
  s.max_updates = 200;
  return s;
}

}  // namespace

TEST(SelfPropulsionLoop, FindsTheClosedFormShipPoint) {
  const Propeller p = tanker_screw();
  Conditions c;
  c.reynolds = 4.6e6;
  c.scale_ratio = 58.0;
  c.delta_cf = 0.0;
  const double lpp = 5.5172, u0 = c.reynolds * c.nu / lpp, t_ded = 0.2;
  AnalyticFlow flow(p.geometry, 4.2e-3, t_ded, c.rho, u0, lpp, 0.05);
  Settings s;
  s.iterations_per_update = 40;
  s.towed_iterations = 10;
  s.force_tolerance = 1e-4;
  s.rate_tolerance = 1e-5;
  s.max_updates = 200;
  const SelfPropulsionResult r = run_self_propulsion(flow, p, c, s);
  ASSERT_TRUE(r.converged) << r.updates;

  // Closed form: R_SP = R_tow + t T, T = R_SP − SFC → T = (R_tow − SFC)/(1 − t).
  const double q = 0.5 * c.rho * u0 * u0 * 8.0;
  const double rt_tow = 4.2e-3 * q;
  const double cf0m = 0.075 / std::pow(std::log10(c.reynolds) - 2, 2);
  const double rn_s = c.reynolds * std::pow(58.0, 1.5) * c.nu / c.nu_ship;
  const double cf0s = 0.075 / std::pow(std::log10(rn_s) - 2, 2);
  const double sfc = q * (4.2e-3 / cf0m) * (cf0m - cf0s);
  const double thrust = (rt_tow - sfc) / (1 - t_ded);
  EXPECT_NEAR(r.sfc / sfc, 1.0, 1e-12);
  EXPECT_NEAR(r.rt_tow / rt_tow, 1.0, 1e-12);
  EXPECT_NEAR(r.thrust / thrust, 1.0, 5e-4);
  EXPECT_NEAR(r.factors.one_minus_t, 1 - t_ded, 5e-4);
  // The effective inflow recovers the towed (nominal) wake here: the flow has no interaction.
  EXPECT_NEAR(r.one_minus_we, r.one_minus_wn, 1e-6);
  // n from K_T(J)/J² = T/(ρ V_A² D²) at V_A = U (1 − w_n), solved here by bisection.
  const double va = u0 * r.one_minus_wn, d = p.geometry.diameter;
  const double target = thrust / (c.rho * va * va * d * d);
  double a = 0.05, b = p.open_water->j_zero_thrust();
  for (int i = 0; i < 200; ++i) {
    const double m = 0.5 * (a + b);
    (p.open_water->kt(m) / (m * m) > target ? a : b) = m;
  }
  EXPECT_NEAR(r.j, a, 1e-3);
  EXPECT_NEAR(r.n / (va / (a * d)), 1.0, 1e-3);
  // Prescribed body force: thrust identity gives J_T = J, so 1 − w_T = 1 − w_e and η_R = 1.
  EXPECT_NEAR(r.factors.one_minus_wt, r.one_minus_we, 1e-3);
  EXPECT_NEAR(r.factors.eta_r, 1.0, 1e-9);
  EXPECT_NEAR(r.factors.dhp_w, 2 * std::numbers::pi * r.n * r.torque, 1e-9);
  // The body force on the flow is the thrust found.
  EXPECT_NEAR(r.axial_scale, 1.0, 5e-3);
}

namespace {

// T of the closed-form ship point of AnalyticFlow: R_SP = R_tow + t T and T = R_SP − SFC.
double closed_form_thrust(const Conditions& c, double u0, double ct0, double t_ded) {
  const double q = 0.5 * c.rho * u0 * u0 * 8.0;
  const double cf0m = ittc57(c.reynolds);
  const double rn_s = c.reynolds * std::pow(c.scale_ratio, 1.5) * c.nu / c.nu_ship;
  const double sfc = c.scale_ratio == 1.0 ? 0.0 : q * (ct0 / cf0m) * (cf0m - ittc57(rn_s));
  return (ct0 * q - sfc) / (1 - t_ded);
}

// The KVLCC2 model's towing condition used by the loop tests: Rn 4.6e6, scale 58, Lpp 5.5172 m.
struct ModelCase {
  Conditions c;
  double lpp = 5.5172, u0 = 0.0;
};
ModelCase kvlcc2_model() {
  ModelCase m;
  m.c.reynolds = 4.6e6;
  m.c.scale_ratio = 58.0;
  m.u0 = m.c.reynolds * m.c.nu / m.lpp;
  return m;
}

}  // namespace

TEST(SelfPropulsionLoop, SlowFlowIsNotStoppedByTheForceBalanceAlone) {
  // The flow relaxes with a time constant of 400 iterations: per 20-iteration update n moves by
  // less than the rate tolerance long before the flow has settled, so force balance and rate
  // alone stop far from the ship point; the flow band over the window does not.
  const Propeller p = tanker_screw();
  const auto [c, lpp, u0] = kvlcc2_model();
  const double thrust = closed_form_thrust(c, u0, 4.2e-3, 0.2);
  Settings s;
  s.towed_iterations = 10;
  s.iterations_per_update = 20;
  s.max_updates = 400;
  s.flow_window = 400;
  s.flow_tolerance = 5e-4;
  AnalyticFlow slow(p.geometry, 4.2e-3, 0.2, c.rho, u0, lpp, 1.0 / 400);
  const SelfPropulsionResult r = run_self_propulsion(slow, p, c, s);
  ASSERT_TRUE(r.converged) << r.updates;
  EXPECT_LE(r.flow_change, s.flow_tolerance);
  EXPECT_GE(r.flow_window_iterations, s.flow_window);
  EXPECT_LE(std::abs(r.balance_error), s.force_tolerance);
  // Remaining drift ≈ band / (e^{window/τ} − 1) = 5e-4/1.7 on R_SP; T follows within that.
  EXPECT_NEAR(r.thrust / thrust, 1.0, 1e-3);

  Settings b = s;
  b.flow_tolerance = 1.0;  // force balance and rate only
  AnalyticFlow slow2(p.geometry, 4.2e-3, 0.2, c.rho, u0, lpp, 1.0 / 400);
  const SelfPropulsionResult rb = run_self_propulsion(slow2, p, c, b);
  ASSERT_TRUE(rb.converged);
  EXPECT_LT(rb.sp_iterations, r.sp_iterations);
  EXPECT_GT(std::abs(rb.thrust / thrust - 1.0), 5e-3);  // stopped while the flow was moving
}

TEST(SelfPropulsionLoop, NoisyResistanceStillConverges) {
  // ±3e-4 wobble on C_T between iterations: the model-slope step cannot be thrown off by it.
  const Propeller p = tanker_screw();
  const auto [c, lpp, u0] = kvlcc2_model();
  const double thrust = closed_form_thrust(c, u0, 4.2e-3, 0.2);
  Settings s;
  s.iterations_per_update = 30;
  s.flow_window = 90;
  AnalyticFlow flow(p.geometry, 4.2e-3, 0.2, c.rho, u0, lpp, 0.05);
  flow.set_noise(3e-4);
  const SelfPropulsionResult r = run_self_propulsion(flow, p, c, s);
  ASSERT_TRUE(r.converged) << r.updates << " updates, balance " << r.balance_error;
  EXPECT_NEAR(r.thrust / thrust, 1.0, 3e-3);
}

TEST(SelfPropulsionLoop, UnderRelaxedLoadSettlesAnOverRespondingFlow) {
  // The disk accelerates 4× what the subtracted momentum induction says: more thrust reads as
  // a faster effective inflow, a higher J and less thrust at the next update (a negative loop
  // gain, beyond −1 here: the unrelaxed loop keeps overshooting and does not settle in 60
  // updates). Half of each new load settles, at the same closed-form T (the fixed point does
  // not depend on ω).
  const Propeller p = tanker_screw();
  const auto [c, lpp, u0] = kvlcc2_model();
  const double thrust = closed_form_thrust(c, u0, 4.2e-3, 0.2);
  Settings s;
  s.towed_iterations = 10;
  s.iterations_per_update = 40;
  s.max_updates = 60;
  AnalyticFlow full(p.geometry, 4.2e-3, 0.2, c.rho, u0, lpp, 0.05);
  full.set_response(4.0);
  const SelfPropulsionResult rf = run_self_propulsion(full, p, c, s);
  EXPECT_FALSE(rf.converged) << rf.updates << " updates, balance " << rf.balance_error;
  EXPECT_GT(rf.flow_change, s.flow_tolerance);
  // A period-2 cycle of the load (measured: T alternating between 0 and 6.33 N, n fixed).
  const auto& hf = rf.history;
  const std::size_t last = hf.size() - 1;
  EXPECT_GT(std::abs(hf[last].thrust - hf[last - 1].thrust), 0.1 * thrust);
  EXPECT_NEAR(hf[last].thrust, hf[last - 2].thrust, 1e-3 * thrust);

  Settings h = s;
  h.load_relaxation = 0.5;
  AnalyticFlow half(p.geometry, 4.2e-3, 0.2, c.rho, u0, lpp, 0.05);
  half.set_response(4.0);
  const SelfPropulsionResult rh = run_self_propulsion(half, p, c, h);
  ASSERT_TRUE(rh.converged) << rh.updates << " updates, balance " << rh.balance_error << ", flow "
                            << rh.flow_change;
  EXPECT_NEAR(rh.thrust / thrust, 1.0, 2e-3);
  // The applied load is the one found: the flow's force and the reported thrust agree.
  EXPECT_LE(std::abs(rh.balance_error), h.force_tolerance);

  Settings bad = s;
  bad.load_relaxation = 0.0;
  AnalyticFlow f3(p.geometry, 4.2e-3, 0.2, c.rho, u0, lpp, 0.05);
  EXPECT_THROW((void)run_self_propulsion(f3, p, c, bad), PropellerError);
}

TEST(SelfPropulsionLoop, BudgetExhaustedSaysHowFarFromTheShipPoint) {
  const Propeller p = tanker_screw();
  Conditions c;
  c.reynolds = 4.6e6;
  c.scale_ratio = 58.0;
  const double lpp = 5.5172, u0 = c.reynolds * c.nu / lpp;
  Settings s;
  s.towed_iterations = 10;
  s.iterations_per_update = 10;
  s.max_updates = 4;
  AnalyticFlow slow(p.geometry, 4.2e-3, 0.2, c.rho, u0, lpp, 1.0 / 400);
  const SelfPropulsionResult r = run_self_propulsion(slow, p, c, s);
  EXPECT_FALSE(r.converged);
  EXPECT_EQ(r.updates, 4);
  EXPECT_EQ(r.sp_iterations, 40);
  // The reported point is the one the flow was computed with (n and T of the last update).
  ASSERT_EQ(r.history.size(), 4U);
  EXPECT_EQ(r.n, r.history.back().n);
  EXPECT_EQ(r.thrust, r.history.back().thrust);
  EXPECT_NEAR(r.balance_error, r.history.back().residual / r.history.back().thrust, 1e-15);
  EXPECT_GT(r.flow_change, s.flow_tolerance);
  const nlohmann::json j = to_json(r);
  for (const char* k : {"balance_error", "rate_change", "flow_change", "flow_window_iterations"})
    EXPECT_TRUE(j.contains(k)) << k;
}

TEST(SelfPropulsionLoop, InflowSamplingOffTheDiskGivesTheSameShipPoint) {
  // The analytic flow does not vary along the shaft, so sampling at ±D/4 must change nothing.
  const Propeller p = tanker_screw();
  Conditions c;
  c.reynolds = 4.6e6;
  const double u0 = c.reynolds * c.nu / 5.5172;
  Settings s;
  s.iterations_per_update = 40;
  s.force_tolerance = 1e-4;
  s.rate_tolerance = 1e-5;
  s.max_updates = 200;
  AnalyticFlow a(p.geometry, 4.2e-3, 0.2, c.rho, u0, 5.5172, 0.05);
  const SelfPropulsionResult ra = run_self_propulsion(a, p, c, s);
  s.inflow_sampling_offset = 0.25;
  AnalyticFlow b(p.geometry, 4.2e-3, 0.2, c.rho, u0, 5.5172, 0.05);
  const SelfPropulsionResult rb = run_self_propulsion(b, p, c, s);
  ASSERT_TRUE(ra.converged && rb.converged);
  EXPECT_NEAR(rb.n / ra.n, 1.0, 1e-4);
  EXPECT_NEAR(rb.one_minus_we, ra.one_minus_we, 1e-4);
}

TEST(SelfPropulsionLoop, ResultsAsJsonAndDiskFiles) {
  const Propeller p = tanker_screw();
  Conditions c;
  c.reynolds = 4.6e6;
  AnalyticFlow flow(p.geometry, 4.2e-3, 0.15, c.rho, c.reynolds * c.nu / 5.5172, 5.5172, 0.2);
  Settings s;
  s.iterations_per_update = 20;
  const SelfPropulsionResult r = run_self_propulsion(flow, p, c, s);
  const nlohmann::json j = to_json(r);
  for (const char* k :
       {"n", "kt", "kq", "thrust", "torque", "rt_tow", "rt_sp", "sfc", "thrust_deduction",
        "wake_fraction_taylor", "eta0", "etaR", "etaD", "dhp_w", "dhp_ps", "J"}) {
    ASSERT_TRUE(j.contains(k)) << k;
    EXPECT_TRUE(j.at(k).is_number()) << k;
  }
  EXPECT_NEAR(j.at("thrust_deduction").get<double>(), 1 - r.factors.one_minus_t, 1e-15);
  // Scale 1: the model is the ship, SFC = 0.
  EXPECT_NEAR(r.sfc, 0.0, 1e-12);
  const fs::path dir = fs::path(HULLOPT_BINARY_DIR) / "test_selfprop_loop_out";
  fs::create_directories(dir);
  write_disk_csv(dir / "disk.csv", r);
  write_disk_vtk(dir / "disk.vtk", r);
  std::ifstream csv(dir / "disk.csv");
  std::string line;
  int rows = -1;
  while (std::getline(csv, line)) ++rows;
  EXPECT_EQ(rows, static_cast<int>(flow.disk().cell.size()));
  EXPECT_TRUE(fs::file_size(dir / "disk.vtk") > 100);
}

TEST(SelfPropulsionLoop, NoThrustNeededIsAClearError) {
  const Propeller p = tanker_screw();
  Conditions c;
  c.reynolds = 4.6e6;
  c.scale_ratio = 58.0;
  c.delta_cf = -0.01;  // an absurd allowance that makes SFC exceed the resistance
  AnalyticFlow flow(p.geometry, 4.2e-3, 0.2, c.rho, 1.0, 5.5172, 0.5);
  try {
    (void)run_self_propulsion(flow, p, c);
    FAIL();
  } catch (const PropellerError& e) {
    EXPECT_NE(std::string(e.what()).find("no thrust"), std::string::npos) << e.what();
  }
}

TEST(SelfPropulsionLoop, InteractiveModelFindsTheClosedFormShipPoint) {
  // The same ship point with the interactive (blade-element) propeller: T is fixed by the flow's
  // resistance law whatever the propeller model, so T = (R_T(Tow) − SFC)/(1 − t) still holds;
  // in this wake (slowest at the hub) the sections load differently from the open-water disk,
  // so η_R departs from 1, but the thrust identity stays self-consistent.
  const Propeller p = tanker_screw();
  const ModelCase m = kvlcc2_model();
  const double t_ded = 0.2;
  AnalyticFlow flow(p.geometry, 4.2e-3, t_ded, m.c.rho, m.u0, m.lpp, 0.05);
  Settings s = tight_interactive_settings();
  const SelfPropulsionResult r = run_self_propulsion(flow, p, m.c, s);
  ASSERT_TRUE(r.converged) << r.updates;
  ASSERT_TRUE(r.calibration.has_value());
  std::printf(
      "interactive: n %.4f, J %.4f, K_T %.4f, 10K_Q %.4f, T %.4f (open water at J %.4f), "
      "1 - w_T %.4f, 1 - w_e %.4f, eta_R %.4f, scales %.4f %.4f\n",
      r.n, r.j, r.kt, 10 * r.kq, r.thrust, r.thrust_open_water, r.factors.one_minus_wt,
      r.one_minus_we, r.factors.eta_r, r.axial_scale, r.tangential_scale);
  const double thrust = closed_form_thrust(m.c, m.u0, 4.2e-3, t_ded);
  EXPECT_NEAR(r.thrust / thrust, 1.0, 5e-4);
  EXPECT_NEAR(r.factors.one_minus_t, 1 - t_ded, 5e-4);
  EXPECT_EQ(r.model, PropellerModel::Interactive);
  // In this wake (0.55 at the hub to 0.9 at the tip) the sections carry 9.5 % more than the
  // open-water curve at the disk-mean J (measured: T 7.737 N against 7.065 N), the Taylor wake
  // 1 − w_T 0.725 lies below the disk mean 0.769, and η_R 0.990: the response to the wake's
  // radial shape the prescribed model cannot have (it gives η_R = 1 by construction).
  EXPECT_GT(r.thrust / r.thrust_open_water, 1.02);
  EXPECT_LT(r.factors.one_minus_wt, r.one_minus_we);
  EXPECT_NEAR(r.factors.eta_r, 1.0, 0.05);
  EXPECT_NEAR(r.axial_scale, 1.0, 0.02);
  // Thrust identity: K_T,ow(J_T) = K_T and DHP = 2π n Q.
  EXPECT_NEAR(p.open_water->kt(r.factors.j_t), r.kt, 1e-9);
  EXPECT_NEAR(r.factors.dhp_w, 2 * std::numbers::pi * r.n * r.torque, 1e-9);

  // Under-relaxed panel loads (and with them the subtracted induction): the same fixed point.
  Settings h = s;
  h.load_relaxation = 0.5;
  AnalyticFlow flow_h(p.geometry, 4.2e-3, t_ded, m.c.rho, m.u0, m.lpp, 0.05);
  const SelfPropulsionResult rh = run_self_propulsion(flow_h, p, m.c, h);
  ASSERT_TRUE(rh.converged) << rh.updates;
  EXPECT_NEAR(rh.thrust / thrust, 1.0, 5e-4);
  EXPECT_NEAR(rh.n / r.n, 1.0, 1e-3);
  EXPECT_NEAR(rh.factors.eta_r / r.factors.eta_r, 1.0, 1e-3);
}

TEST(SelfPropulsionLoop, VortexInductionFindsTheSameShipPointInAnAxisymmetricWake) {
  // The interactive model with the vortex induction: the closed-form ship point holds whatever
  // the propeller model, and in this axisymmetric wake the vortex system reduces to the strip
  // momentum of each annulus up to the lattice error (bound vortices and shed vortices at the
  // sector edges cancel), so n, K_T and η_R follow the momentum run closely.
  const Propeller p = tanker_screw();
  const ModelCase m = kvlcc2_model();
  const double t_ded = 0.2;
  Settings s = tight_interactive_settings();
  AnalyticFlow flow_m(p.geometry, 4.2e-3, t_ded, m.c.rho, m.u0, m.lpp, 0.05);
  const SelfPropulsionResult rm = run_self_propulsion(flow_m, p, m.c, s);
  s.induction = Induction::Vortex;
  AnalyticFlow flow_v(p.geometry, 4.2e-3, t_ded, m.c.rho, m.u0, m.lpp, 0.05);
  const SelfPropulsionResult rv = run_self_propulsion(flow_v, p, m.c, s);
  ASSERT_TRUE(rv.converged) << rv.updates;
  std::printf(
      "vortex: n %.5f (momentum %.5f), K_T %.5f (%.5f), eta_R %.5f (%.5f), DHP %.5f "
      "(%.5f) W\n",
      rv.n, rm.n, rv.kt, rm.kt, rv.factors.eta_r, rm.factors.eta_r, rv.factors.dhp_w,
      rm.factors.dhp_w);
  EXPECT_NEAR(rv.thrust / closed_form_thrust(m.c, m.u0, 4.2e-3, t_ded), 1.0, 5e-4);
  EXPECT_NEAR(rv.n / rm.n, 1.0, 2e-3);
  EXPECT_NEAR(rv.factors.eta_r / rm.factors.eta_r, 1.0, 2e-3);
  EXPECT_EQ(rv.induction, Induction::Vortex);
  EXPECT_EQ(to_json(rv).value("propeller_induction", ""), "vortex");
  EXPECT_FALSE(to_json(rm).contains("propeller_induction"));
}
