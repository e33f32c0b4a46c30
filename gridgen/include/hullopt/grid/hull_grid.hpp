#pragma once
// The O-O grid around the underwater hull (both sides, double body): surface grid on the NURBS,
// algebraic initial volume grid, elliptic smoothing, quality gate. See docs/grid.md.

#include <optional>
#include <string>

#include "hullopt/grid/quality.hpp"
#include "hullopt/grid/structured_grid.hpp"
#include "hullopt/nurbs/hull.hpp"

namespace hullopt::grid {

/// Grid levels with refinement ratio sqrt(2) per direction (paper §3.1, Stern et al. 2001).
enum class GridLevel { Coarse, Medium, Fine };

/// Cells per direction: i (along the ship), j (girth, both sides, even), k (wall-normal).
struct CellCounts {
  int i = 80, j = 48, k = 52;
  [[nodiscard]] long total() const { return static_cast<long>(i) * j * k; }
};
CellCounts cell_counts(GridLevel level);
/// Medium counts scaled by (cells / medium total)^(1/3); girth count kept even. Throws GridError
/// for fewer than 2000 or more than 2e8 cells.
CellCounts cell_counts(long cells);

/// Propeller disk in the ship frame (m): centre x (aft of FP), centre z, diameter, hub diameter.
struct PropellerDisk {
  double x = 0.0, z = 0.0, diameter = 0.0, hub = 0.0;
};

/// The polar caps' share of the grid: cells along i in the bow and stern caps and the caps'
/// lengths from their poles (Lpp). Zero entries are chosen from the hull.
struct CapLayout {
  int bow_cells = 0, stern_cells = 0;
  double bow_length = 0.0, stern_length = 0.0;
  friend bool operator==(const CapLayout&, const CapLayout&) = default;
};

/// The volume grid's elliptic step (docs/grid.md, "Volume grid and defaults", elliptic step):
/// Laplace sweeps in index space switched off near the wall, or the Poisson solver with wall
/// control functions that hold the marched first-cell spacing and orthogonality at the hull.
enum class EllipticMethod { Laplace, Poisson };

/// How a transom stern's cap lays out its keel row (GridSettings::transom_keel_row).
enum class TransomKeelRow {
  LaidOut,                 ///< as the cap's rings put it
  ByArc,                   ///< evened by 3D arc length (tests, diagnosis)
  ByArcWhereLaidOutFails,  ///< evened only when the grid as laid out fails the gate and it passes
};

/// How the polar caps are laid out (GridSettings::cap_map).
enum class CapMap {
  LaidOut,                    ///< rings about the view axis (frontal or perspective view)
  Harmonic,                   ///< by a harmonic map onto a half-disk (tests, diagnosis)
  HarmonicWhereLaidOutFails,  ///< harmonic only where the grid as laid out fails and it passes
};

/// How a harmonic cap spaces its rings (the radii of the half-disk) along its girth rows.
enum class CapRingSpacing {
  RowFractions,   ///< even mean over the girth rows of each row's fraction of its 3D arc length
  MeanArcLength,  ///< even mean 3D arc length (the long rows, keel and bulb, weigh more)
};
struct CapRings {
  CapRingSpacing bow = CapRingSpacing::RowFractions, stern = CapRingSpacing::RowFractions;
  friend bool operator==(const CapRings&, const CapRings&) = default;
};

struct GridSettings {
  CellCounts cells = cell_counts(GridLevel::Medium);
  /// Unset: each cap's length is the shortest that works on this hull (from a short list) and
  /// its share of the i cells follows the hull's proportions (rounded) — both jump as a hull
  /// changes. A design study sets its reference parent's layout for every design, so its grids
  /// share one topology and their stations move continuously with the hull (docs/grid.md, "One
  /// topology per study"); a prescribed length that does not work on a hull falls back to the list.
  std::optional<CapLayout> cap_layout;
  double yplus = 1.0;        ///< target first-cell y+ at the wall
  double reynolds = 3.11e6;  ///< Rn = U Lpp / nu (paper's model-scale point)
  // Outer boundary: a half spheroid (z <= 0) from `upstream` Lpp ahead of the FP to `downstream`
  // Lpp behind the AP with `radius` Lpp half-axes in y and z.
  double upstream = 1.5, downstream = 2.0, radius = 1.5;
  std::optional<PropellerDisk> propeller;
  EllipticMethod elliptic = EllipticMethod::Laplace;
  int smoothing_iterations = 60;  ///< elliptic (Laplace) sweeps over the outer part of the grid
  int poisson_sweeps = 120;       ///< k-line SOR sweeps of the Poisson solver (+100 wall polish)
  /// A transom stern's perspective cap (KVLCC2): its keel row as laid out, or evened by 3D arc
  /// length from the skeg's aft corner to the pole ring, half the girth rows following. The
  /// evening clears KVLCC2 medium's keel-column expansion (5.35 -> 3.07) but makes KVLCC2 fine
  /// worse (docs/grid.md, "Transom keel row by arc length"), so by default it is tried only when
  /// the grid as laid out fails the gate, and kept only when it passes.
  TransomKeelRow transom_keel_row = TransomKeelRow::ByArcWhereLaidOutFails;
  /// A cap's rings are rings about the view axis through an inner point, not about the pole on
  /// the surface; where the profile folds back under a bulb (KCS's bow) they bunch and jump along
  /// the keel (i expansion 13.7). A harmonic map of the cap onto a half-disk lays it out by
  /// distance from the pole on the surface (docs/grid.md, "Harmonic caps"); caps whose waterline
  /// closes at the pole only (not a transom). By default it is tried only when the grid as laid
  /// out fails the gate, and kept only when it passes.
  CapMap cap_map = CapMap::HarmonicWhereLaidOutFails;
  /// With CapMap::Harmonic: the ring spacing of each cap. HarmonicWhereLaidOutFails tries the
  /// four combinations in turn (row fractions first) and keeps the first grid that passes.
  CapRings cap_rings;
  /// When no candidate grid passes the gate and one fails on its expansion ratio alone, even out
  /// its off-wall lines (docs/grid.md, "Off-wall expansion relaxation") and keep it if it then
  /// passes. Off: the candidates as built (to see what the marching gives).
  bool expansion_relaxation = true;
  QualityLimits limits;
};

/// First-cell height (m) for a target y+ from a flat-plate estimate: u_tau = U sqrt(C_F/2) with
/// the ITTC-1957 line C_F = 0.075 / (log10 Rn - 2)^2, so y1 / Lpp = y+ sqrt(2 / C_F) / Rn.
double first_cell_height(double lpp, double yplus, double reynolds);

struct HullGrid {
  StructuredGrid grid;
  QualityReport report;
  CapLayout cap_layout;                                       ///< the layout used
  bool bow_cap_harmonic = false, stern_cap_harmonic = false;  ///< laid out by the harmonic map
  CapRings cap_rings;    ///< their ring spacing, where they were
  bool transom = false;  ///< the stern cap ends at a transom (TransomKeelRow applies)
  /// Passes only after the off-wall expansion relaxation evened out the lines whose neighbouring
  /// edges differed by more than 0.95 x the limit (docs/grid.md, "Off-wall expansion
  /// relaxation").
  bool expansion_relaxed = false;
};

/// The cap layout generate_hull_grid uses for this hull and settings (builds the surface grid
/// only). Throws GridError as generate_hull_grid does.
CapLayout cap_layout(const nurbs::HullSurface& hull, const GridSettings& settings);

/// Generates, checks and returns the grid. Throws GridError (naming the failed cells and why)
/// when the hull cannot be gridded or the grid fails the quality gate: a failing grid is never
/// returned.
HullGrid generate_hull_grid(const nurbs::HullSurface& hull, const GridSettings& settings = {});

/// The same grid and report without the gate (for diagnosis: `hullopt grid --report` of a failing
/// grid, tests of the gate). Never hand its grid to a solver unless report.passed.
HullGrid build_hull_grid_unchecked(const nurbs::HullSurface& hull,
                                   const GridSettings& settings = {});

}  // namespace hullopt::grid
