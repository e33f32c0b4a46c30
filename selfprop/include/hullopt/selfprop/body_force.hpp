// The Hough–Ordway body-force propeller (physics.md §4) and its conservative mapping onto cells.
#pragma once

#include <Eigen/Core>

#include <cstddef>
#include <span>
#include <vector>

#include "hullopt/selfprop/propeller.hpp"

namespace hullopt::selfprop {

/// Hough–Ordway radial shapes of the force per unit volume in a disk of thickness Δ that carries
/// thrust T [N] (on the water, along the shaft direction) and torque Q [N m] (on the water, in the
/// sense of rotation). The shapes integrate over the annulus r_h ≤ r ≤ R, |x| ≤ Δ/2 to T and Q.
class HoughOrdway {
 public:
  HoughOrdway(const PropellerGeometry& geometry, double thickness, double thrust, double torque);
  /// Force per unit volume [N/m³] at radius r [m]; zero inside the hub and outside the tip.
  [[nodiscard]] double axial(double r) const;
  [[nodiscard]] double tangential(double r) const;
  [[nodiscard]] double thickness() const { return thickness_; }

 private:
  double radius_, hub_ratio_, thickness_, ax_, at_;
  [[nodiscard]] double rstar(double r) const;
};

/// Cells a body force goes on. half_extents (optional, one per cell): half the axis-aligned size
/// of each cell, for sub-cell sampling; without them a cell is taken as a cube of its volume.
struct CellSet {
  std::span<const Eigen::Vector3d> centres;  ///< [m]
  std::span<const double> volumes;           ///< [m³]
  std::span<const Eigen::Vector3d> half_extents = {};
};

/// How the disk (annulus r_h ≤ r ≤ R, |axial| ≤ Δ/2) overlaps the cells, found by sub-sampling each
/// cell near the disk on samples³ points.
struct DiskCells {
  std::vector<std::size_t> cell;    ///< cell indices that overlap the disk
  std::vector<double> disk_volume;  ///< overlap volume of each such cell [m³]
  std::vector<double> radius;       ///< mean radius of the overlapping samples [m]
  std::vector<double> theta;  ///< mean angle from the top (+z) toward up × shaft (+y for +x) [rad]
  std::vector<double> axial_shape;  ///< cell mean of the axial shape r*√(1−r*) (0 off the disk)
  std::vector<Eigen::Vector3d> tangential_shape;  ///< cell mean of r*√(1−r*)/(r*(1−r_h')+r_h') e_θ
  double total_volume = 0.0;  ///< Σ disk_volume (π (R² − R_h²) Δ when resolved)
  double thickness = 0.0;     ///< Δ [m]
  /// Optional: per disk cell, the cells nearest to the points ± offset along the shaft from the
  /// cell (set by attach_inflow_sampling); the effective inflow then takes the mean of the two.
  std::vector<std::size_t> upstream, downstream;
};

/// Finds, for each disk cell, the cells nearest to its centre moved ∓ offset [m] along the shaft.
/// The mean of the two is the disk velocity of an actuator disk for any offset (the induced axial
/// velocity is odd about the disk plus its disk value), and a linear axial variation of the
/// nominal wake cancels; it keeps clear of the cells that carry the force, where a discrete solver
/// may not resolve the pressure jump. A point with no cell within two cell sizes (inside the hull)
/// falls back to the disk cell.
void attach_inflow_sampling(DiskCells& disk, const PropellerGeometry& geometry,
                            std::span<const Eigen::Vector3d> centres,
                            std::span<const double> volumes, double offset);

[[nodiscard]] DiskCells find_disk_cells(const PropellerGeometry& geometry, double thickness,
                                        const CellSet& cells, int samples = 4);

/// A body force on every cell [N/m³] (zero off the disk), scaled so that Σ f·e V = T and
/// Σ ((x − c) × f)·ω̂ V = Q exactly; the scale factors say how well the cells resolve the shapes
/// (1 on a resolving grid).
struct BodyForce {
  std::vector<Eigen::Vector3d> density;
  double axial_scale = 1.0;
  double tangential_scale = 1.0;
};

[[nodiscard]] BodyForce hough_ordway_body_force(const PropellerGeometry& geometry,
                                                const DiskCells& disk, std::size_t cell_count,
                                                std::span<const Eigen::Vector3d> centres,
                                                std::span<const double> volumes, double thrust,
                                                double torque);

/// Force and moment about the disk centre of a per-cell force density: (Σ f V, Σ (x − c) × f V).
struct ForceMoment {
  Eigen::Vector3d force{0, 0, 0};
  Eigen::Vector3d moment{0, 0, 0};
};
[[nodiscard]] ForceMoment integrate(std::span<const Eigen::Vector3d> density,
                                    std::span<const Eigen::Vector3d> centres,
                                    std::span<const double> volumes, const Eigen::Vector3d& about);

}  // namespace hullopt::selfprop
