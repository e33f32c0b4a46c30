#include "hullopt/study/correlation.hpp"

#include <cmath>

namespace hullopt::study {

CorrelationLine fit_correlation(const CorrelationSpec& spec) {
  const auto& c = spec.computed;
  const auto& m = spec.measured;
  if (c.size() != m.size() || c.empty())
    throw StudyError("correlation of '" + spec.quantity +
                     "': needs as many measured as computed values");
  CorrelationLine line{spec.quantity, 1.0, 0.0};
  const double n = static_cast<double>(c.size());
  double sc = 0, sm = 0;
  for (std::size_t i = 0; i < c.size(); ++i) sc += c[i], sm += m[i];
  const double cbar = sc / n, mbar = sm / n;
  double scc = 0, scm = 0;
  for (std::size_t i = 0; i < c.size(); ++i) {
    scc += (c[i] - cbar) * (c[i] - cbar);
    scm += (c[i] - cbar) * (m[i] - mbar);
  }
  if (spec.form == "linear" && c.size() >= 2 && scc > 0) {
    line.a = scm / scc;
    line.b = mbar - line.a * cbar;
    return line;
  }
  double s2 = 0, s11 = 0;
  for (std::size_t i = 0; i < c.size(); ++i) s2 += c[i] * c[i], s11 += c[i] * m[i];
  if (!(s2 > 0))
    throw StudyError("correlation of '" + spec.quantity + "': computed values are all zero");
  line.a = s11 / s2;
  return line;
}

Correlations::Correlations(const std::vector<CorrelationSpec>& specs) {
  for (const auto& s : specs) lines_.push_back(fit_correlation(s));
}

Quantities Correlations::apply(const Quantities& computed) const {
  Quantities out = computed;
  for (const auto& l : lines_)
    if (auto it = out.find(l.quantity); it != out.end()) it->second = l.apply(it->second);
  return out;
}

}  // namespace hullopt::study
