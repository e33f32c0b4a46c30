#include "hullopt/zigzag/kijima.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace hullopt::zigzag {

KijimaDerivatives kijima_1990(double L, double B, double d, double Cb, double m_prime,
                              double m_x_prime) {
  const double k = 2.0 * d / L;
  const double pi = std::numbers::pi;
  KijimaDerivatives K;
  K.Y_v = -(0.5 * pi * k + 1.4 * Cb * B / L);
  K.Y_r = (m_prime + m_x_prime) - 1.5 * Cb * B / L;
  K.N_v = -k;
  K.N_r = -0.54 * k + k * k;
  const double dB = d / B;
  K.Y_bb = 2.5 * dB * (1.0 - Cb) + 0.5;
  K.Y_rr = 0.343 * dB * Cb - 0.07;
  K.Y_bbr = 1.5 * dB * Cb - 0.65;
  K.Y_brr = 5.95 * dB * (1.0 - Cb);
  K.N_bb = -0.96 * dB * (1.0 - Cb) + 0.066;
  return K;
}

double stern_fullness(const HullForm& f) {
  if (!(f.cp_aft > 0.0 && f.cwp_aft > 0.0 && f.Cwp > 0.0)) return 0.0;
  const double cm = f.Cm > 0.0 ? f.Cm : 1.0;
  const double cvp_aft = f.cp_aft * cm / f.cwp_aft;  // ∇_aft / (A_WP,aft d)
  const double cvp = f.Cb / f.Cwp;                   // ∇ / (A_WP d)
  return std::clamp(cvp_aft - cvp, -0.3, 0.3);
}

SternIncrement stern_term(const HullForm& f) {
  // A lateral-force slope dY'_v = −G k Δ at the after perpendicular x' = −0.5: the sway velocity
  // there is v' − 0.5 r', so the same force gives dY'_R = −0.5 dY'_v, its moment dN'_v = −0.5 dY'_v
  // and dN'_R = 0.25 dY'_v. Every increment is stabilizing for Δ > 0.
  const double k = 2.0 * f.d / f.L;
  const double dYv = -kSternGain * k * stern_fullness(f);
  return {dYv, -0.5 * dYv, -0.5 * dYv, 0.25 * dYv};
}

void validate(const HullForm& f) {
  auto bad = [](const std::string& what) { throw std::invalid_argument("hull form: " + what); };
  if (!(f.L > 0.0)) bad("L must be positive");
  if (!(f.B > 0.0)) bad("B must be positive");
  if (!(f.d > 0.0)) bad("d must be positive");
  if (!(f.Cb > 0.3 && f.Cb <= 1.0)) bad("Cb must be in (0.3, 1]");
  if (f.volume < 0.0) bad("volume must be >= 0");
  if (f.Cm < 0.0 || f.Cm > 1.0) bad("Cm must be in [0, 1]");
  if (f.Cwp < 0.0 || f.Cwp > 1.0) bad("Cwp must be in [0, 1]");
  if (f.cp_aft < 0.0 || f.cp_aft > 1.0) bad("cp_aft must be in [0, 1]");
  if (f.cwp_aft < 0.0 || f.cwp_aft > 1.0) bad("cwp_aft must be in [0, 1]");
  if (f.lcb_from_fp < 0.0 || f.lcb_from_fp > f.L) bad("lcb_from_fp must be in [0, L]");
}

Ship ship_from_hull_form(const HullForm& form, const Ship& reference, const std::string& name) {
  validate(form);
  validate(reference);
  const Ship& ref = reference;
  Ship s;
  s.name = name;
  s.rho = ref.rho;
  s.L = form.L;
  s.B = form.B;
  s.d = form.d;
  s.volume = form.volume > 0.0 ? form.volume : form.Cb * form.L * form.B * form.d;
  const double Cb = s.volume / (s.L * s.B * s.d);
  s.x_G = form.lcb_from_fp > 0.0 ? mmg_x_from_ship_x(form.lcb_from_fp, form.L) : 0.0;
  s.k_zz = ref.k_zz / ref.L * s.L;
  // The full-scale ship is taken to be as long as the reference's full-scale ship.
  s.scale = ref.scale * ref.L / s.L;
  s.notes.push_back("centre of gravity at the LCB; k_zz = " + std::to_string(ref.k_zz / ref.L) +
                    " L and full-scale length " + std::to_string(ref.scale * ref.L) + " m from " +
                    ref.name);

  const double m_prime = s.volume / (0.5 * s.L * s.L * s.d);
  const double m_prime_ref = ref.volume / (0.5 * ref.L * ref.L * ref.d);
  s.m_x = ref.m_x * m_prime / m_prime_ref;
  // Clarke, Gedling & Hine (1983), converted from ½ρL³ / ½ρL⁵ to ½ρL²d / ½ρL⁴d.
  const double pi = std::numbers::pi;
  const double dL = s.d / s.L, Bd = s.B / s.d, BL = s.B / s.L;
  s.m_y = pi * dL * (1.0 + 0.16 * Cb * Bd - 5.1 * BL * BL);
  s.J_z = pi * dL * (1.0 / 12.0 + 0.017 * Cb * Bd - 0.33 * BL);
  s.notes.push_back("m'_x scaled with m' from " + ref.name +
                    "; m'_y, J'_z by Clarke et al. (1983)");

  const KijimaDerivatives K = kijima_1990(s.L, s.B, s.d, Cb, m_prime, s.m_x);
  const SternIncrement st = stern_term(form);
  HullDerivatives& h = s.hull;
  h.R0 = ref.hull.R0;
  h.X_vv = ref.hull.X_vv;
  h.X_vr = ref.hull.X_vr;
  h.X_rr = ref.hull.X_rr;
  h.X_vvvv = ref.hull.X_vvvv;
  h.Y_v = K.Y_v + st.dY_v;
  h.Y_R = K.Y_r + st.dY_R;  // Kijima's Y'_r used as the MMG Y'_R as it stands
  h.N_v = K.N_v + st.dN_v;
  h.N_R = K.N_r + st.dN_R;
  // Kijima's β|β| form with β = −v': β|β| = −v'|v'|, β²r' = v'²r', βr'² = −v'r'².
  h.Y_vav = -K.Y_bb;
  h.Y_rar = K.Y_rr;
  h.Y_vvr = K.Y_bbr;
  h.Y_vrr = -K.Y_brr;
  h.N_vav = -K.N_bb;
  // No formulas at hand for N'_rr, N'_bbr, N'_brr: the reference's cubic terms stand in.
  h.N_vvr = ref.hull.N_vvr;
  h.N_vrr = ref.hull.N_vrr;
  h.N_rrr = ref.hull.N_rrr;
  s.notes.push_back("sway/yaw derivatives: Kijima et al. (1990) + stern term (stern fullness " +
                    std::to_string(stern_fullness(form)) +
                    "); N'_vvr, N'_vrr, N'_rrr and "
                    "surge derivatives R'_0, X'_vv, X'_vr, X'_rr, X'_vvvv from " +
                    ref.name);

  s.propeller = ref.propeller;
  s.propeller.diameter = ref.propeller.diameter * s.d / ref.d;
  s.rudder = ref.rudder;
  s.rudder.area = ref.rudder.area * (s.L * s.d) / (ref.L * ref.d);
  s.rudder.height = ref.rudder.height * s.d / ref.d;
  s.notes.push_back("propeller and rudder scaled from " + ref.name +
                    " (D_P and H_R with d, A_R with L d; w_P0, t_P, K_T and interaction "
                    "coefficients as the reference)");

  // Same Froude number and non-dimensional rudder rate as the reference.
  s.approach_speed = ref.approach_speed * std::sqrt(s.L / ref.L);
  s.rudder_rate_deg_s = ref.rudder_rate_deg_s * std::sqrt(ref.L / s.L);
  s.notes.push_back("approach speed and rudder rate at the Froude number of " + ref.name);
  return s;
}

}  // namespace hullopt::zigzag
