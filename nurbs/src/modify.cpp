#include "hullopt/nurbs/modify.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <stdexcept>

#include "hullopt/nurbs/evaluate.hpp"

namespace hullopt::nurbs {
namespace {

using Vec4 = Eigen::Vector4d;

// Curves in homogeneous form for the algorithms that must treat weights with the poles.
std::vector<Vec4> homogeneous(const Curve& c) {
  std::vector<Vec4> out(c.poles.size());
  for (size_t i = 0; i < c.poles.size(); ++i) {
    const double w = c.weight(i);
    out[i] << w * c.poles[i], w;
  }
  return out;
}

Curve from_homogeneous(int degree, std::vector<double> knots, const std::vector<Vec4>& pw, bool rational) {
  Curve c;
  c.degree = degree;
  c.knots = std::move(knots);
  c.poles.resize(pw.size());
  if (rational) c.weights.resize(pw.size());
  for (size_t i = 0; i < pw.size(); ++i) {
    c.poles[i] = pw[i].head<3>() / pw[i][3];
    if (rational) c.weights[i] = pw[i][3];
  }
  return c;
}

// Surface rows/columns as curves, so the curve algorithms serve both directions.
std::vector<Curve> split(const Surface& s, Direction dir) {
  std::vector<Curve> curves;
  const bool along_u = dir == Direction::u;
  const int n_curves = along_u ? s.count_v : s.count_u;
  const int n_poles = along_u ? s.count_u : s.count_v;
  for (int c = 0; c < n_curves; ++c) {
    Curve k;
    k.degree = along_u ? s.degree_u : s.degree_v;
    k.knots = along_u ? s.knots_u : s.knots_v;
    for (int i = 0; i < n_poles; ++i) {
      const int iu = along_u ? i : c, iv = along_u ? c : i;
      k.poles.push_back(s.pole(iu, iv));
      if (s.rational()) k.weights.push_back(s.weight(iu, iv));
    }
    curves.push_back(std::move(k));
  }
  return curves;
}

Surface join(const Surface& like, Direction dir, const std::vector<Curve>& curves) {
  Surface s = like;
  const bool along_u = dir == Direction::u;
  if (along_u) {
    s.degree_u = curves.front().degree;
    s.knots_u = curves.front().knots;
    s.count_u = static_cast<int>(curves.front().poles.size());
  } else {
    s.degree_v = curves.front().degree;
    s.knots_v = curves.front().knots;
    s.count_v = static_cast<int>(curves.front().poles.size());
  }
  s.poles.assign(static_cast<size_t>(s.count_u) * static_cast<size_t>(s.count_v), Point3::Zero());
  if (like.rational()) s.weights.assign(s.poles.size(), 1.0);
  for (size_t c = 0; c < curves.size(); ++c) {
    for (size_t i = 0; i < curves[c].poles.size(); ++i) {
      const int iu = along_u ? static_cast<int>(i) : static_cast<int>(c);
      const int iv = along_u ? static_cast<int>(c) : static_cast<int>(i);
      s.pole(iu, iv) = curves[c].poles[i];
      if (like.rational()) s.weights[s.index(iu, iv)] = curves[c].weights[i];
    }
  }
  return s;
}

int multiplicity(const std::vector<double>& knots, double u) {
  return static_cast<int>(std::count(knots.begin(), knots.end(), u));
}

}  // namespace

Curve insert_knot(const Curve& curve, double u, int times) {
  if (times <= 0) return curve;
  const int p = curve.degree;
  if (u < curve.first_param() || u > curve.last_param())
    throw std::invalid_argument("insert_knot: knot outside the parameter range");
  const int s = multiplicity(curve.knots, u);
  if (s + times > p) throw std::invalid_argument("insert_knot: multiplicity would exceed the degree");
  const int k = find_span(curve.knots, p, u);
  const int np = static_cast<int>(curve.poles.size()) - 1;
  const auto pw = homogeneous(curve);
  const int r = times;
  std::vector<double> uq(curve.knots.size() + static_cast<size_t>(r));
  std::vector<Vec4> qw(pw.size() + static_cast<size_t>(r));
  const auto U = [&](int i) { return curve.knots[static_cast<size_t>(i)]; };
  for (int i = 0; i <= k; ++i) uq[static_cast<size_t>(i)] = U(i);
  for (int i = 1; i <= r; ++i) uq[static_cast<size_t>(k + i)] = u;
  for (int i = k + 1; i <= np + p + 1; ++i) uq[static_cast<size_t>(i + r)] = U(i);
  for (int i = 0; i <= k - p; ++i) qw[static_cast<size_t>(i)] = pw[static_cast<size_t>(i)];
  for (int i = k - s; i <= np; ++i) qw[static_cast<size_t>(i + r)] = pw[static_cast<size_t>(i)];
  std::vector<Vec4> rw(static_cast<size_t>(p - s + 1));
  for (int i = 0; i <= p - s; ++i) rw[static_cast<size_t>(i)] = pw[static_cast<size_t>(k - p + i)];
  int L = 0;
  for (int j = 1; j <= r; ++j) {
    L = k - p + j;
    for (int i = 0; i <= p - j - s; ++i) {
      const double alpha = (u - U(L + i)) / (U(i + k + 1) - U(L + i));
      rw[static_cast<size_t>(i)] = alpha * rw[static_cast<size_t>(i + 1)] + (1.0 - alpha) * rw[static_cast<size_t>(i)];
    }
    qw[static_cast<size_t>(L)] = rw[0];
    qw[static_cast<size_t>(k + r - j - s)] = rw[static_cast<size_t>(p - j - s)];
  }
  for (int i = L + 1; i < k - s; ++i) qw[static_cast<size_t>(i)] = rw[static_cast<size_t>(i - L)];
  return from_homogeneous(p, std::move(uq), qw, curve.rational());
}

Curve refine_knots(const Curve& curve, const std::vector<double>& new_knots) {
  Curve c = curve;
  for (double u : new_knots) c = insert_knot(c, u, 1);
  return c;
}

Curve elevate_degree(const Curve& curve, int times) {
  if (times <= 0) return curve;
  const int p = curve.degree + times;
  // New knot vector: every distinct knot with multiplicity raised by `times`.
  std::vector<double> knots;
  for (size_t i = 0; i < curve.knots.size();) {
    size_t j = i;
    while (j < curve.knots.size() && curve.knots[j] == curve.knots[i]) ++j;
    const size_t m = j - i + static_cast<size_t>(times);
    knots.insert(knots.end(), m, curve.knots[i]);
    i = j;
  }
  const int n = static_cast<int>(knots.size()) - p - 1;
  // Collocation at the Greville abscissae of the elevated basis.
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n);
  Eigen::MatrixXd rhs(n, 4);
  std::vector<double> basis(static_cast<size_t>(p + 1));
  for (int i = 0; i < n; ++i) {
    double g = 0.0;
    for (int k = 1; k <= p; ++k) g += knots[static_cast<size_t>(i + k)];
    g /= p;
    const int span = find_span(knots, p, g);
    basis_functions(knots, p, span, g, basis.data());
    for (int j = 0; j <= p; ++j) a(i, span - p + j) = basis[static_cast<size_t>(j)];
    // Homogeneous point of the original curve at g.
    const Point3 x = point(curve, g);
    double w = 1.0;
    if (curve.rational()) {
      Curve wc = curve;  // weight function as a curve: poles (w, 0, 0), polynomial
      for (size_t k = 0; k < wc.poles.size(); ++k) wc.poles[k] = Point3(curve.weights[k], 0, 0);
      wc.weights.clear();
      w = point(wc, g).x();
    }
    rhs.row(i) << w * x.transpose(), w;
  }
  const Eigen::MatrixXd sol = a.partialPivLu().solve(rhs);
  std::vector<Vec4> qw(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) qw[static_cast<size_t>(i)] = sol.row(i).transpose();
  return from_homogeneous(p, std::move(knots), qw, curve.rational());
}

Surface insert_knot(const Surface& surface, Direction dir, double t, int times) {
  auto curves = split(surface, dir);
  for (auto& c : curves) c = insert_knot(c, t, times);
  return join(surface, dir, curves);
}

Surface refine_knots(const Surface& surface, Direction dir, const std::vector<double>& new_knots) {
  auto curves = split(surface, dir);
  for (auto& c : curves) c = refine_knots(c, new_knots);
  return join(surface, dir, curves);
}

Surface elevate_degree(const Surface& surface, Direction dir, int times) {
  auto curves = split(surface, dir);
  for (auto& c : curves) c = elevate_degree(c, times);
  return join(surface, dir, curves);
}

}  // namespace hullopt::nurbs
