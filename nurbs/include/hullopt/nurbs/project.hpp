// Closest-point projection onto curves and surfaces.
#pragma once

#include "hullopt/nurbs/bspline.hpp"

namespace hullopt::nurbs {

struct SurfaceProjection {
  double u = 0.0;
  double v = 0.0;
  Point3 point;
  double distance = 0.0;
};

// Global closest point: a sampled search for the start, then Newton on (S - P)·Su = (S - P)·Sv = 0
// with bound handling (The NURBS Book §6.1). Tolerance in model units.
SurfaceProjection project(const Surface& surface, const Point3& p, double tolerance = 1e-12);

struct CurveProjection {
  double u = 0.0;
  Point3 point;
  double distance = 0.0;
};
CurveProjection project(const Curve& curve, const Point3& p, double tolerance = 1e-12);

}  // namespace hullopt::nurbs
