// The O-O volume grid: marching from the wall along progressively smoothed normals (orthogonal,
// exact first-cell height), blended into straight lines to a half-spheroid outer boundary, then
// elliptic smoothing: Laplace whose weight vanishes near the wall, or the Poisson solver with wall
// control functions (elliptic.cpp). Port side = mirrored starboard.
#include "hullopt/grid/hull_grid.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include <fmt/format.h>

#include "elliptic.hpp"
#include "surface_grid.hpp"
#include "volume_repair.hpp"

namespace hullopt::grid {

using nurbs::Point3;

CellCounts cell_counts(GridLevel level) {
  switch (level) {
    case GridLevel::Coarse:
      return {57, 34, 37};
    case GridLevel::Medium:
      return {80, 48, 52};
    case GridLevel::Fine:
      return {113, 68, 74};
  }
  return {};
}

CellCounts cell_counts(long cells) {
  if (cells < 2000 || cells > 200000000L)
    throw GridError("cell count " + std::to_string(cells) +
                    " is out of range: use 2000 to 2e8 cells");
  const CellCounts m = cell_counts(GridLevel::Medium);
  const double f = std::cbrt(static_cast<double>(cells) / static_cast<double>(m.total()));
  CellCounts c;
  c.i = std::max(12, static_cast<int>(std::lround(m.i * f)));
  c.j = std::max(8, 2 * static_cast<int>(std::lround(m.j * f / 2.0)));
  c.k = std::max(8, static_cast<int>(std::lround(m.k * f)));
  return c;
}

double first_cell_height(double lpp, double yplus, double reynolds) {
  if (!(yplus > 0) || !(reynolds > 100.0) || !(lpp > 0))
    throw GridError("first-cell height needs y+ > 0, Rn > 100 and Lpp > 0");
  const double cf = 0.075 / std::pow(std::log10(reynolds) - 2.0, 2);
  return lpp * yplus * std::sqrt(2.0 / cf) / reynolds;
}

namespace {

// Normal-smoothing sweeps per surface spacing marched, and the rings next to each pole smoothed by
// their own spacing, at the medium level and coarser; finer levels scale both (see build_once).
constexpr double kSmoothReach = 14.0;
constexpr int kPolarRings = 3;
constexpr int kCapSweeps = 12;        // frontal smoothing sweeps of the polar caps
constexpr int kOuterSweeps = 200;     // Laplace sweeps evening out the outer points
constexpr double kOuterReach = 0.15;  // marching distance (Lpp) that aims the outer points
// Near the waterplane: share of a row's depth gap to the row above (at the wall) that a rising
// marched line keeps under a line whose rise was cut (see pass 1 in build_once). At 0.1 it never
// acts on the parents or KVLCC2 coarse (their closest rows keep 0.148 of their gap); 0.25 would
// move 39 marching steps of each parent's medium grid.
constexpr double kRiseGapKeep = 0.1;
// Finite-volume repair of the near-wall layers (see build_once).
constexpr int kRepairLayers = 3;       // point layers above the wall checked (cells k 0..2)
constexpr int kRepairRounds = 8;       // raises of the thickening factor
constexpr double kThickenStep = 1.25;  // factor per raise on a failing cell's corners
constexpr double kMaxThicken = 4.0;    // largest local first-cell height / target
// Where every wall-layer cell is positive (the pyramids fail only from thinness, which a thinner
// target first cell, a higher Rn, makes worse: KVLCC2 coarse needs 3.8 at Rn 3.11e6, 6.0 at 4.6e6)
// the factor may go on to these; with an inverted wall quad thickening cannot cure the grid.
constexpr int kRepairRoundsThin = 12;
constexpr double kMaxThickenThin = 8.0;
constexpr double kThickenReach = 30.0;  // d_c / y1: wall distance over which it fades
// The factor spreads over this many rings of neighbours, keeping this share of the excess per
// ring: the first k edges of one cell must keep similar lengths (unequal ones fail it again).
constexpr int kSpreadRings = 5;
constexpr double kSpreadKeep = 0.6;
// Poisson step (GridSettings::elliptic): the marched grid held near the wall and the outer
// boundary (s = d / d_min), fading to the free solve in between; wall-control polish sweeps.
constexpr double kHoldWall[2] = {0.1, 0.4};
constexpr double kHoldOuter[2] = {0.6, 0.9};
constexpr int kPoissonPolishSweeps = 100;
constexpr int kPolishLayers = 4;  // the wall control fades as exp(-(k - 1)): k 1-4 carry it

// Wall distances d_0 = 0 < d_1 = y1 < ... < d_n = total: geometric growth, capped at h_cap while
// d < d_cap (propeller refinement); the ratio is found by bisection.
std::vector<double> wall_distances(int cells, double y1, double total, double h_cap, double d_cap) {
  auto build_n = [&](int n, double r) {
    std::vector<double> d(static_cast<std::size_t>(n + 1), 0.0);
    double h = y1;
    for (int k = 1; k <= n; ++k) {
      d[static_cast<std::size_t>(k)] = d[static_cast<std::size_t>(k - 1)] + h;
      h *= r;
      if (d[static_cast<std::size_t>(k)] < d_cap) h = std::min(h, h_cap);
    }
    return d;
  };
  auto build = [&](double r) { return build_n(cells, r); };
  if (build(1.0).back() > total)
    throw GridError(fmt::format(
        "first-cell height {:.3g} m too large for {} wall-normal cells: lower nk or raise y+", y1,
        cells));
  double lo = 1.0, hi = 3.0;
  if (build(hi).back() < total) {
    // Say how many cells would do, so the user can fix nk (or the propeller refinement) at once.
    int needed = cells;
    while (build_n(needed, hi).back() < total && needed < 100000) ++needed;
    throw GridError(fmt::format(
        "{} wall-normal cells cannot reach the outer boundary {:.3g} m away{} at growth ratio <= "
        "{}: use at least {} (nk)",
        cells, total,
        d_cap > 0
            ? fmt::format(" while holding the propeller spacing D/12 = {:.3g} m out to {:.3g} m",
                          h_cap, d_cap)
            : std::string(),
        hi, needed));
  }
  for (int it = 0; it < 100; ++it) {
    const double mid = 0.5 * (lo + hi);
    (build(mid).back() < total ? lo : hi) = mid;
  }
  auto d = build(hi);
  for (auto& v : d) v *= total / d.back();
  return d;
}

void check_input(const nurbs::HullSurface& hull, const GridSettings& st) {
  if (!(hull.lpp > 0) || hull.patches.empty())
    throw GridError("hull has no patches or no Lpp; load it in the ship frame first");
  if (!hull.half_body)
    throw GridError("the O-O grid needs a half-body hull (starboard patches, port mirrored)");
  if (st.cells.i < 12 || st.cells.j < 8 || st.cells.j % 2 != 0 || st.cells.k < 8)
    throw GridError("cells per direction must be at least 12 x 8 x 8 with an even girth count");
  if (!(st.upstream > 0.3 && st.downstream > 0.3 && st.radius > 0.3))
    throw GridError(
        "outer boundary must lie at least 0.3 Lpp from the hull (upstream, downstream, radius)");
}

// The surface grid of the settings' cells, clustered at the propeller when there is one.
detail::SurfaceGrid surface_grid(const nurbs::HullSurface& hull,
                                 const detail::HullProjector& projector, const GridSettings& st,
                                 int cap_sweeps) {
  std::optional<double> x_cluster;
  if (st.propeller) x_cluster = st.propeller->x;
  return detail::make_surface_grid(hull, projector, st.cells.i + 1, st.cells.j / 2 + 1, x_cluster,
                                   cap_sweeps, true, st.cap_layout, detail::CapRays::Off, true,
                                   true, st.transom_keel_row == TransomKeelRow::ByArc,
                                   st.cap_map == CapMap::Harmonic, st.cap_rings);
}

// Cells whose centroid (corner average) lies in the propeller disk: within 0.1 D of its plane,
// between the hub and the tip.
std::size_t disk_cells(const StructuredGrid& g, const PropellerDisk& pd) {
  std::size_t n = 0;
  for (int k = 0; k + 1 < g.nk; ++k)
    for (int j = 0; j + 1 < g.nj; ++j)
      for (int i = 0; i + 1 < g.ni; ++i) {
        Point3 c = Point3::Zero();
        for (int dk = 0; dk < 2; ++dk)
          for (int dj = 0; dj < 2; ++dj)
            for (int di = 0; di < 2; ++di) c += g.point(i + di, j + dj, k + dk);
        c /= 8.0;
        const double r = std::hypot(c.y(), c.z() - pd.z);
        if (std::abs(c.x() - pd.x) < 0.1 * pd.diameter && r < 0.5 * pd.diameter && r > 0.5 * pd.hub)
          ++n;
      }
  return n;
}

HullGrid build_once(const nurbs::HullSurface& hull, const GridSettings& st, int cap_sweeps) {
  check_input(hull, st);
  const double L = hull.lpp;
  const int ni = st.cells.i + 1, nh = st.cells.j / 2 + 1, nj = st.cells.j + 1, nk = st.cells.k + 1;

  const detail::HullProjector projector(hull);
  const detail::SurfaceGrid sg = surface_grid(hull, projector, st, cap_sweeps);

  // Outer boundary: half spheroid; stations spread by the keel-line arc length.
  const double x_front = -st.upstream * L, x_back = L + st.downstream * L;
  const double xc = 0.5 * (x_front + x_back), a = 0.5 * (x_back - x_front), b = st.radius * L;
  std::vector<double> tau(static_cast<std::size_t>(ni), 0.0);
  // From the surface grid as laid out (before the stern keel row is evened): d_min below sets
  // every line's wall distances and blend, and must not follow a local change at the stern.
  const std::vector<Point3>& laid_out = sg.scale_points.empty() ? sg.points : sg.scale_points;
  for (int i = 1; i < ni; ++i)
    tau[static_cast<std::size_t>(i)] =
        tau[static_cast<std::size_t>(i - 1)] +
        (laid_out[static_cast<std::size_t>(i)] - laid_out[static_cast<std::size_t>(i - 1)]).norm();
  for (auto& t : tau) t /= tau.back();
  const std::size_t nhalf = static_cast<std::size_t>(ni * nh);
  std::vector<Point3> far(nhalf);
  for (int i = 0; i < ni; ++i) {
    const double t = tau[static_cast<std::size_t>(i)];
    const double phi =
        0.5 * std::numbers::pi * t + 0.5 * std::acos(std::clamp(1.0 - 2.0 * t, -1.0, 1.0));
    for (int h = 0; h < nh; ++h) {
      const double th = 0.5 * std::numbers::pi * h / (nh - 1);
      Point3 f(xc - a * std::cos(phi), b * std::sin(phi) * std::sin(th),
               -b * std::sin(phi) * std::cos(th));
      if (h == 0) f.y() = 0.0;
      if (h == nh - 1) f.z() = 0.0;
      if (i == 0 || i == ni - 1) f.y() = f.z() = 0.0;
      far[static_cast<std::size_t>(i + ni * h)] = f;
    }
  }
  double d_min = std::numeric_limits<double>::infinity();
  for (std::size_t n = 0; n < nhalf; ++n) d_min = std::min(d_min, (far[n] - laid_out[n]).norm());

  const double y1 = first_cell_height(L, st.yplus, st.reynolds);
  double h_cap = std::numeric_limits<double>::infinity(), d_cap = 0.0;
  if (st.propeller) {
    if (!(st.propeller->diameter > 0) || st.propeller->hub < 0 ||
        st.propeller->hub >= st.propeller->diameter)
      throw GridError("propeller disk needs diameter > 0 and 0 <= hub < diameter");
    h_cap = st.propeller->diameter / 12.0;
    d_cap = 1.5 * st.propeller->diameter;
  }
  const std::vector<double> d = wall_distances(nk - 1, y1, d_min, h_cap, d_cap);

  // Median surface edge: the smoothing reach per unit marching distance.
  std::vector<double> edges;
  for (int i = 1; i + 1 < ni; ++i)
    for (int h = 1; h < nh; ++h) edges.push_back((sg.at(i, h) - sg.at(i, h - 1)).norm());
  std::nth_element(edges.begin(), edges.begin() + static_cast<long>(edges.size() / 2), edges.end());
  const double h_surf = std::max(edges[edges.size() / 2], 1e-6 * L);
  std::vector<double> ring_edges;
  for (int i : {1, ni - 2})
    for (int h = 1; h < nh; ++h) ring_edges.push_back((sg.at(i, h) - sg.at(i, h - 1)).norm());
  std::nth_element(ring_edges.begin(),
                   ring_edges.begin() + static_cast<long>(ring_edges.size() / 2), ring_edges.end());
  const double h_pole = std::clamp(ring_edges[ring_edges.size() / 2], 1e-7 * L, h_surf);
  double polar_owed = 0.0;
  // n averaging sweeps spread a normal over ~h sqrt(n), so a reach of R sweeps per spacing smooths
  // the normals over ~sqrt(R d h) after a march d: a fixed R smooths less on a finer grid, and
  // fixed polar rings cover less of the cap. On the fine level the lines off the concave bow
  // below the pole (radius ~0.09 m, rings 2-5) then met near their focus (k 43, d 0.075 m).
  // Finer than medium, R grows with the girth cells (the medium grid's smoothing length) and the
  // polar rings with them, rounded up (at least the medium grid's extent from the pole); medium
  // and coarse keep the constants.
  const double refine =
      std::max(1.0, static_cast<double>(st.cells.j) / cell_counts(GridLevel::Medium).j);
  const double reach = kSmoothReach * refine;
  const int polar_rings = static_cast<int>(std::ceil(kPolarRings * refine));

  // Half grid (starboard): X[i + ni*(h + nh*k)].
  std::vector<Point3> X(nhalf * static_cast<std::size_t>(nk));
  auto at = [&](int i, int h, int k) -> Point3& {
    return X[static_cast<std::size_t>(i + ni * (h + nh * k))];
  };
  std::vector<Point3> N = sg.normals, tmp(nhalf);
  auto constrain_normal = [&](int i, int h, Point3& n) {
    if (i == 0)
      n = Point3(-1, 0, 0);
    else if (i == ni - 1)
      n = Point3(1, 0, 0);
    else {
      if (h == 0) n.y() = 0.0;
      if (h == nh - 1) n.z() = 0.0;
      n.normalize();
    }
  };
  for (int i = 0; i < ni; ++i)
    for (int h = 0; h < nh; ++h) constrain_normal(i, h, N[static_cast<std::size_t>(i + ni * h)]);
  // polar: only the rings next to the poles, along the girth (their girth spacing is far below
  // the median, so the fan of normals off a sharp stern or stem edge needs more sweeps per
  // distance there; without them the j expansion ratio at the stern pole of the U parent is 4.3).
  auto smooth_normals = [&](std::vector<Point3>& F, int iterations, bool polar) {
    for (int it = 0; it < iterations; ++it) {
      for (int i = 0; i < ni; ++i)
        for (int h = 0; h < nh; ++h) {
          const std::size_t n = static_cast<std::size_t>(i + ni * h);
          if (polar && i >= polar_rings && i < ni - polar_rings) {
            tmp[n] = F[n];
            continue;
          }
          Point3 s = F[n];
          if (i > 0 && !polar) s += F[n - 1];
          if (i < ni - 1 && !polar) s += F[n + 1];
          if (h > 0) s += F[n - static_cast<std::size_t>(ni)];
          if (h < nh - 1) s += F[n + static_cast<std::size_t>(ni)];
          if (h == 0) {
            Point3 m = F[n + static_cast<std::size_t>(ni)];
            m.y() = -m.y();
            s += m;
          }
          constrain_normal(i, h, s);
          tmp[n] = s;
        }
      std::swap(F, tmp);
    }
  };
  // Pass 1: the marching direction of every step at every wall point, along the progressively
  // smoothed normals (positions follow in march_all).
  std::vector<Point3> dirs(nhalf * static_cast<std::size_t>(nk), Point3::Zero());
  // Per wall point: whether this step's upward part was cut, and the z of the unthickened march.
  std::vector<char> cut(nhalf, 0);
  std::vector<double> depth(nhalf);
  for (std::size_t n = 0; n < nhalf; ++n) depth[n] = sg.points[n].z();
  for (int k = 0; k < nk; ++k) {
    const double dk = d[static_cast<std::size_t>(k)];
    if (k > 0) {
      const double dd = dk - d[static_cast<std::size_t>(k - 1)];
      const int sweeps = static_cast<int>(std::min(200.0, std::floor(reach * dd / h_surf)));
      smooth_normals(N, sweeps, false);
      // The polar rings by their own girth spacing; fractions carried over so the thin
      // first layers are smoothed too.
      polar_owed += reach * dd / h_pole;
      const int polar_sweeps = static_cast<int>(std::min(200.0, std::floor(polar_owed)));
      polar_owed -= polar_sweeps;
      smooth_normals(N, polar_sweeps, true);
      // Near the waterplane the marching direction loses its upward part (flared stems and
      // bulb tops point up): ramped in over one surface spacing so the wall layers stay normal.
      const double ramp = std::min(1.0, dk / h_surf);
      const int m_wl = std::max(2, nh / 3);
      Point3* step = &dirs[nhalf * static_cast<std::size_t>(k)];
      for (int i = 0; i < ni; ++i)
        for (int h = 0; h < nh; ++h) {
          const std::size_t n = static_cast<std::size_t>(i + ni * h);
          Point3 dir = N[n];
          const double beta = std::clamp(1.5 - static_cast<double>(nh - 1 - h) / m_wl, 0.0, 1.0);
          const double up = ramp * beta * std::max(0.0, dir.z());
          dir.z() -= up;
          cut[n] = up > 0.0 ? 1 : 0;
          if (i > 0 && i < ni - 1) dir.normalize();
          step[n] = dir;
        }
      // The removal grows up the girth, so a line keeps more of its rise than the line above
      // it; where the rows lie close in depth and apart along x (KCS's bow cap rings over the
      // bulb's neck, 2-4 cm under the waterplane) the lower line overtook the upper one in z
      // and the cells between them turned inside out. Downward from the waterline, a rising
      // line under a line whose rise was cut keeps at least kRiseGapKeep of the rows' depth
      // gap at the wall (its own rise cut as far as needed, then limiting the line below).
      for (int i = 1; i + 1 < ni; ++i)
        for (int h = nh - 2; h >= 0; --h) {
          const std::size_t n = static_cast<std::size_t>(i + ni * h);
          const std::size_t above = n + static_cast<std::size_t>(ni);
          const double gap0 = sg.points[above].z() - sg.points[n].z();
          Point3& dir = step[n];
          if (!cut[above] || !(gap0 > 0.0) || dir.z() <= 0.0) continue;
          const double z_above = depth[above] + dd * step[above].z();
          const double rise = std::max(0.0, (z_above - kRiseGapKeep * gap0 - depth[n]) / dd);
          if (rise >= dir.z()) continue;
          const double across = std::hypot(dir.x(), dir.y());
          const double scale = across > 0.0 ? std::sqrt(1.0 - rise * rise) / across : 0.0;
          dir = Point3(scale * dir.x(), scale * dir.y(), rise);
          cut[n] = 1;
        }
      for (std::size_t n = 0; n < nhalf; ++n) depth[n] += dd * step[n].z();
    }
  }
  // Wall distances per wall point: d_k scaled by f near the wall, d_k (1 + (f - 1) / (1 + d_k /
  // d_c)), monotone in k, growth ratios never above the global one, the extra distance bounded
  // by (f - 1) d_c. f = 1 everywhere but where the finite-volume repair below thickens the first
  // layers under a strongly twisted wall quad.
  const double d_c = kThickenReach * y1;
  std::vector<double> thicken(nhalf, 1.0), core(nhalf, 1.0);
  std::vector<Point3> marched(nhalf * static_cast<std::size_t>(nk));
  auto march_all = [&](int k_end) {
    for (std::size_t n = 0; n < nhalf; ++n) {
      Point3 p = sg.points[n];
      marched[n] = p;
      const double f = thicken[n] - 1.0;
      double prev = 0.0;
      for (int k = 1; k < k_end; ++k) {
        const double dk = d[static_cast<std::size_t>(k)];
        const double dl = f == 0.0 ? dk : dk * (1.0 + f / (1.0 + dk / d_c));
        p += (dl - prev) * dirs[n + nhalf * static_cast<std::size_t>(k)];
        prev = dl;
        marched[n + nhalf * static_cast<std::size_t>(k)] = p;
      }
    }
  };
  // The near-wall point as the final grid has it (blend weight 0 there, smoothing off).
  auto wall_layer_point = [&](int i, int h, Point3 p) {
    if (h == 0) p.y() = 0.0;
    if (h == nh - 1) p.z() = 0.0;
    p.z() = std::min(p.z(), 0.0);
    if (i == 0 || i == ni - 1) p.y() = p.z() = 0.0;
    return p;
  };
  // Finite-volume repair: OpenFOAM's face-pyramid test fails on thin first-layer cells under
  // wall quads twisted by many first-cell heights whose corner k edges differ in their angle to
  // the quad (a V keel at the skeg, a bulb shoulder): a side face's fan centroid then lies off
  // the layer. Thickening the first layers there (docs/grid.md) cures it; the factor is raised
  // on the failing cells' corners and spread over rings of neighbours with a decaying excess, so
  // that neighbouring lines keep similar lengths, until the near-wall layers pass.
  {
    march_all(std::min(nk, kRepairLayers + 1));
    StructuredGrid layer;
    layer.ni = ni;
    layer.nj = nj;
    layer.nk = std::min(nk, kRepairLayers + 1);
    layer.lpp = L;
    layer.points.resize(static_cast<std::size_t>(ni) * nj * layer.nk);
    for (int s = 0; s < 6; ++s) layer.fill_tags(static_cast<Side>(s), Boundary::Interior);
    int rounds = kRepairRounds;
    double max_thicken = kMaxThicken;
    for (int round = 0; round <= rounds; ++round) {
      for (int k = 0; k < layer.nk; ++k)
        for (int j = 0; j < nj; ++j)
          for (int i = 0; i < ni; ++i) {
            const int h = j >= nh - 1 ? j - (nh - 1) : (nh - 1) - j;
            Point3 p = wall_layer_point(i, h,
                                        marched[static_cast<std::size_t>(i + ni * h) +
                                                nhalf * static_cast<std::size_t>(k)]);
            if (j < nh - 1) p.y() = -p.y();
            layer.point(i, j, k) = p;
          }
      const std::vector<char> valid = pyramid_valid_cells(layer);
      if (round == 0) {  // the unthickened layer: directions (and so the wall cells' signs) stay
        const std::vector<char> pos = positive_cells(layer);
        if (std::all_of(pos.begin(), pos.begin() + static_cast<std::ptrdiff_t>(ni - 1) * (nj - 1),
                        [](char v) { return v != 0; }))
          rounds = kRepairRoundsThin, max_thicken = kMaxThickenThin;
      }
      std::vector<char> raise(nhalf, 0);
      bool any = false;
      std::size_t c = 0;
      for (int k = 0; k + 1 < layer.nk; ++k)
        for (int j = 0; j + 1 < nj; ++j)
          for (int i = 0; i + 1 < ni; ++i, ++c) {
            if (valid[c]) continue;
            any = true;
            for (int dj = 0; dj < 2; ++dj)
              for (int di = 0; di < 2; ++di) {
                const int jj = j + dj;
                const int h = jj >= nh - 1 ? jj - (nh - 1) : (nh - 1) - jj;
                raise[static_cast<std::size_t>(i + di + ni * h)] = 1;
              }
          }
      if (!any || round == rounds) break;
      // Raised on the failing corners (from what the spread gave them), then spread afresh from
      // the raised points only, so the thickened patch stays kSpreadRings wide.
      for (std::size_t n = 0; n < nhalf; ++n)
        if (raise[n]) core[n] = std::min(max_thicken, std::max(core[n], thicken[n]) * kThickenStep);
      thicken = core;
      for (int ring = 0; ring < kSpreadRings; ++ring) {
        std::vector<double> t2 = thicken;
        for (int i = 0; i < ni; ++i)
          for (int h = 0; h < nh; ++h) {
            const std::size_t n = static_cast<std::size_t>(i + ni * h);
            auto pull = [&](int ii, int hh) {
              if (ii < 0 || ii >= ni || hh < 0 || hh >= nh) return;
              t2[n] = std::max(
                  t2[n],
                  1.0 + kSpreadKeep * (thicken[static_cast<std::size_t>(ii + ni * hh)] - 1.0));
            };
            pull(i - 1, h), pull(i + 1, h), pull(i, h - 1), pull(i, h + 1);
            if (h == 0) pull(i, 1);  // the port mirror of the first girth point
          }
        thicken.swap(t2);
      }
      // A pole is one point: its lines must march alike or the polar line splits.
      for (int i : {0, ni - 1}) {
        double m = 1.0;
        for (int h = 0; h < nh; ++h) m = std::max(m, thicken[static_cast<std::size_t>(i + ni * h)]);
        for (int h = 0; h < nh; ++h) thicken[static_cast<std::size_t>(i + ni * h)] = m;
      }
      march_all(layer.nk);
    }
  }
  march_all(nk);
  // Outer points: the marched point at kOuterReach Lpp, projected onto the spheroid from the
  // nearest point of a spine on the axis between the caps (radial amidships, fanned at the ends).
  int k_q = nk - 1;
  for (int k = 0; k < nk; ++k)
    if (d[static_cast<std::size_t>(k)] >= kOuterReach * L) {
      k_q = k;
      break;
    }
  const double spine0 = sg.x_bow_cap, spine1 = sg.x_stern_cap;
  for (std::size_t n = 0; n < nhalf; ++n) {
    const Point3 q = marched[n + nhalf * static_cast<std::size_t>(k_q)];
    const Point3 c(std::clamp(q.x(), spine0, spine1), 0.0, 0.0);
    Point3 u = q - c;
    if (u.norm() < 1e-12 * L) u = sg.normals[n];
    u.normalize();
    // ((c + t u - xc)_x / a)^2 + ((t u)_yz / b)^2 = 1, positive root.
    const double A = u.x() * u.x() / (a * a) + (u.y() * u.y() + u.z() * u.z()) / (b * b);
    const double B = 2.0 * (c.x() - xc) * u.x() / (a * a);
    const double C = (c.x() - xc) * (c.x() - xc) / (a * a) - 1.0;
    const double t = (-B + std::sqrt(B * B - 4 * A * C)) / (2 * A);
    far[n] = c + t * u;
  }
  for (int i = 0; i < ni; ++i)
    for (int h = 0; h < nh; ++h) {
      Point3& f = far[static_cast<std::size_t>(i + ni * h)];
      if (h == 0) f.y() = 0.0;
      if (h == nh - 1) f.z() = 0.0;
      if (i == 0 || i == ni - 1) f.y() = f.z() = 0.0;
    }
  // Even out the outer points: Laplace sweeps on the spheroid (re-projected radially from the
  // spheroid centre), poles and the two symmetry rows kept on their planes.
  auto onto_spheroid = [&](Point3 p) {
    const Point3 r(p.x() - xc, p.y(), p.z());
    const double scale =
        1.0 / std::sqrt(r.x() * r.x() / (a * a) + (r.y() * r.y() + r.z() * r.z()) / (b * b));
    return Point3(xc + scale * r.x(), scale * r.y(), scale * r.z());
  };
  for (int it = 0; it < kOuterSweeps; ++it) {
    std::vector<Point3> f2 = far;
    for (int i = 1; i + 1 < ni; ++i)
      for (int h = 0; h < nh; ++h) {
        const std::size_t n = static_cast<std::size_t>(i + ni * h);
        Point3 hm =
            h > 0 ? far[n - static_cast<std::size_t>(ni)] : far[n + static_cast<std::size_t>(ni)];
        if (h == 0) hm.y() = -hm.y();
        const Point3 hp = h + 1 < nh ? far[n + static_cast<std::size_t>(ni)]
                                     : far[n - static_cast<std::size_t>(ni)];
        Point3 avg = 0.25 * (far[n - 1] + far[n + 1] + hm + hp);
        if (h + 1 == nh) avg.z() = 0.0;
        Point3 p = onto_spheroid(far[n] + 0.5 * (avg - far[n]));
        if (h == 0) p.y() = 0.0;
        if (h + 1 == nh) p.z() = 0.0;
        f2[n] = p;
      }
    far.swap(f2);
  }
  // Pass 2: blend the marched lines into straight lines to the outer points.
  for (int k = 0; k < nk; ++k) {
    const double dk = d[static_cast<std::size_t>(k)];
    const double s = dk / d_min;
    const double tb = std::clamp((s - 0.01) / 0.4, 0.0, 1.0);
    const double w = tb * tb * (3.0 - 2.0 * tb);  // smoothstep: no kink where blending starts
    for (int i = 0; i < ni; ++i)
      for (int h = 0; h < nh; ++h) {
        const std::size_t n = static_cast<std::size_t>(i + ni * h);
        const Point3 line = sg.points[n] + s * (far[n] - sg.points[n]);
        Point3 p = (1.0 - w) * marched[n + nhalf * static_cast<std::size_t>(k)] + w * line;
        if (h == 0) p.y() = 0.0;
        if (h == nh - 1) p.z() = 0.0;
        p.z() = std::min(p.z(), 0.0);
        if (i == 0 || i == ni - 1) p.y() = p.z() = 0.0;
        at(i, h, k) = p;
      }
  }

  // Elliptic smoothing: Laplace in index space, weight 0 within 5 % of the radius of the wall,
  // or the Poisson solver holding the marched first-cell spacing and orthogonality.
  const std::vector<Point3> algebraic = X;
  if (st.elliptic == EllipticMethod::Poisson) {
    std::vector<double> spacing(nhalf);  // the marched (thickened) first-cell heights
    for (std::size_t n = 0; n < nhalf; ++n) spacing[n] = (X[n + nhalf] - X[n]).norm();
    detail::PoissonOptions po;
    po.sweeps = st.poisson_sweeps;
    po.polish_sweeps = kPoissonPolishSweeps;
    // Held (the marched grid's own residual as source) up to s = d / d_min = 0.1 and from 0.9,
    // faded by smoothsteps to the free Poisson solve between 0.4 and 0.6.
    po.hold.resize(static_cast<std::size_t>(nk));
    for (int k = 0; k < nk; ++k) {
      const double s = d[static_cast<std::size_t>(k)] / d_min;
      auto step = [](double t) {
        t = std::clamp(t, 0.0, 1.0);
        return t * t * (3.0 - 2.0 * t);
      };
      po.hold[static_cast<std::size_t>(k)] =
          std::max(1.0 - step((s - kHoldWall[0]) / (kHoldWall[1] - kHoldWall[0])),
                   step((s - kHoldOuter[0]) / (kHoldOuter[1] - kHoldOuter[0])));
      if (k > 0 && k <= kPolishLayers && k < nk - 1 && s <= kHoldWall[0]) po.polish_layers = k;
    }
    detail::poisson_smooth(X, ni, nh, nk, spacing, po);
  }
  for (int it = 0; st.elliptic == EllipticMethod::Laplace && it < st.smoothing_iterations; ++it) {
    for (int k = 1; k < nk - 1; ++k) {
      const double s = d[static_cast<std::size_t>(k)] / d_min;
      const double w = s <= 0.05 ? 0.0 : 0.6 * std::min(1.0, (s - 0.05) / 0.2);
      if (w == 0.0) continue;
      for (int h = 0; h < nh; ++h)
        for (int i = 1; i < ni - 1; ++i) {
          Point3 hm = h > 0 ? at(i, h - 1, k) : at(i, 1, k);
          if (h == 0) hm.y() = -hm.y();
          const Point3 hp = h < nh - 1 ? at(i, h + 1, k) : at(i, h - 1, k);
          Point3 avg =
              (at(i - 1, h, k) + at(i + 1, h, k) + hm + hp + at(i, h, k - 1) + at(i, h, k + 1)) /
              6.0;
          if (h == nh - 1) avg.z() = 0.0;  // slide in the symmetry plane
          Point3& p = at(i, h, k);
          p += w * (avg - p);
          if (h == 0) p.y() = 0.0;
          if (h == nh - 1) p.z() = 0.0;
        }
    }
  }

  // Full grid: j = 0 port waterline ... j = nh - 1 keel ... j = nj - 1 starboard waterline.
  auto assemble = [&](const std::vector<Point3>& half) {
    StructuredGrid g;
    g.ni = ni;
    g.nj = nj;
    g.nk = nk;
    g.lpp = L;
    g.points.resize(static_cast<std::size_t>(ni) * nj * nk);
    for (int k = 0; k < nk; ++k)
      for (int j = 0; j < nj; ++j)
        for (int i = 0; i < ni; ++i) {
          const int h = j >= nh - 1 ? j - (nh - 1) : (nh - 1) - j;
          Point3 p = half[static_cast<std::size_t>(i + ni * (h + nh * k))];
          if (j < nh - 1) p.y() = -p.y();
          g.point(i, j, k) = p;
        }
    g.fill_tags(Side::IMin, Boundary::Polar);
    g.fill_tags(Side::IMax, Boundary::Polar);
    g.fill_tags(Side::JMin, Boundary::Symmetry);
    g.fill_tags(Side::JMax, Boundary::Symmetry);
    g.fill_tags(Side::KMin, Boundary::Wall);
    g.fill_tags(Side::KMax, Boundary::FarField);
    return g;
  };
  HullGrid out;
  out.grid = assemble(X);
  out.report = assess_quality(out.grid, st.limits);
  // Failing cells and faces folded over themselves off the wall (marched lines that nearly
  // follow each other, e.g. behind a propeller aperture): untangled locally; kept only when
  // fewer things fail in all and no more cells or pyramids do.
  auto failing = [](const QualityReport& r) {
    return r.negative_cells + r.negative_pyramids + r.warped_faces;
  };
  if (failing(out.report) > 0) {
    StructuredGrid g = out.grid;
    detail::untangle_off_wall(g, nh, st.limits);
    QualityReport r = assess_quality(g, st.limits);
    if (failing(r) < failing(out.report) && r.negative_cells <= out.report.negative_cells &&
        r.negative_pyramids <= out.report.negative_pyramids) {
      out.grid = std::move(g);
      out.report = r;
    }
  }
  if (!out.report.passed) {  // smoothing must never cost validity: fall back to the algebraic grid
    StructuredGrid alg = assemble(algebraic);
    QualityReport r = assess_quality(alg, st.limits);
    if (r.passed || r.negative_cells < out.report.negative_cells) {
      out.grid = std::move(alg);
      out.report = r;
    }
  }
  out.report.max_first_layer_factor = *std::max_element(thicken.begin(), thicken.end());
  out.report.thickened_wall_points = 0;
  for (int j = 0; j < nj; ++j)
    for (int i = 0; i < ni; ++i) {
      const int h = j >= nh - 1 ? j - (nh - 1) : (nh - 1) - j;
      if (thicken[static_cast<std::size_t>(i + ni * h)] > 1.0) ++out.report.thickened_wall_points;
    }
  if (st.propeller) out.report.propeller_disk_cells = disk_cells(out.grid, *st.propeller);
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "hullopt O-O grid of %s: %dx%dx%d cells, y+ %.3g at Rn %.4g (y1 = %.4g m), caps at "
                "x/Lpp %.4f and %.4f",
                hull.name.c_str(), st.cells.i, st.cells.j, st.cells.k, st.yplus, st.reynolds, y1,
                sg.x_bow_cap / L, sg.x_stern_cap / L);
  out.grid.description = buf;
  out.cap_layout = sg.layout;
  out.bow_cap_harmonic = sg.bow_cap_harmonic;
  out.stern_cap_harmonic = sg.stern_cap_harmonic;
  out.transom = sg.transom;
  if (sg.bow_cap_harmonic || sg.stern_cap_harmonic) out.cap_rings = st.cap_rings;
  return out;
}

// Expansion ratios over the limit off the wall (marched lines converging into a concave corner
// beside a long wall edge: KCS medium's stern post, 0.12 m between 0.05 and 0.04 m edges, where
// the short edge shrinks to 0.022 m 30 layers out): the lines evened out locally. Kept only when
// the grid then passes the gate.
// Tried only on a grid that fails on its expansion ratio alone: the relaxation cannot cure a
// cell, a face or a wall angle, so on a grid failing those it would only cost time.
bool relaxable(const QualityReport& r, const QualityLimits& limits) {
  return !r.passed && r.max_expansion_ratio > limits.max_expansion_ratio && r.negative_cells == 0 &&
         r.folded_faces == 0 && r.warped_faces == 0 &&
         (r.fv_passed || !limits.face_pyramids_in_gate) &&
         r.max_wall_angle_deg <= limits.max_wall_angle_deg;
}

bool relaxed_passes(HullGrid& candidate, const GridSettings& st) {
  StructuredGrid g = candidate.grid;
  if (detail::relax_expansion_off_wall(g, (g.nj - 1) / 2 + 1, st.limits) <= 0) return false;
  QualityReport r = assess_quality(g, st.limits);
  if (!r.passed) return false;
  // Wall and first-layer points stay put, so the thickening figures stand; the disk's cells are
  // counted again (their centroids may have moved).
  r.max_first_layer_factor = candidate.report.max_first_layer_factor;
  r.thickened_wall_points = candidate.report.thickened_wall_points;
  if (st.propeller) r.propeller_disk_cells = disk_cells(g, *st.propeller);
  candidate.grid = std::move(g);
  candidate.report = std::move(r);
  candidate.expansion_relaxed = true;
  return true;
}

}  // namespace

HullGrid build_hull_grid_unchecked(const nurbs::HullSurface& hull, const GridSettings& st) {
  // The grid as laid out first; each alternative a "where laid out fails" mode allows is built
  // only if that grid fails the gate, and the first that passes is returned. If none does, the
  // off-wall expansion relaxation is tried on each in the same order (a last resort: on KVLCC2
  // medium it would pass the laid-out grid, whose cells are worse than the evened keel row's),
  // else the laid-out one is returned, whose report names its failures. Kept for the
  // relaxation: the failed candidates that fail on their expansion ratio alone, in order.
  std::vector<HullGrid> failed;
  auto keep = [&](HullGrid&& g) {
    if (st.expansion_relaxation && relaxable(g.report, st.limits)) failed.push_back(std::move(g));
  };
  GridSettings laid_out = st;
  if (st.transom_keel_row == TransomKeelRow::ByArcWhereLaidOutFails)
    laid_out.transom_keel_row = TransomKeelRow::LaidOut;
  if (st.cap_map == CapMap::HarmonicWhereLaidOutFails) laid_out.cap_map = CapMap::LaidOut;
  HullGrid out = build_once(hull, laid_out, kCapSweeps);
  if (out.report.passed) return out;
  if (st.expansion_relaxation && relaxable(out.report, st.limits)) failed.push_back(out);
  // The evened keel row helps where the keel column over a skeg slot is squeezed (KVLCC2
  // medium) and hurts elsewhere (KVLCC2 fine), so it is used only where it passes the gate;
  // only a transom stern has one (KCS's grids were built twice for nothing before).
  if (st.transom_keel_row == TransomKeelRow::ByArcWhereLaidOutFails && out.transom) {
    GridSettings by_arc = laid_out;
    by_arc.transom_keel_row = TransomKeelRow::ByArc;
    HullGrid evened = build_once(hull, by_arc, kCapSweeps);
    if (evened.report.passed) return evened;
    keep(std::move(evened));
  }
  if (st.cap_map == CapMap::HarmonicWhereLaidOutFails) {
    // Each cap's ring spacing in turn: which one passes depends on the hull and the level (KCS's
    // self-propulsion grid: mean arc length at the stern; docs/grid.md, "Harmonic caps").
    GridSettings harmonic = laid_out;
    harmonic.cap_map = CapMap::Harmonic;
    using enum CapRingSpacing;
    for (const CapRings rings :
         {CapRings{RowFractions, RowFractions}, CapRings{MeanArcLength, RowFractions},
          CapRings{RowFractions, MeanArcLength}, CapRings{MeanArcLength, MeanArcLength}}) {
      harmonic.cap_rings = rings;
      HullGrid mapped = build_once(hull, harmonic, kCapSweeps);
      if (mapped.report.passed) return mapped;
      // A hull whose caps the map leaves as laid out (a transom, reflex quads) gains nothing
      // from another spacing.
      if (!mapped.bow_cap_harmonic && !mapped.stern_cap_harmonic) break;
      keep(std::move(mapped));
    }
  }
  for (HullGrid& candidate : failed)
    if (relaxed_passes(candidate, st)) return std::move(candidate);
  return out;
}

CapLayout cap_layout(const nurbs::HullSurface& hull, const GridSettings& st) {
  check_input(hull, st);
  const detail::HullProjector projector(hull);
  return surface_grid(hull, projector, st, kCapSweeps).layout;
}

HullGrid generate_hull_grid(const nurbs::HullSurface& hull, const GridSettings& settings) {
  HullGrid out = build_hull_grid_unchecked(hull, settings);
  require_passed(out.report);
  return out;
}

}  // namespace hullopt::grid
