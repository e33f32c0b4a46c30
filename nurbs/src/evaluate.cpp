#include "hullopt/nurbs/evaluate.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/Geometry>

namespace hullopt::nurbs {

int find_span(const std::vector<double>& knots, int degree, double u) {
  const int n = static_cast<int>(knots.size()) - degree - 2;  // index of the last pole
  const auto at = [&](int i) { return knots[static_cast<size_t>(i)]; };
  if (u >= at(n + 1)) {
    // End of the range: the last span with non-zero length.
    int span = n;
    while (span > degree && at(span) >= at(n + 1)) --span;
    return span;
  }
  if (u <= at(degree)) {
    int span = degree;
    while (span < n && at(span + 1) <= at(degree)) ++span;
    return span;
  }
  // Binary search for knots[span] <= u < knots[span + 1].
  const auto first = knots.begin() + degree;
  const auto last = knots.begin() + n + 2;
  const auto it = std::upper_bound(first, last, u);
  return static_cast<int>(it - knots.begin()) - 1;
}

namespace {

constexpr int kMaxDegree = 25;  // IGES allows up to degree 25 (OCCT's limit as well)

// The evaluation routines below are templates on the degrees (and the derivative order), -1 for
// "at run time": the hydrostatics and the sections evaluate bicubic patches millions of times per
// design, and with the loop bounds known the compiler unrolls them. The arithmetic is the same
// in every instance, operation for operation, so the results are bit-identical.
template <int P>
void basis_functions_t(const std::vector<double>& knots, int degree, int span, double u,
                       double* out) {
  const int p = P >= 0 ? P : degree;
  double left[kMaxDegree + 1];
  double right[kMaxDegree + 1];
  out[0] = 1.0;
  for (int j = 1; j <= p; ++j) {
    left[j] = u - knots[static_cast<size_t>(span + 1 - j)];
    right[j] = knots[static_cast<size_t>(span + j)] - u;
    double saved = 0.0;
    for (int r = 0; r < j; ++r) {
      const double temp = out[r] / (right[r + 1] + left[j - r]);
      out[r] = saved + right[r + 1] * temp;
      saved = left[j - r] * temp;
    }
    out[j] = saved;
  }
}

}  // namespace

void basis_functions(const std::vector<double>& knots, int degree, int span, double u,
                     double* out) {
  if (degree == 3) return basis_functions_t<3>(knots, degree, span, u, out);
  basis_functions_t<-1>(knots, degree, span, u, out);
}

namespace {

// The NURBS Book A2.3 on stack storage: out[k * (degree + 1) + j] = d^k N_{span-degree+j}/du^k.
template <int P, int N>
void basis_derivatives_t(const std::vector<double>& knots, int degree, int span, double u,
                         int n_runtime, double* out) {
  const int p = P >= 0 ? P : degree;
  const int n = N >= 0 ? N : n_runtime;
  double ndu[kMaxDegree + 1][kMaxDegree + 1];
  double left[kMaxDegree + 1], right[kMaxDegree + 1];
  double a[2][kMaxDegree + 1];
  const auto K = [&](int i) { return knots[static_cast<size_t>(i)]; };
  ndu[0][0] = 1.0;
  for (int j = 1; j <= p; ++j) {
    left[j] = u - K(span + 1 - j);
    right[j] = K(span + j) - u;
    double saved = 0.0;
    for (int r = 0; r < j; ++r) {
      ndu[j][r] = right[r + 1] + left[j - r];
      const double temp = ndu[r][j - 1] / ndu[j][r];
      ndu[r][j] = saved + right[r + 1] * temp;
      saved = left[j - r] * temp;
    }
    ndu[j][j] = saved;
  }
  const int w = p + 1;
  for (int k = 0; k <= n; ++k)
    for (int j = 0; j <= p; ++j) out[k * w + j] = 0.0;
  for (int j = 0; j <= p; ++j) out[j] = ndu[j][p];
  for (int r = 0; r <= p; ++r) {
    int s1 = 0, s2 = 1;
    a[0][0] = 1.0;
    for (int k = 1; k <= n; ++k) {
      double d = 0.0;
      const int rk = r - k, pk = p - k;
      if (r >= k) {
        a[s2][0] = a[s1][0] / ndu[pk + 1][rk];
        d = a[s2][0] * ndu[rk][pk];
      }
      const int j1 = rk >= -1 ? 1 : -rk;
      const int j2 = (r - 1 <= pk) ? k - 1 : p - r;
      for (int j = j1; j <= j2; ++j) {
        a[s2][j] = (a[s1][j] - a[s1][j - 1]) / ndu[pk + 1][rk + j];
        d += a[s2][j] * ndu[rk + j][pk];
      }
      if (r <= pk) {
        a[s2][k] = -a[s1][k - 1] / ndu[pk + 1][r];
        d += a[s2][k] * ndu[r][pk];
      }
      out[k * w + r] = d;
      std::swap(s1, s2);
    }
  }
  int factor = p;
  for (int k = 1; k <= n; ++k) {
    for (int j = 0; j <= p; ++j) out[k * w + j] *= factor;
    factor *= (p - k);
  }
}

}  // namespace

void basis_derivatives_into(const std::vector<double>& knots, int degree, int span, double u, int n,
                            double* out) {
  if (degree == 3 && n == 1) return basis_derivatives_t<3, 1>(knots, degree, span, u, n, out);
  basis_derivatives_t<-1, -1>(knots, degree, span, u, n, out);
}

void basis_derivatives(const std::vector<double>& knots, int degree, int span, double u, int n,
                       std::vector<std::vector<double>>& ders) {
  std::vector<double> flat(static_cast<size_t>((n + 1) * (degree + 1)));
  basis_derivatives_into(knots, degree, span, u, n, flat.data());
  ders.assign(static_cast<size_t>(n + 1), std::vector<double>(static_cast<size_t>(degree + 1)));
  for (int k = 0; k <= n; ++k)
    for (int j = 0; j <= degree; ++j)
      ders[static_cast<size_t>(k)][static_cast<size_t>(j)] =
          flat[static_cast<size_t>(k * (degree + 1) + j)];
}

namespace {

using Vec4 = Eigen::Vector4d;

// Binomial coefficient for the small orders used here.
double binomial(int n, int k) {
  double r = 1.0;
  for (int i = 1; i <= k; ++i) r = r * (n - k + i) / i;
  return r;
}

}  // namespace

std::vector<Point3> derivatives(const Curve& curve, double u, int order) {
  const int p = curve.degree;
  const int span = find_span(curve.knots, p, u);
  const int du = std::min(order, p);
  std::vector<std::vector<double>> nders;
  basis_derivatives(curve.knots, p, span, u, du, nders);
  // Homogeneous derivatives Aw(k) = sum N^(k) w P, w(k) = sum N^(k) w.
  std::vector<Vec4> cw(static_cast<size_t>(order + 1), Vec4::Zero());
  for (int k = 0; k <= du; ++k) {
    for (int j = 0; j <= p; ++j) {
      const auto idx = static_cast<size_t>(span - p + j);
      const double w = curve.weight(idx);
      const double n = nders[static_cast<size_t>(k)][static_cast<size_t>(j)];
      cw[static_cast<size_t>(k)].head<3>() += n * w * curve.poles[idx];
      cw[static_cast<size_t>(k)][3] += n * w;
    }
  }
  std::vector<Point3> out(static_cast<size_t>(order + 1));
  for (int k = 0; k <= order; ++k) {
    Point3 v = cw[static_cast<size_t>(k)].head<3>();
    for (int i = 1; i <= k; ++i)
      v -= binomial(k, i) * cw[static_cast<size_t>(i)][3] * out[static_cast<size_t>(k - i)];
    out[static_cast<size_t>(k)] = v / cw[0][3];
  }
  return out;
}

Point3 point(const Curve& curve, double u) {
  const int p = curve.degree;
  const int span = find_span(curve.knots, p, u);
  double n[32];
  basis_functions(curve.knots, p, span, u, n);
  Point3 s = Point3::Zero();
  double w = 0.0;
  for (int j = 0; j <= p; ++j) {
    const auto idx = static_cast<size_t>(span - p + j);
    const double wj = curve.weight(idx) * n[j];
    s += wj * curve.poles[idx];
    w += wj;
  }
  return s / w;
}

namespace {

template <int P, int Q>
Point3 point_t(const Surface& surface, double u, double v) {
  const int p = P >= 0 ? P : surface.degree_u, q = Q >= 0 ? Q : surface.degree_v;
  const int su = find_span(surface.knots_u, p, u);
  const int sv = find_span(surface.knots_v, q, v);
  double nu[32], nv[32];
  basis_functions_t<P>(surface.knots_u, p, su, u, nu);
  basis_functions_t<Q>(surface.knots_v, q, sv, v, nv);
  Point3 s = Point3::Zero();
  double w = 0.0;
  for (int i = 0; i <= p; ++i) {
    const int ii = su - p + i;
    for (int j = 0; j <= q; ++j) {
      const int jj = sv - q + j;
      const double c = nu[i] * nv[j] * surface.weight(ii, jj);
      s += c * surface.pole(ii, jj);
      w += c;
    }
  }
  return s / w;
}

}  // namespace

Point3 point(const Surface& surface, double u, double v) {
  if (surface.degree_u == 3 && surface.degree_v == 3) return point_t<3, 3>(surface, u, v);
  return point_t<-1, -1>(surface, u, v);
}

namespace {

// The v contraction of the homogeneous poles: t[l][i] = Σ_j N_j^(l)(v) Pw_ij for the p + 1 pole
// rows of u span su. It depends on v and su only, so points that share them share it.
template <int P, int Q, int D>
void contract_v(const Surface& surface, int p, int q, int d_runtime, int su, int sv,
                const double* bv, Vec4 (*t)[kMaxDegree + 1]) {
  const int d = D >= 0 ? D : d_runtime;
  const auto NV = [&](int k, int j) { return k > q ? 0.0 : bv[k * (q + 1) + j]; };
  for (int l = 0; l <= d; ++l)
    for (int i = 0; i <= p; ++i) t[l][i].setZero();
  const bool rational = surface.rational();
  for (int i = 0; i <= p; ++i) {
    const int ii = su - p + i;
    for (int j = 0; j <= q; ++j) {
      const int jj = sv - q + j;
      const Point3& pole = surface.pole(ii, jj);
      const double w = rational ? surface.weight(ii, jj) : 1.0;
      const Vec4 pw(w * pole.x(), w * pole.y(), w * pole.z(), w);
      for (int l = 0; l <= d; ++l) t[l][i] += NV(l, j) * pw;
    }
  }
}

// The u contraction and the rational quotient rule (The NURBS Book A4.4).
template <int P, int D>
SurfaceDerivatives contract_u(int p, int d_runtime, const double* bu,
                              const Vec4 (*t)[kMaxDegree + 1]) {
  const int d = D >= 0 ? D : d_runtime;
  const auto NU = [&](int k, int i) { return k > p ? 0.0 : bu[k * (p + 1) + i]; };
  Vec4 a[3][3];  // only k + l <= d is used; the rest zeroed so the unrolled code reads no garbage
  for (auto& row : a)
    for (Vec4& e : row) e.setZero();
  for (int k = 0; k <= d; ++k)
    for (int l = 0; k + l <= d; ++l) {
      a[k][l].setZero();
      for (int i = 0; i <= p; ++i) a[k][l] += NU(k, i) * t[l][i];
    }
  Point3 s[3][3];
  for (int k = 0; k <= d; ++k) {
    for (int l = 0; k + l <= d; ++l) {
      Point3 v2 = a[k][l].head<3>();
      for (int j = 1; j <= l; ++j) v2 -= binomial(l, j) * a[0][j][3] * s[k][l - j];
      for (int i = 1; i <= k; ++i) {
        v2 -= binomial(k, i) * a[i][0][3] * s[k - i][l];
        Point3 v3 = Point3::Zero();
        for (int j = 1; j <= l; ++j) v3 += binomial(l, j) * a[i][j][3] * s[k - i][l - j];
        v2 -= binomial(k, i) * v3;
      }
      s[k][l] = v2 / a[0][0][3];
    }
  }
  SurfaceDerivatives out;
  out.s = s[0][0];
  if (d >= 1) {
    out.su = s[1][0];
    out.sv = s[0][1];
  }
  if (d >= 2) {
    out.suu = s[2][0];
    out.suv = s[1][1];
    out.svv = s[0][2];
  }
  return out;
}

template <int P, int Q, int D>
SurfaceDerivatives derivatives_t(const Surface& surface, double u, double v, int order) {
  const int p = P >= 0 ? P : surface.degree_u, q = Q >= 0 ? Q : surface.degree_v;
  const int su = find_span(surface.knots_u, p, u);
  const int sv = find_span(surface.knots_v, q, v);
  const int d = D >= 0 ? D : std::clamp(order, 0, 2);
  double bu[3 * (kMaxDegree + 1)] = {}, bv[3 * (kMaxDegree + 1)] = {};
  constexpr int du = P >= 0 && D >= 0 ? std::min(P, D) : -1;
  constexpr int dv = Q >= 0 && D >= 0 ? std::min(Q, D) : -1;
  basis_derivatives_t<P, du>(surface.knots_u, p, su, u, std::min(d, p), bu);
  basis_derivatives_t<Q, dv>(surface.knots_v, q, sv, v, std::min(d, q), bv);
  // Homogeneous partial derivatives A(k, l) for k + l <= d, contracted over v first (t[l][i] =
  // Σ_j N_j^(l) Pw_ij), then over u: (p+1)(q+1)(d+1) + (p+1)(d+1)(d+2)/2 products instead of
  // (p+1)(q+1)(d+1)(d+2)/2 — the evaluation is most of the hydrostatics' time.
  Vec4 t[3][kMaxDegree + 1];
  contract_v<P, Q, D>(surface, p, q, d, su, sv, bv, t);
  return contract_u<P, D>(p, d, bu, t);
}

// First derivatives on a tensor grid: the basis functions once per node line and the v
// contraction once per (v node, u span), then per point only the u contraction — each point's
// arithmetic is that of derivatives_t, so the values are the same bit for bit.
template <int P, int Q>
void derivatives_grid_t(const Surface& surface, const double* us, int nu, const double* vs, int nv,
                        SurfaceDerivatives* out) {
  const int p = P >= 0 ? P : surface.degree_u, q = Q >= 0 ? Q : surface.degree_v;
  constexpr int du = P >= 0 ? std::min(P, 1) : -1;
  constexpr int dv = Q >= 0 ? std::min(Q, 1) : -1;
  constexpr int kMaxGrid = 32;
  int span_u[kMaxGrid];
  double bu[kMaxGrid][3 * (kMaxDegree + 1)] = {};
  for (int a = 0; a < nu; ++a) {
    span_u[a] = find_span(surface.knots_u, p, us[a]);
    basis_derivatives_t<P, du>(surface.knots_u, p, span_u[a], us[a], std::min(1, p), bu[a]);
  }
  Vec4 t[3][kMaxDegree + 1];
  for (int b = 0; b < nv; ++b) {
    const int sv = find_span(surface.knots_v, q, vs[b]);
    double bv[3 * (kMaxDegree + 1)] = {};
    basis_derivatives_t<Q, dv>(surface.knots_v, q, sv, vs[b], std::min(1, q), bv);
    int done = -1;
    for (int a = 0; a < nu; ++a) {
      if (span_u[a] != done) {
        contract_v<P, Q, P >= 0 ? 1 : -1>(surface, p, q, 1, span_u[a], sv, bv, t);
        done = span_u[a];
      }
      out[a * nv + b] = contract_u < P, P >= 0 ? 1 : -1 > (p, 1, bu[a], t);
    }
  }
}

}  // namespace

SurfaceDerivatives derivatives(const Surface& surface, double u, double v, int order) {
  if (surface.degree_u == 3 && surface.degree_v == 3) {
    if (order == 1) return derivatives_t<3, 3, 1>(surface, u, v, order);
    if (order >= 2) return derivatives_t<3, 3, 2>(surface, u, v, order);
  }
  return derivatives_t<-1, -1, -1>(surface, u, v, order);
}

void derivatives_grid(const Surface& surface, const double* us, int nu, const double* vs, int nv,
                      SurfaceDerivatives* out) {
  if (nu > 32) throw std::invalid_argument("derivatives_grid: at most 32 u nodes");
  if (surface.degree_u == 3 && surface.degree_v == 3)
    return derivatives_grid_t<3, 3>(surface, us, nu, vs, nv, out);
  derivatives_grid_t<-1, -1>(surface, us, nu, vs, nv, out);
}

Point3 normal(const Surface& surface, double u, double v) {
  const SurfaceDerivatives d = derivatives(surface, u, v, 1);
  const Point3 n = d.su.cross(d.sv);
  const double len = n.norm();
  return len > 0.0 ? Point3(n / len) : Point3::Zero();
}

Curvature curvature(const Surface& surface, double u, double v) {
  const SurfaceDerivatives d = derivatives(surface, u, v, 2);
  const Point3 n_raw = d.su.cross(d.sv);
  Curvature c;
  const double len = n_raw.norm();
  if (len == 0.0) return c;
  const Point3 n = n_raw / len;
  const double E = d.su.dot(d.su), F = d.su.dot(d.sv), G = d.sv.dot(d.sv);
  const double L = d.suu.dot(n), M = d.suv.dot(n), N = d.svv.dot(n);
  const double det = E * G - F * F;
  c.gaussian = (L * N - M * M) / det;
  c.mean = (E * N - 2.0 * F * M + G * L) / (2.0 * det);
  const double disc = std::sqrt(std::max(0.0, c.mean * c.mean - c.gaussian));
  c.k1 = c.mean + disc;
  c.k2 = c.mean - disc;
  return c;
}

double curvature(const Curve& curve, double u) {
  const auto d = derivatives(curve, u, 2);
  const double speed = d[1].norm();
  if (speed == 0.0) return 0.0;
  return d[1].cross(d[2]).norm() / (speed * speed * speed);
}

}  // namespace hullopt::nurbs
