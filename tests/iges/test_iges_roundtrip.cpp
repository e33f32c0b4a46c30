// Round trips through IGES with OCCT as the oracle: what we write OCCT reads back identically
// (metres and millimetres), what OCCT writes we read back identically; trims survive.
#include <gtest/gtest.h>

#include <BRepBuilderAPI_MakeEdge.hxx>
#include <BRepBuilderAPI_MakeFace.hxx>
#include <BRepBuilderAPI_MakeWire.hxx>
#include <BRepLib.hxx>
#include <GCE2d_MakeCircle.hxx>
#include <Geom2d_Circle.hxx>
#include <IGESControl_Writer.hxx>
#include <TColStd_Array1OfInteger.hxx>
#include <TColStd_Array1OfReal.hxx>
#include <TColStd_Array2OfReal.hxx>
#include <TColgp_Array2OfPnt.hxx>
#include <TopoDS_Face.hxx>
#include <TopoDS_Wire.hxx>
#include <gp_Circ2d.hxx>
#include <gp_Cylinder.hxx>
#include <gp_Pln.hxx>

#include "hullopt/iges/iges.hpp"
#include "hullopt/nurbs/evaluate.hpp"
#include "hullopt/nurbs/project.hpp"
#include "iges_test_support.hpp"

namespace {

namespace iges = hullopt::iges;
namespace nurbs = hullopt::nurbs;
namespace ht = hullopt::testing;

double rel(double a, double b) {
  return std::abs(a - b) / std::max(1.0, std::abs(b));
}

// Our surface (lengths times `scale`) against OCCT's, pole by pole, knot by knot.
void expect_same(const nurbs::Surface& s, const Handle(Geom_BSplineSurface) & o, double scale,
                 const std::string& what) {
  ASSERT_FALSE(o.IsNull()) << what;
  ASSERT_EQ(o->UDegree(), s.degree_u) << what;
  ASSERT_EQ(o->VDegree(), s.degree_v) << what;
  ASSERT_EQ(o->NbUPoles(), s.count_u) << what;
  ASSERT_EQ(o->NbVPoles(), s.count_v) << what;
  TColStd_Array1OfReal ku(1, o->NbUPoles() + o->UDegree() + 1);
  TColStd_Array1OfReal kv(1, o->NbVPoles() + o->VDegree() + 1);
  o->UKnotSequence(ku);
  o->VKnotSequence(kv);
  for (int i = 0; i < ku.Length(); ++i)
    ASSERT_LE(rel(ku(i + 1), s.knots_u[size_t(i)]), 1e-12) << what;
  for (int i = 0; i < kv.Length(); ++i)
    ASSERT_LE(rel(kv(i + 1), s.knots_v[size_t(i)]), 1e-12) << what;
  for (int i = 0; i < s.count_u; ++i) {
    for (int j = 0; j < s.count_v; ++j) {
      const gp_Pnt& p = o->Pole(i + 1, j + 1);
      const nurbs::Point3 q = scale * s.pole(i, j);
      const double tol = 1e-12 * std::max(1.0, q.norm());
      ASSERT_LE((nurbs::Point3(p.X(), p.Y(), p.Z()) - q).norm(), tol)
          << what << " pole " << i << "," << j;
      ASSERT_LE(rel(o->Weight(i + 1, j + 1), s.weight(i, j)), 1e-12) << what;
    }
  }
}

void expect_same(const nurbs::Surface& a, const nurbs::Surface& b, const std::string& what) {
  ASSERT_EQ(a.degree_u, b.degree_u) << what;
  ASSERT_EQ(a.degree_v, b.degree_v) << what;
  ASSERT_EQ(a.count_u, b.count_u) << what;
  ASSERT_EQ(a.count_v, b.count_v) << what;
  ASSERT_EQ(a.knots_u.size(), b.knots_u.size()) << what;
  ASSERT_EQ(a.knots_v.size(), b.knots_v.size()) << what;
  ASSERT_EQ(a.rational(), b.rational()) << what;
  for (size_t i = 0; i < a.knots_u.size(); ++i)
    ASSERT_LE(rel(a.knots_u[i], b.knots_u[i]), 1e-12) << what;
  for (size_t i = 0; i < a.knots_v.size(); ++i)
    ASSERT_LE(rel(a.knots_v[i], b.knots_v[i]), 1e-12) << what;
  for (size_t i = 0; i < a.poles.size(); ++i) {
    ASSERT_LE((a.poles[i] - b.poles[i]).norm(), 1e-12 * std::max(1.0, b.poles[i].norm())) << what;
  }
  for (size_t i = 0; i < a.weights.size(); ++i)
    ASSERT_LE(rel(a.weights[i], b.weights[i]), 1e-12) << what;
}

// Every segment of each loop ends where the next begins (a connected closed chain).
void expect_closed_chains(const nurbs::Patch& p, double tol, const std::string& what) {
  for (const nurbs::TrimLoop& loop : p.loops) {
    ASSERT_FALSE(loop.segments.empty()) << what;
    for (size_t k = 0; k < loop.segments.size(); ++k) {
      const nurbs::Curve& a = loop.segments[k];
      const nurbs::Curve& b = loop.segments[(k + 1) % loop.segments.size()];
      const nurbs::Point3 end = nurbs::point(a, a.last_param());
      const nurbs::Point3 start = nurbs::point(b, b.first_param());
      EXPECT_LT((end - start).norm(), tol) << what << " segment " << k;
    }
  }
}

// Samples of every original loop lie on some read-back loop of the same kind.
void expect_same_trims(const nurbs::Patch& original, const nurbs::Patch& back,
                       const std::string& what) {
  ASSERT_EQ(back.loops.size(), original.loops.size()) << what;
  int outers = 0;
  for (const auto& l : back.loops) outers += l.outer ? 1 : 0;
  EXPECT_EQ(outers, 1) << what;
  for (const nurbs::TrimLoop& loop : original.loops) {
    for (const nurbs::Curve& c : loop.segments) {
      for (int k = 0; k <= 8; ++k) {
        const double t = c.first_param() + (c.last_param() - c.first_param()) * k / 8.0;
        const nurbs::Point3 p = nurbs::point(c, t);
        double best = 1e300;
        bool outer_match = false;
        for (const nurbs::TrimLoop& l : back.loops) {
          for (const nurbs::Curve& s : l.segments) {
            const double d = nurbs::project(s, p).distance;
            if (d < best) {
              best = d;
              outer_match = l.outer == loop.outer;
            }
          }
        }
        EXPECT_LT(best, 1e-9) << what;
        EXPECT_TRUE(outer_match) << what;
      }
    }
  }
}

std::vector<nurbs::Patch> sample_patches() {
  std::mt19937 rng(2026);
  std::vector<nurbs::Patch> patches;
  for (int k = 0; k < 6; ++k) {
    nurbs::Patch p;
    p.surface = ht::random_surface(rng);
    patches.push_back(p);
  }
  hullopt::testing::RandomSpec poly;
  poly.rational = false;
  nurbs::Patch polynomial;
  polynomial.surface = ht::random_surface(rng, poly);
  patches.push_back(polynomial);
  patches.push_back(ht::trimmed_patch(rng, false));
  patches.push_back(ht::trimmed_patch(rng, true));
  return patches;
}

class RoundTrip : public ::testing::TestWithParam<iges::Unit> {};

TEST_P(RoundTrip, WhatWeWriteOcctReadsIdentically) {
  const iges::Unit unit = GetParam();
  const auto patches = sample_patches();
  const auto file = ht::temp_dir() / (std::string("ours_") + iges::unit_name(unit) + ".igs");
  iges::write_iges(file, patches, ht::in_unit(unit));

  // OCCT returning metres, and OCCT returning millimetres: both must match.
  const auto in_m = ht::occt_read_surfaces(file, "M");
  ASSERT_EQ(in_m.size(), patches.size());
  for (size_t k = 0; k < patches.size(); ++k)
    expect_same(patches[k].surface, in_m[k], 1.0, "M, patch " + std::to_string(k));
  const auto in_mm = ht::occt_read_surfaces(file, "MM");
  ASSERT_EQ(in_mm.size(), patches.size());
  for (size_t k = 0; k < patches.size(); ++k)
    expect_same(patches[k].surface, in_mm[k], 1000.0, "MM, patch " + std::to_string(k));
}

TEST_P(RoundTrip, FileHoldsModelSpaceCoordinatesInItsUnit) {
  const iges::Unit unit = GetParam();
  const auto patches = sample_patches();
  const auto file = ht::temp_dir() / (std::string("raw_") + iges::unit_name(unit) + ".igs");
  iges::write_iges(file, patches, ht::in_unit(unit));
  const std::string bytes = ht::slurp(file);
  // Global section: unit flag and name.
  const std::string flag = unit == iges::Unit::metre ? ",6,1HM," : ",2,2HMM,";
  EXPECT_NE(bytes.find(flag), std::string::npos) << "global section lacks " << flag;

  const auto entities = ht::raw_entities(bytes);
  const auto counts = ht::type_counts(entities);
  EXPECT_EQ(counts.at(128), static_cast<int>(patches.size()));
  EXPECT_EQ(counts.at(144), 2);  // the two trimmed patches
  EXPECT_GE(counts.at(142), 3);  // one per loop
  const double to_file = 1.0 / iges::unit_in_metres(unit);
  size_t k = 0;
  for (const auto& e : entities) {
    if (e.type != 128) continue;
    ASSERT_LT(k, patches.size());
    const nurbs::Surface& s = patches[k++].surface;
    const int k1 = std::stoi(e.params[1]), k2 = std::stoi(e.params[2]);
    const int m1 = std::stoi(e.params[3]), m2 = std::stoi(e.params[4]);
    ASSERT_EQ(k1 + 1, s.count_u);
    ASSERT_EQ(k2 + 1, s.count_v);
    ASSERT_EQ(m1, s.degree_u);
    ASSERT_EQ(m2, s.degree_v);
    const size_t n_ku = size_t(k1 + m1 + 2), n_kv = size_t(k2 + m2 + 2);
    const size_t n_p = size_t((k1 + 1) * (k2 + 1));
    // Every 128 carries its parameter range (U0, U1, V0, V1) after the poles.
    ASSERT_EQ(e.params.size(), 10 + n_ku + n_kv + 4 * n_p + 4);
    // Clamped knots, in the file.
    EXPECT_EQ(ht::raw_real(e.params[10]), ht::raw_real(e.params[10 + size_t(m1)]));
    const size_t poles_at = 10 + n_ku + n_kv + n_p;
    // IGES orders poles with the first index fastest: pole (i, j) at i + j * (K1 + 1).
    for (int j = 0; j < s.count_v; ++j) {
      for (int i = 0; i < s.count_u; ++i) {
        const size_t at = poles_at + 3 * size_t(i + j * (k1 + 1));
        const nurbs::Point3 q(ht::raw_real(e.params[at]), ht::raw_real(e.params[at + 1]),
                              ht::raw_real(e.params[at + 2]));
        EXPECT_LE((q - to_file * s.pole(i, j)).norm(),
                  1e-12 * to_file * std::max(1.0, s.pole(i, j).norm()));
      }
    }
    // The range: the whole domain for a bare 128; OCCT writes the trimmed region's box for the
    // 128 under a 144, which must lie inside the domain.
    const size_t range = poles_at + 3 * n_p;
    const double r[4] = {ht::raw_real(e.params[range]), ht::raw_real(e.params[range + 1]),
                         ht::raw_real(e.params[range + 2]), ht::raw_real(e.params[range + 3])};
    const double eps = 1e-14 * (1 + std::abs(s.u_min()) + std::abs(s.u_max()) +
                                std::abs(s.v_min()) + std::abs(s.v_max()));
    if (!patches[k - 1].trimmed()) {
      EXPECT_NEAR(r[0], s.u_min(), eps);
      EXPECT_NEAR(r[1], s.u_max(), eps);
      EXPECT_NEAR(r[2], s.v_min(), eps);
      EXPECT_NEAR(r[3], s.v_max(), eps);
    } else {
      EXPECT_GE(r[0], s.u_min() - eps);
      EXPECT_LE(r[1], s.u_max() + eps);
      EXPECT_GE(r[2], s.v_min() - eps);
      EXPECT_LE(r[3], s.v_max() + eps);
      EXPECT_LT(r[0], r[1]);
      EXPECT_LT(r[2], r[3]);
    }
  }
  EXPECT_EQ(k, patches.size());
}

TEST_P(RoundTrip, WeReadBackWhatWeWrote) {
  const iges::Unit unit = GetParam();
  const auto patches = sample_patches();
  const auto file = ht::temp_dir() / (std::string("back_") + iges::unit_name(unit) + ".igs");
  iges::WriteOptions options;
  options.unit = unit;
  // The start section carries free text; a line longer than a record continues on the next.
  options.description = "hullopt ship-frame lpp=5.5172 draft=0.3586\n" + std::string(100, 'x') +
                        "y\n\n" + std::string(144, 'z') + "\nend";
  iges::write_iges(file, patches, options);
  const iges::IgesModel model = iges::read_iges(file);
  EXPECT_EQ(model.description, options.description);
  EXPECT_DOUBLE_EQ(model.unit_to_metre, iges::unit_in_metres(unit));
  EXPECT_EQ(model.unit_name, iges::unit_name(unit));
  ASSERT_EQ(model.patches.size(), patches.size());
  EXPECT_EQ(model.faces, static_cast<int>(patches.size()));
  EXPECT_EQ(model.trimmed_faces, 2);
  EXPECT_EQ(model.converted_surfaces, 0);
  EXPECT_EQ(model.fails, 0);
  EXPECT_EQ(model.entities.bspline_surface, static_cast<int>(patches.size()));
  EXPECT_EQ(model.entities.trimmed_surface, 2);
  for (size_t k = 0; k < patches.size(); ++k) {
    const std::string what = "patch " + std::to_string(k);
    expect_same(model.patches[k].surface, patches[k].surface, what);
    EXPECT_EQ(model.patches[k].trimmed(), patches[k].trimmed()) << what;
    if (patches[k].trimmed()) {
      expect_same_trims(patches[k], model.patches[k], what);
      for (const nurbs::TrimLoop& loop : model.patches[k].loops) {
        EXPECT_EQ(ht::loop_area(loop) > 0.0, loop.outer) << what;
      }
      expect_closed_chains(model.patches[k], 1e-9, what);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Units, RoundTrip,
                         ::testing::Values(iges::Unit::metre, iges::Unit::millimetre),
                         [](const auto& param_info) {
                           return std::string(iges::unit_name(param_info.param));
                         });

// A surface with "short" decimals, so OCCT's own 10-digit writer stores it exactly.
Handle(Geom_BSplineSurface) short_decimal_surface() {
  TColgp_Array2OfPnt poles(1, 4, 1, 3);
  TColStd_Array2OfReal weights(1, 4, 1, 3);
  for (int i = 1; i <= 4; ++i) {
    for (int j = 1; j <= 3; ++j) {
      poles(i, j) = gp_Pnt(1250.0 * i, 500.0 * j + 12.5 * i, 0.25 * i * j);
      weights(i, j) = 0.5 + 0.25 * ((i + j) % 4);
    }
  }
  TColStd_Array1OfReal ku(1, 3), kv(1, 2);
  TColStd_Array1OfInteger mu(1, 3), mv(1, 2);
  ku(1) = 0.0;
  ku(2) = 0.375;
  ku(3) = 1.5;
  mu(1) = 3;
  mu(2) = 1;
  mu(3) = 3;
  kv(1) = -2.0;
  kv(2) = 2.0;
  mv(1) = 3;
  mv(2) = 3;
  return new Geom_BSplineSurface(poles, weights, ku, kv, mu, mv, 2, 2);
}

TEST(IgesRead, WhatOcctWritesWeReadIdentically) {
  const Handle(Geom_BSplineSurface) o = short_decimal_surface();
  const auto file = ht::temp_dir() / "occt_written.igs";
  ht::occt_units("MM");  // OCCT's own defaults: model in mm, file in mm
  IGESControl_Writer writer("MM", 0);
  writer.AddGeom(o);
  writer.ComputeModel();
  ASSERT_TRUE(writer.Write(file.string().c_str()));

  const iges::IgesModel model = iges::read_iges(file);
  ASSERT_EQ(model.patches.size(), 1u);
  EXPECT_DOUBLE_EQ(model.unit_to_metre, 0.001);
  EXPECT_FALSE(model.patches[0].trimmed());
  expect_same(model.patches[0].surface, o, 1000.0, "OCCT-written surface");
}

// A face with a circular hole written by OCCT: we get one outer loop and one hole, each a
// closed chain, and the hole's centre is outside the used region.
TEST(IgesRead, OcctTrimmedFaceGivesClosedLoops) {
  const Handle(Geom_BSplineSurface) o = short_decimal_surface();
  double u0, u1, v0, v1;
  o->Bounds(u0, u1, v0, v1);
  const gp_Pnt2d centre(0.5 * (u0 + u1), 0.5 * (v0 + v1));
  Handle(Geom2d_Circle) circle = new Geom2d_Circle(gp_Ax2d(centre, gp_Dir2d(1, 0)), 0.3);
  BRepBuilderAPI_MakeEdge hole_edge(circle, o);
  BRepBuilderAPI_MakeWire hole(hole_edge.Edge());
  TopoDS_Wire hole_wire = hole.Wire();
  hole_wire.Reverse();
  BRepBuilderAPI_MakeFace mf(o, 1e-7);
  mf.Add(hole_wire);
  TopoDS_Face face = mf.Face();
  BRepLib::BuildCurves3d(face);

  const auto file = ht::temp_dir() / "occt_holed.igs";
  ht::occt_units("MM");
  IGESControl_Writer writer("MM", 0);
  writer.AddShape(face);
  writer.ComputeModel();
  ASSERT_TRUE(writer.Write(file.string().c_str()));

  const iges::IgesModel model = iges::read_iges(file);
  ASSERT_EQ(model.patches.size(), 1u);
  const nurbs::Patch& p = model.patches[0];
  ASSERT_EQ(p.loops.size(), 2u);
  EXPECT_NE(p.loops[0].outer, p.loops[1].outer);
  for (const nurbs::TrimLoop& loop : p.loops) EXPECT_EQ(ht::loop_area(loop) > 0.0, loop.outer);
  expect_closed_chains(p, 1e-7, "OCCT holed face");
  const auto polygons = nurbs::trim_polygons(p);
  EXPECT_FALSE(nurbs::inside_trim(polygons, nurbs::Point2(centre.X(), centre.Y())));
  EXPECT_TRUE(nurbs::inside_trim(polygons, nurbs::Point2(centre.X() + 0.5, centre.Y())));
  EXPECT_EQ(model.trimmed_faces, 1);
}

// Non-B-spline surfaces (a plane and a cylinder, as OCCT writes them) come back converted to
// B-splines in the same parameterization, so the trims still fit.
TEST(IgesRead, ConvertsOtherSurfacesToBSplines) {
  const double r = 250.0;  // mm
  TopoDS_Face plane = BRepBuilderAPI_MakeFace(gp_Pln(gp_Pnt(0, 0, 100), gp_Dir(0, 0, 1)), -500.0,
                                              1500.0, -200.0, 800.0);
  TopoDS_Face cylinder = BRepBuilderAPI_MakeFace(
      gp_Cylinder(gp_Ax3(gp_Pnt(0, 0, 0), gp_Dir(0, 0, 1)), r), 0.0, 2.0, 0.0, 400.0);
  const auto file = ht::temp_dir() / "analytic.igs";
  ht::occt_units("MM");
  IGESControl_Writer writer("MM", 0);
  writer.AddShape(plane);
  writer.AddShape(cylinder);
  writer.ComputeModel();
  ASSERT_TRUE(writer.Write(file.string().c_str()));

  const iges::IgesModel model = iges::read_iges(file);
  ASSERT_EQ(model.patches.size(), 2u);
  EXPECT_EQ(model.converted_surfaces, 2);
  EXPECT_EQ(model.entities.bspline_surface, 0);
  // Plane: flat at z = 0.1 m, and the used region spans 2 m x 1 m.
  const nurbs::Patch& p = model.patches[0];
  for (const auto& q : p.surface.poles) EXPECT_NEAR(q.z(), 0.1, 1e-12);
  // Cylinder: every surface point at radius 0.25 m, and the trim corners map to the face's
  // corners (the parameterization is the cylinder's: angle, height).
  const nurbs::Patch& c = model.patches[1];
  const nurbs::Surface& s = c.surface;
  for (int i = 0; i <= 10; ++i) {
    for (int j = 0; j <= 10; ++j) {
      const double u = s.u_min() + (s.u_max() - s.u_min()) * i / 10;
      const double v = s.v_min() + (s.v_max() - s.v_min()) * j / 10;
      const nurbs::Point3 q = nurbs::point(s, u, v);
      EXPECT_NEAR(std::hypot(q.x(), q.y()), r / 1000.0, 1e-7);
    }
  }
  ASSERT_FALSE(c.loops.empty());
  for (const nurbs::Curve& seg : c.loops[0].segments) {
    const nurbs::Point3 uv = nurbs::point(seg, seg.first_param());
    const nurbs::Point3 q = nurbs::point(s, uv.x(), uv.y());
    EXPECT_NEAR(std::atan2(q.y(), q.x()), uv.x(), 1e-6);
    EXPECT_NEAR(q.z(), uv.y(), 1e-6);  // height parameter in metres, like the coordinates
  }
}

// Files that went through Windows keep CR LF line ends: same content.
TEST(IgesRead, AcceptsCrLfLineEnds) {
  std::mt19937 rng(21);
  const std::vector<nurbs::Patch> patches{ht::trimmed_patch(rng, true)};
  const auto file = ht::temp_dir() / "unix.igs";
  iges::write_iges(file, patches, ht::in_unit(iges::Unit::millimetre));
  std::string crlf;
  for (char c : ht::slurp(file)) {
    if (c == '\n') crlf += '\r';
    crlf += c;
  }
  const auto dos = ht::temp_dir() / "dos.igs";
  ht::spit(dos, crlf);
  const iges::IgesModel a = iges::read_iges(file);
  const iges::IgesModel b = iges::read_iges(dos);
  ASSERT_EQ(b.patches.size(), 1u);
  expect_same(b.patches[0].surface, a.patches[0].surface, "CR LF");
  EXPECT_EQ(b.patches[0].loops.size(), a.patches[0].loops.size());
}

// OCCT's banners and messages must not reach hullopt's output, on stdout or stderr.
TEST(IgesRead, PrintsNothing) {
  std::mt19937 rng(5);
  std::vector<nurbs::Patch> patches{ht::trimmed_patch(rng, true)};
  const auto file = ht::temp_dir() / "quiet.igs";
  iges::IgesModel model;
  ::testing::internal::CaptureStdout();
  ::testing::internal::CaptureStderr();
  try {
    iges::write_iges(file, patches, ht::in_unit(iges::Unit::millimetre));
    model = iges::read_iges(file);
    iges::read_iges(ht::temp_dir() / "does_not_exist.igs");
  } catch (const iges::Error&) {
  }
  const std::string err = ::testing::internal::GetCapturedStderr();
  const std::string out = ::testing::internal::GetCapturedStdout();
  EXPECT_EQ(out, "");
  EXPECT_EQ(err, "");
  EXPECT_EQ(model.patches.size(), 1u);
}

TEST(IgesWrite, RejectsUnclampedKnotsAndLeavesNoFile) {
  std::mt19937 rng(9);
  nurbs::Patch p;
  p.surface = ht::random_surface(rng);
  p.surface.knots_u[0] -= 0.5;  // no longer clamped at the start
  const auto file = ht::temp_dir() / "unclamped.igs";
  std::filesystem::remove(file);
  try {
    iges::write_iges(file, {p});
    FAIL() << "expected iges::Error";
  } catch (const iges::Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(file.string()), std::string::npos) << what;
    EXPECT_NE(what.find("clamped"), std::string::npos) << what;
  }
  EXPECT_FALSE(std::filesystem::exists(file));
  for (const auto& entry : std::filesystem::directory_iterator(file.parent_path())) {
    EXPECT_EQ(entry.path().string().find(".tmp"), std::string::npos) << entry.path();
  }
}

}  // namespace
