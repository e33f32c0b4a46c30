// The harmonic (Tutte) map of a triangulated disk with mean-value weights, which lays out the
// polar caps that the frontal and perspective views cannot (docs/grid.md, "Harmonic caps").

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "cap_map.hpp"
#include "hullopt/grid/hull_grid.hpp"
#include "hullopt/nurbs/generate.hpp"

using namespace hullopt;
using grid::detail::DiskMesh;
using grid::detail::Point2;
using grid::detail::Point3;

namespace {

// A polar grid of the upper unit half-disk: rings at radii r[a] (a = 1 .. rings), `spokes`
// spokes from angle 0 to pi, the centre one vertex; boundary = the arc and the diameter. Each
// vertex is lifted by `lift` (a planar mesh for lift = 0).
template <class Lift>
DiskMesh half_disk(const std::vector<double>& r, int spokes, Lift lift) {
  DiskMesh m;
  const int rings = static_cast<int>(r.size());
  auto id = [&](int a, int c) { return a == 0 ? 0 : 1 + (a - 1) * (spokes + 1) + c; };
  m.vertices.push_back(lift(0.0, 0.0));
  m.fixed.emplace_back(Point2(0.0, 0.0));
  for (int a = 1; a <= rings; ++a)
    for (int c = 0; c <= spokes; ++c) {
      const double t = std::numbers::pi * c / spokes, rr = r[static_cast<std::size_t>(a - 1)];
      const double x = rr * std::cos(t), y = rr * std::sin(t);
      m.vertices.push_back(lift(x, y));
      const bool boundary = a == rings || c == 0 || c == spokes;
      if (boundary)
        m.fixed.emplace_back(Point2(x, y));
      else
        m.fixed.emplace_back();
    }
  for (int c = 0; c < spokes; ++c) m.triangles.push_back({0, id(1, c), id(1, c + 1)});
  for (int a = 1; a < rings; ++a)
    for (int c = 0; c < spokes; ++c) {
      m.triangles.push_back({id(a, c), id(a + 1, c), id(a + 1, c + 1)});
      m.triangles.push_back({id(a, c), id(a + 1, c + 1), id(a, c + 1)});
    }
  return m;
}

}  // namespace

// Mean-value weights have linear precision: a planar mesh whose boundary is fixed at its own
// coordinates maps onto itself, however unevenly its interior vertices lie.
TEST(CapMap, APlanarMeshWithItsOwnBoundaryMapsOntoItself) {
  std::vector<double> r;
  for (int a = 1; a <= 9; ++a) r.push_back(std::pow(a / 9.0, 2.2));  // bunched at the centre
  DiskMesh m = half_disk(r, 14, [](double x, double y) { return Point3(x, y, 0.0); });
  // Scramble the interior vertices (kept inside their fan so the mesh stays a valid planar one).
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> jitter(-0.15, 0.15);
  for (std::size_t v = 0; v < m.vertices.size(); ++v)
    if (!m.fixed[v]) {
      const double rr = std::hypot(m.vertices[v].x(), m.vertices[v].y());
      m.vertices[v].x() *= 1.0 + jitter(rng) * 0.2;
      m.vertices[v].y() += jitter(rng) * 0.05 * rr;
    }
  const auto uv = grid::detail::mean_value_map(m);
  ASSERT_TRUE(uv.has_value());
  double worst = 0.0;
  for (std::size_t v = 0; v < m.vertices.size(); ++v)
    worst = std::max(worst, ((*uv)[v] - Point2(m.vertices[v].x(), m.vertices[v].y())).norm());
  EXPECT_LT(worst, 1e-10);
}

// On a curved, badly graded surface (a bulb-like bump with rings bunched and then jumping, as on
// KCS's bow) the map onto the convex half-disk is still one-to-one: every triangle keeps its
// orientation (Tutte/Floater), where the same mesh seen from above (x, y) is not.
TEST(CapMap, ACurvedUnevenCapMapsOneToOneOntoTheHalfDisk) {
  const std::vector<double> r{0.02, 0.05, 0.07, 0.08, 0.3, 0.32, 0.6, 0.9, 1.0};
  // A fold-back: the surface turns over on itself between r 0.3 and 0.6 in x (z grows there), so
  // its projection on (x, y) overlaps.
  auto lift = [](double x, double y) {
    const double rr = std::hypot(x, y);
    const double back = rr > 0.3 && rr < 0.6 ? 0.9 * (rr - 0.3) : rr >= 0.6 ? 0.27 : 0.0;
    const double s = rr > 0 ? (rr - 2.0 * back) / rr : 1.0;
    return Point3(s * x, s * y, std::sin(3.0 * rr) + 0.5 * y * y);
  };
  DiskMesh m = half_disk(r, 16, lift);
  // The boundary is prescribed on the unit half-disk, as the caps are (not at the lifted points).
  const auto uv = grid::detail::mean_value_map(m);
  ASSERT_TRUE(uv.has_value());
  int flipped_map = 0, flipped_top_view = 0;
  for (const auto& t : m.triangles) {
    auto p = [&](int v) { return (*uv)[static_cast<std::size_t>(v)]; };
    auto q = [&](int v) {
      const Point3& x = m.vertices[static_cast<std::size_t>(v)];
      return Point2(x.x(), x.y());
    };
    if (!(grid::detail::signed_area(p(t[0]), p(t[1]), p(t[2])) > 0)) ++flipped_map;
    if (!(grid::detail::signed_area(q(t[0]), q(t[1]), q(t[2])) > 0)) ++flipped_top_view;
  }
  EXPECT_EQ(flipped_map, 0);
  EXPECT_GT(flipped_top_view, 0) << "the test surface must fold over in its top view";
  // The map is a harmonic function of the mesh: the interior vertices' positions are convex
  // combinations, so none leaves the half-disk.
  for (const auto& p : *uv) {
    EXPECT_LE(p.norm(), 1.0 + 1e-12);
    EXPECT_GE(p.y(), -1e-12);
  }
}

// Location: the barycentric weights reproduce the point, on an edge and inside.
TEST(CapMap, LocateFindsTheTriangleAndItsBarycentricWeights) {
  const std::vector<Point2> uv{{0, 0}, {1, 0}, {0, 1}, {1, 1}};
  const std::vector<std::array<int, 3>> tri{{0, 1, 2}, {1, 3, 2}};
  for (const Point2& p : {Point2(0.2, 0.3), Point2(0.7, 0.8), Point2(0.5, 0.5), Point2(1.0, 0.0)}) {
    const auto loc = grid::detail::locate(uv, tri, p);
    ASSERT_TRUE(loc.has_value());
    Point2 back = Point2::Zero();
    for (int c = 0; c < 3; ++c)
      back += loc->weights[static_cast<std::size_t>(c)] *
              uv[static_cast<std::size_t>(
                  tri[static_cast<std::size_t>(loc->triangle)][static_cast<std::size_t>(c)])];
    EXPECT_NEAR((back - p).norm(), 0.0, 1e-14);
    EXPECT_GE(std::min({loc->weights[0], loc->weights[1], loc->weights[2]}), -1e-14);
  }
}

// A free vertex with no neighbour (a mesh with a dangling vertex) gives no map, not a guess.
TEST(CapMap, AFreeVertexWithoutNeighboursGivesNoMap) {
  DiskMesh m = half_disk({0.5, 1.0}, 4, [](double x, double y) { return Point3(x, y, 0.0); });
  m.vertices.emplace_back(0.1, 0.1, 0.0);
  m.fixed.emplace_back();
  EXPECT_FALSE(grid::detail::mean_value_map(m).has_value());
}

// The generated tanker parents (frontal caps, which pass the gate as laid out): both caps map, the
// grid passes the gate, and its faces are less skewed than as laid out (V coarse: 70 faces over
// 70 degrees of non-orthogonality as laid out, none mapped; docs/grid.md "Harmonic caps").
TEST(HarmonicCaps, TheGeneratedVParentsCapsMapAndPassTheGateWithFewerSkewedFaces) {
  nurbs::TankerParameters p;
  p.stern = 0.0;
  const nurbs::HullSurface hull = nurbs::generate_tanker(p);
  grid::GridSettings st;
  st.cells = grid::cell_counts(grid::GridLevel::Coarse);
  st.cap_map = grid::CapMap::LaidOut;
  const grid::HullGrid laid = grid::build_hull_grid_unchecked(hull, st);
  st.cap_map = grid::CapMap::Harmonic;
  const grid::HullGrid mapped = grid::build_hull_grid_unchecked(hull, st);
  ASSERT_TRUE(laid.report.passed);
  EXPECT_FALSE(laid.bow_cap_harmonic || laid.stern_cap_harmonic);
  EXPECT_TRUE(mapped.bow_cap_harmonic);
  EXPECT_TRUE(mapped.stern_cap_harmonic);
  EXPECT_TRUE(mapped.report.passed)
      << (mapped.report.failures.empty() ? "" : mapped.report.failures.front());
  EXPECT_LT(mapped.report.severe_non_orthogonal_faces, laid.report.severe_non_orthogonal_faces);
  EXPECT_LT(mapped.report.max_face_warp_deg, laid.report.max_face_warp_deg);
  // The default leaves a grid that passes as laid out alone.
  st.cap_map = grid::CapMap::HarmonicWhereLaidOutFails;
  const grid::HullGrid by_default = grid::build_hull_grid_unchecked(hull, st);
  EXPECT_FALSE(by_default.bow_cap_harmonic || by_default.stern_cap_harmonic);
  EXPECT_EQ(by_default.report.max_expansion_ratio, laid.report.max_expansion_ratio);
}
