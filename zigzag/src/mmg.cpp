#include "hullopt/zigzag/mmg.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace hullopt::zigzag {

Forces mmg_forces(const Ship& ship, const State& s, double delta, double n) {
  const double L = ship.L;
  const double U = std::hypot(s.u, s.v);
  const double vp = s.v / U;      // v' at midship (not at the centre of gravity)
  const double rp = s.r * L / U;  // r'
  Forces f;
  f.beta = std::atan2(-s.v, s.u);

  // Hull.
  const HullDerivatives& h = ship.hull;
  const double vv = vp * vp, rr = rp * rp;
  const double Xh = -h.R0 + h.X_vv * vv + h.X_vr * vp * rp + h.X_rr * rr + h.X_vvvv * vv * vv;
  const double Yh = h.Y_v * vp + h.Y_R * rp + h.Y_vvv * vv * vp + h.Y_vvr * vv * rp +
                    h.Y_vrr * vp * rr + h.Y_rrr * rr * rp + h.Y_vav * vp * std::abs(vp) +
                    h.Y_rar * rp * std::abs(rp);
  const double Nh = h.N_v * vp + h.N_R * rp + h.N_vvv * vv * vp + h.N_vvr * vv * rp +
                    h.N_vrr * vp * rr + h.N_rrr * rr * rp + h.N_vav * vp * std::abs(vp) +
                    h.N_rar * rp * std::abs(rp);
  const double q = 0.5 * ship.rho * L * ship.d * U * U;
  f.X_H = q * Xh;
  f.Y_H = q * Yh;
  f.N_H = q * L * Nh;

  // Propeller, with the wake change in manoeuvring:
  // (1 − w_P) = (1 − w_P0) [1 + (1 − exp(−C1 |β_P|)) (C2 − 1)], β_P = β − x'_P r'.
  const Propeller& p = ship.propeller;
  const double beta_P = f.beta - p.x_P * rp;
  const double C2 = beta_P > 0.0 ? p.C2_pos : p.C2_neg;
  const double one_minus_wP =
      (1.0 - p.w_P0) * (1.0 + (1.0 - std::exp(-p.C1 * std::abs(beta_P))) * (C2 - 1.0));
  f.w_P = 1.0 - one_minus_wP;
  const double D = p.diameter;
  f.J_P = s.u * one_minus_wP / (n * D);
  f.K_T = p.k0 + p.k1 * f.J_P + p.k2 * f.J_P * f.J_P;
  const double D2 = D * D;
  f.thrust = ship.rho * n * n * D2 * D2 * f.K_T;
  f.X_P = (1.0 - p.t_P) * f.thrust;

  // Rudder.
  const Rudder& rd = ship.rudder;
  const double eta = ship.eta();
  const double load = 1.0 + 8.0 * f.K_T / (std::numbers::pi * f.J_P * f.J_P);
  const double slip = 1.0 + rd.kappa * (std::sqrt(std::max(load, 0.0)) - 1.0);
  f.u_R = rd.epsilon * s.u * one_minus_wP * std::sqrt(eta * slip * slip + (1.0 - eta));
  const double beta_R = f.beta - rd.l_R * rp;
  const double gamma_R = beta_R < 0.0 ? rd.gamma_neg : rd.gamma_pos;
  f.v_R = U * gamma_R * beta_R;
  f.alpha_R = delta - std::atan2(f.v_R, f.u_R);
  const double UR2 = f.u_R * f.u_R + f.v_R * f.v_R;
  f.F_N = 0.5 * ship.rho * rd.area * UR2 * ship.f_alpha() * std::sin(f.alpha_R);
  const double cd = std::cos(delta);
  f.X_R = -(1.0 - rd.t_R) * f.F_N * std::sin(delta);
  f.Y_R = -(1.0 + rd.a_H) * f.F_N * cd;
  // x_R and x_H are dimensional here: x'_R L, x'_H L.
  f.N_R = -(rd.x_R * L + rd.a_H * rd.x_H * L) * f.F_N * cd;
  return f;
}

StateRate mmg_rates(const Ship& ship, const State& s, double delta, double n) {
  const Forces f = mmg_forces(ship, s, delta, n);
  const double L = ship.L;
  const double half_rho_L2d = 0.5 * ship.rho * L * L * ship.d;
  const double m = ship.mass();
  const double mx = half_rho_L2d * ship.m_x;
  const double my = half_rho_L2d * ship.m_y;
  const double Jz = half_rho_L2d * L * L * ship.J_z;
  const double IzG = m * ship.k_zz * ship.k_zz;
  const double xG = ship.x_G;

  StateRate out;
  // (m + m_x) u̇ − (m + m_y) v r − x_G m r² = X
  out.du = (f.X() + (m + my) * s.v * s.r + xG * m * s.r * s.r) / (m + mx);
  // (m + m_y) v̇ + x_G m ṙ = Y − (m + m_x) u r;  x_G m v̇ + (I_zG + x_G² m + J_z) ṙ = N − x_G m u r
  const double a11 = m + my, a12 = xG * m, a22 = IzG + xG * xG * m + Jz;
  const double b1 = f.Y() - (m + mx) * s.u * s.r;
  const double b2 = f.N() - xG * m * s.u * s.r;
  const double det = a11 * a22 - a12 * a12;
  out.dv = (a22 * b1 - a12 * b2) / det;
  out.dr = (a11 * b2 - a12 * b1) / det;

  const double c = std::cos(s.psi), sn = std::sin(s.psi);
  out.dx0 = s.u * c - s.v * sn;
  out.dy0 = s.u * sn + s.v * c;
  out.dpsi = s.r;
  out.ddist = std::hypot(s.u, s.v);
  return out;
}

double equilibrium_rpm(const Ship& ship, double u) {
  const Propeller& p = ship.propeller;
  const double D = p.diameter;
  const double ua = u * (1.0 - p.w_P0);  // advance speed at β = 0: w_P = w_P0
  const double thrust = 0.5 * ship.rho * ship.L * ship.d * u * u * ship.hull.R0 / (1.0 - p.t_P);
  // ρ (k0 D⁴ n² + k1 D³ ua n + k2 D² ua²) = T
  const double a = ship.rho * p.k0 * D * D * D * D;
  const double b = ship.rho * p.k1 * D * D * D * ua;
  const double c = ship.rho * p.k2 * D * D * ua * ua - thrust;
  const double disc = b * b - 4.0 * a * c;
  if (!(a > 0.0) || !(disc >= 0.0)) {
    throw std::invalid_argument("no propeller speed balances R0 at U = " + std::to_string(u) +
                                " m/s: check k0, k1, k2 and R0");
  }
  // Stable quadratic roots: q = −(b + sign(b)√disc)/2, roots q/a and c/q.
  const double sq = std::sqrt(disc);
  const double qq = -0.5 * (b + (b >= 0.0 ? sq : -sq));
  const double r1 = qq / a;
  const double r2 = qq != 0.0 ? c / qq : r1;
  const double n = std::max(r1, r2);
  if (!(n > 0.0)) {
    throw std::invalid_argument(
        "no positive propeller speed balances R0 at U = " + std::to_string(u) + " m/s");
  }
  return n;
}

double hull_stability_index(const Ship& ship) {
  const double m_prime = ship.volume / (0.5 * ship.L * ship.L * ship.d);
  const double xg_prime = ship.x_G / ship.L;
  const HullDerivatives& h = ship.hull;
  return h.Y_v * (h.N_R - xg_prime * m_prime) - h.N_v * (h.Y_R - m_prime - ship.m_x);
}

}  // namespace hullopt::zigzag
