#pragma once
// Grid files: VTK XML structured grid (.vts), Plot3D (formatted, single block).

#include <filesystem>

#include "hullopt/grid/structured_grid.hpp"

namespace hullopt::grid {

/// VTK XML StructuredGrid (ASCII) with the points and a cell field "k_layer" (ParaView).
void write_vts(const StructuredGrid& grid, const std::filesystem::path& file);

/// Plot3D formatted whole-grid file (.xyz): "1", "ni nj nk", then all x, all y, all z.
void write_plot3d(const StructuredGrid& grid, const std::filesystem::path& file);
/// Reads a file written by write_plot3d (points only; tags are not in Plot3D).
StructuredGrid read_plot3d(const std::filesystem::path& file);

}  // namespace hullopt::grid
