// Helpers for the IGES tests: trimmed random patches, a minimal reader of an IGES file's D and P
// sections (independent of OCCT and of hullopt::iges), and OCCT as the reading oracle.
#pragma once

#include <gtest/gtest.h>

#include <BRep_Tool.hxx>
#include <Geom_BSplineSurface.hxx>
#include <IGESControl_Controller.hxx>
#include <IGESControl_Reader.hxx>
#include <Interface_Static.hxx>
#include <Message.hxx>
#include <Message_Messenger.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>
#include <UnitsMethods.hxx>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "hullopt/iges/iges.hpp"
#include "hullopt/nurbs/evaluate.hpp"
#include "hullopt/nurbs/trim.hpp"
#include "random_nurbs.hpp"

namespace hullopt::testing {

inline std::filesystem::path temp_dir_path() {
  return std::filesystem::temp_directory_path() / ("hullopt_iges_" + std::to_string(::getpid()));
}

inline std::filesystem::path temp_dir() {
  const auto dir = temp_dir_path();
  std::filesystem::create_directories(dir);
  return dir;
}

// Removes this process's scratch folder when the test program ends.
struct TempDirCleanup : ::testing::Environment {
  void TearDown() override {
    std::error_code ec;
    std::filesystem::remove_all(temp_dir_path(), ec);
  }
};
inline const bool kTempDirCleanup = [] {
  ::testing::AddGlobalTestEnvironment(new TempDirCleanup);
  return true;
}();

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline void spit(const std::filesystem::path& p, const std::string& bytes) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out << bytes;
}

// A cubic polynomial segment from a to b with a sideways wiggle (2-D, z = 0).
inline nurbs::Curve wiggly_segment(const nurbs::Point2& a, const nurbs::Point2& b, double wiggle) {
  nurbs::Curve c;
  c.degree = 3;
  c.knots = {0, 0, 0, 0, 0.4, 1, 1, 1, 1};
  const nurbs::Point2 d = b - a;
  const nurbs::Point2 n(-d.y(), d.x());
  for (double t : {0.0, 0.25, 0.5, 0.75, 1.0}) {
    const double bump = (t == 0.0 || t == 1.0) ? 0.0 : wiggle * std::sin(3.0 * t);
    const nurbs::Point2 p = a + t * d + bump * n;
    c.poles.emplace_back(p.x(), p.y(), 0.0);
  }
  return c;
}

// A circle in (u, v) as four rational quadratic arcs; clockwise when `clockwise`.
inline nurbs::TrimLoop circle_loop(const nurbs::Point2& centre, double r, bool clockwise) {
  nurbs::TrimLoop loop;
  loop.outer = false;
  const double w = std::sqrt(0.5);
  for (int q = 0; q < 4; ++q) {
    const double a0 = (clockwise ? -1 : 1) * q * M_PI / 2;
    const double a1 = (clockwise ? -1 : 1) * (q + 1) * M_PI / 2;
    const double am = 0.5 * (a0 + a1);
    nurbs::Curve c;
    c.degree = 2;
    c.knots = {0, 0, 0, 1, 1, 1};
    c.poles.emplace_back(centre.x() + r * std::cos(a0), centre.y() + r * std::sin(a0), 0.0);
    c.poles.emplace_back(centre.x() + r / w * std::cos(am), centre.y() + r / w * std::sin(am), 0.0);
    c.poles.emplace_back(centre.x() + r * std::cos(a1), centre.y() + r * std::sin(a1), 0.0);
    c.weights = {1.0, w, 1.0};
    loop.segments.push_back(c);
  }
  return loop;
}

// A random surface with an outer loop of four wiggly cubics inside its parameter rectangle and,
// when `hole`, a circular hole in the middle.
inline nurbs::Patch trimmed_patch(std::mt19937& rng, bool hole) {
  nurbs::Patch patch;
  patch.surface = random_surface(rng);
  const nurbs::Surface& s = patch.surface;
  const double du = s.u_max() - s.u_min(), dv = s.v_max() - s.v_min();
  const nurbs::Point2 c00(s.u_min() + 0.1 * du, s.v_min() + 0.1 * dv);
  const nurbs::Point2 c10(s.u_max() - 0.1 * du, s.v_min() + 0.1 * dv);
  const nurbs::Point2 c11(s.u_max() - 0.1 * du, s.v_max() - 0.1 * dv);
  const nurbs::Point2 c01(s.u_min() + 0.1 * du, s.v_max() - 0.1 * dv);
  nurbs::TrimLoop outer;
  outer.outer = true;
  outer.segments = {wiggly_segment(c00, c10, 0.05), wiggly_segment(c10, c11, 0.05),
                    wiggly_segment(c11, c01, 0.05), wiggly_segment(c01, c00, 0.05)};
  patch.loops.push_back(outer);
  if (hole) {
    const nurbs::Point2 mid(s.u_min() + 0.5 * du, s.v_min() + 0.5 * dv);
    patch.loops.push_back(circle_loop(mid, 0.15 * std::min(du, dv), true));
  }
  return patch;
}

inline iges::WriteOptions in_unit(iges::Unit unit) {
  iges::WriteOptions options;
  options.unit = unit;
  return options;
}

// Signed area of a loop in (u, v), from samples of its segments: > 0 counter-clockwise.
inline double loop_area(const nurbs::TrimLoop& loop) {
  double a = 0.0;
  std::vector<nurbs::Point3> pts;
  for (const nurbs::Curve& c : loop.segments) {
    for (int k = 0; k < 32; ++k) {
      pts.push_back(nurbs::point(c, c.first_param() + (c.last_param() - c.first_param()) * k / 32));
    }
  }
  for (size_t i = 0; i < pts.size(); ++i) {
    const nurbs::Point3& p = pts[i];
    const nurbs::Point3& q = pts[(i + 1) % pts.size()];
    a += p.x() * q.y() - q.x() * p.y();
  }
  return 0.5 * a;
}

// --- A minimal IGES reader for checking what is in a file -------------------------------------

struct RawEntity {
  int de = 0;
  int type = 0;
  int form = 0;
  std::vector<std::string> params;  // free-format parameters, ',' and ';' delimiters assumed
};

inline std::vector<RawEntity> raw_entities(const std::string& bytes) {
  std::vector<std::string> d, p;
  std::istringstream in(bytes);
  std::string line;
  while (std::getline(in, line)) {
    if (line.size() < 73) continue;
    if (line[72] == 'D') d.push_back(line);
    if (line[72] == 'P') p.push_back(line);
  }
  std::vector<RawEntity> out;
  for (size_t k = 0; k + 1 < d.size(); k += 2) {
    RawEntity e;
    e.de = static_cast<int>(k + 1);
    e.type = std::stoi(d[k].substr(0, 8));
    e.form = std::stoi(d[k + 1].substr(32, 8));
    const int start = std::stoi(d[k].substr(8, 8));
    const int count = std::stoi(d[k + 1].substr(24, 8));
    std::string text;
    for (int i = 0; i < count; ++i) text += p[static_cast<size_t>(start - 1 + i)].substr(0, 64);
    std::string cur;
    for (char c : text.substr(0, text.find(';'))) {
      if (c == ',') {
        e.params.push_back(cur);
        cur.clear();
      } else if (c != ' ') {
        cur.push_back(c);
      }
    }
    e.params.push_back(cur);
    out.push_back(e);
  }
  return out;
}

inline double raw_real(std::string s) {
  for (char& c : s) {
    if (c == 'D') c = 'E';
  }
  return std::stod(s);
}

inline std::map<int, int> type_counts(const std::vector<RawEntity>& entities) {
  std::map<int, int> out;
  for (const RawEntity& e : entities) ++out[e.type];
  return out;
}

// --- OCCT as the oracle -------------------------------------------------------------------------

// OCCT's state is global; the oracle sets what it relies on each time. `cascade` is the unit
// OCCT should return lengths in ("M" or "MM").
inline void occt_units(const char* cascade) {
  static bool once = [] {
    IGESControl_Controller::Init();
    Message::DefaultMessenger()->ChangePrinters().Clear();
    return true;
  }();
  (void)once;
  Interface_Static::SetCVal("xstep.cascade.unit", cascade);
  UnitsMethods::SetCasCadeLengthUnit(std::string(cascade) == "M"
                                         ? UnitsMethods_LengthUnit_Meter
                                         : UnitsMethods_LengthUnit_Millimeter);
  Interface_Static::SetIVal("read.iges.bspline.continuity", 0);
}

inline std::vector<Handle(Geom_BSplineSurface)> occt_read_surfaces(const std::filesystem::path& f,
                                                                   const char* cascade) {
  occt_units(cascade);
  IGESControl_Reader reader;
  std::vector<Handle(Geom_BSplineSurface)> out;
  if (reader.ReadFile(f.string().c_str()) != IFSelect_RetDone) return out;
  reader.TransferRoots();
  for (int s = 1; s <= reader.NbShapes(); ++s) {
    for (TopExp_Explorer e(reader.Shape(s), TopAbs_FACE); e.More(); e.Next()) {
      out.push_back(
          Handle(Geom_BSplineSurface)::DownCast(BRep_Tool::Surface(TopoDS::Face(e.Current()))));
    }
  }
  return out;
}

}  // namespace hullopt::testing
