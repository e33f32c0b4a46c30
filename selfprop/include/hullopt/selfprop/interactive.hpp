// The interactive propeller on a grid: panel inflows from the flow at the disk cells less the
// propeller's own induction, the panel loads of the blade-element model, and their conservative
// mapping back onto the cells as a body force (docs/selfprop.md, "Interactive propeller model").
#pragma once

#include <Eigen/Core>

#include <optional>
#include <span>
#include <vector>

#include "hullopt/selfprop/blade_element.hpp"
#include "hullopt/selfprop/body_force.hpp"
#include "hullopt/selfprop/vortex_induction.hpp"

namespace hullopt::selfprop {

class InteractiveDisk {
 public:
  /// disk: the cells the disk overlaps (find_disk_cells); centres of all cells [m]. induction:
  /// strip momentum per panel, or the vortex system of all panels (its influence coefficients
  /// are computed here, once).
  InteractiveDisk(BladeElementModel model, PanelDisk panels, const DiskCells& disk,
                  std::span<const Eigen::Vector3d> centres,
                  Induction induction = Induction::Momentum, VortexWakeSettings wake = {});

  /// Reads the flow (u/U0 per cell): per disk cell the axial and blade-wise (ω̂ × r̂) velocity,
  /// less the induced part of the load applied last (none before the first apply()), then the
  /// panel inflows: the volume-weighted mean over the disk cells in each panel, or the nearest
  /// disk cell for a panel no cell centre falls in.
  void read_inflow(std::span<const Eigen::Vector3d> velocities, double speed);

  /// Panel loads at rate n for the inflow read last.
  [[nodiscard]] DiskSolution solve(double n, double rho) const;

  /// The body force of a solution [N/m³ per cell, zero off the disk]: panel loads interpolated
  /// (bilinear in r, θ between panel centres) to each disk cell, f_axial = p_T/Δ, f_θ = p_Q/(rΔ)
  /// times the cell's overlap fraction, then scaled so that Σ f·e V = T and the moment = Q of the
  /// panels exactly. Remembers the solution's induced velocities for the next read_inflow().
  /// relaxation ω < 1 (after a first apply): the force and the induced velocities remembered
  /// are the previous ones + ω (new − previous), so the subtracted induction is always that of
  /// the load actually in the flow.
  [[nodiscard]] BodyForce apply(const DiskSolution& solution, std::size_t cell_count,
                                std::span<const double> volumes, double speed,
                                double relaxation = 1.0);

  [[nodiscard]] const PanelDisk& panels() const { return panels_; }
  [[nodiscard]] const BladeElementModel& model() const { return model_; }
  [[nodiscard]] Induction induction() const {
    return vortex_ ? Induction::Vortex : Induction::Momentum;
  }
  [[nodiscard]] std::span<const SectionInflow> panel_inflow() const { return panel_inflow_; }
  /// Per disk cell, /U0: axial total, induced (of the load applied), effective = total − induced.
  [[nodiscard]] const std::vector<double>& u_total() const { return u_total_; }
  [[nodiscard]] const std::vector<double>& u_induced() const { return u_induced_; }
  [[nodiscard]] const std::vector<double>& u_effective() const { return u_effective_; }
  /// Disk mean (overlap-volume weights) of the effective axial velocity /U0.
  [[nodiscard]] double mean_effective() const;

 private:
  BladeElementModel model_;
  PanelDisk panels_;
  std::optional<VortexInduction> vortex_;
  DiskCells disk_;
  std::vector<double> lever_;  ///< per disk cell: ((x − c) × (ω̂ × r̂))·ω̂ [m]
  std::vector<Eigen::Vector3d> radial_, blade_dir_;  ///< per disk cell: r̂ and ω̂ × r̂
  std::vector<std::size_t> panel_of_;                ///< per disk cell
  std::vector<std::size_t> fallback_;                ///< per panel: disk-cell index, or npos
  std::vector<double> u_total_, u_induced_, u_effective_, v_effective_, t_induced_;
  std::vector<SectionInflow> panel_inflow_;
  std::vector<Eigen::Vector3d> applied_;  ///< per disk cell: the force last applied [N/m³]
  Eigen::Vector3d axis_;

  /// Bilinear weights of the four panel centres around (r, θ) of disk cell m.
  struct Stencil {
    std::size_t p[4];
    double w[4];
  };
  [[nodiscard]] Stencil stencil(std::size_t m) const;
};

}  // namespace hullopt::selfprop
