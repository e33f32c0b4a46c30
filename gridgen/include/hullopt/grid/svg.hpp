#pragma once
// SVG pictures of a hull grid (`hullopt grid --picture DIR`, docs/grid.md "Pictures"): the wall
// face seen from the side and from below, and cuts of the volume grid by a plane x = const.
// Every panel has equal scales in both directions; every file is self-contained (no links, no
// fonts beyond sans-serif).

#include <Eigen/Core>

#include <filesystem>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "hullopt/grid/hull_grid.hpp"
#include "hullopt/grid/structured_grid.hpp"

namespace hullopt::grid {

struct PictureOptions {
  std::string title;      ///< first title line of every picture (hull, level, cells); escaped here
  double width = 1100.0;  ///< picture width in px (the viewBox unit)
  double stroke = 0.45;   ///< grid line width in px
  int stride = 1;  ///< draw every stride-th grid line (the first, last and keel lines always)
  /// Drawn in the side view, and as circles in a cut within 1 % Lpp of its plane.
  std::optional<PropellerDisk> propeller;
  struct Mark {
    double x = 0.0;
    std::string label;
  };
  std::vector<Mark> cuts;  ///< planes x = const marked (dashed) in the surface views
};

/// The cut of the volume grid by the plane x = const. For every (j, k) the point where the
/// i-line (j, k fixed) crosses the plane, linear between its two i points; the crossing is
/// searched outward from the i of the crossing below (k - 1; at the wall from the keel station
/// nearest x), so a line that crosses more than once gives the crossing continuous with the wall.
struct GridCut {
  double x = 0.0;
  int nj = 0, nk = 0;
  std::vector<Eigen::Vector2d> yz;  ///< (y, z) at j + nj * k
  std::vector<char> found;          ///< 0 where the i-line does not reach the plane
  int nearest_station = 0;          ///< the keel-row station nearest x (named in the title)
  [[nodiscard]] std::size_t index(int j, int k) const {
    return static_cast<std::size_t>(j) + static_cast<std::size_t>(nj) * static_cast<std::size_t>(k);
  }
};
GridCut cut_at_x(const StructuredGrid& grid, double x);

/// The wall face (k = 0): its starboard half seen from starboard (bow right, z up) above the whole
/// face seen from below (bow right, starboard up), both at one scale; i-lines and j-lines, lines
/// that collapse to a point (the j-lines at the poles) left out. Groups: <g id="side">,
/// <g id="bottom">.
void write_surface_svg(std::ostream& out, const StructuredGrid& grid,
                       const PictureOptions& options);

/// The cut at x seen from behind (starboard right, z up): a zoom on the hull section (and the
/// propeller disk) beside an overview of the whole cut with the outer boundary (k = nk - 1);
/// j-lines (k const) and k-lines (j const). `what` names the plane ("midship"). Groups:
/// <g id="zoom">, <g id="overview">.
void write_cut_svg(std::ostream& out, const StructuredGrid& grid, double x, const std::string& what,
                   const PictureOptions& options);

/// Writes surface.svg, cut_midship.svg (x = Lpp/2) and cut_propeller.svg (x = propeller_x, its
/// title naming the plane as propeller_what) into folder (created if missing), each through a
/// temporary file renamed when complete, so no half-written picture is left behind. Returns the
/// files. Throws GridError when it cannot write.
std::vector<std::filesystem::path> write_grid_pictures(
    const StructuredGrid& grid, const std::filesystem::path& folder, double propeller_x,
    const PictureOptions& options, const std::string& propeller_what = "the propeller plane");

}  // namespace hullopt::grid
