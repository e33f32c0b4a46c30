// NURBS kernel against closed forms: rational conics, polynomial reproduction, invariance of
// the geometry under knot insertion and degree elevation. (Cross-checks against OCCT: tests/iges.)
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "hullopt/nurbs/evaluate.hpp"
#include "hullopt/nurbs/fit.hpp"
#include "hullopt/nurbs/intersect.hpp"
#include "hullopt/nurbs/measure.hpp"
#include "hullopt/nurbs/modify.hpp"
#include "hullopt/nurbs/project.hpp"
#include "hullopt/nurbs/tessellate.hpp"

using namespace hullopt::nurbs;
constexpr double pi = std::numbers::pi;

namespace {

// Full circle of radius r as a rational quadratic with 9 poles (The NURBS Book Ex. 7.2).
Curve circle(double r) {
  Curve c;
  c.degree = 2;
  c.knots = {0, 0, 0, 0.25, 0.25, 0.5, 0.5, 0.75, 0.75, 1, 1, 1};
  const double w = std::sqrt(0.5);
  const double pts[9][2] = {{1, 0}, {1, 1}, {0, 1}, {-1, 1}, {-1, 0}, {-1, -1}, {0, -1}, {1, -1}, {1, 0}};
  for (int i = 0; i < 9; ++i) {
    c.poles.emplace_back(r * pts[i][0], r * pts[i][1], 0.0);
    c.weights.push_back(i % 2 ? w : 1.0);
  }
  return c;
}

// Cylinder of radius r, axis z, height h: the circle swept linearly in v.
Surface cylinder(double r, double h) {
  const Curve c = circle(r);
  Surface s;
  s.degree_u = 2;
  s.degree_v = 1;
  s.knots_u = c.knots;
  s.knots_v = {0, 0, 1, 1};
  s.count_u = 9;
  s.count_v = 2;
  for (int i = 0; i < 9; ++i)
    for (int j = 0; j < 2; ++j) {
      s.poles.push_back(c.poles[static_cast<size_t>(i)] + Point3(0, 0, h * j));
      s.weights.push_back(c.weights[static_cast<size_t>(i)]);
    }
  return s;
}

// Sphere of radius r: circle (u) revolved as a half circle meridian (v).
Surface sphere(double r) {
  const Curve c = circle(1.0);
  Surface s;
  s.degree_u = 2;
  s.degree_v = 2;
  s.knots_u = c.knots;
  s.knots_v = {0, 0, 0, 0.5, 0.5, 1, 1, 1};
  s.count_u = 9;
  s.count_v = 5;
  const double w = std::sqrt(0.5);
  const double mer[5][2] = {{0, -1}, {1, -1}, {1, 0}, {1, 1}, {0, 1}};  // (radius, z)
  const double mw[5] = {1, w, 1, w, 1};
  for (int i = 0; i < 9; ++i)
    for (int j = 0; j < 5; ++j) {
      const Point3& q = c.poles[static_cast<size_t>(i)];
      s.poles.emplace_back(r * q.x() * mer[j][0], r * q.y() * mer[j][0], r * mer[j][1]);
      s.weights.push_back(c.weights[static_cast<size_t>(i)] * mw[j]);
    }
  return s;
}

Surface random_surface(std::mt19937& rng, int p, int q, int nu, int nv, bool rational) {
  std::uniform_real_distribution<double> coord(-1.0, 1.0), weight(0.5, 2.0);
  Surface s;
  s.degree_u = p;
  s.degree_v = q;
  s.count_u = nu;
  s.count_v = nv;
  const auto knots = [](int deg, int n) {
    std::vector<double> k(static_cast<size_t>(deg + 1), 0.0);
    for (int i = 1; i < n - deg; ++i) k.push_back(static_cast<double>(i) / (n - deg));
    k.insert(k.end(), static_cast<size_t>(deg + 1), 1.0);
    return k;
  };
  s.knots_u = knots(p, nu);
  s.knots_v = knots(q, nv);
  for (int i = 0; i < nu * nv; ++i) {
    s.poles.emplace_back(i / nv + 0.3 * coord(rng), i % nv + 0.3 * coord(rng), coord(rng));
    if (rational) s.weights.push_back(weight(rng));
  }
  return s;
}

}  // namespace

TEST(Basis, PartitionOfUnityAndDerivativesSumToZero) {
  const std::vector<double> knots{0, 0, 0, 0, 0.2, 0.5, 0.5, 0.8, 1, 1, 1, 1};
  for (double u : {0.0, 0.1, 0.2, 0.35, 0.5, 0.77, 1.0}) {
    const int span = find_span(knots, 3, u);
    std::vector<std::vector<double>> d;
    basis_derivatives(knots, 3, span, u, 3, d);
    double s0 = 0, s1 = 0, s2 = 0;
    for (int j = 0; j <= 3; ++j) {
      s0 += d[0][static_cast<size_t>(j)];
      s1 += d[1][static_cast<size_t>(j)];
      s2 += d[2][static_cast<size_t>(j)];
    }
    EXPECT_NEAR(s0, 1.0, 1e-14);
    EXPECT_NEAR(s1, 0.0, 1e-12);
    EXPECT_NEAR(s2, 0.0, 1e-10);
  }
}

TEST(Curve, RationalCircleIsExact) {
  const Curve c = circle(2.5);
  for (int k = 0; k <= 100; ++k) {
    const double u = k / 100.0;
    const auto d = derivatives(c, u, 2);
    EXPECT_NEAR(d[0].norm(), 2.5, 1e-13);
    EXPECT_NEAR(d[0].dot(d[1]), 0.0, 1e-11);  // tangent perpendicular to radius
    EXPECT_NEAR(curvature(c, u), 1.0 / 2.5, 1e-11);
  }
  EXPECT_NEAR(arc_length(c), 2.0 * pi * 2.5, 1e-11);
}

TEST(Curve, KnotInsertionAndDegreeElevationKeepTheGeometry) {
  const Curve c = circle(1.0);
  const Curve inserted = refine_knots(c, {0.1, 0.6, 0.6});
  const Curve elevated = elevate_degree(c, 2);
  EXPECT_EQ(elevated.degree, 4);
  EXPECT_EQ(inserted.poles.size(), c.poles.size() + 3);
  for (int k = 0; k <= 50; ++k) {
    const double u = k / 50.0;
    EXPECT_LT((point(inserted, u) - point(c, u)).norm(), 1e-14);
    EXPECT_LT((point(elevated, u) - point(c, u)).norm(), 1e-12);
  }
}

TEST(Curve, InterpolationAndApproximationReproducePolynomials) {
  // Points on a cubic polynomial curve: interpolation passes through them; least squares with
  // a cubic of fewer poles reproduces the cubic exactly (it lies in the spline space).
  std::vector<Point3> pts;
  std::vector<double> t;
  for (int i = 0; i <= 30; ++i) {
    const double s = i / 30.0;
    t.push_back(s);
    pts.emplace_back(s, s * s * s - s, 0.5 * s * s);
  }
  const Curve ci = interpolate(pts, 3, t);
  for (size_t i = 0; i < pts.size(); ++i) EXPECT_LT((point(ci, t[i]) - pts[i]).norm(), 1e-12);
  const Curve ca = approximate(pts, 3, 7, t);
  for (int k = 0; k <= 100; ++k) {
    const double s = k / 100.0;
    EXPECT_LT((point(ca, s) - Point3(s, s * s * s - s, 0.5 * s * s)).norm(), 1e-11);
  }
}

TEST(Surface, SphereAndCylinderAreExact) {
  const Surface sp = sphere(1.5);
  for (int a = 0; a <= 10; ++a)
    for (int b = 0; b <= 10; ++b) {
      const double u = a / 10.0, v = 0.05 + 0.9 * b / 10.0;
      const auto d = derivatives(sp, u, v, 2);
      EXPECT_NEAR(d.s.norm(), 1.5, 1e-13);
      const Curvature k = curvature(sp, u, v);
      EXPECT_NEAR(std::abs(k.gaussian), 1.0 / (1.5 * 1.5), 1e-9);
      EXPECT_NEAR(std::abs(k.mean), 1.0 / 1.5, 1e-9);
    }
  EXPECT_NEAR(surface_area(sp, 10, 4), 4.0 * pi * 1.5 * 1.5, 1e-9);
  EXPECT_NEAR(surface_area(cylinder(0.5, 2.0), 10, 4), 2.0 * pi * 0.5 * 2.0, 1e-10);
}

TEST(Surface, DerivativesAgreeWithFiniteDifferences) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    const Surface s = random_surface(rng, 1 + trial % 4, 1 + (trial / 2) % 4, 7, 6, trial % 2 == 0);
    const double u = 0.13 + 0.031 * trial, v = 0.71 - 0.027 * trial, h = 1e-5;
    const auto d = derivatives(s, u, v, 2);
    const Point3 fu = (point(s, u + h, v) - point(s, u - h, v)) / (2 * h);
    const Point3 fv = (point(s, u, v + h) - point(s, u, v - h)) / (2 * h);
    const Point3 fuv = (point(s, u + h, v + h) - point(s, u + h, v - h) - point(s, u - h, v + h) +
                        point(s, u - h, v - h)) / (4 * h * h);
    EXPECT_LT((d.su - fu).norm(), 1e-6 * (1 + d.su.norm()));
    EXPECT_LT((d.sv - fv).norm(), 1e-6 * (1 + d.sv.norm()));
    EXPECT_LT((d.suv - fuv).norm(), 1e-3 * (1 + d.suv.norm()));
    EXPECT_LT((d.s - point(s, u, v)).norm(), 1e-14);
  }
}

// The bicubic evaluation has its own unrolled instances (evaluate.cpp): a rational bicubic
// Bézier patch against the closed form, Bernstein polynomials and the quotient rule.
TEST(Surface, BicubicBezierAgreesWithBernsteinClosedForm) {
  std::mt19937 rng(11);
  for (const bool rational : {false, true}) {
    const Surface s = random_surface(rng, 3, 3, 4, 4, rational);
    const auto bern = [](int i, double t) {
      const double c[4] = {1, 3, 3, 1};
      return c[i] * std::pow(t, i) * std::pow(1 - t, 3 - i);
    };
    const auto dbern = [](int i, double t) {
      const double c[4] = {1, 3, 3, 1};
      return c[i] * ((i > 0 ? i * std::pow(t, i - 1) * std::pow(1 - t, 3 - i) : 0.0) -
                     (i < 3 ? (3 - i) * std::pow(t, i) * std::pow(1 - t, 2 - i) : 0.0));
    };
    for (const double u : {0.0, 0.17, 0.5, 0.93, 1.0})
      for (const double v : {0.0, 0.31, 0.77, 1.0}) {
        Point3 a = Point3::Zero(), au = a, av = a;
        double w = 0, wu = 0, wv = 0;
        for (int i = 0; i < 4; ++i)
          for (int j = 0; j < 4; ++j) {
            const double wij = s.weight(i, j);
            const double b = bern(i, u) * bern(j, v), bu = dbern(i, u) * bern(j, v),
                         bv = bern(i, u) * dbern(j, v);
            a += b * wij * s.pole(i, j);
            au += bu * wij * s.pole(i, j);
            av += bv * wij * s.pole(i, j);
            w += b * wij;
            wu += bu * wij;
            wv += bv * wij;
          }
        const Point3 p = a / w, pu = (au - wu * p) / w, pv = (av - wv * p) / w;
        const auto d = derivatives(s, u, v, 1);
        EXPECT_LT((d.s - p).norm(), 1e-13);
        EXPECT_LT((point(s, u, v) - p).norm(), 1e-13);
        EXPECT_LT((d.su - pu).norm(), 1e-12 * (1 + pu.norm()));
        EXPECT_LT((d.sv - pv).norm(), 1e-12 * (1 + pv.norm()));
        const auto d2 = derivatives(s, u, v, 2);
        EXPECT_LT((d2.su - pu).norm(), 1e-12 * (1 + pu.norm()));
      }
  }
}

// derivatives_grid shares the basis functions and the v contraction between grid points; each
// value must be exactly derivatives(s, u, v, 1) (the hydrostatics rely on it to stay unchanged).
TEST(Surface, DerivativesGridIsBitIdenticalToPointwise) {
  std::mt19937 rng(5);
  for (int trial = 0; trial < 16; ++trial) {
    const int p = 1 + trial % 4, q = 1 + (trial / 4) % 4;
    const Surface s = random_surface(rng, p, q, 9, 8, trial % 3 == 0);
    // Nodes across several spans and on the range's ends.
    const double us[] = {0.0, 0.05, 0.2, 0.21, 0.5, 0.83, 1.0};
    const double vs[] = {0.0, 0.33, 0.34, 0.6, 0.99, 1.0};
    SurfaceDerivatives g[7 * 6];
    derivatives_grid(s, us, 7, vs, 6, g);
    for (int a = 0; a < 7; ++a)
      for (int b = 0; b < 6; ++b) {
        const auto d = derivatives(s, us[a], vs[b], 1);
        const SurfaceDerivatives& e = g[a * 6 + b];
        for (int k = 0; k < 3; ++k) {
          EXPECT_EQ(d.s[k], e.s[k]) << p << " " << q << " " << a << " " << b;
          EXPECT_EQ(d.su[k], e.su[k]);
          EXPECT_EQ(d.sv[k], e.sv[k]);
        }
      }
  }
}

TEST(Surface, KnotInsertionAndElevationKeepTheGeometry) {
  std::mt19937 rng(11);
  const Surface s = random_surface(rng, 3, 2, 6, 5, true);
  const Surface r = refine_knots(s, Direction::u, {0.3, 0.3, 0.9});
  const Surface e = elevate_degree(elevate_degree(s, Direction::v, 1), Direction::u, 1);
  for (int a = 0; a <= 8; ++a)
    for (int b = 0; b <= 8; ++b) {
      const double u = a / 8.0, v = b / 8.0;
      EXPECT_LT((point(r, u, v) - point(s, u, v)).norm(), 1e-13);
      EXPECT_LT((point(e, u, v) - point(s, u, v)).norm(), 1e-11);
    }
}

TEST(Surface, FitThroughGridAndLeastSquaresReproduceBiquadratic) {
  PointGrid g;
  g.rows = 12;
  g.cols = 9;
  std::vector<double> tu, tv;
  for (int i = 0; i < g.rows; ++i) tu.push_back(i / 11.0);
  for (int j = 0; j < g.cols; ++j) tv.push_back(j / 8.0);
  const auto f = [](double u, double v) { return Point3(u, v, u * u - 0.5 * v * v + u * v); };
  for (int i = 0; i < g.rows; ++i)
    for (int j = 0; j < g.cols; ++j) g.points.push_back(f(tu[static_cast<size_t>(i)], tv[static_cast<size_t>(j)]));
  SurfaceFitOptions opt;
  opt.params_u = tu;
  opt.params_v = tv;
  const Surface si = interpolate(g, 3, 3, opt);
  for (int i = 0; i < g.rows; ++i)
    for (int j = 0; j < g.cols; ++j)
      EXPECT_LT((point(si, tu[static_cast<size_t>(i)], tv[static_cast<size_t>(j)]) - g.at(i, j)).norm(), 1e-12);
  const Surface sa = approximate(g, 2, 2, 5, 4, opt);
  for (double u : {0.05, 0.4, 0.93})
    for (double v : {0.1, 0.5, 0.99}) EXPECT_LT((point(sa, u, v) - f(u, v)).norm(), 1e-12);
}

TEST(Project, RecoversPointsOffsetAlongTheNormal) {
  const Surface sp = sphere(2.0);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  for (int k = 0; k < 50; ++k) {
    const double u = uni(rng), v = 0.1 + 0.8 * uni(rng);
    const Point3 on = point(sp, u, v);
    const Point3 off = on * (1.0 + 0.2 * uni(rng));  // radial = normal direction
    const auto pr = project(sp, off);
    EXPECT_NEAR(pr.distance, off.norm() - 2.0, 1e-10);
    EXPECT_LT((pr.point - on).norm(), 1e-8);
  }
  const Curve c = circle(1.0);
  const auto cp = project(c, Point3(3.0, 4.0, 0.0));
  EXPECT_NEAR(cp.distance, 4.0, 1e-12);
}

TEST(Intersect, PlaneSectionOfACylinderIsACircleAndConverges) {
  Patch p;
  p.surface = cylinder(1.0, 2.0);
  const auto pieces = plane_section(p, {{0, 0, 0.7}, {0, 0, 1}}, 8);
  ASSERT_EQ(pieces.size(), 1u);
  double err = 0.0, length = 0.0;
  for (size_t i = 0; i < pieces[0].points.size(); ++i) {
    err = std::max(err, std::abs(pieces[0].points[i].head<2>().norm() - 1.0));
    EXPECT_NEAR(pieces[0].points[i].z(), 0.7, 1e-13);
    if (i > 0) length += (pieces[0].points[i] - pieces[0].points[i - 1]).norm();
  }
  EXPECT_LT(err, 1e-12);  // every point lies on both surfaces
  // Polygon length converges to 2π at second order.
  const auto len = [&](int res) {
    const auto s = plane_section(p, {{0, 0, 0.7}, {0, 0, 1}}, res);
    double l = 0;
    for (size_t i = 1; i < s[0].points.size(); ++i) l += (s[0].points[i] - s[0].points[i - 1]).norm();
    return l;
  };
  const double e1 = 2 * pi - len(4), e2 = 2 * pi - len(8);
  EXPECT_NEAR(std::log2(e1 / e2), 2.0, 0.2);
  EXPECT_GT(length, 0.0);
}

TEST(Tessellate, ChordErrorBelowTolerance) {
  Patch p;
  p.surface = sphere(1.0);
  Mesh m;
  tessellate(p, 1e-3, m);
  ASSERT_FALSE(m.triangles.empty());
  double worst = 0.0;
  for (const auto& t : m.triangles) {
    const Point3 c = (m.vertices[static_cast<size_t>(t[0])] + m.vertices[static_cast<size_t>(t[1])] +
                      m.vertices[static_cast<size_t>(t[2])]) / 3.0;
    worst = std::max(worst, 1.0 - c.norm());
  }
  EXPECT_LT(worst, 2e-3);  // centroid deviation is within a small factor of the chord error
}
