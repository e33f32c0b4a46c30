// Compatible refit: any hull (trimmed multi-face IGES, generated parents) onto one common
// control-net layout — fore body and after body as two untrimmed bicubic patches with fixed knots
// and pole counts — so that two hulls of different origin can be blended by Eq. 11.
#pragma once

#include "hullopt/nurbs/hull.hpp"

namespace hullopt::nurbs {

// The common layout: the same for every hull refit with the same settings.
struct RefitLayout {
  int poles_u = 40;        // per patch, along the length
  int poles_v = 24;        // girthwise
  int stations = 81;       // sections sampled per half body
  int girth_samples = 81;  // points per section, at equal girth
  double top = 0.3;        // the refit reaches z = top x draft above the waterline
};

// Deviation of the refit from the original: distances from points of the original (inside its
// trims, z <= the refit's top) to the refit surface.
struct RefitReport {
  double max_deviation = 0.0;  // m
  double rms_deviation = 0.0;  // m
  double volume_change = 0.0;  // relative, refit against original
  double wetted_surface_change = 0.0;
  double midship_gap = 0.0;  // largest gap between the two patches along midship (m)
  int samples = 0;
  Point3 worst = Point3::Zero();  // where the deviation is largest
};

// The hull sampled by sections x = const (clustered towards the ends), each section chained from
// the keel up to the top into one curve (pieces from different faces joined end to end, gaps
// such as a propeller aperture bridged along the centreplane), reparametrised by girth and
// fitted by least squares with the layout's uniform knots. Throws std::invalid_argument when a
// station has no section (a hull that is not one connected body).
HullSurface refit(const HullSurface& hull, const RefitLayout& layout = {});

// Measures the refit against the original (`samples` points per patch direction).
RefitReport refit_deviation(const HullSurface& original, const HullSurface& refitted,
                            const RefitLayout& layout = {}, int samples = 40);

}  // namespace hullopt::nurbs
