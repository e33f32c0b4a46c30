// Poisson grid solver in the Thomas-Middlecoff form, index coordinates xi^1 = i, xi^2 = h,
// xi^3 = k:  sum_mn g^mn r_mn + sum_m g^mm P_m r_m = 0, g^mn the inverse of g_mn = r_m . r_n,
// central differences, solved by under-relaxed k-line Gauss-Seidel (the wall-normal coupling,
// g^33 ~ 1 / y1^2, dominates near the wall, so point iterations would crawl). The wall sources
// are corrected every sweep from the k = 1 point's miss of r0 + s n (Hilgenstock type).
#include "elliptic.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include <Eigen/Dense>

namespace hullopt::grid::detail {

using V3 = Eigen::Vector3d;

namespace {

void mirror(V3& p, RowKind r) {
  if (r == RowKind::MirrorY) p.y() = -p.y();
  if (r == RowKind::MirrorZ) p.z() = -p.z();
}

struct Block {
  std::vector<V3>& X;
  int ni, nh, nk;
  RowKind h_min, h_max;
  [[nodiscard]] std::size_t idx(int i, int h, int k) const {
    return static_cast<std::size_t>(i + ni * (h + nh * k));
  }
  // h = -1 and h = nh are the mirror images of rows 1 and nh - 2 (mirror rows only).
  [[nodiscard]] V3 get(int i, int h, int k) const {
    if (h < 0) {
      V3 p = X[idx(i, -h, k)];
      mirror(p, h_min);
      return p;
    }
    if (h >= nh) {
      V3 p = X[idx(i, 2 * (nh - 1) - h, k)];
      mirror(p, h_max);
      return p;
    }
    return X[idx(i, h, k)];
  }
};

struct Metrics {
  V3 r[3];
  Eigen::Matrix3d ginv;  // contravariant g^mn
  bool ok = false;
};

Metrics metrics(const Block& b, int i, int h, int k) {
  Metrics m;
  m.r[0] = 0.5 * (b.get(i + 1, h, k) - b.get(i - 1, h, k));
  m.r[1] = 0.5 * (b.get(i, h + 1, k) - b.get(i, h - 1, k));
  m.r[2] = 0.5 * (b.get(i, h, k + 1) - b.get(i, h, k - 1));
  Eigen::Matrix3d g;
  for (int p = 0; p < 3; ++p)
    for (int q = 0; q < 3; ++q) g(p, q) = m.r[p].dot(m.r[q]);
  const double det = g.determinant();
  m.ok = det > 1e-14 * g(0, 0) * g(1, 1) * g(2, 2) && g(0, 0) > 0 && g(1, 1) > 0 && g(2, 2) > 0;
  if (m.ok) m.ginv = g.inverse();
  return m;
}

// The mixed second differences r_12, r_13, r_23 (central, index spacing 1) at (i, h, k).
std::array<V3, 3> cross_derivatives(const Block& b, int i, int h, int k) {
  return {0.25 * (b.get(i + 1, h + 1, k) - b.get(i + 1, h - 1, k) - b.get(i - 1, h + 1, k) +
                  b.get(i - 1, h - 1, k)),
          0.25 * (b.get(i + 1, h, k + 1) - b.get(i + 1, h, k - 1) - b.get(i - 1, h, k + 1) +
                  b.get(i - 1, h, k - 1)),
          0.25 * (b.get(i, h + 1, k + 1) - b.get(i, h + 1, k - 1) - b.get(i, h - 1, k + 1) +
                  b.get(i, h - 1, k - 1))};
}

}  // namespace

PoissonResult poisson_smooth(std::vector<V3>& X, int ni, int nh, int nk,
                             const std::vector<double>& wall_spacing, const PoissonOptions& opt) {
  Block b{X, ni, nh, nk, opt.h_min, opt.h_max};
  const int h_lo = opt.h_min == RowKind::Fixed ? 1 : 0;
  const int h_hi = opt.h_max == RowKind::Fixed ? nh - 2 : nh - 1;
  const std::size_t nw = static_cast<std::size_t>(ni * nh);
  auto project = [&](int h, V3& p) {
    if (h == 0 && opt.h_min == RowKind::MirrorY) p.y() = 0.0;
    if (h == 0 && opt.h_min == RowKind::MirrorZ) p.z() = 0.0;
    if (h == nh - 1 && opt.h_max == RowKind::MirrorY) p.y() = 0.0;
    if (h == nh - 1 && opt.h_max == RowKind::MirrorZ) p.z() = 0.0;
  };

  // Wall normals as the quality gate measures them (central chords, the mirror across a
  // symmetry row, one-sided at a fixed row), pointing into the grid; the target spacings.
  std::vector<V3> normal(nw, V3::Zero());
  std::vector<double> spacing(nw, 0.0);
  for (int h = h_lo; h <= h_hi; ++h)
    for (int i = 1; i + 1 < ni; ++i) {
      const std::size_t w = static_cast<std::size_t>(i + ni * h);
      const V3 ti = b.get(i + 1, h, 0) - b.get(i - 1, h, 0);
      const int hp = (h == nh - 1 && opt.h_max == RowKind::Fixed) ? h : h + 1;
      const int hm = (h == 0 && opt.h_min == RowKind::Fixed) ? h : h - 1;
      V3 n = ti.cross(b.get(i, hp, 0) - b.get(i, hm, 0));
      const V3 e1 = X[b.idx(i, h, 1)] - X[b.idx(i, h, 0)];
      project(h, n);
      if (n.dot(e1) < 0) n = -n;
      if (n.norm() > 0) n.normalize();
      normal[w] = n;
      spacing[w] = wall_spacing.empty() ? e1.norm() : wall_spacing[w];
    }

  // Interior sources of Thomas-Middlecoff type from the initial grid, P_m = -r_m . r_mm / |r_m|^2
  // at every point: along each grid line they cancel the initial grid's own second difference,
  // so its stretching (wall layers, bow/stern/propeller clustering) is kept and the solver
  // smooths curvature and cross terms only.
  const std::size_t np = X.size();
  std::vector<Eigen::Vector3d> tm(np, Eigen::Vector3d::Zero());
  if (opt.interior_sources)
    for (int k = 1; k < nk - 1; ++k)
      for (int h = h_lo; h <= h_hi; ++h)
        for (int i = 1; i + 1 < ni; ++i) {
          const V3 c = b.get(i, h, k);
          const V3 d[3][2] = {{b.get(i - 1, h, k), b.get(i + 1, h, k)},
                              {b.get(i, h - 1, k), b.get(i, h + 1, k)},
                              {b.get(i, h, k - 1), b.get(i, h, k + 1)}};
          for (int m = 0; m < 3; ++m) {
            const V3 r1 = 0.5 * (d[m][1] - d[m][0]), r2 = d[m][1] - 2.0 * c + d[m][0];
            const double l2 = r1.squaredNorm();
            if (l2 > 0)
              tm[b.idx(i, h, k)](m) =
                  std::clamp(-r1.dot(r2) / l2, -opt.max_interior_source, opt.max_interior_source);
          }
        }
  // Hold sources: the initial grid's residual with the sources above, as the displacement
  // E = residual / D it asks for; hold[k] D E added to the sources makes it a solution there.
  std::vector<V3> held(opt.hold.empty() ? 0 : np, V3::Zero());
  if (!opt.hold.empty())
    for (int k = 1; k < nk - 1; ++k) {
      if (opt.hold[static_cast<std::size_t>(k)] == 0.0) continue;
      for (int h = h_lo; h <= h_hi; ++h)
        for (int i = 1; i + 1 < ni; ++i) {
          const Metrics m = metrics(b, i, h, k);
          if (!m.ok) continue;
          const Eigen::Matrix3d& gi = m.ginv;
          const V3 c = b.get(i, h, k);
          const Eigen::Vector3d& s0 = tm[b.idx(i, h, k)];
          const auto [r12, r13, r23] = cross_derivatives(b, i, h, k);
          const V3 res0 =
              gi(0, 0) * (b.get(i + 1, h, k) + b.get(i - 1, h, k) - 2.0 * c + s0(0) * m.r[0]) +
              gi(1, 1) * (b.get(i, h + 1, k) + b.get(i, h - 1, k) - 2.0 * c + s0(1) * m.r[1]) +
              gi(2, 2) * (b.get(i, h, k + 1) + b.get(i, h, k - 1) - 2.0 * c + s0(2) * m.r[2]) +
              2.0 * (gi(0, 1) * r12 + gi(0, 2) * r13 + gi(1, 2) * r23);
          held[b.idx(i, h, k)] = -res0 / (2.0 * (gi(0, 0) + gi(1, 1) + gi(2, 2)));
        }
    }
  std::vector<V3> C(nw, V3::Zero());
  std::vector<double> sub(static_cast<std::size_t>(nk)), diag(sub), sup(sub);
  std::vector<V3> rhs(static_cast<std::size_t>(nk)), sol(rhs);
  std::vector<double> decay(static_cast<std::size_t>(nk), 0.0);
  for (int k = 1; k < nk - 1; ++k)
    decay[static_cast<std::size_t>(k)] = std::exp(-opt.control_decay * (k - 1));

  PoissonResult res;
  const int polish_top = std::clamp(opt.polish_layers, 1, nk - 2);
  for (int sweep = 0; sweep < opt.sweeps + opt.polish_sweeps; ++sweep) {
    // Polish sweeps: the k lines only up to polish_layers, the grid above held, so that the
    // wall control converges without chasing the slowly converging outer field.
    const int nl = sweep < opt.sweeps ? nk - 2 : polish_top;
    double change = 0.0;
    for (int h = h_lo; h <= h_hi; ++h)
      for (int i = 1; i + 1 < ni; ++i) {
        const std::size_t w = static_cast<std::size_t>(i + ni * h);
        // Tridiagonal system along the k line, the other neighbours' terms on the right.
        for (int k = 1; k <= nl; ++k) {
          const std::size_t l = static_cast<std::size_t>(k - 1);
          const Metrics m = metrics(b, i, h, k);
          if (!m.ok) {  // degenerate cell: the point stays where it is this sweep
            sub[l] = sup[l] = 0.0;
            diag[l] = 1.0;
            rhs[l] = X[b.idx(i, h, k)];
            continue;
          }
          const Eigen::Matrix3d& gi = m.ginv;
          const auto [r12, r13, r23] = cross_derivatives(b, i, h, k);
          const double f = decay[static_cast<std::size_t>(k)];
          const Eigen::Vector3d& s0 = tm[b.idx(i, h, k)];
          // Wall control: the sources sum_m g^mm P_m r_m = f D C (D = 2 sum g^mm, the point's
          // diagonal; P_m = f D r^m . C / g^mm): the wall point's correction C moves this point
          // by f C with its neighbours held, fading as f along the line. (P_m fading by f alone
          // would grow in effect with the k spacing, D ~ 1 / h_k^2, and its normal part with
          // |r_3| too: on the hull's stretched layers the feedback then diverged.)
          const double dk = 2.0 * (gi(0, 0) + gi(1, 1) + gi(2, 2));
          // The k source goes into the tridiagonal (g^33 R r_3 couples r_{k+-1}) up to |R| <= 1.5,
          // which keeps it diagonally dominant; any excess stays explicit.
          const double rk = std::clamp(s0(2), -1.5, 1.5);
          const V3 source =
              gi(0, 0) * s0(0) * m.r[0] + gi(1, 1) * s0(1) * m.r[1] +
              gi(2, 2) * (s0(2) - rk) * m.r[2] + f * dk * C[w] +
              (held.empty()
                   ? V3::Zero()
                   : V3(opt.hold[static_cast<std::size_t>(k)] * dk * held[b.idx(i, h, k)]));
          V3 r = gi(0, 0) * (b.get(i + 1, h, k) + b.get(i - 1, h, k)) +
                 gi(1, 1) * (b.get(i, h + 1, k) + b.get(i, h - 1, k)) +
                 2.0 * (gi(0, 1) * r12 + gi(0, 2) * r13 + gi(1, 2) * r23) + source;
          sub[l] = -gi(2, 2) * (1.0 - 0.5 * rk);
          sup[l] = -gi(2, 2) * (1.0 + 0.5 * rk);
          diag[l] = 2.0 * (gi(0, 0) + gi(1, 1) + gi(2, 2));
          if (k == 1) {
            r -= sub[l] * X[b.idx(i, h, 0)];
            sub[l] = 0.0;
          }
          if (k == nl) {
            r -= sup[l] * X[b.idx(i, h, nl + 1)];
            sup[l] = 0.0;
          }
          rhs[l] = r;
        }
        // Thomas algorithm (diagonally dominant: diag >= 2 |sub| + 2 |sup|... by construction).
        for (std::size_t l = 1; l < static_cast<std::size_t>(nl); ++l) {
          const double c = sub[l] / diag[l - 1];
          diag[l] -= c * sup[l - 1];
          rhs[l] -= c * rhs[l - 1];
        }
        sol[static_cast<std::size_t>(nl - 1)] =
            rhs[static_cast<std::size_t>(nl - 1)] / diag[static_cast<std::size_t>(nl - 1)];
        for (int l = nl - 2; l >= 0; --l) {
          const std::size_t u = static_cast<std::size_t>(l);
          sol[u] = (rhs[u] - sup[u] * sol[u + 1]) / diag[u];
        }
        for (int k = 1; k <= nl; ++k) {
          V3& p = X[b.idx(i, h, k)];
          const V3 old = p;
          p += opt.relaxation * (sol[static_cast<std::size_t>(k - 1)] - p);
          project(h, p);
          const double hk = 0.5 * (X[b.idx(i, h, k + 1)] - X[b.idx(i, h, k - 1)]).norm();
          if (hk > 0 && (p - old).norm() / hk > change) {
            change = (p - old).norm() / hk;
            res.worst_i = i, res.worst_h = h, res.worst_k = k;
          }
        }
      }
    res.sweeps = sweep + 1;
    res.last_change = change;
    if (!opt.wall_control) continue;
    // Source correction (Hilgenstock type): the k = 1 point's miss delta of r0 + s n, relaxed,
    // C += w delta, i.e. P_m += w D r^m . delta / g^mm at the wall.
    for (int h = h_lo; h <= h_hi; ++h)
      for (int i = 1; i + 1 < ni; ++i) {
        const std::size_t w = static_cast<std::size_t>(i + ni * h);
        V3 delta = X[b.idx(i, h, 0)] + spacing[w] * normal[w] - X[b.idx(i, h, 1)];
        project(h, delta);
        C[w] += opt.control_relaxation * delta;
      }
  }
  for (int h = h_lo; h <= h_hi; ++h)
    for (int i = 1; i + 1 < ni; ++i) {
      const std::size_t w = static_cast<std::size_t>(i + ni * h);
      const V3 e1 = X[b.idx(i, h, 1)] - X[b.idx(i, h, 0)];
      if (e1.norm() == 0 || spacing[w] == 0) continue;
      const double c = std::clamp(normal[w].dot(e1) / e1.norm(), -1.0, 1.0);
      res.max_wall_angle_deg =
          std::max(res.max_wall_angle_deg, std::acos(c) * 180.0 / std::numbers::pi);
      res.max_spacing_error = std::max(res.max_spacing_error, std::abs(e1.norm() / spacing[w] - 1));
    }
  return res;
}

}  // namespace hullopt::grid::detail
