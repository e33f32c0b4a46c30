// The project's generated tanker parents, as the nurbs tests use them.
#pragma once

#include "hullopt/nurbs/generate.hpp"

namespace hullopt::nurbs::test {

// stern: 0 = V-type, 1 = U-type (TankerParameters::stern); everything else at its default.
inline HullSurface parent(double stern) {
  TankerParameters p;
  p.stern = stern;
  return generate_tanker(p);
}

}  // namespace hullopt::nurbs::test
