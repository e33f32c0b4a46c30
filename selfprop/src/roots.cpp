#include "hullopt/selfprop/roots.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace hullopt::selfprop {

double brent_root(const std::function<double(double)>& f, double a, double b, double tol,
                  int max_iterations) {
  double fa = f(a), fb = f(b);
  if (fa == 0.0) return a;
  if (fb == 0.0) return b;
  if (!(fa * fb < 0.0)) throw std::invalid_argument("brent_root: f(a) and f(b) have the same sign");
  double c = a, fc = fa, d = b - a, e = d;
  for (int it = 0; it < max_iterations; ++it) {
    if ((fb > 0.0) == (fc > 0.0)) {
      c = a;
      fc = fa;
      d = e = b - a;
    }
    if (std::abs(fc) < std::abs(fb)) {
      a = b;
      b = c;
      c = a;
      fa = fb;
      fb = fc;
      fc = fa;
    }
    const double tol1 = 2.0 * 1e-16 * std::abs(b) + 0.5 * tol;
    const double xm = 0.5 * (c - b);
    if (std::abs(xm) <= tol1 || fb == 0.0) return b;
    if (std::abs(e) >= tol1 && std::abs(fa) > std::abs(fb)) {
      const double s = fb / fa;
      double p = 0.0, q = 0.0;
      if (a == c) {
        p = 2.0 * xm * s;
        q = 1.0 - s;
      } else {
        const double qq = fa / fc, r = fb / fc;
        p = s * (2.0 * xm * qq * (qq - r) - (b - a) * (r - 1.0));
        q = (qq - 1.0) * (r - 1.0) * (s - 1.0);
      }
      if (p > 0.0) q = -q;
      p = std::abs(p);
      if (2.0 * p < std::min(3.0 * xm * q - std::abs(tol1 * q), std::abs(e * q))) {
        e = d;
        d = p / q;
      } else {
        d = xm;
        e = d;
      }
    } else {
      d = xm;
      e = d;
    }
    a = b;
    fa = fb;
    b += std::abs(d) > tol1 ? d : std::copysign(tol1, xm);
    fb = f(b);
  }
  return b;
}

SafeguardedSecant::SafeguardedSecant(double first_step_slope, double max_relative_step)
    : slope0_(first_step_slope), max_step_(max_relative_step) {
  if (!(first_step_slope != 0.0) || !std::isfinite(first_step_slope)) {
    throw std::invalid_argument(
        "SafeguardedSecant: the first-step slope must be finite and non-zero");
  }
  if (!(max_relative_step > 0.0)) {
    throw std::invalid_argument("SafeguardedSecant: the relative step limit must be positive");
  }
}

double SafeguardedSecant::clamp(double x_from, double x_to) const {
  const double lim = max_step_ * std::max(std::abs(x_from), 1e-12);
  return std::clamp(x_to, x_from - lim, x_from + lim);
}

double SafeguardedSecant::next(double x, double g) {
  const P now{x, g};
  if (g == 0.0) {
    prev_ = last_;
    last_ = now;
    return x;
  }
  // The newest point on each side of the root is the bracket end; when the same end is replaced
  // twice running, the other end is stale and its value is halved (Illinois).
  const bool low = g < 0.0;
  const bool same_side_as_last = last_.has_value() && ((last_->g < 0.0) == low);
  same_side_ = same_side_as_last ? same_side_ + 1 : 0;
  if (low) {
    lo_ = now;
    if (same_side_ >= 1 && hi_) hi_->g *= 0.5;
  } else {
    hi_ = now;
    if (same_side_ >= 1 && lo_) lo_->g *= 0.5;
  }

  prev_ = last_;
  last_ = now;

  double slope = slope0_;
  if (prev_ && prev_->x != x) {
    const double s = (g - prev_->g) / (x - prev_->x);
    // A secant slope of the wrong sign or far from the first-step slope (noise in an unconverged
    // flow) is not trusted.
    if (std::isfinite(s) && s != 0.0 && (s > 0.0) == (slope0_ > 0.0)) {
      const double lo = 0.25 * std::abs(slope0_), hi = 4.0 * std::abs(slope0_);
      slope = std::copysign(std::clamp(std::abs(s), lo, hi), slope0_);
    }
  }
  double proposal = clamp(x, x - g / slope);
  if (bracketed()) {
    const double a = lo_->x, b = hi_->x;
    const double left = std::min(a, b), right = std::max(a, b);
    if (!(proposal > left && proposal < right)) {
      // Regula falsi with the Illinois halving of the stale end's value.
      const double ga = lo_->g, gb = hi_->g;
      proposal = a - ga * (b - a) / (gb - ga);
      if (!(proposal > left && proposal < right)) proposal = 0.5 * (a + b);
    }
  }
  return proposal;
}

}  // namespace hullopt::selfprop
