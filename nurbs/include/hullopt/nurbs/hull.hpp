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
  double beam = 0.0;             // maximum breadth at or below the waterline, both sides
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
