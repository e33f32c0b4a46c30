#pragma once
// The one structured grid type of hullopt: what gridgen produces and the solver consumes.
//
// Conventions (DESIGN.md §4, §5):
//   * points in the ship frame, metres: x aft from the FP, y starboard, z up, z = 0 on the DWL;
//   * ni × nj × nk points, i fastest: index = i + ni * (j + nj * k);
//   * cells are (ni-1) × (nj-1) × (nk-1); a cell (i, j, k) spans points i..i+1, j..j+1, k..k+1;
//   * every one of the six sides carries one boundary tag per cell face on that side.
// Degenerate (polar) lines of the O–O topology are legal: their faces have zero area and are tagged
// Boundary::Polar. The hull O–O grid produced by gridgen uses i along the ship (bow → stern),
// j girthwise (port waterline → keel → starboard waterline), k wall-normal (hull → outer boundary).

#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace hullopt::grid {

/// What a boundary face is for the solver.
enum class Boundary : std::uint8_t {
  Wall,      ///< no-slip hull surface
  Symmetry,  ///< the double-body waterplane z = 0 (or any mirror plane)
  Inflow,    ///< prescribed uniform stream
  Outflow,   ///< zero-gradient / fixed pressure
  FarField,  ///< free stream, inflow or outflow by the sign of U·n
  Polar,     ///< degenerate (zero-area) face on a polar line of an O-O grid
  Interior,  ///< not a boundary (e.g. a cut face glued to another part of the same block)
};

/// The six sides of the block.
enum class Side : std::uint8_t { IMin = 0, IMax, JMin, JMax, KMin, KMax };

std::string_view to_string(Boundary boundary);
std::string_view to_string(Side side);

struct StructuredGrid {
  int ni = 0, nj = 0, nk = 0;             ///< points per direction
  std::vector<Eigen::Vector3d> points;    ///< ni*nj*nk points, i fastest
  std::array<std::vector<Boundary>, 6> tags;  ///< per side (index by Side), one per cell face
  double lpp = 1.0;                       ///< reference length of the hull the grid was made for [m]
  std::string description;                ///< free text (generator, level, settings)

  [[nodiscard]] std::size_t index(int i, int j, int k) const {
    return static_cast<std::size_t>(i) +
           static_cast<std::size_t>(ni) * (static_cast<std::size_t>(j) + static_cast<std::size_t>(nj) * static_cast<std::size_t>(k));
  }
  [[nodiscard]] const Eigen::Vector3d& point(int i, int j, int k) const { return points[index(i, j, k)]; }
  [[nodiscard]] Eigen::Vector3d& point(int i, int j, int k) { return points[index(i, j, k)]; }

  [[nodiscard]] std::size_t point_count() const { return points.size(); }
  [[nodiscard]] std::size_t cell_count() const {
    return ni < 2 || nj < 2 || nk < 2 ? 0
                                      : static_cast<std::size_t>(ni - 1) * static_cast<std::size_t>(nj - 1) *
                                            static_cast<std::size_t>(nk - 1);
  }

  /// Cell faces on a side: IMin/IMax are (nj-1)×(nk-1) indexed a=j, b=k; JMin/JMax (ni-1)×(nk-1)
  /// with a=i, b=k; KMin/KMax (ni-1)×(nj-1) with a=i, b=j. Face index = a + (extent of a) * b.
  [[nodiscard]] std::array<int, 2> side_extent(Side side) const;
  [[nodiscard]] Boundary tag(Side side, int a, int b) const;
  void set_tag(Side side, int a, int b, Boundary boundary);
  /// Resize every side's tag array to its extent and fill it with one value.
  void fill_tags(Side side, Boundary boundary);
};

/// Thrown when a grid is not consistent (sizes, tags) or not fit for the solver.
class GridError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Check sizes: points == ni*nj*nk, at least 2 points per direction, one tag per face on every
/// side, finite coordinates. Throws GridError naming what is wrong.
void validate_layout(const StructuredGrid& grid);

}  // namespace hullopt::grid
