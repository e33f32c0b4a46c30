#pragma once
// Finite-volume geometry of one structured block (internal to rans), non-dimensional (L = lpp).

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <vector>

#include "hullopt/grid/structured_grid.hpp"
#include "linear.hpp"

namespace hullopt::rans::detail {

/// What a face is for the discretization (FarField resolved into Inflow/Outflow by U·n).
enum class FaceKind : std::uint8_t { Interior, Degenerate, Wall, Symmetry, Inflow, Outflow };

/// One family of faces normal to grid direction d: dims = cell dims with n[d] + 1.
struct FaceSet {
  Dims dims;
  std::vector<Eigen::Vector3d> S;   ///< area vector, pointing towards +d
  std::vector<Eigen::Vector3d> xf;  ///< face centre
  std::vector<double> fx;           ///< interpolation weight of the lower cell
  std::vector<double> gcoef;        ///< |S|^2 / (S·d), d between the cells (or cell to face)
  std::vector<FaceKind> kind;
  [[nodiscard]] std::size_t index(int i, int j, int k) const {
    return static_cast<std::size_t>(i) +
           static_cast<std::size_t>(dims.n[0]) *
               (static_cast<std::size_t>(j) +
                static_cast<std::size_t>(dims.n[1]) * static_cast<std::size_t>(k));
  }
};

struct Mesh {
  Dims cells;
  std::vector<Eigen::Vector3d> xc;
  std::vector<double> vol;
  std::array<FaceSet, 3> faces;
  double lref = 1.0;
  bool has_outflow = false;
  [[nodiscard]] std::size_t cell(int i, int j, int k) const {
    return static_cast<std::size_t>(i) +
           static_cast<std::size_t>(cells.n[0]) *
               (static_cast<std::size_t>(j) +
                static_cast<std::size_t>(cells.n[1]) * static_cast<std::size_t>(k));
  }
  [[nodiscard]] std::array<int, 3> ijk(std::size_t c) const {
    const auto n0 = static_cast<std::size_t>(cells.n[0]);
    const auto n1 = static_cast<std::size_t>(cells.n[1]);
    return {static_cast<int>(c % n0), static_cast<int>((c / n0) % n1),
            static_cast<int>(c / (n0 * n1))};
  }
};

/// Builds the geometry; throws SetupError for non-positive cells or unsupported tags.
/// inflow(x) gives the free stream used to resolve FarField faces.
Mesh build_mesh(const grid::StructuredGrid& grid, const Eigen::Vector3d& freestream);

}  // namespace hullopt::rans::detail
