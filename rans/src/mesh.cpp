#include "mesh.hpp"

#include <Eigen/Geometry>

#include <cmath>
#include <string>

#include "hullopt/rans/solver.hpp"

namespace hullopt::rans::detail {

namespace {

// Area vector of a quadrilateral p0 p1 p2 p3 (half the cross product of the diagonals).
Eigen::Vector3d quad_area(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
                          const Eigen::Vector3d& p2, const Eigen::Vector3d& p3) {
  return 0.5 * (p2 - p0).cross(p3 - p1);
}

grid::Side side_of(int d, int hi) {
  return static_cast<grid::Side>(2 * d + hi);
}

}  // namespace

Mesh build_mesh(const grid::StructuredGrid& grid, const Eigen::Vector3d& freestream) {
  Mesh m;
  m.lref = grid.lpp > 0.0 && std::isfinite(grid.lpp) ? grid.lpp : 1.0;
  const double inv = 1.0 / m.lref;
  m.cells.n = {grid.ni - 1, grid.nj - 1, grid.nk - 1};
  auto P = [&](int i, int j, int k) -> Eigen::Vector3d { return grid.point(i, j, k) * inv; };
  const std::size_t nc = m.cells.size();

  // Faces with their orientation towards +d for a right-handed (i, j, k) grid.
  for (int d = 0; d < 3; ++d) {
    FaceSet& F = m.faces[static_cast<std::size_t>(d)];
    F.dims = m.cells;
    F.dims.n[static_cast<std::size_t>(d)] += 1;
    const std::size_t nf = F.dims.size();
    F.S.resize(nf);
    F.xf.resize(nf);
    F.fx.assign(nf, 0.5);
    F.gcoef.assign(nf, 0.0);
    F.kind.assign(nf, FaceKind::Interior);
    for (int k = 0; k < F.dims.n[2]; ++k)
      for (int j = 0; j < F.dims.n[1]; ++j)
        for (int i = 0; i < F.dims.n[0]; ++i) {
          std::array<Eigen::Vector3d, 4> q;
          if (d == 0)
            q = {P(i, j, k), P(i, j + 1, k), P(i, j + 1, k + 1), P(i, j, k + 1)};
          else if (d == 1)
            q = {P(i, j, k), P(i, j, k + 1), P(i + 1, j, k + 1), P(i + 1, j, k)};
          else
            q = {P(i, j, k), P(i + 1, j, k), P(i + 1, j + 1, k), P(i, j + 1, k)};
          const std::size_t f = F.index(i, j, k);
          F.S[f] = quad_area(q[0], q[1], q[2], q[3]);
          F.xf[f] = 0.25 * (q[0] + q[1] + q[2] + q[3]);
        }
  }

  // Cell centres (vertex average) and volumes (divergence theorem over the six faces).
  m.xc.resize(nc);
  m.vol.resize(nc);
  for (int k = 0; k < m.cells.n[2]; ++k)
    for (int j = 0; j < m.cells.n[1]; ++j)
      for (int i = 0; i < m.cells.n[0]; ++i) {
        Eigen::Vector3d x = Eigen::Vector3d::Zero();
        for (int c = 0; c < 8; ++c) x += P(i + (c & 1), j + ((c >> 1) & 1), k + ((c >> 2) & 1));
        const std::size_t c = m.cell(i, j, k);
        m.xc[c] = x / 8.0;
        double v = 0.0;
        for (std::size_t d = 0; d < 3; ++d) {
          const FaceSet& F = m.faces[d];
          std::array<int, 3> lo{i, j, k}, hi{i, j, k};
          hi[d] += 1;
          const std::size_t fl = F.index(lo[0], lo[1], lo[2]), fh = F.index(hi[0], hi[1], hi[2]);
          v += F.xf[fh].dot(F.S[fh]) - F.xf[fl].dot(F.S[fl]);
        }
        m.vol[c] = v / 3.0;
      }
  // A left-handed block (e.g. i aft, j port to starboard, k outward under the keel) has all volumes
  // negative: flip every area vector so that S points towards +d with positive volumes.
  std::size_t negative = 0;
  for (double v : m.vol) negative += v < 0.0 ? 1 : 0;
  if (negative * 2 > nc) {
    for (auto& F : m.faces)
      for (auto& s : F.S) s = -s;
    for (auto& v : m.vol) v = -v;
  }
  double vmax = 0.0;
  for (double v : m.vol) vmax = std::max(vmax, v);
  for (std::size_t c = 0; c < nc; ++c)
    if (!(m.vol[c] > 1e-12 * vmax)) {
      const auto ijk = m.ijk(c);
      throw SetupError("grid cell (" + std::to_string(ijk[0]) + ", " + std::to_string(ijk[1]) +
                       ", " + std::to_string(ijk[2]) + ") has a non-positive volume (" +
                       std::to_string(m.vol[c] * std::pow(m.lref, 3)) +
                       " m^3): the grid folds over itself; regenerate or smooth it");
    }

  // Interpolation weights, geometric diffusion coefficients and boundary kinds.
  for (int d = 0; d < 3; ++d) {
    FaceSet& F = m.faces[static_cast<std::size_t>(d)];
    const auto ud = static_cast<std::size_t>(d);
    for (int k = 0; k < F.dims.n[2]; ++k)
      for (int j = 0; j < F.dims.n[1]; ++j)
        for (int i = 0; i < F.dims.n[0]; ++i) {
          const std::size_t f = F.index(i, j, k);
          std::array<int, 3> a{i, j, k};
          const int t = a[ud];
          const double area = F.S[f].norm();
          const double scale = std::cbrt(vmax);
          const bool degenerate = !(area > 1e-12 * scale * scale);
          if (t > 0 && t < m.cells.n[ud]) {
            std::array<int, 3> l = a;
            l[ud] -= 1;
            const Eigen::Vector3d& xl = m.xc[m.cell(l[0], l[1], l[2])];
            const Eigen::Vector3d& xu = m.xc[m.cell(a[0], a[1], a[2])];
            const double dl = (F.xf[f] - xl).norm(), du = (xu - F.xf[f]).norm();
            F.fx[f] = du / std::max(dl + du, 1e-300);
            const Eigen::Vector3d dd = xu - xl;
            const double sd = std::max(F.S[f].dot(dd), 0.05 * area * dd.norm());
            F.gcoef[f] = degenerate ? 0.0 : area * area / sd;
            F.kind[f] = degenerate ? FaceKind::Degenerate : FaceKind::Interior;
            continue;
          }
          // Boundary face: which side, which tag.
          const int hi = t == 0 ? 0 : 1;
          std::array<int, 3> cidx = a;
          if (hi == 1) cidx[ud] -= 1;
          const std::size_t c = m.cell(cidx[0], cidx[1], cidx[2]);
          const grid::Side side = side_of(d, hi);
          int pa = 0, pb = 0;
          if (d == 0) {
            pa = j;
            pb = k;
          } else if (d == 1) {
            pa = i;
            pb = k;
          } else {
            pa = i;
            pb = j;
          }
          const grid::Boundary tag = grid.tag(side, pa, pb);
          const Eigen::Vector3d Sout = hi == 1 ? F.S[f] : Eigen::Vector3d(-F.S[f]);
          const Eigen::Vector3d db = F.xf[f] - m.xc[c];
          const double sd = std::max(Sout.dot(db), 0.05 * area * db.norm());
          F.gcoef[f] = degenerate ? 0.0 : area * area / std::max(sd, 1e-300);
          F.fx[f] = 1.0;
          FaceKind kind = FaceKind::Degenerate;
          switch (tag) {
            case grid::Boundary::Wall:
              kind = FaceKind::Wall;
              break;
            case grid::Boundary::Symmetry:
              kind = FaceKind::Symmetry;
              break;
            case grid::Boundary::Inflow:
              kind = FaceKind::Inflow;
              break;
            case grid::Boundary::Outflow:
              kind = FaceKind::Outflow;
              break;
            case grid::Boundary::FarField:
              kind = freestream.dot(Sout) < 0.0 ? FaceKind::Inflow : FaceKind::Outflow;
              break;
            case grid::Boundary::Polar:
              kind = FaceKind::Degenerate;
              break;
            case grid::Boundary::Interior:
              throw SetupError("grid face " + std::to_string(pa) + ", " + std::to_string(pb) +
                               " on side " + std::string(grid::to_string(side)) +
                               " is tagged interior (a block cut); the solver needs every block "
                               "side tagged as a "
                               "boundary (wall, symmetry, inflow, outflow, farfield or polar)");
          }
          if (degenerate) kind = FaceKind::Degenerate;
          F.kind[f] = kind;
          if (kind == FaceKind::Outflow) m.has_outflow = true;
        }
  }
  return m;
}

}  // namespace hullopt::rans::detail
