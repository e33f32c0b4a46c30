#include "hullopt/grid/svg.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <string_view>
#include <system_error>

namespace hullopt::grid {
namespace {

using Vec2 = Eigen::Vector2d;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Colours of the study report's pictures (app/src/study/report.cpp, app/src/svg.cpp).
constexpr std::string_view kLineI = "#1f4e79", kLineJ = "#b03a2e", kLineK = "#7f7f7f",
                           kHull = "#111", kOuter = "#c0392b", kDisk = "#e67e22", kGuide = "#999";

std::string esc(std::string_view s) {
  std::string r;
  for (char c : s) {
    switch (c) {
      case '&':
        r += "&amp;";
        break;
      case '<':
        r += "&lt;";
        break;
      case '>':
        r += "&gt;";
        break;
      case '"':
        r += "&quot;";
        break;
      default:
        r += c;
    }
  }
  return r;
}

// A world window (u across, v up) drawn at one scale into a pixel box whose top-left corner is
// (left, top); u runs to the left when flipped (bow right in the side view).
struct Panel {
  double u0 = 0, u1 = 1, v0 = 0, v1 = 1;
  double left = 0, top = 0, scale = 1;
  bool flip_u = false;
  [[nodiscard]] Vec2 map(double u, double v) const {
    return {left + scale * (flip_u ? u1 - u : u - u0), top + scale * (v1 - v)};
  }
  [[nodiscard]] double width() const { return scale * (u1 - u0); }
  [[nodiscard]] double height() const { return scale * (v1 - v0); }
  // Whether the segment's bounding box meets the window (enough to keep every visible piece).
  [[nodiscard]] bool meets(const Vec2& a, const Vec2& b) const {
    return std::max(a.x(), b.x()) >= u0 && std::min(a.x(), b.x()) <= u1 &&
           std::max(a.y(), b.y()) >= v0 && std::min(a.y(), b.y()) <= v1;
  }
};

Panel fit(double u0, double u1, double v0, double v1, double left, double top, double max_w,
          double max_h, bool flip_u) {
  Panel p{u0, u1, v0, v1, left, top, 1.0, flip_u};
  p.scale = std::min(max_w / std::max(u1 - u0, 1e-300), max_h / std::max(v1 - v0, 1e-300));
  return p;
}

// 0, `from` ± multiples of the stride, n - 1: the lines drawn.
std::vector<int> pick(int n, int stride, int from = 0) {
  std::vector<int> v{0, n - 1};
  for (int a = from; a >= 0; a -= stride) v.push_back(a);
  for (int a = from + stride; a < n; a += stride) v.push_back(a);
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
  return v;
}

std::string stride_note(int stride) {
  return stride > 1
             ? fmt::format("; every {}{} grid line drawn (first, last and keel always)", stride,
                           stride == 2   ? "nd"
                           : stride == 3 ? "rd"
                                         : "th")
             : "";
}

// One polyline in pixels, repeated points (at the 0.1 px written) dropped; nothing when fewer
// than two points are left (a line collapsed onto a pole).
void polyline(std::ostream& o, const std::vector<Vec2>& px, std::string_view colour, double width) {
  std::string pts;
  long last_x = std::numeric_limits<long>::min(), last_y = last_x;
  int n = 0;
  for (const auto& p : px) {
    const long qx = std::lround(10.0 * p.x()), qy = std::lround(10.0 * p.y());
    if (qx == last_x && qy == last_y) continue;
    last_x = qx;
    last_y = qy;
    pts +=
        fmt::format("{:.1f},{:.1f} ", 0.1 * static_cast<double>(qx), 0.1 * static_cast<double>(qy));
    ++n;
  }
  if (n < 2) return;
  pts.pop_back();
  o << "<polyline fill=\"none\" stroke=\"" << colour << "\" stroke-width=\"" << width
    << "\" points=\"" << pts << "\"/>\n";
}

// A grid line in world (u, v), NaN where it has no point: drawn in runs; with clip, only the
// segments that meet the panel's window (the zoom: most of a line runs out to the far field).
void draw(std::ostream& o, const Panel& panel, const std::vector<Vec2>& world, bool clip,
          std::string_view colour, double width) {
  std::vector<Vec2> run;
  auto flush = [&] {
    polyline(o, run, colour, width);
    run.clear();
  };
  for (std::size_t n = 0; n + 1 < world.size(); ++n) {
    const Vec2 &a = world[n], &b = world[n + 1];
    if (!a.allFinite() || !b.allFinite() || (clip && !panel.meets(a, b))) {
      flush();
      continue;
    }
    if (run.empty()) run.push_back(panel.map(a.x(), a.y()));
    run.push_back(panel.map(b.x(), b.y()));
  }
  flush();
}

void header(std::ostream& o, double w, double h) {
  o << fmt::format(
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{0:.0f}\" height=\"{1:.0f}\" "
      "viewBox=\"0 0 {0:.0f} {1:.0f}\" font-family=\"sans-serif\" font-size=\"12\">\n"
      "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n",
      w, h);
}

void text(std::ostream& o, double x, double y, std::string_view s, std::string_view extra = "") {
  o << fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\"{}{}>{}</text>\n", x, y,
                   extra.empty() ? "" : " ", extra, esc(s));
}

void dashed(std::ostream& o, const Vec2& a, const Vec2& b, std::string_view colour) {
  o << fmt::format(
      "<line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"{}\" "
      "stroke-dasharray=\"5 3\"/>\n",
      a.x(), a.y(), b.x(), b.y(), colour);
}

}  // namespace

GridCut cut_at_x(const StructuredGrid& g, double x) {
  validate_layout(g);
  GridCut c;
  c.x = x;
  c.nj = g.nj;
  c.nk = g.nk;
  c.yz.assign(static_cast<std::size_t>(g.nj) * g.nk, Vec2(kNaN, kNaN));
  c.found.assign(c.yz.size(), 0);
  const int jk = (g.nj - 1) / 2;
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i < g.ni; ++i)
    if (const double d = std::abs(g.point(i, jk, 0).x() - x); d < best) {
      best = d;
      c.nearest_station = i;
    }
  for (int j = 0; j < g.nj; ++j) {
    int seed = std::min(c.nearest_station, g.ni - 2);
    for (int k = 0; k < g.nk; ++k) {
      // Segments by distance in i from the seed, the one below first on a tie.
      for (int d = 0; d < g.ni; ++d) {
        bool hit = false;
        for (const int s : {seed - d, seed + d}) {
          if (s < 0 || s > g.ni - 2 || (d == 0 && s != seed)) continue;
          const Eigen::Vector3d &a = g.point(s, j, k), &b = g.point(s + 1, j, k);
          if ((a.x() - x) * (b.x() - x) > 0.0) continue;
          const double t = b.x() == a.x() ? 0.0 : (x - a.x()) / (b.x() - a.x());
          const Eigen::Vector3d p = a + t * (b - a);
          c.yz[c.index(j, k)] = Vec2(p.y(), p.z());
          c.found[c.index(j, k)] = 1;
          seed = s;
          hit = true;
          break;
        }
        if (hit) break;
      }
    }
  }
  return c;
}

void write_surface_svg(std::ostream& out, const StructuredGrid& g, const PictureOptions& opt) {
  validate_layout(g);
  const int jk = (g.nj - 1) / 2, stride = std::max(1, opt.stride);
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, ymax = 0.0, zmin = 0.0, zmax = 0.0;
  for (int j = 0; j < g.nj; ++j)
    for (int i = 0; i < g.ni; ++i) {
      const auto& p = g.point(i, j, 0);
      x0 = std::min(x0, p.x());
      x1 = std::max(x1, p.x());
      ymax = std::max(ymax, std::abs(p.y()));
      zmin = std::min(zmin, p.z());
      zmax = std::max(zmax, p.z());
    }
  const double W = opt.width, margin = 30.0, w = opt.stroke;
  const Panel side = fit(x0, x1, zmin, zmax, margin, 70.0, W - 2.0 * margin, 1e9, true);
  const Panel below = fit(x0, x1, -ymax, ymax, margin, side.top + side.height() + 60.0,
                          W - 2.0 * margin, 1e9, true);
  const double H = below.top + below.height() + 58.0;

  std::ostringstream o;
  header(o, W, H);
  text(o, margin, 18, opt.title);
  text(o, margin, 36,
       fmt::format("hull surface grid (wall face k = 0, {} × {} points, i along the ship, j "
                   "girthwise); equal scales{}",
                   g.ni, g.nj, stride_note(stride)));
  text(o, margin, side.top - 8, "seen from starboard (starboard half; bow right, z up)");
  text(o, margin, below.top - 8,
       "seen from below (both halves; bow right, starboard up, port down)");

  const auto is = pick(g.ni, stride), js = pick(g.nj, stride, jk);
  std::vector<Vec2> line;
  // Side view: the starboard half; the port half is its mirror and hidden behind it.
  o << "<g id=\"side\">\n";
  for (const int j : js) {
    if (j < jk) continue;
    line.clear();
    for (int i = 0; i < g.ni; ++i) line.emplace_back(g.point(i, j, 0).x(), g.point(i, j, 0).z());
    draw(o, side, line, false, kLineI, w);
  }
  for (const int i : is) {
    line.clear();
    for (int j = jk; j < g.nj; ++j) line.emplace_back(g.point(i, j, 0).x(), g.point(i, j, 0).z());
    draw(o, side, line, false, kLineJ, w);
  }
  o << "</g>\n<g id=\"bottom\">\n";
  for (const int j : js) {
    line.clear();
    for (int i = 0; i < g.ni; ++i) line.emplace_back(g.point(i, j, 0).x(), g.point(i, j, 0).y());
    draw(o, below, line, false, kLineI, w);
  }
  for (const int i : is) {
    line.clear();
    for (int j = 0; j < g.nj; ++j) line.emplace_back(g.point(i, j, 0).x(), g.point(i, j, 0).y());
    draw(o, below, line, false, kLineJ, w);
  }
  o << "</g>\n";

  // Guides: FP and AP under the side view, the centreline below, the cut planes through both.
  for (const auto& [xm, label] : {std::pair{0.0, "FP"}, std::pair{g.lpp, "AP"}}) {
    if (xm < x0 || xm > x1) continue;
    const Vec2 a = side.map(xm, zmin);
    dashed(o, a, a + Vec2(0, 10), kGuide);
    text(o, a.x() - 8, a.y() + 22, label);
  }
  dashed(o, below.map(x1, 0.0), below.map(x0, 0.0), kGuide);
  for (const auto& m : opt.cuts) {
    const Vec2 a = side.map(m.x, zmax), b = below.map(m.x, -ymax);
    dashed(o, a - Vec2(0, 4), b + Vec2(0, 4), "#333");
    text(o, a.x() + 3, b.y() + 16, m.label);
  }
  if (opt.propeller) {
    const auto& p = *opt.propeller;
    const Vec2 a = side.map(p.x, p.z - 0.5 * p.diameter), b = side.map(p.x, p.z + 0.5 * p.diameter);
    o << fmt::format(
        "<line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"{}\" "
        "stroke-width=\"2\"/>\n",
        a.x(), a.y(), b.x(), b.y(), kDisk);
  }
  text(o, margin, H - 12,
       fmt::format("blue: i-lines (along the ship) · red: j-lines (girthwise){} · dashed: the "
                   "cut planes",
                   opt.propeller ? " · orange: propeller disk" : ""));
  o << "</svg>\n";
  out << o.str();
}

void write_cut_svg(std::ostream& out, const StructuredGrid& g, double x, const std::string& what,
                   const PictureOptions& opt) {
  const GridCut c = cut_at_x(g, x);
  const int jk = (g.nj - 1) / 2, stride = std::max(1, opt.stride);
  const double W = opt.width, margin = 30.0, w = opt.stroke, top = 76.0;
  auto at = [&](int j, int k) { return c.yz[c.index(j, k)]; };

  // Windows: the hull section (and a propeller disk in this plane), and the whole cut.
  double yw = 0.0, zw = 0.0, yo = 0.0, zo = 0.0;
  std::size_t missing = 0;
  for (int k = 0; k < g.nk; ++k)
    for (int j = 0; j < g.nj; ++j) {
      if (!c.found[c.index(j, k)]) {
        ++missing;
        continue;
      }
      const Vec2 p = at(j, k);
      yo = std::max(yo, std::abs(p.x()));
      zo = std::min(zo, p.y());
      if (k == 0) {
        yw = std::max(yw, std::abs(p.x()));
        zw = std::min(zw, p.y());
      }
    }
  const bool disk = opt.propeller && std::abs(opt.propeller->x - x) <= 0.01 * g.lpp;
  if (disk) {
    const double r = 0.5 * opt.propeller->diameter;
    yw = std::max(yw, r);
    zw = std::min(zw, opt.propeller->z - r);
  }
  const double m = 0.35 * std::max({yw, -zw, 1e-9});
  const double zu0 = zw - m, yu = yw + m;
  const double zoom_top = 0.04 * (-zu0), over_top = 0.03 * std::max(-zo, 1e-9);
  const Panel zoom = fit(-yu, yu, zu0, zoom_top, margin, top, 0.6 * W - 1.5 * margin, 460.0, false);
  const double over_left = zoom.left + zoom.width() + margin + 10.0;
  const Panel over = fit(-1.02 * std::max(yo, 1e-9), 1.02 * std::max(yo, 1e-9), 1.02 * zo, over_top,
                         over_left, top, W - over_left - margin, 460.0, false);
  const double H = top + std::max(zoom.height(), over.height()) + 62.0;

  std::ostringstream o;
  header(o, W, H);
  text(o, margin, 18, opt.title);
  text(o, margin, 36,
       fmt::format("volume grid cut at {}: plane x = {:.4f} m (x/Lpp {:.4f})", what, x, x / g.lpp));
  text(o, margin, 52,
       fmt::format("every i-line interpolated where it crosses the plane (nearest station i = "
                   "{}); seen from behind (starboard right, z up); equal scales{}{}",
                   c.nearest_station, stride_note(stride),
                   missing ? fmt::format("; {} of {} points not cut", missing, c.yz.size()) : ""));
  text(o, zoom.left, top - 8, fmt::format("hull region: |y| ≤ {:.3f} m, z ≥ {:.3f} m", yu, zu0));
  text(o, over.left, top - 8,
       fmt::format("whole cut to the outer boundary: |y| ≤ {:.2f} m, z ≥ {:.2f} m", yo, zo));

  const auto js = pick(g.nj, stride, jk), ks = pick(g.nk, stride);
  std::vector<Vec2> line;
  auto panel = [&](const Panel& p, bool clip, std::string_view id) {
    o << "<g id=\"" << id << "\"";
    if (clip) o << " clip-path=\"url(#clip-" << id << ")\"";
    o << ">\n";
    for (const int k : ks) {  // j-lines (around the hull), the wall and outer boundary last
      if (k == 0 || k == g.nk - 1) continue;
      line.clear();
      for (int j = 0; j < g.nj; ++j) line.push_back(at(j, k));
      draw(o, p, line, clip, kLineI, w);
    }
    for (const int j : js) {  // k-lines (off the wall)
      line.clear();
      for (int k = 0; k < g.nk; ++k) line.push_back(at(j, k));
      draw(o, p, line, clip, kLineK, w);
    }
    for (const int k : {g.nk - 1, 0}) {
      line.clear();
      for (int j = 0; j < g.nj; ++j) line.push_back(at(j, k));
      draw(o, p, line, clip, k == 0 ? kHull : kOuter, 1.2);
    }
    o << "</g>\n";
  };
  o << fmt::format(
      "<defs><clipPath id=\"clip-zoom\"><rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" "
      "height=\"{:.1f}\"/></clipPath></defs>\n",
      zoom.left, zoom.top, zoom.width(), zoom.height());
  panel(zoom, true, "zoom");
  panel(over, false, "overview");
  for (const Panel* p : {&zoom, &over})
    o << fmt::format(
        "<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" fill=\"none\" "
        "stroke=\"{}\"/>\n",
        p->left, p->top, p->width(), p->height(), kGuide);
  // The zoom window within the overview, the waterplane and centreplane in the zoom.
  const Vec2 a = over.map(-yu, zoom_top), b = over.map(yu, zu0);
  o << fmt::format(
      "<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" fill=\"none\" "
      "stroke=\"#333\" stroke-dasharray=\"3 2\"/>\n",
      a.x(), a.y(), std::max(b.x() - a.x(), 1.0), std::max(b.y() - a.y(), 1.0));
  dashed(o, zoom.map(-yu, 0.0), zoom.map(yu, 0.0), kGuide);
  dashed(o, zoom.map(0.0, zoom_top), zoom.map(0.0, zu0), kGuide);
  text(o, zoom.left + zoom.width() - 60, zoom.map(0, 0).y() - 4, "z = 0", "fill=\"#999\"");
  if (disk) {
    const auto& p = *opt.propeller;
    const Vec2 ctr = zoom.map(0.0, p.z);
    for (const double d : {p.diameter, p.hub})
      if (d > 0)
        o << fmt::format(
            "<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"{:.1f}\" fill=\"none\" stroke=\"{}\" "
            "stroke-width=\"1.2\"/>\n",
            ctr.x(), ctr.y(), 0.5 * d * zoom.scale, kDisk);
  }
  text(o, margin, H - 28,
       fmt::format("blue: j-lines (k const) · grey: k-lines (j const) · black: hull (k = 0) · "
                   "red: outer boundary (k = {}){}",
                   g.nk - 1, disk ? " · orange: propeller disk and hub" : ""));
  text(o, margin, H - 12,
       "the outer boundary lies outside the hull-region view (left); in the whole cut (right) the "
       "dashed box is that view");
  o << "</svg>\n";
  out << o.str();
}

std::vector<std::filesystem::path> write_grid_pictures(const StructuredGrid& grid,
                                                       const std::filesystem::path& folder,
                                                       double propeller_x,
                                                       const PictureOptions& options,
                                                       const std::string& propeller_what) {
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  if (ec) throw GridError(folder.string() + ": cannot create the picture folder: " + ec.message());
  PictureOptions opt = options;
  const double mid = 0.5 * grid.lpp;
  opt.cuts = {{mid, "midship"}, {propeller_x, "propeller plane"}};
  std::vector<std::filesystem::path> files;
  auto put = [&](const std::string& name, auto&& write) {
    const auto file = folder / name, tmp = folder / (name + ".tmp");
    {
      std::ofstream f(tmp);
      if (!f) throw GridError(tmp.string() + ": cannot open for writing");
      write(f);
      if (!f) throw GridError(tmp.string() + ": write failed (disk full?)");
    }
    std::filesystem::rename(tmp, file, ec);
    if (ec) throw GridError(file.string() + ": cannot rename the picture: " + ec.message());
    files.push_back(file);
  };
  put("surface.svg", [&](std::ostream& f) { write_surface_svg(f, grid, opt); });
  put("cut_midship.svg", [&](std::ostream& f) { write_cut_svg(f, grid, mid, "midship", opt); });
  put("cut_propeller.svg",
      [&](std::ostream& f) { write_cut_svg(f, grid, propeller_x, propeller_what, opt); });
  return files;
}

}  // namespace hullopt::grid
