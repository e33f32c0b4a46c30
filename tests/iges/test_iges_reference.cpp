// The real shipyard files (physics.md §11): counts and extents recorded as regression figures in
// the manner of OCCT's tests/de cases, so a change that degrades a real file is caught.
#include <gtest/gtest.h>

#include <BRepBndLib.hxx>
#include <Bnd_Box.hxx>
#include <IGESControl_Reader.hxx>

#include <iomanip>

#include "hullopt/iges/iges.hpp"
#include "hullopt/nurbs/evaluate.hpp"
#include "hullopt/nurbs/trim.hpp"
#include "iges_test_support.hpp"

namespace {

namespace iges = hullopt::iges;
namespace nurbs = hullopt::nurbs;
namespace ht = hullopt::testing;

std::filesystem::path shared_hull(const char* name) {
  return std::filesystem::path(HULLOPT_SHARED_DIR) / "reference" / "hulls" / name /
         (std::string("ship_") + name + ".igs");
}

struct Box {
  nurbs::Point3 lo = nurbs::Point3::Constant(1e300);
  nurbs::Point3 hi = nurbs::Point3::Constant(-1e300);
  void add(const nurbs::Point3& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
};

// Extent of the used (trimmed) region of all patches, from a dense parameter grid.
Box trimmed_box(const iges::IgesModel& model, int n) {
  Box box;
  for (const nurbs::Patch& p : model.patches) {
    const auto polygons = nurbs::trim_polygons(p);
    const nurbs::Surface& s = p.surface;
    for (int i = 0; i <= n; ++i) {
      for (int j = 0; j <= n; ++j) {
        const double u = s.u_min() + (s.u_max() - s.u_min()) * i / n;
        const double v = s.v_min() + (s.v_max() - s.v_min()) * j / n;
        if (!p.trimmed() || nurbs::inside_trim(polygons, {u, v})) box.add(nurbs::point(s, u, v));
      }
    }
    // The boundary itself, where the extremes of a trimmed face often lie.
    for (const nurbs::TrimLoop& loop : p.loops) {
      for (const nurbs::Curve& c : loop.segments) {
        for (int i = 0; i <= n; ++i) {
          const nurbs::Point3 uv =
              nurbs::point(c, c.first_param() + (c.last_param() - c.first_param()) * i / n);
          box.add(nurbs::point(s, uv.x(), uv.y()));
        }
      }
    }
  }
  return box;
}

// OCCT's own bounding box of the trimmed faces, in metres.
Box occt_box(const std::filesystem::path& file) {
  ht::occt_units("M");
  IGESControl_Reader reader;
  Box box;
  if (reader.ReadFile(file.string().c_str()) != IFSelect_RetDone) return box;
  reader.TransferRoots();
  Bnd_Box b;
  BRepBndLib::AddOptimal(reader.OneShape(), b, false, false);
  double x0, y0, z0, x1, y1, z1;
  b.Get(x0, y0, z0, x1, y1, z1);
  box.lo = {x0, y0, z0};
  box.hi = {x1, y1, z1};
  return box;
}

struct Expected {
  const char* name;
  int faces, trimmed_faces;
  int e128, e143, e144, e141, e142, e126, eother;
  double lo[3], hi[3];  // trimmed extent, metres, file axes
  double max_gap;       // largest 3-D gap between consecutive trim segments, metres
};

void check(const Expected& x) {
  const auto file = shared_hull(x.name);
  if (!std::filesystem::exists(file)) {
    GTEST_SKIP() << file << " is absent (the shared reference folder is only in CI and developer "
                 << "checkouts); set HULLOPT_SHARED_DIR to run this test";
  }
  iges::IgesModel model;
  ::testing::internal::CaptureStdout();
  try {
    model = iges::read_iges(file);
  } catch (const iges::Error& e) {
    ::testing::internal::GetCapturedStdout();
    FAIL() << e.what();
  }
  EXPECT_EQ(::testing::internal::GetCapturedStdout(), "");

  std::cout << x.name << ": faces " << model.faces << " trimmed " << model.trimmed_faces
            << " converted " << model.converted_surfaces << " warnings " << model.warnings
            << " fails " << model.fails << " | 128 " << model.entities.bspline_surface << " 143 "
            << model.entities.bounded_surface << " 144 " << model.entities.trimmed_surface
            << " 141 " << model.entities.boundary << " 142 " << model.entities.curve_on_surface
            << " 126 " << model.entities.bspline_curve << " other " << model.entities.other
            << " unit " << model.unit_name << " " << model.unit_to_metre << " reversed "
            << std::count(model.reversed.begin(), model.reversed.end(), true) << "\n";
  EXPECT_EQ(model.unit_name, "MM");
  EXPECT_DOUBLE_EQ(model.unit_to_metre, 0.001);
  EXPECT_EQ(model.faces, x.faces);
  EXPECT_EQ(static_cast<int>(model.patches.size()), x.faces);
  EXPECT_EQ(model.trimmed_faces, x.trimmed_faces);
  EXPECT_EQ(model.converted_surfaces, 0);
  EXPECT_EQ(model.fails, 0);
  EXPECT_EQ(model.entities.bspline_surface, x.e128);
  EXPECT_EQ(model.entities.bounded_surface, x.e143);
  EXPECT_EQ(model.entities.trimmed_surface, x.e144);
  EXPECT_EQ(model.entities.boundary, x.e141);
  EXPECT_EQ(model.entities.curve_on_surface, x.e142);
  EXPECT_EQ(model.entities.bspline_curve, x.e126);
  EXPECT_EQ(model.entities.other, x.eother);

  // Every loop is a connected chain: each segment ends where the next begins, on the surface
  // within the file's own modelling tolerance (its pcurves were fitted by the exporting system).
  double worst_gap = 0.0;
  for (size_t k = 0; k < model.patches.size(); ++k) {
    int outers = 0;
    const nurbs::Surface& surf = model.patches[k].surface;
    for (const nurbs::TrimLoop& loop : model.patches[k].loops) {
      outers += loop.outer ? 1 : 0;
      // Outer loops counter-clockwise in (u, v), holes clockwise.
      EXPECT_EQ(ht::loop_area(loop) > 0.0, loop.outer) << x.name << " patch " << k;
      for (size_t s = 0; s < loop.segments.size(); ++s) {
        const nurbs::Curve& a = loop.segments[s];
        const nurbs::Curve& b = loop.segments[(s + 1) % loop.segments.size()];
        const nurbs::Point3 end = nurbs::point(a, a.last_param());
        const nurbs::Point3 start = nurbs::point(b, b.first_param());
        const double gap =
            (nurbs::point(surf, end.x(), end.y()) - nurbs::point(surf, start.x(), start.y()))
                .norm();
        worst_gap = std::max(worst_gap, gap);
        EXPECT_LT(gap, x.max_gap) << x.name << " patch " << k << " segment " << s;
      }
    }
    if (model.patches[k].trimmed()) {
      EXPECT_EQ(outers, 1) << x.name << " patch " << k;
    }
  }

  // The trimmed extent (grid inside the trims plus the trim curves mapped onto the surface):
  // against the recorded figure, and against OCCT's own box of the trimmed faces (0.1 mm: its
  // box is padded by the edge tolerances).
  std::cout << x.name << " largest joint gap " << worst_gap << " m\n";
  const Box ours = trimmed_box(model, 120);
  const Box occt = occt_box(file);
  std::cout << std::setprecision(9) << x.name << " box ours  " << ours.lo.transpose() << " .. "
            << ours.hi.transpose() << "\n"
            << x.name << " box OCCT " << occt.lo.transpose() << " .. " << occt.hi.transpose()
            << "\n";
  for (int d = 0; d < 3; ++d) {
    EXPECT_NEAR(ours.lo[d], x.lo[d], 1e-6) << x.name << " axis " << d;
    EXPECT_NEAR(ours.hi[d], x.hi[d], 1e-6) << x.name << " axis " << d;
    EXPECT_NEAR(ours.lo[d], occt.lo[d], 1e-4) << x.name << " axis " << d;
    EXPECT_NEAR(ours.hi[d], occt.hi[d], 1e-4) << x.name << " axis " << d;
  }
}

// Export of a real hull and import again: same surfaces, same loops (the shipyard round trip).
void check_rewrite(const char* name) {
  const auto file = shared_hull(name);
  if (!std::filesystem::exists(file)) {
    GTEST_SKIP() << file << " is absent (the shared reference folder is only in CI and developer "
                 << "checkouts); set HULLOPT_SHARED_DIR to run this test";
  }
  const iges::IgesModel original = iges::read_iges(file);
  const auto copy = ht::temp_dir() / (std::string(name) + "_rewritten.igs");
  iges::write_iges(copy, original.patches, ht::in_unit(iges::Unit::millimetre));
  const iges::IgesModel back = iges::read_iges(copy);
  ASSERT_EQ(back.patches.size(), original.patches.size());
  EXPECT_EQ(back.trimmed_faces, original.trimmed_faces);
  EXPECT_EQ(back.fails, 0);
  for (size_t k = 0; k < back.patches.size(); ++k) {
    const nurbs::Surface& a = original.patches[k].surface;
    const nurbs::Surface& b = back.patches[k].surface;
    ASSERT_EQ(a.poles.size(), b.poles.size()) << name << " patch " << k;
    ASSERT_EQ(a.knots_u, b.knots_u) << name << " patch " << k;
    ASSERT_EQ(a.knots_v, b.knots_v) << name << " patch " << k;
    for (size_t i = 0; i < a.poles.size(); ++i) {
      ASSERT_LE((a.poles[i] - b.poles[i]).norm(), 1e-12 * std::max(1.0, a.poles[i].norm()));
    }
    ASSERT_EQ(back.patches[k].loops.size(), original.patches[k].loops.size()) << name << " " << k;
    // Each loop's joints (segment starts) are found again on the read-back loop of that kind,
    // within the loop's own largest joint gap (the writer closes the file's small gaps).
    for (size_t l = 0; l < original.patches[k].loops.size(); ++l) {
      const nurbs::TrimLoop& lo = original.patches[k].loops[l];
      const nurbs::TrimLoop& lb = back.patches[k].loops[l];
      EXPECT_EQ(lo.outer, lb.outer);
      EXPECT_EQ(lo.segments.size(), lb.segments.size()) << name << " patch " << k;
      double gap = 0.0;
      for (size_t i = 0; i < lo.segments.size(); ++i) {
        const nurbs::Curve& c = lo.segments[i];
        const nurbs::Curve& d = lo.segments[(i + 1) % lo.segments.size()];
        gap = std::max(gap,
                       (nurbs::point(c, c.last_param()) - nurbs::point(d, d.first_param())).norm());
      }
      for (const nurbs::Curve& c : lo.segments) {
        const nurbs::Point3 p = nurbs::point(c, c.first_param());
        double best = 1e300;
        for (const nurbs::Curve& d : lb.segments) {
          best = std::min(best, (nurbs::point(d, d.first_param()) - p).norm());
        }
        EXPECT_LE(best, gap + 1e-9) << name << " patch " << k << " loop " << l;
      }
    }
  }
}

TEST(IgesReference, Kvlcc2WrittenAndReadAgain) {
  check_rewrite("kvlcc2");
}
TEST(IgesReference, KcsWrittenAndReadAgain) {
  check_rewrite("kcs");
}

TEST(IgesReference, Kvlcc2) {
  check({"kvlcc2",
         14,
         14,
         14,
         14,
         0,
         14,
         0,
         116,
         0,
         {-0.094841384, -1.45381427e-05, -3.99132522e-05},
         {5.65585906, 0.501775402, 0.448380916},
         1e-5});
}

TEST(IgesReference, Kcs) {
  check({"kcs",
         18,
         18,
         18,
         18,
         0,
         18,
         0,
         140,
         0,
         {-0.18988, -2.45602313e-05, -2.46258265e-06},
         {7.50034802, 0.510736514, 0.475000283},
         1e-5});
}

}  // namespace
