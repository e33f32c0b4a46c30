// Global interpolation and least-squares approximation of curves and surfaces (The NURBS Book
// §9.2–9.4), polynomial (non-rational) results with clamped knot vectors.
#pragma once

#include <vector>

#include "hullopt/nurbs/bspline.hpp"

namespace hullopt::nurbs {

enum class Parametrization { uniform, chord_length, centripetal };

// Parameters in [0, 1] for a sequence of points.
std::vector<double> parametrize(const std::vector<Point3>& points, Parametrization kind);

// Clamped knots for interpolation with the averaging technique (Eq. 9.8).
std::vector<double> averaged_knots(const std::vector<double>& params, int degree);
// Clamped knots for approximation with `count` poles (Eq. 9.68–9.69).
std::vector<double> approximation_knots(const std::vector<double>& params, int degree, int count);

// Curve through every point, at the given parameters (empty: chord length).
Curve interpolate(const std::vector<Point3>& points, int degree, std::vector<double> params = {});

// Least-squares curve with `count` poles whose end poles are the end points. Knots may be
// given (clamped, size count + degree + 1); empty: approximation_knots.
Curve approximate(const std::vector<Point3>& points, int degree, int count,
                  std::vector<double> params = {}, std::vector<double> knots = {});

// A point grid: rows along u (index i), columns along v (index j), grid[i * cols + j].
struct PointGrid {
  int rows = 0;
  int cols = 0;
  std::vector<Point3> points;
  [[nodiscard]] const Point3& at(int i, int j) const {
    return points[static_cast<size_t>(i) * static_cast<size_t>(cols) + static_cast<size_t>(j)];
  }
};

struct SurfaceFitOptions {
  std::vector<double> params_u, params_v;  // size rows / cols; empty: averaged chord length
  std::vector<double> knots_u, knots_v;    // empty: averaged (interpolation) or approximation knots
};

// Surface through every grid point.
Surface interpolate(const PointGrid& grid, int degree_u, int degree_v, const SurfaceFitOptions& options = {});

// Least-squares surface with count_u x count_v poles; parameters and knots optional as for
// curves. The tensor-product least-squares problem separates into row then column fits.
Surface approximate(const PointGrid& grid, int degree_u, int degree_v, int count_u, int count_v,
                    const SurfaceFitOptions& options = {});

}  // namespace hullopt::nurbs
