// The self-propulsion simulator (paper §2.5, Fig. 13): towed flow → R_T(Tow); then RANS with the
// body-force propeller and a root finder on the propeller rate until T = R_T(SP) − SFC.
#pragma once

#include <Eigen/Core>

#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "hullopt/selfprop/blade_element.hpp"
#include "hullopt/selfprop/body_force.hpp"
#include "hullopt/selfprop/flow_model.hpp"
#include "hullopt/selfprop/powering.hpp"
#include "hullopt/selfprop/propeller.hpp"
#include "hullopt/selfprop/vortex_induction.hpp"

namespace hullopt::selfprop {

/// Model-test conditions. Fresh water at 15 °C and sea water at 15 °C by default (ITTC
/// Recommended Procedure 7.5-02-01-03, fresh/sea water properties).
struct Conditions {
  double reynolds = 0.0;  ///< model Rn = U Lpp/ν
  double rho = 999.10;    ///< model-basin water [kg/m³]
  double nu = 1.1386e-6;  ///< model-basin water [m²/s]
  double scale_ratio =
      1.0;  ///< λ: ship Lpp = λ × model Lpp (Froude-scaled speed); 1: no extrapolation
  double nu_ship = 1.18831e-6;        ///< sea water [m²/s]
  double delta_cf = 0.0;              ///< roughness allowance ΔC_F of Eq. 17
  std::optional<double> form_factor;  ///< 1 + k; default C_T(Tow)/C_F0M (double body, Fn = 0)
};

/// Which body force the loop puts in the flow: the Hough–Ordway distribution of the open-water
/// T and Q at the disk-mean effective J (prescribed), or the blade-element model solved panel by
/// panel in the local effective inflow (interactive; docs/selfprop.md).
enum class PropellerModel { Prescribed, Interactive };

struct Settings {
  PropellerModel propeller_model = PropellerModel::Prescribed;
  int panels_theta = 36;  ///< interactive: panels around the disk
  int panels_r = 5;       ///< interactive: panels along the radius
  /// interactive: induced velocities of the free vortices from strip momentum per panel (the
  /// default) or from the bound and free vortices of all panels (vortex_induction.hpp).
  Induction induction = Induction::Momentum;
  double disk_thickness_ratio = 0.1;  ///< Δ/D
  int disk_samples = 4;               ///< sub-samples per cell axis for the disk overlap
  /// Total velocity at the disk = mean of the flow at ± this × D along the shaft (prescribed
  /// model only; the interactive one reads the disk cells); 0 (default):
  /// the disk cells themselves. See attach_inflow_sampling and docs/selfprop.md for what each
  /// gives on a coarse grid.
  double inflow_sampling_offset = 0.0;
  int towed_iterations =
      3000;  ///< flow iterations for the towed state (stops early when converged)
  int iterations_per_update = 50;  ///< flow iterations between propeller updates
  int max_updates = 40;            ///< propeller updates before giving up
  int min_updates = 3;
  double force_tolerance = 2e-3;  ///< |T − (R_T(SP) − SFC)| ≤ tol · T
  double rate_tolerance = 1e-3;   ///< |Δn| ≤ tol · n: the next correction of n
  /// The flow has settled when R_T(SP), K_T and K_Q each stay within this relative band over
  /// the last `flow_window` flow iterations (the update values in that window).
  double flow_tolerance = 1e-3;
  int flow_window = 150;       ///< flow iterations the settling band spans
  double max_rate_step = 0.3;  ///< relative limit of one root-finder step on n
  /// Under-relaxation of the load put in the flow at each update: applied = previous +
  /// ω (new − previous) (1: the new load as it is). The ship point is the same fixed point.
  double load_relaxation = 1.0;
};

/// One propeller update: what the loop saw after the flow iterations at rate n.
struct UpdateRecord {
  int flow_iterations = 0;  ///< total with propeller so far
  double n = 0, j = 0, thrust = 0, torque = 0, rt_sp = 0, residual = 0, va = 0;
  double kt = 0, kq = 0;
};

/// Values on one disk cell (velocities over U0, force density in N/m³).
struct DiskSample {
  Eigen::Vector3d position{0, 0, 0};
  double radius = 0.0, theta = 0.0;  ///< m; rad from the top toward starboard (shaft +x)
  double volume = 0.0;               ///< overlap with the disk [m³]
  double u_nominal = 0.0;            ///< towed, no propeller
  double u_total = 0.0;              ///< self-propelled
  double u_induced = 0.0;            ///< propeller-induced u_p
  double u_effective = 0.0;          ///< u_e = u_total − u_induced
  double f_axial = 0.0;              ///< axial body force [N/m³]
  double tangential_velocity = 0.0;  ///< self-propelled velocity along ω̂ × r̂ (swirl)
};

struct SelfPropulsionResult {
  std::string propeller;  ///< description
  PropellerModel model = PropellerModel::Prescribed;
  Induction induction = Induction::Momentum;  ///< interactive model only
  /// Interactive model: the sections' fit to the open-water curves (when it was calibrated).
  std::optional<Calibration> calibration;
  double thrust_open_water = 0;  ///< open-water T at the reported n and J (prescribed: = thrust)
  double speed = 0, rho = 0, lpp = 0, s0 = 0, diameter = 0;
  double ct_tow = 0, ct_sp = 0, rt_tow = 0, rt_sp = 0;
  double cf0_model = 0, cf0_ship = 0, form_factor = 0, delta_cf = 0, sfc = 0;
  double n = 0, j = 0, kt = 0, kq = 0, thrust = 0, torque = 0;
  double one_minus_wn = 0;  ///< nominal wake, towed, disk mean (hub excluded)
  double one_minus_we = 0;  ///< effective wake, disk mean of u_e
  PropulsiveFactors factors;
  double axial_scale = 1, tangential_scale = 1;  ///< body-force mapping factors (1 = resolved)
  bool towed_converged = false, converged = false;
  int towed_iterations = 0, sp_iterations = 0, updates = 0;
  /// How far from the ship point the loop stopped (whether converged or not): the force balance
  /// (T − (R_T(SP) − SFC))/T, the next correction of n as a fraction of n, and the largest
  /// relative spread of R_T(SP), K_T, K_Q over the last flow_window iterations.
  double balance_error = 0, rate_change = 0, flow_change = 0;
  int flow_window_iterations = 0;  ///< iterations the flow_change spans (< flow_window: short)
  std::vector<UpdateRecord> history;
  std::vector<DiskSample> disk;
};

/// Effective inflow over the disk (u_e = u_t − u_p, paper §3.2). The induced part u_p comes from
/// actuator-disk momentum theory applied annulus by annulus to the body force itself: an annulus
/// loaded with thrust per area τ(r) = f_x(r) Δ at total axial velocity u_t has u_p = τ/(2 ρ u_t)
/// (far wake 2u_p, T = ρ u_t A 2u_p), with τ(r) the Hough–Ordway axial load at the cell's mean
/// radius for the thrust on the disk. u_t is the disk cell's velocity, or, when the disk has
/// sampling cells (attach_inflow_sampling), the mean of the velocities a little upstream and
/// downstream. Velocities are u/U0; thrust [N], rho, speed U0.
struct EffectiveInflow {
  std::vector<double> u_total, u_induced, u_effective;  ///< per disk cell, /U0
  double mean_total = 0, mean_effective = 0;            ///< disk means (volume weights)
};
[[nodiscard]] EffectiveInflow effective_inflow(const PropellerGeometry& geometry,
                                               const DiskCells& disk,
                                               std::span<const Eigen::Vector3d> velocities,
                                               double thrust, double rho, double speed);

/// Disk mean of the axial velocity u·e/U0 (the nominal wake 1 − w_n for a towed flow).
[[nodiscard]] double disk_mean_axial_velocity(const PropellerGeometry& geometry,
                                              const DiskCells& disk,
                                              std::span<const Eigen::Vector3d> velocities);

/// Progress line per stage, for the CLI.
using Progress = std::function<void(const std::string&)>;

/// Runs the towed state and the self-propulsion loop. Throws PropellerError when the ship point
/// cannot be found (message says why: no thrust needed, rate outside the curves, no convergence is
/// reported via converged = false instead).
[[nodiscard]] SelfPropulsionResult run_self_propulsion(FlowModel& flow, const Propeller& propeller,
                                                       const Conditions& conditions,
                                                       const Settings& settings = {},
                                                       const Progress& progress = {});

/// Open-water propeller rate for thrust T at advance speed V_A: K_T(J)/J² = T/(ρ V_A² D²).
[[nodiscard]] double rate_for_thrust(const OpenWaterModel& ow, double thrust, double va, double rho,
                                     double diameter);

}  // namespace hullopt::selfprop
