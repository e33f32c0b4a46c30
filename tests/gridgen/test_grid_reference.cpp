// The shared KVLCC2 and KCS hulls (trimmed multi-patch IGES): every station of the surface grid
// chains from the keel to the waterline, so the volume grid is built. Skipped without ../shared.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <string>

#include "hullopt/grid/hull_grid.hpp"
#include "hullopt/grid/quality.hpp"
#include "hullopt/iges/iges.hpp"
#include "hullopt/nurbs/frame.hpp"
#include "hullopt/nurbs/project.hpp"
#include "surface_grid.hpp"

using namespace hullopt;

namespace {

// The shared hull at reference/hulls/<file> in the ship frame at `draft`.
nurbs::HullSurface ship_frame_hull(const std::filesystem::path& path, double draft) {
  auto model = iges::read_iges(path);
  nurbs::FrameOptions f;
  f.draft = draft;
  nurbs::FrameReport fr;
  return nurbs::to_ship_frame(std::move(model.patches), f, fr);
}

struct Reference {
  const char* file;
  double draft;  // design draft (m), as in tests/app/test_hull_reference.cpp
};

class SharedHulls : public ::testing::TestWithParam<Reference> {};

TEST_P(SharedHulls, EveryStationChainsAndTheCoarseGridIsBuilt) {
  const auto path = std::filesystem::path(HULLOPT_SHARED_DIR) / "reference/hulls" / GetParam().file;
  if (!std::filesystem::exists(path))
    GTEST_SKIP() << path << " not found: the shared reference hulls are not checked out";
  const auto hull = ship_frame_hull(path, GetParam().draft);
  const auto counts = grid::cell_counts(grid::GridLevel::Coarse);
  const int ni = counts.i + 1, nh = counts.j / 2 + 1;
  const grid::detail::HullProjector projector(hull);
  grid::detail::SurfaceGrid sg;
  ASSERT_NO_THROW(sg = grid::detail::make_surface_grid(hull, projector, ni, nh, std::nullopt));
  const double L = hull.lpp;
  for (int i = 1; i + 1 < ni; ++i) {
    EXPECT_NEAR(sg.at(i, 0).y(), 0.0, 1e-9 * L) << "keel off the centreplane at i " << i;
    EXPECT_NEAR(sg.at(i, nh - 1).z(), 0.0, 1e-9 * L) << "waterline off z = 0 at i " << i;
  }
  // Middle stations are x-sections: every girth point stays in its station's plane.
  for (int i = sg.bow_cap + 1; i < ni - 1 - sg.stern_cap; ++i) {
    double lo = sg.at(i, 0).x(), hi = lo;
    for (int h = 0; h < nh; ++h)
      lo = std::min(lo, sg.at(i, h).x()), hi = std::max(hi, sg.at(i, h).x());
    EXPECT_LT(hi - lo, 2e-4 * L) << "station " << i;
  }
  grid::GridSettings st;
  st.cells = counts;
  grid::HullGrid g;
  ASSERT_NO_THROW(g = grid::build_hull_grid_unchecked(hull, st));
  // Not asserted (docs/grid.md, "Known failures"): both grids still fail the gate.
  std::printf(
      "%s coarse: gate %s, %zu non-positive cells, min Jacobian %.3f, max wall angle %.1f\n",
      GetParam().file, g.report.passed ? "passed" : "FAILED", g.report.negative_cells,
      g.report.min_jacobian, g.report.max_wall_angle_deg);
}

// KCS's bow cap: the bulb lies ahead of and below the pole, the profile x(z) is double-valued and
// the frontal cap lifted along x keeps reflex quads after the untangling (restored). Laid out by
// surface rays (CapRays::WhereFrontalFails, off by default) it keeps fewer, every point on the
// NURBS; the whole grid still fails the gate (docs/grid.md, "Known failures").
TEST(SharedHullKcs, SurfaceRayBowCapHasFewerReflexQuadsThanTheFrontalCap) {
  const auto path = std::filesystem::path(HULLOPT_SHARED_DIR) / "reference/hulls/kcs/ship_kcs.igs";
  if (!std::filesystem::exists(path))
    GTEST_SKIP() << path << " not found: the shared reference hulls are not checked out";
  const auto hull = ship_frame_hull(path, 0.3418);
  const auto counts = grid::cell_counts(grid::GridLevel::Coarse);
  const int ni = counts.i + 1, nh = counts.j / 2 + 1;
  const grid::detail::HullProjector projector(hull);
  // Both without the perspective caps (which leave no reflex bow quad to compare).
  const auto frontal =
      grid::detail::make_surface_grid(hull, projector, ni, nh, std::nullopt, 12, true, std::nullopt,
                                      grid::detail::CapRays::Off, false);
  const auto rays =
      grid::detail::make_surface_grid(hull, projector, ni, nh, std::nullopt, 12, true, std::nullopt,
                                      grid::detail::CapRays::WhereFrontalFails, false);
  const int before = grid::detail::tangled_cap_quads(frontal, nullptr, 1).reflex;
  const int after = grid::detail::tangled_cap_quads(rays, nullptr, 1).reflex;
  EXPECT_GT(before, 0) << "the frontal bow cap is no longer tangled";
  EXPECT_LT(after, before);
  const double L = hull.lpp;
  for (int i = 1; i < rays.bow_cap; ++i)
    for (int h = 0; h < nh; ++h) {
      const auto& p = rays.at(i, h);
      if (h == 0) {
        EXPECT_EQ(p.y(), 0.0);
        continue;  // a keel point over the keel-plate gap is the closed section's, as before
      }
      double d = std::numeric_limits<double>::infinity();
      for (const auto& patch : hull.patches)
        d = std::min(d, nurbs::project(patch.surface, p).distance);
      EXPECT_LT(d, 1e-6 * L) << "station " << i << " girth point " << h;
      if (h + 1 < nh) {
        EXPECT_GT(p.y(), 0.0) << "station " << i << " girth point " << h;
      }
      if (h + 1 == nh) {
        EXPECT_EQ(p.z(), 0.0);
      }
    }
  std::printf("KCS coarse bow cap: reflex quads %d (frontal) -> %d (surface rays)\n", before,
              after);
}

// KVLCC2's stern cap (the frontal grid seen on the stern bulb top and aperture, under a deep,
// narrow skeg section) lifts into quads with reflex corners; the cap untangling removes them,
// the points stay on the NURBS, and the wall layer of the volume grid has no non-positive cell
// (198 before, docs/grid.md), and the whole coarse grid passes the quality gate.
TEST(SharedHullKvlcc2, SternCapUntangledAndCoarseGridPassesTheGate) {
  const auto path =
      std::filesystem::path(HULLOPT_SHARED_DIR) / "reference/hulls/kvlcc2/ship_kvlcc2.igs";
  if (!std::filesystem::exists(path))
    GTEST_SKIP() << path << " not found: the shared reference hulls are not checked out";
  const auto hull = ship_frame_hull(path, 0.3586);
  const auto counts = grid::cell_counts(grid::GridLevel::Coarse);
  const int ni = counts.i + 1, nh = counts.j / 2 + 1;
  const grid::detail::HullProjector projector(hull);
  const auto raw =
      grid::detail::make_surface_grid(hull, projector, ni, nh, std::nullopt, 12, false);
  const auto sg = grid::detail::make_surface_grid(hull, projector, ni, nh, std::nullopt);
  EXPECT_GT(grid::detail::tangled_cap_quads(raw).reflex, 0) << "the defect is no longer there";
  const auto t = grid::detail::tangled_cap_quads(sg);
  EXPECT_EQ(t.reflex, 0);
  EXPECT_EQ(t.poor, 0);
  // The points the untangling moved (cap interior rows; the middle stations follow the caps'
  // end spacing and move too) are on the NURBS by the kernel's own projection (not the grid's
  // projector) and off the centreplane.
  const double L = hull.lpp;
  int moved = 0;
  for (int i = 1; i + 1 < ni; ++i) {
    if (i >= sg.bow_cap && i <= ni - 1 - sg.stern_cap) continue;
    for (int h = 1; h + 1 < nh; ++h) {
      if ((sg.at(i, h) - raw.at(i, h)).norm() == 0.0) continue;
      ++moved;
      double d = std::numeric_limits<double>::infinity();
      for (const auto& patch : hull.patches)
        d = std::min(d, nurbs::project(patch.surface, sg.at(i, h)).distance);
      EXPECT_LT(d, 1e-6 * L) << "station " << i << " girth point " << h;
      EXPECT_GT(sg.at(i, h).y(), 0.0) << "station " << i << " girth point " << h;
    }
  }
  EXPECT_GT(moved, 0);
  grid::GridSettings st;
  st.cells = counts;
  const auto g = grid::build_hull_grid_unchecked(hull, st);
  grid::StructuredGrid wall = g.grid;  // the wall layer: k = 0 and k = 1 only
  wall.nk = 2;
  wall.points.resize(static_cast<std::size_t>(wall.ni) * wall.nj * 2);
  for (int s = 0; s < 6; ++s) wall.fill_tags(static_cast<grid::Side>(s), grid::Boundary::Interior);
  const auto r = grid::assess_quality(wall);
  EXPECT_EQ(r.negative_cells, 0u);
  EXPECT_GT(r.min_jacobian, 0.0);
  // The whole grid passes the gate with the default set-up: the keel lines of the bulb end and
  // of the aperture notch above it, which nearly followed each other once the blend turned them
  // aft-down (12 cells at i 49, k 21-25), are untangled off the wall; the waterline rows at the
  // counter are measured against the wall normal projected into z = 0 (raw angle 54 deg, the
  // hull meets the waterplane at ~39 deg there).
  EXPECT_TRUE(g.report.passed) << (g.report.failures.empty() ? "" : g.report.failures.front());
  EXPECT_EQ(g.report.negative_cells, 0u);
  EXPECT_EQ(g.report.folded_faces, 0u);
  EXPECT_EQ(g.report.negative_pyramids, 0u);
  EXPECT_GT(g.report.min_jacobian, 0.0);
  EXPECT_LE(g.report.max_wall_angle_deg, 15.0);
  EXPECT_GT(g.report.max_wall_angle_raw_deg, 45.0);  // the counter's waterline, not a defect
  EXPECT_NO_THROW(grid::generate_hull_grid(hull, st));
  std::printf(
      "KVLCC2 coarse: reflex cap quads %d -> %d; wall layer min Jacobian %.3f; whole grid "
      "%zu non-positive cells, min Jacobian %.3f, max wall angle %.1f deg (raw %.1f deg), max "
      "expansion %.2f\n",
      grid::detail::tangled_cap_quads(raw).reflex, t.reflex, r.min_jacobian,
      g.report.negative_cells, g.report.min_jacobian, g.report.max_wall_angle_deg,
      g.report.max_wall_angle_raw_deg, g.report.max_expansion_ratio);
  // At its benchmark condition (Rn 4.6e6, a 30 % thinner first cell) the wall cells under the
  // twisted quads at the aperture (i 48, j 16-17) need a first-layer factor above 4 to pass the
  // face-pyramid test; before the cap was raised to 8 they failed, which also skipped the off-wall
  // untangling. The factor stays under its cap and the other figures as at the default Rn.
  grid::GridSettings bench = st;
  bench.reynolds = 4.6e6;
  const auto gb = grid::build_hull_grid_unchecked(hull, bench);
  EXPECT_TRUE(gb.report.passed) << (gb.report.failures.empty() ? "" : gb.report.failures.front());
  EXPECT_EQ(gb.report.negative_cells, 0u);
  EXPECT_EQ(gb.report.negative_pyramids, 0u);
  EXPECT_GT(gb.report.min_jacobian, 0.0);
  EXPECT_GT(gb.report.max_first_layer_factor, 4.0);
  EXPECT_LT(gb.report.max_first_layer_factor, 8.0);
  EXPECT_LE(gb.report.max_wall_angle_deg, 15.0);
  EXPECT_NO_THROW(grid::generate_hull_grid(hull, bench));
  std::printf(
      "KVLCC2 coarse at Rn 4.6e6: min Jacobian %.3f, first-layer factor %.2f, max "
      "expansion %.2f\n",
      gb.report.min_jacobian, gb.report.max_first_layer_factor, gb.report.max_expansion_ratio);
}

INSTANTIATE_TEST_SUITE_P(KvlccAndKcs, SharedHulls,
                         ::testing::Values(Reference{"kvlcc2/ship_kvlcc2.igs", 0.3586},
                                           Reference{"kcs/ship_kcs.igs", 0.3418}),
                         // Named by the hull's folder (kvlcc2, kcs): the default name is the
                         // struct's bytes, a pointer among them.
                         [](const ::testing::TestParamInfo<Reference>& param_info) {
                           const std::string file = param_info.param.file;
                           return file.substr(0, file.find('/'));
                         });

}  // namespace

// The wall layer (k = 0, 1) of stations 0 .. ni - 1 as a grid of its own, for the quality gate:
// the bow polar line tagged, and the stern one when the slice reaches it.
static grid::StructuredGrid wall_layer(const grid::StructuredGrid& g, int ni) {
  grid::StructuredGrid wall;
  wall.ni = ni;
  wall.nj = g.nj;
  wall.nk = 2;
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < wall.nj; ++j)
      for (int i = 0; i < wall.ni; ++i) wall.points.push_back(g.point(i, j, k));
  for (int s = 0; s < 6; ++s) wall.fill_tags(static_cast<grid::Side>(s), grid::Boundary::Interior);
  wall.fill_tags(grid::Side::IMin, grid::Boundary::Polar);
  if (ni == g.ni) wall.fill_tags(grid::Side::IMax, grid::Boundary::Polar);
  return wall;
}

// The bow caps of both shared hulls (KCS coarse, KVLCC2 medium): the bulb ahead of and below the
// pole hides the neck from ahead, so the frontal cap keeps reflex quads after the untangling.
// Laid out again in a central view from a point inside the hull beyond the cap boundary at the
// bulb tip's height (perspective caps, docs/grid.md), the bow cap has no reflex quad, its points
// lie on the NURBS, and no wall-layer cell over the bow cap (and one station beyond) is
// non-positive. The whole grids still fail the gate at their sterns (docs/grid.md).
// (Plain tests, not parametrised: a parameter holding a pointer gets an address in its ctest
// name, which differs from run to run.)
static void check_perspective_bow_cap(const Reference& ref, grid::GridLevel level) {
  const auto path = std::filesystem::path(HULLOPT_SHARED_DIR) / "reference/hulls" / ref.file;
  if (!std::filesystem::exists(path))
    GTEST_SKIP() << path << " not found: the shared reference hulls are not checked out";
  const auto hull = ship_frame_hull(path, ref.draft);
  const auto counts = grid::cell_counts(level);
  const int ni = counts.i + 1, nh = counts.j / 2 + 1;
  const grid::detail::HullProjector projector(hull);
  const auto frontal =
      grid::detail::make_surface_grid(hull, projector, ni, nh, std::nullopt, 12, true, std::nullopt,
                                      grid::detail::CapRays::Off, false);
  const auto sg = grid::detail::make_surface_grid(hull, projector, ni, nh, std::nullopt);
  EXPECT_GT(grid::detail::tangled_cap_quads(frontal, nullptr, 1).reflex, 0)
      << "the frontal bow cap is no longer tangled";
  EXPECT_EQ(grid::detail::tangled_cap_quads(sg, nullptr, 1).reflex, 0);
  const double L = hull.lpp;
  int moved = 0;
  double keel_off = 0.0;
  for (int i = 1; i < sg.bow_cap; ++i)
    for (int h = 0; h < nh; ++h) {
      const auto& p = sg.at(i, h);
      if ((p - frontal.at(i, h)).norm() > 0.0) ++moved;
      double d = std::numeric_limits<double>::infinity();
      for (const auto& patch : hull.patches)
        d = std::min(d, nurbs::project(patch.surface, p).distance);
      // The keel row is on y = 0 exactly; where the trimmed faces stop short of the centreplane
      // (KVLCC2's bulb: 8 mm at station 5 at medium size, KCS's stem 2.4e-5 m) it is the
      // constrained projection's point, as in the frontal cap: not on the NURBS there.
      if (h == 0) {
        EXPECT_EQ(p.y(), 0.0);
        keel_off = std::max(keel_off, d);
        continue;
      }
      EXPECT_LT(d, 1e-6 * L) << "station " << i << " girth point " << h;
      if (h + 1 == nh) {
        EXPECT_EQ(p.z(), 0.0);
      } else {
        EXPECT_LE(p.z(), 0.0);
      }
      if (h > 0 && h + 1 < nh) {
        EXPECT_GT(p.y(), 0.0) << "station " << i << " girth point " << h;
      }
    }
  EXPECT_GT(moved, 0);
  grid::GridSettings st;
  st.cells = counts;
  // The caps as laid out, which this test is about (the default maps them where the grid fails:
  // SharedHullKcs.HarmonicCapsPassTheGateAtCoarse).
  st.cap_map = grid::CapMap::LaidOut;
  const auto g = grid::build_hull_grid_unchecked(hull, st);
  // The wall layer (k = 0, 1) from the bow pole to one station beyond the cap boundary.
  const auto r = grid::assess_quality(wall_layer(g.grid, sg.bow_cap + 2));
  EXPECT_EQ(r.negative_cells, 0u) << (r.failures.empty() ? "" : r.failures.front());
  EXPECT_GT(r.min_jacobian, 0.0);
  std::printf(
      "%s: bow cap reflex quads %d -> 0 (keel row up to %.2e m off the NURBS); bow wall layer "
      "min Jacobian %.3f; whole grid %zu non-positive cells, min Jacobian %.3f, max expansion "
      "%.1f\n",
      ref.file, grid::detail::tangled_cap_quads(frontal, nullptr, 1).reflex, keel_off,
      r.min_jacobian, g.report.negative_cells, g.report.min_jacobian, g.report.max_expansion_ratio);
}

TEST(SharedHullKcs, PerspectiveBowCapHasNoReflexQuadAndAPositiveWallLayerAtCoarse) {
  check_perspective_bow_cap({"kcs/ship_kcs.igs", 0.3418}, grid::GridLevel::Coarse);
}

TEST(SharedHullKvlcc2, PerspectiveBowCapHasNoReflexQuadAndAPositiveWallLayerAtMedium) {
  check_perspective_bow_cap({"kvlcc2/ship_kvlcc2.igs", 0.3586}, grid::GridLevel::Medium);
}

// KCS's stern cap (perspective view): the keel point of the ring next to the stern pole used to
// be lifted onto the counter above the aperture (seeded by the pole: 8 mm from the pole at
// coarse while its girth neighbour was 0.30 m away), and the two wall cells on that sliver came
// out flat (scaled Jacobian -0.0013). Seeded by its own ring's first girth point it lands on the
// sternpost as its neighbours do: no wall-layer cell of the whole grid is non-positive, the
// keel point is as far from the pole as its girth neighbour (within a factor 2), and no two
// keel points of the cap coincide. The grids
// still fail the gate off the wall and on expansion (docs/grid.md).
static void check_kcs_stern_wall_layer(grid::GridLevel level) {
  const auto path = std::filesystem::path(HULLOPT_SHARED_DIR) / "reference/hulls/kcs/ship_kcs.igs";
  if (!std::filesystem::exists(path))
    GTEST_SKIP() << path << " not found: the shared reference hulls are not checked out";
  const auto hull = ship_frame_hull(path, 0.3418);
  const auto counts = grid::cell_counts(level);
  const int ni = counts.i + 1, nh = counts.j / 2 + 1;
  const grid::detail::HullProjector projector(hull);
  const auto sg = grid::detail::make_surface_grid(hull, projector, ni, nh, std::nullopt);
  const auto& pole = sg.at(ni - 1, 0);
  const double keel = (sg.at(ni - 2, 0) - pole).norm(), girth = (sg.at(ni - 2, 1) - pole).norm();
  EXPECT_GT(keel, 0.5 * girth) << "keel " << keel << " m, girth neighbour " << girth << " m";
  EXPECT_LT(keel, 2.0 * girth) << "keel " << keel << " m, girth neighbour " << girth << " m";
  // No two coincident keel points in the stern cap (KCS medium had rings 9 and 10 of 15 on the
  // skeg's aft foot: an expansion ratio of 4423).
  for (int q = 1; q <= sg.stern_cap; ++q) {
    EXPECT_GT((sg.at(ni - 1 - q, 0) - sg.at(ni - q, 0)).norm(), 1e-3 * hull.lpp) << "ring " << q;
    EXPECT_EQ(sg.at(ni - 1 - q, 0).y(), 0.0);
  }
  grid::GridSettings st;
  st.cells = counts;
  // The caps as laid out, which this test is about (the default maps them where the grid fails:
  // SharedHullKcs.HarmonicCapsPassTheGateAtCoarse).
  st.cap_map = grid::CapMap::LaidOut;
  const auto g = grid::build_hull_grid_unchecked(hull, st);
  const auto r = grid::assess_quality(wall_layer(g.grid, g.grid.ni));  // the whole wall layer
  EXPECT_EQ(r.negative_cells, 0u) << (r.failures.empty() ? "" : r.failures.front());
  EXPECT_GT(r.min_jacobian, 0.0);
  std::printf(
      "KCS: stern pole ring keel %.3f m / girth neighbour %.3f m from the pole; wall layer min "
      "Jacobian %.4f; whole grid %zu non-positive cells, min Jacobian %.4f, max expansion %.1f\n",
      keel, girth, r.min_jacobian, g.report.negative_cells, g.report.min_jacobian,
      g.report.max_expansion_ratio);
}

TEST(SharedHullKcs, SternPoleRingKeelOnTheSternpostAndAPositiveWallLayerAtCoarse) {
  check_kcs_stern_wall_layer(grid::GridLevel::Coarse);
}

TEST(SharedHullKcs, SternPoleRingKeelOnTheSternpostAndAPositiveWallLayerAtMedium) {
  check_kcs_stern_wall_layer(grid::GridLevel::Medium);
}

// KVLCC2's stern cap at medium size (perspective view): its waterline ends at a transom (half-
// breadth 0.101 m at the pole). The transom's top edge lies at one depth from the view point,
// so its image is a segment at one height, and the waterline points placed by their image
// height alone all lay forward of the transom corner (ring 1 at x 5.542 m, y 0.144 m, 7 cm
// forward of the pole): the triangles from the pole to the upper half of ring 1 cut across the
// corner and faced up into the hull, and the wall cells on them were inverted (i 79, j 8/39,
// scaled Jacobian -0.063). Placed along the waterline's 3D arc length (and lifted by both image
// coordinates) the first rings' waterline points lie on the transom's top edge: every pole
// triangle faces the way of the quad next to it, and no wall-layer cell of the whole grid is
// non-positive. The grid still fails the gate off the wall (docs/grid.md).
TEST(SharedHullKvlcc2, SternTransomWaterlineRingsAndAPositiveWallLayerAtMedium) {
  const auto path =
      std::filesystem::path(HULLOPT_SHARED_DIR) / "reference/hulls/kvlcc2/ship_kvlcc2.igs";
  if (!std::filesystem::exists(path))
    GTEST_SKIP() << path << " not found: the shared reference hulls are not checked out";
  const auto hull = ship_frame_hull(path, 0.3586);
  const auto counts = grid::cell_counts(grid::GridLevel::Medium);
  const int ni = counts.i + 1, nh = counts.j / 2 + 1;
  const grid::detail::HullProjector projector(hull);
  const auto sg = grid::detail::make_surface_grid(hull, projector, ni, nh, std::nullopt);
  const double L = hull.lpp;
  const auto& pole = sg.at(ni - 1, 0);
  // The pole ring's waterline point on the transom's top edge (the transom is the plane of the
  // pole's x), not forward of it.
  EXPECT_LT(std::abs(sg.at(ni - 2, nh - 1).x() - pole.x()), 1e-4 * L)
      << "ring 1 waterline at x " << sg.at(ni - 2, nh - 1).x() << " m, pole at " << pole.x();
  // Each triangle pole - ring 1 (h, h + 1) against the quad ring 2 - ring 1 next to it.
  int folded = 0;
  for (int h = 0; h + 1 < nh; ++h) {
    const auto& a = sg.at(ni - 2, h);
    const auto& b = sg.at(ni - 2, h + 1);
    const auto tri = (pole - a).cross(b - a);
    const auto quad = (sg.at(ni - 3, h + 1) - sg.at(ni - 2, h)).cross(sg.at(ni - 3, h) - b);
    if (tri.dot(quad) <= 0.0) ++folded;
  }
  EXPECT_EQ(folded, 0) << "pole triangles folded against ring 1's quads";
  grid::GridSettings st;
  st.cells = counts;
  const auto g = grid::build_hull_grid_unchecked(hull, st);
  const auto r = grid::assess_quality(wall_layer(g.grid, g.grid.ni));  // the whole wall layer
  EXPECT_EQ(r.negative_cells, 0u) << (r.failures.empty() ? "" : r.failures.front());
  EXPECT_GT(r.min_jacobian, 0.0);
  std::printf(
      "KVLCC2 medium: ring 1 waterline x %.5f m (pole %.5f m), y %.4f m; wall layer min Jacobian "
      "%.4f; whole grid %zu non-positive cells, min Jacobian %.4f, max expansion %.2f\n",
      sg.at(ni - 2, nh - 1).x(), pole.x(), sg.at(ni - 2, nh - 1).y(), r.min_jacobian,
      g.report.negative_cells, g.report.min_jacobian, g.report.max_expansion_ratio);
}

// KCS's bow: near the waterplane the marched lines lose the upward part of their direction, by a
// share that grows up the girth (docs/grid.md, "Volume grid and defaults"). On the bow cap rings
// next to the pole the rows over the bulb's neck lie 2-4 cm under the waterplane and apart along
// x; the lower lines kept more of their rise, overtook the upper ones in depth at k 22-27, and
// the cells between them turned inside out (coarse 22 cells after the off-wall untangling,
// medium 210 over the bow). With the rise of a line limited under a line whose rise was cut, no
// cell at the bow (stations up to mid-ship) is non-positive or fails its face pyramids, at
// coarse nowhere at all. The grids still fail the gate on expansion ratios (docs/grid.md).
static void check_kcs_bow_volume(grid::GridLevel level, bool whole_grid) {
  const auto path = std::filesystem::path(HULLOPT_SHARED_DIR) / "reference/hulls/kcs/ship_kcs.igs";
  if (!std::filesystem::exists(path))
    GTEST_SKIP() << path << " not found: the shared reference hulls are not checked out";
  const auto hull = ship_frame_hull(path, 0.3418);
  grid::GridSettings st;
  st.cells = grid::cell_counts(level);
  // The caps as laid out, which this test is about (the default maps them where the grid fails:
  // SharedHullKcs.HarmonicCapsPassTheGateAtCoarse).
  st.cap_map = grid::CapMap::LaidOut;
  const auto g = grid::build_hull_grid_unchecked(hull, st);
  const auto pos = grid::positive_cells(g.grid);
  const auto pyr = grid::pyramid_valid_cells(g.grid);
  const int ci = g.grid.ni - 1, cj = g.grid.nj - 1, ck = g.grid.nk - 1;
  int bad_bow = 0;
  std::string first;
  for (int k = 0; k < ck; ++k)
    for (int j = 0; j < cj; ++j)
      for (int i = 0; i < ci / 2; ++i) {
        const std::size_t c = static_cast<std::size_t>(i + ci * (j + cj * k));
        if (pos[c] && pyr[c]) continue;
        if (bad_bow++ == 0)
          first = "cell (i " + std::to_string(i) + ", j " + std::to_string(j) + ", k " +
                  std::to_string(k) + ")";
      }
  EXPECT_EQ(bad_bow, 0) << "first failing bow cell " << first;
  if (whole_grid) {
    EXPECT_EQ(g.report.negative_cells, 0u)
        << (g.report.failures.empty() ? "" : g.report.failures.front());
    EXPECT_EQ(g.report.negative_pyramids, 0u);
    EXPECT_GT(g.report.min_jacobian, 0.0);
    EXPECT_EQ(g.report.folded_faces, 0u);
  }
  std::printf(
      "KCS: %d failing bow cells; whole grid %zu non-positive cells, %zu failing face pyramids, "
      "min Jacobian %.4f, max expansion %.1f (%s)\n",
      bad_bow, g.report.negative_cells, g.report.negative_pyramids, g.report.min_jacobian,
      g.report.max_expansion_ratio, g.report.max_expansion_at.c_str());
}

TEST(SharedHullKcs, BowLinesKeepTheirDepthOrderAndEveryCellIsPositiveAtCoarse) {
  check_kcs_bow_volume(grid::GridLevel::Coarse, true);
}

TEST(SharedHullKcs, BowLinesKeepTheirDepthOrderAndEveryBowCellIsPositiveAtMedium) {
  check_kcs_bow_volume(grid::GridLevel::Medium, false);
}

// KVLCC2's stern cap at medium size, the rings next to the transom pole. Seen from the view
// point the transom is seen face on and the counter under it at a glancing angle, so rings at
// equal image fractions lay 3 cm from the pole on the transom but 11 cm on the counter (ring 2:
// keel point at x 5.522 m, girth point h 12 at 0.030 m from the pole), and 48 cells between
// ring 2 on the counter and ring 1 on the transom were non-positive (i 78, k 5-26). Put at a
// common 3D distance from the pole near it (docs/grid.md, "Transom pole rings"), ring 2's
// points lie within a factor 2.5 of one distance from the pole, and no cell of the whole grid
// is non-positive. (The grid still fails the gate on face pyramids and the i expansion at the
// keel, docs/grid.md.)
TEST(SharedHullKvlcc2, SternTransomPoleRingsAtOneDistanceAndNoNonPositiveCellAtMedium) {
  const auto path =
      std::filesystem::path(HULLOPT_SHARED_DIR) / "reference/hulls/kvlcc2/ship_kvlcc2.igs";
  if (!std::filesystem::exists(path))
    GTEST_SKIP() << path << " not found: the shared reference hulls are not checked out";
  const auto hull = ship_frame_hull(path, 0.3586);
  const auto counts = grid::cell_counts(grid::GridLevel::Medium);
  const int ni = counts.i + 1, nh = counts.j / 2 + 1;
  const grid::detail::HullProjector projector(hull);
  const auto sg = grid::detail::make_surface_grid(hull, projector, ni, nh, std::nullopt);
  const auto& pole = sg.at(ni - 1, 0);
  double lo = std::numeric_limits<double>::infinity(), hi = 0.0;
  for (int h = 0; h < nh; ++h) {
    const double d = (sg.at(ni - 3, h) - pole).norm();
    lo = std::min(lo, d), hi = std::max(hi, d);
  }
  EXPECT_LT(hi, 2.5 * lo) << "ring 2 from " << lo << " to " << hi << " m from the pole";
  grid::GridSettings st;
  st.cells = counts;
  const auto g = grid::build_hull_grid_unchecked(hull, st);
  EXPECT_EQ(g.report.negative_cells, 0u)
      << (g.report.failures.empty() ? "" : g.report.failures.front());
  EXPECT_GT(g.report.min_jacobian, 0.0);
  std::printf(
      "KVLCC2 medium: ring 2 %.4f .. %.4f m from the stern pole; whole grid %zu non-positive "
      "cells, min Jacobian %.5f, %zu failing face pyramids, max expansion %.2f\n",
      lo, hi, g.report.negative_cells, g.report.min_jacobian, g.report.negative_pyramids,
      g.report.max_expansion_ratio);
}

// KVLCC2 medium's stern cap: near the cap boundary the skeg and stern bulb are a narrow slot in
// the image and straight image rays run down it (poor quads, and 14 face pyramids off the wall
// over them, i 69-73, k 27-31). The image Laplace of the transom cap bends the rays across the
// slot: no reflex stern quad, fewer than the 49 poor quads as laid out, no failing pyramid.
TEST(SharedHullKvlcc2, SternTransomImageLaplaceClearsTheSlotPyramidsAtMedium) {
  const auto path =
      std::filesystem::path(HULLOPT_SHARED_DIR) / "reference/hulls/kvlcc2/ship_kvlcc2.igs";
  if (!std::filesystem::exists(path))
    GTEST_SKIP() << path << " not found: the shared reference hulls are not checked out";
  const auto hull = ship_frame_hull(path, 0.3586);
  const auto counts = grid::cell_counts(grid::GridLevel::Medium);
  const int ni = counts.i + 1, nh = counts.j / 2 + 1;
  const grid::detail::HullProjector projector(hull);
  const auto sg = grid::detail::make_surface_grid(hull, projector, ni, nh, std::nullopt);
  const auto t = grid::detail::tangled_cap_quads(sg, nullptr, 2);
  EXPECT_EQ(t.reflex, 0);
  EXPECT_LT(t.poor, 49);
  grid::GridSettings st;
  st.cells = counts;
  const auto g = grid::build_hull_grid_unchecked(hull, st);
  EXPECT_EQ(g.report.negative_cells, 0u);
  EXPECT_EQ(g.report.negative_pyramids, 0u)
      << (g.report.fv_failures.empty() ? "" : g.report.fv_failures.front());
  std::printf(
      "KVLCC2 medium: stern cap %d reflex, %d poor quads; %zu non-positive cells, %zu failing "
      "face pyramids, max expansion %.2f (%s)\n",
      t.reflex, t.poor, g.report.negative_cells, g.report.negative_pyramids,
      g.report.max_expansion_ratio, g.report.max_expansion_at.c_str());
}

// KCS's stern keel row (perspective stern cap, waterline closed at the pole). Lifted one by one
// along their rays from the view point, the keel points ran back and forth in x over the skeg's
// foot (coarse rings i 51-56: x 7.052, 6.982, 6.925, 6.928, 6.973, 7.059 m) and the wall lines
// from them converged: i expansion 21.5 at i 52, k 20 (coarse), and at medium size 38
// non-positive cells and 30 failing face pyramids in the stern cap (i 69-73, k 29-32). Evened by
// 3D arc length along the profile, the rings following their keel points and the grid's global
// scales taken from the cap as laid out (docs/grid.md, "Stern keel row by arc length"), the
// stern's largest i ratio is 5.25 at coarse and neither grid has a failing cell. Asserted
// against the keel row as laid out (make_surface_grid with the evening off), which repeats the
// bunching.
static double stern_i_expansion(const grid::StructuredGrid& g, int i0) {
  double worst = 1.0;
  for (int k = 0; k < g.nk; ++k)
    for (int j = 0; j < g.nj; ++j)
      for (int i = i0; i + 2 < g.ni; ++i) {
        const double a = (g.point(i + 1, j, k) - g.point(i, j, k)).norm();
        const double b = (g.point(i + 2, j, k) - g.point(i + 1, j, k)).norm();
        if (a > 0.0 && b > 0.0) worst = std::max(worst, std::max(a / b, b / a));
      }
  return worst;
}

static void check_kcs_stern_keel_row(grid::GridLevel level) {
  const auto path = std::filesystem::path(HULLOPT_SHARED_DIR) / "reference/hulls/kcs/ship_kcs.igs";
  if (!std::filesystem::exists(path))
    GTEST_SKIP() << path << " not found: the shared reference hulls are not checked out";
  const auto hull = ship_frame_hull(path, 0.3418);
  const auto counts = grid::cell_counts(level);
  const int ni = counts.i + 1, nh = counts.j / 2 + 1;
  const grid::detail::HullProjector projector(hull);
  const auto laid =
      grid::detail::make_surface_grid(hull, projector, ni, nh, std::nullopt, 12, true, std::nullopt,
                                      grid::detail::CapRays::Off, true, false);
  const auto sg = grid::detail::make_surface_grid(hull, projector, ni, nh, std::nullopt);
  ASSERT_FALSE(sg.scale_points.empty()) << "the stern keel row was not evened";
  EXPECT_TRUE(laid.scale_points.empty());
  // Largest ratio of neighbouring keel edges along the evened row (the last ring before the
  // first moved keel point to the pole ring).
  int start = ni - 2;
  for (int i = ni - 2; i > ni - 1 - sg.stern_cap; --i)
    if (!(sg.at(i, 0) == laid.at(i, 0))) start = i - 1;
  ASSERT_LT(start, ni - 3) << "no stern keel point moved";
  auto keel_ratio = [&](const grid::detail::SurfaceGrid& s) {
    double worst = 1.0;
    for (int i = start; i + 2 <= ni - 2; ++i) {
      const double a = (s.at(i + 1, 0) - s.at(i, 0)).norm();
      const double b = (s.at(i + 2, 0) - s.at(i + 1, 0)).norm();
      worst = std::max(worst, std::max(a / b, b / a));
    }
    return worst;
  };
  const double r_laid = keel_ratio(laid), r_even = keel_ratio(sg);
  EXPECT_LT(r_even, 1.5);
  EXPECT_LT(r_even, r_laid);
  // Only the stern cap's points moved; the scales the volume grid takes are the laid-out ones.
  for (int i = 0; i < ni - 1 - sg.stern_cap; ++i)
    for (int h = 0; h < nh; ++h) ASSERT_EQ(sg.at(i, h), laid.at(i, h)) << "i " << i << " h " << h;
  for (std::size_t n = 0; n < sg.points.size(); ++n)
    ASSERT_EQ(sg.scale_points[n], laid.points[n]) << "point " << n;
  grid::GridSettings st;
  st.cells = counts;
  // The caps as laid out, which this test is about (the default maps them where the grid fails:
  // SharedHullKcs.HarmonicCapsPassTheGateAtCoarse).
  st.cap_map = grid::CapMap::LaidOut;
  const auto g = grid::build_hull_grid_unchecked(hull, st);
  const double stern = stern_i_expansion(g.grid, g.grid.ni - 2 - sg.stern_cap);
  EXPECT_EQ(g.report.negative_cells, 0u)
      << (g.report.failures.empty() ? "" : g.report.failures.front());
  EXPECT_EQ(g.report.negative_pyramids, 0u);
  if (level == grid::GridLevel::Coarse) {
    EXPECT_LT(stern, 6.0);
  }
  std::printf(
      "KCS: stern keel row i %d-%d, edge ratio %.2f as laid out, %.2f evened; stern cap i "
      "expansion %.2f; "
      "%zu non-positive cells, %zu failing face pyramids, max expansion %.2f (%s)\n",
      start, ni - 2, r_laid, r_even, stern, g.report.negative_cells, g.report.negative_pyramids,
      g.report.max_expansion_ratio, g.report.max_expansion_at.c_str());
}

TEST(SharedHullKcs, SternKeelRowByArcLengthLowersTheSternExpansionAtCoarse) {
  check_kcs_stern_keel_row(grid::GridLevel::Coarse);
}

TEST(SharedHullKcs, SternKeelRowByArcLengthLeavesNoFailingCellAtMedium) {
  check_kcs_stern_keel_row(grid::GridLevel::Medium);
}

// KVLCC2's transom stern cap at medium size: its keel row, each point lifted on its own ray
// from the view point, runs up the sternpost into the concave corner under the counter with
// wall spacings 0.025, 0.024, 0.0195, 0.038, 0.098 m (i 72-77), and the marched lines from the
// corner converge (i 74-75: 0.0195 m at the wall, 0.0053 m at k 30): i expansion 5.35 at i 74,
// j 24, k 30. Evened by 3D arc length from the skeg's aft corner (i 70) to the pole ring, half
// the girth rows following (TransomKeelRow::ByArc; by default only where the grid as laid out
// fails and the evened one passes, because KVLCC2 fine gets worse, docs/grid.md), the grid's max
// expansion is under the gate's limit and, with the off-wall untangling's unfolding, the grid
// passes the gate (no non-positive cell, failing face pyramid or folded face); laid out, the
// same build has the 5.35, and the default keeps the evened grid.
TEST(SharedHullKvlcc2, TransomKeelRowByArcLengthBringsTheMediumExpansionUnderTheLimit) {
  const auto path =
      std::filesystem::path(HULLOPT_SHARED_DIR) / "reference/hulls/kvlcc2/ship_kvlcc2.igs";
  if (!std::filesystem::exists(path))
    GTEST_SKIP() << path << " not found: the shared reference hulls are not checked out";
  const auto hull = ship_frame_hull(path, 0.3586);
  grid::GridSettings st;
  st.cells = grid::cell_counts(grid::GridLevel::Medium);
  st.transom_keel_row = grid::TransomKeelRow::LaidOut;
  st.expansion_relaxation = false;  // the laid-out row as marched (relaxed, it would pass too)
  const auto off = grid::build_hull_grid_unchecked(hull, st);
  st.expansion_relaxation = true;
  st.transom_keel_row = grid::TransomKeelRow::ByArc;
  const auto on = grid::build_hull_grid_unchecked(hull, st);
  EXPECT_GT(off.report.max_expansion_ratio, st.limits.max_expansion_ratio);
  EXPECT_LE(on.report.max_expansion_ratio, st.limits.max_expansion_ratio)
      << on.report.max_expansion_at;
  EXPECT_EQ(on.report.negative_cells, 0u);
  EXPECT_EQ(on.report.negative_pyramids, 0u);
  EXPECT_EQ(on.report.warped_faces, 0u);
  EXPECT_GE(on.report.min_jacobian, off.report.min_jacobian);
  EXPECT_FALSE(off.report.passed);
  EXPECT_TRUE(on.report.passed) << (on.report.failures.empty() ? "" : on.report.failures[0]);
  // The default tries the evened row because the laid-out grid fails, and keeps it (it passes).
  st.transom_keel_row = grid::TransomKeelRow::ByArcWhereLaidOutFails;
  const auto chosen = grid::build_hull_grid_unchecked(hull, st);
  EXPECT_TRUE(chosen.grid.points == on.grid.points);
  EXPECT_FALSE(on.expansion_relaxed);      // the evened row passes as marched ...
  EXPECT_FALSE(chosen.expansion_relaxed);  // ... and is preferred to the relaxed laid-out row
  std::printf(
      "KVLCC2 medium, transom keel row by arc off / on: max expansion %.3f (%s) / %.3f (%s); "
      "non-positive cells %zu / %zu; failing face pyramids %zu / %zu; folded faces %zu / %zu; "
      "min Jacobian %.4g / %.4g\n",
      off.report.max_expansion_ratio, off.report.max_expansion_at.c_str(),
      on.report.max_expansion_ratio, on.report.max_expansion_at.c_str(), off.report.negative_cells,
      on.report.negative_cells, off.report.negative_pyramids, on.report.negative_pyramids,
      off.report.warped_faces, on.report.warped_faces, off.report.min_jacobian,
      on.report.min_jacobian);
}

// KCS's self-propulsion grid (Rn 1.4e7, propeller refinement): 16 wall-layer cells fail their
// face pyramids only (a first layer too thin for its twisted wall quads, with the thickening at
// its cap), and the untangling used to leave their columns (and neighbours) out as if their wall
// quads were inverted, so 8 cells next to the bow pole (i 1-2, k 26-27) stayed non-positive and
// 2 faces folded. Only the wall-layer pyramids may remain.
TEST(SharedHullKcs, SelfPropulsionGridUntanglesNextToWallCellsFailingOnlyTheirPyramids) {
  const auto path = std::filesystem::path(HULLOPT_SHARED_DIR) / "reference/hulls/kcs/ship_kcs.igs";
  if (!std::filesystem::exists(path))
    GTEST_SKIP() << path << " not found: the shared reference hulls are not checked out";
  grid::GridSettings s;
  s.cells = grid::cell_counts(grid::GridLevel::Coarse);
  s.reynolds = 1.4e7;
  s.propeller = grid::PropellerDisk{7.1512, -0.2120, 0.25, 0.18};
  // The caps as laid out, which this test is about (the default maps them where the grid fails:
  // SharedHullKcs.HarmonicCapsPassTheGateAtCoarse).
  s.cap_map = grid::CapMap::LaidOut;
  const auto g = grid::build_hull_grid_unchecked(ship_frame_hull(path, 0.3418), s);
  EXPECT_EQ(g.report.negative_cells, 0u);
  EXPECT_EQ(g.report.warped_faces, 0u);
  EXPECT_GT(g.report.min_jacobian, 0.0);
  const auto pos = grid::positive_cells(g.grid, s.limits.min_jacobian);
  const auto pyr = grid::pyramid_valid_cells(g.grid);
  std::size_t wall = 0, off = 0, c = 0;
  for (int k = 0; k + 1 < g.grid.nk; ++k)
    for (int j = 0; j + 1 < g.grid.nj; ++j)
      for (int i = 0; i + 1 < g.grid.ni; ++i, ++c) {
        EXPECT_TRUE(pos[c]) << i << " " << j << " " << k;
        if (!pyr[c]) ++(k == 0 ? wall : off);
      }
  EXPECT_EQ(off, 0u) << "failing face pyramids above the wall layer";
  std::printf(
      "KCS self-propulsion coarse: %zu non-positive cells, %zu failing pyramids (%zu cells "
      "in the wall layer), %zu folded faces, min Jacobian %.4f\n",
      g.report.negative_cells, g.report.negative_pyramids, wall, g.report.warped_faces,
      g.report.min_jacobian);
}

// KCS coarse by the default settings: the laid-out grid fails on the bow cap's keel row (i
// expansion 13.7, rings bunched and jumping where the profile folds back under the bulb); the
// harmonic caps pass the whole gate (docs/grid.md "Harmonic caps"). Fails before the harmonic
// caps (the default grid did not pass).
TEST(SharedHullKcs, HarmonicCapsPassTheGateAtCoarse) {
  const auto path = std::filesystem::path(HULLOPT_SHARED_DIR) / "reference/hulls/kcs/ship_kcs.igs";
  if (!std::filesystem::exists(path))
    GTEST_SKIP() << path << " not found: the shared reference hulls are not checked out";
  const auto hull = ship_frame_hull(path, 0.3418);
  grid::GridSettings st;
  st.cells = grid::cell_counts(grid::GridLevel::Coarse);
  st.cap_map = grid::CapMap::LaidOut;
  const grid::HullGrid laid = grid::build_hull_grid_unchecked(hull, st);
  st.cap_map = grid::CapMap::HarmonicWhereLaidOutFails;
  const grid::HullGrid g = grid::build_hull_grid_unchecked(hull, st);
  // The keel row's wall edges along i over the bow cap and into the first middle station.
  auto keel_ratio = [](const grid::HullGrid& h, int stations) {
    const int j = h.grid.nj / 2;
    double worst = 1.0;
    for (int i = 0; i + 2 <= stations; ++i) {
      const double a = (h.grid.point(i + 1, j, 0) - h.grid.point(i, j, 0)).norm(),
                   b = (h.grid.point(i + 2, j, 0) - h.grid.point(i + 1, j, 0)).norm();
      worst = std::max(worst, std::max(a / b, b / a));
    }
    return worst;
  };
  const int stations = laid.cap_layout.bow_cells + 2;
  EXPECT_FALSE(laid.report.passed);
  EXPECT_GT(keel_ratio(laid, stations), 10.0);
  EXPECT_TRUE(g.report.passed) << (g.report.failures.empty() ? "" : g.report.failures.front());
  EXPECT_TRUE(g.bow_cap_harmonic);
  EXPECT_TRUE(g.stern_cap_harmonic);
  EXPECT_LT(keel_ratio(g, stations), 3.0);
  EXPECT_EQ(g.report.negative_cells, 0u);
  EXPECT_EQ(g.report.negative_pyramids, 0u);
  EXPECT_EQ(g.report.folded_faces, 0u);
  // Each bow ring's girth points at the boundary station's girth fractions (measured here along
  // the wall grid's chords, keel to starboard waterline): within 0.004 mapped, up to 0.19 laid
  // out (docs/grid.md, "Harmonic caps", step 5).
  auto girth_mismatch = [](const grid::HullGrid& h, int rings) {
    const int keel = h.grid.nj / 2;
    auto fractions = [&](int i) {
      std::vector<double> f{0.0};
      for (int j = keel + 1; j < h.grid.nj; ++j)
        f.push_back(f.back() + (h.grid.point(i, j, 0) - h.grid.point(i, j - 1, 0)).norm());
      for (double& x : f) x /= f.back();
      return f;
    };
    const auto boundary = fractions(rings);
    double worst = 0.0;
    for (int i = 1; i < rings; ++i) {
      const auto f = fractions(i);
      for (std::size_t m = 0; m < f.size(); ++m)
        worst = std::max(worst, std::abs(f[m] - boundary[m]));
    }
    return worst;
  };
  EXPECT_LT(girth_mismatch(g, g.cap_layout.bow_cells), 0.02);
  EXPECT_GT(girth_mismatch(laid, laid.cap_layout.bow_cells), 0.05);
}

// KCS medium with harmonic caps at (row fractions, mean arc length): the marched keel lines off
// the stern post (a 0.12 m wall edge between 0.05 and 0.04 m ones) converge into the concave
// corner above it, and the i expansion there grows from 3.4 at the wall to 5.67 thirty layers
// out. The off-wall relaxation evens those lines out, and the grid passes the whole gate (it
// failed on that ratio alone before; docs/grid.md, "Off-wall expansion relaxation").
TEST(SharedHullKcs, OffWallExpansionRelaxationPassesTheHarmonicGridAtMedium) {
  const auto path = std::filesystem::path(HULLOPT_SHARED_DIR) / "reference/hulls/kcs/ship_kcs.igs";
  if (!std::filesystem::exists(path))
    GTEST_SKIP() << path << " not found: the shared reference hulls are not checked out";
  const auto hull = ship_frame_hull(path, 0.3418);
  grid::GridSettings st;
  st.cells = grid::cell_counts(grid::GridLevel::Medium);
  st.cap_map = grid::CapMap::Harmonic;
  st.cap_rings = {grid::CapRingSpacing::RowFractions, grid::CapRingSpacing::MeanArcLength};
  const grid::HullGrid g = grid::build_hull_grid_unchecked(hull, st);
  EXPECT_TRUE(g.bow_cap_harmonic);
  EXPECT_TRUE(g.stern_cap_harmonic);
  EXPECT_TRUE(g.expansion_relaxed);
  // Without it, the same candidate as marched: failing on that ratio alone.
  st.expansion_relaxation = false;
  const grid::HullGrid marched = grid::build_hull_grid_unchecked(hull, st);
  EXPECT_FALSE(marched.expansion_relaxed);
  EXPECT_FALSE(marched.report.passed);
  EXPECT_GT(marched.report.max_expansion_ratio, 5.0);
  EXPECT_EQ(marched.report.negative_cells, 0u);
  EXPECT_EQ(marched.report.warped_faces, 0u);
  EXPECT_GE(g.report.min_jacobian, marched.report.min_jacobian);  // never lowered
  EXPECT_TRUE(g.report.passed) << (g.report.failures.empty() ? "" : g.report.failures.front());
  EXPECT_LE(g.report.max_expansion_ratio, 4.0);
  EXPECT_EQ(g.report.negative_cells, 0u);
  EXPECT_EQ(g.report.negative_pyramids, 0u);
  EXPECT_EQ(g.report.warped_faces, 0u);
  std::printf(
      "KCS medium, harmonic (fractions, arc), relaxed: max expansion %.3f at %s, min "
      "Jacobian %.4f\n",
      g.report.max_expansion_ratio, g.report.max_expansion_at.c_str(), g.report.min_jacobian);
}
