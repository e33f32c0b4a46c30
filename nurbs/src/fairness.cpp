#include "hullopt/nurbs/fairness.hpp"

#include <algorithm>
#include <cmath>

namespace hullopt::nurbs {

std::vector<Point3> resample(const std::vector<Point3>& pts, double spacing) {
  std::vector<Point3> out;
  if (pts.empty()) return out;
  out.push_back(pts.front());
  double carry = 0.0;
  for (size_t i = 1; i < pts.size(); ++i) {
    const Point3 d = pts[i] - pts[i - 1];
    const double len = d.norm();
    double t = spacing - carry;
    while (t <= len) {
      out.push_back(pts[i - 1] + d * (t / len));
      t += spacing;
    }
    carry = len - (t - spacing);
  }
  return out;
}

int curvature_sign_changes(const std::vector<Point3>& raw, int axis, double min_turn,
                           double spacing) {
  const std::vector<Point3> pts = resample(raw, spacing);
  const int a = (axis + 1) % 3, b = (axis + 2) % 3;
  int changes = 0, sign = 0;
  double turn = 0.0;  // accumulated turning against the current sign
  for (size_t i = 1; i + 1 < pts.size(); ++i) {
    const Point2 d1(pts[i][a] - pts[i - 1][a], pts[i][b] - pts[i - 1][b]);
    const Point2 d2(pts[i + 1][a] - pts[i][a], pts[i + 1][b] - pts[i][b]);
    if (d1.norm() == 0 || d2.norm() == 0) continue;
    const double angle = std::atan2(d1.x() * d2.y() - d1.y() * d2.x(), d1.dot(d2));
    if (sign == 0) {
      turn += angle;
      if (std::abs(turn) >= min_turn) {
        sign = turn > 0 ? 1 : -1;
        turn = 0.0;
      }
      continue;
    }
    turn = (angle * sign < 0) ? turn + std::abs(angle) : std::max(0.0, turn - std::abs(angle));
    if (turn >= min_turn) {
      ++changes;
      sign = -sign;
      turn = 0.0;
    }
  }
  return changes;
}

}  // namespace hullopt::nurbs
