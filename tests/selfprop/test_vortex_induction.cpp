// Vortex induction of the interactive propeller (bound + free vortices by Biot–Savart): the
// influence coefficients against the closed forms of the semi-infinite vortex cylinder and hub
// line, their convergence with wake length and discretisation, the uniform-inflow K_T/K_Q
// against the strip-momentum model and the open-water curve, and the response to a one-sided
// wake deficit (docs/selfprop.md, "Vortex induction").
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <numbers>
#include <vector>

#include "hullopt/selfprop/blade_element.hpp"
#include "hullopt/selfprop/open_water.hpp"
#include "hullopt/selfprop/vortex_induction.hpp"

#include "tanker_screw_geometry.hpp"

using namespace hullopt::selfprop;

namespace {

constexpr double pi = std::numbers::pi;

PropellerGeometry tanker_screw(Rotation rot = Rotation::Clockwise) {
  return hullopt::test::tanker_screw_geometry(rot);
}

struct RowSums {
  double axial_err = 0.0, swirl_err = 0.0;  // max relative errors over the panels
};

// Constant Γ = 1 on every panel, f = 1/m everywhere: the free vortices are a semi-infinite
// cylinder of tangential vorticity γ = fΓ at R (and −γ at the hub radius) and the axial lines ZΓ
// (hub) / −ZΓ (tip). At the disk: u_a = γ/2 between hub and tip, u_t = ZΓ/(4πr).
RowSums constant_circulation(const PropellerGeometry& g, const PanelDisk& panels,
                             VortexWakeSettings w) {
  const VortexInduction vi(g, panels, w);
  const std::size_t np = panels.size();
  std::vector<double> gamma(np, 1.0), f(np, 1.0), ua(np), ut(np);
  vi.induced(gamma, f, ua, ut);
  RowSums e;
  for (std::size_t p = 0; p < np; ++p) {
    const double r = panels.radius(g, static_cast<int>(p) / panels.n_theta);
    e.axial_err = std::max(e.axial_err, std::abs(ua[p] / 0.5 - 1.0));
    e.swirl_err = std::max(e.swirl_err, std::abs(ut[p] / (g.blades / (4.0 * pi * r)) - 1.0));
  }
  return e;
}

}  // namespace

TEST(VortexInduction, ConstantCirculationGivesTheSemiInfiniteCylinderAtTheDisk) {
  const PropellerGeometry g = tanker_screw();
  const PanelDisk panels{36, 5};
  const RowSums e = constant_circulation(g, panels, {});
  std::printf(
      "default lattice (8 sub-angles, wake 200 R): u_a/(γ/2) - 1 max %.2e, "
      "u_t/(ZΓ/4πr) - 1 max %.2e\n",
      e.axial_err, e.swirl_err);
  EXPECT_LT(e.axial_err, 2e-3);
  EXPECT_LT(e.swirl_err, 1e-3);
  // Convergence with the wake length: the missing tail x > L of a cylinder of radius R takes
  // ≈ (R/L)²/2 of γ/2 away at the disk centre.
  std::printf("wake length L/R: axial error\n");
  double previous = 1.0;
  for (double len : {5.0, 10.0, 20.0, 40.0}) {
    VortexWakeSettings w;
    w.length = len;
    const RowSums el = constant_circulation(g, panels, w);
    std::printf("  %5.1f  %.3e  (tail estimate (R/L)^2/2 = %.3e)\n", len, el.axial_err,
                0.5 / (len * len));
    EXPECT_LT(el.axial_err, previous);
    previous = el.axial_err;
  }
  std::printf("sub-angles, first step, growth: axial error, swirl error\n");
  for (VortexWakeSettings w :
       {VortexWakeSettings{2, 200.0, 0.01, 1.10}, VortexWakeSettings{4, 200.0, 0.005, 1.05},
        VortexWakeSettings{8, 200.0, 0.0025, 1.025},
        VortexWakeSettings{16, 200.0, 0.00125, 1.0125}}) {
    const RowSums el = constant_circulation(g, panels, w);
    std::printf("  %2d %.5f %.4f: %.3e %.3e\n", w.sub_angles, w.first_step, w.growth, el.axial_err,
                el.swirl_err);
  }
}

TEST(VortexInduction, OneStripAndOneSectorMatchTheirClosedForms) {
  // One annulus (all sectors of radial panel j) with Γ = 1, f = 1: cylinders +γ at its outer and
  // −γ at its inner radius, hub line inside. At the disk u_a = γ/2 on the strip, 0 elsewhere;
  // u_t = ZΓ/(4πr) on it, 0 inside (no axial vorticity inside) and 0 outside (none in total).
  const PropellerGeometry g = tanker_screw();
  const PanelDisk panels{36, 5};
  const VortexInduction vi(g, panels);
  const std::size_t np = panels.size();
  for (int j = 0; j < panels.n_r; ++j) {
    std::vector<double> gamma(np, 0.0), f(np, 1.0), ua(np), ut(np);
    for (int it = 0; it < 36; ++it) gamma[static_cast<std::size_t>(it + 36 * j)] = 1.0;
    vi.induced(gamma, f, ua, ut);
    for (int i = 0; i < panels.n_r; ++i) {
      const std::size_t p = static_cast<std::size_t>(7 + 36 * i);
      const double r = panels.radius(g, i);
      EXPECT_NEAR(ua[p], i == j ? 0.5 : 0.0, 2e-4) << i << " " << j;
      EXPECT_NEAR(ut[p] * 4.0 * pi * r / g.blades, i == j ? 1.0 : 0.0, 1e-6) << i << " " << j;
    }
  }
  // One panel's ring stack alone is a semi-infinite tube of sector cross-section: at its end
  // plane (the disk) the axial velocity is half that of the infinite tube, γ/2 inside the sector
  // and 0 outside, whatever the cross-section (mirror argument). The bound vortices induce no
  // axial velocity at the panel's own centre (symmetric), but do at its neighbours.
  const std::size_t q = static_cast<std::size_t>(10 + 36 * 2);
  double worst = 0.0;
  for (std::size_t p = 0; p < np; ++p) {
    const double expect = p == q ? 0.5 : 0.0;
    worst = std::max(worst, std::abs(vi.rings(p, q).axial - expect));
  }
  std::printf("one sector's ring stack at the disk: max |u_a - closed form| = %.2e (gamma = 1)\n",
              worst);
  EXPECT_LT(worst, 5e-3);
  EXPECT_NEAR(vi.horseshoe(q, q).axial, 0.0, 1e-12);
  EXPECT_GT(std::abs(vi.horseshoe(q + 1, q).axial), 1e-3);
}

TEST(VortexInduction, FarWakeCarriesTwiceTheDiskInduction) {
  // Axial velocity inside the cylinder far behind the disk = γ (the disk has γ/2), and zero
  // outside the slipstream; evaluated away from the panel centres with velocity_at.
  const PropellerGeometry g = tanker_screw();
  const PanelDisk panels{36, 5};
  // Rings evenly spaced (0.02 R) to 40 R so that a point 20 R downstream, 0.083 R from the
  // nearest cylinder, sees a resolved sheet; angle 3 panel widths from column 0 so that the
  // discrete bound lines lie symmetrically about the point at the disk. Wake ends 20 R from the
  // point on both sides: ≈ 1.2e-3 γ missing there.
  const VortexWakeSettings w{8, 40.0, 0.02, 1.0};
  const VortexInduction vi(g, panels, w);
  const std::size_t np = panels.size();
  const std::vector<double> gamma(np, 1.0), f(np, 1.0);
  const double rp = g.radius(), psi = 3.0 * 2.0 * pi / panels.n_theta;
  for (int ir : {0, 2, 3}) {
    const double rr = panels.radius(g, ir) / rp;
    const InducedVelocity disk = vi.velocity_at(0.0, rr * rp, psi, gamma, f);
    const InducedVelocity far = vi.velocity_at(20.0 * rp, rr * rp, psi, gamma, f);
    std::printf(
        "r/R %.2f: u_a disk %.5f, x = 20 R %.5f (ratio %.4f); u_t disk %.5f, far %.5f "
        "(ZΓ/4πr %.5f)\n",
        rr, disk.axial, far.axial, far.axial / disk.axial, disk.tangential, far.tangential,
        g.blades / (4 * pi * rr * rp));
    EXPECT_NEAR(disk.axial, 0.5, 2e-3);
    EXPECT_NEAR(far.axial, 1.0, 3e-3);
    EXPECT_NEAR(far.tangential / disk.tangential, 2.0, 3e-3);
  }
  EXPECT_NEAR(vi.velocity_at(20.0 * rp, 1.3 * rp, psi, gamma, f).axial, 0.0, 3e-3);
}

namespace {

DiskCoefficients vortex_open_water(const BladeElementModel& m, const VortexInduction& vi, double j,
                                   VortexSolveInfo* info = nullptr) {
  const PropellerGeometry& g = m.geometry();
  const double n = 1.0, rho = 1.0;
  const std::vector<SectionInflow> in(vi.panels().size(), SectionInflow{j * n * g.diameter, 0.0});
  const DiskSolution s = solve_disk_vortex(m, vi, in, n, rho, info);
  return {s.thrust / (rho * n * n * std::pow(g.diameter, 4)),
          s.torque / (rho * n * n * std::pow(g.diameter, 5))};
}

}  // namespace

TEST(VortexInduction, UniformInflowReproducesTheMomentumModelAndTheOpenWaterCurve) {
  // In an axisymmetric inflow the bound vortices induce nothing at the disk, the ring stack
  // gives the local f Γ/2 = p_T/(2ρ(V_a + u_a)) of momentum theory (moderately-loaded pitch) and
  // the axial lines ZΓ/(4πr): the vortex model must repeat the strip-momentum model up to the
  // lattice error, so the calibration of the sections carries over.
  const PropellerGeometry g = tanker_screw();
  const BSeriesOpenWater ow(g.blades, g.ae_a0, g.p_d);
  BladeSections s = default_blade_sections(g);
  const double j0 = ow.j_zero_thrust();
  (void)calibrate(s, g, ow, 5, 0.1 * j0, 0.9 * j0, 12);
  const BladeElementModel m(g, s);
  const PanelDisk panels{36, 5};
  const VortexInduction vi(g, panels);
  double dt = 0.0, dq = 0.0, et = 0.0, eq = 0.0;
  std::printf("   J    KT ow   KT mom   KT vort  10KQ ow 10KQ mom 10KQ vort (its)\n");
  for (int i = 0; i <= 10; ++i) {
    const double j = 0.1 * j0 + 0.8 * j0 * i / 10.0;
    VortexSolveInfo info;
    const DiskCoefficients mo = m.open_water(j, 5), vo = vortex_open_water(m, vi, j, &info);
    std::printf("%6.3f %8.5f %8.5f %8.5f %8.5f %8.5f %8.5f (%d)\n", j, ow.kt(j), mo.kt, vo.kt,
                10 * ow.kq(j), 10 * mo.kq, 10 * vo.kq, info.iterations);
    dt = std::max(dt, std::abs(vo.kt - mo.kt));
    dq = std::max(dq, std::abs(vo.kq - mo.kq));
    et = std::max(et, std::abs(vo.kt - ow.kt(j)));
    eq = std::max(eq, std::abs(vo.kq - ow.kq(j)));
  }
  std::printf(
      "vortex - momentum: |dK_T| max %.2e, |dK_Q| max %.2e; vortex - open water: %.2e, "
      "%.2e\n",
      dt, dq, et, eq);
  EXPECT_LT(dt, 1e-3);
  EXPECT_LT(dq, 1e-4);
  EXPECT_LT(et, 0.003);
  EXPECT_LT(eq, 0.0012);
}

TEST(VortexInduction, OneSidedWakeDeficitShiftsTheLoadInTheSenseOfRotation) {
  // Inflow V (1 − 0.4 exp(−((θ − π/2)/0.5)²)): a wake deficit on the starboard side, J 0.4 on
  // the free stream. Strip momentum answers panel by panel, symmetric about the deficit. In the
  // vortex model the ring stacks give each panel its own f Γ/2 at the disk (the axial induction
  // stays local, as in linearised actuator-disk theory), but the bound vortices (axial) and the
  // starting/stopping vortices shed at the sector edges (swirl) act on the neighbours: the blade
  // entering the deficit meets the swirl of the load ahead of it and unloads, the one leaving it
  // loads up, so the load peak moves in the sense of rotation (a lag) and its amplitude grows.
  const PanelDisk panels{36, 5};
  const double v = 1.0, rho = 1000.0;
  struct Run {
    DiskSolution mo, vo;
  };
  const BladeSections sections = [] {
    const PropellerGeometry g = tanker_screw();
    const BSeriesOpenWater ow(g.blades, g.ae_a0, g.p_d);
    BladeSections s = default_blade_sections(g);
    (void)calibrate(s, g, ow, 5, 0.1 * ow.j_zero_thrust(), 0.9 * ow.j_zero_thrust(), 12);
    return s;
  }();
  auto run = [&](Rotation rot, const char* csv) {
    const PropellerGeometry g = tanker_screw(rot);
    const BladeElementModel m(g, sections);
    const VortexInduction vi(g, panels);
    const double n = v / (0.4 * g.diameter);
    std::vector<SectionInflow> in(panels.size());
    for (int ir = 0; ir < 5; ++ir)
      for (int it = 0; it < 36; ++it) {
        const double th = std::remainder(panels.theta(it) - pi / 2, 2 * pi);  // periodic
        in[static_cast<std::size_t>(it + 36 * ir)] = {v * (1.0 - 0.4 * std::exp(-th * th / 0.25)),
                                                      0.0};
      }
    VortexSolveInfo info;
    Run r{solve_disk(m, panels, in, n, rho), solve_disk_vortex(m, vi, in, n, rho, &info)};
    std::printf("%s: T momentum %.4f N, vortex %.4f N; Q %.5f, %.5f N m (%d Newton its)\n",
                rot == Rotation::Clockwise ? "clockwise" : "counter-clockwise", r.mo.thrust,
                r.vo.thrust, r.mo.torque, r.vo.torque, info.iterations);
    if (csv != nullptr) {
      std::ofstream f(csv);
      f << "theta_deg,ir,r_over_R,va,pt_momentum,pt_vortex,ua_momentum,ua_vortex,ut_momentum,"
           "ut_vortex,gamma_momentum,gamma_vortex\n";
      for (int ir = 0; ir < 5; ++ir)
        for (int it = 0; it < 36; ++it) {
          const std::size_t p = static_cast<std::size_t>(it + 36 * ir);
          f << panels.theta(it) * 180 / pi << ',' << ir << ',' << panels.radius(g, ir) / g.radius()
            << ',' << in[p].axial << ',' << r.mo.load[p].thrust_per_area << ','
            << r.vo.load[p].thrust_per_area << ',' << r.mo.load[p].induced_axial << ','
            << r.vo.load[p].induced_axial << ',' << r.mo.load[p].induced_tangential << ','
            << r.vo.load[p].induced_tangential << ',' << r.mo.load[p].circulation << ','
            << r.vo.load[p].circulation << '\n';
        }
    }
    return r;
  };
  const Run cw = run(Rotation::Clockwise, std::getenv("HULLOPT_VORTEX_CSV"));
  const Run ccw = run(Rotation::CounterClockwise, nullptr);
  EXPECT_NEAR(cw.vo.thrust / cw.mo.thrust, 1.0, 5e-3);
  const PropellerGeometry g = tanker_screw();
  for (int ir = 0; ir < 5; ++ir) {
    // Peak-to-peak over the mean, and the phase of the first harmonic from the deficit centre
    // (> 0: in the sense of rotation, +θ for a clockwise screw).
    double stat[2][4] = {};  // mean, min, max, phase
    for (int k = 0; k < 2; ++k) {
      const DiskSolution& d = k == 0 ? cw.mo : cw.vo;
      double a = 0.0, b = 0.0, mn = 1e300, mx = -1e300, mean = 0.0;
      for (int it = 0; it < 36; ++it) {
        const double pt = d.load[static_cast<std::size_t>(it + 36 * ir)].thrust_per_area;
        const double th = panels.theta(it) - pi / 2;
        a += pt * std::cos(th);
        b += pt * std::sin(th);
        mean += pt / 36;
        mn = std::min(mn, pt);
        mx = std::max(mx, pt);
      }
      stat[k][0] = mean;
      stat[k][1] = mn;
      stat[k][2] = mx;
      stat[k][3] = std::atan2(b, a);
    }
    const double amp_m = (stat[0][2] - stat[0][1]) / stat[0][0];
    const double amp_v = (stat[1][2] - stat[1][1]) / stat[1][0];
    std::printf(
        "r/R %.3f: p_T (max-min)/mean momentum %.4f, vortex %.4f; first-harmonic phase "
        "from the deficit %+.2f / %+.2f deg\n",
        panels.radius(g, ir) / g.radius(), amp_m, amp_v, stat[0][3] * 180 / pi,
        stat[1][3] * 180 / pi);
    EXPECT_NEAR(stat[0][3], 0.0, 1e-9) << ir;
    EXPECT_GT(stat[1][3], 2.0 * pi / 180) << ir;
    EXPECT_GT(amp_v, amp_m) << ir;
    // Turning the other way mirrors the load about the deficit (θ → π − θ).
    for (int it = 0; it < 36; ++it) {
      const std::size_t p = static_cast<std::size_t>(it + 36 * ir);
      const std::size_t q = static_cast<std::size_t>((17 - it + 36) % 36 + 36 * ir);
      EXPECT_NEAR(ccw.vo.load[q].thrust_per_area, cw.vo.load[p].thrust_per_area, 1e-7 * stat[1][2]);
    }
  }
}

namespace {

using Vec3 = Eigen::Vector3d;

Vec3 point(double x, double r, double psi) {
  return {x, r * std::cos(psi), r * std::sin(psi)};
}

// Straight segment A → B of unit circulation at P (written apart from the library's).
Vec3 biot_savart(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 r1 = p - a, r2 = p - b;
  const double l1 = r1.norm(), l2 = r2.norm();
  const Vec3 c = r1.cross(r2);
  const double c2 = c.squaredNorm();
  if (c2 < 1e-30) return Vec3::Zero();
  return (l1 + l2) * (1.0 - r1.dot(r2) / (l1 * l2)) / (4.0 * pi * c2) * c;
}

}  // namespace

TEST(VortexInduction, CoefficientsEqualThePhaseAverageOfOneBladesHelicalWake) {
  // Independent of the ring/horseshoe decomposition: one blade carrying Γ = 1 only while it
  // crosses the source sector, its actual vortex system at blade angle φ_b (bound segment while
  // inside, and for every earlier passage the starting vortex, the two helical trailing pieces
  // of pitch 2πλ (λ = V/ω) and the stopping vortex, convected at V), averaged over φ_b and times
  // Z: the time-mean field of an infinitely-bladed propeller. It must equal H + f R with
  // f = Zn/V = Z/(2πλ), coefficient by coefficient, also where the field is not axisymmetric.
  const PropellerGeometry g = tanker_screw();
  const PanelDisk panels{36, 5};
  const double rp = g.radius(), wake = 30.0;
  VortexWakeSettings w;
  w.length = wake;
  const VortexInduction vi(g, panels, w);
  const double lambda = 0.4 * g.diameter / (2.0 * pi);  // J = 0.4
  const double f = g.blades / (2.0 * pi * lambda);
  const double dpsi = 2.0 * pi / 36, lo = -0.5 * dpsi, hi = 0.5 * dpsi;
  const int jr = 2;  // source: radial panel 2, column 0
  const double a = g.hub_radius() + (rp - g.hub_radius()) * jr / 5.0;
  const double b = g.hub_radius() + (rp - g.hub_radius()) * (jr + 1) / 5.0;
  const int m_phase = 1440, chords = 8;
  const int revolutions = static_cast<int>(wake * rp / (2.0 * pi * lambda)) + 1;
  struct Target {
    int d, ir;
  };
  double worst = 0.0;
  const double scale = 0.5 * f;  // the ring's own axial value, f Γ/2
  for (const Target t : {Target{1, 2}, Target{2, 2}, Target{-1, 2}, Target{-3, 1}, Target{1, 4},
                         Target{18, 0}, Target{4, 3}}) {
    const double psi_t = t.d * dpsi, r_t = panels.radius(g, t.ir);
    const Vec3 p = point(0.0, r_t, psi_t);
    Vec3 u = Vec3::Zero();
    for (int m = 0; m < m_phase; ++m) {
      const double phib = lo + (m + 0.5) * 2.0 * pi / m_phase;
      for (int k = 0; k >= -revolutions; --k) {
        const double pe = lo + 2.0 * pi * k, px = hi + 2.0 * pi * k;
        if (pe > phib) continue;
        const double pend = std::min(phib, px);
        auto at = [&](double r, double psi) { return point(lambda * (phib - psi), r, psi); };
        u += biot_savart(p, at(a, pe), at(b, pe));  // starting vortex, +r̂
        for (int c = 0; c < chords; ++c) {
          const double s0 = pe + (pend - pe) * c / chords, s1 = pe + (pend - pe) * (c + 1) / chords;
          u += biot_savart(p, at(b, s0), at(b, s1));  // tip side, toward the newer end
          u -= biot_savart(p, at(a, s0), at(a, s1));  // hub side, back
        }
        u += biot_savart(p, at(b, pend), at(a, pend));  // bound (x = 0) or stopping vortex, −r̂
      }
    }
    u *= static_cast<double>(g.blades) / m_phase;
    const int it = ((t.d % 36) + 36) % 36;
    // Column 0 is the source; target d sectors ahead in the sense of rotation (clockwise:
    // toward increasing panel θ).
    const std::size_t pp = static_cast<std::size_t>(it + 36 * t.ir);
    const std::size_t qq = static_cast<std::size_t>(36 * jr);
    const double ax = vi.horseshoe(pp, qq).axial + f * vi.rings(pp, qq).axial;
    const double tg = vi.horseshoe(pp, qq).tangential + f * vi.rings(pp, qq).tangential;
    const Vec3 tangential(0.0, -std::sin(psi_t), std::cos(psi_t));
    std::printf(
        "d %+3d, radial %d: axial lattice %+.5f helices %+.5f; tangential lattice %+.5f "
        "helices %+.5f (f/2 = %.4f)\n",
        t.d, t.ir, ax, u.x(), tg, u.dot(tangential), scale);
    worst =
        std::max({worst, std::abs(ax - u.x()) / scale, std::abs(tg - u.dot(tangential)) / scale});
  }
  std::printf("max difference / (f/2): %.2e\n", worst);
  EXPECT_LT(worst, 1e-3);  // measured 2.0e-4
}
