#include "hullopt/nurbs/trim.hpp"

#include <algorithm>
#include <cmath>

#include "hullopt/nurbs/evaluate.hpp"

namespace hullopt::nurbs {
namespace {

// Appends points of a parameter-space curve (without its last point) so that the chord error
// of the polygon stays below tol: recursive bisection on the midpoint deviation.
void flatten(const Curve& c, double a, double b, const Point2& pa, const Point2& pb, double tol,
             int depth, std::vector<Point2>& out) {
  const double m = 0.5 * (a + b);
  const Point3 pm3 = point(c, m);
  const Point2 pm(pm3.x(), pm3.y());
  const Point2 chord_mid = 0.5 * (pa + pb);
  if (depth >= 18 || ((pm - chord_mid).norm() <= tol && depth >= 2)) {
    out.push_back(pa);
    return;
  }
  flatten(c, a, m, pa, pm, tol, depth + 1, out);
  flatten(c, m, b, pm, pb, tol, depth + 1, out);
}

}  // namespace

std::vector<TrimPolygon> trim_polygons(const Patch& patch, double tolerance) {
  std::vector<TrimPolygon> out;
  const Surface& s = patch.surface;
  const double diag = std::hypot(s.u_max() - s.u_min(), s.v_max() - s.v_min());
  const double tol = tolerance * diag;
  for (const TrimLoop& loop : patch.loops) {
    TrimPolygon poly;
    poly.outer = loop.outer;
    for (const Curve& c : loop.segments) {
      // Start every knot span afresh so that kinks at knots are kept.
      const size_t p = static_cast<size_t>(c.degree);
      for (size_t i = p; i + 1 < c.knots.size() - p; ++i) {
        const double a = c.knots[i], b = c.knots[i + 1];
        if (b <= a) continue;
        const Point3 pa = point(c, a), pb = point(c, b);
        flatten(c, a, b, {pa.x(), pa.y()}, {pb.x(), pb.y()}, tol, 0, poly.points);
      }
    }
    if (poly.points.size() >= 3) out.push_back(std::move(poly));
  }
  return out;
}

bool inside_trim(const std::vector<TrimPolygon>& polygons, const Point2& uv) {
  if (polygons.empty()) return true;
  bool inside = false;
  for (const TrimPolygon& poly : polygons) {
    const auto& pts = poly.points;
    const size_t n = pts.size();
    for (size_t i = 0, j = n - 1; i < n; j = i++) {
      const Point2& a = pts[i];
      const Point2& b = pts[j];
      if ((a.y() > uv.y()) != (b.y() > uv.y())) {
        const double x = a.x() + (uv.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y());
        if (uv.x() < x) inside = !inside;
      }
    }
  }
  return inside;
}

}  // namespace hullopt::nurbs
