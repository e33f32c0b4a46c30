// The named quantities a study can minimize, bound or correlate, and the stage that yields each.
#pragma once

#include <map>
#include <string>
#include <vector>

namespace hullopt::study {

enum class Stage { hydrostatics, towed, selfprop, zigzag };
const char* to_string(Stage s);

struct QuantityInfo {
  std::string name;
  Stage stage;
  std::string unit;
  std::string description;
};

const std::vector<QuantityInfo>& all_quantities();
const QuantityInfo* find_quantity(const std::string& name);  // nullptr when unknown

// Values of one design, by quantity name.
using Quantities = std::map<std::string, double>;

}  // namespace hullopt::study
