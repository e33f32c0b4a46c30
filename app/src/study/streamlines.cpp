#include "hullopt/study/streamlines.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>

namespace hullopt::study {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

// The field in index space: per k = 0 face, the contravariant components (dξ, dη) of the
// tangential vector on the face's two grid directions; faces off the wall or degenerate (polar
// wedges) carry none.
struct IndexField {
  int nfi = 0, nfj = 0;
  std::vector<Vector2d> c;
  std::vector<char> valid;
  double largest = 0;

  [[nodiscard]] bool face_valid(int i, int j) const {
    return i >= 0 && j >= 0 && i < nfi && j < nfj && valid[static_cast<std::size_t>(i + nfi * j)];
  }
  // Bilinear between the four face centres around (xi, eta), over the valid ones only.
  [[nodiscard]] std::optional<Vector2d> at(double xi, double eta) const {
    if (!face_valid(static_cast<int>(std::floor(xi)), static_cast<int>(std::floor(eta))))
      return std::nullopt;
    const double s = xi - 0.5, t = eta - 0.5;
    const int i0 = std::clamp(static_cast<int>(std::floor(s)), 0, std::max(0, nfi - 2));
    const int j0 = std::clamp(static_cast<int>(std::floor(t)), 0, std::max(0, nfj - 2));
    const double fs = std::clamp(s - i0, 0.0, 1.0), ft = std::clamp(t - j0, 0.0, 1.0);
    Vector2d sum = Vector2d::Zero();
    double weight = 0;
    for (int di = 0; di < 2; ++di)
      for (int dj = 0; dj < 2; ++dj) {
        const int i = std::min(i0 + di, nfi - 1), j = std::min(j0 + dj, nfj - 1);
        if (!face_valid(i, j)) continue;
        const double w = (di ? fs : 1 - fs) * (dj ? ft : 1 - ft);
        sum += w * c[static_cast<std::size_t>(i + nfi * j)];
        weight += w;
      }
    if (!(weight > 1e-12)) return std::nullopt;
    return sum / weight;
  }
};

IndexField index_field(const grid::StructuredGrid& g, std::span<const Vector3d> v) {
  IndexField f;
  f.nfi = g.ni - 1;
  f.nfj = g.nj - 1;
  const auto n = static_cast<std::size_t>(f.nfi) * static_cast<std::size_t>(f.nfj);
  if (v.size() != n)
    throw std::invalid_argument("limiting_streamlines: " + std::to_string(v.size()) +
                                " face vectors for " + std::to_string(n) + " wall faces");
  f.c.assign(n, Vector2d::Zero());
  f.valid.assign(n, 0);
  for (int j = 0; j < f.nfj; ++j)
    for (int i = 0; i < f.nfi; ++i) {
      if (g.tag(grid::Side::KMin, i, j) != grid::Boundary::Wall) continue;
      const Vector3d& p00 = g.point(i, j, 0);
      const Vector3d& p10 = g.point(i + 1, j, 0);
      const Vector3d& p11 = g.point(i + 1, j + 1, 0);
      const Vector3d& p01 = g.point(i, j + 1, 0);
      const Vector3d a = 0.5 * ((p10 - p00) + (p11 - p01));
      const Vector3d b = 0.5 * ((p01 - p00) + (p11 - p10));
      const double aa = a.dot(a), ab = a.dot(b), bb = b.dot(b);
      const double det = aa * bb - ab * ab;  // |a × b|²
      // A wedge next to a polar line has one direction of (nearly) zero length.
      if (!(det > 1e-12 * aa * bb) || !(det > 0)) continue;
      const auto k = static_cast<std::size_t>(i + f.nfi * j);
      const Vector3d& w = v[k];
      if (!w.allFinite()) continue;
      // Least squares: the tangential part of w as c₁ a + c₂ b (its normal part drops out).
      const double ra = a.dot(w), rb = b.dot(w);
      f.c[k] = Vector2d((bb * ra - ab * rb) / det, (aa * rb - ab * ra) / det);
      f.valid[k] = 1;
      f.largest = std::max(f.largest, f.c[k].norm());
    }
  return f;
}

}  // namespace

Vector3d wall_point(const grid::StructuredGrid& g, double xi, double eta) {
  const int i = std::clamp(static_cast<int>(std::floor(xi)), 0, g.ni - 2);
  const int j = std::clamp(static_cast<int>(std::floor(eta)), 0, g.nj - 2);
  const double s = xi - i, t = eta - j;
  return (1 - s) * (1 - t) * g.point(i, j, 0) + s * (1 - t) * g.point(i + 1, j, 0) +
         s * t * g.point(i + 1, j + 1, 0) + (1 - s) * t * g.point(i, j + 1, 0);
}

std::vector<std::vector<Vector3d>> limiting_streamlines(
    const grid::StructuredGrid& g, std::span<const Vector3d> face_vectors,
    std::span<const std::array<double, 2>> seeds, const StreamlineOptions& o) {
  if (g.ni < 2 || g.nj < 2 || g.nk < 1)
    throw std::invalid_argument("limiting_streamlines: the grid has no wall faces");
  if (!(o.step > 0) || o.max_steps < 1)
    throw std::invalid_argument("limiting_streamlines: step must be > 0 and max_steps >= 1");
  const IndexField f = index_field(g, face_vectors);
  const double slowest = o.min_relative_speed * f.largest;
  // The unit direction in index space, or none where the line must stop.
  auto direction = [&](const Vector2d& p) -> std::optional<Vector2d> {
    const auto c = f.at(p.x(), p.y());
    if (!c || !(c->norm() > slowest) || !(c->norm() > 0)) return std::nullopt;
    return *c / c->norm();
  };
  std::vector<std::vector<Vector3d>> lines;
  lines.reserve(seeds.size());
  for (const auto& seed : seeds) {
    std::vector<Vector3d> line;
    Vector2d p(seed[0], seed[1]);
    if (!f.face_valid(static_cast<int>(std::floor(p.x())), static_cast<int>(std::floor(p.y())))) {
      lines.push_back(std::move(line));
      continue;
    }
    line.push_back(wall_point(g, p.x(), p.y()));
    for (int n = 0; n < o.max_steps; ++n) {
      const auto d1 = direction(p);
      if (!d1) break;
      const auto d2 = direction(p + 0.5 * o.step * *d1);
      if (!d2 || d1->dot(*d2) < 0) break;  // the field reverses within a step: a separation line
      const Vector2d next = p + o.step * *d2;
      if (!f.face_valid(static_cast<int>(std::floor(next.x())),
                        static_cast<int>(std::floor(next.y()))))
        break;
      p = next;
      line.push_back(wall_point(g, p.x(), p.y()));
    }
    lines.push_back(std::move(line));
  }
  return lines;
}

}  // namespace hullopt::study
