#include "hullopt/study/quantities.hpp"

namespace hullopt::study {

const char* to_string(Stage s) {
  switch (s) {
    case Stage::hydrostatics:
      return "hydrostatics";
    case Stage::towed:
      return "towed";
    case Stage::selfprop:
      return "selfprop";
    case Stage::zigzag:
      return "zigzag";
  }
  return "?";
}

const std::vector<QuantityInfo>& all_quantities() {
  static const std::vector<QuantityInfo> q = {
      {"displacement", Stage::hydrostatics, "m3", "displacement volume"},
      {"displacement_ratio", Stage::hydrostatics, "-",
       "displacement / that of the reference parent"},
      {"wetted_surface", Stage::hydrostatics, "m2", "wetted surface at rest S0"},
      {"wetted_surface_ratio", Stage::hydrostatics, "-", "S0 / that of the reference parent"},
      {"cb", Stage::hydrostatics, "-", "block coefficient"},
      {"cp", Stage::hydrostatics, "-", "prismatic coefficient"},
      {"cp_aft", Stage::hydrostatics, "-", "after-body prismatic coefficient"},
      {"cp_fwd", Stage::hydrostatics, "-", "fore-body prismatic coefficient"},
      {"cm", Stage::hydrostatics, "-", "midship-section coefficient"},
      {"cwp", Stage::hydrostatics, "-", "waterplane coefficient"},
      {"lcb", Stage::hydrostatics, "-", "LCB, x/Lpp from the FP"},
      {"section_order", Stage::hydrostatics, "-",
       "min slope of the section shift x -> x + dx (> 0: no sections cross)"},
      {"main_dimensions", Stage::hydrostatics, "-",
       "tolerance minus the largest relative change of Lpp, B, D (>= 0: kept)"},
      {"RT_tow", Stage::towed, "N", "total resistance, towed (double body, Fn = 0)"},
      {"CT_tow", Stage::towed, "-", "total resistance coefficient on S0, towed"},
      {"CF_tow", Stage::towed, "-", "frictional resistance coefficient on S0, towed"},
      {"form_factor", Stage::towed, "-", "1 + k = CT / CF0 (ITTC-1957)"},
      {"1-wn", Stage::towed, "-", "nominal wake fraction complement over the propeller disk"},
      {"DHP", Stage::selfprop, "W", "delivered power at the ship point (model scale)"},
      {"1-t", Stage::selfprop, "-", "thrust deduction complement"},
      {"1-wT", Stage::selfprop, "-", "effective (thrust-identity) wake complement"},
      {"n", Stage::selfprop, "1/s", "propeller rate at the ship point"},
      {"eta_D", Stage::selfprop, "-", "propulsive efficiency"},
      {"RT_sp", Stage::selfprop, "N", "resistance in self-propulsion"},
      {"OSA", Stage::zigzag, "deg", "first overshoot angle of the zigzag"},
      {"OSA2", Stage::zigzag, "deg", "second overshoot angle of the zigzag"},
  };
  return q;
}

const QuantityInfo* find_quantity(const std::string& name) {
  for (const auto& q : all_quantities())
    if (q.name == name) return &q;
  return nullptr;
}

}  // namespace hullopt::study
