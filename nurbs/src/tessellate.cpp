#include "hullopt/nurbs/tessellate.hpp"

#include <algorithm>
#include <cmath>

#include "hullopt/nurbs/evaluate.hpp"

namespace hullopt::nurbs {
namespace {

// Parameter values along one direction: every knot span split so that |S''| h² / 8 <= tol.
std::vector<double> params_for(const Surface& s, bool along_u, double tol) {
  const auto& knots = along_u ? s.knots_u : s.knots_v;
  const auto p = static_cast<size_t>(along_u ? s.degree_u : s.degree_v);
  std::vector<double> out;
  for (size_t i = p; i + 1 < knots.size() - p; ++i) {
    const double a = knots[i], b = knots[i + 1];
    if (b <= a) continue;
    double second = 0.0;
    for (int k = 0; k <= 4; ++k)
      for (int l = 0; l <= 4; ++l) {
        const double t = a + (b - a) * k / 4.0;
        const double o = along_u ? s.v_min() + (s.v_max() - s.v_min()) * l / 4.0
                                 : s.u_min() + (s.u_max() - s.u_min()) * l / 4.0;
        const auto d = along_u ? derivatives(s, t, o, 2) : derivatives(s, o, t, 2);
        second = std::max(second, (along_u ? d.suu : d.svv).norm());
      }
    const double h = std::sqrt(8.0 * tol / std::max(second, 1e-300));
    const int n = std::clamp(static_cast<int>(std::ceil((b - a) / h)), 1, 200);
    for (int k = 0; k < n; ++k) out.push_back(a + (b - a) * k / n);
  }
  out.push_back(knots[knots.size() - 1 - p]);
  return out;
}

}  // namespace

void tessellate(const Patch& patch, double chordal_tolerance, Mesh& mesh, int patch_index) {
  const Surface& s = patch.surface;
  const auto us = params_for(s, true, chordal_tolerance);
  const auto vs = params_for(s, false, chordal_tolerance);
  const auto polygons = trim_polygons(patch);
  const int base = static_cast<int>(mesh.vertices.size());
  const int nv = static_cast<int>(vs.size());
  for (double u : us)
    for (double v : vs) {
      const auto d = derivatives(s, u, v, 1);
      mesh.vertices.push_back(d.s);
      const Point3 n = d.su.cross(d.sv);
      mesh.normals.push_back(n.norm() > 0 ? Point3(n.normalized()) : Point3::Zero());
      mesh.uv.emplace_back(u, v);
    }
  const auto id = [&](size_t i, size_t j) { return base + static_cast<int>(i) * nv + static_cast<int>(j); };
  for (size_t i = 0; i + 1 < us.size(); ++i)
    for (size_t j = 0; j + 1 < vs.size(); ++j) {
      const std::array<std::array<int, 3>, 2> tris{{{id(i, j), id(i + 1, j), id(i + 1, j + 1)},
                                                    {id(i, j), id(i + 1, j + 1), id(i, j + 1)}}};
      for (const auto& t : tris) {
        const Point2 c = (mesh.uv[static_cast<size_t>(t[0])] + mesh.uv[static_cast<size_t>(t[1])] +
                          mesh.uv[static_cast<size_t>(t[2])]) / 3.0;
        if (!inside_trim(polygons, c)) continue;
        const Point3 e = (mesh.vertices[static_cast<size_t>(t[1])] - mesh.vertices[static_cast<size_t>(t[0])])
                             .cross(mesh.vertices[static_cast<size_t>(t[2])] - mesh.vertices[static_cast<size_t>(t[0])]);
        if (e.squaredNorm() == 0.0) continue;  // collapsed at a degenerate edge
        mesh.triangles.push_back(t);
        mesh.triangle_patch.push_back(patch_index);
      }
    }
}

}  // namespace hullopt::nurbs
