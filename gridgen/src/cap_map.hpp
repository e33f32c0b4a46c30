#pragma once
// Internal: a polar cap laid out by a harmonic (Tutte) map onto a half-disk (docs/grid.md,
// "Harmonic caps").

#include <array>
#include <optional>
#include <vector>

#include "surface_grid.hpp"

namespace hullopt::grid::detail {

/// A triangulated surface patch that is a topological disk, with the 2D positions of its boundary
/// vertices prescribed on a convex polygon.
struct DiskMesh {
  std::vector<Point3> vertices;
  std::vector<std::array<int, 3>> triangles;
  std::vector<std::optional<Point2>> fixed;  ///< per vertex: its prescribed position, if boundary
};

/// Tutte's embedding with Floater's mean-value weights (w_ij = (tan(a/2) + tan(b/2)) / |x_i -
/// x_j|, a and b the angles at vertex i beside edge ij): each free vertex is the weighted mean of
/// its neighbours. The weights are positive, so with a convex boundary the map is one-to-one
/// (Floater 2003); mean-value weights reproduce a planar mesh's own coordinates (linear
/// precision). Empty when a free vertex has no neighbour or the sparse solve fails.
std::optional<std::vector<Point2>> mean_value_map(const DiskMesh& mesh);

/// Signed area of a 2D triangle (positive counter-clockwise).
double signed_area(const Point2& a, const Point2& b, const Point2& c);

/// The triangle containing p and its barycentric coordinates (the one with the largest smallest
/// coordinate, so points on an edge or outside by round-off find one). Empty for an empty mesh.
struct Location {
  int triangle = -1;
  std::array<double, 3> weights{};
};
std::optional<Location> locate(const std::vector<Point2>& uv,
                               const std::vector<std::array<int, 3>>& triangles, const Point2& p);

/// A polar cap of g (bow or stern; rings 0 = pole .. the cap boundary station, starboard half) laid
/// out again by a mean-value map of the cap, mirrored to both sides, onto the unit half-disk: the
/// boundary station (port waterline - keel - starboard waterline) on the semicircle at its
/// girth fractions, the two waterline rows on the diameter at their arc-length fractions, the
/// pole at the centre. The map is built on the cap's own quads, each cut into subdivisions^2
/// sub-quads whose points are put on the hull. Girth rows become radii through the boundary
/// station's points (girth_blend 0) or, on each ring, at the station's girth fractions of the
/// ring's own 3D length (girth_blend 1) or between; rings half-circles at radii chosen by
/// `spacing`. The pole and the boundary
/// station stay. Returns the hits of rings 1 .. n - 1 (n the cap's cells, index (q - 1) + (n - 1)
/// h), or empty when the map is not one-to-one or a point cannot be put on the hull near its place.
/// Its waterline must close at the pole (a transom's does not).
std::optional<std::vector<HullProjector::Hit>> harmonic_cap_layout(const SurfaceGrid& g,
                                                                   const HullProjector& projector,
                                                                   bool bow, int subdivisions,
                                                                   CapRingSpacing spacing,
                                                                   double girth_blend);

}  // namespace hullopt::grid::detail
