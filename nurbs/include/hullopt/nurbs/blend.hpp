// Hull-form blending (morphing), the paper's Eq. 11: P = (1 - T) P_A + T P_B on every control
// point of two parents that share one control-net layout.
#pragma once

#include <stdexcept>

#include "hullopt/nurbs/hull.hpp"

namespace hullopt::nurbs {

struct BlendError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

// Blends homogeneous control points (w P, w) of rational patches, so T = 0 and T = 1 give the
// parents bit for bit. Trims, Lpp, draft and the body type must agree. T outside [0, 1]
// (extrapolation) only with allow_extrapolation. Throws BlendError naming the first mismatch.
HullSurface blend(const HullSurface& a, const HullSurface& b, double t, bool allow_extrapolation = false);

// Throws BlendError unless the two hulls share one layout (patch count, degrees, knots, pole
// counts, rationality, trims).
void check_same_layout(const HullSurface& a, const HullSurface& b);

}  // namespace hullopt::nurbs
