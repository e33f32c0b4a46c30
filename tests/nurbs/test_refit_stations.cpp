// Compatible refit, the general station path (slow: ~1 min in Release): on a generated parent
// whose exact shape is known, and on KVLCC2's 14 trimmed faces (docs/geometry.md §7).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "hullopt/iges/iges.hpp"
#include "hullopt/nurbs/blend.hpp"
#include "hullopt/nurbs/evaluate.hpp"
#include "hullopt/nurbs/frame.hpp"
#include "hullopt/nurbs/refit.hpp"
#include "parents.hpp"
#include "refit_print.hpp"

using namespace hullopt::nurbs;

namespace {

using test::parent;
using test::print_refit;

}  // namespace

TEST(Refit, StationPathOnAGeneratedParent) {
  // The general path (stations from the end profiles), on a hull whose exact shape is known: the
  // V parent with its patches cut into a form the topology test does not recognise.
  HullSurface v = parent(0.0);
  std::swap(v.patches[0], v.patches[1]);
  const RefitLayout layout;
  const HullSurface r = refit(v, layout);
  const RefitReport rep = refit_deviation(v, r, layout, 40);
  print_refit("V parent, station path", v, rep);
  EXPECT_LT(rep.max_deviation, 2e-4 * v.lpp);  // measured 1.1e-4: reparametrised, not nested
  EXPECT_LT(std::abs(rep.volume_change), 1e-3);
}

TEST(Refit, Kvlcc2OntoTheCommonLayout) {
  const auto file = std::filesystem::path(HULLOPT_SHARED_DIR) / "reference" / "hulls" / "kvlcc2" /
                    "ship_kvlcc2.igs";
  if (!std::filesystem::exists(file)) GTEST_SKIP() << "no " << file << " (../shared absent)";
  FrameOptions f;
  f.draft = 0.3586;  // T = 20.8 m at 1:58 (the file's README)
  FrameReport fr;
  const HullSurface k = to_ship_frame(hullopt::iges::read_iges(file).patches, f, fr);
  RefitLayout layout;
  layout.top = 0.19;  // the deck edge's lowest point (0.191 T): one top for both parents
  const HullSurface r = refit(k, layout);
  const RefitReport rep = refit_deviation(k, r, layout, 40);
  print_refit("KVLCC2", k, rep);
  // Blendable with a generated parent; T = 0 gives the refit KVLCC2 bit for bit.
  // A generated parent of KVLCC2's main dimensions (blending keeps Lpp and T).
  TankerParameters tp;
  tp.lpp = k.lpp;
  tp.lpp_over_beam = k.lpp / 1.0;  // B = 1 m at 1:58 (the file's README)
  tp.beam_over_draft = 1.0 / k.draft;
  HullSurface v = generate_tanker(tp);
  v.draft = k.draft;
  const HullSurface rv = refit(v, layout);
  EXPECT_NO_THROW(check_same_layout(r, rv));
  const auto top_of = [](const HullSurface& h) {
    double z = -1e9;
    for (const Patch& p : h.patches)
      for (int i = 0; i <= 100; ++i) z = std::max(z, point(p.surface, i / 100.0, 0.0).z());
    return z;
  };
  EXPECT_NEAR(top_of(r), top_of(rv), 1e-6 * k.draft);  // blending keeps the depth
  const HullSurface b = blend(r, rv, 0.0);
  for (size_t p = 0; p < 2; ++p) EXPECT_EQ(b.patches[p].surface.poles, r.patches[p].surface.poles);
  EXPECT_LT(rep.max_deviation, 5e-4 * k.lpp);
  EXPECT_LT(std::abs(rep.volume_change), 1e-3);
  EXPECT_LT(std::abs(rep.wetted_surface_change), 1e-3);
  EXPECT_LT(std::abs(rep.lcb_change), 1e-3);
}

TEST(Refit, KcsBowStationsReachTheTop) {
  const auto file =
      std::filesystem::path(HULLOPT_SHARED_DIR) / "reference" / "hulls" / "kcs" / "ship_kcs.igs";
  if (!std::filesystem::exists(file)) GTEST_SKIP() << "no " << file << " (../shared absent)";
  FrameOptions f;
  f.draft = 0.3418;  // T = 10.8 m at 1:31.6
  FrameReport fr;
  const HullSurface k = to_ship_frame(hullopt::iges::read_iges(file).patches, f, fr);
  const RefitLayout layout;
  const HullSurface r = refit(k, layout);
  // 61 x 61 samples per face and patch: the 41 x 41 of the other tests stepped over the fold that
  // one bow station made (9.4e-3 Lpp refit to original, docs/geometry.md §7).
  const RefitReport rep = refit_deviation(k, r, layout, 60);
  print_refit("KCS", k, rep);
  // The refit's top edge is the top, all along: a station that lost its upper part (the stem)
  // put it down inside the bulb.
  const Surface& fore = r.patches[0].surface;
  for (int a = 0; a <= 400; ++a) {
    const double u = fore.u_min() + (fore.u_max() - fore.u_min()) * a / 400.0;
    EXPECT_GT(point(fore, u, fore.v_min()).z(), refit_top(k, layout) - 1e-3 * k.draft) << u;
  }
  // The same for the after body: station 196 of 240 ended at z = 0.024 m on the transom (its
  // transom piece ran out along the lower edge in a 0.08 m marching cell), so the edge dipped
  // to z = 0.093 m at the transom's top corner.
  const Surface& aft = r.patches[1].surface;
  for (int a = 0; a <= 400; ++a) {
    const double u = aft.u_min() + (aft.u_max() - aft.u_min()) * a / 400.0;
    EXPECT_GT(point(aft, u, aft.v_min()).z(), refit_top(k, layout) - 1e-3 * k.draft) << u;
  }
  EXPECT_LT(rep.max_refit_to_original, 5e-4 * k.lpp);  // measured 2.1e-4 (9.4e-3 before)
  // Issue 3's 5e-4 Lpp: measured 4.83e-4, at the transom's lower edge (a knuckle across the
  // parameter lines, as on KVLCC2); 1.8e-3 at its top corner before (docs/geometry.md §7).
  EXPECT_LT(rep.max_deviation, 5e-4 * k.lpp);
  EXPECT_LT(std::abs(rep.volume_change), 1e-3);          // measured -1.2e-5
  EXPECT_LT(std::abs(rep.wetted_surface_change), 1e-3);  // measured +1.0e-4 (+5.7e-3 before)
  EXPECT_LT(std::abs(rep.lcb_change), 1e-3);
}
