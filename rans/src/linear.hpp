#pragma once
// Linear solvers for 7-point systems on a structured block of cells (internal to rans).
//
// A system is   ap[c] x[c] - sum_nb a_nb[c] x[nb] = b[c]   with a_nb >= 0 and a_nb = 0 where the
// neighbour does not exist. Smoothing is line Gauss-Seidel along one grid direction (the
// wall-normal one, where the cells are flattest), lines coloured like a chessboard so that a colour
// can be relaxed in parallel; the pressure equation adds additive-correction multigrid (cells
// merged 2x2x2, coarse coefficients summed from the fine ones) as the preconditioner of a conjugate
// gradient. Every sum is taken over fixed blocks in a fixed order, so results do not depend on the
// number of threads.

#include <array>
#include <cstddef>
#include <span>
#include <vector>

namespace hullopt::rans::detail {

/// Threads worth using for a loop of n items (tiny loops run serially: no spin-wait overhead).
inline int threads_for(std::size_t n, int threads) {
  return n < 8192 ? 1 : threads;
}

struct Dims {
  std::array<int, 3> n{1, 1, 1};
  [[nodiscard]] std::size_t size() const {
    return static_cast<std::size_t>(n[0]) * static_cast<std::size_t>(n[1]) *
           static_cast<std::size_t>(n[2]);
  }
  [[nodiscard]] std::size_t stride(int d) const {
    return d == 0   ? 1
           : d == 1 ? static_cast<std::size_t>(n[0])
                    : static_cast<std::size_t>(n[0]) * static_cast<std::size_t>(n[1]);
  }
};

/// 7-point matrix: lo[d] couples a cell to its neighbour at -1 in direction d, hi[d] at +1.
struct Stencil {
  Dims dims;
  std::vector<double> ap;
  std::array<std::vector<double>, 3> lo, hi;
  void resize(const Dims& d);
};

/// Deterministic sum of a*b over fixed blocks (independent of the thread count).
double dot(std::span<const double> a, std::span<const double> b, int threads);
double sum(std::span<const double> a, int threads);

/// r = b - A x.
void residual(const Stencil& A, std::span<const double> x, std::span<const double> b,
              std::span<double> r, int threads);

/// One symmetric line Gauss-Seidel sweep along direction dir: colour 0 then 1 (reverse: 1 then 0).
void line_sweep(const Stencil& A, int dir, std::span<const double> b, std::span<double> x,
                bool reverse, int threads);

/// Additive-correction multigrid hierarchy for one matrix.
class Multigrid {
 public:
  void build(const Stencil& fine, int line_dir, int threads);
  /// Approximately solve A z = r with one V-cycle from z = 0 (a symmetric operator).
  void vcycle(std::span<const double> r, std::span<double> z);
  [[nodiscard]] int levels() const { return static_cast<int>(levels_.size()); }

 private:
  struct Level {
    Stencil A;
    std::vector<int> parent;             // fine cell -> coarse cell of the next level
    std::array<int, 3> factor{1, 1, 1};  // cells merged per direction into the next level
    std::vector<double> x, b, r;
  };
  void cycle(std::size_t l);
  std::vector<Level> levels_;
  int dir_ = 2;
  int threads_ = 1;
};

struct SolveStats {
  int iterations = 0;
  double initial_residual = 0.0;
  double final_residual = 0.0;
};

/// Preconditioned CG on a symmetric system; singular (pure Neumann) systems are handled by keeping
/// b and every search direction at zero mean.
SolveStats pcg(const Stencil& A, Multigrid& mg, std::span<const double> b, std::span<double> x,
               double rel_tol, int max_iterations, bool singular, int threads);

}  // namespace hullopt::rans::detail
