#pragma once
// Baldwin-Lomax along wall-normal grid lines (internal to rans).

#include <Eigen/Core>

#include <array>
#include <vector>

#include "hullopt/rans/solver.hpp"
#include "mesh.hpp"

namespace hullopt::rans::detail {

/// A grid line of cells leaving one Wall face, into the flow.
struct WallLine {
  std::size_t face = 0;   ///< face index in its family
  int dir = 0;            ///< family (grid direction of the line)
  std::size_t first = 0;  ///< cell on the wall
  long step = 0;          ///< index step along the line (± stride)
  int count = 0;          ///< cells on the line
  Eigen::Vector3d xw, n;  ///< wall face centre, unit normal into the flow
  double area = 0.0;
  bool wake = false;  ///< leaves a non-wall face of a side that holds walls (free-shear-layer mode)
};

/// Lines grouped by block side (fixed order), so that each group touches distinct cells.
struct WallLines {
  std::array<std::vector<WallLine>, 6> sides;
};

WallLines build_wall_lines(const Mesh& m);

/// nu_t (non-dimensional, i.e. on U0 L) from the Baldwin-Lomax model; relaxed into nut. With
/// info, one record per line (all sides in order) describes the outer-layer scales.
void baldwin_lomax(const Mesh& m, const WallLines& lines, const std::vector<Eigen::Vector3d>& U,
                   const std::vector<Eigen::Matrix3d>& gradU, const Settings& s,
                   std::vector<double>& nut, int threads,
                   std::vector<BaldwinLomaxLine>* info = nullptr);

struct WallPoint {
  std::size_t cell = 0;
  Eigen::Vector3d xw, n;
  double area = 0.0, yplus = 0.0;
  Eigen::Vector3d tau;  ///< wall shear stress on the wall, tau/(rho U0^2)
};
std::vector<WallPoint> wall_yplus(const Mesh& m, const WallLines& lines,
                                  const std::vector<Eigen::Vector3d>& U, double reynolds);

}  // namespace hullopt::rans::detail
