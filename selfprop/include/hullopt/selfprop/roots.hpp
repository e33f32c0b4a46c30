// One-dimensional root finding: Brent's method for a bracketed root and a safeguarded secant
// iteration for a root found step by step (the self-propulsion loop, where each function value
// costs RANS iterations).
#pragma once

#include <functional>
#include <optional>

namespace hullopt::selfprop {

/// Brent's method (bisection, secant and inverse quadratic steps) on [a, b] with f(a) f(b) ≤ 0.
/// Returns x with |interval| ≤ 2 tol or f(x) = 0. Throws std::invalid_argument without a bracket.
[[nodiscard]] double brent_root(const std::function<double(double)>& f, double a, double b,
                                double tol = 1e-12, int max_iterations = 200);

/// A secant iteration that is fed one (x, g(x)) pair at a time and proposes the next x.
/// Safeguards: the step is limited to max_relative_step·|x|; once a sign change is seen the
/// proposal stays strictly inside the bracket (falling back to the Illinois-weighted regula falsi
/// when the secant leaves it); a secant slope of the wrong sign or more than 4× off the first-step
/// slope (noise) is replaced by the nearest trusted value.
class SafeguardedSecant {
 public:
  /// first_step_slope: dg/dx guess for the very first step (when only one point is known).
  SafeguardedSecant(double first_step_slope, double max_relative_step = 0.3);

  /// Records g(x) and returns the next x to try.
  double next(double x, double g);

  [[nodiscard]] bool bracketed() const { return lo_.has_value() && hi_.has_value(); }

 private:
  struct P {
    double x, g;
  };
  double slope0_, max_step_;
  std::optional<P> prev_, last_;
  std::optional<P> lo_, hi_;  // g(lo) < 0 < g(hi)
  int same_side_ = 0;         // Illinois: how often the same bracket end was kept
  double clamp(double x_from, double x_to) const;
};

}  // namespace hullopt::selfprop
