// Hydrostatics of the shared benchmark hulls (KVLCC2, KCS: trimmed I-DEAS IGES) against the
// published displacement and against OCCT as the oracle for trimmed-face areas.
#include <gtest/gtest.h>

#include <BRepGProp.hxx>
#include <GProp_GProps.hxx>
#include <IGESControl_Reader.hxx>
#include <Interface_Static.hxx>
#include <Message.hxx>
#include <Message_Messenger.hxx>
#include <TopExp_Explorer.hxx>

#include <filesystem>

#include "hullopt/iges/iges.hpp"
#include "hullopt/nurbs/frame.hpp"
#include "hullopt/nurbs/hull.hpp"

using namespace hullopt;

namespace {

struct Reference {
  const char* file;
  double draft;       // design draft above the keel, m
  double lpp;         // published model Lpp
  double volume;      // published displacement volume, m³
  double volume_tolerance;  // relative; see docs/geometry.md for KCS
  double occt_area;   // OCCT's default-precision area of the trimmed faces below the DWL (physics.md §11)
};

// Readable test names in ctest instead of the parameter's bytes.
void PrintTo(const Reference& r, std::ostream* os) { *os << r.file; }

std::filesystem::path shared_file(const char* name) { return std::filesystem::path(HULLOPT_SHARED_DIR) / "reference/hulls" / name; }

nurbs::HullSurface load(const Reference& ref, nurbs::FrameReport& report) {
  nurbs::FrameOptions f;
  f.draft = ref.draft;
  return nurbs::to_ship_frame(iges::read_iges(shared_file(ref.file)).patches, f, report);
}

class ReferenceHull : public ::testing::TestWithParam<Reference> {
 protected:
  void SetUp() override {
    if (!std::filesystem::exists(shared_file(GetParam().file)))
      GTEST_SKIP() << shared_file(GetParam().file) << " is absent (../shared/reference is not beside this checkout)";
  }
};

}  // namespace

TEST_P(ReferenceHull, FrameIsDetected) {
  nurbs::FrameReport report;
  const nurbs::HullSurface h = load(GetParam(), report);
  EXPECT_TRUE(h.half_body);
  // Lpp detected from the AP at the file origin and the stem at the DWL.
  EXPECT_NEAR(h.lpp / GetParam().lpp, 1.0, 2e-4);
}

TEST_P(ReferenceHull, DisplacementAndWettedSurface) {
  nurbs::FrameReport report;
  const nurbs::HullSurface h = load(GetParam(), report);
  const nurbs::Hydrostatics hs = nurbs::hydrostatics(h);
  EXPECT_NEAR(hs.volume / GetParam().volume, 1.0, GetParam().volume_tolerance);
  EXPECT_NEAR(hs.wetted_surface / GetParam().occt_area, 1.0, 2e-3);
  // Convergence of the integrals with sampling: a coarser rule moves them by less than 1e-4.
  nurbs::HydrostaticsOptions coarse;
  coarse.gauss_points = 4;
  coarse.max_depth = 5;
  const auto c = nurbs::integrate(h, -1e9, 1e9, coarse);
  EXPECT_NEAR(c.volume / hs.volume, 1.0, 1e-4);
  EXPECT_NEAR(c.area / hs.wetted_surface, 1.0, 1e-4);
}

TEST_P(ReferenceHull, TrimmedFaceAreasAgreeWithOcct) {
  // Every face whole (no waterline): our Green's-theorem trimmed quadrature against OCCT's
  // BRepGProp at a tight tolerance (its default rule is ~0.1 % off on these faces).
  const auto file = shared_file(GetParam().file);
  const iges::IgesModel model = iges::read_iges(file);
  Message::DefaultMessenger()->RemovePrinters(STANDARD_TYPE(Message_Printer));
  Interface_Static::SetCVal("xstep.cascade.unit", "M");
  IGESControl_Reader reader;
  ASSERT_EQ(reader.ReadFile(file.string().c_str()), IFSelect_RetDone);
  reader.TransferRoots();
  size_t k = 0;
  for (TopExp_Explorer e(reader.OneShape(), TopAbs_FACE); e.More(); e.Next(), ++k) {
    ASSERT_LT(k, model.patches.size());
    GProp_GProps props;
    BRepGProp::SurfaceProperties(e.Current(), props, 1e-10);
    nurbs::HullSurface one;
    one.lpp = 1.0;
    one.draft = 1.0;
    one.half_body = false;
    nurbs::Patch p = model.patches[k];
    for (auto& q : p.surface.poles) q.z() -= 1000.0;  // whole face below the "waterline"
    one.patches = {p};
    const double ours = nurbs::integrate(one, -1e9, 1e9).area;
    EXPECT_NEAR(ours / props.Mass(), 1.0, 2e-4) << "face " << k;
  }
  EXPECT_EQ(k, model.patches.size());
}

INSTANTIATE_TEST_SUITE_P(SharedHulls, ReferenceHull,
                         // KVLCC2 within the 0.1 %. KCS: 1.64872 m³ at T = 0.3418 m, −0.011 % from the
// published 1.6489 m³ (1.6506, +0.10 %, until the two cap faces on top of the bulb were found
// turned inwards by the import's ray-parity vote; docs/geometry.md §2).
                         ::testing::Values(Reference{"kvlcc2/ship_kvlcc2.igs", 0.3586, 5.5172, 1.6023, 1e-3, 8.227},
                                           Reference{"kcs/ship_kcs.igs", 0.3418, 7.2786, 1.6489, 5e-4, 9.547}),
                         [](const auto& param_info) { return param_info.index == 0 ? std::string("KVLCC2") : std::string("KCS"); });
