// Parametric parent hulls of our own: a single-screw VLCC-type tanker (bulbous bow, stern bulb
// with propeller boss, parallel middle body) as two fair NURBS patches, fore and after body.
#pragma once

#include "hullopt/nurbs/hull.hpp"

namespace hullopt::nurbs {

struct TankerParameters {
  double lpp = 4.0;               // m (towing-tank model scale by default)
  double lpp_over_beam = 5.5;
  double beam_over_draft = 2.8;
  double stern = 0.0;             // 0: V-shaped after-body frames, 1: U-shaped, in between blends
  double pmb_fwd = 0.32;          // parallel middle body, x/Lpp from FP
  double pmb_aft = 0.67;
  double midship_exponent = 14.0; // superellipse exponent of the midship section (bilge radius)
  double entrance_fullness = 2.7; // waterline entrance exponent (higher: fuller bow)
  double run_fullness = 2.4;      // waterline run exponent aft
  double bulb_length = 0.028;     // bulb nose ahead of the FP, x/Lpp
  double bulb_height = -0.60;     // bulb centre, z/T
  double shaft_height = -0.70;    // propeller shaft centre, z/T
  double propeller_diameter = 0.031;  // D/Lpp (KVLCC2's KP458 proportions)
  double boss_end = 0.972;        // x/Lpp where the stern bulb (propeller boss) ends
  double freeboard = 0.30;        // how far the patches reach above the waterline, z/T
  int poles_u = 30;               // per patch, along the length
  int poles_v = 33;               // girthwise (18 made the stern stations aft of 0.9 ring)
};

// The two patches (fore body, after body) in the ship frame, waterline at z = 0, FP at x = 0.
// The fore body and the control-net layout do not depend on `stern`, so any two generated hulls
// share one layout and blend by Eq. 11. Throws std::invalid_argument for absurd parameters.
HullSurface generate_tanker(const TankerParameters& parameters);

// The analytic shape that the patches approximate (for fit-error checks): point of patch
// `patch` (0 fore, 1 aft) at parameters (u, v) in [0, 1]².
Point3 tanker_shape(const TankerParameters& parameters, int patch, double u, double v);

}  // namespace hullopt::nurbs
