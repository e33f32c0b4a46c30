#include "hullopt/rans/solver.hpp"

#include <omp.h>
#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "linear.hpp"
#include "mesh.hpp"
#include "sst.hpp"
#include "turbulence.hpp"
#include "vts_detail.hpp"

namespace hullopt::rans {

using detail::FaceKind;
using detail::FaceSet;
using detail::Mesh;
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

namespace {

std::string cell_text(const Mesh& m, std::size_t c) {
  const auto ijk = m.ijk(c);
  const Vec3 x = m.xc[c] * m.lref;
  char buf[160];
  std::snprintf(buf, sizeof buf, "cell (%d, %d, %d) at x = %.4g, y = %.4g, z = %.4g m", ijk[0],
                ijk[1], ijk[2], x.x(), x.y(), x.z());
  return buf;
}

}  // namespace

bool continuity_stalled(std::span<const IterationRecord> history, const StallRule& rule) {
  const std::size_t n = history.size();
  const auto w = static_cast<std::size_t>(std::max(rule.window, 1));
  if (n < static_cast<std::size_t>(std::max(rule.start, 1)) || n <= w) return false;
  double before = std::numeric_limits<double>::infinity(), recent = before;
  for (std::size_t i = 0; i < n - w; ++i) before = std::min(before, history[i].mass);
  for (std::size_t i = n - w; i < n; ++i) recent = std::min(recent, history[i].mass);
  return recent > rule.level && recent > rule.progress * before;
}

ForcesNewton to_newtons(const Forces& f, double rho, double u0) {
  const double q = 0.5 * rho * u0 * u0 * f.s0;
  return {f.total * q, f.friction * q, f.pressure * q};
}

struct Solver::Impl {
  Settings s;
  int nt = 1;
  int ntc = 1;                // threads for loops over cells/faces (1 on small grids)
  grid::StructuredGrid grid;  // a copy, for the field output
  Mesh m;
  std::size_t nc = 0;
  std::vector<Vec3> centres_m;
  std::vector<double> volumes_m;
  double s0 = 0.0;  // non-dimensional wall area

  // Flow state.
  std::vector<Vec3> U;
  std::vector<double> p, nut;
  std::array<std::vector<double>, 3> flux;
  std::array<double, 4> residual_scale{};
  int iterations = 0;
  std::vector<IterationRecord> history;
  // Pressure relaxation in use; automatic (Settings::pressure_relaxation unset): 1 until the
  // continuity residual stalls, then Settings::stall_pressure_relaxation (iteration in
  // alpha_p_drop).
  double alpha_p = 1.0;
  int alpha_p_drop = 0;
  // Automatic relaxation after a divergence: the ceiling it restarted with, and how often.
  double alpha_p_cap = 1.0;
  int divergence_restarts = 0;

  // Work arrays.
  std::vector<Mat3> gradU;  // gradU[c](a, b) = d u_a / d x_b
  std::vector<Vec3> gradp;
  std::vector<double> D;   // V / a_P for the pressure correction
  std::vector<double> mu;  // 1/Rn + nu_t
  std::vector<Vec3> body;
  // Per-iteration scratch, kept between iterations (no reallocation).
  std::array<std::vector<double>, 3> mom_rhs, mom_res, ap_mom;  // ap_mom: diagonal per component
  std::vector<double> sweep_x, pc_work, mres_work, prhs_work, absm_work;
  std::array<std::vector<double>, 3> face_diff;  // interior faces: mu_f |S|^2 / (S·d)
  std::array<std::vector<Vec3>, 3> face_src;     // interior faces: explicit terms, lower cell
  std::array<std::vector<Vec3>, 3> face_u;       // interior faces: interpolated velocity
  std::array<std::vector<double>, 3> face_p;     // interior faces: interpolated pressure
  std::array<std::vector<Vec3>, 3> inflow_u;     // per face (only boundary faces used)
  detail::Stencil A, Pc;
  detail::Multigrid mg;
  int line_dir = 2;
  detail::WallLines walls;
  // k-omega SST (empty for the other models).
  std::vector<double> kt, om, wdist;
  std::array<double, 2> turbulence_scale{};
  detail::Stencil At;

  Vec3 freestream_at(const Vec3& x) const {
    return s.inflow_velocity ? s.inflow_velocity(x) : Vec3(1.0, 0.0, 0.0);
  }

  // Visit the six faces of cell c: fn(d, hi, face, neighbour-or-npos, outward sign).
  template <class Fn>
  void faces_of(std::size_t c, const std::array<int, 3>& ijk, Fn&& fn) const {
    for (std::size_t d = 0; d < 3; ++d) {
      const FaceSet& F = m.faces[d];
      for (int hi = 0; hi < 2; ++hi) {
        std::array<int, 3> a = ijk;
        a[d] += hi;
        const std::size_t f = F.index(a[0], a[1], a[2]);
        std::size_t nb = std::numeric_limits<std::size_t>::max();
        if (hi == 0 && ijk[d] > 0) nb = c - m.cells.stride(static_cast<int>(d));
        if (hi == 1 && ijk[d] < m.cells.n[d] - 1) nb = c + m.cells.stride(static_cast<int>(d));
        fn(d, hi, f, nb, hi == 1 ? 1.0 : -1.0);
      }
    }
  }

  Vec3 boundary_velocity(FaceKind kind, std::size_t d, std::size_t f, std::size_t c,
                         const Vec3& n) const {
    switch (kind) {
      case FaceKind::Wall:
        return Vec3::Zero();
      case FaceKind::Inflow:
        return inflow_u[d][f];
      case FaceKind::Symmetry:
        return U[c] - U[c].dot(n) * n;
      default:
        return U[c];
    }
  }

  // Calls fn(d, f, L, U) for every interior face f of direction d, L and U = L + stride(d) the
  // cells below and above it (parallel over faces).
  template <class Fn>
  void for_interior_faces(Fn&& fn) const {
    for (std::size_t d = 0; d < 3; ++d) {
      const FaceSet& F = m.faces[d];
      const std::size_t nf = F.dims.size();
      const std::size_t st = m.cells.stride(static_cast<int>(d));
      const auto n0 = static_cast<std::size_t>(F.dims.n[0]);
      const auto n1 = static_cast<std::size_t>(F.dims.n[1]);
#pragma omp parallel for num_threads(ntc) schedule(static)
      for (std::size_t f = 0; f < nf; ++f) {
        if (F.kind[f] != FaceKind::Interior) continue;
        std::array<std::size_t, 3> a{f % n0, (f / n0) % n1, f / (n0 * n1)};
        a[d] -= 1;
        const std::size_t L = a[0] + static_cast<std::size_t>(m.cells.n[0]) *
                                         (a[1] + static_cast<std::size_t>(m.cells.n[1]) * a[2]);
        fn(d, f, L, L + st);
      }
    }
  }

  // Green-Gauss gradients of u and p. The interior faces' values are interpolated once per face
  // (face_u, face_p), then each cell sums its six faces.
  void compute_gradients() {
    for (std::size_t d = 0; d < 3; ++d) {
      face_u[d].resize(m.faces[d].dims.size());
      face_p[d].resize(m.faces[d].dims.size());
    }
    for_interior_faces([&](std::size_t d, std::size_t f, std::size_t L, std::size_t Uc) {
      const FaceSet& F = m.faces[d];
      const double w = F.fx[f];  // weight of the lower cell
      face_u[d][f] = w * U[L] + (1.0 - w) * U[Uc];
      double pf = w * p[L] + (1.0 - w) * p[Uc];
      // Balanced body force: the face pressure extrapolated from each side with grad p = f,
      // so a force that ends at a face (actuator disk) gives its cells grad p = f and the
      // cells beside it none, instead of smearing the jump over four cells.
      if (!body.empty())
        pf += w * body[L].dot(F.xf[f] - m.xc[L]) + (1.0 - w) * body[Uc].dot(F.xf[f] - m.xc[Uc]);
      face_p[d][f] = pf;
    });
#pragma omp parallel for num_threads(ntc) schedule(static)
    for (std::size_t c = 0; c < nc; ++c) {
      const auto ijk = m.ijk(c);
      Mat3 gu = Mat3::Zero();
      Vec3 gp = Vec3::Zero();
      faces_of(c, ijk, [&](std::size_t d, int, std::size_t f, std::size_t, double sign) {
        const FaceSet& F = m.faces[d];
        const FaceKind kind = F.kind[f];
        if (kind == FaceKind::Degenerate) return;
        const Vec3 So = sign * F.S[f];
        if (kind == FaceKind::Interior) {
          gu += face_u[d][f] * So.transpose();
          gp += face_p[d][f] * So;
          return;
        }
        const Vec3 n = So.normalized();
        gu += boundary_velocity(kind, d, f, c, n) * So.transpose();
        double pb = kind == FaceKind::Outflow ? 0.0 : p[c];
        if (!body.empty() && kind != FaceKind::Outflow) pb += body[c].dot(F.xf[f] - m.xc[c]);
        gp += pb * So;
      });
      gradU[c] = gu / m.vol[c];
      gradp[c] = gp / m.vol[c];
    }
  }

  // The interior faces' momentum terms, once per face (the cell loop of assemble_momentum adds
  // them to both cells): the diffusion coefficient and, seen from the lower cell, the explicit
  // non-orthogonal diffusion and the deferred convection correction (the upper cell gets minus).
  void momentum_face_terms() {
    for (std::size_t d = 0; d < 3; ++d) {
      face_diff[d].resize(m.faces[d].dims.size());
      face_src[d].resize(m.faces[d].dims.size());
    }
    for_interior_faces([&](std::size_t d, std::size_t f, std::size_t L, std::size_t Uc) {
      const FaceSet& F = m.faces[d];
      const double w = F.fx[f];
      const double muf = w * mu[L] + (1.0 - w) * mu[Uc];
      face_diff[d][f] = muf * F.gcoef[f];
      const double Fo = flux[d][f];
      const Vec3 T = F.S[f] - (m.xc[Uc] - m.xc[L]) * F.gcoef[f];
      const Mat3 gf = w * gradU[L] + (1.0 - w) * gradU[Uc];
      Vec3 b = muf * (gf * T);
      // Deferred correction: bounded linear-upwind face value minus the upwind value.
      const std::size_t up = Fo >= 0.0 ? L : Uc, dn = Fo >= 0.0 ? Uc : L;
      const Vec3 ho = U[up] + gradU[up] * (F.xf[f] - m.xc[up]);
      Vec3 corr = ho - U[up];
      if (s.bounded_convection)
        for (int q = 0; q < 3; ++q) {
          const double lo = std::min(U[up][q], U[dn][q]), hiv = std::max(U[up][q], U[dn][q]);
          corr[q] = std::clamp(ho[q], lo, hiv) - U[up][q];
        }
      b -= Fo * s.convection_blend * corr;
      face_src[d][f] = b;
    });
  }

  // Assemble the momentum equations into A and rhs; fills D and the residual |b - A u| too.
  void assemble_momentum(std::array<std::vector<double>, 3>& rhs) {
    const double alpha = s.velocity_relaxation;
    const double nu = 1.0 / s.reynolds;
    momentum_face_terms();
#pragma omp parallel for num_threads(ntc) schedule(static)
    for (std::size_t c = 0; c < nc; ++c) {
      const auto ijk = m.ijk(c);
      double ap = 0.0, anb_sum = 0.0, net_out = 0.0;
      Vec3 b = Vec3::Zero();
      Vec3 sym_tangential = Vec3::Zero();
      faces_of(c, ijk, [&](std::size_t d, int hi, std::size_t f, std::size_t, double sign) {
        const FaceSet& F = m.faces[d];
        const FaceKind kind = F.kind[f];
        double& coef = hi == 1 ? A.hi[d][c] : A.lo[d][c];
        coef = 0.0;
        if (kind == FaceKind::Degenerate) return;
        const double Fo = sign * flux[d][f];
        net_out += Fo;
        if (kind == FaceKind::Interior) {
          const double Dd = face_diff[d][f];
          const double a = Dd + std::max(-Fo, 0.0);
          coef = a;
          anb_sum += a;
          ap += Dd + std::max(Fo, 0.0);
          b += sign * face_src[d][f];
          return;
        }
        const Vec3 So = sign * F.S[f];
        const double Db = F.gcoef[f];
        switch (kind) {
          case FaceKind::Wall:
            ap += nu * Db;
            break;
          case FaceKind::Symmetry: {
            const Vec3 n = So.normalized();
            const double a = mu[c] * Db;
            ap += a;
            b += a * (U[c] - U[c].dot(n) * n);
            // Per component, a (1 - n_q^2) u_q stands on both sides (the tangential part, zero
            // gradient): implicit_symmetry takes it off both (below), so that it is not a lagged
            // Dirichlet value.
            if (*s.implicit_symmetry)
              for (Eigen::Index q = 0; q < 3; ++q) sym_tangential[q] += a * (1.0 - n[q] * n[q]);
            break;
          }
          case FaceKind::Inflow: {
            const Vec3& ub = inflow_u[d][f];
            ap += mu[c] * Db;
            b += mu[c] * Db * ub;
            if (Fo < 0.0)
              b -= Fo * ub;
            else
              ap += Fo;
            break;
          }
          case FaceKind::Outflow:
            if (Fo > 0.0)
              ap += Fo;
            else
              b -= Fo * freestream_at(F.xf[f]);
            break;
          default:
            break;
        }
      });
      // Convection in the form sum F (u_f - u_P): the continuity error of the current fluxes,
      // (sum F) u_P, is taken out, so a_P >= sum a_nb even while a cell has a transient net
      // inflow. It vanishes with the mass residual, so the converged solution is the conservative
      // one.
      ap -= net_out;
      b -= m.vol[c] * gradp[c];
      if (!body.empty()) b += m.vol[c] * body[c];
      const double apr = ap / alpha;
      // The momentum diagonal per component (equal unless implicit_symmetry): without the symmetry
      // faces' tangential part, which as a lagged value holds a line next to a symmetry plane
      // (the wake sheet, where the wall spacing and a large nu_t make it the strongest coupling)
      // at its old velocity. The fixed point is the same; D keeps the shared a_P.
      for (std::size_t q = 0; q < 3; ++q) {
        const auto iq = static_cast<Eigen::Index>(q);
        const double apq = ap - sym_tangential[iq];
        const double aprq = apq / alpha;
        const double bq = b[iq] - sym_tangential[iq] * U[c][iq] + (aprq - apq) * U[c][iq];
        ap_mom[q][c] = aprq;
        rhs[q][c] = bq;
        // |b - A u| of the current velocity for the residual history, here while the row is in
        // cache instead of a separate pass (the same sum, in the same order, as detail::residual).
        double v = bq - aprq * U[c][iq];
        for (std::size_t e = 0; e < 3; ++e) {
          const std::size_t st = m.cells.stride(static_cast<int>(e));
          if (ijk[e] > 0) v += A.lo[e][c] * U[c - st][iq];
          if (ijk[e] < m.cells.n[e] - 1) v += A.hi[e][c] * U[c + st][iq];
        }
        mom_res[q][c] = std::abs(v);
      }
      // SIMPLEC: V / (a_P - sum a_nb), bounded below by (1/alpha - 1) a_P where a cell's net inflow
      // (a transient mass imbalance) would make the difference tiny or negative.
      D[c] = m.vol[c] / (s.coupling == Coupling::Simplec ? std::max(apr - anb_sum, apr - ap) : apr);
    }
  }

  // Rhie-Chow face fluxes from the current velocity and pressure.
  void face_fluxes() {
    for (std::size_t d = 0; d < 3; ++d) {
      const FaceSet& F = m.faces[d];
      const std::size_t nf = F.dims.size();
      const std::size_t st = m.cells.stride(static_cast<int>(d));
#pragma omp parallel for num_threads(ntc) schedule(static)
      for (std::size_t f = 0; f < nf; ++f) {
        const FaceKind kind = F.kind[f];
        if (kind == FaceKind::Interior) {
          // Lower cell: face coordinates minus one in d.
          const std::size_t fi = f % static_cast<std::size_t>(F.dims.n[0]);
          const std::size_t fj =
              (f / static_cast<std::size_t>(F.dims.n[0])) % static_cast<std::size_t>(F.dims.n[1]);
          const std::size_t fk =
              f / (static_cast<std::size_t>(F.dims.n[0]) * static_cast<std::size_t>(F.dims.n[1]));
          std::array<std::size_t, 3> a{fi, fj, fk};
          a[d] -= 1;
          const std::size_t L = a[0] + static_cast<std::size_t>(m.cells.n[0]) *
                                           (a[1] + static_cast<std::size_t>(m.cells.n[1]) * a[2]);
          const std::size_t Uc = L + st;
          const double w = F.fx[f];
          const Vec3 ub = w * U[L] + (1.0 - w) * U[Uc];
          const double Df = w * D[L] + (1.0 - w) * D[Uc];
          const Vec3 gpb = w * gradp[L] + (1.0 - w) * gradp[Uc];
          const Vec3 E = (m.xc[Uc] - m.xc[L]) * F.gcoef[f];
          double fl = ub.dot(F.S[f]) - Df * ((p[Uc] - p[L]) * F.gcoef[f] - gpb.dot(E));
          if (!body.empty()) {
            // The body force enters the face flux like the pressure gradient: its compact
            // integral from centre to centre (piecewise constant per cell) replaces the
            // interpolated one (they differ only where the face is off the midpoint), matching
            // the balanced face pressure of compute_gradients().
            const Vec3 dl = F.xf[f] - m.xc[L], du = m.xc[Uc] - F.xf[f];
            const double compact = body[L].dot(dl) + body[Uc].dot(du);
            const double interp = (w * body[L] + (1.0 - w) * body[Uc]).dot(dl + du);
            fl += Df * F.gcoef[f] * (compact - interp);
          }
          flux[d][f] = fl;
        } else if (kind == FaceKind::Inflow || kind == FaceKind::Outflow) {
          const std::size_t fi = f % static_cast<std::size_t>(F.dims.n[0]);
          const std::size_t fj =
              (f / static_cast<std::size_t>(F.dims.n[0])) % static_cast<std::size_t>(F.dims.n[1]);
          const std::size_t fk =
              f / (static_cast<std::size_t>(F.dims.n[0]) * static_cast<std::size_t>(F.dims.n[1]));
          std::array<std::size_t, 3> a{fi, fj, fk};
          const bool hi = a[d] > 0;
          if (hi) a[d] -= 1;
          const std::size_t c = a[0] + static_cast<std::size_t>(m.cells.n[0]) *
                                           (a[1] + static_cast<std::size_t>(m.cells.n[1]) * a[2]);
          const double sign = hi ? 1.0 : -1.0;
          const Vec3 So = sign * F.S[f];
          double Fo = 0.0;
          if (kind == FaceKind::Inflow) {
            Fo = inflow_u[d][f].dot(So);
          } else {
            const Vec3 E = (F.xf[f] - m.xc[c]) * F.gcoef[f];
            Fo = U[c].dot(So) - D[c] * ((0.0 - p[c]) * F.gcoef[f] - gradp[c].dot(E));
          }
          flux[d][f] = sign * Fo;
        } else {
          flux[d][f] = 0.0;
        }
      }
    }
  }

  // Mass imbalance per cell (sum of outward fluxes).
  void imbalance(std::vector<double>& mres) const {
#pragma omp parallel for num_threads(ntc) schedule(static)
    for (std::size_t c = 0; c < nc; ++c) {
      const auto ijk = m.ijk(c);
      double sm = 0.0;
      faces_of(c, ijk, [&](std::size_t d, int, std::size_t f, std::size_t, double sign) {
        sm += sign * flux[d][f];
      });
      mres[c] = sm;
    }
  }

  double pressure_correction(std::vector<double>& pc, int& pit) {
    std::vector<double>& mres = mres_work;
    std::vector<double>& rhs = prhs_work;
    mres.resize(nc);
    rhs.resize(nc);
    imbalance(mres);
#pragma omp parallel for num_threads(ntc) schedule(static)
    for (std::size_t c = 0; c < nc; ++c) {
      const auto ijk = m.ijk(c);
      double ap = 0.0;
      faces_of(c, ijk, [&](std::size_t d, int hi, std::size_t f, std::size_t nb, double) {
        const FaceSet& F = m.faces[d];
        double& coef = hi == 1 ? Pc.hi[d][c] : Pc.lo[d][c];
        coef = 0.0;
        if (F.kind[f] == FaceKind::Interior) {
          const double w = hi == 1 ? F.fx[f] : 1.0 - F.fx[f];
          const double a = (w * D[c] + (1.0 - w) * D[nb]) * F.gcoef[f];
          coef = a;
          ap += a;
        } else if (F.kind[f] == FaceKind::Outflow) {
          ap += D[c] * F.gcoef[f];
        }
      });
      Pc.ap[c] = ap;
      rhs[c] = -mres[c];
    }
    std::vector<double>& absm = absm_work;
    absm.resize(nc);
    for (std::size_t c = 0; c < nc; ++c) absm[c] = std::abs(mres[c]);
    const double mass = detail::sum(absm, nt);
    mg.build(Pc, line_dir, nt);
    std::fill(pc.begin(), pc.end(), 0.0);
    const auto st = detail::pcg(Pc, mg, rhs, pc, s.pressure_tolerance, s.pressure_max_iterations,
                                !m.has_outflow, nt);
    pit = st.iterations;
    // Correct fluxes, velocities and pressure.
    for (std::size_t d = 0; d < 3; ++d) {
      const FaceSet& F = m.faces[d];
      const std::size_t nf = F.dims.size();
      const std::size_t stv = m.cells.stride(static_cast<int>(d));
#pragma omp parallel for num_threads(ntc) schedule(static)
      for (std::size_t f = 0; f < nf; ++f) {
        const FaceKind kind = F.kind[f];
        if (kind != FaceKind::Interior && kind != FaceKind::Outflow) continue;
        std::array<std::size_t, 3> a{
            f % static_cast<std::size_t>(F.dims.n[0]),
            (f / static_cast<std::size_t>(F.dims.n[0])) % static_cast<std::size_t>(F.dims.n[1]),
            f / (static_cast<std::size_t>(F.dims.n[0]) * static_cast<std::size_t>(F.dims.n[1]))};
        if (kind == FaceKind::Interior) {
          a[d] -= 1;
          const std::size_t L = a[0] + static_cast<std::size_t>(m.cells.n[0]) *
                                           (a[1] + static_cast<std::size_t>(m.cells.n[1]) * a[2]);
          const double w = F.fx[f];
          const double coef = (w * D[L] + (1.0 - w) * D[L + stv]) * F.gcoef[f];
          flux[d][f] -= coef * (pc[L + stv] - pc[L]);
        } else {
          const bool hi = a[d] > 0;
          if (hi) a[d] -= 1;
          const std::size_t c = a[0] + static_cast<std::size_t>(m.cells.n[0]) *
                                           (a[1] + static_cast<std::size_t>(m.cells.n[1]) * a[2]);
          const double sign = hi ? 1.0 : -1.0;
          flux[d][f] += sign * D[c] * F.gcoef[f] * pc[c];
        }
      }
    }
#pragma omp parallel for num_threads(ntc) schedule(static)
    for (std::size_t c = 0; c < nc; ++c) {
      const auto ijk = m.ijk(c);
      Vec3 g = Vec3::Zero();
      faces_of(c, ijk, [&](std::size_t d, int hi, std::size_t f, std::size_t nb, double sign) {
        const FaceSet& F = m.faces[d];
        const FaceKind kind = F.kind[f];
        if (kind == FaceKind::Degenerate) return;
        const Vec3 So = sign * F.S[f];
        if (kind == FaceKind::Interior) {
          const double w = hi == 1 ? F.fx[f] : 1.0 - F.fx[f];
          g += (w * pc[c] + (1.0 - w) * pc[nb]) * So;
        } else if (kind != FaceKind::Outflow) {
          g += pc[c] * So;
        }
      });
      U[c] -= D[c] / m.vol[c] * g;
    }
    const double ap_relax = alpha_p;
#pragma omp parallel for num_threads(ntc) schedule(static)
    for (std::size_t c = 0; c < nc; ++c) p[c] += ap_relax * pc[c];
    return mass;
  }

  [[nodiscard]] Forces compute_forces() const {
    Forces fo;
    Vec3 fp = Vec3::Zero(), fv = Vec3::Zero();
    const double nu = 1.0 / s.reynolds;
    double area = 0.0;
    // Fixed order: a serial pass over the wall faces (a small fraction of the faces).
    for (std::size_t d = 0; d < 3; ++d) {
      const FaceSet& F = m.faces[d];
      for (int hi = 0; hi < 2; ++hi) {
        const auto ud = d;
        std::array<int, 3> lim = F.dims.n;
        for (int k = 0; k < lim[2]; ++k)
          for (int j = 0; j < lim[1]; ++j)
            for (int i = 0; i < lim[0]; ++i) {
              std::array<int, 3> a{i, j, k};
              if (a[ud] != (hi == 1 ? F.dims.n[ud] - 1 : 0)) continue;
              const std::size_t f = F.index(i, j, k);
              if (F.kind[f] != FaceKind::Wall) continue;
              std::array<int, 3> cidx = a;
              if (hi == 1) cidx[ud] -= 1;
              const std::size_t c = m.cell(cidx[0], cidx[1], cidx[2]);
              const Vec3 So = (hi == 1 ? 1.0 : -1.0) * F.S[f];
              const double A0 = So.norm();
              const Vec3 n = So / A0;
              const double dn = std::max((F.xf[f] - m.xc[c]).dot(n), 1e-14);
              const Vec3 ut = U[c] - U[c].dot(n) * n;
              fp += p[c] * So;
              fv += nu * A0 / dn * ut;
              area += A0;
            }
      }
    }
    fo.s0 = area * m.lref * m.lref;
    if (area > 0.0) {
      const double q = 0.5 * area;
      fo.pressure = fp / q;
      fo.friction = fv / q;
      fo.total = fo.pressure + fo.friction;
      fo.ct = fo.total.x();
      fo.cf = fo.friction.x();
      fo.cp = fo.pressure.x();
    }
    return fo;
  }

  void check_divergence(int it, double mass) const {
    std::size_t worst = 0;
    double umax = -1.0;
    bool bad = false;
    for (std::size_t c = 0; c < nc; ++c) {
      const double un = U[c].norm();
      if (!std::isfinite(un) || !std::isfinite(p[c])) {
        worst = c;
        bad = true;
        break;
      }
      if (un > umax) {
        umax = un;
        worst = c;
      }
    }
    const double limit = 50.0;
    if (bad || umax > limit || !std::isfinite(mass)) {
      const std::string what =
          bad ? "a non-finite velocity or pressure" : "|u|/U0 = " + std::to_string(umax);
      throw DivergenceError("RANS diverged at iteration " + std::to_string(it) + ": " + what +
                                " in " + cell_text(m, worst) +
                                "; lower the velocity relaxation or check the grid there",
                            it, m.ijk(worst));
    }
  }

  bool converged() const {
    if (history.empty() || iterations < s.min_iterations) return false;
    const IterationRecord& r = history.back();
    if (!(r.mass < s.residual_drop && r.momentum[0] < s.residual_drop &&
          r.momentum[1] < s.residual_drop && r.momentum[2] < s.residual_drop))
      return false;
    if (s0 <= 0.0) return true;
    const std::size_t n = history.size();
    const std::size_t w = std::max<std::size_t>(10, n / 10);
    if (n < w) return false;
    double lo = 1e300, hi = -1e300, mean = 0.0;
    for (std::size_t i = n - w; i < n; ++i) {
      lo = std::min(lo, history[i].ct);
      hi = std::max(hi, history[i].ct);
      mean += history[i].ct;
    }
    mean /= static_cast<double>(w);
    return (hi - lo) <= s.force_tolerance * std::abs(mean);
  }

  void iterate() {
    compute_gradients();
    if (s.model == TurbulenceModel::BaldwinLomax &&
        (s.eddy_viscosity_freeze <= 0 || iterations < s.eddy_viscosity_freeze)) {
      detail::baldwin_lomax(m, walls, U, gradU, s, nut, nt);
    }
    detail::SstResiduals tres;
    if (s.model == TurbulenceModel::KOmegaSST &&
        (s.eddy_viscosity_freeze <= 0 || iterations < s.eddy_viscosity_freeze)) {
      tres = detail::sst_step(m, s, wdist, flux, gradU, line_dir, At, kt, om, nut, nt);
    }
    const double nu = 1.0 / s.reynolds;
#pragma omp parallel for num_threads(ntc) schedule(static)
    for (std::size_t c = 0; c < nc; ++c) mu[c] = nu + nut[c];

    std::array<std::vector<double>, 3>& rhs = mom_rhs;
    for (std::size_t q = 0; q < 3; ++q) {
      rhs[q].resize(nc);
      mom_res[q].resize(nc);
      ap_mom[q].resize(nc);
    }
    assemble_momentum(rhs);
    std::array<double, 3> mom{};
    std::vector<double>& x = sweep_x;
    x.resize(nc);
    for (std::size_t q = 0; q < 3; ++q) {
      std::swap(A.ap, ap_mom[q]);  // this component's diagonal (see assemble_momentum)
      for (std::size_t c = 0; c < nc; ++c) x[c] = U[c][static_cast<Eigen::Index>(q)];
      mom[q] = detail::sum(mom_res[q], nt);
      for (int sw = 0; sw < s.momentum_sweeps; ++sw) {
        detail::line_sweep(A, line_dir, rhs[q], x, false, nt);
        detail::line_sweep(A, line_dir, rhs[q], x, true, nt);
      }
      std::swap(A.ap, ap_mom[q]);
      for (std::size_t c = 0; c < nc; ++c) U[c][static_cast<Eigen::Index>(q)] = x[c];
    }
    face_fluxes();
    std::vector<double>& pc = pc_work;
    pc.assign(nc, 0.0);
    int pit = 0;
    const double mass = pressure_correction(pc, pit);

    ++iterations;
    if (iterations <= 5) {
      residual_scale[0] = std::max(residual_scale[0], mass);
      for (std::size_t q = 0; q < 3; ++q)
        residual_scale[q + 1] = std::max(residual_scale[q + 1], mom[q]);
      turbulence_scale[0] = std::max(turbulence_scale[0], tres.k);
      turbulence_scale[1] = std::max(turbulence_scale[1], tres.omega);
    }
    IterationRecord rec;
    rec.iteration = iterations;
    auto norm = [](double v, double scale) { return scale > 0.0 ? v / scale : v; };
    rec.mass = norm(mass, residual_scale[0]);
    for (std::size_t q = 0; q < 3; ++q) rec.momentum[q] = norm(mom[q], residual_scale[q + 1]);
    rec.turbulence = {norm(tres.k, turbulence_scale[0]), norm(tres.omega, turbulence_scale[1])};
    const Forces f = compute_forces();
    rec.ct = f.ct;
    rec.cf = f.cf;
    rec.cp = f.cp;
    rec.pressure_iterations = pit;
    rec.pressure_relaxation = alpha_p;
    history.push_back(rec);
    check_divergence(iterations, mass);
  }
};

Solver::Solver(const grid::StructuredGrid& grid, Settings settings)
    : impl_(std::make_unique<Impl>()) {
  Impl& I = *impl_;
  if (!(std::isfinite(settings.reynolds) && settings.reynolds >= 1.0 && settings.reynolds <= 1e10))
    throw SetupError("Reynolds number " + std::to_string(settings.reynolds) +
                     " is outside 1 … 1e10");
  if (settings.max_iterations < 0 || settings.max_iterations > 10000000)
    throw SetupError("max_iterations " + std::to_string(settings.max_iterations) +
                     " is outside 0 … 1e7");
  if (!(settings.velocity_relaxation > 0.0 && settings.velocity_relaxation <= 1.0))
    throw SetupError("velocity_relaxation must be in (0, 1]");
  if (settings.pressure_relaxation &&
      !(*settings.pressure_relaxation > 0.0 && *settings.pressure_relaxation <= 1.0))
    throw SetupError("pressure_relaxation must be in (0, 1]");
  if (!(settings.stall_pressure_relaxation > 0.0 && settings.stall_pressure_relaxation <= 1.0))
    throw SetupError("stall_pressure_relaxation must be in (0, 1]");
  if (!(settings.min_pressure_relaxation > 0.0 && settings.min_pressure_relaxation <= 1.0))
    throw SetupError("min_pressure_relaxation must be in (0, 1]");
  {
    const StallRule& r = settings.pressure_stall;
    if (!(r.start >= 1 && r.window >= 1 && r.level >= 0.0 && r.progress > 0.0))
      throw SetupError("pressure_stall needs start >= 1, window >= 1, level >= 0, progress > 0");
  }
  if (!(settings.bl_relaxation > 0.0 && settings.bl_relaxation <= 1.0))
    throw SetupError("bl_relaxation must be in (0, 1]");
  if (!(settings.bl_peak_band >= 0.0 && settings.bl_peak_band < 0.5))
    throw SetupError("bl_peak_band must be in [0, 0.5)");
  if (!(settings.bl_peak_fraction >= 0.0 && settings.bl_peak_fraction <= 0.75))
    throw SetupError("bl_peak_fraction must be in [0, 0.75]");
  if (settings.threads < 0) throw SetupError("threads must be >= 0 (0 = all)");
  if (settings.model == TurbulenceModel::KOmegaSST) {
    if (!(settings.sst_freestream_intensity > 0.0 && settings.sst_freestream_intensity <= 0.2))
      throw SetupError("sst_freestream_intensity (Tu) must be in (0, 0.2]; 0.01 = 1 % is usual");
    if (!(settings.sst_freestream_viscosity_ratio > 0.0 &&
          settings.sst_freestream_viscosity_ratio <= 1e4))
      throw SetupError("sst_freestream_viscosity_ratio (nu_t/nu) must be in (0, 1e4]");
    if (!(settings.sst_relaxation > 0.0 && settings.sst_relaxation <= 1.0))
      throw SetupError("sst_relaxation must be in (0, 1]");
  }
  grid::validate_layout(grid);
  I.s = std::move(settings);
  I.alpha_p = I.s.pressure_relaxation.value_or(1.0);
  if (!I.s.implicit_symmetry)  // the model's default (solver.hpp)
    I.s.implicit_symmetry = I.s.model == TurbulenceModel::KOmegaSST;
  I.nt = I.s.threads > 0 ? I.s.threads : omp_get_max_threads();
  const Vec3 freestream = I.freestream_at(Vec3::Zero());
  I.m = detail::build_mesh(grid, freestream);
  I.grid = grid;
  I.nc = I.m.cells.size();
  I.ntc = detail::threads_for(I.nc, I.nt);
  const double L = I.m.lref;
  I.centres_m.resize(I.nc);
  I.volumes_m.resize(I.nc);
  for (std::size_t c = 0; c < I.nc; ++c) {
    I.centres_m[c] = I.m.xc[c] * L;
    I.volumes_m[c] = I.m.vol[c] * L * L * L;
  }
  for (std::size_t d = 0; d < 3; ++d) {
    const FaceSet& F = I.m.faces[d];
    I.inflow_u[d].assign(F.dims.size(), Vec3::Zero());
    for (std::size_t f = 0; f < F.dims.size(); ++f)
      if (F.kind[f] == FaceKind::Inflow) I.inflow_u[d][f] = I.freestream_at(F.xf[f]);
    I.flux[d].assign(F.dims.size(), 0.0);
  }
  I.U.assign(I.nc, Vec3::Zero());
  for (std::size_t c = 0; c < I.nc; ++c) I.U[c] = I.freestream_at(I.m.xc[c]);
  I.p.assign(I.nc, 0.0);
  I.nut.assign(I.nc, 0.0);
  I.gradU.assign(I.nc, Mat3::Zero());
  I.gradp.assign(I.nc, Vec3::Zero());
  I.D.assign(I.nc, 0.0);
  I.mu.assign(I.nc, 1.0 / I.s.reynolds);
  I.A.resize(I.m.cells);
  I.Pc.resize(I.m.cells);
  // Initial fluxes from the initial velocity (no pressure terms).
  for (std::size_t d = 0; d < 3; ++d) {
    const FaceSet& F = I.m.faces[d];
    for (std::size_t f = 0; f < F.dims.size(); ++f) {
      if (F.kind[f] == FaceKind::Interior || F.kind[f] == FaceKind::Outflow ||
          F.kind[f] == FaceKind::Inflow)
        I.flux[d][f] = I.freestream_at(F.xf[f]).dot(F.S[f]);
    }
  }
  // Line relaxation along the direction of strongest coupling (the wall-normal one on ship grids).
  std::array<double, 3> strength{};
  for (std::size_t d = 0; d < 3; ++d) {
    const FaceSet& F = I.m.faces[d];
    double sm = 0.0;
    std::size_t n = 0;
    for (std::size_t f = 0; f < F.dims.size(); ++f)
      if (F.kind[f] == FaceKind::Interior) {
        sm += std::log(F.gcoef[f] + 1e-300);
        ++n;
      }
    strength[d] = n > 0 ? sm / static_cast<double>(n) : -1e300;
  }
  I.line_dir =
      static_cast<int>(std::max_element(strength.begin(), strength.end()) - strength.begin());
  I.walls = detail::build_wall_lines(I.m);
  if (I.s.model == TurbulenceModel::KOmegaSST) {
    I.wdist = detail::wall_distance(I.m, grid, I.nt);
    const auto inf = detail::sst_freestream(I.s);
    I.kt.assign(I.nc, inf[0]);
    I.om.assign(I.nc, inf[1]);
    I.nut.assign(I.nc, inf[0] / inf[1]);
    I.At.resize(I.m.cells);
  }
  I.s0 = I.compute_forces().s0;
}

Solver::~Solver() = default;
Solver::Solver(Solver&&) noexcept = default;
Solver& Solver::operator=(Solver&&) noexcept = default;

std::size_t Solver::cell_count() const {
  return impl_->nc;
}
std::array<int, 3> Solver::cell_dims() const {
  return impl_->m.cells.n;
}
std::span<const Eigen::Vector3d> Solver::cell_centres() const {
  return impl_->centres_m;
}
std::span<const double> Solver::cell_volumes() const {
  return impl_->volumes_m;
}
std::span<const Eigen::Vector3d> Solver::cell_velocities() const {
  return impl_->U;
}
std::span<const double> Solver::cell_pressures() const {
  return impl_->p;
}
std::span<const double> Solver::eddy_viscosity() const {
  return impl_->nut;
}
const Settings& Solver::settings() const {
  return impl_->s;
}
double Solver::pressure_relaxation() const {
  return impl_->alpha_p;
}
int Solver::pressure_relaxation_drop() const {
  return impl_->alpha_p_drop;
}
int Solver::divergence_restarts() const {
  return impl_->divergence_restarts;
}
std::span<const double> Solver::turbulent_kinetic_energy() const {
  return impl_->kt;
}
std::span<const double> Solver::specific_dissipation() const {
  return impl_->om;
}
std::span<const double> Solver::wall_distance() const {
  return impl_->wdist;
}

void Solver::set_body_force(std::vector<Eigen::Vector3d> f) {
  if (!f.empty() && f.size() != impl_->nc)
    throw SetupError("body force has " + std::to_string(f.size()) + " cells, the grid " +
                     std::to_string(impl_->nc));
  for (const auto& v : f)
    if (!v.allFinite()) throw SetupError("body force contains a non-finite value");
  impl_->body = std::move(f);
}

RunReport Solver::run(int max_iterations) {
  Impl& I = *impl_;
  if (max_iterations < 0) throw SetupError("run(): negative iteration count");
  RunReport rep;
  const std::size_t first = I.history.size();
  // Automatic relaxation: where this call starts again, at half the pressure relaxation, if it
  // diverges (a fast blow-up the stall rule cannot see; KCS's stern cap, docs/rans.md).
  std::optional<State> start;
  if (!I.s.pressure_relaxation && 0.5 * I.alpha_p >= I.s.min_pressure_relaxation) start = state();
  for (int it = 0; it < max_iterations; ++it) {
    try {
      I.iterate();
    } catch (const DivergenceError& e) {
      const double next = 0.5 * I.alpha_p;
      if (!start || next < I.s.min_pressure_relaxation) {
        if (I.divergence_restarts == 0) throw;
        throw DivergenceError(std::string(e.what()) + " (after " +
                                  std::to_string(I.divergence_restarts) +
                                  " restart(s) at a lower pressure relaxation, the last at " +
                                  std::to_string(I.alpha_p) + ")",
                              e.iteration(), e.cell());
      }
      const int restarts = I.divergence_restarts + 1;
      set_state(*start);
      I.alpha_p_cap = next;
      I.alpha_p = next;
      I.divergence_restarts = restarts;
      const int done = rep.divergence_restarts + 1;
      rep = RunReport{};
      rep.divergence_restarts = done;
      it = -1;
      continue;
    }
    ++rep.iterations;
    if (I.converged()) {
      rep.converged = true;
      break;
    }
    // Automatic pressure relaxation: give up on 1 once, when continuity stalls (docs/rans.md).
    if (!I.s.pressure_relaxation && I.alpha_p_drop == 0 &&
        continuity_stalled(I.history, I.s.pressure_stall)) {
      I.alpha_p = std::min(I.s.stall_pressure_relaxation, I.alpha_p_cap);
      I.alpha_p_drop = I.iterations;
      rep.pressure_relaxation_drop = I.iterations;
    }
  }
  if (rep.iterations == 0) rep.converged = I.converged();
  I.compute_gradients();
  rep.total_iterations = I.iterations;
  rep.history.assign(I.history.begin() + static_cast<std::ptrdiff_t>(first), I.history.end());
  return rep;
}

Forces Solver::forces() const {
  return impl_->compute_forces();
}

WallStatistics Solver::wall_statistics() const {
  WallStatistics w;
  const auto yp = detail::wall_yplus(impl_->m, impl_->walls, impl_->U, impl_->s.reynolds);
  for (const auto& e : yp) {
    w.yplus_mean += e.yplus;
    w.yplus_max = std::max(w.yplus_max, e.yplus);
  }
  w.wall_faces = yp.size();
  if (!yp.empty()) w.yplus_mean /= static_cast<double>(yp.size());
  return w;
}

Eigen::Vector3d Solver::velocity_at(const Eigen::Vector3d& x) const {
  const Impl& I = *impl_;
  const Vec3 xn = x / I.m.lref;
  std::size_t best = 0;
  double bd = std::numeric_limits<double>::infinity();
  for (std::size_t c = 0; c < I.nc; ++c) {
    const double d2 = (I.m.xc[c] - xn).squaredNorm();
    if (d2 < bd) {
      bd = d2;
      best = c;
    }
  }
  return I.U[best] + I.gradU[best] * (xn - I.m.xc[best]);
}

std::vector<BaldwinLomaxLine> Solver::baldwin_lomax_lines() const {
  const Impl& I = *impl_;
  Settings s = I.s;
  s.bl_relaxation = 1.0;
  std::vector<double> nut = I.nut;
  std::vector<BaldwinLomaxLine> out;
  detail::baldwin_lomax(I.m, I.walls, I.U, I.gradU, s, nut, 1, &out);
  return out;
}

WakeField Solver::nominal_wake(const WakeSpec& spec) const {
  if (!(spec.radius > spec.hub_radius && spec.hub_radius >= 0.0 && spec.radial > 0 &&
        spec.angular > 0))
    throw SetupError("wake disk needs radius > hub radius >= 0 and positive radial/angular counts");
  WakeField w;
  double area = 0.0, sum = 0.0;
  const double dr = (spec.radius - spec.hub_radius) / spec.radial;
  const double dt = 2.0 * M_PI / spec.angular;
  for (int ir = 0; ir < spec.radial; ++ir)
    for (int it = 0; it < spec.angular; ++it) {
      WakeSample sm;
      sm.r = spec.hub_radius + (ir + 0.5) * dr;
      sm.theta = (it + 0.5) * dt;
      sm.position =
          Vec3(spec.x, spec.y + sm.r * std::sin(sm.theta), spec.z + sm.r * std::cos(sm.theta));
      sm.velocity = velocity_at(sm.position);
      const double a = sm.r * dr * dt;
      area += a;
      sum += a * sm.velocity.x();
      w.samples.push_back(sm);
    }
  w.mean_axial = sum / area;
  return w;
}

State Solver::state() const {
  const Impl& I = *impl_;
  State st;
  st.velocity = I.U;
  st.pressure = I.p;
  st.eddy_viscosity = I.nut;
  st.turbulent_kinetic_energy = I.kt;
  st.specific_dissipation = I.om;
  st.turbulence_scale = I.turbulence_scale;
  st.face_flux = I.flux;
  st.residual_scale = I.residual_scale;
  st.iterations = I.iterations;
  st.history = I.history;
  st.pressure_relaxation = I.alpha_p;
  st.pressure_relaxation_drop = I.alpha_p_drop;
  st.pressure_relaxation_cap = I.alpha_p_cap < 1.0 ? I.alpha_p_cap : 0.0;
  st.divergence_restarts = I.divergence_restarts;
  return st;
}

void Solver::set_state(State st) {
  Impl& I = *impl_;
  if (st.velocity.size() != I.nc || st.pressure.size() != I.nc || st.eddy_viscosity.size() != I.nc)
    throw SetupError("state has " + std::to_string(st.velocity.size()) + " cells, this solver " +
                     std::to_string(I.nc));
  for (std::size_t d = 0; d < 3; ++d)
    if (st.face_flux[d].size() != I.m.faces[d].dims.size())
      throw SetupError("state face fluxes do not match the grid");
  const bool sst = I.s.model == TurbulenceModel::KOmegaSST;
  if (sst && !st.turbulent_kinetic_energy.empty() &&
      (st.turbulent_kinetic_energy.size() != I.nc || st.specific_dissipation.size() != I.nc))
    throw SetupError("state k/omega fields do not match the grid");
  if (sst && st.turbulent_kinetic_energy.empty()) {
    // A state from another model: k and omega start from the free stream, nu_t from them.
    const auto inf = detail::sst_freestream(I.s);
    st.turbulent_kinetic_energy.assign(I.nc, inf[0]);
    st.specific_dissipation.assign(I.nc, inf[1]);
  }
  if (!sst) {
    st.turbulent_kinetic_energy.clear();
    st.specific_dissipation.clear();
  }
  I.kt = std::move(st.turbulent_kinetic_energy);
  I.om = std::move(st.specific_dissipation);
  I.turbulence_scale = st.turbulence_scale;
  I.U = std::move(st.velocity);
  I.p = std::move(st.pressure);
  I.nut = std::move(st.eddy_viscosity);
  I.flux = std::move(st.face_flux);
  I.residual_scale = st.residual_scale;
  I.iterations = st.iterations;
  I.history = std::move(st.history);
  // An explicit pressure relaxation stays as set; the automatic one continues where the state was.
  if (!I.s.pressure_relaxation) {
    I.alpha_p_drop = std::max(st.pressure_relaxation_drop, 0);
    I.alpha_p_cap = st.pressure_relaxation_cap > 0.0 ? st.pressure_relaxation_cap : 1.0;
    I.divergence_restarts = std::max(st.divergence_restarts, 0);
    I.alpha_p = std::min(I.alpha_p_drop > 0 ? I.s.stall_pressure_relaxation : 1.0, I.alpha_p_cap);
  }
  I.compute_gradients();
}

}  // namespace hullopt::rans

namespace hullopt::rans {

void Solver::write_vtk(const std::filesystem::path& file) const {
  const Impl& I = *impl_;
  std::vector<detail::CellArray> arrays;
  detail::CellArray vel{"velocity", 3, {}}, pr{"pressure", 1, {}}, cp{"cp", 1, {}},
      nu{"eddy_viscosity_ratio", 1, {}};
  for (std::size_t c = 0; c < I.nc; ++c) {
    for (int q = 0; q < 3; ++q) vel.values.push_back(I.U[c][q]);
    pr.values.push_back(I.p[c]);
    cp.values.push_back(2.0 * I.p[c]);
    nu.values.push_back(I.nut[c] * I.s.reynolds);
  }
  // Wall quantities on the cells next to a wall (zero elsewhere).
  detail::CellArray yp{"yplus", 1, std::vector<double>(I.nc, 0.0)};
  detail::CellArray tw{"wall_shear_stress", 3, std::vector<double>(3 * I.nc, 0.0)};
  detail::CellArray cps{"surface_cp", 1, std::vector<double>(I.nc, 0.0)};
  for (const auto& w : detail::wall_yplus(I.m, I.walls, I.U, I.s.reynolds)) {
    yp.values[w.cell] = w.yplus;
    for (int q = 0; q < 3; ++q) tw.values[3 * w.cell + static_cast<std::size_t>(q)] = w.tau[q];
    cps.values[w.cell] = 2.0 * I.p[w.cell];
  }
  // Continuity error of the current face fluxes per unit volume (sum F / V, i.e. div u): where
  // the pressure-velocity coupling struggles (docs/rans.md, "The fine O-O grid").
  detail::CellArray mi{"mass_imbalance", 1, std::vector<double>(I.nc, 0.0)};
  I.imbalance(mi.values);
  for (std::size_t c = 0; c < I.nc; ++c) mi.values[c] /= I.m.vol[c];
  arrays = {std::move(vel), std::move(pr), std::move(cp),  std::move(nu),
            std::move(yp),  std::move(tw), std::move(cps), std::move(mi)};
  if (!I.kt.empty()) {
    arrays.push_back({"turbulent_kinetic_energy", 1, I.kt});
    arrays.push_back({"specific_dissipation", 1, I.om});
    arrays.push_back({"wall_distance", 1, I.wdist});
  }
  detail::write_vts(I.grid, file, arrays);
}

}  // namespace hullopt::rans
