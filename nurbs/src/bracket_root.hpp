// Internal: the one bracketing root finder of the surface layer (sections, hydrostatic cuts).
#pragma once

#include <cmath>

namespace hullopt::nurbs::detail {

// Illinois-modified regula falsi for f on [a, b] with fa = f(a), fb = f(b) on opposite sides of
// zero (side test f > 0, as the callers' sample tests): stops when |f| < 1e-15 or the bracket is
// narrower than `width`, after at most 60 steps. Returns the last estimate.
template <class F>
double bracket_root(F&& f, double a, double b, double fa, double fb, double width) {
  double root = 0.5 * (a + b);
  int side = 0;
  for (int it = 0; it < 60; ++it) {
    root = (a * fb - b * fa) / (fb - fa);
    const double fr = f(root);
    if (std::abs(fr) < 1e-15 || std::abs(b - a) < width) break;
    if ((fr > 0) == (fb > 0)) {
      b = root;
      fb = fr;
      if (side == -1) fa *= 0.5;
      side = -1;
    } else {
      a = root;
      fa = fr;
      if (side == 1) fb *= 0.5;
      side = 1;
    }
  }
  return root;
}

}  // namespace hullopt::nurbs::detail
