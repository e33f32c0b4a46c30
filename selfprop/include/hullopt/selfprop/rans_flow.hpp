// The FlowModel over the RANS solver (built when the rans module is).
#pragma once

#include <vector>

#include "hullopt/grid/structured_grid.hpp"
#include "hullopt/rans/solver.hpp"
#include "hullopt/selfprop/flow_model.hpp"

namespace hullopt::selfprop {

class RansFlow final : public FlowModel {
 public:
  /// The solver must have been built on `grid`; both must outlive this adapter.
  RansFlow(rans::Solver& solver, const grid::StructuredGrid& grid);

  [[nodiscard]] std::span<const Eigen::Vector3d> cell_centres() const override;
  [[nodiscard]] std::span<const double> cell_volumes() const override;
  [[nodiscard]] std::span<const Eigen::Vector3d> cell_half_extents() const override;
  [[nodiscard]] std::span<const Eigen::Vector3d> cell_velocities() const override;
  void set_body_force(std::vector<Eigen::Vector3d> force) override;
  FlowStep iterate(int iterations) override;
  [[nodiscard]] double resistance_coefficient() const override;
  [[nodiscard]] double wetted_surface() const override;
  [[nodiscard]] double reference_length() const override;

  [[nodiscard]] rans::Solver& solver() { return solver_; }
  [[nodiscard]] int total_iterations() const { return iterations_; }

 private:
  rans::Solver& solver_;
  double lpp_;
  std::vector<Eigen::Vector3d> half_;
  int iterations_ = 0;
};

}  // namespace hullopt::selfprop
