// The Wageningen B-screw series regression tables (coefficients in src/bseries_table.cpp).
#pragma once

#include <array>

namespace hullopt::selfprop::bseries {

/// One term C · J^s · (P/D)^t · (Ae/Ao)^u · Z^v · L^w, L = log10(Rn) − 0.301.
struct Term {
  double c;
  int s, t, u, v, w;
};

extern const std::array<Term, 39> kKt;       ///< K_T at Rn = 2e6
extern const std::array<Term, 47> kKq;       ///< K_Q at Rn = 2e6
extern const std::array<Term, 9> kDeltaKt;   ///< ΔK_T, Rn > 2e6
extern const std::array<Term, 13> kDeltaKq;  ///< ΔK_Q, Rn > 2e6

}  // namespace hullopt::selfprop::bseries
