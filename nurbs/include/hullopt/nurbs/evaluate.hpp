// Evaluation of B-spline basis functions, curves and surfaces with derivatives.
#pragma once

#include <array>
#include <vector>

#include "hullopt/nurbs/bspline.hpp"

namespace hullopt::nurbs {

// Knot span index i with knots[i] <= u < knots[i+1] (clamped to the last non-empty span at
// the end of the range), The NURBS Book A2.1.
int find_span(const std::vector<double>& knots, int degree, double u);

// The degree + 1 non-zero basis functions at u in span (A2.2).
void basis_functions(const std::vector<double>& knots, int degree, int span, double u, double* out);

// Basis functions and their derivatives up to order n: ders[k][j] = d^k N_{span-degree+j} / du^k
// (A2.3). ders must hold (n + 1) rows of degree + 1 values.
void basis_derivatives(const std::vector<double>& knots, int degree, int span, double u, int n,
                       std::vector<std::vector<double>>& ders);

// Curve point and derivatives up to `order` (rational quotient rule included): out[k] = C^(k)(u).
Point3 point(const Curve& curve, double u);
std::vector<Point3> derivatives(const Curve& curve, double u, int order);

// Surface point and partial derivatives up to second order.
struct SurfaceDerivatives {
  Point3 s;    // S(u, v)
  Point3 su;   // dS/du
  Point3 sv;   // dS/dv
  Point3 suu;  // d2S/du2
  Point3 suv;  // d2S/dudv
  Point3 svv;  // d2S/dv2
};
Point3 point(const Surface& surface, double u, double v);
// order 1 fills s, su, sv; order 2 fills everything.
SurfaceDerivatives derivatives(const Surface& surface, double u, double v, int order = 2);
// First derivatives (order 1) at every point of the grid us[a] x vs[b] (nu <= 32), into
// out[a * nv + b]: the same values as derivatives(surface, us[a], vs[b], 1), bit for bit, at a
// fraction of the cost (the basis functions once per grid line, the v contraction once per row).
void derivatives_grid(const Surface& surface, const double* us, int nu, const double* vs, int nv,
                      SurfaceDerivatives* out);

// Unit normal su x sv (zero vector where the surface is degenerate).
Point3 normal(const Surface& surface, double u, double v);

struct Curvature {
  double gaussian = 0.0;
  double mean = 0.0;
  double k1 = 0.0;  // principal curvatures, k1 >= k2, sign with respect to su x sv
  double k2 = 0.0;
};
Curvature curvature(const Surface& surface, double u, double v);
// Curvature of a curve (1/m) and the signed curvature of a planar curve in its (x, y) plane.
double curvature(const Curve& curve, double u);

}  // namespace hullopt::nurbs
