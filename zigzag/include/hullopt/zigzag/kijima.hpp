// Hull derivatives from particulars: Kijima et al. (1990) for L, B, d, C_b (physics.md §8), plus a
// stern-shape term of our own that lets the derivatives respond to U- versus V-shaped after bodies
// at equal main dimensions (docs/zigzag.md, "Stern-shape term").
#pragma once

#include <concepts>
#include <string>

#include "hullopt/zigzag/ship.hpp"

namespace hullopt::zigzag {

// What the manoeuvring model needs to know of a hull: main particulars and after-body descriptors,
// all from the hydrostatics of the underwater hull. Zero means "not known" for the optional ones.
struct HullForm {
  double L = 0.0, B = 0.0, d = 0.0;  // Lpp, beam, draft (m)
  double Cb = 0.0;                   // block coefficient
  double volume = 0.0;               // ∇ (m³); 0: Cb L B d
  double Cm = 0.0;                   // midship-section coefficient (optional; 0: 1)
  double Cwp = 0.0;                  // waterplane coefficient, whole hull (optional)
  double cp_aft = 0.0;               // prismatic coefficient of the after half-body (optional)
  double cwp_aft = 0.0;              // waterplane coefficient of the after half-body (optional)
  double lcb_from_fp = 0.0;          // LCB, ship frame: metres aft of the FP (optional; 0: midship)
};

// Anything with the fields of hullopt::nurbs::Hydrostatics that the model uses. zigzag knows
// nothing of NURBS; the app layer passes nurbs::Hydrostatics here.
template <class H>
concept HydrostaticsLike = requires(const H& h) {
  { h.lpp } -> std::convertible_to<double>;
  { h.beam } -> std::convertible_to<double>;
  { h.draft } -> std::convertible_to<double>;
  { h.volume } -> std::convertible_to<double>;
  { h.lcb } -> std::convertible_to<double>;
  { h.cb } -> std::convertible_to<double>;
  { h.cm } -> std::convertible_to<double>;
  { h.cwp } -> std::convertible_to<double>;
  { h.cp_aft } -> std::convertible_to<double>;
  { h.cwp_aft } -> std::convertible_to<double>;
};

template <HydrostaticsLike H>
[[nodiscard]] HullForm hull_form_from_hydrostatics(const H& h) {
  HullForm f;
  f.L = h.lpp;
  f.B = h.beam;
  f.d = h.draft;
  f.Cb = h.cb;
  f.volume = h.volume;
  f.Cm = h.cm;
  f.Cwp = h.cwp;
  f.cp_aft = h.cp_aft;
  f.cwp_aft = h.cwp_aft;
  f.lcb_from_fp = h.lcb;
  return f;
}

// Kijima et al. (1990) derivatives, even keel, in Kijima's own form
// Y' = Y_beta β + Y_r r' + Y_bb β|β| + Y_rr r'|r'| + Y_bbr β² r' + Y_brr β r'², β = −v'
// (only the terms physics.md §8 gives formulas for).
struct KijimaDerivatives {
  double Y_v = 0.0, Y_r = 0.0, N_v = 0.0, N_r = 0.0;  // linear, MMG signs (Y'_v = −Y'_β)
  double Y_bb = 0.0, Y_rr = 0.0, Y_bbr = 0.0, Y_brr = 0.0, N_bb = 0.0;
};

// m' = ∇ / (½ L² d) and m'_x are inputs because Y'_r = (m' + m'_x) − 1.5 C_b B/L contains them.
[[nodiscard]] KijimaDerivatives kijima_1990(double L, double B, double d, double Cb, double m_prime,
                                            double m_x_prime);

// Stern-shape descriptor: after-body vertical prismatic coefficient C_VP,a = C_p,a C_m / C_wp,a
// minus the whole hull's C_VP = C_b / C_wp. Positive: the after body is more U-shaped (fuller
// low down) than the hull on average. 0 when the descriptors are not known. Clamped to ±0.3.
[[nodiscard]] double stern_fullness(const HullForm& f);

// Gain of the stern term: a lateral-force slope −kSternGain·k·Δ (k = 2d/L, Δ = stern_fullness)
// acting at the after perpendicular (x' = −0.5).
inline constexpr double kSternGain = 2.0;

// Linear-derivative increments of the stern term (added to Y'_v, Y'_R, N'_v, N'_R).
struct SternIncrement {
  double dY_v = 0.0, dY_R = 0.0, dN_v = 0.0, dN_R = 0.0;
};
[[nodiscard]] SternIncrement stern_term(const HullForm& f);

// A ship for a hull without its own manoeuvring data: Kijima + stern term for the sway and yaw
// derivatives; added masses by Clarke et al. (1983); surge derivatives, propeller and rudder data
// scaled from `reference` (D_P and H_R with d, A_R with L d, positions with L, the speed and the
// rudder rate at the reference's Froude number). Each borrowed item is stated in Ship::notes.
[[nodiscard]] Ship ship_from_hull_form(const HullForm& form, const Ship& reference,
                                       const std::string& name);

// Throws std::invalid_argument naming the first bad value.
void validate(const HullForm& f);

}  // namespace hullopt::zigzag
