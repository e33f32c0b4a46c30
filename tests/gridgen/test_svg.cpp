// Grid pictures (gridgen/src/svg.cpp): the plane cut of a synthetic O-O grid, and the SVG of its
// wall face and cuts: well-formed XML, the expected polylines per panel, equal scales and the
// orientation of the views (bow right, starboard up from below, starboard right from behind).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "hullopt/grid/svg.hpp"

namespace hg = hullopt::grid;

namespace {

// Nested half spheroids around x in [0, L]: i from the bow pole (x = L/2 - A_k) to the stern
// pole, j from the port waterline (z = 0, y < 0) over the keel to the starboard waterline, k
// outward (semi-axes A_k = L/2 + k d, R_k = R + k d). The poles are polar lines as in the
// generator's grids.
hg::StructuredGrid spheroids(int ni, int nj, int nk, double L = 4.0, double R = 0.4,
                             double d = 0.5) {
  hg::StructuredGrid g;
  g.ni = ni;
  g.nj = nj;
  g.nk = nk;
  g.lpp = L;
  g.points.resize(static_cast<std::size_t>(ni) * nj * nk);
  for (int k = 0; k < nk; ++k)
    for (int j = 0; j < nj; ++j)
      for (int i = 0; i < ni; ++i) {
        const double phi = std::numbers::pi * i / (ni - 1);
        const double th = std::numbers::pi * (static_cast<double>(j) / (nj - 1) - 0.5);
        const double a = 0.5 * L + k * d, r = (R + k * d) * std::sin(phi);
        g.point(i, j, k) = {0.5 * L - a * std::cos(phi), r * std::sin(th), -r * std::cos(th)};
        if (i == 0 || i == ni - 1) g.point(i, j, k).y() = g.point(i, j, k).z() = 0.0;
        if (j == 0 || j == nj - 1) g.point(i, j, k).z() = 0.0;
      }
  for (int s = 0; s < 6; ++s) g.fill_tags(static_cast<hg::Side>(s), hg::Boundary::Interior);
  return g;
}

// A small well-formedness check: one XML declaration first, balanced and properly nested tags,
// attribute values quoted, no bare '<' or '&' in text.
::testing::AssertionResult well_formed(const std::string& s) {
  if (s.rfind("<?xml", 0) != 0) return ::testing::AssertionFailure() << "no XML declaration";
  std::vector<std::string> open;
  std::size_t p = s.find("?>") + 2;
  int roots = 0;
  while (p < s.size()) {
    const std::size_t lt = s.find('<', p);
    const std::string txt = s.substr(p, lt == std::string::npos ? std::string::npos : lt - p);
    for (std::size_t a = txt.find('&'); a != std::string::npos; a = txt.find('&', a + 1)) {
      const std::size_t semi = txt.find(';', a);
      const std::string ent = txt.substr(a, semi == std::string::npos ? 0 : semi - a + 1);
      if (ent != "&amp;" && ent != "&lt;" && ent != "&gt;" && ent != "&quot;")
        return ::testing::AssertionFailure() << "bare & in text: " << txt;
    }
    if (lt == std::string::npos) break;
    const std::size_t gt = s.find('>', lt);
    if (gt == std::string::npos) return ::testing::AssertionFailure() << "unclosed tag";
    const std::string tag = s.substr(lt + 1, gt - lt - 1);
    if (tag.find('<') != std::string::npos)
      return ::testing::AssertionFailure() << "'<' inside a tag: " << tag;
    if (std::count(tag.begin(), tag.end(), '"') % 2 != 0)
      return ::testing::AssertionFailure() << "unbalanced quotes: " << tag;
    if (tag.front() == '/') {
      if (open.empty() || open.back() != tag.substr(1))
        return ::testing::AssertionFailure()
               << "</" << tag.substr(1) << "> closes " << (open.empty() ? "nothing" : open.back());
      open.pop_back();
    } else {
      const std::string name = tag.substr(0, tag.find_first_of(" \n/"));
      if (open.empty() && ++roots > 1) return ::testing::AssertionFailure() << "two roots";
      if (tag.back() != '/') open.push_back(name);
    }
    p = gt + 1;
  }
  if (!open.empty()) return ::testing::AssertionFailure() << "<" << open.back() << "> not closed";
  if (s.substr(s.size() - 7) != "</svg>\n") return ::testing::AssertionFailure() << "no </svg>";
  return ::testing::AssertionSuccess();
}

using Points = std::vector<std::pair<double, double>>;

// The polylines inside <g id="ID" ...> ... </g>, as pixel points.
std::vector<Points> polylines(const std::string& svg, const std::string& id) {
  const std::size_t b = svg.find("<g id=\"" + id + "\"");
  EXPECT_NE(b, std::string::npos) << id;
  const std::size_t e = svg.find("</g>", b);
  std::vector<Points> lines;
  for (std::size_t p = svg.find("<polyline", b); p < e; p = svg.find("<polyline", p + 1)) {
    const std::size_t q = svg.find("points=\"", p) + 8;
    std::istringstream in(svg.substr(q, svg.find('"', q) - q));
    Points pts;
    double x = 0, y = 0;
    char comma = 0;
    while (in >> x >> comma >> y) pts.emplace_back(x, y);
    lines.push_back(pts);
  }
  return lines;
}

struct Box {
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  void add(double x, double y) {
    x0 = std::min(x0, x);
    x1 = std::max(x1, x);
    y0 = std::min(y0, y);
    y1 = std::max(y1, y);
  }
};
Box box(const std::vector<Points>& lines) {
  Box b;
  for (const auto& l : lines)
    for (const auto& [x, y] : l) b.add(x, y);
  return b;
}

double attribute(const std::string& svg, const std::string& name) {
  const std::size_t p = svg.find(" " + name + "=\"") + name.size() + 3;
  return std::stod(svg.substr(p));
}

}  // namespace

TEST(GridPicture, CutAtAStationIsThatStationAndBetweenStationsIsInterpolatedAlongI) {
  const auto g = spheroids(21, 13, 6);
  const hg::GridCut mid = hg::cut_at_x(g, 0.5 * g.lpp);
  EXPECT_EQ(mid.nearest_station, 10);
  for (int k = 0; k < g.nk; ++k)
    for (int j = 0; j < g.nj; ++j) {
      ASSERT_TRUE(mid.found[mid.index(j, k)]) << j << ' ' << k;
      EXPECT_NEAR(mid.yz[mid.index(j, k)].x(), g.point(10, j, k).y(), 1e-12);
      EXPECT_NEAR(mid.yz[mid.index(j, k)].y(), g.point(10, j, k).z(), 1e-12);
    }
  // Between stations: the crossing of each i-line (x increases along i here), found by hand.
  const double x = 0.83 * g.lpp;
  const hg::GridCut c = hg::cut_at_x(g, x);
  for (int k = 0; k < g.nk; ++k)
    for (int j = 0; j < g.nj; ++j) {
      int i = 0;
      while (g.point(i + 1, j, k).x() < x) ++i;
      const auto &a = g.point(i, j, k), &b = g.point(i + 1, j, k);
      const double t = (x - a.x()) / (b.x() - a.x());
      ASSERT_TRUE(c.found[c.index(j, k)]);
      EXPECT_NEAR(c.yz[c.index(j, k)].x(), a.y() + t * (b.y() - a.y()), 1e-12);
      EXPECT_NEAR(c.yz[c.index(j, k)].y(), a.z() + t * (b.z() - a.z()), 1e-12);
    }
  // A plane beyond the outer poles cuts nothing.
  const hg::GridCut none = hg::cut_at_x(g, 40.0);
  EXPECT_EQ(std::count(none.found.begin(), none.found.end(), 1), 0);
}

TEST(GridPicture, SurfaceSvgHasTheGridLinesAtOneScaleBowRightStarboardUp) {
  const int ni = 21, nj = 13, nk = 6, jk = 6;
  const auto g = spheroids(ni, nj, nk);
  hg::PictureOptions opt;
  opt.title = "synthetic <spheroids> & \"quotes\"";
  std::ostringstream out;
  hg::write_surface_svg(out, g, opt);
  const std::string svg = out.str();
  ASSERT_TRUE(well_formed(svg));
  EXPECT_NE(svg.find("synthetic &lt;spheroids&gt; &amp; &quot;quotes&quot;"), std::string::npos);

  // Side: the starboard i-lines (keel .. waterline) and the j-lines of every station off the
  // poles (those collapse to a point). Below: every i-line and the same j-lines.
  const auto side = polylines(svg, "side"), below = polylines(svg, "bottom");
  EXPECT_EQ(side.size(), static_cast<std::size_t>((nj - jk) + (ni - 2)));
  EXPECT_EQ(below.size(), static_cast<std::size_t>(nj + (ni - 2)));

  const double W = attribute(svg, "width"), H = attribute(svg, "height");
  EXPECT_NE(svg.find("viewBox=\"0 0 " + std::to_string(static_cast<int>(W)) + " " +
                     std::to_string(static_cast<int>(H)) + "\""),
            std::string::npos);
  const Box s = box(side), b = box(below);
  for (const Box& q : {s, b}) {
    EXPECT_GE(q.x0, 0.0);
    EXPECT_LE(q.x1, W);
    EXPECT_GE(q.y0, 0.0);
    EXPECT_LE(q.y1, H);
  }
  // Equal scales: the wall spans x in [0, L], z in [-R, 0], y in [-R, R] (R = 0.4, L = 4).
  const double sx = (s.x1 - s.x0) / 4.0;
  EXPECT_NEAR((s.y1 - s.y0) / 0.4, sx, 0.5);
  EXPECT_NEAR((b.y1 - b.y0) / 0.8, sx, 0.5);
  EXPECT_NEAR((b.x1 - b.x0) / 4.0, sx, 1e-9 + 0.05);
  EXPECT_LT(s.y1, b.y0);  // side view above the view from below

  // The keel line (the first side i-line, j = keel): bow pole at the right end on the waterline,
  // midship keel at the middle and lowest, stern pole at the left end.
  const Points& keel = side.front();
  ASSERT_EQ(keel.size(), static_cast<std::size_t>(ni));
  EXPECT_NEAR(keel.front().first, s.x1, 0.051);
  EXPECT_NEAR(keel.front().second, s.y0, 0.051);
  EXPECT_NEAR(keel.back().first, s.x0, 0.051);
  EXPECT_NEAR(keel[10].first, 0.5 * (s.x0 + s.x1), 0.051);
  EXPECT_NEAR(keel[10].second, s.y1, 0.051);
  // From below, starboard up: the starboard waterline (j = nj - 1) at midship is the top.
  const Points& stbd = below[nj - 1];
  EXPECT_NEAR(stbd[10].second, b.y0, 0.051);
  EXPECT_NEAR(below.front()[10].second, b.y1, 0.051);  // port waterline at the bottom

  // Every second line: i 0, 2, ..., 20 (poles left out: 9 j-lines), j 0, 2, ... 12.
  opt.stride = 2;
  std::ostringstream thin;
  hg::write_surface_svg(thin, g, opt);
  EXPECT_EQ(polylines(thin.str(), "bottom").size(), 7u + 9u);
  EXPECT_EQ(polylines(thin.str(), "side").size(), 4u + 9u);
  EXPECT_NE(thin.str().find("every 2nd grid line drawn"), std::string::npos);
}

TEST(GridPicture, CutSvgOverviewHasEveryLineAtOneScaleStarboardRight) {
  const int ni = 21, nj = 13, nk = 6;
  const auto g = spheroids(ni, nj, nk);
  hg::PictureOptions opt;
  opt.title = "synthetic";
  opt.propeller = hg::PropellerDisk{2.0, -0.2, 0.2, 0.04};
  std::ostringstream out;
  hg::write_cut_svg(out, g, 2.0, "midship", opt);
  const std::string svg = out.str();
  ASSERT_TRUE(well_formed(svg));
  // Overview: nk - 2 j-lines, nj k-lines, the outer boundary and the hull.
  const auto over = polylines(svg, "overview");
  ASSERT_EQ(over.size(), static_cast<std::size_t>((nk - 2) + nj + 2));
  // Outer boundary (k = 5): R_5 = 2.9 m in y both sides, 2.9 m deep; drawn before the hull.
  const Points& outer = over[over.size() - 2];
  ASSERT_EQ(outer.size(), static_cast<std::size_t>(nj));
  const Box o = box({outer});
  EXPECT_NEAR((o.x1 - o.x0) / 5.8, (o.y1 - o.y0) / 2.9, 0.5);     // equal scales
  EXPECT_LT(outer.front().first, outer.back().first);             // port (j = 0) left
  EXPECT_NEAR(outer.front().second, outer.back().second, 0.051);  // both waterline ends at z = 0
  EXPECT_NEAR(outer[6].second, o.y1, 0.051);                      // keel lowest
  // The zoom holds the hull section (R = 0.4), clipped, and the propeller disk circles.
  const auto zoom = polylines(svg, "zoom");
  EXPECT_FALSE(zoom.empty());
  const Box z = box({zoom.back()});  // the hull, drawn last
  EXPECT_NEAR((z.x1 - z.x0) / 0.8, (z.y1 - z.y0) / 0.4, 0.5);
  EXPECT_GT((z.x1 - z.x0) / 0.8, 5.0 * (o.x1 - o.x0) / 5.8);  // zoomed in
  std::size_t circles = 0;
  for (std::size_t p = svg.find("<circle"); p != std::string::npos; p = svg.find("<circle", p + 1))
    ++circles;
  EXPECT_EQ(circles, 2u);  // disk and hub
  // A disk far from the plane is not drawn in it.
  std::ostringstream far;
  hg::write_cut_svg(far, g, 1.0, "x = 1 m", opt);
  EXPECT_EQ(far.str().find("<circle"), std::string::npos);
}

TEST(GridPicture, WritesTheThreeFilesAndNoTemporaryOnes) {
  const auto g = spheroids(21, 13, 6);
  const auto dir = std::filesystem::temp_directory_path() / "hullopt_test_grid_pictures";
  std::filesystem::remove_all(dir);
  const auto files = hg::write_grid_pictures(g, dir, 3.9, hg::PictureOptions{});
  ASSERT_EQ(files.size(), 3u);
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    ++n;
    EXPECT_EQ(e.path().extension(), ".svg");
    std::ifstream in(e.path());
    const std::string s((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_TRUE(well_formed(s)) << e.path();
  }
  EXPECT_EQ(n, 3);
  std::filesystem::remove_all(dir);
}
