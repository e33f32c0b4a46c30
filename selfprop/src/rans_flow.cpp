#include "hullopt/selfprop/rans_flow.hpp"

#include <algorithm>

namespace hullopt::selfprop {

RansFlow::RansFlow(rans::Solver& solver, const grid::StructuredGrid& grid)
    : solver_(solver), lpp_(grid.lpp) {
  // Half extents from the cell corners when the solver numbers its cells as the grid does
  // (i fastest); checked against the solver's own centres, else cells are taken as cubes.
  const auto dims = solver.cell_dims();
  const auto centres = solver.cell_centres();
  if (dims[0] != grid.ni - 1 || dims[1] != grid.nj - 1 || dims[2] != grid.nk - 1) return;
  std::vector<Eigen::Vector3d> half(centres.size());
  std::size_t c = 0;
  for (int k = 0; k + 1 < grid.nk; ++k) {
    for (int j = 0; j + 1 < grid.nj; ++j) {
      for (int i = 0; i + 1 < grid.ni; ++i, ++c) {
        Eigen::Vector3d lo = grid.point(i, j, k), hi = lo, mean(0, 0, 0);
        for (int corner = 0; corner < 8; ++corner) {
          const Eigen::Vector3d& p =
              grid.point(i + (corner & 1), j + ((corner >> 1) & 1), k + (corner >> 2));
          lo = lo.cwiseMin(p);
          hi = hi.cwiseMax(p);
          mean += p / 8.0;
        }
        const double size = (hi - lo).norm();
        if ((mean - centres[c]).norm() > 0.5 * size + 1e-12) return;  // another numbering
        half[c] = 0.5 * (hi - lo);
      }
    }
  }
  half_ = std::move(half);
}

std::span<const Eigen::Vector3d> RansFlow::cell_centres() const {
  return solver_.cell_centres();
}
std::span<const double> RansFlow::cell_volumes() const {
  return solver_.cell_volumes();
}
std::span<const Eigen::Vector3d> RansFlow::cell_half_extents() const {
  return half_;
}
std::span<const Eigen::Vector3d> RansFlow::cell_velocities() const {
  return solver_.cell_velocities();
}
void RansFlow::set_body_force(std::vector<Eigen::Vector3d> force) {
  solver_.set_body_force(std::move(force));
}

FlowStep RansFlow::iterate(int iterations) {
  const rans::RunReport r = solver_.run(iterations);
  iterations_ += r.iterations;
  return {r.iterations, r.converged};
}

double RansFlow::resistance_coefficient() const {
  return solver_.forces().ct;
}
double RansFlow::wetted_surface() const {
  return solver_.forces().s0;
}
double RansFlow::reference_length() const {
  return lpp_;
}

}  // namespace hullopt::selfprop
