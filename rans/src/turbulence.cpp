#include "turbulence.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace hullopt::rans::detail {

WallLines build_wall_lines(const Mesh& m) {
  WallLines out;
  for (int d = 0; d < 3; ++d) {
    const auto ud = static_cast<std::size_t>(d);
    const FaceSet& F = m.faces[ud];
    for (int hi = 0; hi < 2; ++hi) {
      auto& group = out.sides[static_cast<std::size_t>(2 * d + hi)];
      const int t = hi == 1 ? F.dims.n[ud] - 1 : 0;
      // Does this side hold walls at all? Then its symmetry faces (e.g. the centreplane ahead of
      // the bow and behind the stern of a grid without polar lines) start wake lines.
      bool side_has_wall = false;
      for (int k = 0; k < F.dims.n[2] && !side_has_wall; ++k)
        for (int j = 0; j < F.dims.n[1] && !side_has_wall; ++j)
          for (int i = 0; i < F.dims.n[0]; ++i) {
            std::array<int, 3> a{i, j, k};
            if (a[ud] == t && F.kind[F.index(i, j, k)] == FaceKind::Wall) {
              side_has_wall = true;
              break;
            }
          }
      for (int k = 0; k < F.dims.n[2]; ++k)
        for (int j = 0; j < F.dims.n[1]; ++j)
          for (int i = 0; i < F.dims.n[0]; ++i) {
            std::array<int, 3> a{i, j, k};
            if (a[ud] != t) continue;
            const std::size_t f = F.index(i, j, k);
            const bool wake = F.kind[f] == FaceKind::Symmetry && side_has_wall;
            if (F.kind[f] != FaceKind::Wall && !wake) continue;
            WallLine L;
            L.wake = wake;
            L.face = f;
            L.dir = d;
            if (hi == 1) a[ud] -= 1;
            L.first = m.cell(a[0], a[1], a[2]);
            const auto stride = static_cast<long>(m.cells.stride(d));
            L.step = hi == 1 ? -stride : stride;
            L.count = m.cells.n[ud];
            const Eigen::Vector3d So = (hi == 1 ? 1.0 : -1.0) * F.S[f];
            L.area = So.norm();
            L.n = -So / L.area;
            L.xw = F.xf[f];
            group.push_back(L);
          }
    }
  }
  return out;
}

namespace {

constexpr double kAplus = 26.0, kCcp = 1.6, kCkleb = 0.3, kKappa = 0.4, kK = 0.0168;

double vorticity(const Eigen::Matrix3d& g) {
  const double wx = g(2, 1) - g(1, 2), wy = g(0, 2) - g(2, 0), wz = g(1, 0) - g(0, 1);
  return std::sqrt(wx * wx + wy * wy + wz * wz);
}

struct Candidate {
  double weight = 0.0, ymax = 0.0, fmax = 0.0, fwake = 0.0;
  int index = 0;  ///< cell of the peak along the line
};

double friction_velocity(const Mesh& m, const WallLine& L, const std::vector<Eigen::Vector3d>& U,
                         double nu) {
  const Eigen::Vector3d& u = U[L.first];
  const Eigen::Vector3d ut = u - u.dot(L.n) * L.n;
  const double dn = std::max((m.xc[L.first] - L.xw).dot(L.n), 1e-14);
  return std::sqrt(nu * ut.norm() / dn);
}

}  // namespace

void baldwin_lomax(const Mesh& m, const WallLines& lines, const std::vector<Eigen::Vector3d>& U,
                   const std::vector<Eigen::Matrix3d>& gradU, const Settings& s,
                   std::vector<double>& nut, int threads, std::vector<BaldwinLomaxLine>* info) {
  const std::size_t nc = nut.size();
  const double nu = 1.0 / s.reynolds;
  std::vector<double> best(nc, std::numeric_limits<double>::infinity()), fresh(nc, 0.0);
  if (info != nullptr) {
    std::size_t total = 0;
    for (const auto& group : lines.sides) total += group.size();
    info->assign(total, BaldwinLomaxLine{});
  }
  std::size_t offset = 0;
  for (const auto& group : lines.sides) {
    const auto n = static_cast<long>(group.size());
#pragma omp parallel num_threads(threads_for(nc, threads))
    {
      std::vector<double> y, om, fv, um;
      std::vector<Candidate> cand;
#pragma omp for schedule(static)
      for (long l = 0; l < n; ++l) {
        const WallLine& L = group[static_cast<std::size_t>(l)];
        const double utau = L.wake ? 0.0 : friction_velocity(m, L, U, nu);
        y.resize(static_cast<std::size_t>(L.count));
        om.resize(static_cast<std::size_t>(L.count));
        for (int t = 0; t < L.count; ++t) {
          const auto c = static_cast<std::size_t>(static_cast<long>(L.first) + t * L.step);
          y[static_cast<std::size_t>(t)] = (m.xc[c] - L.xw).norm();
          om[static_cast<std::size_t>(t)] = vorticity(gradU[c]);
        }
        // F_max by the first-maximum rule over the inner part of the line only: the search stops
        // at the first peak that F falls clearly below, and never goes further from the wall than
        // bl_search_fraction of the line's length nor bl_max_distance (so it cannot lock onto the
        // wake behind the stern or reach the wall on the other side).
        const double ysearch = std::min(s.bl_search_fraction * y.back(), s.bl_max_distance);
        fv.resize(static_cast<std::size_t>(L.count));
        um.resize(static_cast<std::size_t>(L.count));
        int tend = -1;
        for (int t = 0; t < L.count && (t < 3 || y[static_cast<std::size_t>(t)] <= ysearch); ++t) {
          const auto ut = static_cast<std::size_t>(t);
          const auto c = static_cast<std::size_t>(static_cast<long>(L.first) + t * L.step);
          const double yp = y[ut] * utau / nu;
          const double damp = L.wake ? 1.0 : 1.0 - std::exp(-yp / kAplus);
          fv[ut] = y[ut] * om[ut] * damp;
          um[ut] = U[c].norm();
          tend = t;
        }
        // The rule is applied softly: a peak whose following dip bottoms out at r F_peak ends the
        // search with weight 1 - ramp(r) (ramp 0 below bl_peak_drop - bl_peak_band, 1 above
        // bl_peak_drop + bl_peak_band), and the outer nu_t blends the candidates' profiles. With a
        // hard threshold the peak of a separated near-wall layer at the stern, whose dip hovers
        // near 0.9, switched the whole line's outer nu_t on and off between iterations, and the
        // momentum residual stalled at ~1e-3 on hull grids (docs/rans.md).
        double ftop = 0.0;
        for (int t = 0; t <= tend; ++t) ftop = std::max(ftop, fv[static_cast<std::size_t>(t)]);
        cand.clear();
        double remaining = 1.0, fmax = 0.0;
        for (int t = 0; t <= tend && remaining > 0.0; ++t) {
          const auto ut = static_cast<std::size_t>(t);
          if (!(fv[ut] > fmax)) continue;
          fmax = fv[ut];
          if (t < tend && !(fv[ut + 1] < fmax)) continue;  // not a peak
          // The dip after this peak: its lowest F until F exceeds the peak again (or the end),
          // and the furthest cell the hard rule would have searched (for U_max).
          double fdip = fmax;
          int tb = tend;
          bool rises = false;
          for (int q = t + 1; q <= tend; ++q) {
            const double f = fv[static_cast<std::size_t>(q)];
            if (f > fmax) {
              rises = true;
              break;
            }
            fdip = std::min(fdip, f);
            if (tb == tend && f < s.bl_peak_drop * fmax) tb = q;
          }
          double stop = 1.0;
          if (rises) {
            const double r = fdip / fmax;
            const double lo = s.bl_peak_drop - s.bl_peak_band, hi = s.bl_peak_drop + s.bl_peak_band;
            const double x = hi > lo ? std::clamp((r - lo) / (hi - lo), 0.0, 1.0)
                                     : (r < s.bl_peak_drop ? 0.0 : 1.0);
            stop = 1.0 - x * x * (3.0 - 2.0 * x);
          }
          // A peak in the viscous sublayer (the reversed-flow layer under a separated stern flow,
          // y+ below 1) is not the edge of a boundary layer: its weight is damped like the
          // mixing length, else the line's outer nu_t hung on the depth of a sublayer dip.
          if (!L.wake) stop *= 1.0 - std::exp(-y[ut] * utau / (nu * kAplus));
          // A minor hump far below the line's main peak is not the edge of the boundary layer
          // either: under the stern vortex F has one at a tenth of the main peak whose dip hovers
          // near 0.9, and whether it ended the search decided a 7x different nu_t (a bistable
          // choice: a larger nu_t smooths the dip away). The main peak is then the one the
          // Degani-Schiff rule means; its own weight is unchanged (F_peak = F_top).
          if (s.bl_peak_fraction > 0.0 && ftop > 0.0) {
            const double lo = s.bl_peak_fraction * (2.0 / 3.0),
                         hi = s.bl_peak_fraction * (4.0 / 3.0);
            const double x = std::clamp((fmax / ftop - lo) / (hi - lo), 0.0, 1.0);
            stop *= x * x * (3.0 - 2.0 * x);
          }
          if (stop <= 0.0) continue;
          Candidate cd;
          cd.weight = remaining * stop;
          remaining *= 1.0 - stop;
          cd.ymax = y[ut];
          cd.fmax = fmax;
          cd.index = t;
          // The peak from the parabola through the peak and its two neighbours, so y_max and
          // F_max move continuously with the flow instead of jumping from cell to cell.
          if (t > 0 && t < tend) {
            const double ya = y[ut - 1], yb = y[ut], yc = y[ut + 1];
            const double fa = fv[ut - 1], fb = fv[ut], fc = fv[ut + 1];
            const double den = (ya - yb) * (ya - yc) * (yb - yc);
            const double A = (yc * (fb - fa) + yb * (fa - fc) + ya * (fc - fb)) / den;
            const double B =
                (yc * yc * (fa - fb) + yb * yb * (fc - fa) + ya * ya * (fb - fc)) / den;
            if (A < 0.0) {
              const double yv = std::clamp(-B / (2.0 * A), ya, yc);
              const double Cc = fa - A * ya * ya - B * ya;
              cd.ymax = yv;
              cd.fmax = std::max(fb, A * yv * yv + B * yv + Cc);
            }
          }
          double umax = 0.0, umin = 1e300;
          for (int q = 0; q <= tb; ++q) {
            umax = std::max(umax, um[static_cast<std::size_t>(q)]);
            umin = std::min(umin, um[static_cast<std::size_t>(q)]);
          }
          const double udif = L.wake ? umax - umin : umax;  // min |U| = 0 at a wall
          if (cd.fmax > 0.0)
            cd.fwake =
                L.wake ? s.bl_cwk * cd.ymax * udif * udif / cd.fmax
                       : std::min(cd.ymax * cd.fmax, s.bl_cwk * cd.ymax * udif * udif / cd.fmax);
          cand.push_back(cd);
        }
        BaldwinLomaxLine* rec =
            info != nullptr ? &(*info)[offset + static_cast<std::size_t>(l)] : nullptr;
        if (rec != nullptr) {
          rec->wall_cell = m.ijk(L.first);
          rec->direction = L.dir;
          rec->wake = L.wake;
          rec->wall_point = L.xw;
          rec->yplus1 = (m.xc[L.first] - L.xw).dot(L.n) * utau / nu;
          rec->candidates = static_cast<int>(cand.size());
          for (const Candidate& cd : cand) {
            rec->y_max += cd.weight * cd.ymax;
            rec->f_max += cd.weight * cd.fmax;
            rec->f_wake += cd.weight * cd.fwake;
            if (cd.weight > rec->peak_weight) {
              rec->peak_weight = cd.weight;
              rec->peak_index = cd.index;
            }
          }
          rec->y_kleb = rec->y_max / kCkleb;
          rec->y.assign(y.begin(), y.begin() + (tend + 1));
          rec->f.assign(fv.begin(), fv.begin() + (tend + 1));
        }
        bool outer = false;
        for (int t = 0; t < L.count; ++t) {
          const auto c = static_cast<std::size_t>(static_cast<long>(L.first) + t * L.step);
          const double yy = y[static_cast<std::size_t>(t)];
          const double yp = yy * utau / nu;
          const double mix = kKappa * yy * (1.0 - std::exp(-yp / kAplus));
          const double inner = mix * mix * om[static_cast<std::size_t>(t)];
          double outv = 0.0;
          for (const Candidate& cd : cand) {
            const double r = cd.ymax > 0.0 ? kCkleb * yy / cd.ymax : 0.0;
            const double r2 = r * r;  // Klebanoff's r^6 without pow()
            outv += cd.weight * kK * kCcp * cd.fwake / (1.0 + 5.5 * (r2 * r2 * r2));
          }
          if (!outer && (L.wake || (inner >= outv && t > 0))) {
            outer = true;
            if (rec != nullptr) {
              rec->crossover_index = t;
              rec->y_crossover = yy;
              rec->nut_crossover = outv / nu;
            }
          }
          const double v = outer ? outv : inner;
          if (rec != nullptr) rec->nut_max = std::max(rec->nut_max, v / nu);
          if (yy < best[c]) {
            best[c] = yy;
            fresh[c] = v;
          }
        }
      }
    }
    offset += group.size();
  }
  const double w = s.bl_relaxation;
#pragma omp parallel for num_threads(threads_for(nc, threads)) schedule(static)
  for (std::size_t c = 0; c < nc; ++c) nut[c] = (1.0 - w) * nut[c] + w * fresh[c];
}

std::vector<WallPoint> wall_yplus(const Mesh& m, const WallLines& lines,
                                  const std::vector<Eigen::Vector3d>& U, double reynolds) {
  std::vector<WallPoint> out;
  const double nu = 1.0 / reynolds;
  for (const auto& group : lines.sides)
    for (const auto& L : group) {
      if (L.wake) continue;
      WallPoint w;
      w.cell = L.first;
      w.xw = L.xw;
      w.n = L.n;
      w.area = L.area;
      const Eigen::Vector3d& u = U[L.first];
      const Eigen::Vector3d ut = u - u.dot(L.n) * L.n;
      const double dn = std::max((m.xc[L.first] - L.xw).dot(L.n), 1e-14);
      w.tau = nu * ut / dn;
      const double utau = std::sqrt(w.tau.norm());
      w.yplus = dn * utau / nu;
      out.push_back(w);
    }
  return out;
}

}  // namespace hullopt::rans::detail
