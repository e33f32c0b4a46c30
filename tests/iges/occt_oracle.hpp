// Our NURBS value types as OCCT geometry, for the tests and benchmarks that use OCCT as the
// oracle (shared by tests/iges and bench/iges).
#pragma once

#include <Geom_BSplineCurve.hxx>
#include <Geom_BSplineSurface.hxx>
#include <TColStd_Array1OfInteger.hxx>
#include <TColStd_Array1OfReal.hxx>
#include <TColStd_Array2OfReal.hxx>
#include <TColgp_Array1OfPnt.hxx>
#include <TColgp_Array2OfPnt.hxx>

#include <vector>

#include "hullopt/nurbs/bspline.hpp"

namespace hullopt::testing {

// Flat knots (ours) as OCCT's distinct knots + multiplicities.
struct OcctKnots {
  TColStd_Array1OfReal values;
  TColStd_Array1OfInteger mults;
  explicit OcctKnots(const std::vector<double>& flat) {
    std::vector<double> v;
    std::vector<int> m;
    for (double k : flat) {
      if (!v.empty() && k == v.back()) {
        ++m.back();
      } else {
        v.push_back(k);
        m.push_back(1);
      }
    }
    values.Resize(1, static_cast<int>(v.size()), false);
    mults.Resize(1, static_cast<int>(v.size()), false);
    for (size_t i = 0; i < v.size(); ++i) {
      values(static_cast<int>(i) + 1) = v[i];
      mults(static_cast<int>(i) + 1) = m[i];
    }
  }
};

inline Handle(Geom_BSplineSurface) occt_surface(const nurbs::Surface& s) {
  TColgp_Array2OfPnt poles(1, s.count_u, 1, s.count_v);
  TColStd_Array2OfReal weights(1, s.count_u, 1, s.count_v);
  for (int i = 0; i < s.count_u; ++i)
    for (int j = 0; j < s.count_v; ++j) {
      poles(i + 1, j + 1) = gp_Pnt(s.pole(i, j).x(), s.pole(i, j).y(), s.pole(i, j).z());
      weights(i + 1, j + 1) = s.weight(i, j);
    }
  const OcctKnots ku(s.knots_u), kv(s.knots_v);
  if (!s.rational())
    return new Geom_BSplineSurface(poles, ku.values, kv.values, ku.mults, kv.mults, s.degree_u, s.degree_v);
  return new Geom_BSplineSurface(poles, weights, ku.values, kv.values, ku.mults, kv.mults, s.degree_u,
                                 s.degree_v);
}

inline Handle(Geom_BSplineCurve) occt_curve(const nurbs::Curve& c) {
  const int n = static_cast<int>(c.poles.size());
  TColgp_Array1OfPnt poles(1, n);
  TColStd_Array1OfReal weights(1, n);
  for (int i = 0; i < n; ++i) {
    const nurbs::Point3& p = c.poles[static_cast<size_t>(i)];
    poles(i + 1) = gp_Pnt(p.x(), p.y(), p.z());
    weights(i + 1) = c.weight(static_cast<size_t>(i));
  }
  const OcctKnots k(c.knots);
  return new Geom_BSplineCurve(poles, weights, k.values, k.mults, c.degree);
}

}  // namespace hullopt::testing
