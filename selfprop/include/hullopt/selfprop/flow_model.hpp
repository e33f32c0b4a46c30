// What the self-propulsion loop needs from a flow solver. The RANS adapter (rans_flow.hpp)
// implements it over rans::Solver; tests implement it with cheap analytic flows.
#pragma once

#include <Eigen/Core>

#include <span>
#include <vector>

namespace hullopt::selfprop {

struct FlowStep {
  int iterations = 0;      ///< iterations done by this call
  bool converged = false;  ///< the solver's own convergence test passed
};

/// A steady flow in the solver's non-dimensional form: lengths in metres as the grid, velocities
/// u/U0, body force f* = f Lpp/(ρ U0²) per unit volume, resistance as C_T on S0.
class FlowModel {
 public:
  virtual ~FlowModel() = default;
  [[nodiscard]] virtual std::span<const Eigen::Vector3d> cell_centres() const = 0;
  [[nodiscard]] virtual std::span<const double> cell_volumes() const = 0;
  /// Half the axis-aligned size of each cell (empty: cells taken as cubes of their volume).
  [[nodiscard]] virtual std::span<const Eigen::Vector3d> cell_half_extents() const { return {}; }
  [[nodiscard]] virtual std::span<const Eigen::Vector3d> cell_velocities() const = 0;
  /// One f* per cell, or empty for none.
  virtual void set_body_force(std::vector<Eigen::Vector3d> force) = 0;
  /// Continues from the current state.
  virtual FlowStep iterate(int iterations) = 0;
  /// C_T = R_x/(½ ρ U0² S0), R_x the x-force of the water on the hull (resistance > 0).
  [[nodiscard]] virtual double resistance_coefficient() const = 0;
  /// S0 [m²], the area C_T refers to.
  [[nodiscard]] virtual double wetted_surface() const = 0;
  /// L [m] of the non-dimensional form (the grid's Lpp).
  [[nodiscard]] virtual double reference_length() const = 0;
};

}  // namespace hullopt::selfprop
