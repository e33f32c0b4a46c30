#include "hullopt/nurbs/fit.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <stdexcept>
#include <string>

#include "hullopt/nurbs/evaluate.hpp"

namespace hullopt::nurbs {
namespace {

// Collocation matrix N(params) for the given clamped knots.
Eigen::MatrixXd collocation(const std::vector<double>& params, const std::vector<double>& knots, int degree) {
  const int n = static_cast<int>(knots.size()) - degree - 1;
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(static_cast<long>(params.size()), n);
  std::vector<double> basis(static_cast<size_t>(degree + 1));
  for (size_t k = 0; k < params.size(); ++k) {
    const int span = find_span(knots, degree, params[k]);
    basis_functions(knots, degree, span, params[k], basis.data());
    for (int j = 0; j <= degree; ++j) a(static_cast<long>(k), span - degree + j) = basis[static_cast<size_t>(j)];
  }
  return a;
}

Eigen::MatrixXd to_matrix(const std::vector<Point3>& pts) {
  Eigen::MatrixXd m(static_cast<long>(pts.size()), 3);
  for (size_t i = 0; i < pts.size(); ++i) m.row(static_cast<long>(i)) = pts[i].transpose();
  return m;
}

// Least squares with the first and last rows held exactly (end poles = end points).
Eigen::MatrixXd solve_with_fixed_ends(const Eigen::MatrixXd& a, const Eigen::MatrixXd& q) {
  const long m = a.rows(), n = a.cols();
  if (n == m) return a.partialPivLu().solve(q);
  Eigen::MatrixXd p(n, q.cols());
  p.row(0) = q.row(0);
  p.row(n - 1) = q.row(m - 1);
  if (n == 2) return p;
  // Interior poles from the interior points, with the end-pole contributions moved right.
  const Eigen::MatrixXd ai = a.block(1, 1, m - 2, n - 2);
  const Eigen::MatrixXd r = q.middleRows(1, m - 2) - a.block(1, 0, m - 2, 1) * p.row(0) -
                            a.block(1, n - 1, m - 2, 1) * p.row(n - 1);
  p.middleRows(1, n - 2) = (ai.transpose() * ai).ldlt().solve(ai.transpose() * r);
  return p;
}

void check_count(size_t points, int degree, int count, const char* what) {
  if (degree < 1) throw std::invalid_argument(std::string(what) + ": degree must be >= 1");
  if (count < degree + 1 || static_cast<size_t>(count) > points)
    throw std::invalid_argument(std::string(what) + ": need degree + 1 <= poles <= points (poles " +
                                std::to_string(count) + ", points " + std::to_string(points) + ")");
}

}  // namespace

std::vector<double> parametrize(const std::vector<Point3>& points, Parametrization kind) {
  const size_t n = points.size();
  std::vector<double> t(n, 0.0);
  if (n < 2) return t;
  double total = 0.0;
  for (size_t i = 1; i < n; ++i) {
    const double d = (points[i] - points[i - 1]).norm();
    const double step = kind == Parametrization::uniform ? 1.0
                        : kind == Parametrization::centripetal ? std::sqrt(d) : d;
    total += step;
    t[i] = total;
  }
  if (total <= 0.0) {  // coincident points: fall back to uniform
    for (size_t i = 0; i < n; ++i) t[i] = static_cast<double>(i) / static_cast<double>(n - 1);
    return t;
  }
  for (double& x : t) x /= total;
  t.back() = 1.0;
  return t;
}

std::vector<double> averaged_knots(const std::vector<double>& params, int degree) {
  const int n = static_cast<int>(params.size()) - 1;
  std::vector<double> knots(params.size() + static_cast<size_t>(degree) + 1, 0.0);
  for (int i = 0; i <= degree; ++i) knots[knots.size() - 1 - static_cast<size_t>(i)] = 1.0;
  for (int j = 1; j <= n - degree; ++j) {
    double sum = 0.0;
    for (int i = j; i <= j + degree - 1; ++i) sum += params[static_cast<size_t>(i)];
    knots[static_cast<size_t>(j + degree)] = sum / degree;
  }
  return knots;
}

std::vector<double> approximation_knots(const std::vector<double>& params, int degree, int count) {
  const int m = static_cast<int>(params.size()) - 1;
  const int n = count - 1;
  std::vector<double> knots(static_cast<size_t>(count + degree + 1), 0.0);
  for (int i = 0; i <= degree; ++i) knots[knots.size() - 1 - static_cast<size_t>(i)] = 1.0;
  const double d = static_cast<double>(m + 1) / static_cast<double>(n - degree + 1);
  for (int j = 1; j <= n - degree; ++j) {
    const int i = static_cast<int>(j * d);
    const double alpha = j * d - i;
    knots[static_cast<size_t>(degree + j)] =
        (1.0 - alpha) * params[static_cast<size_t>(i - 1)] + alpha * params[static_cast<size_t>(i)];
  }
  return knots;
}

Curve interpolate(const std::vector<Point3>& points, int degree, std::vector<double> params) {
  check_count(points.size(), degree, static_cast<int>(points.size()), "interpolate");
  if (params.empty()) params = parametrize(points, Parametrization::chord_length);
  Curve c;
  c.degree = degree;
  c.knots = averaged_knots(params, degree);
  const Eigen::MatrixXd p = collocation(params, c.knots, degree).partialPivLu().solve(to_matrix(points));
  for (long i = 0; i < p.rows(); ++i) c.poles.emplace_back(p.row(i).transpose());
  return c;
}

Curve approximate(const std::vector<Point3>& points, int degree, int count, std::vector<double> params,
                  std::vector<double> knots) {
  check_count(points.size(), degree, count, "approximate");
  if (params.empty()) params = parametrize(points, Parametrization::chord_length);
  Curve c;
  c.degree = degree;
  c.knots = knots.empty() ? approximation_knots(params, degree, count) : std::move(knots);
  if (c.knots.size() != static_cast<size_t>(count + degree + 1))
    throw std::invalid_argument("approximate: knot count must be poles + degree + 1");
  const Eigen::MatrixXd p = solve_with_fixed_ends(collocation(params, c.knots, degree), to_matrix(points));
  for (long i = 0; i < p.rows(); ++i) c.poles.emplace_back(p.row(i).transpose());
  return c;
}

namespace {

// Parameters averaged over the rows (along = u) or the columns of a grid.
std::vector<double> averaged_params(const PointGrid& g, bool along_u) {
  const int n = along_u ? g.rows : g.cols;
  const int lines = along_u ? g.cols : g.rows;
  std::vector<double> t(static_cast<size_t>(n), 0.0);
  for (int l = 0; l < lines; ++l) {
    std::vector<Point3> pts;
    for (int k = 0; k < n; ++k) pts.push_back(along_u ? g.at(k, l) : g.at(l, k));
    const auto tl = parametrize(pts, Parametrization::chord_length);
    for (int k = 0; k < n; ++k) t[static_cast<size_t>(k)] += tl[static_cast<size_t>(k)] / lines;
  }
  t.front() = 0.0;
  t.back() = 1.0;
  return t;
}

Surface fit_grid(const PointGrid& g, int p, int q, int nu, int nv, const SurfaceFitOptions& opt, bool exact) {
  if (g.rows < 2 || g.cols < 2 || g.points.size() != static_cast<size_t>(g.rows) * static_cast<size_t>(g.cols))
    throw std::invalid_argument("surface fit: the point grid is empty or inconsistent");
  check_count(static_cast<size_t>(g.rows), p, nu, "surface fit (u)");
  check_count(static_cast<size_t>(g.cols), q, nv, "surface fit (v)");
  const auto tu = opt.params_u.empty() ? averaged_params(g, true) : opt.params_u;
  const auto tv = opt.params_v.empty() ? averaged_params(g, false) : opt.params_v;
  Surface s;
  s.degree_u = p;
  s.degree_v = q;
  s.knots_u = !opt.knots_u.empty() ? opt.knots_u : exact ? averaged_knots(tu, p) : approximation_knots(tu, p, nu);
  s.knots_v = !opt.knots_v.empty() ? opt.knots_v : exact ? averaged_knots(tv, q) : approximation_knots(tv, q, nv);
  s.count_u = nu;
  s.count_v = nv;
  const Eigen::MatrixXd au = collocation(tu, s.knots_u, p);
  const Eigen::MatrixXd av = collocation(tv, s.knots_v, q);
  // Fit along v for every row of points, then along u for every column of those poles.
  std::vector<Eigen::MatrixXd> rows(static_cast<size_t>(g.rows));
  for (int i = 0; i < g.rows; ++i) {
    Eigen::MatrixXd pts(g.cols, 3);
    for (int j = 0; j < g.cols; ++j) pts.row(j) = g.at(i, j).transpose();
    rows[static_cast<size_t>(i)] = solve_with_fixed_ends(av, pts);
  }
  s.poles.assign(static_cast<size_t>(nu) * static_cast<size_t>(nv), Point3::Zero());
  for (int j = 0; j < nv; ++j) {
    Eigen::MatrixXd pts(g.rows, 3);
    for (int i = 0; i < g.rows; ++i) pts.row(i) = rows[static_cast<size_t>(i)].row(j);
    const Eigen::MatrixXd col = solve_with_fixed_ends(au, pts);
    for (int i = 0; i < nu; ++i) s.pole(i, j) = col.row(i).transpose();
  }
  return s;
}

}  // namespace

Surface interpolate(const PointGrid& grid, int degree_u, int degree_v, const SurfaceFitOptions& options) {
  return fit_grid(grid, degree_u, degree_v, grid.rows, grid.cols, options, true);
}

Surface approximate(const PointGrid& grid, int degree_u, int degree_v, int count_u, int count_v,
                    const SurfaceFitOptions& options) {
  return fit_grid(grid, degree_u, degree_v, count_u, count_v, options, false);
}

}  // namespace hullopt::nurbs
