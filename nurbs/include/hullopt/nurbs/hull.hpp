// The hull layer: a set of trimmed NURBS patches in the ship frame, and its hydrostatics.
//
// Ship frame (DESIGN.md §4): x positive aft with x = 0 at the FP and x = Lpp at the AP,
// y positive to starboard, z positive up with z = 0 on the design waterline. Metres.
#pragma once

#include <string>
#include <vector>

#include "hullopt/nurbs/trim.hpp"

namespace hullopt::nurbs {

struct HullSurface {
  std::vector<Patch> patches;  // ship frame, metres
  double lpp = 0.0;            // length between perpendiculars
  double draft = 0.0;          // design draft T: the keel is at z = -draft
  bool half_body = true;       // patches hold the starboard half (y >= 0); port is its mirror
  std::string name;            // for reports (file stem or generator name)
};

// Hydrostatics of the underwater hull (z <= 0), both sides, at the design waterline z = 0
// (physics.md §1). x positions are in metres from the FP; *_fraction values are x / Lpp.
struct Hydrostatics {
  double lpp = 0.0;
  double beam = 0.0;  // maximum breadth at or below the waterline, both sides
  double draft = 0.0;
  double volume = 0.0;           // displacement volume ∇ (m³)
  double wetted_surface = 0.0;   // S0: hull area below z = 0, both sides (m²)
  double lcb = 0.0;              // longitudinal centre of buoyancy, x from FP (m)
  double kb = 0.0;               // vertical centre of buoyancy above the keel (m)
  double midship_area = 0.0;     // A_M at x = Lpp/2 (m²)
  double waterplane_area = 0.0;  // A_WP (m²)
  double lcf = 0.0;              // centre of flotation, x from FP (m)
  double cb = 0.0, cm = 0.0, cp = 0.0, cwp = 0.0;
  double cp_aft = 0.0, cp_fwd = 0.0;    // half-body prismatic coefficients
  double cwp_aft = 0.0, cwp_fwd = 0.0;  // half-body waterplane coefficients
  // Parallel middle body: where A(x)/A_M >= 1 - tolerance, as x from FP (m) and as the
  // half-body fraction Lp of physics.md §2.2 (0 = midship, 1 = perpendicular).
  double pmb_x_fwd = 0.0, pmb_x_aft = 0.0;
  double pmb_fraction_fwd = 0.0, pmb_fraction_aft = 0.0;
  int patches = 0;
};

}  // namespace hullopt::nurbs

namespace hullopt::nurbs {

struct HydrostaticsOptions {
  int gauss_points = 6;         // Gauss–Legendre points per direction in a quadrature cell
  int max_depth = 7;            // bisection levels for cells cut by a trim or the waterline
  int section_resolution = 12;  // marching-squares cells per knot span for sections
  double pmb_tolerance = 1e-3;  // A/A_M >= 1 - tolerance counts as parallel middle body
};

// Volume integrals by the divergence theorem over the oriented, trimmed patches clipped at
// z = 0 (the waterplane and the centreplane contribute nothing to the fluxes used).
Hydrostatics hydrostatics(const HullSurface& hull, const HydrostaticsOptions& options = {});

// Surface integrals over the underwater hull between x_from and x_to (both sides).
struct HullIntegrals {
  double area = 0.0;        // wetted surface
  double volume = 0.0;      // ∫ z n_z dA
  double moment_x = 0.0;    // ∫ x dV
  double moment_z = 0.0;    // ∫ z dV
  double waterplane = 0.0;  // -∫ n_z dA
  double waterplane_moment_x = 0.0;
  double max_half_breadth = 0.0;
};
HullIntegrals integrate(const HullSurface& hull, double x_from, double x_to,
                        const HydrostaticsOptions& options = {});

// Sectional area A(x) of the underwater hull, both sides; chords of the section polygon deviate
// from the curve by at most chord_tolerance x the patch size.
double sectional_area(const HullSurface& hull, double x, int resolution = 12,
                      double chord_tolerance = 1e-9);

// x (m from FP) where the parallel middle body ends, aft or forward: A(x)/A_M falls to 1 -
// tolerance (found by a march from midship, then regula falsi). Returns Lpp/2 when even midship is
// not full.
double parallel_middle_body_end(const HullSurface& hull, double midship_area, bool aft,
                                double tolerance = 1e-3);

// Section (x = const, or waterline z = const) as polylines of the starboard side, in the ship
// frame.
std::vector<std::vector<Point3>> section_curves(const HullSurface& hull, double x,
                                                int resolution = 12);
std::vector<std::vector<Point3>> waterline_curves(const HullSurface& hull, double z,
                                                  int resolution = 12);

}  // namespace hullopt::nurbs
