// CFD–EFD correlation curves (paper §3.3): for each quantity, pairs of computed and measured
// values on reference hulls give a line measured ≈ a · computed + b (linear least squares), and
// every prediction of that quantity is corrected through it. No curve: the identity.
#pragma once

#include <string>
#include <vector>

#include "hullopt/study/config.hpp"
#include "hullopt/study/quantities.hpp"

namespace hullopt::study {

struct CorrelationLine {
  std::string quantity;
  double a = 1.0, b = 0.0;
  double apply(double computed) const { return a * computed + b; }
};

// Least squares on the pairs: two or more distinct computed values and form "linear" give the
// straight line; one pair or form "proportional" give the line through the origin
// (a = Σ c m / Σ c², b = 0). Throws StudyError for pairs that cannot be fitted.
CorrelationLine fit_correlation(const CorrelationSpec& spec);

class Correlations {
 public:
  Correlations() = default;
  explicit Correlations(const std::vector<CorrelationSpec>& specs);
  // The corrected values: each quantity that has a curve goes through it, the others as they are.
  Quantities apply(const Quantities& computed) const;
  const std::vector<CorrelationLine>& lines() const { return lines_; }

 private:
  std::vector<CorrelationLine> lines_;
};

}  // namespace hullopt::study
