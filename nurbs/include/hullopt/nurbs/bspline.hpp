// Rational B-spline curves and surfaces as plain value types (Piegl & Tiller, "The NURBS Book").
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products
#include <vector>

namespace hullopt::nurbs {

using Point3 = Eigen::Vector3d;
using Point2 = Eigen::Vector2d;

// A (rational) B-spline curve. Parameter-space curves (trims) use the same type with z = 0.
struct Curve {
  int degree = 0;
  std::vector<double> knots;     // non-decreasing, size == poles.size() + degree + 1
  std::vector<Point3> poles;     // Euclidean control points
  std::vector<double> weights;   // empty for a polynomial curve, else one per pole (> 0)

  [[nodiscard]] bool rational() const { return !weights.empty(); }
  [[nodiscard]] double first_param() const { return knots[static_cast<size_t>(degree)]; }
  [[nodiscard]] double last_param() const { return knots[knots.size() - 1 - static_cast<size_t>(degree)]; }
  [[nodiscard]] double weight(size_t i) const { return weights.empty() ? 1.0 : weights[i]; }
};

// A (rational) tensor-product B-spline surface. pole(i, j): i runs along u, j along v.
struct Surface {
  int degree_u = 0;
  int degree_v = 0;
  std::vector<double> knots_u;   // size == count_u + degree_u + 1
  std::vector<double> knots_v;   // size == count_v + degree_v + 1
  int count_u = 0;
  int count_v = 0;
  std::vector<Point3> poles;     // row-major: poles[i * count_v + j]
  std::vector<double> weights;   // empty for polynomial, else same size as poles

  [[nodiscard]] bool rational() const { return !weights.empty(); }
  [[nodiscard]] size_t index(int i, int j) const {
    return static_cast<size_t>(i) * static_cast<size_t>(count_v) + static_cast<size_t>(j);
  }
  [[nodiscard]] const Point3& pole(int i, int j) const { return poles[index(i, j)]; }
  [[nodiscard]] Point3& pole(int i, int j) { return poles[index(i, j)]; }
  [[nodiscard]] double weight(int i, int j) const { return weights.empty() ? 1.0 : weights[index(i, j)]; }
  [[nodiscard]] double u_min() const { return knots_u[static_cast<size_t>(degree_u)]; }
  [[nodiscard]] double u_max() const { return knots_u[knots_u.size() - 1 - static_cast<size_t>(degree_u)]; }
  [[nodiscard]] double v_min() const { return knots_v[static_cast<size_t>(degree_v)]; }
  [[nodiscard]] double v_max() const { return knots_v[knots_v.size() - 1 - static_cast<size_t>(degree_v)]; }
};

// Throws std::invalid_argument naming what is inconsistent (knot count, ordering, weights).
void validate(const Curve& curve);
void validate(const Surface& surface);

}  // namespace hullopt::nurbs
