// Quality metrics and the gate. The hull O-O grid (i aft, j port->starboard, k outward) is
// left-handed; every signed measure here is taken relative to the grid's own handedness.
#include "hullopt/grid/quality.hpp"

#include "face_geometry.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <numbers>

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

// ---- Finite-volume (polyhedral) geometry as OpenFOAM computes it -------------------------------

namespace detail {

double merge_tolerance(const StructuredGrid& g) {
  V3 lo = g.points.front(), hi = g.points.front();
  for (const auto& p : g.points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  return 1e-9 * std::max((hi - lo).norm(), 1e-300);
}

namespace {

// Face centre and area vector from the triangle fan about the point average (OpenFOAM's
// face centre: area-weighted triangle centroids); flatness = |area| / sum of triangle areas.
FaceGeo face_geo(const std::array<V3, 4>& c, double tol) {
  std::array<V3, 4> p;
  int n = 0;
  for (const auto& q : c)
    if (n == 0 || (q - p[static_cast<std::size_t>(n - 1)]).norm() > tol)
      p[static_cast<std::size_t>(n++)] = q;
  while (n > 1 && (p[0] - p[static_cast<std::size_t>(n - 1)]).norm() <= tol) --n;
  FaceGeo f;
  if (n < 3) return f;
  if (n == 4 && ((p[0] - p[2]).norm() <= tol || (p[1] - p[3]).norm() <= tol)) return f;
  V3 m = V3::Zero();
  for (int a = 0; a < n; ++a) m += p[static_cast<std::size_t>(a)];
  m /= n;
  V3 sum_n = V3::Zero(), sum_ac = V3::Zero();
  double sum_a = 0.0;
  std::array<V3, 4> tri;
  for (int a = 0; a < n; ++a) {
    const V3& p0 = p[static_cast<std::size_t>(a)];
    const V3& p1 = p[static_cast<std::size_t>((a + 1) % n)];
    tri[static_cast<std::size_t>(a)] = (p1 - p0).cross(m - p0);
    const double ta = tri[static_cast<std::size_t>(a)].norm();
    sum_n += tri[static_cast<std::size_t>(a)];
    sum_a += ta;
    sum_ac += ta * (p0 + p1 + m);
  }
  if (!(sum_a > 0)) return f;
  f.real = true;
  f.centre = sum_ac / (3.0 * sum_a);
  f.area = 0.5 * sum_n;
  f.flatness = sum_n.norm() / sum_a;
  const double sn = sum_n.norm();
  for (int a = 0; a < n; ++a) {
    const double tn = tri[static_cast<std::size_t>(a)].norm();
    if (tn < 1e-12 * sum_a || !(sn > 0)) continue;
    const double cs =
        std::clamp(tri[static_cast<std::size_t>(a)].dot(sum_n) / (tn * sn), -1.0, 1.0);
    f.warp_deg = std::max(f.warp_deg, std::acos(cs) * 180.0 / std::numbers::pi);
    f.warp_cos = std::min(f.warp_cos, cs);
  }
  return f;
}

}  // namespace

FaceGeo index_face(const StructuredGrid& g, int d, int i, int j, int k, double tol) {
  auto P = [&](int a, int b, int c) { return g.point(i + a, j + b, k + c); };
  switch (d) {
    case 0:
      return face_geo({P(0, 0, 0), P(0, 1, 0), P(0, 1, 1), P(0, 0, 1)}, tol);
    case 1:
      return face_geo({P(0, 0, 0), P(0, 0, 1), P(1, 0, 1), P(1, 0, 0)}, tol);
    default:
      return face_geo({P(0, 0, 0), P(1, 0, 0), P(1, 1, 0), P(0, 1, 0)}, tol);
  }
}

std::size_t folded_face_cells(const StructuredGrid& g, double max_warp_deg,
                              std::vector<char>& cells) {
  const double tol = merge_tolerance(g);
  const int ci = g.ni - 1, cj = g.nj - 1, ck = g.nk - 1;
  cells.assign(g.cell_count(), 0);
  auto mark = [&](int i, int j, int k) {
    cells[static_cast<std::size_t>(i) +
          static_cast<std::size_t>(ci) *
              (static_cast<std::size_t>(j) +
               static_cast<std::size_t>(cj) * static_cast<std::size_t>(k))] = 1;
  };
  std::size_t n = 0;
  for (int d = 0; d < 3; ++d) {
    const int n0 = d == 0 ? g.ni : ci, n1 = d == 1 ? g.nj : cj, n2 = d == 2 ? g.nk : ck;
    for (int k = 0; k < n2; ++k)
      for (int j = 0; j < n1; ++j)
        for (int i = 0; i < n0; ++i) {
          const FaceGeo f = index_face(g, d, i, j, k, tol);
          if (!f.real || f.warp_deg < max_warp_deg) continue;
          ++n;
          const int m = d == 0 ? i : d == 1 ? j : k, mmax = d == 0 ? ci : d == 1 ? cj : ck;
          if (m > 0) mark(i - (d == 0), j - (d == 1), k - (d == 2));
          if (m < mmax) mark(i, j, k);
        }
  }
  return n;
}

}  // namespace detail

namespace {

using detail::FaceGeo;
using detail::index_face;
using detail::merge_tolerance;

struct CellGeo {
  V3 centre = V3::Zero();
  double volume = 0.0;
  std::array<FaceGeo, 6> faces;  // IMin, IMax, JMin, JMax, KMin, KMax; area outward
};

// OpenFOAM's cell centre: the face-centre average as estimate, then the volume-weighted centroid
// of the face pyramids on it.
CellGeo cell_geo(const StructuredGrid& g, int i, int j, int k, int hand, double tol) {
  CellGeo c;
  for (int d = 0; d < 3; ++d)
    for (int side = 0; side < 2; ++side) {
      FaceGeo f = index_face(g, d, i + (d == 0 ? side : 0), j + (d == 1 ? side : 0),
                             k + (d == 2 ? side : 0), tol);
      f.area *= side == 0 ? -hand : hand;
      c.faces[static_cast<std::size_t>(2 * d + side)] = f;
    }
  V3 est = V3::Zero();
  int n = 0;
  for (const auto& f : c.faces)
    if (f.real) est += f.centre, ++n;
  est /= std::max(n, 1);
  V3 sum = V3::Zero();
  double vol3 = 0.0;
  for (const auto& f : c.faces) {
    if (!f.real) continue;
    const double pyr3 = f.area.dot(f.centre - est);
    sum += pyr3 * (0.75 * f.centre + 0.25 * est);
    vol3 += pyr3;
  }
  c.centre = std::abs(vol3) > 1e-300 ? V3(sum / vol3) : est;
  c.volume = vol3 / 3.0;
  return c;
}

double pyramid(const FaceGeo& f, const V3& cell_centre) {
  return f.real ? f.area.dot(f.centre - cell_centre) / 3.0 : 0.0;
}

}  // namespace

std::array<double, 6> face_pyramids(const StructuredGrid& g, int i, int j, int k) {
  validate_layout(g);
  if (i < 0 || j < 0 || k < 0 || i + 1 >= g.ni || j + 1 >= g.nj || k + 1 >= g.nk)
    throw GridError("face_pyramids: cell index out of range");
  const CellGeo c = cell_geo(g, i, j, k, handedness(g), merge_tolerance(g));
  std::array<double, 6> out{};
  for (std::size_t f = 0; f < 6; ++f) out[f] = pyramid(c.faces[f], c.centre);
  return out;
}

std::vector<char> pyramid_valid_cells(const StructuredGrid& g) {
  validate_layout(g);
  const int hand = handedness(g);
  const double tol = merge_tolerance(g);
  std::vector<char> ok(g.cell_count(), 1);
  std::size_t n = 0;
  for (int k = 0; k + 1 < g.nk; ++k)
    for (int j = 0; j + 1 < g.nj; ++j)
      for (int i = 0; i + 1 < g.ni; ++i, ++n) {
        const CellGeo c = cell_geo(g, i, j, k, hand, tol);
        for (const auto& f : c.faces)
          if (f.real && !(pyramid(f, c.centre) > 0)) ok[n] = 0;
      }
  return ok;
}

double cell_volume(const StructuredGrid& g, int i, int j, int k) {
  return raw_volume(g, i, j, k);
}

namespace {

struct CornerCheck {
  double jmin = 1.0;    // min scaled corner Jacobian (degenerate polar corners skipped)
  double volume = 0.0;  // geometric 24-tetrahedron volume
  bool polar = false;
};

CornerCheck corner_check(const StructuredGrid& g, int i, int j, int k, int hand, double tiny) {
  auto P = [&](int a, int b, int c) -> const V3& { return g.point(i + a, j + b, k + c); };
  CornerCheck r;
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b)
      for (int c = 0; c < 2; ++c) {
        const V3 ei = P(1, b, c) - P(0, b, c), ej = P(a, 1, c) - P(a, 0, c),
                 ek = P(a, b, 1) - P(a, b, 0);
        const double li = ei.norm(), lj = ej.norm(), lk = ek.norm();
        if (li < tiny || lj < tiny || lk < tiny) {
          r.polar = true;
          continue;
        }
        r.jmin = std::min(r.jmin, hand * ei.dot(ej.cross(ek)) / (li * lj * lk));
      }
  r.volume = hand * raw_volume(g, i, j, k);
  return r;
}

}  // namespace

std::vector<char> positive_cells(const StructuredGrid& g, double min_jacobian) {
  validate_layout(g);
  const int hand = handedness(g);
  const double tiny = 1e-12 * std::max(1.0, g.lpp);
  std::vector<char> ok(g.cell_count(), 1);
  std::size_t n = 0;
  for (int k = 0; k + 1 < g.nk; ++k)
    for (int j = 0; j + 1 < g.nj; ++j)
      for (int i = 0; i + 1 < g.ni; ++i, ++n) {
        const CornerCheck c = corner_check(g, i, j, k, hand, tiny);
        if (c.jmin <= min_jacobian || !(c.volume > 0)) ok[n] = 0;
      }
  return ok;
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
        const CornerCheck cc = corner_check(g, i, j, k, hand, tiny);
        const double jmin = cc.jmin, vol = cc.volume;
        const bool polar = cc.polar;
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
  // Finite-volume validity (checkMesh's face pyramids, non-orthogonality, flatness): cell centres
  // first, then every face once with the cells on both sides.
  {
    const double tol = merge_tolerance(g);
    const int ci = g.ni - 1, cj = g.nj - 1, ck = g.nk - 1;
    auto cid = [&](int i, int j, int k) {
      return static_cast<std::size_t>(i) +
             static_cast<std::size_t>(ci) *
                 (static_cast<std::size_t>(j) +
                  static_cast<std::size_t>(cj) * static_cast<std::size_t>(k));
    };
    std::vector<V3> centre(r.cells);
    std::vector<double> volume(r.cells);
    for (int k = 0; k < ck; ++k)
      for (int j = 0; j < cj; ++j)
        for (int i = 0; i < ci; ++i) {
          const CellGeo c = cell_geo(g, i, j, k, hand, tol);
          centre[cid(i, j, k)] = c.centre;
          volume[cid(i, j, k)] = c.volume;
        }
    static constexpr const char* side_name[3][2] = {
        {"IMin", "IMax"}, {"JMin", "JMax"}, {"KMin", "KMax"}};
    double sum_no = 0.0;
    std::size_t n_no = 0, reported_pyr = 0;
    std::vector<std::string> warped_failures;
    r.min_pyramid_ratio = std::numeric_limits<double>::infinity();
    const double to_deg = 180.0 / std::numbers::pi;
    for (int d = 0; d < 3; ++d) {
      const int n0 = d == 0 ? g.ni : ci, n1 = d == 1 ? g.nj : cj, n2 = d == 2 ? g.nk : ck;
      for (int k = 0; k < n2; ++k)
        for (int j = 0; j < n1; ++j)
          for (int i = 0; i < n0; ++i) {
            FaceGeo f = index_face(g, d, i, j, k, tol);
            if (!f.real) continue;
            f.area *= hand;  // now toward increasing index d, geometrically
            r.min_face_flatness = std::min(r.min_face_flatness, f.flatness);
            const int m = d == 0 ? i : d == 1 ? j : k, mmax = d == 0 ? ci : d == 1 ? cj : ck;
            const int li = i - (d == 0), lj = j - (d == 1), lk = k - (d == 2);
            if (f.warp_deg > r.max_face_warp_deg || f.warp_deg >= limits.max_face_warp_deg) {
              // Named by the cell on its upper side, or the lower one at the grid's last face.
              const bool last = m == mmax;
              const std::string at = (last ? where(g, li, lj, lk) : where(g, i, j, k)) + " face " +
                                     side_name[d][last ? 1 : 0];
              if (f.warp_deg > r.max_face_warp_deg) {
                r.max_face_warp_deg = f.warp_deg;
                r.max_face_warp_at = at;
              }
              if (f.warp_deg >= limits.max_face_warp_deg && r.warped_faces++ < 5) {
                char buf[96];
                std::snprintf(buf, sizeof buf, ": folded over itself (warp %.1f deg, limit %.0f)",
                              f.warp_deg, limits.max_face_warp_deg);
                warped_failures.push_back(at + buf);
              }
            }
            bool bad = false;
            double worst = std::numeric_limits<double>::infinity();
            int worst_side = 0;
            if (m > 0) {  // lower cell: the face is its max side, area outward
              const double v = pyramid(f, centre[cid(li, lj, lk)]);
              const double ratio = v / std::max(std::abs(volume[cid(li, lj, lk)]), 1e-300);
              r.min_pyramid_ratio = std::min(r.min_pyramid_ratio, ratio);
              if (!(v > 0)) bad = true, worst = v, worst_side = 1;
            }
            if (m < mmax) {  // upper cell: the face is its min side
              const double v = -pyramid(f, centre[cid(i, j, k)]);
              const double ratio = v / std::max(std::abs(volume[cid(i, j, k)]), 1e-300);
              r.min_pyramid_ratio = std::min(r.min_pyramid_ratio, ratio);
              if (!(v > 0) && v < worst) bad = true, worst = v, worst_side = 0;
            }
            if (m > 0 && m < mmax) {
              const V3 dc = centre[cid(i, j, k)] - centre[cid(li, lj, lk)];
              const double den = f.area.norm() * dc.norm();
              if (den > 0) {
                const double ang = std::acos(std::clamp(f.area.dot(dc) / den, -1.0, 1.0)) * to_deg;
                r.max_non_orthogonality_deg = std::max(r.max_non_orthogonality_deg, ang);
                if (ang > 70.0) ++r.severe_non_orthogonal_faces;
                sum_no += std::clamp(f.area.dot(dc) / den, -1.0, 1.0);
                ++n_no;
                if (ang >= limits.max_non_orthogonality_deg) bad = true;
              }
            }
            if (!bad) continue;
            ++r.negative_pyramids;
            if (reported_pyr++ < 5) {
              const int wi = worst_side == 1 ? li : i, wj = worst_side == 1 ? lj : j,
                        wk = worst_side == 1 ? lk : k;
              char buf[160];
              if (std::isfinite(worst))
                std::snprintf(buf, sizeof buf,
                              ": face %s pyramid volume %.3g m3 (the cell centre lies outside the "
                              "face)",
                              side_name[d][worst_side], worst);
              else
                std::snprintf(buf, sizeof buf,
                              ": face %s non-orthogonality at or above %.0f deg (cell centres on "
                              "the wrong sides)",
                              side_name[d][worst_side], limits.max_non_orthogonality_deg);
              r.fv_failures.push_back(where(g, wi, wj, wk) + buf);
            }
          }
    }
    if (limits.face_pyramids_in_gate)
      r.failures.insert(r.failures.end(), r.fv_failures.begin(), r.fv_failures.end());
    r.failures.insert(r.failures.end(), warped_failures.begin(), warped_failures.end());
    if (!std::isfinite(r.min_pyramid_ratio)) r.min_pyramid_ratio = 0.0;
    r.mean_non_orthogonality_deg =
        n_no ? std::acos(std::clamp(sum_no / static_cast<double>(n_no), -1.0, 1.0)) * to_deg : 0.0;
  }
  // Wall orthogonality and folded wall faces. A wall point on a symmetry row in the waterplane
  // z = 0 (the double-body plane of the hull grid) must keep its grid line in that plane, so
  // where the hull meets the waterplane obliquely the line cannot follow the wall normal: there
  // the gated angle is measured against the normal projected into z = 0 (the closest a line in
  // the plane can come), the raw angle to the wall normal itself is reported as well.
  double sum_angle = 0.0, sum_raw = 0.0, sum_h = 0.0;
  std::size_t n_angle = 0, reported_fold = 0;
  const double to_deg = 180.0 / std::numbers::pi;
  for (int j = 0; j < g.nj; ++j)
    for (int i = 1; i + 1 < g.ni; ++i) {
      if (j + 1 < g.nj && g.tag(Side::KMin, i, j) != Boundary::Wall) continue;
      const V3 ti = g.point(i + 1, j, 0) - g.point(i - 1, j, 0);
      const V3 tj = g.point(i, std::min(j + 1, g.nj - 1), 0) - g.point(i, std::max(j - 1, 0), 0);
      V3 n = ti.cross(tj);
      const V3 ek = g.point(i, j, 1) - g.point(i, j, 0);
      if (n.norm() < tiny || ek.norm() < tiny) continue;
      const double c = std::clamp(hand * n.dot(ek) / (n.norm() * ek.norm()), -1.0, 1.0);
      const double raw = std::acos(std::abs(c)) * to_deg;
      double angle = raw;
      const bool sym_row = (j == 0 && g.tag(Side::JMin, i, 0) == Boundary::Symmetry) ||
                           (j == g.nj - 1 && g.tag(Side::JMax, i, 0) == Boundary::Symmetry);
      if (sym_row && std::abs(g.point(i, j, 0).z()) <= tiny) {
        const V3 np(n.x(), n.y(), 0.0);
        if (np.norm() > tiny)
          angle = std::acos(std::min(1.0, std::abs(np.dot(ek)) / (np.norm() * ek.norm()))) * to_deg;
      }
      r.max_wall_angle_deg = std::max(r.max_wall_angle_deg, angle);
      r.max_wall_angle_raw_deg = std::max(r.max_wall_angle_raw_deg, raw);
      sum_angle += angle;
      sum_raw += raw;
      sum_h += ek.norm();
      ++n_angle;
      if (c <= 0) {  // the first grid line leaves the wall into the hull: the surface grid folds
        ++r.folded_faces;
        if (reported_fold++ < 5)
          r.failures.push_back(where(g, i, j, 0) +
                               ": wall face folded (grid line enters the hull)");
      }
    }
  r.mean_wall_angle_raw_deg = n_angle ? sum_raw / static_cast<double>(n_angle) : 0.0;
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
  r.fv_passed = r.negative_pyramids == 0;
  r.passed = r.negative_cells == 0 && r.folded_faces == 0 && r.warped_faces == 0 &&
             (r.fv_passed || !limits.face_pyramids_in_gate) &&
             r.max_wall_angle_deg <= limits.max_wall_angle_deg &&
             r.max_expansion_ratio <= limits.max_expansion_ratio;
  return r;
}

void require_passed(const QualityReport& r) {
  if (r.passed) return;
  std::string msg = "grid fails the quality gate (" + std::to_string(r.negative_cells) +
                    " non-positive cells, " + std::to_string(r.folded_faces) +
                    " folded wall faces, " + std::to_string(r.negative_pyramids) +
                    " faces with a non-positive pyramid, " + std::to_string(r.warped_faces) +
                    " faces folded over themselves)";
  for (const auto& f : r.failures) msg += "\n  " + f;
  throw GridError(msg);
}

nlohmann::json to_json(const QualityReport& r) {
  return {{"cells", r.cells},
          {"min_jacobian", r.min_jacobian},
          {"min_volume", r.min_volume},
          {"max_wall_angle_deg", r.max_wall_angle_deg},
          {"mean_wall_angle_deg", r.mean_wall_angle_deg},
          {"max_wall_angle_raw_deg", r.max_wall_angle_raw_deg},
          {"mean_wall_angle_raw_deg", r.mean_wall_angle_raw_deg},
          {"max_expansion_ratio", r.max_expansion_ratio},
          {"max_expansion_at", r.max_expansion_at},
          {"first_cell_height", r.first_cell_height},
          {"negative_cells", r.negative_cells},
          {"folded_faces", r.folded_faces},
          {"polar_cells", r.polar_cells},
          {"propeller_disk_cells", r.propeller_disk_cells},
          {"max_first_layer_factor", r.max_first_layer_factor},
          {"thickened_wall_points", r.thickened_wall_points},
          {"negative_pyramids", r.negative_pyramids},
          {"min_pyramid_ratio", r.min_pyramid_ratio},
          {"max_non_orthogonality_deg", r.max_non_orthogonality_deg},
          {"mean_non_orthogonality_deg", r.mean_non_orthogonality_deg},
          {"severe_non_orthogonal_faces", r.severe_non_orthogonal_faces},
          {"min_face_flatness", r.min_face_flatness},
          {"max_face_warp_deg", r.max_face_warp_deg},
          {"max_face_warp_at", r.max_face_warp_at},
          {"warped_faces", r.warped_faces},
          {"fv_passed", r.fv_passed},
          {"fv_failures", r.fv_failures},
          {"passed", r.passed},
          {"failures", r.failures}};
}

}  // namespace hullopt::grid
