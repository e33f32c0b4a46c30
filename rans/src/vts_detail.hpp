#pragma once
// Internal: the .vts writer with cell data.

#include <filesystem>
#include <string>
#include <vector>

#include "hullopt/grid/structured_grid.hpp"

namespace hullopt::rans::detail {

struct CellArray {
  std::string name;
  int components = 1;
  std::vector<double> values;  ///< components per cell, cells i fastest
};

void write_vts(const grid::StructuredGrid& g, const std::filesystem::path& file,
               const std::vector<CellArray>& cells);

}  // namespace hullopt::rans::detail
