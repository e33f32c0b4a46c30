#pragma once
// Limiting streamlines: curves on the hull everywhere tangent to the near-wall flow, the picture a
// towing tank gets from paint or tufts (the paper's Figures of stern flow). They are traced on the
// k = 0 wall of a structured grid, in its (i, j) index space, so a line can never leave the
// surface.

#include <array>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "hullopt/grid/structured_grid.hpp"

namespace hullopt::study {

struct StreamlineOptions {
  double step = 0.2;     ///< step in index space (cells)
  int max_steps = 5000;  ///< per line
  /// a line stops where |tangential vector| in index space falls below this fraction of the
  /// field's largest (a stagnation point)
  double min_relative_speed = 1e-6;
};

/// Lines from each seed (i, j) in index space of the k = 0 wall (node (i, j) at (i, j); a face
/// centre at (i + 0.5, j + 0.5)), traced along the tangential part of `face_vectors` (one vector
/// per k = 0 face, index i + (ni − 1) j, e.g. the wall cells' velocity; the wall-normal part is
/// discarded), by the midpoint rule with the field bilinear between face centres. A line stops at
/// the edge of the wall (a face not tagged Wall, or the block side), at a stagnation point, where
/// the field turns back on itself within one step (a separation line the neighbours converge
/// onto), or after `max_steps`. Each line is the list of its points in the ship frame (metres).
[[nodiscard]] std::vector<std::vector<Eigen::Vector3d>> limiting_streamlines(
    const grid::StructuredGrid& grid, std::span<const Eigen::Vector3d> face_vectors,
    std::span<const std::array<double, 2>> seeds, const StreamlineOptions& options = {});

/// The point of the k = 0 wall at index-space position (xi, eta), bilinear between the nodes.
[[nodiscard]] Eigen::Vector3d wall_point(const grid::StructuredGrid& grid, double xi, double eta);

}  // namespace hullopt::study
