// Harmonic (Tutte) maps of a triangulated disk onto a convex domain, and a polar cap laid out by
// one (docs/grid.md, "Harmonic caps").

#include "cap_map.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include <Eigen/Sparse>
#include <Eigen/SparseLU>

namespace hullopt::grid::detail {

double signed_area(const Point2& a, const Point2& b, const Point2& c) {
  return 0.5 * ((b.x() - a.x()) * (c.y() - a.y()) - (c.x() - a.x()) * (b.y() - a.y()));
}

std::optional<std::vector<Point2>> mean_value_map(const DiskMesh& mesh) {
  const std::size_t n = mesh.vertices.size();
  if (mesh.fixed.size() != n) return std::nullopt;
  // Unknowns: the free vertices, numbered in order.
  std::vector<int> unknown(n, -1);
  int m = 0;
  for (std::size_t v = 0; v < n; ++v)
    if (!mesh.fixed[v]) unknown[v] = m++;
  std::vector<Point2> uv(n, Point2::Zero());
  for (std::size_t v = 0; v < n; ++v)
    if (mesh.fixed[v]) uv[v] = *mesh.fixed[v];
  if (m == 0) return uv;

  // w_ij, accumulated triangle by triangle: at vertex i of a triangle, tan(angle / 2) over the
  // lengths of its two edges from i. tan(a/2) = (1 - cos a) / sin a, from the edge vectors.
  std::vector<Eigen::Triplet<double>> entries;
  std::vector<double> diagonal(static_cast<std::size_t>(m), 0.0),
      uniform_diagonal(static_cast<std::size_t>(m), 0.0);
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(m, 2);
  for (const auto& t : mesh.triangles)
    for (int c = 0; c < 3; ++c) {
      const int i = t[static_cast<std::size_t>(c)], j = t[static_cast<std::size_t>((c + 1) % 3)],
                k = t[static_cast<std::size_t>((c + 2) % 3)];
      const int row = unknown[static_cast<std::size_t>(i)];
      if (row < 0) continue;
      const Point3 a = mesh.vertices[static_cast<std::size_t>(j)] -
                       mesh.vertices[static_cast<std::size_t>(i)],
                   b = mesh.vertices[static_cast<std::size_t>(k)] -
                       mesh.vertices[static_cast<std::size_t>(i)];
      const double la = a.norm(), lb = b.norm();
      if (!(la > 0) || !(lb > 0)) continue;  // a collapsed edge carries no weight
      const double cosine = std::clamp(a.dot(b) / (la * lb), -1.0, 1.0);
      const double sine = a.cross(b).norm() / (la * lb);
      // A flat triangle (sine 0, angle 0): tan(0) = 0; a straight angle would be infinite, and
      // is capped so that the vertex follows that edge's ends.
      const double half_tan = sine > 1e-12 ? (1.0 - cosine) / sine : (cosine > 0 ? 0.0 : 1e12);
      for (const auto& [other, len] : {std::pair{j, la}, std::pair{k, lb}}) {
        const double w = half_tan / len;
        diagonal[static_cast<std::size_t>(row)] += w;
        const int col = unknown[static_cast<std::size_t>(other)];
        if (col >= 0)
          entries.emplace_back(row, col, -w);
        else
          rhs.row(row) += w * uv[static_cast<std::size_t>(other)].transpose();
      }
    }
  // A vertex all of whose triangles are collapsed (points put on the hull at one spot) gets
  // uniform weights: still positive, so the map stays one-to-one.
  for (const auto& t : mesh.triangles)
    for (int c = 0; c < 3; ++c) {
      const int row = unknown[static_cast<std::size_t>(t[static_cast<std::size_t>(c)])];
      if (row < 0 || diagonal[static_cast<std::size_t>(row)] > 0) continue;
      for (int o :
           {t[static_cast<std::size_t>((c + 1) % 3)], t[static_cast<std::size_t>((c + 2) % 3)]}) {
        const int col = unknown[static_cast<std::size_t>(o)];
        if (col >= 0)
          entries.emplace_back(row, col, -1.0);
        else
          rhs.row(row) += uv[static_cast<std::size_t>(o)].transpose();
        uniform_diagonal[static_cast<std::size_t>(row)] += 1.0;
      }
    }
  for (int r = 0; r < m; ++r) {
    const double d = diagonal[static_cast<std::size_t>(r)] > 0
                         ? diagonal[static_cast<std::size_t>(r)]
                         : uniform_diagonal[static_cast<std::size_t>(r)];
    if (!(d > 0)) return std::nullopt;  // no neighbour at all
    entries.emplace_back(r, r, d);
  }
  Eigen::SparseMatrix<double> system(m, m);
  system.setFromTriplets(entries.begin(), entries.end());
  Eigen::SparseLU<Eigen::SparseMatrix<double>> lu;
  lu.compute(system);
  if (lu.info() != Eigen::Success) return std::nullopt;
  const Eigen::MatrixXd solution = lu.solve(rhs);
  if (lu.info() != Eigen::Success || !solution.allFinite()) return std::nullopt;
  for (std::size_t v = 0; v < n; ++v)
    if (const int u = unknown[v]; u >= 0) uv[v] = Point2(solution(u, 0), solution(u, 1));
  return uv;
}

std::optional<Location> locate(const std::vector<Point2>& uv,
                               const std::vector<std::array<int, 3>>& triangles, const Point2& p) {
  std::optional<Location> best;
  double best_min = -std::numeric_limits<double>::infinity();
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    const Point2 &a = uv[static_cast<std::size_t>(triangles[t][0])],
                 &b = uv[static_cast<std::size_t>(triangles[t][1])],
                 &c = uv[static_cast<std::size_t>(triangles[t][2])];
    const double area = signed_area(a, b, c);
    if (area == 0.0) continue;
    const std::array<double, 3> w{signed_area(p, b, c) / area, signed_area(a, p, c) / area,
                                  signed_area(a, b, p) / area};
    const double lo = std::min({w[0], w[1], w[2]});
    if (lo > best_min) {
      best_min = lo;
      best = Location{static_cast<int>(t), w};
      if (lo >= 0.0) break;  // inside (triangles of a one-to-one map do not overlap)
    }
  }
  return best;
}

std::optional<std::vector<HullProjector::Hit>> harmonic_cap_layout(const SurfaceGrid& g,
                                                                   const HullProjector& projector,
                                                                   bool bow, int subdivisions,
                                                                   CapRingSpacing spacing,
                                                                   double girth_blend) {
  const int nb = bow ? g.bow_cap : g.stern_cap, nh = g.nh, s = std::max(1, subdivisions);
  // Ring q of the cap (0 the pole), girth row h.
  auto at = [&](int q, int h) -> const Point3& { return g.at(bow ? q : g.ni - 1 - q, h); };
  if (nb < 2 || nh < 3) return std::nullopt;
  const int A = nb * s, B = (nh - 1) * s;  // refined rows (pole .. boundary) and half columns
  const int width = 2 * B + 1;             // columns -B (port waterline) .. B (starboard)
  // A keel point farther than this from the profile has none under it (1 % of the half girth
  // of the boundary station, about 1e-3 Lpp on KCS).
  double half_girth = 0.0;
  for (int h = 1; h < nh; ++h) half_girth += (at(nb, h) - at(nb, h - 1)).norm();
  const double keel_tol = 0.01 * half_girth;

  // Starboard refined points: the cap's own points, and between them bilinear points of each
  // quad put on the hull (the keel and waterline rows on their planes).
  std::vector<Point3> star(static_cast<std::size_t>((A + 1) * (B + 1)));
  std::vector<HullProjector::Hit> star_hit(star.size());
  auto sid = [&](int a, int b) { return static_cast<std::size_t>(a + (A + 1) * b); };
  for (int a = 0; a <= A; ++a)
    for (int b = 0; b <= B; ++b) {
      const std::size_t id = sid(a, b);
      if (a == 0) {
        star[id] = at(0, 0);
        continue;
      }
      const int q = std::min(a / s, nb - 1), h = std::min(b / s, nh - 2);
      const double fa = static_cast<double>(a - q * s) / s, fb = static_cast<double>(b - h * s) / s;
      const Point3 p = (1 - fa) * (1 - fb) * at(q, h) + fa * (1 - fb) * at(q + 1, h) +
                       (1 - fa) * fb * at(q, h + 1) + fa * fb * at(q + 1, h + 1);
      const double reach = 0.5 * std::max((at(q + 1, h + 1) - at(q, h)).norm(),
                                          (at(q + 1, h) - at(q, h + 1)).norm());
      HullProjector::Hit hit = b == 0   ? projector.project_constrained(p, true, false)
                               : b == B ? projector.project_constrained(p, false, true)
                                        : projector.project(p);
      if ((hit.point - p).norm() <= reach) {
        if (b == 0) hit.point.y() = 0.0;
        if (b == B) hit.point.z() = 0.0;
        star[id] = hit.point;
        star_hit[id] = hit;
      } else {
        star[id] = p;  // only shapes the weights; the grid's own points are put on the hull below
      }
    }

  // Both sides: vertex 0 the pole, then row by row (a = 1 .. A), columns -B .. B.
  DiskMesh mesh;
  auto vid = [&](int a, int c) { return a == 0 ? 0 : 1 + (a - 1) * width + (c + B); };
  mesh.vertices.resize(static_cast<std::size_t>(1 + A * width));
  mesh.fixed.resize(mesh.vertices.size());
  mesh.vertices[0] = star[sid(0, 0)];
  for (int a = 1; a <= A; ++a)
    for (int c = -B; c <= B; ++c) {
      Point3 p = star[sid(a, std::abs(c))];
      if (c < 0) p.y() = -p.y();
      mesh.vertices[static_cast<std::size_t>(vid(a, c))] = p;
    }
  auto vertex = [&](int a, int c) -> const Point3& {
    return mesh.vertices[static_cast<std::size_t>(vid(a, c))];
  };
  for (int c = -B; c < B; ++c) mesh.triangles.push_back({0, vid(1, c), vid(1, c + 1)});
  for (int a = 1; a < A; ++a)
    for (int c = -B; c < B; ++c) {
      const int v00 = vid(a, c), v10 = vid(a + 1, c), v11 = vid(a + 1, c + 1), v01 = vid(a, c + 1);
      if ((vertex(a, c) - vertex(a + 1, c + 1)).norm() <=
          (vertex(a + 1, c) - vertex(a, c + 1)).norm()) {
        mesh.triangles.push_back({v00, v10, v11});
        mesh.triangles.push_back({v00, v11, v01});
      } else {
        mesh.triangles.push_back({v00, v10, v01});
        mesh.triangles.push_back({v10, v11, v01});
      }
    }
  // Boundary: the pole at the centre, the waterlines on the diameter, the station on the arc.
  mesh.fixed[0] = Point2::Zero();
  std::vector<double> wl(static_cast<std::size_t>(A + 1), 0.0);
  for (int a = 1; a <= A; ++a)
    wl[static_cast<std::size_t>(a)] =
        wl[static_cast<std::size_t>(a - 1)] + (star[sid(a, B)] - star[sid(a - 1, B)]).norm();
  std::vector<double> girth(static_cast<std::size_t>(width), 0.0);
  for (int c = -B + 1; c <= B; ++c)
    girth[static_cast<std::size_t>(c + B)] =
        girth[static_cast<std::size_t>(c + B - 1)] + (vertex(A, c) - vertex(A, c - 1)).norm();
  if (!(wl.back() > 0) || !(girth.back() > 0)) return std::nullopt;
  for (int a = 1; a <= A; ++a) {
    const double rho = wl[static_cast<std::size_t>(a)] / wl.back();
    mesh.fixed[static_cast<std::size_t>(vid(a, B))] = Point2(rho, 0.0);
    mesh.fixed[static_cast<std::size_t>(vid(a, -B))] = Point2(-rho, 0.0);
  }
  for (int c = -B + 1; c < B; ++c) {
    // Symmetric girth fractions (both sides measured from the keel), so the keel maps to x = 0.
    const double half = 0.5 * girth.back();
    const double from_keel = girth[static_cast<std::size_t>(c + B)] - half;
    const double t = 0.5 + 0.5 * from_keel / half;  // 0 at port, 1 at starboard
    const double theta = std::numbers::pi * (1.0 - t);
    mesh.fixed[static_cast<std::size_t>(vid(A, c))] = Point2(std::cos(theta), std::sin(theta));
  }
  const auto uv = mean_value_map(mesh);
  if (!uv) return std::nullopt;
  // One-to-one: every triangle keeps the orientation of the index grid's (the sign of the
  // largest); triangles collapsed in 3D (hull points put at one spot) map to round-off areas of
  // either sign and are let be.
  double total_area = 0.0, largest = 0.0;
  std::vector<double> areas;
  for (const auto& t : mesh.triangles) {
    areas.push_back(signed_area((*uv)[static_cast<std::size_t>(t[0])],
                                (*uv)[static_cast<std::size_t>(t[1])],
                                (*uv)[static_cast<std::size_t>(t[2])]));
    total_area += std::abs(areas.back());
    if (std::abs(areas.back()) > std::abs(largest)) largest = areas.back();
  }
  const double round_off = 1e-12 * total_area;
  for (double area : areas)
    if (area * (largest > 0 ? 1.0 : -1.0) < -round_off) return std::nullopt;

  // The 3D point (on the mesh) at a point of the half-disk.
  auto on_mesh = [&](const Point2& p, int* nearest = nullptr) -> std::optional<Point3> {
    const auto loc = locate(*uv, mesh.triangles, p);
    if (!loc || std::min({loc->weights[0], loc->weights[1], loc->weights[2]}) < -1e-6)
      return std::nullopt;
    Point3 x = Point3::Zero();
    int arg = 0;
    for (int c = 0; c < 3; ++c) {
      const auto v = static_cast<std::size_t>(
          mesh.triangles[static_cast<std::size_t>(loc->triangle)][static_cast<std::size_t>(c)]);
      x += loc->weights[static_cast<std::size_t>(c)] * mesh.vertices[v];
      if (loc->weights[static_cast<std::size_t>(c)] > loc->weights[static_cast<std::size_t>(arg)])
        arg = c;
    }
    if (nearest)
      *nearest =
          mesh.triangles[static_cast<std::size_t>(loc->triangle)][static_cast<std::size_t>(arg)];
    return x;
  };
  // Girth rows: radii through the boundary station's points.
  std::vector<double> theta(static_cast<std::size_t>(nh));
  for (int h = 0; h < nh; ++h) {
    const Point2 e = (*uv)[static_cast<std::size_t>(vid(A, h * s))];
    theta[static_cast<std::size_t>(h)] = h == 0        ? 0.5 * std::numbers::pi
                                         : h == nh - 1 ? 0.0
                                                       : std::atan2(e.y(), e.x());
  }
  // Rings: 3D arc length from the pole along each row as a function of the radius.
  constexpr int samples = 400;
  std::vector<double> target(samples + 1, 0.0);
  for (int h = 0; h < nh; ++h) {
    const double th = theta[static_cast<std::size_t>(h)];
    std::vector<double> arc(samples + 1, 0.0);
    Point3 prev = mesh.vertices[0];
    for (int k = 1; k <= samples; ++k) {
      const double r = static_cast<double>(k) / samples;
      const auto x = on_mesh(Point2(r * std::cos(th), r * std::sin(th)));
      if (!x) return std::nullopt;
      arc[static_cast<std::size_t>(k)] = arc[static_cast<std::size_t>(k - 1)] + (*x - prev).norm();
      prev = *x;
    }
    if (!(arc.back() > 0)) return std::nullopt;
    const double scale = spacing == CapRingSpacing::MeanArcLength ? 1.0 : 1.0 / arc.back();
    for (int k = 0; k <= samples; ++k)
      target[static_cast<std::size_t>(k)] += arc[static_cast<std::size_t>(k)] * scale;
  }
  for (double& t : target) t /= target.back();
  std::vector<double> radius(static_cast<std::size_t>(nb + 1), 1.0);
  radius[0] = 0.0;
  for (int q = 1; q < nb; ++q) {
    const double want = static_cast<double>(q) / nb;
    int k = 1;
    while (k < samples && target[static_cast<std::size_t>(k)] < want) ++k;
    const double lo = target[static_cast<std::size_t>(k - 1)],
                 hi = target[static_cast<std::size_t>(k)];
    const double f = hi > lo ? (want - lo) / (hi - lo) : 0.0;
    radius[static_cast<std::size_t>(q)] = (k - 1 + f) / samples;
  }

  // Girth points of each ring: at the radii through the boundary station's points (blend 0), or
  // at the boundary station's girth fractions of the ring's own 3D length (blend 1), or between.
  // The radii alone crowd the girth next to the pole, where the map stretches unevenly round it
  // (KCS medium's ring 1: girth edges 0.003 m beside 0.013 m at the stem). The angles stay
  // monotone along each ring, so the quads stay valid in the disk.
  std::vector<double> keel_fraction(static_cast<std::size_t>(nh));
  for (int h = 0; h < nh; ++h)
    keel_fraction[static_cast<std::size_t>(h)] =
        (girth[static_cast<std::size_t>(h * s + B)] - 0.5 * girth.back()) / (0.5 * girth.back());
  std::vector<double> angle(static_cast<std::size_t>(nb * nh));  // angle[q + nb h]
  for (int q = 1; q < nb; ++q) {
    const double r = radius[static_cast<std::size_t>(q)];
    constexpr int steps = 200;
    std::vector<double> arc(steps + 1, 0.0), th(steps + 1);
    Point3 prev = Point3::Zero();
    for (int k = 0; k <= steps; ++k) {
      const double t = 0.5 * std::numbers::pi * (1.0 - static_cast<double>(k) / steps);
      th[static_cast<std::size_t>(k)] = t;
      const auto x = on_mesh(Point2(r * std::cos(t), r * std::sin(t)));
      if (!x) return std::nullopt;
      if (k > 0)
        arc[static_cast<std::size_t>(k)] =
            arc[static_cast<std::size_t>(k - 1)] + (*x - prev).norm();
      prev = *x;
    }
    for (int h = 0; h < nh; ++h) {
      const double radial = theta[static_cast<std::size_t>(h)];
      double even = radial;
      if (h > 0 && h < nh - 1 && arc.back() > 0) {
        const double want = keel_fraction[static_cast<std::size_t>(h)] * arc.back();
        int k = 1;
        while (k < steps && arc[static_cast<std::size_t>(k)] < want) ++k;
        const double lo = arc[static_cast<std::size_t>(k - 1)],
                     hi = arc[static_cast<std::size_t>(k)];
        const double f = hi > lo ? std::clamp((want - lo) / (hi - lo), 0.0, 1.0) : 0.0;
        even = th[static_cast<std::size_t>(k - 1)] +
               f * (th[static_cast<std::size_t>(k)] - th[static_cast<std::size_t>(k - 1)]);
      }
      angle[static_cast<std::size_t>(q + nb * h)] = radial + girth_blend * (even - radial);
    }
  }

  // The new points, put on the hull from the mesh.
  std::vector<HullProjector::Hit> out(static_cast<std::size_t>((nb - 1) * nh));
  for (int q = 1; q < nb; ++q)
    for (int h = 0; h < nh; ++h) {
      const double r = radius[static_cast<std::size_t>(q)],
                   th = angle[static_cast<std::size_t>(q + nb * h)];
      int nearest = -1;
      const auto x = on_mesh(Point2(r * std::cos(th), r * std::sin(th)), &nearest);
      if (!x) return std::nullopt;
      // The reach allowed: the cap's local spacing (a point that lands farther has jumped).
      const int a = nearest <= 0 ? 0 : 1 + (nearest - 1) / width;
      const int c = nearest <= 0 ? 0 : (nearest - 1) % width - B;
      const double reach =
          2.0 * (at(std::min(q + 1, nb), h) - at(std::max(q - 1, 0), h)).norm() + 1e-9;
      std::optional<HullProjector::Hit> hit;
      if (h == 0) {
        hit = projector.project_constrained(*x, true, false);
        hit->point.y() = 0.0;
        if ((hit->point - *x).norm() > keel_tol) {
          // No profile there (a flat keel whose plate is missing from the trimmed faces, as the
          // x-sections' keel points): the mesh point itself, on the centreplane.
          hit = projector.project(*x);
          hit->point = Point3(x->x(), 0.0, x->z());
        }
      } else if (h == nh - 1) {
        hit = projector.project_constrained(*x, false, true);
        hit->point.z() = 0.0;
      } else {
        if (c > 0 && a > 0 && star_hit[sid(a, c)].patch >= 0)
          hit = projector.project_local(*x, star_hit[sid(a, c)]);
        if (!hit || (hit->point - *x).norm() > reach) hit = projector.project(*x);
      }
      if ((hit->point - *x).norm() > reach) return std::nullopt;
      out[static_cast<std::size_t>((q - 1) + (nb - 1) * h)] = *hit;
    }
  return out;
}

}  // namespace hullopt::grid::detail
