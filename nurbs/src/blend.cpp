#include "hullopt/nurbs/blend.hpp"

#include <cmath>
#include <string>

namespace hullopt::nurbs {

void check_same_layout(const HullSurface& a, const HullSurface& b) {
  const auto fail = [](const std::string& what) {
    throw BlendError("the parents do not share one control-net layout: " + what +
                     " (refit both onto a common layout first)");
  };
  if (a.patches.size() != b.patches.size())
    fail(std::to_string(a.patches.size()) + " against " + std::to_string(b.patches.size()) + " patches");
  if (a.half_body != b.half_body) fail("one is a half body, the other a full body");
  for (size_t k = 0; k < a.patches.size(); ++k) {
    const Surface& sa = a.patches[k].surface;
    const Surface& sb = b.patches[k].surface;
    const std::string at = "patch " + std::to_string(k) + ": ";
    if (sa.degree_u != sb.degree_u || sa.degree_v != sb.degree_v) fail(at + "degrees differ");
    if (sa.count_u != sb.count_u || sa.count_v != sb.count_v) fail(at + "pole counts differ");
    if (sa.knots_u != sb.knots_u || sa.knots_v != sb.knots_v) fail(at + "knot vectors differ");
    if (sa.rational() != sb.rational()) fail(at + "one is rational, the other not");
    if (a.patches[k].loops.size() != b.patches[k].loops.size()) fail(at + "trims differ");
  }
}

HullSurface blend(const HullSurface& a, const HullSurface& b, double t, bool allow_extrapolation) {
  if (!std::isfinite(t)) throw BlendError("blend parameter T is not a number");
  if (!allow_extrapolation && (t < 0.0 || t > 1.0))
    throw BlendError("blend parameter T = " + std::to_string(t) +
                     " lies outside [0, 1]; extrapolating beyond the parents needs an explicit flag");
  check_same_layout(a, b);
  if (std::abs(a.lpp - b.lpp) > 1e-9 * a.lpp || std::abs(a.draft - b.draft) > 1e-9 * a.draft)
    throw BlendError("the parents differ in Lpp or draft; blending keeps main dimensions, so they must agree");
  HullSurface out = a;
  out.name = "blend T=" + std::to_string(t);
  for (size_t k = 0; k < a.patches.size(); ++k) {
    const Surface& sa = a.patches[k].surface;
    const Surface& sb = b.patches[k].surface;
    Surface& s = out.patches[k].surface;
    for (size_t i = 0; i < s.poles.size(); ++i) {
      if (t == 0.0 || t == 1.0) {  // the parents exactly, not (1 - T) P + T P to round-off
        s.poles[i] = t == 0.0 ? sa.poles[i] : sb.poles[i];
        if (s.rational()) s.weights[i] = t == 0.0 ? sa.weights[i] : sb.weights[i];
        continue;
      }
      const double wa = sa.rational() ? sa.weights[i] : 1.0, wb = sb.rational() ? sb.weights[i] : 1.0;
      const double w = (1.0 - t) * wa + t * wb;  // blend homogeneous points (w P, w)
      s.poles[i] = ((1.0 - t) * wa * sa.poles[i] + t * wb * sb.poles[i]) / w;
      if (s.rational()) s.weights[i] = w;
    }
  }
  return out;
}

}  // namespace hullopt::nurbs
