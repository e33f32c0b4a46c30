// Trimmed patches: a surface and closed loops in its parameter space that bound the used region.
#pragma once

#include <vector>

#include "hullopt/nurbs/bspline.hpp"

namespace hullopt::nurbs {

// One closed loop of parameter-space curves (x = u, y = v, z unused), joined end to start.
struct TrimLoop {
  std::vector<Curve> segments;
  bool outer = true;  // outer boundary (counter-clockwise by convention) or a hole
};

// A face of a hull: the surface and its trim loops. No loops: the whole parameter rectangle.
struct Patch {
  Surface surface;
  std::vector<TrimLoop> loops;
  [[nodiscard]] bool trimmed() const { return !loops.empty(); }
};

// A trim loop flattened to a closed polygon in (u, v), fine enough for classification.
struct TrimPolygon {
  std::vector<Point2> points;  // closed implicitly (last joins first)
  bool outer = true;
};

// Polygons of all loops of a patch, each curve sampled so that the chord error in parameter
// space stays below `tolerance` (relative to the parameter-rectangle diagonal).
std::vector<TrimPolygon> trim_polygons(const Patch& patch, double tolerance = 1e-6);

// True where (u, v) lies in the used region: inside an odd number of loops (even-odd rule,
// which does not care about loop orientation). Untrimmed patches: always true inside the range.
bool inside_trim(const std::vector<TrimPolygon>& polygons, const Point2& uv);

}  // namespace hullopt::nurbs
