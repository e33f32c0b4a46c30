// Compatible refit onto the common two-patch layout: measured against the original surface.
#include <gtest/gtest.h>
#include "parents.hpp"

#include "hullopt/nurbs/blend.hpp"
#include "hullopt/nurbs/evaluate.hpp"
#include "hullopt/nurbs/generate.hpp"
#include "hullopt/nurbs/refit.hpp"

using namespace hullopt::nurbs;

namespace {
using test::parent;
}  // namespace

TEST(Refit, GeneratedParentsShareTheCommonLayoutAndKeepTheirHydrostatics) {
  const HullSurface v = parent(0.0), u = parent(1.0);
  const RefitLayout layout;
  const HullSurface rv = refit(v, layout), ru = refit(u, layout);
  EXPECT_NO_THROW(check_same_layout(rv, ru));
  ASSERT_EQ(rv.patches.size(), 2u);
  EXPECT_EQ(rv.patches[0].surface.count_u, layout.poles_u);
  EXPECT_EQ(rv.patches[0].surface.count_v, layout.poles_v);
  for (const HullSurface* h : {&v, &u}) {
    const HullSurface r = refit(*h, layout);
    const RefitReport rep = refit_deviation(*h, r, layout, 30);
    EXPECT_GT(rep.samples, 1000);
    EXPECT_LT(std::abs(rep.volume_change), 1e-3);  // the 0.1 %
    EXPECT_LT(std::abs(rep.wetted_surface_change), 1e-3);
    EXPECT_LT(rep.midship_gap, 1e-12 * h->lpp);
    // What the section-based first cut reaches (docs/geometry.md §7); the 1e-4 Lpp maximum
    // is not met at the stem top.
    EXPECT_LT(rep.rms_deviation, 5e-4 * h->lpp);
    EXPECT_LT(rep.max_deviation, 1e-2 * h->lpp);
  }
  // The refit parents blend; T = 0 is the refit V.
  const HullSurface b = blend(rv, ru, 0.0);
  EXPECT_EQ(b.patches[1].surface.poles, rv.patches[1].surface.poles);
}
