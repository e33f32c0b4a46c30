#include "hullopt/grid/structured_grid.hpp"

#include <cmath>

namespace hullopt::grid {

std::string_view to_string(Boundary boundary) {
  switch (boundary) {
    case Boundary::Wall:
      return "wall";
    case Boundary::Symmetry:
      return "symmetry";
    case Boundary::Inflow:
      return "inflow";
    case Boundary::Outflow:
      return "outflow";
    case Boundary::FarField:
      return "farfield";
    case Boundary::Polar:
      return "polar";
    case Boundary::Interior:
      return "interior";
  }
  return "unknown";
}

std::string_view to_string(Side side) {
  static constexpr std::array<std::string_view, 6> names{"imin", "imax", "jmin",
                                                         "jmax", "kmin", "kmax"};
  return names[static_cast<std::size_t>(side)];
}

std::array<int, 2> StructuredGrid::side_extent(Side side) const {
  switch (side) {
    case Side::IMin:
    case Side::IMax:
      return {nj - 1, nk - 1};
    case Side::JMin:
    case Side::JMax:
      return {ni - 1, nk - 1};
    case Side::KMin:
    case Side::KMax:
      return {ni - 1, nj - 1};
  }
  return {0, 0};
}

Boundary StructuredGrid::tag(Side side, int a, int b) const {
  const auto extent = side_extent(side);
  return tags[static_cast<std::size_t>(side)][static_cast<std::size_t>(a + extent[0] * b)];
}

void StructuredGrid::set_tag(Side side, int a, int b, Boundary boundary) {
  const auto extent = side_extent(side);
  tags[static_cast<std::size_t>(side)][static_cast<std::size_t>(a + extent[0] * b)] = boundary;
}

void StructuredGrid::fill_tags(Side side, Boundary boundary) {
  const auto extent = side_extent(side);
  tags[static_cast<std::size_t>(side)].assign(
      static_cast<std::size_t>(extent[0]) * static_cast<std::size_t>(extent[1]), boundary);
}

void validate_layout(const StructuredGrid& grid) {
  if (grid.ni < 2 || grid.nj < 2 || grid.nk < 2)
    throw GridError("grid has " + std::to_string(grid.ni) + "x" + std::to_string(grid.nj) + "x" +
                    std::to_string(grid.nk) + " points; at least 2 per direction are needed");
  const auto expected = static_cast<std::size_t>(grid.ni) * static_cast<std::size_t>(grid.nj) *
                        static_cast<std::size_t>(grid.nk);
  if (grid.points.size() != expected)
    throw GridError("grid holds " + std::to_string(grid.points.size()) +
                    " points but ni*nj*nk = " + std::to_string(expected));
  for (int s = 0; s < 6; ++s) {
    const auto side = static_cast<Side>(s);
    const auto extent = grid.side_extent(side);
    const auto faces = static_cast<std::size_t>(extent[0]) * static_cast<std::size_t>(extent[1]);
    if (grid.tags[static_cast<std::size_t>(s)].size() != faces)
      throw GridError("grid side " + std::string(to_string(side)) + " has " +
                      std::to_string(grid.tags[static_cast<std::size_t>(s)].size()) +
                      " boundary tags but " + std::to_string(faces) + " faces; tag every face");
  }
  for (std::size_t n = 0; n < grid.points.size(); ++n)
    if (!grid.points[n].allFinite())
      throw GridError("grid point " + std::to_string(n) + " has a non-finite coordinate");
}

}  // namespace hullopt::grid
