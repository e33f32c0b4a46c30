// Mapping imported patches (metres, the file's own axes) into the ship frame of DESIGN.md §4.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "hullopt/nurbs/hull.hpp"

namespace hullopt::nurbs {

struct FrameOptions {
  // Which signed file axis becomes ship x (aft), y (starboard) and z (up), e.g. "-x,y,z" for a
  // file with x forward. "auto": longest extent longitudinal, z up, bow found from the shape.
  std::string axes = "auto";
  std::optional<double> draft;      // design draft above the keel (m)
  std::optional<double> waterline;  // design waterline in the file's vertical coordinate (m)
  std::optional<double> lpp;        // length between perpendiculars (m)
  std::optional<double> ap;         // file's longitudinal coordinate of the AP (m)
  enum class Body { automatic, half, full } body = Body::automatic;
};

struct FrameReport {
  std::vector<std::string> lines;  // what was detected or taken from the options, and why
};

// Thrown for input that cannot be mapped (no waterline, absurd draft or Lpp, no centreplane).
struct FrameError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Transforms the patches into the ship frame, mirrors half bodies onto starboard (y >= 0),
// orients every patch so that su x sv points out of the hull, and fills Lpp and draft.
HullSurface to_ship_frame(std::vector<Patch> patches, const FrameOptions& options, FrameReport& report);

// Makes su x sv point out of the hull on every patch (flips u where it does not), decided by
// ray parity on a tessellation: rays that never cross the waterplane or the centreplane.
void orient_outward(HullSurface& hull);

// Reverses the u direction of a patch (poles, knots and trims), flipping its normal.
Patch reverse_u(const Patch& patch);

}  // namespace hullopt::nurbs
