// Limiting streamlines traced on a grid's wall, against curves known in closed form.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <iostream>
#include <numbers>

#include "hullopt/study/streamlines.hpp"

namespace {

using Eigen::Vector3d;
using hullopt::grid::Boundary;
using hullopt::grid::Side;
using hullopt::grid::StructuredGrid;
using hullopt::study::limiting_streamlines;

// A two-layer grid whose k = 0 side is the wall surface(i, j), every k = 0 face a Wall.
StructuredGrid wall_grid(int ni, int nj, const std::function<Vector3d(int, int)>& surface,
                         const Vector3d& outward) {
  StructuredGrid g;
  g.ni = ni;
  g.nj = nj;
  g.nk = 2;
  g.points.resize(static_cast<std::size_t>(ni * nj * 2));
  for (int j = 0; j < nj; ++j)
    for (int i = 0; i < ni; ++i) {
      g.point(i, j, 0) = surface(i, j);
      g.point(i, j, 1) = surface(i, j) + 0.01 * outward;
    }
  for (int s = 0; s < 6; ++s) g.fill_tags(static_cast<Side>(s), Boundary::FarField);
  g.fill_tags(Side::KMin, Boundary::Wall);
  return g;
}

// One vector per k = 0 face from a function of the face centre.
std::vector<Vector3d> face_field(const StructuredGrid& g,
                                 const std::function<Vector3d(const Vector3d&)>& field) {
  std::vector<Vector3d> v;
  for (int j = 0; j < g.nj - 1; ++j)
    for (int i = 0; i < g.ni - 1; ++i) {
      const Vector3d c = 0.25 * (g.point(i, j, 0) + g.point(i + 1, j, 0) +
                                 g.point(i + 1, j + 1, 0) + g.point(i, j + 1, 0));
      v.push_back(field(c));
    }
  return v;
}

// A helical field on a circular cylinder of radius R about the x axis (θ from 0 to π/2), plus a
// wall-normal part that must be ignored: its streamlines are the helices θ = θ0 + (c/R)(x − x0).
double helix_error(int n) {
  const double R = 0.5, c = 0.3, length = 1.0, theta_max = std::numbers::pi / 2;
  const int ni = 2 * n + 1, nj = n + 1;
  auto surface = [&](int i, int j) {
    const double th = theta_max * j / (nj - 1);
    return Vector3d(length * i / (ni - 1), R * std::cos(th), R * std::sin(th));
  };
  const auto g = wall_grid(ni, nj, surface, Vector3d(0, 1, 1).normalized());
  const auto v = face_field(g, [&](const Vector3d& p) {
    const double th = std::atan2(p.z(), p.y());
    const Vector3d e_theta(0.0, -std::sin(th), std::cos(th));
    const Vector3d normal(0.0, std::cos(th), std::sin(th));
    return Vector3d(Vector3d::UnitX() + c * e_theta + 0.7 * normal);
  });
  const std::array<double, 2> seed{0.5, 0.1 * (nj - 1)};
  const auto lines = limiting_streamlines(g, v, std::span(&seed, 1), {.step = 0.2});
  EXPECT_EQ(lines.size(), 1u);
  const auto& line = lines.front();
  EXPECT_GT(line.size(), 20u);
  const Vector3d& p0 = line.front();
  const double th0 = std::atan2(p0.z(), p0.y());
  double worst = 0;
  for (const auto& p : line)
    worst = std::max(worst, std::abs(std::atan2(p.z(), p.y()) - (th0 + c / R * (p.x() - p0.x()))));
  // The helix leaves the block at x = 1 or at θ = π/2: the last point is within a step of an edge.
  const Vector3d& last = line.back();
  const double th_last = std::atan2(last.z(), last.y());
  EXPECT_TRUE(last.x() > length - 0.2 * length / (ni - 1) * 1.01 ||
              th_last > theta_max - 0.2 * theta_max / (nj - 1) * 1.01)
      << "line stopped inside the wall at x " << last.x() << ", θ " << th_last;
  return worst;
}

TEST(LimitingStreamlines, FollowHelicesOnACylinderAtSecondOrder) {
  const double coarse = helix_error(8), fine = helix_error(16), finer = helix_error(32);
  std::cout << "helix: worst θ error " << coarse << ", " << fine << ", " << finer << " rad\n";
  EXPECT_LT(finer, 2e-4);
  // The facets' chords shorten the girth by (Δθ)²/24: second order.
  EXPECT_GT(coarse / fine, 3.0);
  EXPECT_GT(fine / finer, 3.0);
}

// Rigid rotation about the origin on a plane grid stretched (smoothly, exponentially) in both
// directions: the lines are circles, and the index-space field is not linear, so interpolation
// errors show.
double circle_error(int n) {
  auto stretched = [](int k, int count) {
    const double beta = 1.5, t = static_cast<double>(k) / (count - 1);
    return 0.2 + 0.8 * std::expm1(beta * t) / std::expm1(beta);
  };
  const int np = n + 1;
  const auto g = wall_grid(
      np, np, [&](int i, int j) { return Vector3d(stretched(i, np), stretched(j, np), 0); },
      Vector3d(0, 0, 1));
  const auto v = face_field(g, [](const Vector3d& p) { return Vector3d(-p.y(), p.x(), 0.0); });
  const std::array<double, 2> seed{0.8 * n, 0.3 * n};
  const auto lines = limiting_streamlines(g, v, std::span(&seed, 1), {.step = 0.2});
  const auto& line = lines.front();
  EXPECT_GT(line.size(), 10u);
  const double r0 = line.front().head<2>().norm();
  double worst = 0;
  for (const auto& p : line) worst = std::max(worst, std::abs(p.head<2>().norm() - r0));
  return worst / r0;
}

TEST(LimitingStreamlines, FollowCirclesOfARotationOnAStretchedGrid) {
  const double coarse = circle_error(10), fine = circle_error(20), finer = circle_error(40);
  std::cout << "circle: worst radius error " << coarse << ", " << fine << ", " << finer << " r0\n";
  EXPECT_LT(finer, 1e-3);
  EXPECT_GT(coarse / fine, 3.0);
  EXPECT_GT(fine / finer, 3.0);
}

TEST(LimitingStreamlines, StopOnALineTheFlowConvergesOnto) {
  // u = 0, v = −(y − 0.5): every line runs into y = 0.5 and must end there, not oscillate across.
  const int n = 21;
  const auto g = wall_grid(
      n, n, [&](int i, int j) { return Vector3d(i / (n - 1.0), j / (n - 1.0), 0); },
      Vector3d(0, 0, 1));
  const auto v =
      face_field(g, [](const Vector3d& p) { return Vector3d(0.0, -(p.y() - 0.5), 0.0); });
  const std::vector<std::array<double, 2>> seeds{{5.5, 2.5}, {12.5, 17.5}};
  const auto lines = limiting_streamlines(g, v, seeds, {.step = 0.2});
  ASSERT_EQ(lines.size(), 2u);
  for (const auto& line : lines) {
    ASSERT_GT(line.size(), 5u);
    EXPECT_NEAR(line.back().y(), 0.5, 0.2 / (n - 1.0));
    for (std::size_t k = 1; k < line.size(); ++k)  // monotonic towards the line
      EXPECT_LE(std::abs(line[k].y() - 0.5), std::abs(line[k - 1].y() - 0.5) + 1e-15);
  }
}

TEST(LimitingStreamlines, StopAtStagnationAndOffTheWall) {
  const int n = 11;
  auto g = wall_grid(
      n, n, [&](int i, int j) { return Vector3d(i / (n - 1.0), j / (n - 1.0), 0); },
      Vector3d(0, 0, 1));
  // Faces at i >= 6 are not wall: a line along +x ends in face 5.
  for (int j = 0; j < n - 1; ++j)
    for (int i = 6; i < n - 1; ++i) g.set_tag(Side::KMin, i, j, Boundary::Symmetry);
  const auto v = face_field(g, [](const Vector3d&) { return Vector3d(Vector3d::UnitX()); });
  const std::vector<std::array<double, 2>> seeds{{0.5, 4.5}, {7.5, 4.5}};
  const auto lines = limiting_streamlines(g, v, seeds);
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_GT(lines[0].back().x(), 0.55);
  EXPECT_LT(lines[0].back().x(), 0.6);
  EXPECT_TRUE(lines[1].empty());  // seeded off the wall

  const std::vector<Vector3d> still(v.size(), Vector3d::Zero());
  const auto stagnant = limiting_streamlines(g, still, std::span(seeds).first(1));
  EXPECT_EQ(stagnant.front().size(), 1u);

  EXPECT_THROW((void)limiting_streamlines(g, std::span(v).first(3), seeds), std::invalid_argument);
}

}  // namespace
