// A small SVG writer for the pictures a designer looks at first: body plans and Cp curves.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "hullopt/nurbs/hull.hpp"

namespace hullopt::app {

struct HullDrawing {
  const nurbs::HullSurface* hull = nullptr;
  nurbs::Hydrostatics hydrostatics;
  std::string label;
  std::string colour = "#1f4e79";
};

// Body plan (stations S.0–S.10: after body left, fore body right, as shipyards draw it) above
// the sectional-area curve A(x)/A_M against x/Lpp; several hulls are overlaid in their colours.
// Written to a temporary file and renamed, so no half-written picture is left behind.
void write_bodyplan_svg(const std::filesystem::path& file, const std::vector<HullDrawing>& hulls);

}  // namespace hullopt::app
