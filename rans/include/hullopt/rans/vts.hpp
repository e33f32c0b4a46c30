#pragma once
// VTK XML StructuredGrid (.vts) reading and writing of hullopt grids.
//
// Boundary tags travel as FieldData arrays "boundary_imin" … "boundary_kmax" (one integer per cell
// face on that side, the value of grid::Boundary), the reference length as FieldData "lpp".
// DataArrays may be format="ascii" or "binary" (base64, uncompressed); appended data is not read.

#include <filesystem>

#include "hullopt/grid/structured_grid.hpp"

namespace hullopt::rans {

/// Throws grid::GridError naming the file and what is missing.
grid::StructuredGrid read_grid_vts(const std::filesystem::path& file);
void write_grid_vts(const grid::StructuredGrid& grid, const std::filesystem::path& file);

}  // namespace hullopt::rans
