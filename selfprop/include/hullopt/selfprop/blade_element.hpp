// The interactive propeller model: blade elements of an infinitely-bladed propeller (the bound
// circulation of the Z blades spread over the annulus) with the induced velocities of its free
// vortices from momentum per panel, solved on an n_θ × n_r panel disk against the local inflow
// the RANS gives (docs/selfprop.md, "Interactive propeller model").
#pragma once

#include <span>
#include <vector>

#include "hullopt/selfprop/open_water.hpp"
#include "hullopt/selfprop/propeller.hpp"

namespace hullopt::selfprop {

/// Blade sections along the radius. Tables are in r/R (increasing, linear interpolation, held
/// constant outside); chord and pitch in units of D.
struct BladeSections {
  std::vector<double> r;                  ///< r/R
  std::vector<double> chord;              ///< c/D (expanded chord)
  std::vector<double> pitch;              ///< P/D (nose-tail pitch)
  double lift_slope = 6.283185307179586;  ///< dC_L/dα [1/rad]
  double zero_lift_angle = 0.0;           ///< α_0 [rad] (negative: lift at zero geometric angle)
  double drag = 0.008;                    ///< section drag at zero lift C_D0
  double drag_lift = 0.0;                 ///< C_D = C_D0 + this × C_L² (profile drag polar)
  double max_lift = 1.6;                  ///< |C_L| cap (stall), keeps the section solve bounded
};

/// Constant pitch p_d and an analytic outline c/D = k √(1 − r/R) (0.5 + r/R) with k such that the
/// Z blades cover the expanded area Ae/Ao · π R² from hub to tip. An assumption for when no
/// sections are given; calibrate() then fits lift slope, α_0 and C_D to the open-water curves.
[[nodiscard]] BladeSections default_blade_sections(const PropellerGeometry& geometry);

/// Throws PropellerError naming what is wrong (table lengths, order, signs).
void validate(const BladeSections& sections);

/// Inflow of one blade section without the propeller's own induction [m/s]: along the shaft,
/// and along the direction the blade moves there (ω̂ × r̂; a flow that moves with the blade
/// lowers its relative speed).
struct SectionInflow {
  double axial = 0.0;
  double tangential = 0.0;
};

/// Load of one blade section (per disk area, all Z blades spread over the annulus).
struct SectionLoad {
  double circulation = 0.0;         ///< Γ of one blade [m²/s]
  double thrust_per_area = 0.0;     ///< [N/m²] on the water, along the shaft
  double torque_per_area = 0.0;     ///< [N m/m²] on the water, in the sense of rotation
  double induced_axial = 0.0;       ///< u_a at the disk [m/s] (half the far-wake value)
  double induced_tangential = 0.0;  ///< u_t at the disk [m/s], in the sense of rotation
  double angle_of_attack = 0.0;     ///< α [rad]
};

/// K_T, K_Q of a whole disk.
struct DiskCoefficients {
  double kt = 0.0, kq = 0.0;
};

class BladeElementModel {
 public:
  BladeElementModel(const PropellerGeometry& geometry, BladeSections sections);

  /// Section at radius r [m] in the given inflow at rate n [1/s], water density rho.
  ///
  /// Unknown: the bound circulation Γ of one blade. From it the induced velocities of the
  /// infinitely-bladed propeller: swirl u_t = ZΓ/(4π r) (half the far-wake swirl ZΓ/(2π r)),
  /// axial u_a from momentum, p_T = 2ρ (V_a + u_a) u_a with the inviscid thrust per area
  /// p_T = ZρΓ(ωr − V_t − u_t)/(2π r) (Kutta–Joukowski). The section then sees
  /// W = √((V_a + u_a)² + (ωr − V_t − u_t)²) at α = β − φ, β = atan(P/(2π r)), and its lift gives
  /// Γ = ½ c W C_L(α); Brent's method solves for the Γ that reproduces itself.
  [[nodiscard]] SectionLoad section(double r, SectionInflow inflow, double n, double rho) const;

  /// Section at radius r with the induced velocities u_a, u_t given (the vortex model computes
  /// them from all panels): W, φ and α as in section(), and `circulation` is the one the lift
  /// then carries, ½ c W C_L(α); thrust and torque per area from that circulation.
  [[nodiscard]] SectionLoad section_at(double r, SectionInflow inflow, double ua, double ut,
                                       double n, double rho) const;

  /// Uniform axial inflow J n D on radial_panels equal annuli (midpoint rule, as the panel disk).
  [[nodiscard]] DiskCoefficients open_water(double j, int radial_panels) const;

  [[nodiscard]] const PropellerGeometry& geometry() const { return geometry_; }
  [[nodiscard]] const BladeSections& sections() const { return sections_; }
  [[nodiscard]] double chord(double r_over_r) const;  ///< c/D
  [[nodiscard]] double pitch(double r_over_r) const;  ///< P/D

 private:
  PropellerGeometry geometry_;
  BladeSections sections_;
};

/// What calibrate() fitted and how well the model then reproduces the curves.
struct Calibration {
  double lift_slope = 0.0, zero_lift_angle = 0.0, drag = 0.0, drag_lift = 0.0;
  double pitch_factor = 1.0;          ///< the pitch table was multiplied by this
  double kt_rms = 0.0, kt_max = 0.0;  ///< over the fitted J points
  double kq_rms = 0.0, kq_max = 0.0;
  double j_min = 0.0, j_max = 0.0;
  int points = 0;
};

/// Fits lift slope, zero-lift angle, the drag polar (C_D0, C_D2) and a factor on the pitch table
/// of `sections` (least squares, Levenberg–Marquardt on K_T and 10 K_Q at `points` J in
/// [j_min, j_max]) so that the model on radial_panels annuli in uniform inflow gives the curves of
/// `target`. The chord and the radial shape of the pitch are kept. Throws PropellerError
/// when the fit fails (no thrust anywhere, a parameter out of its range).
[[nodiscard]] Calibration calibrate(BladeSections& sections, const PropellerGeometry& geometry,
                                    const OpenWaterModel& target, int radial_panels, double j_min,
                                    double j_max, int points = 12);

/// The panel disk: n_θ × n_r panels, panel (it, ir) at index it + n_θ ir; θ from the top
/// toward up × shaft (starboard for an aft shaft), panel it spans [it, it + 1] 2π/n_θ; radial
/// panels split [R_h, R] equally.
struct PanelDisk {
  int n_theta = 36, n_r = 5;
  [[nodiscard]] std::size_t size() const {
    return static_cast<std::size_t>(n_theta) * static_cast<std::size_t>(n_r);
  }
  [[nodiscard]] double theta(int it) const;                               ///< centre [rad]
  [[nodiscard]] double radius(const PropellerGeometry& g, int ir) const;  ///< centre [m]
  [[nodiscard]] double area(const PropellerGeometry& g, int ir) const;    ///< one panel [m²]
};

struct DiskSolution {
  std::vector<SectionLoad> load;  ///< per panel
  double thrust = 0.0, torque = 0.0;
};

/// Solves every panel in its own inflow at rate n (the infinitely-bladed sections respond to
/// the local inflow panel by panel) and sums T = Σ p_T A, Q = Σ p_Q A.
[[nodiscard]] DiskSolution solve_disk(const BladeElementModel& model, const PanelDisk& panels,
                                      std::span<const SectionInflow> inflow, double n, double rho);

}  // namespace hullopt::selfprop
