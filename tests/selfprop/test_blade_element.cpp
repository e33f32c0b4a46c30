// The interactive (blade-element, infinitely-bladed) propeller model: closed forms in uniform
// inflow, the open-water curve after calibration, the response to a non-uniform inflow, and the
// mapping of the panel loads onto cells.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "hullopt/selfprop/blade_element.hpp"
#include "hullopt/selfprop/interactive.hpp"

#include "tanker_screw_geometry.hpp"

using namespace hullopt::selfprop;

namespace {

constexpr double pi = std::numbers::pi;

PropellerGeometry tanker_screw(Rotation rot = Rotation::Clockwise) {
  return hullopt::test::tanker_screw_geometry(rot);
}

BladeSections ideal_helicoid(const PropellerGeometry& g, double p_d) {
  BladeSections s = default_blade_sections(g);
  for (double& p : s.pitch) p = p_d;
  s.zero_lift_angle = 0.0;
  s.drag = 0.0;
  return s;
}

// Blade direction ω̂ × r̂ of a panel at angle θ (from the top toward starboard, aft shaft).
Eigen::Vector3d blade_direction(const PropellerGeometry& g, double theta) {
  const Eigen::Vector3d r(0.0, std::sin(theta), std::cos(theta));
  return g.spin_axis().cross(r);
}

}  // namespace

TEST(BladeElement, HelicoidWithoutDragGivesNoLoadWhenAdvancingOnePitchPerRevolution) {
  // α_0 = 0, C_D = 0, constant pitch P: at J = P/D every section meets the flow at α = 0 with no
  // induction, so Γ = 0 exactly; below it thrust and torque are positive, above it negative.
  const PropellerGeometry g = tanker_screw();
  const BladeElementModel m(g, ideal_helicoid(g, 0.9));
  const DiskCoefficients at = m.open_water(0.9, 10);
  EXPECT_NEAR(at.kt, 0.0, 1e-12);
  EXPECT_NEAR(at.kq, 0.0, 1e-12);
  EXPECT_GT(m.open_water(0.85, 10).kt, 0.0);
  EXPECT_LT(m.open_water(0.95, 10).kt, 0.0);
}

TEST(BladeElement, LightLoadingTendsToLinearTheoryWithoutInduction) {
  // A section with a tiny lift slope induces almost nothing: Γ → ½ c W_0 a (β − φ_0).
  const PropellerGeometry g = tanker_screw();
  BladeSections s = ideal_helicoid(g, 0.8);
  s.lift_slope = 1e-4;
  const BladeElementModel m(g, s);
  const double r = 0.7 * g.radius(), n = 10.0, va = 1.2, vt = 0.1;
  const SectionLoad l = m.section(r, {va, vt}, n, 1000.0);
  const double wt = 2 * pi * n * r - vt;
  const double beta = std::atan(0.8 * g.diameter / (2 * pi * r));
  const double expect = 0.5 * m.chord(0.7) * g.diameter * std::hypot(va, wt) * s.lift_slope *
                        (beta - std::atan2(va, wt));
  EXPECT_NEAR(l.circulation / expect, 1.0, 1e-4);
}

TEST(BladeElement, MomentumAndEnergyOfTheSlipstream) {
  // Without drag the section load is the slipstream's: p_T = 2ρ(V + u_a)u_a (axial momentum),
  // p_Q = ρ(V + u_a) 2u_t r (angular momentum, far-wake swirl 2u_t), and the power p_Q ω goes
  // into the thrust work p_T (V + u_a) plus the swirl energy ρ(V + u_a)(2u_t)²/2.
  const PropellerGeometry g = tanker_screw();
  const BladeElementModel m(g, ideal_helicoid(g, 0.9));
  const double rho = 1000.0, n = 8.0, va = 0.6;
  for (double x : {0.3, 0.5, 0.7, 0.9}) {
    const double r = x * g.radius();
    const SectionLoad l = m.section(r, {va, 0.0}, n, rho);
    const double wa = va + l.induced_axial;
    EXPECT_NEAR(l.thrust_per_area / (2 * rho * wa * l.induced_axial), 1.0, 1e-9) << x;
    EXPECT_NEAR(l.torque_per_area / (rho * wa * 2 * l.induced_tangential * r), 1.0, 1e-9) << x;
    const double power = l.torque_per_area * 2 * pi * n;
    const double losses =
        l.thrust_per_area * wa + 0.5 * rho * wa * std::pow(2 * l.induced_tangential, 2);
    EXPECT_NEAR(power / losses, 1.0, 1e-9) << x;
  }
  // Whole disk: efficiency below the ideal actuator disk's 2/(1 + √(1 + C_T)) by the swirl loss.
  for (double j : {0.3, 0.5, 0.7}) {
    const DiskCoefficients k = m.open_water(j, 20);
    const double eta = j * k.kt / (2 * pi * k.kq);
    const double ct = 8 * k.kt / (pi * j * j);
    const double ideal = 2 / (1 + std::sqrt(1 + ct));
    std::printf("J %.2f: K_T %.4f, eta %.4f, ideal actuator disk %.4f\n", j, k.kt, eta, ideal);
    EXPECT_LT(eta, ideal);
    EXPECT_GT(eta, 0.9 * ideal);
  }
}

TEST(BladeElement, CalibratedToTheBSeriesCurveOnFivePanels) {
  // The default tanker screw (B4-43, P/D 0.7212): constant pitch, analytic outline; lift slope,
  // α_0 and the drag polar fitted on 12 J points, then compared at J between them too.
  const PropellerGeometry g = tanker_screw();
  const BSeriesOpenWater ow(g.blades, g.ae_a0, g.p_d);
  BladeSections s = default_blade_sections(g);
  const double j0 = ow.j_zero_thrust();
  const Calibration c = calibrate(s, g, ow, 5, 0.1, 0.9 * j0, 12);
  std::printf(
      "B4-43 P/D 0.72: a %.4f /rad, alpha0 %.3f deg, C_D %.5f + %.4f C_L^2, pitch x %.4f; "
      "K_T rms %.5f max %.5f, K_Q rms %.6f max %.6f\n",
      c.lift_slope, c.zero_lift_angle * 180 / pi, c.drag, c.drag_lift, c.pitch_factor, c.kt_rms,
      c.kt_max, c.kq_rms, c.kq_max);
  const BladeElementModel m(g, s);
  double worst_t = 0.0, worst_q = 0.0;
  for (int i = 0; i <= 20; ++i) {
    const double j = 0.1 + (0.9 * j0 - 0.1) * i / 20.0;
    const DiskCoefficients k = m.open_water(j, 5);
    worst_t = std::max(worst_t, std::abs(k.kt - ow.kt(j)));
    worst_q = std::max(worst_q, std::abs(k.kq - ow.kq(j)));
  }
  std::printf("on 21 J points: |K_T| error max %.5f, |K_Q| error max %.6f (K_T(0.1) %.4f)\n",
              worst_t, worst_q, ow.kt(0.1));
  EXPECT_LT(worst_t, 0.003);
  EXPECT_LT(worst_q, 0.0012);
}

TEST(BladeElement, OnePerRevolutionWakeLoadsTheSlowSide) {
  // V_a(θ) = V (1 + ε cos θ): quasi-steady sections carry most where the inflow is slowest
  // (θ = π, the bottom), in phase opposition to the wake; to first order in ε the first harmonic
  // of p_T at each radius is ε V ∂p_T/∂V_a of the uniform inflow.
  const PropellerGeometry g = tanker_screw();
  BladeSections s = default_blade_sections(g);
  s.zero_lift_angle = -0.02;
  const BladeElementModel m(g, s);
  const PanelDisk panels{36, 5};
  const double v = 1.0, n = 9.0, rho = 1000.0, eps = 0.01;
  std::vector<SectionInflow> in(panels.size());
  for (int ir = 0; ir < panels.n_r; ++ir)
    for (int it = 0; it < panels.n_theta; ++it)
      in[static_cast<std::size_t>(it + 36 * ir)] = {v * (1 + eps * std::cos(panels.theta(it))),
                                                    0.0};
  const DiskSolution sol = solve_disk(m, panels, in, n, rho);
  for (int ir = 0; ir < panels.n_r; ++ir) {
    double a = 0.0, b = 0.0;
    for (int it = 0; it < 36; ++it) {
      const double p = sol.load[static_cast<std::size_t>(it + 36 * ir)].thrust_per_area;
      a += p * std::cos(panels.theta(it)) * 2.0 / 36;
      b += p * std::sin(panels.theta(it)) * 2.0 / 36;
    }
    const double r = panels.radius(g, ir), h = 1e-4;
    const double slope = (m.section(r, {v + h, 0}, n, rho).thrust_per_area -
                          m.section(r, {v - h, 0}, n, rho).thrust_per_area) /
                         (2 * h);
    EXPECT_LT(a, 0.0);
    EXPECT_NEAR(a / (eps * v * slope), 1.0, 0.02) << ir;
    EXPECT_NEAR(b / a, 0.0, 1e-9) << ir;
  }
}

TEST(BladeElement, UpflowLoadsTheSideWhereTheBladeMovesDown) {
  // An upward cross flow w meets the blade moving down head-on: clockwise seen from astern that
  // is the starboard side, which then carries more thrust; turning the other way mirrors the
  // load exactly (θ → −θ).
  const PanelDisk panels{36, 5};
  const double v = 1.0, w = 0.15, n = 9.0, rho = 1000.0;
  auto solve = [&](Rotation rot) {
    const PropellerGeometry g = tanker_screw(rot);
    const BladeElementModel m(g, default_blade_sections(g));
    std::vector<SectionInflow> in(panels.size());
    for (int ir = 0; ir < panels.n_r; ++ir)
      for (int it = 0; it < panels.n_theta; ++it) {
        const Eigen::Vector3d flow(v, 0.0, w);
        in[static_cast<std::size_t>(it + 36 * ir)] = {
            v, flow.dot(blade_direction(g, panels.theta(it)))};
      }
    return solve_disk(m, panels, in, n, rho);
  };
  const DiskSolution cw = solve(Rotation::Clockwise), ccw = solve(Rotation::CounterClockwise);
  auto side_moment = [&](const DiskSolution& s) {  // Σ p_T A y: > 0 when starboard carries more
    const PropellerGeometry g = tanker_screw();
    double sum = 0.0;
    for (int ir = 0; ir < panels.n_r; ++ir)
      for (int it = 0; it < 36; ++it)
        sum += s.load[static_cast<std::size_t>(it + 36 * ir)].thrust_per_area * panels.area(g, ir) *
               panels.radius(g, ir) * std::sin(panels.theta(it));
    return sum;
  };
  std::printf("upflow w/V = %.2f: thrust-centre offset %.4f R (clockwise), %.4f R (counter)\n", w,
              side_moment(cw) / cw.thrust / tanker_screw().radius(),
              side_moment(ccw) / ccw.thrust / tanker_screw().radius());
  EXPECT_GT(side_moment(cw), 0.02 * cw.thrust * tanker_screw().radius());
  EXPECT_NEAR(side_moment(ccw), -side_moment(cw), 1e-9 * cw.thrust);
  EXPECT_NEAR(ccw.thrust, cw.thrust, 1e-9 * cw.thrust);
  for (int ir = 0; ir < 5; ++ir)
    for (int it = 0; it < 36; ++it)
      EXPECT_NEAR(cw.load[static_cast<std::size_t>(it + 36 * ir)].thrust_per_area,
                  ccw.load[static_cast<std::size_t>((35 - it) + 36 * ir)].thrust_per_area,
                  1e-9 * cw.thrust);
}

TEST(InteractiveDisk, BodyForceCarriesThePanelThrustAndTorqueWhereTheLoadIs) {
  // Cartesian cells of D/25 around the disk, a flow with an upward component: the cells carry T
  // and Q of the panels exactly (scales near 1 on a resolving grid) and the thrust centre sits
  // to starboard for a clockwise screw, as the panels say.
  const PropellerGeometry g = tanker_screw();
  const double h = g.diameter / 25;
  std::vector<Eigen::Vector3d> centres, half;
  std::vector<double> volumes;
  for (int k = 0; k < 30; ++k)
    for (int j = 0; j < 30; ++j)
      for (int i = 0; i < 4; ++i) {
        centres.emplace_back(g.centre.x() + (i - 1.5) * h, (j - 14.5) * h,
                             g.centre.z() + (k - 14.5) * h);
        half.emplace_back(0.5 * h, 0.5 * h, 0.5 * h);
        volumes.push_back(h * h * h);
      }
  const DiskCells disk = find_disk_cells(g, 0.1 * g.diameter, CellSet{centres, volumes, half});
  InteractiveDisk idisk(BladeElementModel(g, default_blade_sections(g)), PanelDisk{36, 5}, disk,
                        centres);
  const double speed = 1.0, n = 9.0, rho = 1000.0;
  std::vector<Eigen::Vector3d> vel(centres.size(), Eigen::Vector3d(0.7, 0.0, 0.12));
  idisk.read_inflow(vel, speed);
  const DiskSolution sol = idisk.solve(n, rho);
  const BodyForce bf = idisk.apply(sol, centres.size(), volumes, speed);
  std::printf("cells D/25: axial scale %.4f, tangential scale %.4f\n", bf.axial_scale,
              bf.tangential_scale);
  EXPECT_NEAR(bf.axial_scale, 1.0, 0.01);
  EXPECT_NEAR(bf.tangential_scale, 1.0, 0.01);
  const ForceMoment fm = integrate(bf.density, centres, volumes, g.centre);
  EXPECT_NEAR(fm.force.x() / sol.thrust, 1.0, 1e-12);
  EXPECT_NEAR(fm.moment.dot(g.spin_axis()) / sol.torque, 1.0, 1e-12);
  double ty = 0.0;
  for (std::size_t c = 0; c < centres.size(); ++c)
    ty += bf.density[c].x() * volumes[c] * centres[c].y();
  EXPECT_GT(ty / sol.thrust, 0.01 * g.radius());
  // The induced velocity of the applied load is taken off at the next read.
  idisk.read_inflow(vel, speed);
  for (std::size_t m = 0; m < idisk.u_total().size(); ++m) {
    EXPECT_NEAR(idisk.u_effective()[m], 0.7 - idisk.u_induced()[m], 1e-12);
    EXPECT_GT(idisk.u_induced()[m], 0.0);
  }
}
