// Poisson grid solver with wall control functions (gridgen/src/elliptic.cpp): the grid between two
// coaxial cylinders, whose wall normal (radial) and first-cell spacing are known exactly, from a
// skewed, unevenly spaced start; and straight orthogonal grids that must stay as they are.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "elliptic.hpp"
#include "hullopt/grid/quality.hpp"

using namespace hullopt;
using V3 = Eigen::Vector3d;

namespace {

constexpr double kPi = std::numbers::pi;
constexpr int kNi = 25, kNh = 17, kNk = 25;
constexpr double kR0 = 1.0, kR1 = 3.0, kLength = 2.0, kY1 = 0.02;

std::size_t idx(int i, int h, int k) {
  return static_cast<std::size_t>(i + kNi * (h + kNh * k));
}

// Quarter of the gap between cylinders r = 1 and r = 3 about the x axis, as the hull grid's half
// grid lies: h = 0 in y = 0 (keel row, mirrored), h = nh - 1 in z = 0 (waterline row), i = 0 and
// ni - 1 fixed end planes. The k lines leave the inner wall up to ~29 deg off the radial (leaning
// along x and around the axis) and with first spacings 0.6..1.4 y1.
std::vector<V3> skewed_annulus() {
  std::vector<V3> X(static_cast<std::size_t>(kNi * kNh * kNk));
  const double lambda = 0.15, K = kNk - 1;
  for (int k = 0; k < kNk; ++k)
    for (int h = 0; h < kNh; ++h)
      for (int i = 0; i < kNi; ++i) {
        const double x0 = kLength * i / (kNi - 1), th0 = 0.5 * kPi * h / (kNh - 1);
        const double sx = std::sin(kPi * x0 / kLength);
        const double s0 = kY1 * (1.0 + 0.4 * sx * std::cos(3.0 * th0));
        const double r = kR0 + s0 * k + (kR1 - kR0 - s0 * K) * std::pow(k / K, 3);
        const double lean = lambda * (1.0 - std::exp(-(r - kR0) / lambda));
        const double x = x0 + std::tan(25.0 * kPi / 180) * sx * lean;
        const double th = th0 + std::tan(20.0 * kPi / 180) * sx * std::sin(2 * th0) * lean / kR0;
        V3 p(x, r * std::sin(th), -r * std::cos(th));
        if (h == 0) p.y() = 0.0;
        if (h == kNh - 1) p.z() = 0.0;
        X[idx(i, h, k)] = p;
      }
  return X;
}

struct WallFit {
  double max_angle_deg = 0.0, max_spacing_error = 0.0;
};

// Against the exact normal of the cylinder (radial) and the target spacing y1.
WallFit wall_fit(const std::vector<V3>& X) {
  WallFit f;
  for (int h = 0; h < kNh; ++h)
    for (int i = 1; i + 1 < kNi; ++i) {
      const V3 p0 = X[idx(i, h, 0)], e = X[idx(i, h, 1)] - p0;
      const V3 radial = V3(0.0, p0.y(), p0.z()).normalized();
      const double c = std::clamp(radial.dot(e) / e.norm(), -1.0, 1.0);
      f.max_angle_deg = std::max(f.max_angle_deg, std::acos(c) * 180.0 / kPi);
      f.max_spacing_error = std::max(f.max_spacing_error, std::abs(e.norm() / kY1 - 1.0));
    }
  return f;
}

std::size_t failing_cells(const std::vector<V3>& X, int ni, int nh, int nk) {
  grid::StructuredGrid g;
  g.ni = ni;
  g.nj = nh;
  g.nk = nk;
  g.lpp = 1.0;
  g.points = X;
  for (int s = 0; s < 6; ++s) g.fill_tags(static_cast<grid::Side>(s), grid::Boundary::FarField);
  const std::vector<char> ok = grid::positive_cells(g);
  return static_cast<std::size_t>(std::count(ok.begin(), ok.end(), 0));
}

}  // namespace

TEST(PoissonGrid, WallControlMakesSkewedAnnulusOrthogonalAtTheTargetSpacing) {
  std::vector<V3> X = skewed_annulus();
  const WallFit before = wall_fit(X);
  EXPECT_GT(before.max_angle_deg, 25.0);
  EXPECT_GT(before.max_spacing_error, 0.35);
  const std::vector<double> target(static_cast<std::size_t>(kNi * kNh), kY1);
  grid::detail::PoissonOptions opt;
  opt.sweeps = 400;
  const auto res = grid::detail::poisson_smooth(X, kNi, kNh, kNk, target, opt);
  const WallFit after = wall_fit(X);
  std::printf(
      "wall control: angle %.3f -> %.2e deg, spacing error %.4f -> %.2e, last change %.2e\n",
      before.max_angle_deg, after.max_angle_deg, before.max_spacing_error, after.max_spacing_error,
      res.last_change);
  EXPECT_LT(after.max_angle_deg, 0.1);
  EXPECT_LT(after.max_spacing_error, 0.02);
  EXPECT_EQ(failing_cells(X, kNi, kNh, kNk), 0u);
  // Symmetry rows stay in their planes; walls, ends and outer boundary stay put.
  const std::vector<V3> X0 = skewed_annulus();
  for (int k = 0; k < kNk; ++k)
    for (int i = 0; i < kNi; ++i) {
      EXPECT_EQ(X[idx(i, 0, k)].y(), 0.0);
      EXPECT_EQ(X[idx(i, kNh - 1, k)].z(), 0.0);
    }
  for (int h = 0; h < kNh; ++h)
    for (int i = 0; i < kNi; ++i) {
      EXPECT_EQ(X[idx(i, h, 0)], X0[idx(i, h, 0)]);
      EXPECT_EQ(X[idx(i, h, kNk - 1)], X0[idx(i, h, kNk - 1)]);
    }
}

TEST(PoissonGrid, WithoutControlFunctionsTheWallSpacingAndAngleAreLost) {
  std::vector<V3> X = skewed_annulus();
  const std::vector<double> target(static_cast<std::size_t>(kNi * kNh), kY1);
  grid::detail::PoissonOptions opt;
  opt.sweeps = 400;
  opt.wall_control = false;
  grid::detail::poisson_smooth(X, kNi, kNh, kNk, target, opt);
  const WallFit after = wall_fit(X);
  std::printf("no control: angle %.3f deg, spacing error %.4f\n", after.max_angle_deg,
              after.max_spacing_error);
  // Laplace evens the radial spacing out towards (3 - 1) / 24 = 0.083 >> y1; the skew mostly
  // relaxes but stays far above the controlled solve's (< 0.1 deg).
  EXPECT_GT(after.max_spacing_error, 0.5);
  EXPECT_GT(after.max_angle_deg, 0.5);
}

// Uniform Cartesian boxes, orthogonal at the wall: with the symmetry row in y = 0 (k along -z)
// and in z = 0 (k along +y), a fixed point of the solver with its wall control.
TEST(PoissonGrid, OrthogonalUniformBoxIsAFixedPoint) {
  const int ni = 9, nh = 8, nk = 10;
  for (int variant = 0; variant < 2; ++variant) {
    std::vector<V3> X(static_cast<std::size_t>(ni * nh * nk));
    for (int k = 0; k < nk; ++k)
      for (int h = 0; h < nh; ++h)
        for (int i = 0; i < ni; ++i) {
          const double x = 0.3 * i, t = 0.2 * h, n = 1.0 + 0.25 * k;
          X[static_cast<std::size_t>(i + ni * (h + nh * k))] =
              variant == 0 ? V3(x, t, -n) : V3(x, n, -0.2 * (nh - 1) + t);
        }
    const std::vector<V3> X0 = X;
    grid::detail::PoissonOptions opt;
    opt.sweeps = 50;
    opt.h_min = variant == 0 ? grid::detail::RowKind::MirrorY : grid::detail::RowKind::Fixed;
    opt.h_max = variant == 0 ? grid::detail::RowKind::Fixed : grid::detail::RowKind::MirrorZ;
    grid::detail::poisson_smooth(X, ni, nh, nk, {}, opt);
    double moved = 0.0;
    for (std::size_t n = 0; n < X.size(); ++n) moved = std::max(moved, (X[n] - X0[n]).norm());
    EXPECT_LT(moved / 0.25, 1e-10) << "variant " << variant;
  }
}

// Hold sources (the initial grid's own residual, as the hull grid keeps its marched wall layers):
// with hold 1 on every line and no wall control, the skewed annulus must stay exactly as it is;
// with the wall control added it is still made orthogonal at the target spacing.
TEST(PoissonGrid, HeldGridIsAFixedPointAndWallControlStillActs) {
  const std::vector<V3> X0 = skewed_annulus();
  const std::vector<double> target(static_cast<std::size_t>(kNi * kNh), kY1);
  grid::detail::PoissonOptions opt;
  opt.sweeps = 100;
  opt.hold.assign(kNk, 1.0);
  opt.wall_control = false;
  std::vector<V3> X = X0;
  grid::detail::poisson_smooth(X, kNi, kNh, kNk, target, opt);
  double moved = 0.0;
  for (std::size_t n = 0; n < X.size(); ++n) moved = std::max(moved, (X[n] - X0[n]).norm());
  EXPECT_LT(moved / kY1, 1e-10);
  opt.wall_control = true;
  opt.sweeps = 400;
  X = X0;
  grid::detail::poisson_smooth(X, kNi, kNh, kNk, target, opt);
  const WallFit after = wall_fit(X);
  std::printf("held + wall control: angle %.2e deg, spacing error %.2e\n", after.max_angle_deg,
              after.max_spacing_error);
  EXPECT_LT(after.max_angle_deg, 0.1);
  EXPECT_LT(after.max_spacing_error, 0.02);
  EXPECT_EQ(failing_cells(X, kNi, kNh, kNk), 0u);
}
