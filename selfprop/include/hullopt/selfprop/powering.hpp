// Friction line, skin-friction correction, thrust identity and propulsive factors
// (paper Eq. 15–19, physics.md §3).
#pragma once

#include "hullopt/selfprop/open_water.hpp"

namespace hullopt::selfprop {

/// ITTC-1957 model–ship correlation line C_F0 = 0.075/(log10 Rn − 2)².
[[nodiscard]] double ittc57(double reynolds);

/// ITTC-1978 roughness allowance ΔC_F = [105 (k_S/L_S)^(1/3) − 0.64]·1e-3 (physics.md §3: the form
/// is UNVERIFIED there), k_S = 150 µm by default.
[[nodiscard]] double ittc78_roughness_allowance(double ship_length, double roughness = 150e-6);

/// SFC = ½ ρ U² S0 [(1 + k)(C_F0M − C_F0S) − ΔC_F]  (Eq. 17) [N].
[[nodiscard]] double skin_friction_correction(double rho, double speed, double wetted_surface,
                                              double form_factor, double cf0_model, double cf0_ship,
                                              double delta_cf);

/// Metric horsepower: 1 PS = 75 kgf m/s = 735.49875 W.
inline constexpr double kWattsPerPS = 735.49875;

/// What the self-propulsion point gives, from the open-water curves by thrust identity.
struct PropulsiveFactors {
  double j_t = 0.0;           ///< J_T with K_T,ow(J_T) = K_T
  double one_minus_t = 0.0;   ///< 1 − t = (R_T(Tow) − SFC)/T  (Eq. 18)
  double one_minus_wt = 0.0;  ///< 1 − w_T = J_T n D/U
  double kq0 = 0.0;           ///< K_Q,ow(J_T)
  double eta0 = 0.0;          ///< J_T K_T/(2π K_Q0)
  double eta_r = 0.0;         ///< K_Q0/K_Q
  double eta_d = 0.0;         ///< (1 − t)/(1 − w_T) η0 η_R
  double dhp_w = 0.0;         ///< 2π n Q [W]
  double dhp_ps = 0.0;        ///< DHP/735.49875 (Eq. 19)
};

/// kt, kq: the coefficients the propeller works at (from T, Q, n); n [1/s]; speed U [m/s];
/// rt_tow and sfc [N]; torque Q [N m]. Throws PropellerError when K_T is outside the curve.
[[nodiscard]] PropulsiveFactors propulsive_factors(const OpenWaterModel& open_water, double kt,
                                                   double kq, double n, double diameter,
                                                   double speed, double rt_tow, double sfc,
                                                   double thrust, double torque);

}  // namespace hullopt::selfprop
