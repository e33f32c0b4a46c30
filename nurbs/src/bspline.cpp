#include "hullopt/nurbs/bspline.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace hullopt::nurbs {
namespace {

void validate_knots(const std::vector<double>& knots, int degree, int count, const char* what) {
  if (degree < 1 || degree > 25)
    throw std::invalid_argument(std::string(what) + ": degree " + std::to_string(degree) + " outside 1..25");
  if (count < degree + 1)
    throw std::invalid_argument(std::string(what) + ": needs at least degree + 1 = " +
                                std::to_string(degree + 1) + " poles, has " + std::to_string(count));
  if (knots.size() != static_cast<size_t>(count + degree + 1))
    throw std::invalid_argument(std::string(what) + ": " + std::to_string(knots.size()) +
                                " knots, expected poles + degree + 1 = " +
                                std::to_string(count + degree + 1));
  for (size_t i = 1; i < knots.size(); ++i)
    if (!(knots[i] >= knots[i - 1]) || !std::isfinite(knots[i]))
      throw std::invalid_argument(std::string(what) + ": knot vector is not non-decreasing at index " +
                                  std::to_string(i));
  const auto p = static_cast<size_t>(degree);
  if (!(knots[knots.size() - 1 - p] > knots[p]))
    throw std::invalid_argument(std::string(what) + ": empty parameter range");
}

void validate_weights(const std::vector<double>& weights, size_t count, const char* what) {
  if (weights.empty()) return;
  if (weights.size() != count)
    throw std::invalid_argument(std::string(what) + ": weight count differs from pole count");
  for (double w : weights)
    if (!(w > 0.0) || !std::isfinite(w))
      throw std::invalid_argument(std::string(what) + ": weights must be finite and positive");
}

}  // namespace

void validate(const Curve& curve) {
  validate_knots(curve.knots, curve.degree, static_cast<int>(curve.poles.size()), "curve");
  validate_weights(curve.weights, curve.poles.size(), "curve");
}

void validate(const Surface& surface) {
  validate_knots(surface.knots_u, surface.degree_u, surface.count_u, "surface (u)");
  validate_knots(surface.knots_v, surface.degree_v, surface.count_v, "surface (v)");
  if (surface.poles.size() != static_cast<size_t>(surface.count_u) * static_cast<size_t>(surface.count_v))
    throw std::invalid_argument("surface: pole count differs from count_u * count_v");
  validate_weights(surface.weights, surface.poles.size(), "surface");
}

}  // namespace hullopt::nurbs
