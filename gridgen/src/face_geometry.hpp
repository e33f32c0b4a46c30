#pragma once
// Internal: the quality gate's face geometry (quality.cpp), shared with the volume repair so that
// both measure a face folded over itself the same way.

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <vector>

#include "hullopt/grid/structured_grid.hpp"

namespace hullopt::grid::detail {

struct FaceGeo {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  Eigen::Vector3d area = Eigen::Vector3d::Zero();  // toward increasing index (right-handed)
  double flatness = 1.0, warp_deg = 0.0;
  double warp_cos = 1.0;  // smallest cos between a fan triangle's normal and the area vector
  bool real = false;      // false: collapsed at a polar line (fewer than 3 distinct points)
};

/// Points closer than this coincide (the polar lines), as in the OpenFOAM export.
double merge_tolerance(const StructuredGrid& g);

/// Face of direction d (0: i, 1: j, 2: k) at point (i, j, k), from the triangle fan about the
/// point average; area toward increasing index d.
FaceGeo index_face(const StructuredGrid& g, int d, int i, int j, int k, double tol);

/// Marks (in cells, one per cell) the cells on either side of a face folded over itself (warp at
/// or above max_warp_deg, as the gate counts them) and returns the number of such faces.
std::size_t folded_face_cells(const StructuredGrid& g, double max_warp_deg,
                              std::vector<char>& cells);

}  // namespace hullopt::grid::detail
