#pragma once
// The blade-element and vortex-induction tests' screw: the tanker's B4 proportions (KP458-like,
// physics.md §4) on a 0.25 m disk at a round position, so closed forms stay readable.

#include <Eigen/Core>

#include "hullopt/selfprop/propeller.hpp"

namespace hullopt::test {

inline selfprop::PropellerGeometry tanker_screw_geometry(
    selfprop::Rotation rot = selfprop::Rotation::Clockwise) {
  selfprop::PropellerGeometry g;
  g.diameter = 0.25;
  g.hub_ratio = 0.167;
  g.centre = Eigen::Vector3d(1.0, 0.0, -0.1);
  g.blades = 4;
  g.ae_a0 = 0.431;
  g.p_d = 0.7212;
  g.rotation = rot;
  return g;
}

}  // namespace hullopt::test
