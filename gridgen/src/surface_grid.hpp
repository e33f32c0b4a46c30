#pragma once
// Internal: the surface grid of the O-O hull grid (starboard half; port is its mirror).

#include <optional>
#include <vector>

#include "hullopt/grid/hull_grid.hpp"
#include "hullopt/nurbs/hull.hpp"

namespace hullopt::grid::detail {

using nurbs::Point2;
using nurbs::Point3;

/// Closest points on the trimmed patches of a hull.
class HullProjector {
 public:
  explicit HullProjector(const nurbs::HullSurface& hull);
  struct Hit {
    Point3 point, normal;  // normal: unit, out of the hull
    int patch = -1;
    double u = 0.0, v = 0.0;
  };
  /// Closest point in the used (trimmed) region of any patch.
  [[nodiscard]] Hit project(const Point3& q) const;
  /// Closest point on the curve hull ∩ {coordinate axis = 0} (axis 1: centreplane y = 0, axis 2:
  /// waterplane z = 0), or on the point hull ∩ {y = 0, z = 0} when both flags are set.
  [[nodiscard]] Hit project_constrained(const Point3& q, bool y0, bool z0) const;
  [[nodiscard]] Point3 normal(int patch, double u, double v) const;
  /// Closest point on the patch of `start`, Newton from its (u, v): stays on that sheet (a
  /// global closest point may jump across a narrow gap such as a propeller aperture). Empty
  /// when the solution leaves the patch's trimmed region.
  [[nodiscard]] std::optional<Hit> project_local(const Point3& q, const Hit& start) const;
  /// The hull point S with S_y = y and S_z = z nearest to x_guess in x: the hull seen at (y, z)
  /// along the x axis (no sideways drift, so a point off the centreplane never lands on the
  /// profile edge). `start` (a previous hit) is tried first. Empty when no Newton solve converges.
  [[nodiscard]] std::optional<Hit> lift(double y, double z, double x_guess,
                                        const Hit* start = nullptr) const;
  /// The hull point S on the line {r0 · S = c0, r1 · S = c1} nearest in x to guess.x(): lift()
  /// for any line (the perspective caps view the hull along rays from an inner point). Newton
  /// from `start` first (kept within 0.02 Lpp of the guess), then from the samples nearest the
  /// guess (within 0.05 Lpp). Empty when none converges.
  [[nodiscard]] std::optional<Hit> lift_line(const Point3& r0, double c0, const Point3& r1,
                                             double c1, const Point3& guess,
                                             const Hit* start = nullptr) const;
  /// Closest point to q on the curve hull ∩ {p · n = 0} (n unit, a plane through the origin of
  /// (y, z), i.e. containing the x axis), Newton from `start` first, then from the nearest
  /// samples; only solutions within `reach` of q count. Empty when none converges.
  [[nodiscard]] std::optional<Hit> project_plane(const Point3& q, const Point3& n, double reach,
                                                 const Hit* start = nullptr) const;

 private:
  const nurbs::HullSurface* hull_;
  std::vector<std::vector<nurbs::TrimPolygon>> trims_;
  struct Sample {
    Point3 p;
    int patch;
    double u, v;
  };
  std::vector<Sample> samples_;
  [[nodiscard]] bool newton(const Point3& q, int patch, double& u, double& v) const;
  [[nodiscard]] bool newton_plane(const Point3& q, const Point3& n, int patch, double& u,
                                  double& v) const;
  [[nodiscard]] bool newton_lift(double y, double z, int patch, double& u, double& v) const;
  [[nodiscard]] bool newton_line(const Point3& r0, double c0, const Point3& r1, double c1,
                                 int patch, double& u, double& v) const;
  [[nodiscard]] bool newton_constrained(const Point3& q, int patch, double& u, double& v, bool y0,
                                        bool z0) const;
  [[nodiscard]] std::vector<int> nearest_samples(const Point3& q) const;
  // The surface point (u, v) of the patch as a Hit, or none outside the patch's trim.
  [[nodiscard]] std::optional<Hit> hit_in_trim(int patch, double u, double v) const;
};

using Polyline2 = std::vector<Point2>;  ///< (y, z) section curve

struct Chain {
  Polyline2 points;  ///< keel (y = 0) to waterline (z = 0)
  double max_gap = 0.0;
  double keel_closed = 0.0;  ///< width of a flat-bottom gap to the centreplane closed (m), or 0
  bool ok = false;
};

/// Joins the section pieces of one station into one curve from the keel to the waterline:
/// pieces covered by a longer one (within tol) are dropped, overlapping heads trimmed, a piece
/// running on past the chain's end (tangent, farther than tol) joined at its nearest point, gaps
/// bridged (the largest reported), a flat bottom stopping short of y = 0 (up to 20 tol) closed.
Chain chain_pieces(std::vector<Polyline2> pieces, double tol);

struct SurfaceGrid {
  int ni = 0;  ///< stations, bow pole (i = 0) to stern pole (i = ni - 1)
  int nh = 0;  ///< points on the half girth, keel (h = 0, y = 0) to waterline (h = nh - 1, z = 0)
  std::vector<Point3> points;      ///< index i + ni * h
  std::vector<Point3> normals;     ///< unit, out of the hull (poles: along -x / +x)
  int bow_cap = 0, stern_cap = 0;  ///< stations in the polar caps
  double x_bow_cap = 0.0, x_stern_cap = 0.0;
  CapLayout layout;                                           ///< the cap cells and lengths used
  bool bow_cap_harmonic = false, stern_cap_harmonic = false;  ///< laid out by the harmonic map
  bool transom = false;  ///< the stern cap's waterline ends at a transom (no pole on the wall)
  /// The points as laid out before the stern keel row was evened by arc length (empty where it
  /// was not): the volume grid's global scales (d_min) come from these, so that a local change
  /// of the stern's keel row does not move every line's wall distances (docs/grid.md).
  std::vector<Point3> scale_points;
  [[nodiscard]] const Point3& at(int i, int h) const {
    return points[static_cast<std::size_t>(i + ni * h)];
  }
};

/// Where a polar cap is laid out by surface rays (each traced on the hull in the half-plane
/// through the x axis and its boundary point, the stations at fractions of its 3D arc length and
/// then slid along it by a 3D Laplace) instead of the frontal (y, z) grid lifted along x. Off
/// by default: on KCS's bow it leaves fewer reflex cap quads (20 -> 5) and non-positive cells
/// (1914 -> 1674) but more failing face pyramids (1978 -> 2746), docs/grid.md.
enum class CapRays {
  Off,
  WhereFrontalFails,  ///< a cap left with reflex quads by the untangling, if it has fewer then
  Always,             ///< every cap that traces (tests)
};

/// ni stations, nh half-girth points; stations cluster toward x_cluster (propeller) when given.
/// cap_sweeps: weighted Laplace sweeps of the caps in their frontal coordinates (and of the cap
/// boundary stations on the surface). untangle_caps: the 3D untangling of cap quads with a
/// reflex corner (off only to test that it acts only where needed). layout: the caps' cells
/// along i and lengths to use (zero entries: chosen from the hull). perspective_caps: a cap
/// that the untangling leaves with reflex quads is laid out again in central views from inner
/// points beyond its boundary and replaced by the best one without reflex quads (off only to
/// test the frontal cap; docs/grid.md, "Perspective caps"). stern_keel_by_arc: a perspective
/// stern cap whose waterline closes at the pole (KCS) gets its keel row evened by 3D arc length,
/// the rings following their keel points (off only to test that it acts; docs/grid.md).
/// transom_keel_by_arc: the same for a transom stern's cap (KVLCC2), from the skeg's aft corner;
/// off by default (GridSettings::transom_keel_by_arc, docs/grid.md "Transom keel row by arc").
/// harmonic_caps: each cap whose waterline closes at its pole laid out again by a harmonic map onto
/// a half-disk, kept only without a reflex cap quad (GridSettings::cap_map, docs/grid.md
/// "Harmonic caps").
SurfaceGrid make_surface_grid(const nurbs::HullSurface& hull, const HullProjector& projector,
                              int ni, int nh, std::optional<double> x_cluster, int cap_sweeps = 12,
                              bool untangle_caps = true,
                              const std::optional<CapLayout>& layout = std::nullopt,
                              CapRays cap_rays = CapRays::Off, bool perspective_caps = true,
                              bool stern_keel_by_arc = true, bool transom_keel_by_arc = false,
                              bool harmonic_caps = false, CapRings harmonic_rings = {});

struct CapTangle {
  int reflex = 0;  ///< cap quads with a straight or reflex corner in 3D
  int poor = 0;    ///< cap quads with a corner whose sine is below 0.15
};
/// Quads of the polar caps (pole ring to cap boundary station) whose corners are reflex or poor,
/// each corner's sine taken against the grid's own normal; `mark` (size ni * nh), when given,
/// gets the corners of every poor quad and one ring around them. caps: 1 bow, 2 stern, 3 both.
CapTangle tangled_cap_quads(const SurfaceGrid& g, std::vector<char>* mark = nullptr, int caps = 3);

}  // namespace hullopt::grid::detail
