// Plane–surface intersection: section curves of trimmed patches.
#pragma once

#include <functional>
#include <vector>

#include "hullopt/nurbs/trim.hpp"

namespace hullopt::nurbs {

struct Plane {
  Point3 origin;
  Point3 normal;  // need not be unit length
};

// One connected piece of the intersection, as points lying on both the surface and the plane
// (to round-off), with the surface normal (su x sv, unit) at each point.
struct SectionPolyline {
  std::vector<Point3> points;
  std::vector<Point3> normals;
  std::vector<Point2> uv;
  // With refinement: the curve point between points k and k+1 (the parameter midpoint solved onto
  // the plane, as the chord test found it), NaN where it was not solved; empty without refinement.
  std::vector<Point3> midpoints;
  bool closed = false;
};

// Marching squares on a parameter grid of `resolution` cells per knot span and direction,
// with every crossing solved onto the plane along the cell edge; pieces outside the trim are
// dropped. Chords are then bisected (new points solved onto the plane) until no chord deviates
// from the curve by more than refine_tolerance x the patch size (0: no refinement).
// `trims`: the patch's trim_polygons when the caller has them already (many sections of one hull).
std::vector<SectionPolyline> plane_section(const Patch& patch, const Plane& plane,
                                           int resolution = 8, double refine_tolerance = 0.0,
                                           const std::vector<TrimPolygon>* trims = nullptr);

// The same on the zero set of a smooth function f(P) (a curved cut, such as the refit's stations
// x = X(z)): gradient(P) is grad f, may_cross(lo, hi) may cull spans whose pole box cannot meet
// the zero set (empty: every span is searched).
struct LevelFunction {
  std::function<double(const Point3&)> value;
  std::function<Point3(const Point3&)> gradient;
  std::function<bool(const Point3& lo, const Point3& hi)> may_cross;
};
std::vector<SectionPolyline> level_section(const Patch& patch, const LevelFunction& level,
                                           int resolution = 8, double refine_tolerance = 0.0,
                                           const std::vector<TrimPolygon>* trims = nullptr);

}  // namespace hullopt::nurbs
