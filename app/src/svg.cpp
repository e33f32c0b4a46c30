#include "hullopt/app/svg.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "hullopt/app/commands.hpp"

namespace hullopt::app {
namespace {

std::string polyline(const std::vector<std::pair<double, double>>& pts, const std::string& colour, double width) {
  std::ostringstream s;
  s << "<polyline fill=\"none\" stroke=\"" << colour << "\" stroke-width=\"" << width << "\" points=\"";
  for (const auto& [x, y] : pts) s << x << ',' << y << ' ';
  s << "\"/>\n";
  return s.str();
}

}  // namespace

void write_bodyplan_svg(const std::filesystem::path& file, const std::vector<HullDrawing>& hulls) {
  if (hulls.empty()) return;
  const double width = 900, plan_h = 420, curve_h = 260, margin = 40;
  double half_beam = 0, depth = 0, top = 0;
  for (const auto& d : hulls) {
    half_beam = std::max(half_beam, 0.5 * d.hydrostatics.beam);
    depth = std::max(depth, d.hull->draft);
  }
  top = 0.15 * depth;
  const double scale = std::min((width / 2 - margin) / (1.15 * half_beam), (plan_h - 2 * margin) / (depth + top));
  const double cx = width / 2, wl_y = margin + top * scale;
  std::ostringstream svg;
  svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width << "\" height=\"" << plan_h + curve_h
      << "\" font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  // Axes: centreline, design waterline, baseline.
  svg << "<line x1=\"" << cx << "\" y1=\"" << margin / 2 << "\" x2=\"" << cx << "\" y2=\"" << wl_y + depth * scale + 10
      << "\" stroke=\"#999\" stroke-dasharray=\"4 3\"/>\n";
  svg << "<line x1=\"" << margin << "\" y1=\"" << wl_y << "\" x2=\"" << width - margin << "\" y2=\"" << wl_y
      << "\" stroke=\"#4a90d9\" stroke-dasharray=\"6 3\"/><text x=\"" << width - margin - 30 << "\" y=\"" << wl_y - 4
      << "\" fill=\"#4a90d9\">DWL</text>\n";
  svg << "<text x=\"" << margin << "\" y=\"" << margin / 2 << "\">after body S.0–S.5</text><text x=\""
      << width - margin - 130 << "\" y=\"" << margin / 2 << "\">fore body S.5–S.10</text>\n";
  for (const auto& d : hulls) {
    const auto& h = *d.hull;
    for (int station = 0; station <= 10; ++station) {
      const double x = h.lpp * (1.0 - station / 10.0);  // S.0 at the AP, S.10 at the FP
      const double side = station < 5 ? -1.0 : 1.0;     // after body to the left
      for (int pass = 0; pass < (station == 5 ? 2 : 1); ++pass) {
        const double sgn = station == 5 ? (pass == 0 ? -1.0 : 1.0) : side;
        for (const auto& curve : nurbs::section_curves(h, x)) {
          std::vector<std::pair<double, double>> pts;
          for (const auto& p : curve) pts.emplace_back(cx + sgn * std::abs(p.y()) * scale, wl_y - p.z() * scale);
          svg << polyline(pts, d.colour, station == 5 ? 1.6 : 1.0);
        }
      }
    }
  }
  // Sectional-area curve.
  const double y0 = plan_h + curve_h - margin, ch = curve_h - 2 * margin, x0 = margin, cw = width - 2 * margin;
  svg << "<rect x=\"" << x0 << "\" y=\"" << y0 - ch << "\" width=\"" << cw << "\" height=\"" << ch
      << "\" fill=\"none\" stroke=\"#999\"/>\n<text x=\"" << x0 << "\" y=\"" << y0 - ch - 6
      << "\">sectional area A/A_M against x/Lpp (0 = FP, 1 = AP)</text>\n";
  for (int k = 0; k <= 10; ++k) {
    const double gx = x0 + cw * k / 10.0;
    svg << "<line x1=\"" << gx << "\" y1=\"" << y0 << "\" x2=\"" << gx << "\" y2=\"" << y0 + 4
        << "\" stroke=\"#999\"/><text x=\"" << gx - 8 << "\" y=\"" << y0 + 16 << "\">" << k / 10.0 << "</text>\n";
  }
  int legend = 0;
  for (const auto& d : hulls) {
    std::vector<std::pair<double, double>> pts;
    constexpr int n = 120;
    for (int k = 0; k <= n; ++k) {
      const double xi = -0.04 + 1.08 * k / n;
      const double a = nurbs::sectional_area(*d.hull, xi * d.hull->lpp, 12, 1e-6) / d.hydrostatics.midship_area;
      pts.emplace_back(x0 + cw * std::clamp(xi, -0.04, 1.04) / 1.0, y0 - ch * std::clamp(a, 0.0, 1.1) / 1.1);
    }
    svg << polyline(pts, d.colour, 1.5);
    svg << "<text x=\"" << x0 + 10 << "\" y=\"" << y0 - ch + 16 + 14 * legend++ << "\" fill=\"" << d.colour << "\">"
        << d.label << "  (Cp " << std::round(d.hydrostatics.cp * 1e4) / 1e4 << ")</text>\n";
  }
  svg << "</svg>\n";
  const auto tmp = std::filesystem::path(file.string() + ".tmp");
  {
    std::ofstream out(tmp);
    if (!out) throw UserError(file.string() + ": cannot write the picture (check the folder exists and is writable)");
    out << svg.str();
  }
  std::filesystem::rename(tmp, file);
}

}  // namespace hullopt::app
