// Quality metrics and the gate. The hull O-O grid (i aft, j port->starboard, k outward) is
// left-handed; every signed measure here is taken relative to the grid's own handedness.
#include "hullopt/grid/quality.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

namespace hullopt::grid {

namespace {

using V3 = Eigen::Vector3d;

// Raw (right-handed index space) volume of the cell from 24 tetrahedra.
double raw_volume(const StructuredGrid& g, int i, int j, int k) {
  auto P = [&](int a, int b, int c) -> const V3& { return g.point(i + a, j + b, k + c); };
  static constexpr int faces[6][4][3] = {
      {{0, 0, 0}, {0, 0, 1}, {0, 1, 1}, {0, 1, 0}}, {{1, 0, 0}, {1, 1, 0}, {1, 1, 1}, {1, 0, 1}},
      {{0, 0, 0}, {1, 0, 0}, {1, 0, 1}, {0, 0, 1}}, {{0, 1, 0}, {0, 1, 1}, {1, 1, 1}, {1, 1, 0}},
      {{0, 0, 0}, {0, 1, 0}, {1, 1, 0}, {1, 0, 0}}, {{0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}}};
  V3 cc = V3::Zero();
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b)
      for (int c = 0; c < 2; ++c) cc += P(a, b, c);
  cc /= 8.0;
  double vol = 0.0;
  for (const auto& f : faces) {
    V3 fc = V3::Zero();
    for (const auto& v : f) fc += P(v[0], v[1], v[2]);
    fc /= 4.0;
    for (int m = 0; m < 4; ++m) {
      const V3& p = P(f[m][0], f[m][1], f[m][2]);
      const V3& q = P(f[(m + 1) % 4][0], f[(m + 1) % 4][1], f[(m + 1) % 4][2]);
      vol += (p - cc).dot((q - cc).cross(fc - cc)) / 6.0;
    }
  }
  return vol;
}

}  // namespace

int handedness(const StructuredGrid& g) {
  double sum = 0.0;
  for (int k = 0; k + 1 < g.nk; k += std::max(1, g.nk / 8))
    for (int j = 0; j + 1 < g.nj; ++j)
      for (int i = 0; i + 1 < g.ni; ++i) sum += raw_volume(g, i, j, k);
  return sum < 0 ? -1 : 1;
}

namespace {

std::string where(const StructuredGrid& g, int i, int j, int k) {
  V3 c = V3::Zero();
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b)
      for (int d = 0; d < 2; ++d)
        c += g.point(std::min(i + a, g.ni - 1), std::min(j + b, g.nj - 1),
                     std::min(k + d, g.nk - 1));
  c /= 8.0;
  char buf[160];
  std::snprintf(buf, sizeof buf, "cell (i %d, j %d, k %d) near x/Lpp %.4f y %.4g z %.4g m", i, j, k,
                c.x() / g.lpp, c.y(), c.z());
  return buf;
}

}  // namespace

double cell_volume(const StructuredGrid& g, int i, int j, int k) {
  return raw_volume(g, i, j, k);
}

QualityReport assess_quality(const StructuredGrid& g, const QualityLimits& limits) {
  validate_layout(g);
  QualityReport r;
  r.cells = g.cell_count();
  const int hand = handedness(g);
  const double tiny = 1e-12 * std::max(1.0, g.lpp);
  r.min_jacobian = 1.0;
  r.min_volume = std::numeric_limits<double>::infinity();
  std::size_t reported_neg = 0;
  for (int k = 0; k + 1 < g.nk; ++k)
    for (int j = 0; j + 1 < g.nj; ++j)
      for (int i = 0; i + 1 < g.ni; ++i) {
        auto P = [&](int a, int b, int c) -> const V3& { return g.point(i + a, j + b, k + c); };
        double jmin = 1.0;
        bool polar = false;
        for (int a = 0; a < 2; ++a)
          for (int b = 0; b < 2; ++b)
            for (int c = 0; c < 2; ++c) {
              const V3 ei = P(1, b, c) - P(0, b, c), ej = P(a, 1, c) - P(a, 0, c),
                       ek = P(a, b, 1) - P(a, b, 0);
              const double li = ei.norm(), lj = ej.norm(), lk = ek.norm();
              if (li < tiny || lj < tiny || lk < tiny) {
                polar = true;
                continue;
              }
              jmin = std::min(jmin, hand * ei.dot(ej.cross(ek)) / (li * lj * lk));
            }
        const double vol = hand * raw_volume(g, i, j, k);
        if (polar) ++r.polar_cells;
        r.min_jacobian = std::min(r.min_jacobian, jmin);
        r.min_volume = std::min(r.min_volume, vol);
        if (jmin <= limits.min_jacobian || !(vol > 0)) {
          ++r.negative_cells;
          if (reported_neg++ < 5) {
            char buf[96];
            std::snprintf(buf, sizeof buf, ": scaled Jacobian %.3g, volume %.3g m3", jmin, vol);
            r.failures.push_back(where(g, i, j, k) + buf);
          }
        }
      }
  // Wall orthogonality and folded wall faces.
  double sum_angle = 0.0, sum_h = 0.0;
  std::size_t n_angle = 0, reported_fold = 0;
  for (int j = 0; j < g.nj; ++j)
    for (int i = 1; i + 1 < g.ni; ++i) {
      if (j + 1 < g.nj && g.tag(Side::KMin, i, j) != Boundary::Wall) continue;
      const V3 ti = g.point(i + 1, j, 0) - g.point(i - 1, j, 0);
      const V3 tj = g.point(i, std::min(j + 1, g.nj - 1), 0) - g.point(i, std::max(j - 1, 0), 0);
      V3 n = ti.cross(tj);
      const V3 ek = g.point(i, j, 1) - g.point(i, j, 0);
      if (n.norm() < tiny || ek.norm() < tiny) continue;
      const double c = std::clamp(hand * n.dot(ek) / (n.norm() * ek.norm()), -1.0, 1.0);
      const double angle = std::acos(std::abs(c)) * 180.0 / 3.14159265358979323846;
      r.max_wall_angle_deg = std::max(r.max_wall_angle_deg, angle);
      sum_angle += angle;
      sum_h += ek.norm();
      ++n_angle;
      if (c <= 0) {  // the first grid line leaves the wall into the hull: the surface grid folds
        ++r.folded_faces;
        if (reported_fold++ < 5)
          r.failures.push_back(where(g, i, j, 0) +
                               ": wall face folded (grid line enters the hull)");
      }
    }
  r.mean_wall_angle_deg = n_angle ? sum_angle / static_cast<double>(n_angle) : 0.0;
  r.first_cell_height = n_angle ? sum_h / static_cast<double>(n_angle) : 0.0;
  // Expansion ratios along the three families of grid lines.
  auto line_ratio = [&](const V3& a, const V3& b, const V3& c) {
    const double l1 = (b - a).norm(), l2 = (c - b).norm();
    if (l1 < tiny || l2 < tiny) return 1.0;
    return std::max(l1 / l2, l2 / l1);
  };
  auto note_ratio = [&](double ratio, int i, int j, int k, const char* dir) {
    if (ratio <= r.max_expansion_ratio) return;
    r.max_expansion_ratio = ratio;
    r.max_expansion_at = where(g, i, j, k) + " along " + dir;
  };
  for (int k = 0; k < g.nk; ++k)
    for (int j = 0; j < g.nj; ++j)
      for (int i = 0; i < g.ni; ++i) {
        const V3& p = g.point(i, j, k);
        if (i + 2 < g.ni)
          note_ratio(line_ratio(p, g.point(i + 1, j, k), g.point(i + 2, j, k)), i, j, k, "i");
        if (j + 2 < g.nj)
          note_ratio(line_ratio(p, g.point(i, j + 1, k), g.point(i, j + 2, k)), i, j, k, "j");
        if (k + 2 < g.nk)
          note_ratio(line_ratio(p, g.point(i, j, k + 1), g.point(i, j, k + 2)), i, j, k, "k");
      }
  if (r.max_wall_angle_deg > limits.max_wall_angle_deg) {
    char buf[128];
    std::snprintf(buf, sizeof buf, "max wall-normal angle %.2f deg exceeds %.2f deg",
                  r.max_wall_angle_deg, limits.max_wall_angle_deg);
    r.failures.emplace_back(buf);
  }
  if (r.max_expansion_ratio > limits.max_expansion_ratio) {
    char buf[128];
    std::snprintf(buf, sizeof buf, "max expansion ratio %.3f exceeds %.3f at ",
                  r.max_expansion_ratio, limits.max_expansion_ratio);
    r.failures.emplace_back(buf + r.max_expansion_at);
  }
  r.passed = r.negative_cells == 0 && r.folded_faces == 0 &&
             r.max_wall_angle_deg <= limits.max_wall_angle_deg &&
             r.max_expansion_ratio <= limits.max_expansion_ratio;
  return r;
}

void require_passed(const QualityReport& r) {
  if (r.passed) return;
  std::string msg = "grid fails the quality gate (" + std::to_string(r.negative_cells) +
                    " non-positive cells, " + std::to_string(r.folded_faces) +
                    " folded wall faces)";
  for (const auto& f : r.failures) msg += "\n  " + f;
  throw GridError(msg);
}

nlohmann::json to_json(const QualityReport& r) {
  return {{"cells", r.cells},
          {"min_jacobian", r.min_jacobian},
          {"min_volume", r.min_volume},
          {"max_wall_angle_deg", r.max_wall_angle_deg},
          {"mean_wall_angle_deg", r.mean_wall_angle_deg},
          {"max_expansion_ratio", r.max_expansion_ratio},
          {"max_expansion_at", r.max_expansion_at},
          {"first_cell_height", r.first_cell_height},
          {"negative_cells", r.negative_cells},
          {"folded_faces", r.folded_faces},
          {"polar_cells", r.polar_cells},
          {"propeller_disk_cells", r.propeller_disk_cells},
          {"passed", r.passed},
          {"failures", r.failures}};
}

}  // namespace hullopt::grid
