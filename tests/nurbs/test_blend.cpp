// Blending (Eq. 11) of the generated V and U parents.
#include <gtest/gtest.h>
#include "parents.hpp"

#include "hullopt/nurbs/blend.hpp"
#include "hullopt/nurbs/evaluate.hpp"
#include "hullopt/nurbs/generate.hpp"

using namespace hullopt::nurbs;

namespace {
using test::parent;
}  // namespace

TEST(Blend, EndsReproduceTheParentsBitForBit) {
  const HullSurface v = parent(0.0), u = parent(1.0);
  const HullSurface b0 = blend(v, u, 0.0), b1 = blend(v, u, 1.0);
  for (size_t k = 0; k < v.patches.size(); ++k) {
    EXPECT_EQ(b0.patches[k].surface.poles, v.patches[k].surface.poles);
    EXPECT_EQ(b1.patches[k].surface.poles, u.patches[k].surface.poles);
  }
}

TEST(Blend, IsLinearInThePolesAndMatchesTheGeneratorInBetween) {
  const HullSurface v = parent(0.0), u = parent(1.0);
  const HullSurface half = blend(v, u, 0.5);
  for (size_t k = 0; k < v.patches.size(); ++k)
    for (size_t i = 0; i < v.patches[k].surface.poles.size(); ++i)
      EXPECT_LT((half.patches[k].surface.poles[i] -
                 0.5 * (v.patches[k].surface.poles[i] + u.patches[k].surface.poles[i]))
                    .norm(),
                1e-15);
  // Surface points are affine in the poles: the blended point is the blend of the points.
  for (double a : {0.1, 0.5, 0.9})
    for (double c : {0.2, 0.7}) {
      const Point3 p = point(half.patches[1].surface, a, c);
      const Point3 q =
          0.5 * (point(v.patches[1].surface, a, c) + point(u.patches[1].surface, a, c));
      EXPECT_LT((p - q).norm(), 1e-14);
    }
  // The fore body of the generated parents is identical, so it stays so.
  EXPECT_EQ(half.patches[0].surface.poles, v.patches[0].surface.poles);
}

TEST(Blend, RejectsOutOfRangeAndDifferentLayouts) {
  const HullSurface v = parent(0.0), u = parent(1.0);
  EXPECT_THROW(blend(v, u, 1.2), BlendError);
  EXPECT_NO_THROW(blend(v, u, 1.2, true));
  TankerParameters coarse;
  coarse.poles_u = 20;
  EXPECT_THROW(blend(v, generate_tanker(coarse), 0.5), BlendError);
}
