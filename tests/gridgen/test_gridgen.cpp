// Grid generator: first-cell height against its closed form, cell volumes and the quality gate on
// hand-made grids, surface points on the NURBS, the gate on generated parents and blends, writers.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>

#include "face_geometry.hpp"
#include "hullopt/grid/hull_grid.hpp"
#include "hullopt/grid/writers.hpp"
#include "hullopt/nurbs/blend.hpp"
#include "hullopt/nurbs/evaluate.hpp"
#include "hullopt/nurbs/generate.hpp"
#include "hullopt/nurbs/project.hpp"
#include "surface_grid.hpp"
#include "twisted_wall_cell.hpp"
#include "volume_repair.hpp"

using namespace hullopt;
using grid::Boundary;
using grid::Side;

namespace {

// A box grid [0,1]^3 with n points per direction, right-handed.
grid::StructuredGrid box(int n) {
  grid::StructuredGrid g;
  g.ni = g.nj = g.nk = n;
  g.points.resize(static_cast<std::size_t>(n * n * n));
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) g.point(i, j, k) = Eigen::Vector3d(i, j, k) / (n - 1);
  for (int s = 0; s < 6; ++s) g.fill_tags(static_cast<Side>(s), Boundary::FarField);
  g.fill_tags(Side::KMin, Boundary::Wall);
  return g;
}

const nurbs::HullSurface& parent(double stern) {
  static nurbs::HullSurface v = [] {
    nurbs::TankerParameters p;
    p.stern = 0.0;
    return nurbs::generate_tanker(p);
  }();
  static nurbs::HullSurface u = [] {
    nurbs::TankerParameters p;
    p.stern = 1.0;
    return nurbs::generate_tanker(p);
  }();
  return stern < 0.5 ? v : u;
}

// Distance from p to the hull by the kernel's projection; where that says more than 1e-6 Lpp, by
// a dense parameter search refined by compass steps (the kernel's Newton can stop short next to
// a degenerate edge, such as the stern profile of the generated parents where dS/du = 0).
double distance_to_hull(const nurbs::HullSurface& hull, const nurbs::Point3& p) {
  double d = std::numeric_limits<double>::infinity();
  for (const auto& patch : hull.patches) d = std::min(d, nurbs::project(patch.surface, p).distance);
  if (d < 1e-6 * hull.lpp) return d;
  for (const auto& patch : hull.patches) {
    const auto& s = patch.surface;
    const int n = 200;
    double bu = 0.0, bv = 0.0, best = std::numeric_limits<double>::infinity();
    for (int a = 0; a <= n; ++a)
      for (int b = 0; b <= n; ++b) {
        const double u = s.u_min() + (s.u_max() - s.u_min()) * a / n,
                     v = s.v_min() + (s.v_max() - s.v_min()) * b / n;
        const double e = (nurbs::point(s, u, v) - p).norm();
        if (e < best) best = e, bu = u, bv = v;
      }
    for (double step = 1.0 / n; step > 1e-13; step *= 0.5)
      for (bool moved = true; moved;) {
        moved = false;
        for (const auto& [du, dv] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
          const double u = std::clamp(bu + du * step, s.u_min(), s.u_max()),
                       v = std::clamp(bv + dv * step, s.v_min(), s.v_max());
          const double e = (nurbs::point(s, u, v) - p).norm();
          if (e < best) best = e, bu = u, bv = v, moved = true;
        }
      }
    d = std::min(d, best);
  }
  return d;
}

grid::GridSettings coarse() {
  grid::GridSettings s;
  s.cells = grid::cell_counts(grid::GridLevel::Coarse);
  return s;
}

}  // namespace

TEST(FirstCellHeight, MatchesIttcFlatPlateEstimate) {
  // physics.md §3: ITTC-1957 C_F(3.11e6) = 3.7156e-3, so y1/L = sqrt(2/C_F)/Rn for y+ = 1.
  const double expected = std::sqrt(2.0 / 3.7156e-3) / 3.11e6;
  EXPECT_NEAR(grid::first_cell_height(1.0, 1.0, 3.11e6) / expected, 1.0, 1e-4);
  EXPECT_NEAR(grid::first_cell_height(4.0, 2.0, 3.11e6), 8.0 * expected, 1e-4 * expected);
  EXPECT_THROW(grid::first_cell_height(1.0, -1.0, 3.11e6), grid::GridError);
}

TEST(CellCounts, LevelsRefineBySqrtTwoPerDirection) {
  const auto c = grid::cell_counts(grid::GridLevel::Coarse),
             m = grid::cell_counts(grid::GridLevel::Medium),
             f = grid::cell_counts(grid::GridLevel::Fine);
  EXPECT_NEAR(m.total(), 200000, 2000);
  for (const auto& [a, b] : {std::pair{c, m}, std::pair{m, f}}) {
    EXPECT_NEAR(static_cast<double>(b.i) / a.i, std::sqrt(2.0), 0.02);
    EXPECT_NEAR(static_cast<double>(b.j) / a.j, std::sqrt(2.0), 0.03);
    EXPECT_NEAR(static_cast<double>(b.k) / a.k, std::sqrt(2.0), 0.02);
    EXPECT_EQ(a.j % 2, 0);
  }
  const auto n = grid::cell_counts(50000L);
  EXPECT_NEAR(static_cast<double>(n.total()), 50000.0, 3000.0);
  EXPECT_THROW(grid::cell_counts(10L), grid::GridError);
}

TEST(Quality, UnitBoxIsPerfectAndVolumesSumToOne) {
  const auto g = box(5);
  const auto r = grid::assess_quality(g);
  EXPECT_TRUE(r.passed);
  EXPECT_NEAR(r.min_jacobian, 1.0, 1e-12);
  EXPECT_NEAR(r.max_wall_angle_deg, 0.0, 1e-9);
  EXPECT_NEAR(r.max_expansion_ratio, 1.0, 1e-12);
  double v = 0.0;
  for (int k = 0; k < 4; ++k)
    for (int j = 0; j < 4; ++j)
      for (int i = 0; i < 4; ++i) v += grid::cell_volume(g, i, j, k);
  EXPECT_NEAR(v, 1.0, 1e-12);
}

TEST(Quality, WedgeCellAtAPolarLineHasTheRightVolume) {
  // Collapse the i = 0 face of a unit cube onto the line y = 0.5 (a polar line): a prism of
  // volume 1/2 that must count as valid (its degenerate corners are skipped).
  auto g = box(2);
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < 2; ++j) g.point(0, j, k).y() = 0.5;
  EXPECT_NEAR(grid::cell_volume(g, 0, 0, 0), 0.5, 1e-12);
  const auto r = grid::assess_quality(g);
  EXPECT_EQ(r.polar_cells, 1u);
  EXPECT_EQ(r.negative_cells, 0u);
  EXPECT_GT(r.min_jacobian, 0.0);
}

TEST(Quality, DetectsADeliberatelyFoldedGridAndNamesTheCell) {
  auto g = box(5);
  g.point(2, 2, 2).x() = 0.9;  // pushed past its i+1 neighbour: the cells around it fold
  const auto r = grid::assess_quality(g);
  EXPECT_FALSE(r.passed);
  EXPECT_GT(r.negative_cells, 0u);
  ASSERT_FALSE(r.failures.empty());
  EXPECT_NE(r.failures.front().find("cell (i "), std::string::npos);
  try {
    grid::require_passed(r);
    FAIL() << "a failing grid must throw";
  } catch (const grid::GridError& e) {
    EXPECT_NE(std::string(e.what()).find("non-positive cells"), std::string::npos);
  }
  const auto j = grid::to_json(r);
  for (const char* key :
       {"cells", "min_jacobian", "max_wall_angle_deg", "max_expansion_ratio", "passed"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_FALSE(j["passed"].get<bool>());
}

TEST(Quality, DetectsAFoldedWallFace) {
  auto g = box(4);
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) g.point(i, j, 1).z() = -0.2;  // first layer inside the wall
  const auto r = grid::assess_quality(g);
  EXPECT_FALSE(r.passed);
  EXPECT_GT(r.folded_faces, 0u);
}

// A hull side y = w + t z that meets the waterplane z = 0 at atan(1/t) from the vertical plane
// (V flare, wall normal (0, 1, -t)/sqrt(1 + t^2)): the k lines follow the normal except on the
// waterline row (j = nj - 1, tagged Symmetry like the hull grid's), whose line must stay in
// z = 0 and leaves the wall at phi from the normal projected into z = 0, (0, 1, 0).
grid::StructuredGrid oblique_waterline(double t, double phi, Boundary waterline_tag) {
  grid::StructuredGrid g;
  g.ni = 5, g.nj = 5, g.nk = 4;
  g.points.resize(static_cast<std::size_t>(g.ni * g.nj * g.nk));
  const Eigen::Vector3d n = Eigen::Vector3d(0.0, 1.0, -t).normalized();
  const Eigen::Vector3d top(std::sin(phi), std::cos(phi), 0.0);
  for (int k = 0; k < g.nk; ++k)
    for (int j = 0; j < g.nj; ++j)
      for (int i = 0; i < g.ni; ++i) {
        const double z = -1.0 + static_cast<double>(j) / (g.nj - 1);
        const Eigen::Vector3d wall(0.25 * i, 0.5 + t * z, z);
        g.point(i, j, k) = wall + 0.1 * k * (j == g.nj - 1 ? top : n);
      }
  for (int s = 0; s < 6; ++s) g.fill_tags(static_cast<Side>(s), Boundary::FarField);
  g.fill_tags(Side::KMin, Boundary::Wall);
  g.fill_tags(Side::JMax, waterline_tag);
  return g;
}

TEST(Quality, WaterlineRowsAreMeasuredAgainstTheNormalInTheWaterplane) {
  const double t = 0.8, deg = 180.0 / std::numbers::pi;
  const double flare = std::atan(t) * deg;  // raw angle of a line along (0, 1, 0): 38.66 deg
  // Line in z = 0 along the projected normal: the best a waterline line can do. Gated 0, raw
  // the flare angle; passes.
  const auto r = grid::assess_quality(oblique_waterline(t, 0.0, Boundary::Symmetry));
  EXPECT_NEAR(r.max_wall_angle_deg, 0.0, 1e-5);  // acos of a cosine within round-off of 1
  EXPECT_NEAR(r.max_wall_angle_raw_deg, flare, 1e-9);
  EXPECT_EQ(r.negative_cells, 0u);
  EXPECT_TRUE(r.passed) << (r.failures.empty() ? "" : r.failures.front());
  const auto j = grid::to_json(r);
  EXPECT_NEAR(j["max_wall_angle_raw_deg"].get<double>(), flare, 1e-9);
  EXPECT_TRUE(j.contains("mean_wall_angle_raw_deg"));
  // A waterline line turned 25 deg inside z = 0 away from the projected normal: skewed, fails.
  const double phi = 25.0 / deg;
  const auto s = grid::assess_quality(oblique_waterline(t, phi, Boundary::Symmetry));
  EXPECT_NEAR(s.max_wall_angle_deg, 25.0, 1e-9);
  EXPECT_NEAR(s.max_wall_angle_raw_deg, std::acos(std::cos(phi) / std::hypot(1.0, t)) * deg, 1e-9);
  EXPECT_FALSE(s.passed);
  bool named = false;
  for (const auto& f : s.failures) named |= f.find("wall-normal angle") != std::string::npos;
  EXPECT_TRUE(named);
  // The projection applies to symmetry rows only: the same row on a far-field side is measured
  // against the wall normal itself and fails by the flare.
  const auto o = grid::assess_quality(oblique_waterline(t, 0.0, Boundary::FarField));
  EXPECT_NEAR(o.max_wall_angle_deg, flare, 1e-9);
  EXPECT_FALSE(o.passed);
}

namespace {

// A mirror-symmetric O-O-like block for the untangling tests: ni × 9 × 8 points, y from -1 to
// 1 (keel row j = 4 on y = 0), k outward along -z from the wall at k = 0.
grid::StructuredGrid mirror_block(int ni) {
  grid::StructuredGrid g;
  g.ni = ni, g.nj = 9, g.nk = 8;
  g.points.resize(static_cast<std::size_t>(g.ni * g.nj * g.nk));
  for (int k = 0; k < g.nk; ++k)
    for (int j = 0; j < g.nj; ++j)
      for (int i = 0; i < g.ni; ++i)
        g.point(i, j, k) = Eigen::Vector3d(0.125 * i, -1.0 + 0.25 * j, -1.0 - 0.125 * k);
  for (int s = 0; s < 6; ++s) g.fill_tags(static_cast<Side>(s), Boundary::FarField);
  g.fill_tags(Side::KMin, Boundary::Wall);
  return g;
}

// Port mirrors starboard exactly, and every point where kept(i, j, k) holds is where it was.
template <class Kept>
void expect_mirrored_and_kept(const grid::StructuredGrid& g,
                              const decltype(grid::StructuredGrid::points)& original, Kept kept) {
  for (int k = 0; k < g.nk; ++k)
    for (int j = 0; j < g.nj; ++j)
      for (int i = 0; i < g.ni; ++i) {
        const auto& p = g.point(i, j, k);
        const auto& m = g.point(i, g.nj - 1 - j, k);
        EXPECT_EQ(p.x(), m.x());
        EXPECT_EQ(p.y(), -m.y());
        EXPECT_EQ(p.z(), m.z());
        if (kept(i, j, k)) {
          EXPECT_EQ(p, original[static_cast<std::size_t>(i + g.ni * (j + g.nj * k))])
              << i << " " << j << " " << k;
        }
      }
}

}  // namespace

// A mirror-symmetric O-O-like block (y from -1 to 1, keel row j = nh - 1 on y = 0, k outward
// along -z) with one point above the first layer pushed past its i + 1 neighbour (and its port
// mirror): the untangling must give positive cells again without moving the wall, the first
// layer or anything far from the fold, keep the mirror symmetry, and leave a valid grid alone.
TEST(VolumeRepair, UntanglesAFoldOffTheWallAndLeavesValidGridsAlone) {
  grid::StructuredGrid g = mirror_block(9);
  const int nh = 5;
  grid::StructuredGrid valid = g;
  EXPECT_EQ(grid::detail::untangle_off_wall(valid, nh, {}), 0);
  EXPECT_EQ(valid.points, g.points);
  const auto original = g.points;
  g.point(4, 6, 3).x() += 0.2;  // past x(5) = 0.625 by 0.075
  g.point(4, 2, 3).x() += 0.2;
  ASSERT_GT(grid::assess_quality(g).negative_cells, 0u);
  EXPECT_EQ(grid::detail::untangle_off_wall(g, nh, {}), 0);
  const auto r = grid::assess_quality(g);
  EXPECT_EQ(r.negative_cells, 0u);
  EXPECT_EQ(r.negative_pyramids, 0u);
  EXPECT_GT(r.min_jacobian, 0.0);
  EXPECT_TRUE(r.passed) << (r.failures.empty() ? "" : r.failures.front());
  expect_mirrored_and_kept(g, original, [](int i, int, int k) {
    return k <= 1 || std::abs(i - 4) > 4 || std::abs(k - 3) > 4;
  });
  for (int k = 0; k < g.nk; ++k)
    for (int i = 0; i < g.ni; ++i) EXPECT_EQ(g.point(i, nh - 1, k).y(), 0.0);
  // A wall-layer cell inverted (a first-layer point pushed through the wall): a surface-grid
  // defect nothing above the first layer can cure, so the grid is left as it is.
  grid::StructuredGrid wall = valid;
  wall.point(4, 6, 1).z() = -0.9;  // above the wall point at z = -1
  wall.point(4, 2, 1).z() = -0.9;
  const auto before = wall.points;
  EXPECT_GT(grid::detail::untangle_off_wall(wall, nh, {}), 0);
  EXPECT_EQ(wall.points, before);
}

// Off-wall expansion relaxation: a point of the keel row and its girth neighbours pushed along i
// over k = 2 .. 6 (edges 0.215 and 0.035 m beside the even 0.125 m: ratio 6.1) is evened out to
// the target (0.95 x the limit of 4) without moving the wall, the first layer or anything beyond
// the pushed lines' neighbours, keeping the keel in y = 0, port the mirror of starboard and every
// cell positive; a grid within the limit is left as it is.
TEST(VolumeRepair, RelaxesAnOffWallExpansionOverTheLimitAndLeavesEvenGridsAlone) {
  grid::StructuredGrid g = mirror_block(13);
  const int nh = 5;
  grid::StructuredGrid even = g;
  EXPECT_EQ(grid::detail::relax_expansion_off_wall(even, nh, {}), 0);
  EXPECT_EQ(even.points, g.points);
  const auto original = g.points;
  for (int k = 2; k <= 6; ++k)
    for (int j = 3; j <= 5; ++j) g.point(6, j, k).x() += (k == 2 || k == 6 ? 0.045 : 0.09);
  const auto before = grid::assess_quality(g);
  ASSERT_GT(before.max_expansion_ratio, 6.0);
  ASSERT_EQ(before.negative_cells, 0u);
  EXPECT_GT(grid::detail::relax_expansion_off_wall(g, nh, {}), 0);
  const auto r = grid::assess_quality(g);
  EXPECT_LE(r.max_expansion_ratio, 0.95 * 4.0 + 1e-12) << r.max_expansion_at;
  EXPECT_EQ(r.negative_cells, 0u);
  EXPECT_GT(r.min_jacobian, 0.0);
  EXPECT_TRUE(r.passed) << (r.failures.empty() ? "" : r.failures.front());
  expect_mirrored_and_kept(g, original, [](int i, int j, int k) {
    return k <= 1 || k == 7 || std::abs(i - 6) > 1 || std::abs(j - 4) > 2;
  });
  for (int k = 0; k < g.nk; ++k)
    for (int i = 0; i < g.ni; ++i) EXPECT_EQ(g.point(i, nh - 1, k).y(), 0.0);
  // A ratio over the limit in the first layer (k = 1) stays: nothing is moved at all.
  grid::StructuredGrid wall = even;
  for (int j = 3; j <= 5; ++j) wall.point(6, j, 1).x() += 0.09;
  for (int j = 3; j <= 5; ++j) wall.point(6, j, 4).x() += 0.09;
  const auto before_wall = wall.points;
  EXPECT_EQ(grid::detail::relax_expansion_off_wall(wall, nh, {}), -1);
  EXPECT_EQ(wall.points, before_wall);
}

// An inverted wall-layer cell at one end of the block must not stop the untangling of a fold at
// the other end (the whole grid used to be skipped: KCS's bow columns then depended on a wall
// cell at the stern).
TEST(VolumeRepair, UntanglesAFoldAwayFromAnInvertedWallCell) {
  grid::StructuredGrid g = mirror_block(17);
  const int nh = 5;
  const auto original = g.points;
  g.point(4, 6, 3).x() += 0.2;  // the fold off the wall, as in the test above
  g.point(4, 2, 3).x() += 0.2;
  g.point(13, 6, 1).z() = -0.9;  // the wall-layer defect, 9 cells away
  g.point(13, 2, 1).z() = -0.9;
  auto fails_near = [&](int i0, int i1) {
    std::size_t n = 0, c = 0;
    const auto pos = grid::positive_cells(g, 0.0);
    for (int k = 0; k + 1 < g.nk; ++k)
      for (int j = 0; j + 1 < g.nj; ++j)
        for (int i = 0; i + 1 < g.ni; ++i, ++c)
          if (!pos[c] && i >= i0 && i <= i1) ++n;
    return n;
  };
  ASSERT_GT(fails_near(0, 8), 0u);
  ASSERT_GT(fails_near(9, 15), 0u);
  EXPECT_GT(grid::detail::untangle_off_wall(g, nh, {}), 0);  // the wall cells still fail
  EXPECT_EQ(fails_near(0, 8), 0u);
  EXPECT_GT(fails_near(9, 15), 0u);
  expect_mirrored_and_kept(g, original, [](int i, int, int k) { return k <= 1 && i != 13; });
}

// A j face above the first layer folded over itself (four of its points pushed: warp about
// 128 deg) while every cell keeps positive corner Jacobians and face pyramids: the untangling
// used to leave such a grid as it was (nothing failed its cell checks). It must unfold the face
// without lowering the smallest corner Jacobian, moving the wall or the first layer, or breaking
// the mirror symmetry.
TEST(VolumeRepair, UnfoldsAFaceFoldedOverItselfWithValidCells) {
  grid::StructuredGrid g = mirror_block(9);
  const int nh = 5;
  const struct {
    int i, k;
    Eigen::Vector3d d;
  } pushed[] = {{4, 3, {0.036, 0.027, 0.009}},
                {4, 4, {0.006, -0.177, 0.015}},
                {5, 3, {-0.079, 0.005, 0.009}},
                {5, 4, {-0.016, 0.068, -0.043}}};
  for (const auto& p : pushed) {
    g.point(p.i, 6, p.k) += p.d;
    const Eigen::Vector3d& s = g.point(p.i, 6, p.k);
    g.point(p.i, 2, p.k) = Eigen::Vector3d(s.x(), -s.y(), s.z());
  }
  const auto original = g.points;
  const auto before = grid::assess_quality(g);
  ASSERT_EQ(before.negative_cells, 0u);
  ASSERT_EQ(before.negative_pyramids, 0u);
  ASSERT_GT(before.min_jacobian, 0.0);
  ASSERT_EQ(before.warped_faces, 2u);  // the j face at j = 6 and its port mirror
  ASSERT_GT(before.max_face_warp_deg, 120.0);
  std::vector<char> cells;
  EXPECT_EQ(grid::detail::folded_face_cells(g, 90.0, cells), before.warped_faces);
  EXPECT_EQ(std::count(cells.begin(), cells.end(), 1), 4);  // two cells on each face
  EXPECT_EQ(grid::detail::untangle_off_wall(g, nh, {}), 0);
  const auto r = grid::assess_quality(g);
  EXPECT_EQ(r.warped_faces, 0u);
  EXPECT_LT(r.max_face_warp_deg, 90.0);
  EXPECT_EQ(r.negative_cells, 0u);
  EXPECT_EQ(r.negative_pyramids, 0u);
  EXPECT_GE(r.min_jacobian, before.min_jacobian);
  // The pushes shortened an i edge (expansion above the gate's limit): no move may raise it.
  EXPECT_LE(r.max_expansion_ratio, before.max_expansion_ratio);
  EXPECT_NE(g.points, original);
  expect_mirrored_and_kept(g, original, [](int, int, int k) { return k <= 1; });
}

using hullopt::test::twisted_wall_cell;

TEST(FiniteVolume, FacePyramidsOfACubeAreOneSixthAndFacesFlatAndOrthogonal) {
  // Unit cube: every face pyramid to the centre has volume (1/3) * 1 * 1/2.
  const auto p = grid::face_pyramids(box(2), 0, 0, 0);
  for (double v : p) EXPECT_NEAR(v, 1.0 / 6.0, 1e-14);
  const auto r = grid::assess_quality(box(5));
  EXPECT_TRUE(r.fv_passed);
  EXPECT_EQ(r.negative_pyramids, 0u);
  EXPECT_NEAR(r.min_pyramid_ratio, 1.0 / 6.0, 1e-12);  // pyramid / cell volume of any cube
  EXPECT_NEAR(r.max_non_orthogonality_deg, 0.0, 1e-6);
  EXPECT_NEAR(r.min_face_flatness, 1.0, 1e-12);
  EXPECT_NEAR(r.max_face_warp_deg, 0.0, 1e-6);
}

TEST(FiniteVolume, ShearedCellHasItsClosedFormNonOrthogonality) {
  // Shear x += 0.5 z: the k faces stay normal to z, the centres of two k-neighbours are offset by
  // (0.5 h, 0, h): non-orthogonality atan(0.5) = 26.57 deg on every internal k face.
  auto g = box(3);
  for (auto& q : g.points) q.x() += 0.5 * q.z();
  const auto r = grid::assess_quality(g);
  EXPECT_NEAR(r.max_non_orthogonality_deg, std::atan(0.5) * 180.0 / std::numbers::pi, 1e-9);
  EXPECT_TRUE(r.fv_passed);
}

TEST(FiniteVolume, WedgeCellAtAPolarLineHasPositivePyramids) {
  auto g = box(2);
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < 2; ++j) g.point(0, j, k).y() = 0.5;
  const auto p = grid::face_pyramids(g, 0, 0, 0);
  EXPECT_EQ(p[0], 0.0);  // the collapsed IMin face
  for (std::size_t f = 1; f < 6; ++f) EXPECT_GT(p[f], 0.0) << "face " << f;
  EXPECT_TRUE(grid::assess_quality(g).fv_passed);
}

TEST(FiniteVolume, ThinTwistedWallCellFailsThePyramidCheckAndTheDefaultGate) {
  const auto g = twisted_wall_cell(1.0);
  auto r = grid::assess_quality(g);
  EXPECT_EQ(r.negative_cells, 0u);  // what the gate measured before: positive Jacobians, volume
  EXPECT_GT(r.min_jacobian, 0.0);
  EXPECT_FALSE(r.fv_passed);
  EXPECT_GE(r.negative_pyramids, 1u);
  EXPECT_LT(grid::face_pyramids(g, 0, 0, 0)[4], 0.0);  // the wall face (KMin)
  ASSERT_FALSE(r.fv_failures.empty());
  EXPECT_NE(r.fv_failures.front().find("face KMin pyramid volume"), std::string::npos);
  EXPECT_FALSE(r.passed);  // in the gate by default
  EXPECT_THROW(grid::require_passed(r), grid::GridError);
  EXPECT_FALSE(grid::to_json(r)["fv_passed"].get<bool>());
  EXPECT_FALSE(grid::pyramid_valid_cells(g).front());
  grid::QualityLimits lenient;
  lenient.face_pyramids_in_gate = false;
  r = grid::assess_quality(g, lenient);
  EXPECT_TRUE(r.passed);  // the hexahedral gate alone
  // The same wall quad under a first layer ten times thicker is a valid finite-volume cell.
  const auto thick = grid::face_pyramids(twisted_wall_cell(10.0), 0, 0, 0);
  for (double v : thick) EXPECT_GT(v, 0.0);
  EXPECT_TRUE(grid::pyramid_valid_cells(twisted_wall_cell(10.0)).front());
}

// A quarter circle (radius 1) from the waterline (1, 0) to the keel (0, -1), as points.
grid::detail::Polyline2 arc(double a0, double a1, int n) {
  grid::detail::Polyline2 out;
  for (int k = 0; k <= n; ++k) {
    const double a = a0 + (a1 - a0) * k / n;
    out.emplace_back(std::cos(a), -std::sin(a));
  }
  return out;
}

double arc_length(const grid::detail::Polyline2& pl) {
  double l = 0;
  for (std::size_t k = 1; k < pl.size(); ++k) l += (pl[k] - pl[k - 1]).norm();
  return l;
}

TEST(SectionChain, OverlappingAndDuplicatedPiecesJoinIntoOneCurve) {
  const double pi = std::numbers::pi, tol = 1e-3;
  // Three trimmed pieces that overlap by 10 degrees, one reversed, one repeated, one sliver
  // lying on another: the chain must be the quarter circle once, keel to waterline.
  std::vector<grid::detail::Polyline2> pieces = {
      arc(0.0, 0.22 * pi, 40), arc(0.5 * pi, 0.17 * pi, 60), arc(0.0, 0.22 * pi, 40),
      arc(0.05 * pi, 0.1 * pi, 5)};
  const auto c = grid::detail::chain_pieces(pieces, tol);
  ASSERT_TRUE(c.ok);
  EXPECT_NEAR(c.points.front().x(), 0.0, 1e-12);      // keel on the centreplane
  EXPECT_NEAR(c.points.back().y(), 0.0, 1e-12);       // waterline on the waterplane
  EXPECT_NEAR(arc_length(c.points), 0.5 * pi, 2e-3);  // once around, not doubled back
  EXPECT_LE(c.max_gap, tol);                          // the overlap is not reported as a gap
  // The girth angle never runs backwards (no strand traced twice).
  for (std::size_t k = 1; k < c.points.size(); ++k)
    EXPECT_LE(std::atan2(-c.points[k].y(), c.points[k].x()),
              std::atan2(-c.points[k - 1].y(), c.points[k - 1].x()) + 1e-9)
        << k;
  EXPECT_EQ(c.keel_closed, 0.0);
}

TEST(SectionChain, FlatBottomShortOfTheCentreplaneIsClosedHorizontally) {
  // Side from the waterline down to the bilge, flat bottom stopping 8 tol short of y = 0.
  const double tol = 1e-3;
  grid::detail::Polyline2 side = {{1.0, 0.0}, {1.0, -0.5}, {0.9, -0.9}, {0.5, -1.0}};
  grid::detail::Polyline2 bottom = {{0.5, -1.0}, {0.2, -1.0}, {0.008, -1.0}};
  auto c = grid::detail::chain_pieces({side, bottom}, tol);
  ASSERT_TRUE(c.ok);
  EXPECT_NEAR(c.keel_closed, 0.008, 1e-15);
  EXPECT_EQ(c.points.front(), nurbs::Point2(0.0, -1.0));
  // A sloping end or a wide gap is not a flat bottom: no chain.
  bottom.back() = {0.05, -0.9};
  EXPECT_FALSE(grid::detail::chain_pieces({side, bottom}, tol).ok);
  bottom.back() = {0.1, -1.0};
  EXPECT_FALSE(grid::detail::chain_pieces({side, bottom}, tol).ok);
}

TEST(SectionChain, BottomRunningOnUnderATangentBilgeIsJoinedWhereTheyMeet) {
  // KVLCC2 at x = 1.35 m: the flat-bottom piece (coarse, 9 points) runs 29 mm on under the
  // bilge piece, which leaves it tangentially, so no point of either lies within tol of the
  // other's end. Joined at the bottom's end the chain doubled back over those 29 mm.
  const double pi = std::numbers::pi, tol = 1e-3, r = 0.07, y0 = 0.431;
  grid::detail::Polyline2 bottom, bilge;
  for (int k = 0; k <= 8; ++k) bottom.emplace_back(0.46 * k / 8, -1.0);
  for (int k = 0; k <= 40; ++k) {
    const double a = 0.5 * pi * k / 40;
    bilge.emplace_back(y0 + r * std::sin(a), -1.0 + r * (1.0 - std::cos(a)));
  }
  bilge.emplace_back(y0 + r, 0.0);
  const auto c = grid::detail::chain_pieces({bilge, bottom}, tol);
  ASSERT_TRUE(c.ok);
  EXPECT_EQ(c.points.front(), nurbs::Point2(0.0, -1.0));
  for (std::size_t k = 1; k < c.points.size(); ++k)
    EXPECT_GE(c.points[k].x(), c.points[k - 1].x() - 1e-12) << "girth runs back at " << k;
  EXPECT_NEAR(arc_length(c.points), y0 + 0.5 * pi * r + (1.0 - r), 2e-3);
  EXPECT_LE(c.max_gap, tol);
}

TEST(SurfaceGrid, PointsLieOnTheNurbsWithinOneMillionthLpp) {
  const auto& hull = parent(0.0);
  const grid::detail::HullProjector projector(hull);
  const auto sg = grid::detail::make_surface_grid(hull, projector, 41, 12, std::nullopt);
  double worst = 0.0;
  for (const auto& p : sg.points) {
    // Distance by the kernel's own global projection (independent of the grid's projector).
    double d = std::numeric_limits<double>::infinity();
    for (const auto& patch : hull.patches)
      d = std::min(d, nurbs::project(patch.surface, p).distance);
    worst = std::max(worst, d);
    EXPECT_LE(p.z(), 1e-12);
    EXPECT_GE(p.y(), -1e-12);
  }
  EXPECT_LT(worst, 1e-6 * hull.lpp);
  // Keel line on the centreplane, waterline row on the waterplane, poles on the axis.
  for (int i = 0; i < sg.ni; ++i) {
    EXPECT_EQ(sg.at(i, 0).y(), 0.0);
    EXPECT_EQ(sg.at(i, sg.nh - 1).z(), 0.0);
  }
  for (int h = 0; h < sg.nh; ++h) {
    EXPECT_EQ(sg.at(0, h), sg.at(0, 0));
    EXPECT_EQ(sg.at(sg.ni - 1, h), sg.at(sg.ni - 1, 0));
  }
}

class Parents : public ::testing::TestWithParam<double> {};

TEST_P(Parents, CoarseGridPassesTheGateWithTheContractTags) {
  const auto out = grid::generate_hull_grid(parent(GetParam()), coarse());
  const auto& g = out.grid;
  EXPECT_TRUE(out.report.passed);
  EXPECT_GT(out.report.min_jacobian, 0.0);
  EXPECT_GT(out.report.polar_cells, 0u);
  EXPECT_LT(out.report.mean_wall_angle_deg, 1.0);
  EXPECT_EQ(g.cell_count(), static_cast<std::size_t>(coarse().cells.total()));
  EXPECT_EQ(g.tag(Side::KMin, 3, 3), Boundary::Wall);
  EXPECT_EQ(g.tag(Side::KMax, 3, 3), Boundary::FarField);
  EXPECT_EQ(g.tag(Side::JMin, 3, 3), Boundary::Symmetry);
  EXPECT_EQ(g.tag(Side::IMin, 3, 3), Boundary::Polar);
  // The finite-volume check is in the default gate: no face pyramid of the grid non-positive.
  EXPECT_TRUE(out.report.fv_passed);
  EXPECT_EQ(out.report.negative_pyramids, 0u);
  EXPECT_GT(out.report.min_pyramid_ratio, 0.0);
  // First-cell height: the k = 1 points sit y1 off the wall, except in the patches thickened for
  // the finite-volume check (at most 4 y1, on a minority of the wall points).
  const double y1 = grid::first_cell_height(g.lpp, 1.0, 3.11e6);
  std::vector<double> h1;
  for (int j = 0; j < g.nj; ++j)
    for (int i = 1; i + 1 < g.ni; ++i)
      h1.push_back((g.point(i, j, 1) - g.point(i, j, 0)).norm() / y1);
  std::sort(h1.begin(), h1.end());
  EXPECT_NEAR(h1[h1.size() / 2], 1.0, 1e-6);  // the median point: exactly the target
  EXPECT_NEAR(h1.front(), 1.0, 1e-6);
  EXPECT_LE(h1.back(), 4.0);
  EXPECT_LE(h1.back(), out.report.max_first_layer_factor * (1.0 + 1e-9));
  const auto thick = std::count_if(h1.begin(), h1.end(), [](double v) { return v > 1.0 + 1e-6; });
  EXPECT_LT(static_cast<double>(thick), 0.3 * static_cast<double>(h1.size()));
  EXPECT_LE(static_cast<std::size_t>(thick), out.report.thickened_wall_points);
  // Symmetry rows on z = 0, port the mirror of starboard, polar lines on the x axis.
  for (int k = 0; k < g.nk; k += 5)
    for (int i = 0; i < g.ni; i += 7) {
      EXPECT_EQ(g.point(i, 0, k).z(), 0.0);
      EXPECT_EQ(g.point(i, g.nj - 1, k).z(), 0.0);
      EXPECT_EQ(g.point(i, 3, k).y(), -g.point(i, g.nj - 4, k).y());
    }
  for (int k = 0; k < g.nk; ++k) EXPECT_EQ(g.point(0, 5, k), g.point(0, 9, k));
}

TEST_P(Parents, MediumGridPassesTheGate) {
  // The paper's optimization grid (80 x 48 x 52 cells). Its stern cap used to fail on the U
  // parent (girth points projected onto the skeg's profile edge, twisted wall quads).
  grid::GridSettings st;
  st.cells = grid::cell_counts(grid::GridLevel::Medium);
  const auto out = grid::build_hull_grid_unchecked(parent(GetParam()), st);
  for (const auto& f : out.report.failures) ADD_FAILURE() << f;
  EXPECT_TRUE(out.report.passed);
  EXPECT_GT(out.report.min_jacobian, 0.0);
  EXPECT_EQ(out.report.folded_faces, 0u);
  EXPECT_LE(out.report.max_wall_angle_deg, 15.0);
  EXPECT_LE(out.report.max_expansion_ratio, 4.0);
  EXPECT_EQ(out.grid.cell_count(), static_cast<std::size_t>(st.cells.total()));
}

TEST_P(Parents, MediumSurfaceGridStaysOnTheNurbsAndOffTheProfileEdge) {
  // Medium surface grid (81 stations, 25 half-girth points): every cap point within 1e-6 Lpp of
  // the NURBS (independent of the grid's projector), and every girth point between keel and
  // waterline off the centreplane (y > 0): a point there would sit on the stern or stem profile
  // edge and give a degenerate wall quad. Positive signed area of every wall quad in the frontal
  // view of the caps (the cap is a graph over it, so this is the no-fold condition of the cap
  // grid).
  const auto& hull = parent(GetParam());
  const grid::detail::HullProjector projector(hull);
  const auto sg = grid::detail::make_surface_grid(hull, projector, 81, 25, std::nullopt);
  double worst = 0.0;  // the cap stations (the x-sections are checked at coarse size above)
  for (int i = 0; i < sg.ni; ++i)
    if (i <= sg.bow_cap || i >= sg.ni - 1 - sg.stern_cap)
      for (int h = 0; h < sg.nh; ++h) worst = std::max(worst, distance_to_hull(hull, sg.at(i, h)));
  EXPECT_LT(worst, 1e-6 * hull.lpp);
  for (int i = 1; i + 1 < sg.ni; ++i)
    for (int h = 1; h + 1 < sg.nh; ++h)
      EXPECT_GT(sg.at(i, h).y(), 1e-9 * hull.lpp) << "station " << i << " girth point " << h;
  auto frontal_area = [&](int i, int h) {  // (y, z) of the quad (i, h) - (i + 1, h + 1)
    auto yz = [&](int a, int b) { return Eigen::Vector2d(sg.at(a, b).y(), sg.at(a, b).z()); };
    const Eigen::Vector2d d1 = yz(i + 1, h + 1) - yz(i, h), d2 = yz(i, h + 1) - yz(i + 1, h);
    return d1.x() * d2.y() - d1.y() * d2.x();
  };
  for (int i = 0; i < sg.bow_cap; ++i)
    for (int h = 0; h + 1 < sg.nh; ++h) EXPECT_GT(frontal_area(i, h), 0.0) << i << " " << h;
  // i runs towards the pole in the stern cap: the opposite orientation.
  for (int i = sg.ni - 1 - sg.stern_cap; i + 1 < sg.ni; ++i)
    for (int h = 0; h + 1 < sg.nh; ++h) EXPECT_LT(frontal_area(i, h), 0.0) << i << " " << h;
}

TEST_P(Parents, CapUntanglingLeavesTheirSurfaceGridsAsTheyAre) {
  // The 3D untangling of cap quads starts only at a reflex corner (KVLCC2's stern bulb): the
  // parents' caps have none (coarse and medium here; fine checked too, docs/grid.md), so their
  // surface grids are the same point for point with and without it.
  const auto& hull = parent(GetParam());
  const grid::detail::HullProjector projector(hull);
  for (const auto level : {grid::GridLevel::Coarse, grid::GridLevel::Medium}) {
    const auto c = grid::cell_counts(level);
    const int ni = c.i + 1, nh = c.j / 2 + 1;
    const auto raw =
        grid::detail::make_surface_grid(hull, projector, ni, nh, std::nullopt, 12, false);
    EXPECT_EQ(grid::detail::tangled_cap_quads(raw).reflex, 0) << "level " << c.i;
    const auto sg = grid::detail::make_surface_grid(hull, projector, ni, nh, std::nullopt);
    ASSERT_EQ(sg.points.size(), raw.points.size());
    for (std::size_t n = 0; n < sg.points.size(); ++n)
      ASSERT_EQ(sg.points[n], raw.points[n]) << "level " << c.i << " point " << n;
  }
}

TEST_P(Parents, SurfaceRayCapsStayOnTheNurbsAndOrderedAlongTheirRays) {
  // The surface-ray cap layout (CapRays::Always: forced on both caps here, off by default; the
  // cap untangling then acts on it as on a frontal cap): every cap point within 1e-6 Lpp of the
  // NURBS by the kernel's own projection, keel on y = 0, waterline on z = 0, girth points off the
  // centreplane, the stations ordered along each ray (distance from the pole growing), and no
  // reflex cap quad left.
  const auto& hull = parent(GetParam());
  const grid::detail::HullProjector projector(hull);
  const auto c = grid::cell_counts(grid::GridLevel::Coarse);
  const int ni = c.i + 1, nh = c.j / 2 + 1;
  const auto frontal = grid::detail::make_surface_grid(hull, projector, ni, nh, std::nullopt);
  const auto sg = grid::detail::make_surface_grid(hull, projector, ni, nh, std::nullopt, 12, true,
                                                  std::nullopt, grid::detail::CapRays::Always);
  const double L = hull.lpp;
  int differ = 0;
  for (int cap = 0; cap < 2; ++cap) {
    const int n = cap == 0 ? sg.bow_cap : sg.stern_cap;
    auto idx = [&](int q) { return cap == 0 ? q : ni - 1 - q; };
    for (int h = 0; h < nh; ++h) {
      double last = -1.0;
      for (int q = 1; q < n; ++q) {
        const auto& p = sg.at(idx(q), h);
        if ((p - frontal.at(idx(q), h)).norm() > 1e-6 * L) ++differ;
        EXPECT_LT(distance_to_hull(hull, p), 1e-6 * L) << cap << " " << q << " " << h;
        if (h == 0) {
          EXPECT_EQ(p.y(), 0.0);
        }
        if (h == nh - 1) {
          EXPECT_EQ(p.z(), 0.0);
        }
        if (h > 0 && h + 1 < nh) {
          EXPECT_GT(p.y(), 0.0);
        }
        // Arc length from the pole along the ray grows station by station (the chord to the
        // previous station is not zero and the stations do not come back towards the pole).
        const double d = (p - sg.at(idx(q - 1), h)).norm();
        EXPECT_GT(d, 1e-6 * L) << cap << " " << q << " " << h;
        const double r = (p - sg.at(idx(0), h)).norm();
        EXPECT_GT(r, 0.5 * last) << cap << " " << q << " " << h;
        last = r;
      }
    }
  }
  EXPECT_GT(differ, 0) << "the surface rays were not used";
  const auto t = grid::detail::tangled_cap_quads(sg);
  EXPECT_EQ(t.reflex, 0);
  std::printf(
      "surface-ray caps: %d points differ from the frontal caps, %d reflex, %d poor quads\n",
      differ, t.reflex, t.poor);
  // The default (CapRays::Off) is the frontal cap, point for point.
  const auto off = grid::detail::make_surface_grid(hull, projector, ni, nh, std::nullopt, 12, true,
                                                   std::nullopt, grid::detail::CapRays::Off);
  for (std::size_t k = 0; k < off.points.size(); ++k) ASSERT_EQ(off.points[k], frontal.points[k]);
}

TEST(HullProjector, ProjectPlaneLandsOnTheHullInThePlane) {
  // Closest points on hull ∩ {p · n = 0} for planes through the x axis: on the NURBS (kernel's
  // own projection), in the plane, and within the given reach of the query.
  const auto& hull = parent(0.0);
  const grid::detail::HullProjector projector(hull);
  const double L = hull.lpp;
  int found = 0;
  for (double deg : {-90.0, -60.0, -30.0, -5.0})
    for (double xf : {0.02, 0.3, 0.9}) {
      const double a = deg * std::numbers::pi / 180.0;
      const nurbs::Point3 er(0.0, std::cos(a), std::sin(a)), n(0.0, -std::sin(a), std::cos(a));
      // A query off the plane near the hull: the free closest point of a point on the ray.
      const auto near = projector.project(nurbs::Point3(xf * L, 0.0, 0.0) + 0.05 * L * er);
      const nurbs::Point3 q = near.point + 0.003 * L * n;
      const auto hit = projector.project_plane(q, n, 0.05 * L, &near);
      if (!hit) continue;
      ++found;
      EXPECT_NEAR(hit->point.dot(n), 0.0, 1e-9 * L) << deg << " " << xf;
      EXPECT_LT(distance_to_hull(hull, hit->point), 1e-6 * L) << deg << " " << xf;
      EXPECT_LT((hit->point - q).norm(), 0.05 * L);
    }
  EXPECT_GE(found, 10);
}

INSTANTIATE_TEST_SUITE_P(VAndU, Parents, ::testing::Values(0.0, 1.0));

TEST(Robustness, BlendsBetweenTheParentsPassTheGate) {
  // T over [0, 1] by Eq. 11 (the Lackenby dCp/dLp part of the box is not in the nurbs layer yet).
  for (double t : {0.25, 0.5, 0.75}) {
    SCOPED_TRACE(t);
    const auto hull = nurbs::blend(parent(0.0), parent(1.0), t);
    EXPECT_NO_THROW((void)grid::generate_hull_grid(hull, coarse()));
  }
}

TEST(Writers, Plot3dRoundTripsThePoints) {
  const auto g = box(4);
  const auto file = std::filesystem::temp_directory_path() / "hullopt_test_grid.xyz";
  grid::write_plot3d(g, file);
  const auto back = grid::read_plot3d(file);
  ASSERT_EQ(back.point_count(), g.point_count());
  for (std::size_t n = 0; n < g.point_count(); ++n) EXPECT_EQ(back.points[n], g.points[n]);
  std::filesystem::remove(file);
}

TEST(Writers, VtsHasTheExtentAndEveryPoint) {
  const auto g = box(3);
  const auto file = std::filesystem::temp_directory_path() / "hullopt_test_grid.vts";
  grid::write_vts(g, file);
  std::ifstream in(file);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  EXPECT_NE(text.find("WholeExtent=\"0 2 0 2 0 2\""), std::string::npos);
  const std::string tag = "NumberOfComponents=\"3\" format=\"ascii\">\n";
  const auto at = text.find(tag);
  ASSERT_NE(at, std::string::npos);
  std::istringstream pts(text.substr(at + tag.size()));
  int count = 0;
  double x, y, z;
  while (pts >> x >> y >> z) ++count;
  EXPECT_EQ(count, 27);
  std::filesystem::remove(file);
}

TEST(FiniteVolume, AFaceFoldedOverItselfFailsTheGateAndIsNamed) {
  // The centre point of a 2 x 2 x 2 unit box pushed in y past the box's far side: faces through
  // it turn fan triangles over (faces folded over themselves, as in KVLCC2 medium's stern cap,
  // where the solver diverged).
  auto g = box(3);
  const auto before = grid::assess_quality(g);
  EXPECT_EQ(before.warped_faces, 0u);
  EXPECT_NEAR(before.max_face_warp_deg, 0.0, 1e-9);
  g.point(1, 1, 1).y() = 1.2;  // from 0.5 past the grid's far side at y = 1
  const auto r = grid::assess_quality(g);
  EXPECT_GE(r.max_face_warp_deg, 90.0);
  EXPECT_GT(r.warped_faces, 0u);
  EXPECT_FALSE(r.passed);
  bool named = false;
  for (const auto& f : r.failures) named |= f.find("folded over itself") != std::string::npos;
  EXPECT_TRUE(named);
  EXPECT_NE(r.max_face_warp_at.find("cell (i "), std::string::npos);
  const auto j = grid::to_json(r);
  EXPECT_EQ(j.at("warped_faces").get<std::size_t>(), r.warped_faces);
  // A twisted but not folded face (the V parent's thin twisted wall cell, warp well under 90
  // degrees) is not counted.
  const auto t = grid::assess_quality(twisted_wall_cell(1.0));
  EXPECT_LT(t.max_face_warp_deg, 90.0);
  EXPECT_EQ(t.warped_faces, 0u);
}
