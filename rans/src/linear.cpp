#include "linear.hpp"

#include <algorithm>
#include <cmath>

namespace hullopt::rans::detail {

namespace {

constexpr std::size_t kBlock = 4096;

std::array<int, 3> coords(const Dims& d, std::size_t c) {
  const auto n0 = static_cast<std::size_t>(d.n[0]);
  const auto n1 = static_cast<std::size_t>(d.n[1]);
  return {static_cast<int>(c % n0), static_cast<int>((c / n0) % n1),
          static_cast<int>(c / (n0 * n1))};
}

// Thomas algorithm on one line; scratch holds 2 m doubles.
void solve_line(const Stencil& A, int dir, std::span<const double> b, std::span<double> x,
                std::size_t base, const std::array<int, 3>& start, std::vector<double>& scratch) {
  const int m = A.dims.n[static_cast<std::size_t>(dir)];
  const std::size_t s = A.dims.stride(dir);
  scratch.resize(2 * static_cast<std::size_t>(m));
  double* cp = scratch.data();
  double* dp = scratch.data() + m;
  std::array<std::size_t, 3> strides{A.dims.stride(0), A.dims.stride(1), A.dims.stride(2)};
  for (int t = 0; t < m; ++t) {
    const std::size_t c = base + static_cast<std::size_t>(t) * s;
    double rhs = b[c];
    for (int e = 0; e < 3; ++e) {
      if (e == dir) continue;
      const auto ue = static_cast<std::size_t>(e);
      const int coord = start[ue];
      if (coord > 0) rhs += A.lo[ue][c] * x[c - strides[ue]];
      if (coord < A.dims.n[ue] - 1) rhs += A.hi[ue][c] * x[c + strides[ue]];
    }
    const double sub = t > 0 ? -A.lo[static_cast<std::size_t>(dir)][c] : 0.0;
    const double sup = t < m - 1 ? -A.hi[static_cast<std::size_t>(dir)][c] : 0.0;
    const double denom = A.ap[c] - (t > 0 ? sub * cp[t - 1] : 0.0);
    if (!(std::abs(denom) > 1e-300)) {  // singular coarsest line of a pure-Neumann system
      cp[t] = 0.0;
      dp[t] = 0.0;
      continue;
    }
    cp[t] = sup / denom;
    dp[t] = (rhs - (t > 0 ? sub * dp[t - 1] : 0.0)) / denom;
  }
  for (int t = m - 1; t >= 0; --t) {
    const std::size_t c = base + static_cast<std::size_t>(t) * s;
    x[c] = dp[t] - (t < m - 1 ? cp[t] * x[c + s] : 0.0);
  }
}

// The same Thomas algorithm on all lines of one colour in one plane o = const of the direction
// `od` (neither dir nor 0): the lines run along dir (> 0), side by side in i, so the inner loop
// over i walks memory contiguously instead of striding along each line in turn. Lines of one
// colour do not couple, so the arithmetic of each line, and the result, are those of solve_line.
// scratch holds 2 m (n0 / 2 + 1) doubles.
void solve_plane(const Stencil& A, int dir, int od, int o, int colour, std::span<const double> b,
                 std::span<double> x, std::vector<double>& scratch) {
  const Dims& d = A.dims;
  const auto udir = static_cast<std::size_t>(dir), uod = static_cast<std::size_t>(od);
  const int m = d.n[udir];
  const int n0 = d.n[0];
  const std::size_t s = d.stride(dir), so = d.stride(od);
  const int i0 = (colour ^ o) & 1;  // chessboard colour of line (i, o): (i + o) & 1
  if (i0 >= n0) return;
  const auto nl = static_cast<std::size_t>((n0 - i0 + 1) / 2);
  scratch.resize(2 * static_cast<std::size_t>(m) * nl);
  double* cp = scratch.data();
  double* dp = scratch.data() + static_cast<std::size_t>(m) * nl;
  const bool olo = o > 0, ohi = o < d.n[uod] - 1;
  const std::size_t plane = static_cast<std::size_t>(o) * so;
  const double* ap = A.ap.data();
  const double* lo0 = A.lo[0].data();
  const double* hi0 = A.hi[0].data();
  const double* loo = A.lo[uod].data();
  const double* hio = A.hi[uod].data();
  const double* lod = A.lo[udir].data();
  const double* hid = A.hi[udir].data();
  const double* bb = b.data();
  double* xx = x.data();
  for (int t = 0; t < m; ++t) {
    const std::size_t row = plane + static_cast<std::size_t>(t) * s;
    double* cpt = cp + static_cast<std::size_t>(t) * nl;
    double* dpt = dp + static_cast<std::size_t>(t) * nl;
    const double* cpp = t > 0 ? cpt - nl : nullptr;
    const double* dpp = t > 0 ? dpt - nl : nullptr;
    for (std::size_t l = 0; l < nl; ++l) {
      const int i = i0 + 2 * static_cast<int>(l);
      const std::size_t c = row + static_cast<std::size_t>(i);
      // Same order of additions as solve_line: direction 0 first, then od.
      double rhs = bb[c];
      if (i > 0) rhs += lo0[c] * xx[c - 1];
      if (i < n0 - 1) rhs += hi0[c] * xx[c + 1];
      if (olo) rhs += loo[c] * xx[c - so];
      if (ohi) rhs += hio[c] * xx[c + so];
      const double sub = t > 0 ? -lod[c] : 0.0;
      const double sup = t < m - 1 ? -hid[c] : 0.0;
      const double denom = ap[c] - (t > 0 ? sub * cpp[l] : 0.0);
      if (!(std::abs(denom) > 1e-300)) {
        cpt[l] = 0.0;
        dpt[l] = 0.0;
        continue;
      }
      cpt[l] = sup / denom;
      dpt[l] = (rhs - (t > 0 ? sub * dpp[l] : 0.0)) / denom;
    }
  }
  for (int t = m - 1; t >= 0; --t) {
    const std::size_t row = plane + static_cast<std::size_t>(t) * s;
    const double* cpt = cp + static_cast<std::size_t>(t) * nl;
    const double* dpt = dp + static_cast<std::size_t>(t) * nl;
    for (std::size_t l = 0; l < nl; ++l) {
      const std::size_t c = row + static_cast<std::size_t>(i0) + 2 * l;
      xx[c] = dpt[l] - (t < m - 1 ? cpt[l] * xx[c + s] : 0.0);
    }
  }
}

}  // namespace

void Stencil::resize(const Dims& d) {
  dims = d;
  const std::size_t n = d.size();
  ap.assign(n, 0.0);
  for (auto& v : lo) v.assign(n, 0.0);
  for (auto& v : hi) v.assign(n, 0.0);
}

double dot(std::span<const double> a, std::span<const double> b, int threads) {
  const std::size_t n = a.size();
  const std::size_t nb = (n + kBlock - 1) / kBlock;
  std::vector<double> part(nb, 0.0);
#pragma omp parallel for num_threads(threads_for(n, threads)) schedule(static)
  for (std::size_t blk = 0; blk < nb; ++blk) {
    double s = 0.0;
    const std::size_t e = std::min(n, (blk + 1) * kBlock);
    for (std::size_t i = blk * kBlock; i < e; ++i) s += a[i] * b[i];
    part[blk] = s;
  }
  double s = 0.0;
  for (double p : part) s += p;
  return s;
}

double sum(std::span<const double> a, int threads) {
  const std::size_t n = a.size();
  const std::size_t nb = (n + kBlock - 1) / kBlock;
  std::vector<double> part(nb, 0.0);
#pragma omp parallel for num_threads(threads_for(n, threads)) schedule(static)
  for (std::size_t blk = 0; blk < nb; ++blk) {
    double s = 0.0;
    const std::size_t e = std::min(n, (blk + 1) * kBlock);
    for (std::size_t i = blk * kBlock; i < e; ++i) s += a[i];
    part[blk] = s;
  }
  double s = 0.0;
  for (double p : part) s += p;
  return s;
}

void residual(const Stencil& A, std::span<const double> x, std::span<const double> b,
              std::span<double> r, int threads) {
  // Loops over k, j, i instead of decoding each cell's coordinates; the sum per cell is taken in
  // the same order (centre, then lo/hi of directions 0, 1, 2).
  const Dims& d = A.dims;
  const std::size_t n = d.size();
  const std::size_t s1 = d.stride(1), s2 = d.stride(2);
  const int n0 = d.n[0], n1 = d.n[1], n2 = d.n[2];
  const long planes = static_cast<long>(n1) * n2;
#pragma omp parallel for num_threads(threads_for(n, threads)) schedule(static)
  for (long jk = 0; jk < planes; ++jk) {
    const int j = static_cast<int>(jk % n1), k = static_cast<int>(jk / n1);
    const std::size_t row = static_cast<std::size_t>(jk) * static_cast<std::size_t>(n0);
    const bool jlo = j > 0, jhi = j<n1 - 1, klo = k> 0, khi = k < n2 - 1;
    for (int i = 0; i < n0; ++i) {
      const std::size_t c = row + static_cast<std::size_t>(i);
      double v = b[c] - A.ap[c] * x[c];
      if (i > 0) v += A.lo[0][c] * x[c - 1];
      if (i < n0 - 1) v += A.hi[0][c] * x[c + 1];
      if (jlo) v += A.lo[1][c] * x[c - s1];
      if (jhi) v += A.hi[1][c] * x[c + s1];
      if (klo) v += A.lo[2][c] * x[c - s2];
      if (khi) v += A.hi[2][c] * x[c + s2];
      r[c] = v;
    }
  }
}

void line_sweep(const Stencil& A, int dir, std::span<const double> b, std::span<double> x,
                bool reverse, int threads) {
  const Dims& d = A.dims;
  const int d1 = (dir + 1) % 3, d2 = (dir + 2) % 3;
  const int n1 = d.n[static_cast<std::size_t>(d1)], n2 = d.n[static_cast<std::size_t>(d2)];
  const long lines = static_cast<long>(n1) * n2;
  for (int pass = 0; pass < 2; ++pass) {
    const int colour = reverse ? 1 - pass : pass;
    if (dir != 0) {
      // Lines across the contiguous direction: a plane of them at a time (see solve_plane).
      const int od = dir == 1 ? 2 : 1;
      const int no = d.n[static_cast<std::size_t>(od)];
#pragma omp parallel num_threads(threads_for(d.size(), threads))
      {
        std::vector<double> scratch;
#pragma omp for schedule(static)
        for (int o = 0; o < no; ++o) solve_plane(A, dir, od, o, colour, b, x, scratch);
      }
      continue;
    }
#pragma omp parallel num_threads(threads_for(d.size(), threads))
    {
      std::vector<double> scratch;
#pragma omp for schedule(static)
      for (long l = 0; l < lines; ++l) {
        const int a = static_cast<int>(l % n1), bb = static_cast<int>(l / n1);
        if (((a + bb) & 1) != colour) continue;
        std::array<int, 3> start{};
        start[static_cast<std::size_t>(d1)] = a;
        start[static_cast<std::size_t>(d2)] = bb;
        start[static_cast<std::size_t>(dir)] = 0;
        const std::size_t base = static_cast<std::size_t>(a) * d.stride(d1) +
                                 static_cast<std::size_t>(bb) * d.stride(d2);
        solve_line(A, dir, b, x, base, start, scratch);
      }
    }
  }
}

void Multigrid::build(const Stencil& fine, int line_dir, int threads) {
  dir_ = line_dir;
  threads_ = threads;
  // The hierarchy (sizes, parents) depends on the grid only: set it up on the first call and
  // when the grid changes; later calls only sum the new coefficients into it.
  if (levels_.empty() || levels_[0].A.dims.n != fine.dims.n) {
    levels_.clear();
    levels_.push_back({});
    levels_[0].A.resize(fine.dims);
    while (levels_.size() < 16) {
      const Dims fd = levels_.back().A.dims;
      if (fd.size() <= 64) break;
      Dims cd;
      std::array<int, 3> factor{};
      bool coarsened = false;
      for (std::size_t e = 0; e < 3; ++e) {
        factor[e] = fd.n[e] > 1 ? 2 : 1;
        cd.n[e] = fd.n[e] > 1 ? (fd.n[e] + 1) / 2 : 1;
        coarsened = coarsened || cd.n[e] < fd.n[e];
      }
      if (!coarsened) break;
      std::vector<int> parent(fd.size());
      for (std::size_t c = 0; c < fd.size(); ++c) {
        const auto ijk = coords(fd, c);
        parent[c] =
            ijk[0] / factor[0] + cd.n[0] * (ijk[1] / factor[1] + cd.n[1] * (ijk[2] / factor[2]));
      }
      levels_.back().parent = std::move(parent);
      levels_.back().factor = factor;
      levels_.push_back({});
      levels_.back().A.resize(cd);
    }
    for (auto& L : levels_) {
      L.x.assign(L.A.dims.size(), 0.0);
      L.b.assign(L.A.dims.size(), 0.0);
      L.r.assign(L.A.dims.size(), 0.0);
    }
  }
  {
    Stencil& A0 = levels_[0].A;
    std::copy(fine.ap.begin(), fine.ap.end(), A0.ap.begin());
    for (std::size_t e = 0; e < 3; ++e) {
      std::copy(fine.lo[e].begin(), fine.lo[e].end(), A0.lo[e].begin());
      std::copy(fine.hi[e].begin(), fine.hi[e].end(), A0.hi[e].begin());
    }
  }
  for (std::size_t l = 0; l + 1 < levels_.size(); ++l) {
    const Stencil& F = levels_[l].A;
    Stencil& C = levels_[l + 1].A;
    const Dims& fd = F.dims;
    const Dims& cd = C.dims;
    const std::array<int, 3> factor = levels_[l].factor;
    const std::array<std::size_t, 3> st{fd.stride(0), fd.stride(1), fd.stride(2)};
#pragma omp parallel for num_threads(threads_for(cd.size(), threads)) schedule(static)
    for (std::size_t cc = 0; cc < cd.size(); ++cc) {
      const auto IJK = coords(cd, cc);
      double ap = 0.0;
      std::array<double, 3> lo{}, hi{};
      for (int k = IJK[2] * factor[2]; k < std::min(fd.n[2], (IJK[2] + 1) * factor[2]); ++k)
        for (int j = IJK[1] * factor[1]; j < std::min(fd.n[1], (IJK[1] + 1) * factor[1]); ++j)
          for (int i = IJK[0] * factor[0]; i < std::min(fd.n[0], (IJK[0] + 1) * factor[0]); ++i) {
            const std::size_t c = static_cast<std::size_t>(i) +
                                  st[1] * static_cast<std::size_t>(j) +
                                  st[2] * static_cast<std::size_t>(k);
            const std::array<int, 3> ijk{i, j, k};
            ap += F.ap[c];
            for (std::size_t e = 0; e < 3; ++e) {
              if (ijk[e] > 0) {
                if ((ijk[e] - 1) / factor[e] == IJK[e])
                  ap -= F.lo[e][c];
                else
                  lo[e] += F.lo[e][c];
              }
              if (ijk[e] < fd.n[e] - 1) {
                if ((ijk[e] + 1) / factor[e] == IJK[e])
                  ap -= F.hi[e][c];
                else
                  hi[e] += F.hi[e][c];
              }
            }
          }
      C.ap[cc] = ap;
      for (std::size_t e = 0; e < 3; ++e) {
        C.lo[e][cc] = lo[e];
        C.hi[e][cc] = hi[e];
      }
    }
  }
}

void Multigrid::cycle(std::size_t l) {
  Level& L = levels_[l];
  std::fill(L.x.begin(), L.x.end(), 0.0);
  // Alternating-direction line relaxation (every direction with more than one cell), reversed
  // on the way up so that the V-cycle stays a symmetric operator.
  auto smooth = [&](bool up) {
    std::array<int, 3> order{dir_, (dir_ + 1) % 3, (dir_ + 2) % 3};
    if (up) std::reverse(order.begin(), order.end());
    for (int d : order)
      if (L.A.dims.n[static_cast<std::size_t>(d)] > 1) line_sweep(L.A, d, L.b, L.x, up, threads_);
  };
  if (l + 1 == levels_.size()) {
    for (int s = 0; s < 4; ++s) {
      smooth(false);
      smooth(true);
    }
    return;
  }
  smooth(false);
  residual(L.A, L.x, L.b, L.r, threads_);
  Level& C = levels_[l + 1];
  std::fill(C.b.begin(), C.b.end(), 0.0);
  // Restriction in a fixed order (serial: a cheap pass compared with the smoothing).
  for (std::size_t c = 0; c < L.r.size(); ++c) C.b[static_cast<std::size_t>(L.parent[c])] += L.r[c];
  cycle(l + 1);
  const std::size_t n = L.x.size();
#pragma omp parallel for num_threads(threads_for(n, threads_)) schedule(static)
  for (std::size_t c = 0; c < n; ++c) L.x[c] += C.x[static_cast<std::size_t>(L.parent[c])];
  smooth(true);
}

void Multigrid::vcycle(std::span<const double> r, std::span<double> z) {
  std::copy(r.begin(), r.end(), levels_[0].b.begin());
  cycle(0);
  std::copy(levels_[0].x.begin(), levels_[0].x.end(), z.begin());
}

SolveStats pcg(const Stencil& A, Multigrid& mg, std::span<const double> b_in, std::span<double> x,
               double rel_tol, int max_iterations, bool singular, int threads) {
  const std::size_t n = b_in.size();
  std::vector<double> b(b_in.begin(), b_in.end()), r(n), z(n), p(n), q(n);
  auto remove_mean = [&](std::vector<double>& v) {
    const double m = sum(v, threads) / static_cast<double>(n);
#pragma omp parallel for num_threads(threads_for(n, threads)) schedule(static)
    for (std::size_t i = 0; i < n; ++i) v[i] -= m;
  };
  if (singular) remove_mean(b);
  residual(A, x, b, r, threads);
  SolveStats st;
  st.initial_residual = std::sqrt(dot(r, r, threads));
  st.final_residual = st.initial_residual;
  if (st.initial_residual == 0.0) return st;
  mg.vcycle(r, z);
  if (singular) remove_mean(z);
  p = z;
  double rz = dot(r, z, threads);
  const std::vector<double> zeros(n, 0.0);
  for (int it = 0; it < max_iterations; ++it) {
    residual(A, p, zeros, q, threads);  // q = -A p
    const double pq = -dot(p, q, threads);
    if (!(std::abs(pq) > 0.0)) break;
    const double alpha = rz / pq;
#pragma omp parallel for num_threads(threads_for(n, threads)) schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      x[i] += alpha * p[i];
      r[i] += alpha * q[i];
    }
    st.iterations = it + 1;
    st.final_residual = std::sqrt(dot(r, r, threads));
    if (st.final_residual <= rel_tol * st.initial_residual) break;
    mg.vcycle(r, z);
    if (singular) remove_mean(z);
    const double rz_new = dot(r, z, threads);
    const double beta = rz_new / rz;
    rz = rz_new;
#pragma omp parallel for num_threads(threads_for(n, threads)) schedule(static)
    for (std::size_t i = 0; i < n; ++i) p[i] = z[i] + beta * p[i];
  }
  if (singular) {
    std::vector<double> xv(x.begin(), x.end());
    remove_mean(xv);
    std::copy(xv.begin(), xv.end(), x.begin());
  }
  return st;
}

}  // namespace hullopt::rans::detail
