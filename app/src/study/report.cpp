// The study report: one HTML file with inline SVG (no scripts, no external files), so that it
// opens offline in any browser and can be mailed as it is.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <numbers>
#include <sstream>

#include "hullopt/app/svg.hpp"
#include "hullopt/study/study.hpp"

namespace hullopt::study {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

std::string esc(const std::string& s) {
  std::string o;
  for (char ch : s) {
    if (ch == '&')
      o += "&amp;";
    else if (ch == '<')
      o += "&lt;";
    else if (ch == '>')
      o += "&gt;";
    else if (ch == '"')
      o += "&quot;";
    else
      o += ch;
  }
  return o;
}

std::string num(double v) {
  return std::isfinite(v) ? fmt::format("{:.5g}", v) : "—";
}

const char* kColours[] = {"#1f4e79", "#b03a2e", "#1e8449", "#7d3c98",
                          "#ca6f1e", "#17a589", "#884ea0"};

struct Frame {
  double x0, x1, y0, y1, W, H, ml = 70, mr = 20, mt = 30, mb = 50;
  double X(double x) const { return ml + (x - x0) / (x1 - x0) * (W - ml - mr); }
  double Y(double y) const { return H - mb - (y - y0) / (y1 - y0) * (H - mt - mb); }
};

Frame make_frame(std::vector<double> xs, std::vector<double> ys, double W, double H) {
  Frame f{0, 1, 0, 1, W, H};
  if (!xs.empty()) {
    f.x0 = *std::min_element(xs.begin(), xs.end());
    f.x1 = *std::max_element(xs.begin(), xs.end());
  }
  if (!ys.empty()) {
    f.y0 = *std::min_element(ys.begin(), ys.end());
    f.y1 = *std::max_element(ys.begin(), ys.end());
  }
  auto pad = [](double& a, double& b) {
    const double span = b - a;
    const double p = span > 0 ? 0.08 * span : std::max(1e-9, 0.05 * std::abs(a) + 1e-9);
    a -= p;
    b += p;
  };
  pad(f.x0, f.x1);
  pad(f.y0, f.y1);
  return f;
}

std::string axes(const Frame& f, const std::string& xl, const std::string& yl) {
  std::ostringstream s;
  s << fmt::format(
      "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"#444\"/>\n", f.ml,
      f.mt, f.W - f.ml - f.mr, f.H - f.mt - f.mb);
  for (int i = 0; i <= 5; ++i) {
    const double xv = f.x0 + (f.x1 - f.x0) * i / 5.0, yv = f.y0 + (f.y1 - f.y0) * i / 5.0;
    s << fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"middle\">{}</text>\n", f.X(xv),
                     f.H - f.mb + 16, num(xv));
    s << fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"end\">{}</text>\n", f.ml - 4,
                     f.Y(yv) + 4, num(yv));
  }
  s << fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"middle\">{}</text>\n",
                   (f.ml + f.W - f.mr) / 2, f.H - 10, esc(xl));
  s << fmt::format(
      "<text x=\"14\" y=\"{:.1f}\" transform=\"rotate(-90 14 {:.1f})\" "
      "text-anchor=\"middle\">{}</text>\n",
      (f.mt + f.H - f.mb) / 2, (f.mt + f.H - f.mb) / 2, esc(yl));
  return s.str();
}

std::string front_svg(const StudyResults& r, const std::vector<int>& selected) {
  const auto& c = r.config;
  const bool two = c.objectives.size() >= 2;
  auto px = [&](const DesignRecord& d) {
    return two ? d.objectives[0] : static_cast<double>(d.number);
  };
  auto py = [&](const DesignRecord& d) { return two ? d.objectives[1] : d.objectives[0]; };
  std::vector<double> xs, ys;
  for (const auto& d : r.designs)
    if (d.objectives.size() == c.objectives.size() && d.status == "ok") {
      xs.push_back(px(d));
      ys.push_back(py(d));
    }
  if (xs.empty()) return "<p>No design has objective values yet.</p>";
  Frame f = make_frame(xs, ys, 860, 480);
  f.mr = 210;  // the legend sits right of the plot, never over a point
  std::ostringstream s;
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"860\" height=\"480\" "
       "font-family=\"sans-serif\" font-size=\"11\">\n";
  s << axes(f, two ? c.objectives[0] : "design", two ? c.objectives[1] : c.objectives[0]);
  // Pareto line first, under the points.
  std::vector<std::pair<double, double>> pf;
  for (int n : r.pareto)
    for (const auto& d : r.designs)
      if (d.number == n) pf.push_back({px(d), py(d)});
  std::sort(pf.begin(), pf.end());
  if (two && pf.size() > 1) {
    s << "<polyline fill=\"none\" stroke=\"#c0392b\" stroke-width=\"1.5\" points=\"";
    for (const auto& [x, y] : pf) s << fmt::format("{:.1f},{:.1f} ", f.X(x), f.Y(y));
    s << "\"/>\n";
  }
  for (const auto& d : r.designs) {
    if (d.objectives.size() != c.objectives.size() || d.status != "ok") continue;
    const double X = f.X(px(d)), Y = f.Y(py(d));
    const bool on_front = std::find(r.pareto.begin(), r.pareto.end(), d.number) != r.pareto.end();
    const std::string tip =
        fmt::format("<title>{} f = {}</title>", esc(d.label), esc(json(d.objectives).dump()));
    if (!d.feasible())
      s << fmt::format(
          "<g stroke=\"#e67e22\" stroke-width=\"2\">{}<line x1=\"{:.1f}\" y1=\"{:.1f}\" "
          "x2=\"{:.1f}\" y2=\"{:.1f}\"/><line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" "
          "y2=\"{:.1f}\"/></g>\n",
          tip, X - 4, Y - 4, X + 4, Y + 4, X - 4, Y + 4, X + 4, Y - 4);
    else
      s << fmt::format(
          "<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"{}\" fill=\"{}\" stroke=\"#333\" "
          "stroke-width=\"0.5\">{}</circle>\n",
          X, Y, on_front ? 5 : 3.5, on_front ? "#c0392b" : "#85a9cc", tip);
    if (d.parent)
      s << fmt::format(
          "<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"12\" height=\"12\" fill=\"none\" "
          "stroke=\"black\" stroke-width=\"2\"/><text x=\"{:.1f}\" y=\"{:.1f}\" "
          "font-weight=\"bold\">{}</text>\n",
          X - 6, Y - 6, X + 9, Y - 8, esc(d.label));
    if (std::find(selected.begin(), selected.end(), d.number) != selected.end() && !d.parent)
      s << fmt::format(
          "<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"9\" fill=\"none\" stroke=\"#1e8449\" "
          "stroke-width=\"2\"/><text x=\"{:.1f}\" y=\"{:.1f}\" fill=\"#1e8449\">{}</text>\n",
          X, Y, X + 10, Y + 14, esc(d.label));
  }
  // Legend.
  const double lx = f.W - f.mr + 15, ly = f.mt + 10;
  s << fmt::format(
      "<rect x=\"{}\" y=\"{}\" width=\"185\" height=\"86\" fill=\"white\" stroke=\"#aaa\"/>\n", lx,
      ly);
  s << fmt::format(
      "<circle cx=\"{}\" cy=\"{}\" r=\"5\" fill=\"#c0392b\"/><text x=\"{}\" y=\"{}\">Pareto set "
      "(feasible)</text>\n",
      lx + 12, ly + 14, lx + 24, ly + 18);
  s << fmt::format(
      "<circle cx=\"{}\" cy=\"{}\" r=\"3.5\" fill=\"#85a9cc\"/><text x=\"{}\" y=\"{}\">feasible, "
      "dominated</text>\n",
      lx + 12, ly + 30, lx + 24, ly + 34);
  s << fmt::format(
      "<g stroke=\"#e67e22\" stroke-width=\"2\"><line x1=\"{}\" y1=\"{}\" x2=\"{}\" "
      "y2=\"{}\"/><line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\"/></g><text x=\"{}\" "
      "y=\"{}\">infeasible (constraint)</text>\n",
      lx + 8, ly + 42, lx + 16, ly + 50, lx + 8, ly + 50, lx + 16, ly + 42, lx + 24, ly + 50);
  s << fmt::format(
      "<rect x=\"{}\" y=\"{}\" width=\"10\" height=\"10\" fill=\"none\" stroke=\"black\" "
      "stroke-width=\"2\"/><text x=\"{}\" y=\"{}\">parent</text>\n",
      lx + 7, ly + 57, lx + 24, ly + 66);
  s << fmt::format(
      "<circle cx=\"{}\" cy=\"{}\" r=\"6\" fill=\"none\" stroke=\"#1e8449\" "
      "stroke-width=\"2\"/><text x=\"{}\" y=\"{}\">selected</text>\n",
      lx + 12, ly + 78, lx + 24, ly + 82);
  long gated = 0, failed = 0;
  for (const auto& d : r.designs) {
    if (d.status == "infeasible") ++gated;
    if (d.status == "failed") ++failed;
  }
  s << fmt::format(
      "<text x=\"{}\" y=\"{}\" fill=\"#b9770e\">+ {} stopped at the geometric gate</text>\n", lx,
      ly + 108, gated);
  s << fmt::format("<text x=\"{}\" y=\"{}\" fill=\"#922\">+ {} failed (no values)</text>\n", lx,
                   ly + 124, failed);
  s << fmt::format("<text x=\"{}\" y=\"{}\" fill=\"#555\">(listed in the table below)</text>\n", lx,
                   ly + 140);
  s << "</svg>\n";
  return s.str();
}

std::string zigzag_svg(const StudyResults& r, const std::vector<const DesignRecord*>& ds) {
  struct Line {
    std::string label, colour;
    std::vector<double> t, psi, delta;
  };
  std::vector<Line> lines;
  std::vector<double> ts, vs;
  for (std::size_t i = 0; i < ds.size(); ++i) {
    std::ifstream in(r.out / "designs" / design_folder_name(ds[i]->number) / "zigzag.csv");
    if (!in) continue;
    Line l{ds[i]->label, kColours[i % 7], {}, {}, {}};
    std::string row;
    std::getline(in, row);
    while (std::getline(in, row)) {
      double t = 0, p = 0, d = 0;
      if (std::sscanf(row.c_str(), "%lf,%lf,%lf", &t, &p, &d) == 3) {
        l.t.push_back(t);
        l.psi.push_back(p);
        l.delta.push_back(d);
        ts.push_back(t);
        vs.push_back(p);
        vs.push_back(d);
      }
    }
    lines.push_back(std::move(l));
  }
  if (lines.empty()) return "<p>No zigzag time history in these designs.</p>";
  const Frame f = make_frame(ts, vs, 760, 360);
  std::ostringstream s;
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"760\" height=\"360\" "
       "font-family=\"sans-serif\" font-size=\"11\">\n";
  s << axes(f, "t (s)", "heading ψ (solid), rudder δ (dashed), deg");
  for (std::size_t k = 0; k < lines.size(); ++k) {
    const auto& l = lines[k];
    for (int which = 0; which < 2; ++which) {
      s << "<polyline fill=\"none\" stroke=\"" << l.colour << "\" stroke-width=\"1.3\""
        << (which ? " stroke-dasharray=\"5 3\"" : "") << " points=\"";
      for (std::size_t i = 0; i < l.t.size(); ++i)
        s << fmt::format("{:.1f},{:.1f} ", f.X(l.t[i]), f.Y(which ? l.delta[i] : l.psi[i]));
      s << "\"/>\n";
    }
    s << fmt::format("<text x=\"{}\" y=\"{}\" fill=\"{}\">{}</text>\n", f.ml + 8,
                     f.mt + 14 + 14 * k, l.colour, esc(l.label));
  }
  s << "</svg>\n";
  return s.str();
}

// C_T against iteration of the towed RANS of each shown design (forces.json "history").
std::string convergence_svg(const StudyResults& r, const std::vector<const DesignRecord*>& ds) {
  std::vector<std::pair<std::string, std::vector<std::pair<double, double>>>> lines;
  std::vector<double> xs, ys;
  for (const DesignRecord* d : ds) {
    std::ifstream in(r.out / "designs" / design_folder_name(d->number) / "forces.json");
    if (!in) continue;
    json j;
    try {
      j = json::parse(in);
    } catch (const json::exception&) {
      continue;
    }
    if (!j.contains("history")) continue;
    std::vector<std::pair<double, double>> pts;
    for (const auto& h : j["history"]) {
      pts.push_back({h.at("iteration").get<double>(), h.at("ct").get<double>()});
      xs.push_back(pts.back().first);
      ys.push_back(pts.back().second);
    }
    if (!pts.empty()) lines.push_back({d->label, pts});
  }
  if (lines.empty()) return "";
  const Frame f = make_frame(xs, ys, 760, 340);
  std::ostringstream s;
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"760\" height=\"340\" "
       "font-family=\"sans-serif\" font-size=\"11\">\n";
  s << axes(f, "iteration", "C_T (towed)");
  for (std::size_t k = 0; k < lines.size(); ++k) {
    s << "<polyline fill=\"none\" stroke=\"" << kColours[k % 7]
      << "\" stroke-width=\"1.3\" points=\"";
    for (const auto& [x, y] : lines[k].second) s << fmt::format("{:.1f},{:.1f} ", f.X(x), f.Y(y));
    s << "\"/>\n";
    s << fmt::format("<text x=\"{}\" y=\"{}\" fill=\"{}\">{}</text>\n", f.ml + 8,
                     f.mt + 14 + 14 * k, kColours[k % 7], esc(lines[k].first));
  }
  s << "</svg>\n";
  return s.str();
}

// Colour of t in [0, 1] on a blue-white-red scale (t = 0.5 white).
std::string diverging(double t) {
  t = std::clamp(t, 0.0, 1.0);
  const auto mix = [](double a, double b, double w) { return static_cast<int>(a + (b - a) * w); };
  if (t < 0.5) {
    const double w = t / 0.5;
    return fmt::format("#{:02x}{:02x}{:02x}", mix(33, 255, w), mix(102, 255, w), mix(172, 255, w));
  }
  const double w = (t - 0.5) / 0.5;
  return fmt::format("#{:02x}{:02x}{:02x}", mix(255, 178, w), mix(255, 24, w), mix(255, 43, w));
}

// Colour of t in [0, 1] on a dark-blue-to-yellow sequential scale (slow flow dark).
std::string sequential(double t) {
  t = std::clamp(t, 0.0, 1.0);
  const double a[4][3] = {{40, 20, 90}, {30, 110, 150}, {80, 180, 110}, {250, 230, 60}};
  const double x = t * 3.0;
  const int k = std::min(2, static_cast<int>(x));
  const double w = x - k;
  auto c = [&](int n) { return static_cast<int>(a[k][n] + (a[k + 1][n] - a[k][n]) * w); };
  return fmt::format("#{:02x}{:02x}{:02x}", c(0), c(1), c(2));
}

json read_json_file(const fs::path& p) {
  std::ifstream in(p);
  if (!in) return nullptr;
  try {
    return json::parse(in);
  } catch (const json::exception&) {
    return nullptr;
  }
}

// Surface pressure of the after body seen from starboard (x/Lpp 0.55..1.03), one panel per
// shown design, faces painted far side first, coloured by C_p in [-0.3, 0.3], with the limiting
// streamlines drawn over it.
std::string pressure_svg(const StudyResults& r, const std::vector<const DesignRecord*>& ds) {
  std::ostringstream s;
  const double W = 760, ml = 40, mr = 90, mt = 22, mb = 12;
  const double x0 = 0.55, x1 = 1.03, cp_range = 0.3;
  int drawn = 0;
  for (std::size_t n = 0; n < ds.size(); ++n) {
    const json j =
        read_json_file(r.out / "designs" / design_folder_name(ds[n]->number) / "surface.json");
    if (j.is_null() || !j.contains("cp")) continue;
    const double L = j.at("lpp").get<double>();
    const auto x = j.at("x").get<std::vector<double>>(), y = j.at("y").get<std::vector<double>>(),
               z = j.at("z").get<std::vector<double>>(), cp = j.at("cp").get<std::vector<double>>();
    double zmin = 0;
    for (double v : z) zmin = std::min(zmin, v / L);
    const double sx = (W - ml - mr) / (x1 - x0), sz = sx;  // true proportions
    const double H = std::max(90.0, mt + mb - zmin * sz);
    auto X = [&](double v) { return ml + (v / L - x0) * sx; };
    auto Z = [&](double v) { return mt + (-v / L) * sz; };
    std::vector<std::size_t> order(cp.size());
    for (std::size_t f = 0; f < order.size(); ++f) order[f] = f;
    auto mean_y = [&](std::size_t f) {
      return y[4 * f] + y[4 * f + 1] + y[4 * f + 2] + y[4 * f + 3];
    };
    std::sort(order.begin(), order.end(),
              [&](std::size_t a, std::size_t b) { return mean_y(a) < mean_y(b); });
    s << fmt::format(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{}\" height=\"{}\" "
        "font-family=\"sans-serif\" font-size=\"11\">\n",
        W, H);
    s << fmt::format(
        "<text x=\"{}\" y=\"14\">{}: surface C_p and limiting streamlines, after body "
        "from starboard (x/Lpp {}–{})</text>\n",
        ml, esc(ds[n]->label), x0, x1);
    for (std::size_t f : order) {
      const std::size_t b = 4 * f;
      if (x[b] / L < x0 && x[b + 1] / L < x0) continue;
      s << "<polygon fill=\"" << diverging(0.5 + 0.5 * cp[f] / cp_range)
        << "\" stroke=\"none\" points=\"";
      for (int c = 0; c < 4; ++c) s << fmt::format("{:.1f},{:.1f} ", X(x[b + c]), Z(z[b + c]));
      s << "\"/>\n";
    }
    // Limiting streamlines over the pressure, clipped to the view.
    if (j.contains("streamlines"))
      for (const auto& line : j.at("streamlines")) {
        const auto lx = line.at("x").get<std::vector<double>>();
        const auto lz = line.at("z").get<std::vector<double>>();
        std::string points;
        for (std::size_t q = 0; q < lx.size() && q < lz.size(); ++q)
          if (lx[q] / L >= x0 && lx[q] / L <= x1)
            points += fmt::format("{:.1f},{:.1f} ", X(lx[q]), Z(lz[q]));
        if (!points.empty())
          s << "<polyline fill=\"none\" stroke=\"#222\" stroke-width=\"0.7\" points=\"" << points
            << "\"/>\n";
      }
    // Colour bar.
    for (int k = 0; k < 20; ++k)
      s << fmt::format("<rect x=\"{}\" y=\"{:.1f}\" width=\"12\" height=\"{:.1f}\" fill=\"{}\"/>\n",
                       W - mr + 24, mt + (H - mt - mb) * k / 20.0, (H - mt - mb) / 20.0 + 0.5,
                       diverging(1.0 - (k + 0.5) / 20.0));
    s << fmt::format("<text x=\"{}\" y=\"{}\">C_p +{}</text><text x=\"{}\" y=\"{}\">−{}</text>\n",
                     W - mr + 40, mt + 8, cp_range, W - mr + 40, H - mb, cp_range);
    s << "</svg>\n";
    ++drawn;
  }
  return drawn ? s.str() : "";
}

// Nominal wake u/U0 over the propeller disk seen from behind (starboard on the right), with the
// in-plane velocity as arrows; one disk per shown design.
std::string wake_svg(const StudyResults& r, const std::vector<const DesignRecord*>& ds) {
  std::ostringstream s;
  const double D = 220, R = 90;
  int drawn = 0;
  std::ostringstream body;
  for (std::size_t n = 0; n < ds.size(); ++n) {
    const json j =
        read_json_file(r.out / "designs" / design_folder_name(ds[n]->number) / "wake.json");
    if (j.is_null() || !j.contains("u")) continue;
    const auto rr = j.at("r").get<std::vector<double>>(),
               th = j.at("theta").get<std::vector<double>>(),
               u = j.at("u").get<std::vector<double>>(), v = j.at("v").get<std::vector<double>>(),
               w = j.at("w").get<std::vector<double>>();
    const double rp = j.at("radius").get<double>(), rh = j.at("hub_radius").get<double>();
    const int nr = j.at("radial").get<int>(), na = j.at("angular").get<int>();
    const double cx = drawn * D + D / 2, cy = 30 + R;
    const double dr = (rp - rh) / nr, dt = 2.0 * std::numbers::pi / na;
    // Seen from behind, looking forward (-x): +y (starboard) to the right, +z up; theta from +z
    // towards +y.
    auto P = [&](double rad, double t) {
      return std::pair{cx + R * rad / rp * std::sin(t), cy - R * rad / rp * std::cos(t)};
    };
    for (std::size_t k = 0; k < u.size(); ++k) {
      const double ra = std::max(rh, rr[k] - 0.5 * dr), rb = std::min(rp, rr[k] + 0.5 * dr);
      const double ta = th[k] - 0.5 * dt, tb = th[k] + 0.5 * dt;
      const auto [ax, ay] = P(ra, ta);
      const auto [bx, by] = P(rb, ta);
      const auto [cx2, cy2] = P(rb, tb);
      const auto [dx, dy] = P(ra, tb);
      body << fmt::format(
          "<polygon fill=\"{}\" stroke=\"none\" points=\"{:.1f},{:.1f} {:.1f},{:.1f} "
          "{:.1f},{:.1f} {:.1f},{:.1f}\"/>\n",
          sequential(u[k]), ax, ay, bx, by, cx2, cy2, dx, dy);
    }
    for (std::size_t k = 0; k < u.size(); k += 2) {
      const auto [px, py] = P(rr[k], th[k]);
      const double scale = 0.6 * R;  // arrow length per unit in-plane speed
      body << fmt::format(
          "<line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\" "
          "stroke=\"white\" stroke-width=\"0.8\"/>\n",
          px, py, px + scale * v[k], py - scale * w[k]);
    }
    body << fmt::format(
        "<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"{:.1f}\" fill=\"none\" "
        "stroke=\"#333\"/>\n",
        cx, cy, R);
    body << fmt::format(
        "<text x=\"{:.1f}\" y=\"16\" text-anchor=\"middle\">{}: 1 − w_n = {:.3f}</text>\n", cx,
        esc(ds[n]->label), j.at("mean_axial").get<double>());
    ++drawn;
  }
  if (!drawn) return "";
  const double W = std::max(2, drawn) * D + 120;
  s << fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{}\" height=\"{}\" "
      "font-family=\"sans-serif\" font-size=\"11\">\n",
      W, 2 * R + 60);
  s << body.str();
  for (int k = 0; k < 20; ++k)
    s << fmt::format("<rect x=\"{}\" y=\"{:.1f}\" width=\"12\" height=\"9.5\" fill=\"{}\"/>\n",
                     W - 90, 30 + 9.0 * k, sequential(1.0 - (k + 0.5) / 20.0));
  s << fmt::format("<text x=\"{}\" y=\"38\">u/U0 1</text><text x=\"{}\" y=\"210\">0</text>\n",
                   W - 74, W - 74);
  s << fmt::format(
      "<text x=\"10\" y=\"{}\">seen from behind (starboard right); arrows: (v, w)/U0</text>\n",
      2 * R + 52);
  s << "</svg>\n";
  return s.str();
}

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

void write_report(const StudyResults& r, const fs::path& html) {
  const auto& c = r.config;
  std::vector<int> selected;
  try {
    selected.push_back(pick_design(r));
  } catch (const StudyError&) {
  }
  // Extremes of the front in each objective are shown too (the paper's M-Opt designs span it).
  for (std::size_t k = 0; k < c.objectives.size(); ++k) {
    int best = 0;
    double v = HUGE_VAL;
    for (int n : r.pareto)
      for (const auto& d : r.designs)
        if (d.number == n && d.objectives[k] < v) v = d.objectives[k], best = n;
    if (best && std::find(selected.begin(), selected.end(), best) == selected.end())
      selected.push_back(best);
  }
  std::vector<const DesignRecord*> shown;  // parents first, then selected designs
  const DesignRecord* ref = nullptr;
  for (const auto& d : r.designs)
    if (d.parent) {
      shown.push_back(&d);
      if (d.label == c.parents[static_cast<std::size_t>(c.reference_parent)].name) ref = &d;
    }
  for (int n : selected)
    for (const auto& d : r.designs)
      if (d.number == n && !d.parent) shown.push_back(&d);

  long n_ok = 0, n_inf = 0, n_fail = 0, n_unf = 0;
  for (const auto& d : r.designs) {
    if (d.status == "unfinished")
      ++n_unf;
    else if (d.status == "failed")
      ++n_fail;
    else if (!d.feasible())
      ++n_inf;
    else
      ++n_ok;
  }
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>hullopt study " << esc(c.name)
    << "</title>\n"
    << "<style>body{font-family:sans-serif;max-width:1000px;margin:2em "
       "auto;color:#222}table{border-collapse:collapse;margin:1em 0}"
       "td,th{border:1px solid #bbb;padding:3px "
       "8px;text-align:right}th{background:#eef}td.l{text-align:left}"
       ".fail{color:#922}.inf{color:#b9770e}</style></head><body>\n";
  h << "<h1>Design study “" << esc(c.name) << "”</h1>\n";
  h << "<p>Study file <code>" << esc(c.file.string()) << "</code>; " << esc(c.optimizer.algorithm)
    << ", seed " << c.optimizer.seed
    << "; objectives (minimized): " << esc(json(c.objectives).dump()) << "; " << r.designs.size()
    << " designs: " << n_ok << " feasible, " << n_inf << " infeasible, " << n_fail << " failed"
    << (n_unf ? fmt::format(", {} unfinished", n_unf) : "")
    << "; database status: " << esc(r.meta.value("status", std::string("?"))) << ".</p>\n";
  h << "<h2>Pareto front</h2>\n" << front_svg(r, selected);
  h << "<p>Failed designs (no objective values) are listed below the tables; designs stopped at "
       "the geometric "
       "gate have constraint values only and are not plotted.</p>\n";

  // Tables IV–V of the paper: properties and propulsive factors in % of the reference parent.
  const std::vector<std::pair<std::string, std::string>> cols = {
      {"wetted_surface", "S0"}, {"displacement", "∇"}, {"RT_tow", "R_T(Tow)"}, {"1-wT", "1 − w_T"},
      {"1-t", "1 − t"},         {"DHP", "DHP"},        {"OSA", "OSA"}};
  auto value = [](const DesignRecord* d, const std::string& q) {
    if (d == nullptr || d->result.is_null() || !d->result.contains("corrected"))
      return std::nan("");
    const auto& j = d->result["corrected"];
    return j.contains(q) ? j[q].get<double>() : std::nan("");
  };
  h << "<h2>Properties and propulsive factors</h2>\n<p>In % difference to the reference parent “"
    << esc(c.parents[static_cast<std::size_t>(c.reference_parent)].name)
    << "” (paper Tables IV–V); its own values in the first row. Values after the correlation "
       "curves.</p>\n<table><tr><th>design</th><th>T</th><th>dCp</th><th>dLp</th>";
  for (const auto& [q, label] : cols) h << "<th>" << esc(label) << "</th>";
  h << "</tr>\n";
  if (ref) {
    h << "<tr><td class=\"l\">" << esc(ref->label) << " (absolute)</td><td></td><td></td><td></td>";
    for (const auto& [q, label] : cols) h << "<td>" << num(value(ref, q)) << "</td>";
    h << "</tr>\n";
  }
  for (const DesignRecord* d : shown) {
    h << fmt::format("<tr><td class=\"l\">{}</td><td>{}</td><td>{}</td><td>{}</td>", esc(d->label),
                     num(d->point.t), num(d->point.dcp), num(d->point.dlp));
    for (const auto& [q, label] : cols) {
      const double v = value(d, q), v0 = value(ref, q);
      h << "<td>"
        << (std::isfinite(v) && std::isfinite(v0) && v0 != 0
                ? fmt::format("{:+.2f} %", 100 * (v - v0) / v0)
                : "—")
        << "</td>";
    }
    h << "</tr>\n";
  }
  h << "</table>\n<p>— : not computed in this study (its stage did not run) or not "
       "available.</p>\n";

  // Body plans and Cp curves of the shown designs against the parents.
  h << "<h2>Body plans and sectional-area curves</h2>\n";
  try {
    const Parents parents = load_parents(c);
    std::vector<nurbs::HullSurface> hulls;
    std::vector<app::HullDrawing> drawings;
    hulls.reserve(shown.size());
    for (std::size_t i = 0; i < shown.size(); ++i) {
      try {
        hulls.push_back(modify_stage(parents, c.design, shown[i]->point));
      } catch (const StageFailure&) {
        continue;
      }
      app::HullDrawing dr;
      dr.hull = &hulls.back();
      dr.hydrostatics = nurbs::hydrostatics(hulls.back());
      dr.label = shown[i]->label;
      dr.colour = kColours[i % 7];
      drawings.push_back(dr);
    }
    const fs::path tmp = html.parent_path() / (html.stem().string() + ".bodyplan.svg");
    app::write_bodyplan_svg(tmp, drawings);
    std::string svg = read_file(tmp);
    fs::remove(tmp);
    if (const auto at = svg.find("<svg"); at != std::string::npos) svg = svg.substr(at);
    h << svg << "\n";
  } catch (const std::exception& e) {
    h << "<p class=\"fail\">Body plans not drawn: " << esc(e.what()) << "</p>\n";
  }

  h << "<h2>Zigzag time histories (" << esc(c.manoeuvring.test) << ")</h2>\n"
    << zigzag_svg(r, shown);
  h << "<h2>Convergence histories</h2>\n";
  const std::string conv = convergence_svg(r, shown);
  h << (conv.empty()
            ? "<p>No RANS convergence history: the towed stage did not run for these designs.</p>\n"
            : conv);
  h << "<h2>Surface pressure and wake plane (towed, double body)</h2>\n";
  const std::string pressure = pressure_svg(r, shown), wake = wake_svg(r, shown);
  if (pressure.empty() && wake.empty())
    h << "<p>Not drawn: the towed RANS stage did not run for the selected designs.</p>\n";
  h << pressure << wake;

  h << "<h2>All designs</h2>\n<table><tr><th>#</th><th>status</th><th>x</th>";
  for (const auto& o : c.objectives) h << "<th>" << esc(o) << "</th>";
  h << "<th>max g</th><th class=\"l\">reason</th></tr>\n";
  for (const auto& d : r.designs) {
    const std::string cls = d.status == "failed" ? "fail" : d.feasible() ? "" : "inf";
    h << "<tr class=\"" << cls << "\"><td>" << esc(d.label) << "</td><td>"
      << esc(d.feasible()       ? "feasible"
             : d.status == "ok" ? "infeasible"
                                : d.status)
      << "</td><td class=\"l\">" << esc(json(d.x).dump()) << "</td>";
    for (std::size_t k = 0; k < c.objectives.size(); ++k)
      h << "<td>" << (k < d.objectives.size() ? num(d.objectives[k]) : "—") << "</td>";
    double gmax = -HUGE_VAL;
    for (double g : d.constraints) gmax = std::max(gmax, g);
    h << "<td>" << (d.constraints.empty() ? "—" : num(gmax)) << "</td><td class=\"l\">"
      << esc(d.reason) << "</td></tr>\n";
  }
  h << "</table>\n<p>Generated by hullopt " << esc(r.meta.value("code_version", std::string()))
    << ".</p></body></html>\n";
  write_file_atomic(html, h.str());
}

}  // namespace hullopt::study
