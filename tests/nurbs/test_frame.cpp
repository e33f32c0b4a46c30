// Ship-frame mapping: axis detection, mirroring of a port half, the perpendiculars, and clear
// errors for input that cannot be a hull.
#include <gtest/gtest.h>

#include <algorithm>

#include "hullopt/nurbs/evaluate.hpp"
#include "hullopt/nurbs/frame.hpp"
#include "hullopt/nurbs/generate.hpp"

using namespace hullopt::nurbs;

namespace {

// The generated tanker re-expressed as a shipyard file would hold it: x forward from the AP,
// z up from the keel, port half (y <= 0), millimetres already converted to metres.
std::vector<Patch> shipyard_style(const HullSurface& h) {
  std::vector<Patch> out = h.patches;
  for (Patch& p : out)
    for (Point3& q : p.surface.poles) q = Point3(h.lpp - q.x(), -q.y(), q.z() + h.draft);
  return out;
}

}  // namespace

TEST(Frame, DetectsAxesBowSidePerpendicularsAndWaterline) {
  TankerParameters params;
  const HullSurface ref = generate_tanker(params);
  FrameOptions opt;
  opt.waterline = ref.draft;  // the file's z runs up from the baseline
  FrameReport report;
  const HullSurface h = to_ship_frame(shipyard_style(ref), opt, report);
  EXPECT_TRUE(h.half_body);
  for (const Patch& p : h.patches) EXPECT_GT(point(p.surface, 0.5, 0.5).y(), 0.0);  // starboard half
  EXPECT_NEAR(h.lpp, ref.lpp, 2e-3 * ref.lpp);  // AP at the origin, FP at the stem on the DWL
  const Hydrostatics a = hydrostatics(ref), b = hydrostatics(h);
  EXPECT_NEAR(b.volume / a.volume, 1.0, 1e-4);
  EXPECT_NEAR(b.lcb / b.lpp, a.lcb / a.lpp, 2e-3);
  std::string all;
  for (const auto& line : report.lines) all += line + "\n";
  EXPECT_NE(all.find("x reversed"), std::string::npos) << all;
}

TEST(Frame, ExplicitAxesGiveTheSameHull) {
  const HullSurface ref = generate_tanker({});
  FrameOptions opt;
  opt.axes = "-x,-y,z";
  opt.draft = ref.draft;
  opt.lpp = ref.lpp;
  opt.ap = 0.0;  // the file's AP at x = 0 stays at 0 under ship x = -file x
  FrameReport report;
  const HullSurface h = to_ship_frame(shipyard_style(ref), opt, report);
  // Same hull; the draft is measured from the sampled keel, 6e-5 m below the design keel.
  EXPECT_NEAR(hydrostatics(h).lcb, hydrostatics(ref).lcb, 1e-4 * ref.lpp);
}

TEST(Frame, ClearErrors) {
  const HullSurface ref = generate_tanker({});
  FrameReport report;
  FrameOptions opt;
  opt.draft = 10.0;  // deeper than the hull
  EXPECT_THROW(to_ship_frame(shipyard_style(ref), opt, report), FrameError);
  opt = {};
  EXPECT_THROW(to_ship_frame(shipyard_style(ref), opt, report), FrameError);  // no waterline
  opt.draft = ref.draft;
  opt.axes = "x,x,z";
  EXPECT_THROW(to_ship_frame(shipyard_style(ref), opt, report), FrameError);
  // A half body that does not reach its centreplane.
  auto moved = shipyard_style(ref);
  for (Patch& p : moved)
    for (Point3& q : p.surface.poles) q.y() -= 0.2;
  opt = {};
  opt.draft = ref.draft;
  opt.body = FrameOptions::Body::half;
  try {
    to_ship_frame(moved, opt, report);
    FAIL() << "accepted a half body without a centreplane";
  } catch (const FrameError& e) {
    EXPECT_NE(std::string(e.what()).find("centreplane"), std::string::npos) << e.what();
  }
  EXPECT_THROW(to_ship_frame({}, opt, report), FrameError);
}
